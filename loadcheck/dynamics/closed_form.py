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

Arrays are laid out modes first and cases last ((M, …, n)): numpy's elementwise loops
then run over the long case axis, not over the two or three modes.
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
    """Modal coefficients η_i(τ) = Σ_j poly[i, j]·τ^j + Re(amplitude[i]·e^{λ_i τ}) per segment.

    Segment 0 is the rest before the first knot (all zero); segment s ≥ 1 starts at knot
    s − 1. ``t_start``: (n_cases, S); ``poly``: (n_modes, 4, S, n_cases); ``amplitude``:
    (n_modes, S, n_cases) complex; ``lam`` λ, ``decay`` ζω, ``omega_d``: (n_modes,
    n_cases); ``modes`` Φ: (n_dof, n_modes, n_cases), q = Φ·η; ``degree`` the highest
    power of τ in ``poly`` (3 with rigid-body modes, 1 with ramps, else 0).
    """

    t_start: FloatArray
    poly: FloatArray
    amplitude: ComplexArray
    lam: ComplexArray
    decay: FloatArray
    omega_d: FloatArray
    modes: FloatArray
    undamped: bool
    degree: int

    @property
    def n_cases(self) -> int:
        return int(self.t_start.shape[0])

    @property
    def n_dof(self) -> int:
        return int(self.modes.shape[0])

    @property
    def n_modes(self) -> int:
        return int(self.modes.shape[1])

    def segment_of(self, times: FloatArray) -> NDArray[np.intp]:
        """Segment index of each time, times shape (n_cases, n_times)."""
        return np.sum(times[:, :, None] >= self.t_start[:, None, 1:], axis=2)

    def modal(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, orders: int = 1
    ) -> list[FloatArray]:
        """η, η̇, … up to ``orders`` (≤ 3) of every mode: arrays (n_modes, ...)."""
        poly = self.poly[:, :, segment, case]  # (M, 4, ...)
        lam = np.take(self.lam, case, axis=1)
        growth = self.amplitude[:, segment, case] * np.exp(lam * tau)
        c0, c1, c2, c3 = poly[:, 0], poly[:, 1], poly[:, 2], poly[:, 3]
        out = [c0 + tau * (c1 + tau * (c2 + tau * c3)) + growth.real]
        polynomial = (
            lambda: c1 + tau * (2 * c2 + tau * 3 * c3),
            lambda: 2 * c2 + tau * 6 * c3,
            lambda: 6 * c3,
        )
        for order in range(orders):
            growth = growth * lam
            out.append(polynomial[order]() + growth.real)
        return out

    def evaluate(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, orders: int = 1
    ) -> list[FloatArray]:
        """q, q̇, … up to ``orders`` (≤ 3) of every DOF at scattered points.

        ``case``, ``segment``, ``tau`` of equal shape (...); returns arrays (..., n_dof).
        """
        case, segment, tau = np.broadcast_arrays(case, segment, np.asarray(tau, dtype=float))
        modes = self.modes[:, :, case]  # (dof, M, ...)
        out = []
        for eta in self.modal(case, segment, tau, orders):
            q = modes[:, 0] * eta[0]  # q = Φ·η, mode by mode
            for i in range(1, self.n_modes):
                q += modes[:, i] * eta[i]
            out.append(np.moveaxis(q, 0, -1))
        return out


def modal_segments(system: ModalSystem, load: ArrayLike, excitation: Excitation) -> ModalSegments:
    """Per-segment closed-form modal coefficients for a batch (system or excitation may be 1).

    The particular parts c0, c1 of all segments at once; then the state (η, η̇) is carried
    from knot to knot (one complex exponential per mode and segment) to fix D.
    """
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
    p = system.participation(np.broadcast_to(np.atleast_2d(b), (n_cases, system.n_dof))).T

    zeta = system.damping_ratio
    rigid = np.ascontiguousarray(system.rigid.T)  # (M, n)
    any_rigid = bool(np.any(rigid))
    omega = np.sqrt(system.omega_squared.T)
    if any_rigid:
        omega = np.where(rigid, 1.0, omega)  # 1.0: placeholder, the rigid modes are apart
    decay = zeta * omega
    omega_d = omega * np.sqrt(1.0 - zeta**2)
    if any_rigid:
        decay = np.where(rigid, 0.0, decay)
        omega_d = np.where(rigid, 0.0, omega_d)
    lam = -decay + 1j * omega_d
    inverse_omega_d = 1.0 / np.where(omega_d > 0, omega_d, 1.0)
    inverse_square = 1.0 / omega**2

    n_modes = system.n_dof
    n_knots = excitation.n_knots
    knots = excitation.t_knots.T  # (K, n)
    ramps = bool(np.any(excitation.slopes != 0))
    v = p[:, None, :] * excitation.values.T  # modal load at each knot, (M, K, n)
    c0 = v * inverse_square[:, None, :]
    if ramps:
        w = p[:, None, :] * excitation.slopes.T
        c1 = w * inverse_square[:, None, :]
        if zeta:
            c0 -= (2 * zeta) * c1 / omega[:, None, :]
    lengths = knots[1:] - knots[:-1]  # (K − 1, n)
    rotation = np.exp(lam[:, None, :] * lengths)  # e^{λL} over each segment, (M, K − 1, n)

    poly = np.zeros((n_modes, 4, n_knots + 1, n_cases))
    amplitude = np.zeros((n_modes, n_knots + 1, n_cases), dtype=complex)
    t_start = np.empty((n_cases, n_knots + 1))
    t_start[:, 0] = excitation.t_knots[:, 0]
    t_start[:, 1:] = excitation.t_knots
    poly[:, 0, 1:] = c0
    if ramps:
        poly[:, 1, 1:] = c1
    if any_rigid:
        poly[:, 2, 1:] = np.where(rigid[:, None, :], v / 2, 0.0)
        if ramps:
            poly[:, 3, 1:] = np.where(rigid[:, None, :], w / 6, 0.0)

    eta = np.zeros((n_modes, n_cases))
    eta_dot = np.zeros((n_modes, n_cases))
    for k in range(n_knots):
        if k > 0:
            length = lengths[k - 1]
            growth = amplitude[:, k] * rotation[:, k - 1]
            previous = poly[:, :, k]
            eta = previous[:, 0] + growth.real
            eta_dot = (lam * growth).real
            if ramps or any_rigid:
                eta += length * previous[:, 1]
                eta_dot += previous[:, 1]
            if any_rigid:
                eta += length**2 * (previous[:, 2] + length * previous[:, 3])
                eta_dot += length * (2 * previous[:, 2] + length * 3 * previous[:, 3])
        y0 = eta - c0[:, k]
        y1 = eta_dot - c1[:, k] if ramps else eta_dot
        target = amplitude[:, k + 1]
        # one complex assignment (setting .real and .imag of the strided view is slower)
        target[...] = y0 - 1j * ((y1 + decay * y0) * inverse_omega_d)
        if any_rigid:
            target[rigid] = 0.0
            poly[:, 0, k + 1] = np.where(rigid, eta, c0[:, k])
            poly[:, 1, k + 1] = np.where(rigid, eta_dot, c1[:, k] if ramps else 0.0)

    return ModalSegments(
        t_start=t_start,
        poly=poly,
        amplitude=amplitude,
        lam=lam,
        decay=decay,
        omega_d=omega_d,
        modes=np.ascontiguousarray(np.moveaxis(system.modes, 0, -1)),
        undamped=bool(zeta == 0.0 or np.all(rigid)),
        degree=3 if any_rigid else (1 if ramps else 0),
    )
