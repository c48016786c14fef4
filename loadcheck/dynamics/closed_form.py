"""Closed-form modal response on each segment of a piecewise-linear excitation.

Each mode obeys η̈ + 2ζω·η̇ + ω²·η = p·s(t) with s(t) = v + w·τ on a segment, τ = t − t_k.
On that segment the exact solution is

- elastic mode (ω > 0): η = c0 + c1·τ + Re(D·e^{λτ}), λ = −ζω + iω_d, ω_d = ω√(1 − ζ²),
  with the particular part c0 = p·(v − 2ζw/ω)/ω², c1 = p·w/ω² (the closed-form step and
  ramp responses) and D fixed by the state (η, η̇) at the segment start;
- rigid-body mode (ω = 0, never damped): η = η0 + η̇0·τ + p·v·τ²/2 + p·w·τ³/6.

The state at each knot is carried over from the previous segment, from rest before the
first knot. Every derivative is again of this form: d/dτ multiplies D by λ and
differentiates the polynomial, so q, q̇ and q̈ are exact at any time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem

ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True)
class ModalSegments:
    """Modal coefficients η_i(τ) = Σ_j poly[j]·τ^j + Re(amplitude·e^{λ_i τ}) per segment.

    Segment 0 is the rest before the first knot (all zero); segment s ≥ 1 starts at knot
    s − 1. ``t_start``: (n_cases, S); ``poly``: (n_cases, S, n_modes, 4);
    ``amplitude``: (n_cases, S, n_modes) complex; ``lam`` λ, ``decay`` ζω, ``omega_d``:
    (n_cases, n_modes); ``modes`` Φ: (n_cases, n_dof, n_modes), q = Φ·η.
    """

    t_start: FloatArray
    poly: FloatArray
    amplitude: ComplexArray
    lam: ComplexArray
    decay: FloatArray
    omega_d: FloatArray
    modes: FloatArray
    undamped: bool

    @property
    def n_cases(self) -> int:
        return int(self.t_start.shape[0])

    @property
    def n_segments(self) -> int:
        return int(self.t_start.shape[1])

    @property
    def n_dof(self) -> int:
        return int(self.modes.shape[1])

    def segment_of(self, times: FloatArray) -> NDArray[np.intp]:
        """Segment index of each time, times shape (n_cases, n_times)."""
        return np.sum(times[:, :, None] >= self.t_start[:, None, 1:], axis=2)

    def row(self, dof: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Coefficients of q_dof alone: poly (n, S, 4), Re and Im of Φ·λ^m·D (n, S, 3, modes)."""
        weight = self.modes[:, dof, :]  # (n, modes)
        poly = np.einsum("ci,csij->csj", weight, self.poly)
        powers = np.stack([np.ones_like(self.lam), self.lam, self.lam**2], axis=1)  # (c, 3, i)
        scaled = weight[:, None, :] * powers  # Φ_dof,i·λ_i^m, (c, 3, i)
        p_re, p_im = scaled.real[:, None], scaled.imag[:, None]  # (c, 1, 3, i)
        a_re, a_im = self.amplitude.real[:, :, None], self.amplitude.imag[:, :, None]
        return poly, p_re * a_re - p_im * a_im, p_re * a_im + p_im * a_re

    def evaluate(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, orders: int = 1
    ) -> list[FloatArray]:
        """q, q̇, … up to ``orders`` of every DOF at scattered points.

        ``case``, ``segment``, ``tau`` of equal shape (...); returns arrays (..., n_dof).
        """
        poly = self.poly[case, segment]  # (..., modes, 4)
        amplitude = self.amplitude[case, segment]  # (..., modes)
        lam = self.lam[case]
        growth = amplitude * np.exp(lam * tau[..., None])
        c0, c1, c2, c3 = (poly[..., j] for j in range(4))
        t = tau[..., None]
        modal = [
            c0 + t * (c1 + t * (c2 + t * c3)) + growth.real,
            c1 + t * (2 * c2 + t * 3 * c3) + (lam * growth).real,
            2 * c2 + t * 6 * c3 + (lam**2 * growth).real,
        ]
        modes = self.modes[case]  # (..., dof, modes)
        return [np.einsum("...di,...i->...d", modes, modal[m]) for m in range(orders + 1)]


def modal_segments(system: ModalSystem, load: ArrayLike, excitation: Excitation) -> ModalSegments:
    """Per-segment closed-form modal coefficients for a batch (system or excitation may be 1)."""
    n_cases = max(system.n_cases, excitation.n_cases)
    if system.n_cases not in (1, n_cases) or excitation.n_cases not in (1, n_cases):
        raise ValueError(
            f"batch sizes differ: {system.n_cases} systems, {excitation.n_cases} excitations"
        )
    if system.n_cases != n_cases:
        system = system.take(np.zeros(n_cases, dtype=np.intp))
    if excitation.n_cases != n_cases:
        excitation = excitation.take(np.zeros(n_cases, dtype=np.intp))
    b = np.asarray(load, dtype=float)
    if b.shape[-1] != system.n_dof:
        raise ValueError(f"load vector has {b.shape[-1]} entries for {system.n_dof} DOFs")
    p = system.participation(np.broadcast_to(np.atleast_2d(b), (n_cases, system.n_dof)))

    zeta = system.damping_ratio
    rigid = system.rigid
    omega = np.where(rigid, 1.0, np.sqrt(system.omega_squared))  # 1.0: placeholder
    decay = np.where(rigid, 0.0, zeta * omega)
    omega_d = np.where(rigid, 0.0, omega * np.sqrt(1.0 - zeta**2))
    lam = -decay + 1j * omega_d
    safe_omega_d = np.where(rigid, 1.0, omega_d)

    n_modes = system.n_dof
    n_knots = excitation.n_knots
    poly = np.zeros((n_cases, n_knots + 1, n_modes, 4))
    amplitude = np.zeros((n_cases, n_knots + 1, n_modes), dtype=complex)
    t_start = np.empty((n_cases, n_knots + 1))
    t_start[:, 0] = excitation.t_knots[:, 0]
    t_start[:, 1:] = excitation.t_knots

    eta = np.zeros((n_cases, n_modes))
    eta_dot = np.zeros((n_cases, n_modes))
    any_rigid = bool(np.any(rigid))
    for k in range(n_knots):
        if k > 0:
            length = (excitation.t_knots[:, k] - excitation.t_knots[:, k - 1])[:, None]
            previous = poly[:, k]
            growth = amplitude[:, k] * np.exp(lam * length)
            eta = previous[..., 0] + length * (
                previous[..., 1] + length * (previous[..., 2] + length * previous[..., 3])
            ) + growth.real
            eta_dot = previous[..., 1] + length * (
                2 * previous[..., 2] + length * 3 * previous[..., 3]
            ) + (lam * growth).real
        v = p * excitation.values[:, k, None]
        w = p * excitation.slopes[:, k, None]
        c0 = (v - 2 * zeta * w / omega) / omega**2
        c1 = w / omega**2
        y0 = eta - c0
        y1 = eta_dot - c1
        elastic_d = y0 - 1j * (y1 + decay * y0) / safe_omega_d
        s = k + 1
        if any_rigid:
            poly[:, s, :, 0] = np.where(rigid, eta, c0)
            poly[:, s, :, 1] = np.where(rigid, eta_dot, c1)
            poly[:, s, :, 2] = np.where(rigid, v / 2, 0.0)
            poly[:, s, :, 3] = np.where(rigid, w / 6, 0.0)
            amplitude[:, s] = np.where(rigid, 0.0, elastic_d)
        else:
            poly[:, s, :, 0] = c0
            poly[:, s, :, 1] = c1
            amplitude[:, s] = elastic_d

    return ModalSegments(
        t_start=t_start,
        poly=poly,
        amplitude=amplitude,
        lam=lam,
        decay=decay,
        omega_d=omega_d,
        modes=system.modes,
        undamped=bool(zeta == 0.0 or np.all(rigid)),
    )
