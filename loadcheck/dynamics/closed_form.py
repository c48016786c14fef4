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
class SegmentTable:
    """Coefficients of q_r(τ) = Σ_j poly[j]·τ^j + Σ_i Re(osc[m][i]·e^{λ_i τ}) per segment.

    Rows r are coordinates (or any fixed combination of modes). Segment 0 is the rest
    before the first knot (all zero); segment s ≥ 1 starts at knot s − 1.

    ``t_start``: (n_cases, S); ``poly``: (n_cases, S, r, 4); ``osc``: (n_cases, S, 3, r,
    n_modes) complex for derivative orders 0, 1, 2 (osc[..., m, :, :] = λ^m·D·Φ_row);
    ``decay`` ζω and ``omega_d``: (n_cases, n_modes); ``undamped``: ζ = 0 everywhere.
    """

    t_start: FloatArray
    poly: FloatArray
    osc: ComplexArray
    decay: FloatArray
    omega_d: FloatArray
    undamped: bool

    @property
    def n_cases(self) -> int:
        return int(self.t_start.shape[0])

    @property
    def n_segments(self) -> int:
        return int(self.t_start.shape[1])

    def rows(self, weights: ArrayLike) -> SegmentTable:
        """Linear combinations of rows: weights (n_cases, r_new, r) or (r_new, r)."""
        w = np.asarray(weights, dtype=float)
        if w.ndim == 2:
            w = np.broadcast_to(w, (self.n_cases, *w.shape))
        poly = np.einsum("cnr,csrj->csnj", w, self.poly)
        osc = np.einsum("cnr,csmri->csmni", w, self.osc)
        return SegmentTable(self.t_start, poly, osc, self.decay, self.omega_d, self.undamped)

    def segment_of(self, times: FloatArray) -> NDArray[np.intp]:
        """Segment index of each time, times shape (n_cases, n_times)."""
        return np.sum(times[:, :, None] >= self.t_start[:, None, 1:], axis=2)

    def evaluate(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, orders: int = 2
    ) -> list[FloatArray]:
        """q, q̇, … up to ``orders`` at scattered points: case, segment, τ of equal shape.

        Returns arrays of shape (*tau.shape, r).
        """
        return evaluate_terms(
            self.poly[case, segment],
            self.osc[case, segment],
            self.decay[case][..., None, :],
            self.omega_d[case][..., None, :],
            tau[..., None],
            orders,
            self.undamped,
        )


def evaluate_terms(
    poly: FloatArray,
    osc: ComplexArray,
    decay: FloatArray,
    omega_d: FloatArray,
    tau: FloatArray,
    orders: int,
    undamped: bool,
) -> list[FloatArray]:
    """Σ_j poly_j τ^j + Σ_i Re(osc_i e^{λ_i τ}) and its derivatives, all broadcast.

    ``poly`` (..., r, 4), ``osc`` (..., 3, r, n_modes), ``decay``/``omega_d`` broadcastable
    to (..., r, n_modes), ``tau`` broadcastable to (..., r). Returns orders + 1 arrays
    (..., r); the mode axis is summed.
    """
    phase = omega_d * tau[..., None]
    cosine = np.cos(phase)
    sine = np.sin(phase)
    if not undamped:
        envelope = np.exp(-decay * tau[..., None])
        cosine = cosine * envelope
        sine = sine * envelope
    c0, c1, c2, c3 = poly[..., 0], poly[..., 1], poly[..., 2], poly[..., 3]
    polynomials = [
        c0 + tau * (c1 + tau * (c2 + tau * c3)),
        c1 + tau * (2 * c2 + tau * 3 * c3),
        2 * c2 + tau * 6 * c3,
    ]
    out = []
    for m in range(orders + 1):
        term = osc[..., m, :, :]
        oscillation = np.sum(term.real * cosine - term.imag * sine, axis=-1)
        out.append(polynomials[m] + oscillation)
    return out


def modal_segments(system: ModalSystem, load: ArrayLike, excitation: Excitation) -> SegmentTable:
    """Per-segment closed-form coefficients of every coordinate q = Φ·η (rows = DOFs)."""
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
    n_segments = n_knots + 1
    poly = np.zeros((n_cases, n_modes, n_segments, 4))
    amplitude = np.zeros((n_cases, n_modes, n_segments), dtype=complex)
    t_start = np.empty((n_cases, n_segments))
    t_start[:, 0] = excitation.t_knots[:, 0]
    t_start[:, 1:] = excitation.t_knots

    eta = np.zeros((n_cases, n_modes))
    eta_dot = np.zeros((n_cases, n_modes))
    for k in range(n_knots):
        if k > 0:
            length = (excitation.t_knots[:, k] - excitation.t_knots[:, k - 1])[:, None]
            previous = poly[:, :, k]
            growth = amplitude[:, :, k] * np.exp(lam * length)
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
        poly[:, :, s, 0] = np.where(rigid, eta, c0)
        poly[:, :, s, 1] = np.where(rigid, eta_dot, c1)
        poly[:, :, s, 2] = np.where(rigid, v / 2, 0.0)
        poly[:, :, s, 3] = np.where(rigid, w / 6, 0.0)
        amplitude[:, :, s] = np.where(rigid, 0.0, elastic_d)

    modes = system.modes  # (n_cases, n_dof, n_modes)
    coordinate_poly = np.einsum("cdi,cisj->csdj", modes, poly)
    powers = np.stack([np.ones_like(lam), lam, lam**2], axis=1)  # (c, 3, i)
    # osc[c, s, m, d, i] = Φ[c, d, i] · λ_i^m · D[c, i, s]
    osc = (
        modes[:, None, None, :, :]
        * (powers[:, None, :, :] * np.transpose(amplitude, (0, 2, 1))[:, :, None, :])[
            :, :, :, None, :
        ]
    )
    undamped = bool(zeta == 0.0 or np.all(rigid))
    return SegmentTable(t_start, coordinate_poly, osc, decay, omega_d, undamped)
