"""Global maximum of |q_k(t)| over a window, exact to rounding, for a batch of cases.

Sampling alone would miss the top of a peak by up to ½·|q̈|·(h/2)²; here sampling only
brackets, and every bracket that could hold the maximum is refined with the analytic
derivatives:

1. Each smooth segment of the excitation gets its own grid (knots are grid points) with
   a step of 1/`POINTS_PER_PERIOD` of the fastest mode's period — unless a bound on |q|
   over the segment (polynomial part plus the sum of the modal amplitudes) cannot beat
   the best value found so far: then the segment is skipped, rigorously. Only q is
   sampled, with e^{λ(aB+b)h} = e^{λaBh}·e^{λbh} from two short tables per case, so the
   grid costs a few multiplications per point and no trigonometric function.
2. With rigorous bounds M2 ≥ |q̈| and M3 ≥ |q⃛| on the segment (from the closed-form
   amplitudes), an interval of width h can hold a value above its endpoints by at most
   M2·h²/8; intervals that cannot beat the best sample are dropped.
3. A remaining interval holds at most one zero of q̇ if q̈ cannot vanish there (q̈ of
   one sign at both ends with |q̈(a)| + |q̈(b)| > M3·h), or if |q̇| at both ends exceeds
   M3·h²/2 (q̇ deviates from its chord by at most M3·h²/8, so its zero is simple). If
   q̇ changes sign, a safeguarded Newton iteration on q̇ = 0 (q̈ as the derivative,
   bisection as the fallback) finds that zero to machine precision. Intervals that
   pass neither test are subdivided and tested again.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from loadcheck.dynamics.closed_form import ModalSegments, modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem

POINTS_PER_PERIOD = 8
"""Grid points per period of the fastest mode (only for bracketing, not for accuracy)."""

SUBDIVISIONS = 8
"""Into how many parts an ambiguous interval is split per round."""

MAX_ROUNDS = 12
"""Subdivision rounds at most (each divides the width by `SUBDIVISIONS`)."""

NEWTON_ITERATIONS = 60
"""Safeguarded Newton steps at most per bracket (converges in a handful)."""

NEWTON_STEP_TOLERANCE = 1e-6
"""Newton stops after a step below this fraction of the bracket (quadratic convergence:
the error left is of order ω·h·1e-12·h, its effect on the value below 1e-20)."""

RELATIVE_GAIN = 1e-13
"""Brackets that cannot raise the best value by more than this fraction are dropped."""

TABLE_BLOCK = 16
"""B: grid points per block of the phasor tables (the short table e^{λbh}, b < B)."""

CHUNK_POINTS = 200_000
"""Grid points evaluated at once (cases × points), to bound memory."""


@dataclass(frozen=True)
class Peak:
    """Global maximum of |q_dof(t)| over [0, t_end] per case.

    ``t_max`` (n_cases,); ``q``, ``q_dot`` (n_cases, n) every coordinate at t_max;
    ``value`` (n_cases,) = q_dof(t_max), signed.
    """

    t_max: FloatArray
    q: FloatArray
    q_dot: FloatArray
    value: FloatArray


@dataclass(frozen=True)
class _Row:
    """Closed-form coefficients of the one coordinate searched, per case and segment.

    ``poly`` (n_cases, S, 4); ``osc_re``, ``osc_im`` (n_cases, S, 3, n_modes) for the
    derivative orders 0, 1, 2; ``decay`` ζω and ``omega_d`` (n_cases, n_modes).
    """

    t_start: FloatArray
    poly: FloatArray
    osc_re: FloatArray
    osc_im: FloatArray
    decay: FloatArray
    omega_d: FloatArray
    undamped: bool
    cubic: bool

    @classmethod
    def of(cls, table: ModalSegments, dof: int) -> _Row:
        poly, osc_re, osc_im = table.row(dof)
        return cls(
            t_start=table.t_start,
            poly=poly,
            osc_re=osc_re,
            osc_im=osc_im,
            decay=table.decay,
            omega_d=table.omega_d,
            undamped=table.undamped,
            cubic=bool(np.any(poly[..., 2:] != 0)),
        )

    @property
    def n_segments(self) -> int:
        return int(self.t_start.shape[1])

    @property
    def n_modes(self) -> int:
        return int(self.osc_re.shape[-1])

    @cached_property
    def packed(self) -> FloatArray:
        """All coefficients of a (case, segment) in one column: (4 + 6·n_modes, n·S).

        Built row by row (strided gathers), not as a transposed copy, which is slow.
        """
        rows = [self.poly[..., j].ravel() for j in range(4)]
        for part in (self.osc_re, self.osc_im):
            rows += [part[:, :, m, i].ravel() for m in range(3) for i in range(self.n_modes)]
        return np.stack(rows)

    def at(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, orders: int
    ) -> list[FloatArray]:
        """q, q̇, … up to ``orders`` at scattered points (arrays of equal shape)."""
        shape = tau.shape
        flat_case = case.ravel()
        tau = tau.ravel()
        columns = np.take(self.packed, flat_case * self.n_segments + segment.ravel(), axis=1)
        n_modes = self.n_modes
        phase = self.omega_d[flat_case].T * tau  # (n_modes, N)
        cosine, sine = np.cos(phase), np.sin(phase)
        if not self.undamped:
            envelope = np.exp(-self.decay[flat_case].T * tau)
            cosine *= envelope
            sine *= envelope
        c0, c1, c2, c3 = columns[:4]
        if orders >= 0:
            out = [c0 + tau * (c1 + tau * (c2 + tau * c3))]
        if orders >= 1:
            out.append(c1 + tau * (2 * c2 + tau * 3 * c3))
        if orders >= 2:
            out.append(2 * c2 + tau * 6 * c3)
        re0, im0 = 4, 4 + 3 * n_modes
        for m in range(orders + 1):
            for mode in range(n_modes):
                col = m * n_modes + mode
                out[m] += columns[re0 + col] * cosine[mode] - columns[im0 + col] * sine[mode]
        return [o.reshape(shape) for o in out]


@dataclass
class _Best:
    """Running maximum of |q| per case and where it is (segment, τ)."""

    value: FloatArray
    segment: NDArray[np.intp]
    tau: FloatArray

    def update(
        self, case: NDArray[np.intp], segment: NDArray[np.intp], tau: FloatArray, q: FloatArray
    ) -> None:
        magnitude = np.abs(q)
        top = self.value.copy()
        np.maximum.at(top, case, magnitude)
        wins = (magnitude == top[case]) & (magnitude > self.value[case])
        self.segment[case[wins]] = segment[wins]
        self.tau[case[wins]] = tau[wins]
        self.value = top


def peak_abs(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, dof: int, t_end: ArrayLike
) -> Peak:
    """Global max of |q_dof(t)| over [0, t_end] per case, from rest at t = 0.

    Exact closed form with analytic refinement (module docstring); the value is correct
    to rounding, far inside 1e-9 relative. Knots must not be negative.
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
    row = _Row.of(table, dof)

    lengths = _segment_lengths(row.t_start, window)
    curvature, third = _derivative_bounds(row, lengths)
    step = _target_step(row, window)
    best = _Best(np.zeros(n_cases), np.zeros(n_cases, dtype=np.intp), np.zeros(n_cases))

    ambiguous_parts, found = [], []
    for chunk in _chunks(lengths, step):
        ambiguous, single = _sample_chunk(
            row, chunk, window, lengths, step, curvature, third, best
        )
        ambiguous_parts.append(ambiguous)
        found.append(single)
    ambiguous = _concat(ambiguous_parts, 4)
    for _ in range(MAX_ROUNDS):
        if ambiguous[0].size == 0:
            break
        ambiguous, single = _subdivide(row, ambiguous, curvature, third, best)
        found.append(single)
    _refine_roots(row, _concat(found, 8), best)

    case = np.arange(n_cases)
    t_max = row.t_start[case, best.segment] + best.tau
    q, q_dot = table.evaluate(case, best.segment, best.tau, orders=1)
    return Peak(t_max=t_max, q=q, q_dot=q_dot, value=q[:, dof])


def _segment_lengths(t_start: FloatArray, window: FloatArray) -> FloatArray:
    """Length of each segment inside [0, t_end]; segment 0 (rest) gets length 0."""
    ends = np.concatenate([t_start[:, 1:], np.full((t_start.shape[0], 1), np.inf)], axis=1)
    ends = np.minimum(ends, window[:, None])
    lengths = np.clip(ends - np.minimum(t_start, window[:, None]), 0.0, None)
    lengths[:, 0] = 0.0
    return lengths


def _derivative_bounds(row: _Row, lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
    """M2 ≥ |q̈| and M3 ≥ |q⃛| on each segment, shape (n_cases, S)."""
    poly = row.poly
    second = np.hypot(row.osc_re[:, :, 2, :], row.osc_im[:, :, 2, :])  # |λ²·D·Φ|
    omega = np.hypot(row.decay, row.omega_d)[:, None, :]
    second_poly = np.maximum(
        np.abs(2 * poly[..., 2]), np.abs(2 * poly[..., 2] + 6 * poly[..., 3] * lengths)
    )
    curvature = second_poly + np.sum(second, axis=-1)
    third = np.abs(6 * poly[..., 3]) + np.sum(second * omega, axis=-1)
    return curvature * (1 + 1e-12), third * (1 + 1e-12)


def _target_step(row: _Row, window: FloatArray) -> FloatArray:
    """Grid step per case: `POINTS_PER_PERIOD` per period of the fastest mode."""
    omega = np.max(np.hypot(row.decay, row.omega_d), axis=1)
    by_period = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    return np.minimum(by_period / POINTS_PER_PERIOD, window / 16)


def _chunks(lengths: FloatArray, step: FloatArray):
    """Groups of similar cases of at most about `CHUNK_POINTS` grid points.

    Cases are ordered by their segment lengths in steps, so that the cases of a chunk
    need about the same number of points per segment (the grid of a chunk is as long as
    its longest case needs).
    """
    points = np.ceil(lengths / step[:, None])
    order = np.lexsort(points.T[::-1])
    total = np.cumsum(np.sum(points + 1, axis=1)[order])
    bounds = np.searchsorted(total, np.arange(CHUNK_POINTS, total[-1] + CHUNK_POINTS, CHUNK_POINTS))
    start = 0
    for stop in np.unique(np.clip(bounds + 1, 1, order.size)):
        if stop > start:
            yield order[start:stop]
            start = stop


def _phasors(row: _Row, chunk: NDArray[np.intp], spacing: FloatArray, count: int) -> tuple:
    """e^{λ·j·spacing} for j < count per mode and case: (n_modes, count, n) real, imag.

    One complex exponential per mode and case, then powers by repeated doubling
    (e^{λ(j+k)s} = e^{λjs}·e^{λks}): rounding grows with log2(count) only. The grid
    values serve the bracketing; every value reported is evaluated afresh.
    """
    lam = (-row.decay[chunk] + 1j * row.omega_d[chunk]).T  # (n_modes, n)
    power = np.exp(lam * spacing[None, :])
    out = np.empty((lam.shape[0], count, lam.shape[1]), dtype=complex)
    out[:, 0] = 1.0
    filled = 1
    while filled < count:
        step = min(filled, count - filled)
        np.multiply(out[:, :step], power[:, None, :], out=out[:, filled:filled + step])
        filled += step
        power = power * power
    return np.ascontiguousarray(out.real), np.ascontiguousarray(out.imag)


def _sample_chunk(
    row: _Row,
    chunk: NDArray[np.intp],
    window: FloatArray,
    lengths: FloatArray,
    step: FloatArray,
    curvature: FloatArray,
    third: FloatArray,
    best: _Best,
) -> tuple[tuple[NDArray, ...], tuple[NDArray, ...]]:
    """Sample q on the segments of the cases of a chunk and screen the intervals.

    Segment s of a case gets the points τ_j = j·h (j·h < L) and its end τ = L. A segment
    whose bound on |q| (`_magnitude_bounds`) cannot beat the best value found so far is
    not sampled at all; segments are visited in the order of falling bounds, so that a
    high best value comes early. Arrays are laid out points × cases, so that the inner
    loops run over the cases. Returns the ambiguous intervals and the single-root
    brackets (see `_screen`).
    """
    h_all = step[chunk]
    counts_all = np.ceil(lengths[chunk] / h_all[:, None]).astype(np.intp)  # j·h < L
    block = TABLE_BLOCK
    n_blocks_all = int(-(-np.max(counts_all) // block))
    if n_blocks_all == 0:
        return _concat([], 4), _concat([], 8)
    short_all = _phasors(row, chunk, h_all, block)
    long_all = _phasors(row, chunk, h_all * block, n_blocks_all)
    bound = _magnitude_bounds(row, chunk, lengths[chunk])
    order = 1 + np.argsort(-np.mean(bound[:, 1:], axis=0), kind="stable")
    samples = []
    for segment in order:
        needed = (counts_all[:, segment] > 0) & (
            bound[:, segment] > best.value[chunk] * (1 + RELATIVE_GAIN)
        )
        rows = np.nonzero(needed)[0]
        if rows.size == 0:
            continue
        sub, h, count = chunk[rows], h_all[rows], counts_all[rows, segment]
        m = rows.size
        j_count = int(np.max(count))
        blocks = -(-j_count // block)
        short = (short_all[0][:, :, rows], short_all[1][:, :, rows])
        long = (long_all[0][:, :blocks, rows], long_all[1][:, :blocks, rows])
        real0 = row.osc_re[sub, segment, 0].T[:, None, :]  # (n_modes, 1, m)
        imag0 = row.osc_im[sub, segment, 0].T[:, None, :]
        # F = osc·e^{λ a B h}; q_osc[a, b] = Re(F[a]·e^{λ b h}), summed over the modes.
        f_re = real0 * long[0] - imag0 * long[1]
        f_im = real0 * long[1] + imag0 * long[0]
        q = np.empty((blocks, block, m))
        work = np.empty_like(q)
        for mode in range(row.n_modes):
            target = q if mode == 0 else work
            np.multiply(f_re[mode][:, None, :], short[0][mode][None, :, :], out=target)
            if mode:
                q += work
            np.multiply(f_im[mode][:, None, :], short[1][mode][None, :, :], out=work)
            q -= work
        c = row.poly[sub, segment].T  # (4, m)
        in_block = np.arange(block)[:, None]
        block_start = np.arange(blocks)[:, None] * block
        if row.cubic:
            tau = (block_start[:, :, None] + in_block[None]) * h
            q += c[0] + tau * (c[1] + tau * (c[2] + tau * c[3]))
        else:  # c0 + c1·h·(a·B + b), added per block and per place in the block
            slope = c[1] * h
            q += (c[0] + block_start * slope)[:, None, :]
            q += (in_block * slope)[None, :, :]
        q = q.reshape(blocks * block, m)[:j_count]
        magnitude = np.abs(q, out=q)
        if np.any(count < j_count):
            magnitude[np.arange(j_count)[:, None] >= count[None, :]] = -np.inf
        length = lengths[sub, segment]
        segments = np.full(m, segment)
        end_q = _segment_end_values(row, sub, segment, length, window[sub])
        top = np.argmax(magnitude, axis=0)
        every = np.arange(m)
        best.update(sub, segments, top * h, magnitude[top, every])
        best.update(sub, segments, length, end_q)
        samples.append((segment, rows, magnitude, count, end_q, length, short, long))

    threshold = best.value[chunk] * (1 + RELATIVE_GAIN)
    parts = []
    for segment, rows, magnitude, count, end_q, length, short, long in samples:
        sub, h, limit = chunk[rows], h_all[rows], threshold[rows]
        every = np.arange(rows.size)
        m2 = curvature[sub, segment]
        # regular intervals [j·h, (j+1)·h] with both ends inside the segment, kept if
        # either end is above the best value minus the possible gain M2·h²/8
        above = magnitude > (limit - m2 * h**2 / 8)[None, :]
        cols, local = np.nonzero(above[:-1] | above[1:])
        inside = cols + 1 < count[local]
        cols, local = cols[inside], local[inside]
        # and the last interval [(n−1)·h, L] of each case
        last = np.maximum(count - 1, 0)
        width = length - last * h
        top = np.maximum(magnitude[last, every], np.abs(end_q))
        take = np.nonzero((width > 0) & (top + m2 * width**2 / 8 > limit))[0]
        _, end_dot, end_ddot = row.at(sub[take], np.full(take.size, segment), length[take], 2)
        j = np.stack([np.concatenate([cols, last[take]]), np.concatenate([cols + 1, last[take]])])
        c = np.concatenate([local, take])
        n_regular = local.size
        q_dot, q_ddot = _grid_derivatives(row, sub, segment, h, short, long, j, c)
        values = magnitude[j, c]
        tau_pair = j * h[c]
        # the end point of the last intervals is τ = L, not a grid point
        tau_pair[1, n_regular:] = length[take]
        values[1, n_regular:] = end_q[take]
        q_dot[1, n_regular:] = end_dot
        q_ddot[1, n_regular:] = end_ddot
        parts.append(
            (sub[c], np.full(c.size, segment), tau_pair.T, values.T, q_dot.T, q_ddot.T)
        )
    if not parts:
        return _concat([], 4), _concat([], 8)
    case, segment_of, tau_pair, values, q_dot, q_ddot = (
        np.concatenate([part[i] for part in parts]) for i in range(6)
    )
    return _screen(case, segment_of, tau_pair, values, q_dot, q_ddot, curvature, third, best)


def _magnitude_bounds(row: _Row, chunk: NDArray[np.intp], lengths: FloatArray) -> FloatArray:
    """Upper bound of |q| on each segment: Σ|c_j|·L^j + Σ_i |D_i| (envelopes ≤ 1)."""
    poly = np.abs(row.poly[chunk])  # (m, S, 4)
    growth = poly[..., 0] + lengths * (poly[..., 1] + lengths * (poly[..., 2] + lengths
                                                                  * poly[..., 3]))
    oscillation = np.sum(np.hypot(row.osc_re[chunk, :, 0], row.osc_im[chunk, :, 0]), axis=-1)
    return (growth + oscillation) * (1 + 1e-12)


def _segment_end_values(
    row: _Row, chunk: NDArray[np.intp], segment: int, length: FloatArray, window: FloatArray
) -> FloatArray:
    """q at the end of a segment: the next segment's start value (q is continuous there,
    no trigonometric function needed), or the closed form where the window ends first."""
    if segment + 1 < row.n_segments:
        nxt = segment + 1
        end = row.poly[chunk, nxt, 0] + np.sum(row.osc_re[chunk, nxt, 0], axis=-1)
        cut = row.t_start[chunk, nxt] > window
    else:
        end = np.zeros(chunk.size)
        cut = np.ones(chunk.size, dtype=bool)
    if np.any(cut):
        rows = np.nonzero(cut)[0]
        end[rows] = row.at(chunk[rows], np.full(rows.size, segment), length[rows], 0)[0]
    return end


def _grid_derivatives(
    row: _Row,
    chunk: NDArray[np.intp],
    segment: int,
    h: FloatArray,
    short: tuple[FloatArray, FloatArray],
    long: tuple[FloatArray, FloatArray],
    j: NDArray[np.intp],
    c: NDArray[np.intp],
) -> tuple[FloatArray, FloatArray]:
    """q̇ and q̈ at grid points j of chunk cases c, from the phasor tables."""
    a, b = j // TABLE_BLOCK, j % TABLE_BLOCK
    tau = j * h[c]
    poly = row.poly[chunk[c], segment]  # (..., 4)
    c1, c2, c3 = poly[..., 1], poly[..., 2], poly[..., 3]
    q_dot = c1 + tau * (2 * c2 + tau * 3 * c3)
    q_ddot = 2 * c2 + tau * 6 * c3
    real = row.osc_re[chunk[c], segment]  # (..., 3, n_modes)
    imag = row.osc_im[chunk[c], segment]
    for mode in range(row.n_modes):
        long_cos, long_sin = long[0][mode][a, c], long[1][mode][a, c]
        short_cos, short_sin = short[0][mode][b, c], short[1][mode][b, c]
        e_re = long_cos * short_cos - long_sin * short_sin
        e_im = long_cos * short_sin + long_sin * short_cos
        q_dot += real[..., 1, mode] * e_re - imag[..., 1, mode] * e_im
        q_ddot += real[..., 2, mode] * e_re - imag[..., 2, mode] * e_im
    return q_dot, q_ddot


def _screen(
    case: NDArray[np.intp],
    segment: NDArray[np.intp],
    tau: FloatArray,
    q: FloatArray,
    q_dot: FloatArray,
    q_ddot: FloatArray,
    curvature: FloatArray,
    third: FloatArray,
    best: _Best,
) -> tuple[tuple[NDArray, ...], tuple[NDArray, ...]]:
    """Split the intervals of rows (case, segment) into ambiguous ones and brackets.

    ``case``, ``segment``: (m,); ``tau``, ``q``, ``q_dot``, ``q_ddot``: (m, n_points),
    consecutive points bounding the intervals. An interval holds at most one zero of q̇
    if q̈ keeps its sign there (same sign at both ends and |q̈(a)| + |q̈(b)| > M3·h), or
    if both |q̇| at the ends exceed M3·h²/2 (then q̇ stays near its chord). Returns
    (case, segment, τ_a, τ_b) of the ambiguous intervals and of the single-root brackets.
    """
    width = tau[:, 1:] - tau[:, :-1]
    m2 = curvature[case, segment][:, None]
    m3 = third[case, segment][:, None]
    magnitude = np.abs(q)
    highest = np.maximum(magnitude[:, :-1], magnitude[:, 1:])
    threshold = (best.value * (1 + RELATIVE_GAIN))[case][:, None]
    keep = (highest + m2 * width**2 / 8 > threshold) & (width > 0)
    slope_a, slope_b = q_dot[:, :-1], q_dot[:, 1:]
    bend_a, bend_b = q_ddot[:, :-1], q_ddot[:, 1:]
    monotone = (np.sign(bend_a) == np.sign(bend_b)) & (np.abs(bend_a) + np.abs(bend_b) > m3 * width)
    near_chord = np.minimum(np.abs(slope_a), np.abs(slope_b)) > m3 * width**2 / 2
    clear = monotone | near_chord
    ambiguous = keep & ~clear
    single = keep & clear & (slope_a * slope_b < 0)

    rows, cols = np.nonzero(ambiguous)
    unclear_intervals = (case[rows], segment[rows], tau[rows, cols], tau[rows, cols + 1])
    rows, cols = np.nonzero(single)
    brackets = (
        case[rows], segment[rows], tau[rows, cols], tau[rows, cols + 1],
        slope_a[rows, cols], slope_b[rows, cols], bend_a[rows, cols], bend_b[rows, cols],
    )
    return unclear_intervals, brackets


def _subdivide(
    row: _Row,
    intervals: tuple[NDArray, ...],
    curvature: FloatArray,
    third: FloatArray,
    best: _Best,
) -> tuple[tuple[NDArray, ...], tuple[NDArray, ...]]:
    """Sample ambiguous intervals finer and screen them again."""
    case, segment, start, stop = intervals
    fractions = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    tau = start[:, None] + (stop - start)[:, None] * fractions[None, :]
    cases = np.broadcast_to(case[:, None], tau.shape)
    segments = np.broadcast_to(segment[:, None], tau.shape)
    q, q_dot, q_ddot = row.at(cases, segments, tau, orders=2)
    best.update(cases.ravel(), segments.ravel(), tau.ravel(), q.ravel())
    return _screen(case, segment, tau, q, q_dot, q_ddot, curvature, third, best)


def _refine_roots(row: _Row, brackets: tuple[NDArray, ...], best: _Best) -> None:
    """Safeguarded Newton on q̇ = 0 in each single-root bracket; updates ``best``."""
    case, segment, low, high, f_low, f_high, g_low, g_high = (np.array(a) for a in brackets)
    if case.size == 0:
        return
    width = high - low
    x = low + width * _hermite_root(f_low, f_high, g_low * width, g_high * width)
    active = np.arange(case.size)
    for _ in range(NEWTON_ITERATIONS):
        if active.size == 0:
            break
        c, s, xa = case[active], segment[active], x[active]
        _, f, slope = row.at(c, s, xa, orders=2)
        same = np.sign(f) == np.sign(f_low[active])
        low[active] = np.where(same, xa, low[active])
        f_low[active] = np.where(same, f, f_low[active])
        high[active] = np.where(same, high[active], xa)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(slope != 0, f / slope, np.inf)
        trial = xa - step
        lo, hi = low[active], high[active]
        inside = (trial > lo) & (trial < hi)
        # A Newton step below NEWTON_STEP_TOLERANCE·h leaves an error of order
        # (ω·step)·step after it: far below rounding in the value, so stop there.
        tolerance = np.maximum(4 * np.finfo(float).eps * np.abs(xa),
                               NEWTON_STEP_TOLERANCE * width[active])
        done = (np.abs(step) <= tolerance) | (f == 0) | (hi - lo <= tolerance)
        x[active] = np.where(inside, trial, np.where(done, xa, 0.5 * (lo + hi)))
        active = active[~done]
    q = row.at(case, segment, x, orders=0)[0]
    best.update(case, segment, x, q)


def _hermite_root(f_a: FloatArray, f_b: FloatArray, g_a: FloatArray, g_b: FloatArray):
    """Root θ in (0, 1) of the cubic Hermite interpolant of q̇ (values f, slopes g·h).

    A start for Newton accurate to O(h⁴), found by a few Newton steps on the cubic from
    the chord's root; falls back to the chord's root where they stray.
    """
    theta = f_a / (f_a - f_b)
    chord = theta
    for _ in range(4):
        t2, t3 = theta**2, theta**3
        value = ((2 * t3 - 3 * t2 + 1) * f_a + (t3 - 2 * t2 + theta) * g_a
                 + (3 * t2 - 2 * t3) * f_b + (t3 - t2) * g_b)
        slope = ((6 * t2 - 6 * theta) * (f_a - f_b) + (3 * t2 - 4 * theta + 1) * g_a
                 + (3 * t2 - 2 * theta) * g_b)
        with np.errstate(divide="ignore", invalid="ignore"):
            theta = theta - value / slope
        theta = np.where(np.isfinite(theta) & (theta > 0) & (theta < 1), theta, chord)
    return theta


def _concat(parts: list[tuple[NDArray, ...]], width: int) -> tuple[NDArray, ...]:
    """Join lists of (case, segment, τ_a, τ_b[, q̇_a, q̇_b, q̈_a, q̈_b]) arrays."""
    if not parts:
        index = np.zeros(0, dtype=np.intp)
        return (index, index, *(np.zeros(0) for _ in range(width - 2)))
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(width))
