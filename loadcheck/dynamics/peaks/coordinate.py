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
    """

    t_start: FloatArray
    length: FloatArray
    poly: FloatArray
    osc: ComplexArray
    lam: ComplexArray
    undamped: bool
    degree: int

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
                       excitation_weight: FloatArray, window: FloatArray) -> Coordinate:
        """The coefficients of w·q(t) + c·s(t): ``weights`` w (n, n_dof) on the
        coordinates, ``excitation_weight`` c (n,) on the excitation s, given by its values
        and slopes at its knots (n, K) as `Excitation` stores them (the knots are the
        table's). On each segment c·s is a polynomial of degree ≤ 1, added to P.

        s may jump at a knot (a rectangular profile): the combination is then not
        continuous there, which the search assumes (it takes a segment's end value from
        the next one's start); search such a combination segment by segment
        (`loadcheck.dynamics.combination`)."""
        w = np.asarray(weights, dtype=float)  # (n, n_dof)
        weight = np.einsum("dmn,nd->mn", table.modes, w)  # Σ_d w_d·Φ_d,i, (M, n)
        n_modes, _, n_segments, n = table.poly.shape
        poly = np.zeros((4, n_segments - 1, n))
        for p in range(table.degree + 1):
            for i in range(n_modes):
                poly[p] += table.poly[i, p, 1:] * weight[i]
        c = np.asarray(excitation_weight, dtype=float)
        poly[0] += (excitation_values * c[:, None]).T
        poly[1] += (excitation_slopes * c[:, None]).T
        degree = max((p for p in range(1, 4) if np.any(poly[p] != 0)), default=0)
        t_start = np.ascontiguousarray(table.t_start[:, 1:].T)
        return cls(t_start=t_start, length=segment_lengths(t_start, window), poly=poly,
                   osc=table.amplitude[:, 1:] * weight[:, None, :], lam=table.lam,
                   undamped=table.undamped, degree=degree)

    def segments_apart(self, window: FloatArray) -> tuple[Coordinate, IndexArray,
                                                          IndexArray, FloatArray]:
        """Every segment that starts inside the window as a case of its own: (the
        one-segment coordinate, the case and the segment each came from, its window end).
        Each is then searched with its own ends (both one-sided limits at a knot)."""
        inside = self.t_start <= window[None, :]
        segment, case = np.nonzero(inside)
        end = self.t_start[segment, case] + self.length[segment, case]
        t_start = self.t_start[segment, case][None, :]
        return (Coordinate(
            t_start=t_start, length=(end - t_start[0])[None, :],
            poly=self.poly[:, segment, case][:, None, :],
            osc=self.osc[:, segment, case][:, None, :],
            lam=np.ascontiguousarray(self.lam[:, case]), undamped=self.undamped,
            degree=self.degree), case, segment, end)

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
