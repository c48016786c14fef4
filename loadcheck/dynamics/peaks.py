"""Global maximum of |q_k(t)| over a window, exact to rounding, for a batch of cases.

Sampling alone would miss the top of a peak by up to ½·|q̈|·(h/2)²; here sampling only
brackets, and every bracket that could hold the maximum is refined with the analytic
derivatives. On a segment of the excitation q_k(τ) = P(τ) + Σ_i Re(G_i·e^{λ_i τ}) (P a
polynomial of degree ≤ 3, G_i the modal amplitudes seen by coordinate k, `closed_form`).

0. Free lower bounds: q at every knot (the start values of the segments need no
   trigonometry) and at the window's end. A segment whose bound on |q| (|P| plus Σ|G_i|,
   envelopes ≤ 1) cannot reach the best value found so far is skipped, rigorously.
   Undamped segments with one oscillating mode and a constant P are solved outright:
   |q| = |c0 + a·cos(ωτ + φ)| peaks at |c0| + a where cos(ωτ + φ) = sign(c0), or at the
   opposite crest or an end (the FEM 1.001 rope force: no search at all).
1. Every other segment gets a grid τ_j = j·h (j·h < L) and its end τ = L, with a step h of
   1/`POINTS_PER_PERIOD` of the fastest mode's period: first the segment with the largest
   bound of each case, refined to its crests (steps 2–3), then the others that can still
   matter. The grid values are one matrix product: writing j = a·B + b (B = `BLOCK`),
   q_j = Σ_k A[a, k]·S[k, b] with A the block coefficients (Re and Im of G_i·e^{λ_i a B h},
   P Taylor-shifted to a·B·h) and S the short table (Re and −Im of e^{λ_i b h}, (b·h)^p),
   both built by repeated multiplication from one complex exponential per mode — no
   trigonometric function per point. Cases of one decomposed system (`ModalSystem.source`,
   a t_B sweep) share S and the block phasors; then one product per table serves all
   their rows.
2. With rigorous bounds M2 ≥ |q̈| and M3 ≥ |q⃛| on the segment (from the closed-form
   amplitudes), an interval of width w can hold a value above its endpoints by at most
   M2·w²/8, and none above the degree-2 Taylor polynomial from either end over its half
   plus M3·(w/2)³/6 (q̇, q̈ at the ends from the same tables); intervals that cannot
   reach the best value are dropped.
3. A remaining interval holds at most one zero of q̇ if q̈ cannot vanish there (q̈ of
   one sign at both ends with |q̈(a)| + |q̈(b)| > M3·w), or if |q̇| at both ends exceeds
   M3·w²/2 (q̇ deviates from its chord by at most M3·w²/8, so its zero is simple). If
   q̇ changes sign, a safeguarded Halley iteration on q̇ = 0 (q̈, q⃛ as derivatives,
   bisection as the fallback) from the root of the cubic Hermite interpolant of q̇
   finds that zero to machine precision, in two evaluations as a rule. Intervals that
   pass neither test are subdivided and tested again.

Ties: in undamped free vibration equal crests recur (exactly, for one mode), so the
crest reported is the EARLIEST whose |q| is within `TIE_TOLERANCE` (relative) of the
global maximum; every pruning test above keeps what could come within that tolerance.
t_max is then stable under rounding-level changes of the input, and the value reported is
the global maximum to `TIE_TOLERANCE` (exactly it unless two crests are that close).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from loadcheck.dynamics.closed_form import ModalSegments, modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem

ComplexArray = NDArray[np.complex128]
IndexArray = NDArray[np.intp]

TIE_TOLERANCE = 1e-9
"""Crests within this fraction of the global maximum count as equal: the earliest wins."""

POINTS_PER_PERIOD = 8
"""Grid points per period of the fastest mode (only for bracketing, not for accuracy)."""

BLOCK = 16
"""B: grid points per row of the matrix product (the length of the short table)."""

SUBDIVISIONS = 8
"""Into how many parts an ambiguous interval is split per round."""

MAX_ROUNDS = 12
"""Subdivision rounds at most (each divides the width by `SUBDIVISIONS`)."""

NEWTON_ITERATIONS = 60
"""Safeguarded Halley steps at most per bracket (converges in two or three)."""

NEWTON_STEP_TOLERANCE = 1e-4
"""The iteration stops after a step below this fraction of the bracket (cubic
convergence: the error left is of order (ωh)²·1e-12·h, in the value below 1e-20)."""

FLAT_TOLERANCE = 1e-10
"""An ambiguous interval that cannot rise more than this fraction of the best value above
its ends is settled by its ends (far inside the 1e-9 accuracy of the maximum)."""

ROUNDING = 1e-12
"""Slack, relative to a segment's bound on |q|, for the rounding of grid values."""

CHUNK_POINTS = 200_000
"""Grid points evaluated at once (cases × points), to bound memory."""

PADDING = 2.0
"""Cases of a chunk have at most this ratio of grid rows (each is padded to the longest)."""

GROUP_ROWS = 512
"""Rows per shared table, on average, from which one matrix product per table beats a
batched product (numpy's per-case overhead against a Python loop over the tables)."""

_KEEP = 1.0 - TIE_TOLERANCE - ROUNDING
"""Fraction of the best value that a candidate must be able to reach to be kept."""


@dataclass(frozen=True)
class Peak:
    """Global maximum of |q_dof(t)| over [0, t_end] per case.

    ``t_max`` (n_cases,) the earliest crest within `TIE_TOLERANCE` of the maximum;
    ``q``, ``q_dot`` (n_cases, n) every coordinate at t_max; ``value`` (n_cases,) =
    q_dof(t_max), signed.
    """

    t_max: FloatArray
    q: FloatArray
    q_dot: FloatArray
    value: FloatArray


@dataclass(frozen=True)
class _Row:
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
    def of(cls, table: ModalSegments, dof: int, window: FloatArray) -> _Row:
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
            length=_segment_lengths(t_start, window),
            poly=poly,
            osc=table.amplitude[:, 1:] * weight[:, None, :],
            lam=table.lam,
            undamped=table.undamped,
            degree=degree,
        )

    @property
    def n_cases(self) -> int:
        return int(self.t_start.shape[1])

    @property
    def n_segments(self) -> int:
        return int(self.t_start.shape[0])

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
        c0, c1, c2, c3 = self.flat_poly[:, pair]
        polynomial = [
            lambda: c0 + tau * (c1 + tau * (c2 + tau * c3)),
            lambda: c1 + tau * (2 * c2 + tau * 3 * c3),
            lambda: 2 * c2 + tau * 6 * c3,
            lambda: 6 * c3,
        ]
        return [polynomial[m]() + part for m, part in enumerate(
            _oscillation(self.flat_osc[:, pair], self.lam[:, case], tau, orders, self.undamped)
        )]


def _oscillation(
    amplitude: ComplexArray, lam: ComplexArray, tau: FloatArray, orders: int, undamped: bool
) -> list[FloatArray]:
    """Σ_i Re(λ_i^m·G_i·e^{λ_i τ}) for m = 0 … orders, from (M, N) arrays.

    Undamped (λ = iω): with F = G·e^{iωτ} the sums are Re F, −ω·Im F, −ω²·Re F, ω³·Im F,
    so one cosine and one sine per mode and point, no complex exponential.
    """
    if not undamped:
        z = amplitude * np.exp(lam * tau)
        out = [_mode_sum(z.real)]
        for _ in range(orders):
            z = z * lam
            out.append(_mode_sum(z.real))
        return out
    omega = lam.imag
    phase = omega * tau
    cosine, sine = np.cos(phase), np.sin(phase)
    real = amplitude.real * cosine - amplitude.imag * sine
    if orders == 0:
        return [_mode_sum(real)]
    imag = amplitude.real * sine + amplitude.imag * cosine
    return _undamped_orders(real, imag, omega, orders)


def _undamped_orders(
    real: FloatArray, imag: FloatArray, omega: FloatArray, orders: int
) -> list[FloatArray]:
    """Σ_i Re(λ_i^m·F_i) for λ = iω, m = 0 … orders, from Re F and Im F (M, N)."""
    out = [_mode_sum(real)]
    if orders >= 1:
        weighted = omega * imag
        out.append(-_mode_sum(weighted))
    if orders >= 2:
        weighted_real = omega * omega * real
        out.append(-_mode_sum(weighted_real))
    if orders >= 3:
        out.append(_mode_sum(omega * omega * weighted))
    return out


def _mode_sum(x: NDArray) -> NDArray:
    """Sum over the first (short) axis by adding slices: far faster than a reduction."""
    out = x[0].copy()
    for part in x[1:]:
        out += part
    return out


@dataclass
class _Search:
    """The running best value per case (for pruning) and the crests found so far."""

    best: FloatArray
    best_segment: IndexArray
    best_tau: FloatArray
    crests: list[tuple[IndexArray, IndexArray, FloatArray, FloatArray]] = field(
        default_factory=list
    )
    ambiguous: list[tuple[NDArray, ...]] = field(default_factory=list)
    brackets: list[tuple[NDArray, ...]] = field(default_factory=list)

    def offer(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """Raise the best values by true values |q| at (case, segment, τ)."""
        top = self.best.copy()
        np.maximum.at(top, case, magnitude)
        wins = (magnitude == top[case]) & (magnitude > self.best[case])
        self.best_segment[case[wins]] = segment[wins]
        self.best_tau[case[wins]] = tau[wins]
        self.best = top

    def offer_distinct(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """`offer` for cases that occur once each."""
        wins = magnitude > self.best[case]
        self.best_segment[case[wins]] = segment[wins]
        self.best_tau[case[wins]] = tau[wins]
        self.best[case[wins]] = magnitude[wins]

    def crest(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """Record local maxima of |q| (or the window's end): candidates for t_max."""
        self.offer(case, segment, tau, magnitude)
        self.crests.append((case, segment, tau, magnitude))

    def limit(self, case: IndexArray | slice) -> FloatArray:
        """What a candidate of these cases must be able to reach to be kept."""
        return self.best[case] * _KEEP


@dataclass(frozen=True)
class _Tables:
    """Phasor tables of the grid, shared by the cases of one system and step.

    ``group`` (n_cases,) the table of each case; ``short`` (M, B, G) e^{λ b h};
    ``long`` (M, A, G) e^{λ a B h}; ``right`` (G, K, B) the right factor of the grid's
    matrix product: Re e^{λ_i b h}, −Im e^{λ_i b h} and (b·h)^p.
    """

    group: IndexArray
    short: ComplexArray
    long: ComplexArray
    right: FloatArray

    @classmethod
    def of(
        cls, row: _Row, step: FloatArray, source: IndexArray | None, n_blocks: int
    ) -> _Tables:
        n = row.n_cases
        if source is None:
            group, first = np.arange(n), np.arange(n)
        else:  # cases of one decomposed system and one step share their tables
            order = np.lexsort((step, source))
            new = np.ones(n, dtype=bool)
            new[1:] = (source[order][1:] != source[order][:-1]) | (
                step[order][1:] != step[order][:-1]
            )
            group = np.empty(n, dtype=np.intp)
            group[order] = np.cumsum(new) - 1
            first = order[new]
        lam, h = row.lam[:, first], step[first]
        short = _powers(np.exp(lam * h), BLOCK)
        long = _powers(np.exp(lam * (h * BLOCK)), max(n_blocks, 1))
        n_modes = row.n_modes
        right = np.empty((first.size, 2 * n_modes + row.degree + 1, BLOCK))
        for i in range(n_modes):
            right[:, i] = short[i].real.T
            right[:, n_modes + i] = -short[i].imag.T
        sigma = np.arange(BLOCK) * h[:, None]
        for p in range(row.degree + 1):
            right[:, 2 * n_modes + p] = sigma**p
        return cls(group=group, short=short, long=long, right=right)


def peak_abs(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, dof: int, t_end: ArrayLike
) -> Peak:
    """Global max of |q_dof(t)| over [0, t_end] per case, from rest at t = 0.

    Exact closed form with analytic refinement (module docstring); the value is correct
    to rounding, far inside 1e-9 relative; of crests within `TIE_TOLERANCE` of each
    other the earliest is reported. Knots must not be negative.
    """
    table = modal_segments(system, load, excitation)
    n_cases = table.n_cases
    n_dof = table.n_dof
    if not 0 <= dof < n_dof:
        raise ValueError(f"dof {dof} is not a coordinate of a {n_dof}-DOF system")
    if np.any(table.t_start < 0):
        raise ValueError("excitation knots must not be negative (the window starts at 0)")
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n_cases,)).copy()
    if np.any(~np.isfinite(window)) or np.any(window <= 0):
        raise ValueError("the end of the window t_end must be positive and finite")
    source = np.zeros(n_cases, dtype=np.intp) if system.n_cases == 1 else system.source
    row = _Row.of(table, dof, window)
    search = _Search(np.zeros(n_cases), np.full(n_cases, -1, dtype=np.intp), np.zeros(n_cases))

    start_values, end_values = _knot_and_end_values(row, window, search)
    bound, curvature, third = _bounds(row)
    analytic = _single_mode_segments(row)
    if np.any(analytic):
        _solve_single_mode(row, analytic, start_values, end_values, search)
    step = _target_step(row, window)
    counts = np.ceil(row.length / step).astype(np.intp)  # j·h < L; 0 for L = 0
    gridded = (counts > 0) & ~analytic
    blocks = -(-counts // BLOCK)
    tables = _Tables.of(row, step, source, int(np.max(blocks[gridded], initial=0)))
    grid = _Grid(row, tables, step, counts, bound, curvature, third, end_values)

    # the most promising segment of each case first, refined to its crests (a high best
    # value prunes the most), then the rest that can still matter
    score = np.where(gridded, bound, -np.inf)
    first = np.zeros_like(gridded)
    first[np.argmax(score, axis=0), np.arange(n_cases)] = True
    for selection in (first & gridded, ~first & gridded):
        selection &= bound > search.limit(slice(None))
        grid.sample(np.where(selection, blocks, 0), search)
        ambiguous = _concat(search.ambiguous, 4)
        for _ in range(MAX_ROUNDS):
            if ambiguous[0].size == 0:
                break
            ambiguous = _subdivide(row, ambiguous, curvature, third, search)
        _refine_roots(row, _concat(search.brackets, 9), search)
        search.ambiguous, search.brackets = [], []

    case = np.arange(n_cases)
    segment, tau = _earliest_top_crest(row, search)
    rest = segment < 0  # nothing but rest in the window: q = 0 throughout
    t_max = np.where(rest, 0.0, row.t_start[np.maximum(segment, 0), case] + tau)
    q, q_dot = table.evaluate(case, segment + 1, np.where(rest, 0.0, tau), orders=1)
    return Peak(t_max=t_max, q=q, q_dot=q_dot, value=q[:, dof])


def _segment_lengths(t_start: FloatArray, window: FloatArray) -> FloatArray:
    """Length of each segment inside [0, t_end], (S, n) from segment starts (S, n)."""
    ends = np.empty_like(t_start)
    ends[:-1] = np.minimum(t_start[1:], window)
    ends[-1] = window
    return np.maximum(ends - np.minimum(t_start, window), 0.0)


def _knot_and_end_values(
    row: _Row, window: FloatArray, search: _Search
) -> tuple[FloatArray, FloatArray]:
    """q at the start and at the end (inside the window) of every segment, (S, n) each.

    Start values are P(0) + Σ Re(G_i): no trigonometry. A segment's end is the next one's
    start (q is continuous), except for the segment the window ends in, evaluated there:
    that point is a candidate for t_max (a maximum at the edge of the window). All are
    true values of q and raise the best values.
    """
    n = row.n_cases
    case = np.arange(n)
    start = row.poly[0] + _mode_sum(row.osc.real)
    inside = row.t_start <= window
    last = np.count_nonzero(inside, axis=0) - 1  # the segment holding t_end (−1: rest)
    held = last >= 0
    end = np.zeros_like(start)
    end[:-1] = start[1:]
    c, s = case[held], last[held]
    tau_end = window[held] - row.t_start[s, c]
    at_end = row.at(c, s, tau_end, 0)[0]
    end[s, c] = at_end
    magnitude = np.where(inside, np.abs(start), 0.0)
    top = np.argmax(magnitude, axis=0)
    search.offer_distinct(case, top, np.zeros(n), magnitude[top, case])
    search.crest(c, s, tau_end, np.abs(at_end))
    return start, end


def _bounds(row: _Row) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Bounds on |q|, |q̈| and |q⃛| over each segment, (S, n) each."""
    poly = row.poly
    lengths = row.length
    amplitude = np.abs(row.osc)  # (M, S, n)
    omega = np.abs(row.lam)[:, None, :]
    magnitude = np.abs(poly[0]) + _mode_sum(amplitude)
    second = amplitude * omega**2
    curvature = _mode_sum(second)
    third = _mode_sum(second * omega)
    if row.degree:
        absolute = np.abs(poly)
        magnitude += lengths * (absolute[1] + lengths * (absolute[2] + lengths * absolute[3]))
        curvature += np.maximum(np.abs(2 * poly[2]), np.abs(2 * poly[2] + 6 * poly[3] * lengths))
        third += 6 * absolute[3]
    slack = 1 + 1e-12
    return magnitude * slack, curvature * slack, third * slack


def _single_mode_segments(row: _Row) -> NDArray[np.bool_]:
    """Segments solved in closed form: undamped, constant P, at most one mode in q."""
    if not row.undamped:
        return np.zeros(row.length.shape, dtype=bool)
    few_modes = _mode_sum((row.osc != 0).astype(np.intp)) <= 1
    if row.degree:
        few_modes &= (row.poly[1] == 0) & (row.poly[2] == 0) & (row.poly[3] == 0)
    return few_modes & (row.length > 0)


def _solve_single_mode(
    row: _Row,
    analytic: NDArray[np.bool_],
    start_values: FloatArray,
    end_values: FloatArray,
    search: _Search,
) -> None:
    """Exact maxima of |c0 + a·cos(ωτ + φ)| on [0, L]: crests where cos = ±1, else ends.

    The first crest of each kind after τ = 0 is the earliest of its (equal) repetitions.
    An end is offered as a value (it is a knot, the neighbour segment holds its crest,
    or the window's end, already a candidate).
    """
    segment, case = np.nonzero(analytic)
    c0 = row.poly[0, segment, case]
    osc = row.osc[:, segment, case]  # (M, m), one nonzero entry at most
    mode = np.argmax(np.abs(osc), axis=0)
    g = osc[mode, np.arange(case.size)]
    amplitude = np.abs(g)
    phase = np.angle(g)
    omega = row.lam[mode, case].imag
    length = row.length[segment, case]
    oscillates = (amplitude > 0) & (omega > 0)
    safe_omega = np.where(oscillates, omega, 1.0)
    two_pi = 2 * np.pi
    for target, height in (
        (np.where(c0 < 0, np.pi, 0.0), np.abs(c0) + amplitude),  # cos = sign(c0)
        (np.where(c0 < 0, 0.0, np.pi), np.abs(np.abs(c0) - amplitude)),  # the other crest
    ):
        angle = np.mod(target - phase, two_pi)
        angle = np.where(angle > two_pi * (1 - 1e-13), 0.0, angle)
        tau = angle / safe_omega
        if np.any(c0 == 0):  # both crests are equal when c0 = 0: the first of the two
            other = np.mod(target + np.pi - phase, two_pi)
            other = np.where(other > two_pi * (1 - 1e-13), 0.0, other) / safe_omega
            tau = np.where(c0 == 0, np.minimum(tau, other), tau)
        hit = oscillates & (tau <= length)
        search.crest(case[hit], segment[hit], tau[hit], height[hit])
    search.offer(case, segment, np.zeros(case.size), np.abs(start_values[segment, case]))
    search.offer(case, segment, length, np.abs(end_values[segment, case]))


def _target_step(row: _Row, window: FloatArray) -> FloatArray:
    """Grid step per case: `POINTS_PER_PERIOD` per period of the fastest mode."""
    omega = np.max(np.abs(row.lam), axis=0)
    by_period = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    return np.minimum(by_period / POINTS_PER_PERIOD, window / 16)


def _powers(base: ComplexArray, count: int) -> ComplexArray:
    """base^j for j < count: (M, count, G) from base (M, G), by repeated doubling.

    e^{λ(j+k)s} = e^{λjs}·e^{λks}: rounding grows with log2(count) only. The grid values
    serve the bracketing (with `ROUNDING` slack); every value reported is evaluated afresh.
    """
    out = np.empty((base.shape[0], count, base.shape[1]), dtype=complex)
    out[:, 0] = 1.0
    filled = 1
    power = base
    while filled < count:
        n = min(filled, count - filled)
        np.multiply(out[:, :n], power[:, None, :], out=out[:, filled:filled + n])
        filled += n
        power = power * power
    return out


@dataclass(frozen=True)
class _Grid:
    """The grids of step 1 (module docstring) and their screening, chunk by chunk."""

    row: _Row
    tables: _Tables
    step: FloatArray
    counts: IndexArray
    bound: FloatArray
    curvature: FloatArray
    third: FloatArray
    end_values: FloatArray

    def sample(self, blocks: IndexArray, search: _Search) -> None:
        """Grid the (segment, case) pairs with blocks > 0; raise the best, screen intervals."""
        rows = _mode_sum(blocks)
        cases = np.nonzero(rows)[0]
        if cases.size == 0:
            return
        order = cases[np.argsort(rows[cases], kind="stable")]
        sorted_rows = rows[order]
        total = np.cumsum(sorted_rows) * BLOCK
        start = 0
        while start < order.size:
            # at most CHUNK_POINTS points, and rows within PADDING of the chunk's first
            before = total[start] - sorted_rows[start] * BLOCK
            stop = min(int(np.searchsorted(total, before + CHUNK_POINTS, side="right")),
                       int(np.searchsorted(sorted_rows, sorted_rows[start] * PADDING,
                                           side="right")))
            chunk = order[start:max(stop, start + 1)]
            chunk = chunk[np.argsort(self.tables.group[chunk], kind="stable")]
            self._chunk(chunk, np.ascontiguousarray(blocks[:, chunk].T), search)
            start = max(stop, start + 1)

    def _chunk(self, chunk: IndexArray, blocks: IndexArray, search: _Search) -> None:
        """Evaluate the grid of a chunk of cases as one batched matrix product, then screen.

        ``blocks`` (n_chunk, S). Rows of the product are (segment, block) of a case, padded
        to the chunk's longest case; grid point j = a·B + b of a segment is row a, column b.
        """
        row, tables = self.row, self.tables
        n_chunk, n_cases, n_modes = chunk.size, row.n_cases, row.n_modes
        h = self.step[chunk]
        position, segment = np.nonzero(blocks)  # the pairs, ordered by case and segment
        case = chunk[position]
        pair = segment * n_cases + case
        pair_blocks = blocks[position, segment]
        count = self.counts.reshape(-1)[pair]
        n_rows = int(pair_blocks.sum())
        pair_first_row = np.cumsum(pair_blocks) - pair_blocks
        pair_of_row = np.repeat(np.arange(pair.size), pair_blocks)
        block_of_row = np.arange(n_rows) - pair_first_row[pair_of_row]
        case_rows = blocks.sum(axis=1)
        width = int(case_rows.max())
        row_position = position[pair_of_row]
        slot = np.arange(n_rows) - (np.cumsum(case_rows) - case_rows)[row_position]
        cell = row_position * width + slot  # the row's place in the padded product
        group = tables.group[chunk]
        row_group = group[row_position]

        # left factor: per row Re and Im of G·e^{λ a B h}, and P Taylor-shifted to a·B·h
        n_groups = tables.long.shape[2]
        amplitude = np.take(row.flat_osc, pair[pair_of_row], axis=1) * np.take(
            tables.long.reshape(n_modes, -1), block_of_row * n_groups + row_group, axis=1)
        degree = row.degree
        k_width = 2 * n_modes + degree + 1
        left = np.zeros((n_chunk * width, k_width))
        for i in range(n_modes):
            left[cell, i] = amplitude[i].real
            left[cell, n_modes + i] = amplitude[i].imag
        if degree == 0:
            left[cell, 2 * n_modes] = row.flat_poly[0, pair][pair_of_row]
        else:
            poly = np.take(row.flat_poly, pair, axis=1)[:, pair_of_row]  # (4, rows)
            origin = block_of_row * (BLOCK * h[row_position])
            shifted = _taylor_shift(poly, origin)
            for p in range(degree + 1):
                left[cell, 2 * n_modes + p] = shifted[p]
        magnitude = _product(left.reshape(n_chunk, width, k_width), tables.right, group)
        np.abs(magnitude, out=magnitude)  # |q| on the grid, (n_chunk, width, B)
        flat = magnitude.reshape(-1)

        # mask the points past a segment's end and the padding rows
        valid = np.minimum(count[pair_of_row] - block_of_row * BLOCK, BLOCK)
        partial = np.nonzero(valid < BLOCK)[0]
        tails = magnitude.reshape(-1, BLOCK)[cell[partial]]
        np.copyto(tails, -np.inf, where=np.arange(BLOCK)[None, :] >= valid[partial][:, None])
        magnitude.reshape(-1, BLOCK)[cell[partial]] = tails
        if n_rows < n_chunk * width:
            padding = np.ones(n_chunk * width, dtype=bool)
            padding[cell] = False
            magnitude.reshape(-1, BLOCK)[padding] = -np.inf
        row_id = np.zeros(n_chunk * width, dtype=np.intp)
        row_id[cell] = np.arange(n_rows)

        # the best grid value of each case
        top = np.argmax(magnitude.reshape(n_chunk, width * BLOCK), axis=1)
        top_flat = np.arange(n_chunk) * (width * BLOCK) + top
        top_row = row_id[top_flat // BLOCK]
        top_j = block_of_row[top_row] * BLOCK + top % BLOCK
        search.offer_distinct(chunk, segment[pair_of_row[top_row]], top_j * h,
                              flat[top_flat])

        # intervals [j·h, (j+1)·h ∧ L] that could reach the best value: an end above it
        # minus the possible gain M2·h²/8 (and the rounding slack)
        pair_h = h[position]
        threshold = search.limit(case) - (
            self.curvature.reshape(-1)[pair] * pair_h**2 / 8
            + ROUNDING * self.bound.reshape(-1)[pair]
        )
        row_threshold = np.full(n_chunk * width, np.inf)
        row_threshold[cell] = threshold[pair_of_row]
        hot = (magnitude.reshape(-1, BLOCK) > row_threshold[:, None]).reshape(-1)
        interval = hot.copy()  # by its left end: an end is hot ...
        interval[:-1] |= hot[1:]
        first_points = cell[pair_first_row] * BLOCK
        inner = first_points > 0
        interval[first_points[inner] - 1] = hot[first_points[inner] - 1]  # ... in its pair
        last_points = cell[pair_first_row + pair_blocks - 1] * BLOCK + (count - 1) % BLOCK
        end_hot = np.abs(self.end_values.reshape(-1)[pair]) > threshold
        interval[last_points[end_hot]] = True  # ... or the segment's end
        interval &= flat >= 0
        left_point = np.flatnonzero(interval)
        if left_point.size == 0:
            return
        r = row_id[left_point // BLOCK]
        i_pair = pair_of_row[r]
        j_left = block_of_row[r] * BLOCK + left_point % BLOCK
        at_end = j_left + 1 >= count[i_pair]
        right_point = np.where(at_end, left_point, left_point + 1)
        i_case, i_segment = case[i_pair], segment[i_pair]
        lam = row.omega[:, i_case] if row.undamped else row.lam[:, i_case]
        tau_a = j_left * pair_h[i_pair]
        tau_b = tau_a + pair_h[i_pair]
        if degree:
            c0, c1, c2, c3 = np.take(row.flat_poly, pair[i_pair], axis=1)
        else:
            c0 = row.flat_poly[0, pair[i_pair]]

        def derivatives(
            point: IndexArray, tau: FloatArray, which: IndexArray | slice
        ) -> tuple[FloatArray, FloatArray, FloatArray]:
            """q, q̇ and q̈ at grid points of intervals ``which``, from the tables:
            F = G·e^{λ a B h}·e^{λ b h}."""
            r = row_id[point // BLOCK]
            f = np.take(amplitude, r, axis=1) * np.take(
                tables.short.reshape(n_modes, -1), point % BLOCK * n_groups + row_group[r],
                axis=1)
            lam_w = lam[:, which]
            if row.undamped:
                value, slope, bend = _undamped_orders(f.real, f.imag, lam_w, 2)
            else:
                value = _mode_sum(f.real)
                f = f * lam_w
                slope = _mode_sum(f.real)
                bend = _mode_sum((f * lam_w).real)
            value += c0[which]
            if degree:
                k1, k2, k3 = c1[which], c2[which], c3[which]
                value += tau * (k1 + tau * (k2 + tau * k3))
                slope += k1 + tau * (2 * k2 + tau * 3 * k3)
                bend += 2 * k2 + tau * 6 * k3
            return value, slope, bend

        value_a, slope_a, bend_a = derivatives(left_point, tau_a, slice(None))
        # a right end that is the next interval's left end is known already
        shared = np.zeros(left_point.size, dtype=bool)
        shared[:-1] = (left_point[1:] == right_point[:-1]) & ~at_end[:-1]
        value_b, slope_b, bend_b = np.empty_like(tau_a), np.empty_like(tau_a), np.empty_like(tau_a)
        value_b[:-1][shared[:-1]] = value_a[1:][shared[:-1]]
        slope_b[:-1][shared[:-1]] = slope_a[1:][shared[:-1]]
        bend_b[:-1][shared[:-1]] = bend_a[1:][shared[:-1]]
        own = np.nonzero(~shared & ~at_end)[0]
        value_b[own], slope_b[own], bend_b[own] = derivatives(right_point[own], tau_b[own], own)
        ends = np.nonzero(at_end)[0]
        if ends.size:
            e_case, e_segment = i_case[ends], i_segment[ends]
            length = row.length[e_segment, e_case]
            _, slope_b[ends], bend_b[ends] = row.at(e_case, e_segment, length, 2)
            value_b[ends] = self.end_values[e_segment, e_case]
            tau_b[ends] = length
        _screen(i_case, i_segment,
                (tau_a, tau_b, value_a, value_b, slope_a, slope_b, bend_a, bend_b),
                self.curvature, self.third, search)


def _product(left: FloatArray, right: FloatArray, group: IndexArray) -> FloatArray:
    """left[c] @ right[group[c]] for each case c, ``group`` ascending.

    Where many cases share a table (a t_B sweep), one matrix product per table over all
    their rows; else one batched product (numpy loops over the cases).
    """
    starts = np.flatnonzero(np.diff(group, prepend=-1))
    n_chunk, width, k_width = left.shape
    if starts.size * GROUP_ROWS > n_chunk * width:
        return np.matmul(left, right[group])
    out = np.empty((n_chunk, width, right.shape[2]))
    for start, stop in zip(starts, [*starts[1:], n_chunk], strict=True):
        rows = slice(start, stop)
        out[rows].reshape(-1, right.shape[2])[:] = (
            left[rows].reshape(-1, k_width) @ right[group[start]]
        )
    return out


def _taylor_shift(c: FloatArray, origin: FloatArray) -> FloatArray:
    """Coefficients of P(origin + σ) in powers of σ, from those of P(τ): (4, rows)."""
    c0, c1, c2, c3 = c
    return np.stack([
        c0 + origin * (c1 + origin * (c2 + origin * c3)),
        c1 + origin * (2 * c2 + origin * 3 * c3),
        c2 + origin * 3 * c3,
        c3,
    ])


def _screen(
    case: IndexArray,
    segment: IndexArray,
    ends: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
                FloatArray, FloatArray],
    curvature: FloatArray,
    third: FloatArray,
    search: _Search,
) -> None:
    """Sort intervals [τ_a, τ_b] of (case, segment) into ambiguous ones and brackets.

    ``ends`` = (τ_a, τ_b, q_a, q_b, q̇_a, q̇_b, q̈_a, q̈_b), 1-D arrays. An interval is kept
    if it could reach the best value: by the gain bound M2·w²/8 above its higher end, or
    (tighter) by the Taylor polynomial of degree 2 from each end over its half plus
    M3·(w/2)³/6. A kept interval holds at most one zero of q̇ if q̈ keeps its sign there
    (same sign at both ends and |q̈(a)| + |q̈(b)| > M3·w), or if both |q̇| at the ends
    exceed M3·w²/2 (then q̇ stays near its chord). Adds (case, segment, τ_a, τ_b) of the
    ambiguous intervals, and of the single-root brackets with their ends' q̇, q̈ and
    their bound on |q|, to ``search``.
    """
    tau_a, tau_b, q_a, q_b, slope_a, slope_b, bend_a, bend_b = ends
    width = tau_b - tau_a
    pair = segment * curvature.shape[1] + case
    m2 = curvature.reshape(-1)[pair]
    m3 = third.reshape(-1)[pair]
    sign_a, sign_b = np.sign(q_a), np.sign(q_b)
    magnitude_a, magnitude_b = np.abs(q_a), np.abs(q_b)
    half = width / 2
    taylor = np.maximum(
        _quadratic_reach(magnitude_a, sign_a * slope_a, sign_a * bend_a, half),
        _quadratic_reach(magnitude_b, -sign_b * slope_b, sign_b * bend_b, half),
    ) + m3 * half**3 / 6
    reach = np.minimum(np.maximum(magnitude_a, magnitude_b) + m2 * width**2 / 8, taylor)
    keep = (reach > search.limit(case)) & (width > 0)
    monotone = (np.sign(bend_a) == np.sign(bend_b)) & (np.abs(bend_a) + np.abs(bend_b) > m3 * width)
    near_chord = np.minimum(np.abs(slope_a), np.abs(slope_b)) > m3 * width**2 / 2
    clear = monotone | near_chord
    # A flat stretch (e.g. near-critical damping settling on its static value) keeps every
    # interval near the best value ambiguous round after round. Once an ambiguous
    # interval cannot rise more than FLAT_TOLERANCE·best above its ends, its ends (true
    # values, offered) settle it: record them as candidates and stop dividing it.
    higher_end = np.maximum(magnitude_a, magnitude_b)
    flat = keep & ~clear & (reach - higher_end <= FLAT_TOLERANCE * search.best[case])
    if np.any(flat):
        f = np.nonzero(flat)[0]
        search.crest(np.concatenate([case[f], case[f]]), np.concatenate([segment[f]] * 2),
                     np.concatenate([tau_a[f], tau_b[f]]),
                     np.concatenate([magnitude_a[f], magnitude_b[f]]))
    ambiguous = np.nonzero(keep & ~clear & ~flat)[0]
    search.ambiguous.append((case[ambiguous], segment[ambiguous], tau_a[ambiguous],
                             tau_b[ambiguous]))
    single = np.nonzero(keep & clear & (slope_a * slope_b <= 0)
                        & ((slope_a != 0) | (slope_b != 0)))[0]
    search.brackets.append((
        case[single], segment[single], tau_a[single], tau_b[single], slope_a[single],
        slope_b[single], bend_a[single], bend_b[single], reach[single],
    ))


def _quadratic_reach(
    value: FloatArray, slope: FloatArray, bend: FloatArray, span: FloatArray
) -> FloatArray:
    """max of |v + s·δ + b·δ²/2| over δ in [0, span] (the Taylor part of a bound).

    Called with v = |q| at an interval's end and s, b the slope and curvature of
    sign(q)·q towards the interval's inside (so that the remainder M3·δ³/6 completes a
    rigorous bound on |q| over the half next to that end).
    """
    end = np.abs(value + span * (slope + span * bend / 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        vertex = -slope / bend
    inside = (vertex > 0) & (vertex < span)
    top = np.abs(value + vertex * (slope + vertex * bend / 2))
    return np.maximum(np.maximum(np.abs(value), end), np.where(inside, top, 0.0))


def _subdivide(
    row: _Row,
    intervals: tuple[NDArray, ...],
    curvature: FloatArray,
    third: FloatArray,
    search: _Search,
) -> tuple[NDArray, ...]:
    """Sample ambiguous intervals finer and screen them again; the new ambiguous ones."""
    case, segment, start, stop = intervals
    fractions = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    tau = start[:, None] + (stop - start)[:, None] * fractions[None, :]
    cases = np.broadcast_to(case[:, None], tau.shape).ravel()
    segments = np.broadcast_to(segment[:, None], tau.shape).ravel()
    q, q_dot, q_ddot = (v.reshape(tau.shape) for v in row.at(cases, segments, tau.ravel(), 2))
    search.offer(cases, segments, tau.ravel(), np.abs(q).ravel())
    search.ambiguous = []
    left, right = (slice(None), slice(None, -1)), (slice(None), slice(1, None))
    _screen(
        np.repeat(case, SUBDIVISIONS), np.repeat(segment, SUBDIVISIONS),
        tuple(a[part].ravel() for a in (tau, q, q_dot, q_ddot) for part in (left, right)),
        curvature, third, search,
    )
    return _concat(search.ambiguous, 4)


def _refine_roots(row: _Row, brackets: tuple[NDArray, ...], search: _Search) -> None:
    """Safeguarded Halley iteration on q̇ = 0 in each single-root bracket; records the crests.

    Brackets that can no longer reach the best value (raised since they were found) are
    dropped first. From the Hermite start (error ≈ (ωh)³·h/400) one step leaves an error
    of order its cube, so an iteration usually ends after two evaluations of q … q⃛; the
    value at the root is the Taylor polynomial about the last point (error ∝ step⁴).
    """
    live = brackets[8] > search.limit(brackets[0])
    case, segment, low, high, f_low, f_high, g_low, g_high = (
        np.array(a[live]) for a in brackets[:8]
    )
    if case.size == 0:
        return
    width = high - low
    x = low + width * _hermite_root(f_low, f_high, g_low * width, g_high * width)
    value = np.zeros(case.size)
    active = np.arange(case.size)
    for _ in range(NEWTON_ITERATIONS):
        if active.size == 0:
            break
        c, s, xa = case[active], segment[active], x[active]
        q, f, slope, bend = row.at(c, s, xa, orders=3)
        same = np.sign(f) == np.sign(f_low[active])
        low[active] = np.where(same, xa, low[active])
        f_low[active] = np.where(same, f, f_low[active])
        high[active] = np.where(same, high[active], xa)
        denominator = 2 * slope * slope - f * bend
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(denominator != 0, 2 * f * slope / denominator, np.inf)
            step = np.where(np.isfinite(step) & (np.abs(step) < width[active]), step,
                            np.where(slope != 0, f / slope, np.inf))
        trial = xa - step
        lo, hi = low[active], high[active]
        inside = (trial >= lo) & (trial <= hi)
        # A Halley step below NEWTON_STEP_TOLERANCE·h leaves an error of order its cube
        # (times (ωh)²): far below rounding in the value and in t_max, so stop there.
        tolerance = np.maximum(4 * np.finfo(float).eps * np.abs(xa),
                               NEWTON_STEP_TOLERANCE * width[active])
        done = ((np.abs(step) <= tolerance) & inside) | (f == 0) | (hi - lo <= tolerance)
        exact = np.where(f == 0, 0.0, np.where(inside, -step, 0.0))
        value[active] = q + exact * (f + exact * (slope / 2 + exact * bend / 6))
        x[active] = np.where(inside, trial, np.where(done, xa, 0.5 * (lo + hi)))
        active = active[~done]
    search.crest(case, segment, x, np.abs(value))


def _hermite_root(f_a: FloatArray, f_b: FloatArray, g_a: FloatArray, g_b: FloatArray):
    """Root θ in [0, 1] of the cubic Hermite interpolant of q̇ (values f, slopes g·h).

    A start for the iteration accurate to O(h⁴), found by a few Newton steps on the cubic
    from the chord's root; falls back to the chord's root where they stray.
    """
    theta = f_a / (f_a - f_b)
    chord = theta
    for _ in range(3):
        t2, t3 = theta**2, theta**3
        value = ((2 * t3 - 3 * t2 + 1) * f_a + (t3 - 2 * t2 + theta) * g_a
                 + (3 * t2 - 2 * t3) * f_b + (t3 - t2) * g_b)
        slope = ((6 * t2 - 6 * theta) * (f_a - f_b) + (3 * t2 - 4 * theta + 1) * g_a
                 + (3 * t2 - 2 * theta) * g_b)
        with np.errstate(divide="ignore", invalid="ignore"):
            theta = theta - value / slope
        theta = np.where(np.isfinite(theta) & (theta > 0) & (theta < 1), theta, chord)
    return theta


def _earliest_top_crest(row: _Row, search: _Search) -> tuple[IndexArray, FloatArray]:
    """(segment, τ) per case of the earliest crest within `TIE_TOLERANCE` of the maximum.

    The maximum is the best value of all true values seen; should no recorded crest come
    within the tolerance of it (it cannot, up to rounding), the best point itself is taken.
    Where q = 0 throughout, the segment is −1 (the rest, t_max = 0).
    """
    segment, tau = search.best_segment.copy(), search.best_tau.copy()
    if not search.crests:
        return segment, tau
    case, seg, t, value = (np.concatenate([c[i] for c in search.crests]) for i in range(4))
    top = search.best.copy()
    np.maximum.at(top, case, value)
    qualifies = (value >= top[case] * (1 - TIE_TOLERANCE)) & (top[case] > 0)
    case, seg, t = case[qualifies], seg[qualifies], t[qualifies]
    time = row.t_start[seg, case] + t
    earliest = np.full(segment.size, np.inf)
    np.minimum.at(earliest, case, time)
    chosen = np.nonzero(time == earliest[case])[0]  # (repeats pick the same time)
    segment[case[chosen]] = seg[chosen]
    tau[case[chosen]] = t[chosen]
    return segment, tau


def _concat(parts: list[tuple[NDArray, ...]], width: int) -> tuple[NDArray, ...]:
    """Join lists of (case, segment, τ_a, τ_b[, q̇_a, q̇_b, q̈_a, q̈_b, bound]) arrays."""
    if not parts:
        index = np.zeros(0, dtype=np.intp)
        return (index, index, *(np.zeros(0) for _ in range(width - 2)))
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(width))
