"""The one coordinate searched, in closed form per segment, and its evaluation anywhere."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics.closed_form import ModalSegments
from loadcheck.dynamics.excitation import FloatArray

ComplexArray = NDArray[np.complex128]
IndexArray = NDArray[np.intp]


@dataclass(frozen=True)
class Coordinate:
    """Closed-form coefficients of the one coordinate searched, per segment and case.

    q(τ) = Σ_p poly[p]·τ^p + Σ_i Re(osc[i]·e^{λ_i τ}) on segment s (the excitation's
    segments after the rest: s = table segment − 1), τ = t − t_s. ``t_start``,
    ``length`` (inside the window): (S, n); ``poly`` (4, S, n); ``osc`` (M, S, n) complex;
    ``lam`` (M, n); ``degree`` the highest power of τ in use. A pair (segment, case) is
    addressed flat as s·n + c, in ``flat_poly`` (4, S·n) and ``flat_osc`` (M, S·n).

    ``jumps``: q may jump at the knots (a combination with a rectangular profile's φ̈).
    Off, q is continuous and a segment's end value is the next segment's start. On, each
    segment is closed on its own form: its end value is its own left limit, and both
    one-sided limits at every knot inside the window are candidates for t_max
    (`loadcheck.dynamics.peaks.bounds.knot_and_end_values`).
    """

    t_start: FloatArray
    length: FloatArray
    poly: FloatArray
    osc: ComplexArray
    lam: ComplexArray
    undamped: bool
    degree: int
    jumps: bool = False

    @classmethod
    def of(cls, table: ModalSegments, dof: int, window: FloatArray) -> Coordinate:
        weight = table.modes[dof]  # Φ_dof,i, (M, n)
        n_modes, _, n_segments, n = table.poly.shape
        poly = np.zeros((4, n_segments - 1, n))
        degree = 0
        for p in range(table.degree + 1):
            column = poly[p]
            for i in range(n_modes):
                column += table.poly[i, p, 1:] * weight[i]
            if p and np.any(column != 0):
                degree = p
        t_start = np.ascontiguousarray(table.t_start[:, 1:].T)
        return cls(
            t_start=t_start,
            length=segment_lengths(t_start, window),
            poly=poly,
            osc=table.amplitude[:, 1:] * weight[:, None, :],
            lam=table.lam,
            undamped=table.undamped,
            degree=degree,
        )

    @classmethod
    def of_combination(cls, table: ModalSegments, weights: FloatArray,
                       excitation_values: FloatArray, excitation_slopes: FloatArray,
                       excitation_weight: FloatArray, window: FloatArray,
                       rate_weights: FloatArray | None = None) -> Coordinate:
        """The coefficients of w·q(t) + v·q̇(t) + c·s(t): ``weights`` w (n, n_dof) on the
        coordinates, ``rate_weights`` v (n, n_dof) on their rates (None: 0; the damping
        forces of `ModalSystem.damping_force_weights`), ``excitation_weight`` c (n,) on the
        excitation s, given by its values and slopes at its knots (n, K) as `Excitation`
        stores them (the knots are the table's). Mode i contributes (w·Φ)_i·η_i +
        (v·Φ)_i·η̇_i: its oscillation's amplitude times (w·Φ)_i + (v·Φ)_i·λ_i, its
        polynomial's derivative times (v·Φ)_i. On each segment c·s is a polynomial of
        degree ≤ 1, added to P.

        s may jump at a knot (a rectangular profile): where c ≠ 0 and s is discontinuous
        at a knot (beyond `JUMP_ROUNDING` of its largest value), ``jumps`` is set and the
        search takes both one-sided limits there."""
        w = np.asarray(weights, dtype=float)  # (n, n_dof)
        weight = np.einsum("dmn,nd->mn", table.modes, w)  # Σ_d w_d·Φ_d,i, (M, n)
        n_modes, _, n_segments, n = table.poly.shape
        poly = np.zeros((4, n_segments - 1, n))
        for p in range(table.degree + 1):
            for i in range(n_modes):
                poly[p] += table.poly[i, p, 1:] * weight[i]
        osc = table.amplitude[:, 1:] * weight[:, None, :]
        if rate_weights is not None:
            rate = np.einsum("dmn,nd->mn", table.modes, np.asarray(rate_weights, dtype=float))
            for p in range(table.degree):  # d/dτ of Σ_p poly·τ^p
                for i in range(n_modes):
                    poly[p] += (p + 1) * table.poly[i, p + 1, 1:] * rate[i]
            osc = osc + table.amplitude[:, 1:] * (rate * table.lam)[:, None, :]
        c = np.asarray(excitation_weight, dtype=float)
        poly[0] += (excitation_values * c[:, None]).T
        poly[1] += (excitation_slopes * c[:, None]).T
        degree = max((p for p in range(1, 4) if np.any(poly[p] != 0)), default=0)
        t_start = np.ascontiguousarray(table.t_start[:, 1:].T)
        jumps = bool(np.any((c != 0) & excitation_jumps(t_start.T, excitation_values,
                                                          excitation_slopes)))
        return cls(t_start=t_start, length=segment_lengths(t_start, window), poly=poly,
                   osc=osc, lam=table.lam,
                   undamped=table.undamped, degree=degree, jumps=jumps)

    def crest_time(self, case: IndexArray, segment: IndexArray, tau: FloatArray,
                   window: FloatArray) -> FloatArray:
        """t = t_s + τ of points (case, segment, τ) found by the search. With ``jumps`` a
        segment's end (τ = its length) is given the end's own time, min(next knot, t_end),
        so that both one-sided limits at a knot share one time exactly."""
        time = self.t_start[segment, case] + tau
        if not self.jumps:
            return time
        at_end = tau == self.length[segment, case]
        following = np.minimum(segment + 1, self.t_start.shape[0] - 1)
        stop = np.where(segment + 1 < self.t_start.shape[0],
                        np.minimum(self.t_start[following, case], window[case]), window[case])
        return np.where(at_end, stop, time)

    @property
    def n_cases(self) -> int:
        return int(self.t_start.shape[1])

    @property
    def n_modes(self) -> int:
        return int(self.osc.shape[0])

    @cached_property
    def omega(self) -> FloatArray:
        """ω_d = Im λ per mode and case, (M, n)."""
        return np.ascontiguousarray(self.lam.imag)

    @property
    def flat_poly(self) -> FloatArray:
        return self.poly.reshape(4, -1)

    @property
    def flat_osc(self) -> ComplexArray:
        return self.osc.reshape(self.n_modes, -1)

    def at(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, orders: int
    ) -> list[FloatArray]:
        """q, q̇, … up to ``orders`` (≤ 3) at scattered points (1-D arrays of equal size)."""
        pair = segment * self.n_cases + case
        c0, c1, c2, c3 = np.take(self.flat_poly, pair, axis=1)  # (take: ~4× a fancy index)
        polynomial = [
            lambda: c0 + tau * (c1 + tau * (c2 + tau * c3)),
            lambda: c1 + tau * (2 * c2 + tau * 3 * c3),
            lambda: 2 * c2 + tau * 6 * c3,
            lambda: 6 * c3,
        ]
        return [polynomial[m]() + part for m, part in enumerate(
            _oscillation(np.take(self.flat_osc, pair, axis=1), np.take(self.lam, case, axis=1),
                         tau, orders, self.undamped)
        )]


JUMP_ROUNDING = 1e-12
"""A knot where s changes by at most this fraction of the case's largest |s| (the rounding
of a ramp's end value) counts as continuous."""


def excitation_jumps(t_knots: FloatArray, values: FloatArray, slopes: FloatArray
                     ) -> NDArray[np.bool_]:
    """Per case (n,) whether s jumps at a knot after the first (s(t_k) against the
    previous segment's line at t_k, from knots, values, slopes (n, K))."""
    if values.shape[1] < 2:
        return np.zeros(values.shape[0], dtype=bool)
    reached = values[:, :-1] + slopes[:, :-1] * np.diff(t_knots, axis=1)
    scale = np.max(np.abs(values), axis=1, initial=0.0)
    return np.any(np.abs(values[:, 1:] - reached) > JUMP_ROUNDING * scale[:, None], axis=1)


def segment_lengths(t_start: FloatArray, window: FloatArray) -> FloatArray:
    """Length of each segment inside [0, t_end], (S, n) from segment starts (S, n)."""
    ends = np.empty_like(t_start)
    ends[:-1] = np.minimum(t_start[1:], window)
    ends[-1] = window
    return np.maximum(ends - np.minimum(t_start, window), 0.0)


def _oscillation(
    amplitude: ComplexArray, lam: ComplexArray, tau: FloatArray, orders: int, undamped: bool
) -> list[FloatArray]:
    """Σ_i Re(λ_i^m·G_i·e^{λ_i τ}) for m = 0 … orders, from (M, N) arrays.

    Undamped (λ = iω): with F = G·e^{iωτ} the sums are Re F, −ω·Im F, −ω²·Re F, ω³·Im F,
    so one cosine and one sine per mode and point, no complex exponential.
    """
    if not undamped:
        z = amplitude * np.exp(lam * tau)
        out = [mode_sum(z.real)]
        for _ in range(orders):
            z = z * lam
            out.append(mode_sum(z.real))
        return out
    omega = lam.imag
    phase = omega * tau
    cosine, sine = np.cos(phase), np.sin(phase)
    real = amplitude.real * cosine - amplitude.imag * sine
    if orders == 0:
        return [mode_sum(real)]
    imag = amplitude.real * sine + amplitude.imag * cosine
    return undamped_orders(real, imag, omega, orders)


def undamped_orders(
    real: FloatArray, imag: FloatArray, omega: FloatArray, orders: int
) -> list[FloatArray]:
    """Σ_i Re(λ_i^m·F_i) for λ = iω, m = 0 … orders, from Re F and Im F (M, N)."""
    out = [mode_sum(real)]
    if orders >= 1:
        weighted = omega * imag
        out.append(-mode_sum(weighted))
    if orders >= 2:
        weighted_real = omega * omega * real
        out.append(-mode_sum(weighted_real))
    if orders >= 3:
        out.append(mode_sum(omega * omega * weighted))
    return out


def mode_sum(x: NDArray) -> NDArray:
    """Sum over the first (short) axis by adding slices: far faster than a reduction."""
    out = x[0].copy()
    for part in x[1:]:
        out += part
    return out
