"""The peak search compiled with numba: the numpy path's search, case by case (`prange`).

The same steps as `loadcheck.dynamics.peaks` (its docstring holds the accuracy argument)
with the same tuning constants, bounds, grid (τ_j = j·h, h from `POINTS_PER_PERIOD` and
`POINTS_PER_WINDOW`), screening, subdivision, Halley refinement and tie rule, in the same
order of pruning (knots and the window's end, single-mode segments, the most promising
segment of the case, then the rest), so that the same crests are found and the same t_max
is reported. What differs is how the grid values are computed: one complex exponential per
mode and `BLOCK` grid points, the points between by repeated multiplication (the numpy
path's phasor tables, without the matrix product), so values differ by rounding only; and
which are computed: a block of `BOUND_BLOCK` intervals whose rigorous bound on |q| stays
below the best value so far times `KEEP` is left out (`_corners`, `_grid`; systems of more
than two modes first bound runs of `BLOCK` points from their ends and leave the corners
inside out likewise), which changes nothing: every value in it is below the tie floor, so
it could neither raise the best nor be a crest within `TIE_TOLERANCE` of it.

Allocation-free: each chunk of cases allocates two flat workspaces once, ``f`` (float64)
and ``iw`` (int64), laid out by `_layout` and addressed by index arithmetic (no views, no
tuples of buffers). numba counts the references of every array handed to a function
(measured: 12–30 ns per array and call, which no inlining removes), so arrays cross a call
only a few times per case, and everything called per point or interval takes plain numbers
(the systems of one or two modes, the common case, evaluate q from scalars: `_modes2`).
The lists a case builds (crests, intervals, brackets) and its grid have fixed capacities;
a case that overflows one is searched again from the start with that capacity doubled
(`_chunk`), so the answer is always the full search's.

It works on any `Coordinate` (any number of modes, any polynomial part): a peak of another
coordinate, or of a combination of coordinates plus the excitation, needs only its
`Coordinate`. Imported only by `loadcheck.dynamics.peaks.compiled`, which sets the cache
folder first; importing this module imports numba.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from loadcheck.dynamics.peaks.tuning import (
    ARC_SLACK,
    BLOCK,
    BOUND_BLOCK,
    BOUND_SLACK,
    FLAT_TOLERANCE,
    HERMITE_STEPS,
    KEEP,
    MAX_ROUNDS,
    NEWTON_ITERATIONS,
    NEWTON_STEP_TOLERANCE,
    NEWTON_STEP_ULPS,
    PHASE_WRAP,
    POINTS_PER_PERIOD,
    POINTS_PER_WINDOW,
    ROUNDING,
    SUBDIVISIONS,
    TIE_TOLERANCE,
)

EPS = float(np.finfo(float).eps)
CORNER_SQUARINGS = BOUND_BLOCK.bit_length() - 1  # e^{λw} = (e^{λh})^(2^this), w = BOUND_BLOCK·h
LEAP_SQUARINGS = (BLOCK // BOUND_BLOCK).bit_length() - 1
assert 1 << CORNER_SQUARINGS == BOUND_BLOCK and BOUND_BLOCK << LEAP_SQUARINGS == BLOCK
TWO_PI = 2 * math.pi
POINTS = SUBDIVISIONS + 1  # samples per subdivided interval
SERIES_REACH = 1e-2  # |λδ| up to which `_small_step` sums e^{λδ}'s series
UNREACHABLE = 2.0**1000  # a scale that takes any bound past any value (`_mode_range`)

jit = numba.njit(cache=True, fastmath=False, nogil=True)
inline = numba.njit(cache=True, fastmath=False, nogil=True, inline="always")

# --- the workspaces ---------------------------------------------------------------------
# f (float64): the case's state, then one row per segment, one per mode, then the lists.
BEST, BEST_TAU, RESULT_TAU = 0, 1, 2  # the best |q| so far, its τ; the answer's τ
SEGMENTS = 3  # the first segment row
# columns of a segment row (width `_segment_width`): its start t_s, length L, P's
# coefficients, q at its start and end, bounds on |q|, |q̈|, |q⃛|, the floor of its block
# bounds; then Re, Im of G_i per mode, then |G_i| per mode
T_START, LENGTH, C0, C1, C2, C3, Q_START, Q_END, BOUND, CURVATURE, THIRD, FLOOR = range(12)
OSC = 12
# columns of a mode row: |λ|, Re λ, Im λ, e^{ζωw}, whether ω·w may exceed π, then complex
# numbers as (Re, Im): the phasor now, at the last corner, e^{λw}, G·e^{λaBh}'s factor
# e^{λaBh} now, e^{λBh}, e^{λh}, the phasor at the segment's last corner where that is a
# leap corner (`_corners`); then e^{ζωBh} and whether ω·B·h may exceed π
MODULUS, LAM, GROWTH, WIDE, NOW, LAST, CORNER_STEP, LEAP_NOW, LEAP, POINT, END = (
    0, 1, 3, 4, 5, 7, 9, 11, 13, 15, 17)
LEAP_GROWTH, LEAP_WIDE = 19, 20
MODE_WIDTH = 21
# the lists, rows of: grid values (q, q̇, q̈; of two modes q and the phasors Re F_0, Im F_0,
# Re F_1, Im F_1, from which q̇, q̈ follow where needed: `_rates2`); block corners (Re, Im
# of the phasor per mode, then the block's bound, later 1 where its inside is evaluated);
# crests (segment, τ, |q|);
# intervals (segment, τ_a, τ_b), twice (this round's and the next); samples (τ, q, q̇, q̈),
# `POINTS` per interval; brackets (segment, τ_a, τ_b, q̇_a, q̇_b, q̈_a, q̈_b, reach)
# iw (int64): where each list starts in f and how many rows it holds; the case's
# counters; per segment its grid points and flags.
(AT_VALUES, AT_CORNERS, AT_CRESTS, AT_INTERVALS, AT_FRESH, AT_SAMPLES, AT_BRACKETS,
 MODES) = range(8)
(HOLDS_POINTS, HOLDS_BLOCKS, HOLDS_CRESTS, HOLDS_INTERVALS, HOLDS_BRACKETS) = range(8, 13)
(BEST_SEGMENT, N_CRESTS, N_BRACKETS, TALLY_POINTS, TALLY_EVALUATED, NEEDED_POINTS,
 NEEDED_BLOCKS, RESULT_SEGMENT) = range(13, 21)
COUNTS = 21  # then per segment: grid points, analytic, gridded, selected (4 rows of S)
# what a case ran out of (`_search_case` returns it; 0: done)
DONE, FULL_POINTS, FULL_CRESTS, FULL_INTERVALS, FULL_BRACKETS = range(5)


@jit
def _segment_width(n_modes):
    return OSC + 3 * n_modes


@jit
def _value_width(n_modes):
    """Columns of a grid value's row: q, q̇, q̈; of two modes q and the two phasors."""
    return 5 if n_modes == 2 else 3


@jit
def _layout(iw, n_segments, n_modes, points, blocks, crests, intervals, brackets):
    """Place the lists in f for these capacities; the size f needs."""
    place = SEGMENTS + n_segments * _segment_width(n_modes)
    iw[MODES] = place
    place += n_modes * MODE_WIDTH
    iw[AT_VALUES] = place
    place += _value_width(n_modes) * points
    iw[AT_CORNERS] = place
    place += (2 * n_modes + 1) * blocks
    iw[AT_CRESTS] = place
    place += 3 * crests
    iw[AT_INTERVALS] = place
    place += 3 * intervals
    iw[AT_FRESH] = place
    place += 3 * intervals
    iw[AT_SAMPLES] = place
    place += 4 * POINTS * intervals
    iw[AT_BRACKETS] = place
    place += 8 * brackets
    iw[HOLDS_POINTS] = points
    iw[HOLDS_BLOCKS] = blocks
    iw[HOLDS_CRESTS] = crests
    iw[HOLDS_INTERVALS] = intervals
    iw[HOLDS_BRACKETS] = brackets
    return place


# --- plain numbers only (called per point: no arrays, no reference counting) ------------


@jit
def _polynomial(c0, c1, c2, c3, tau):
    """P, P′, P″, P‴ at τ."""
    return (c0 + tau * (c1 + tau * (c2 + tau * c3)), c1 + tau * (2 * c2 + tau * 3 * c3),
            2 * c2 + tau * 6 * c3, 6 * c3)


@jit
def _modes2(g0, g1, lam0, lam1, tau, orders, undamped):
    """Σ_i Re(λ_i^m·G_i·e^{λ_i τ}), m = 0 … 3 (up to ``orders``), of two modes from plain
    numbers; `Coordinate.at`'s sums (the same operations in the same order as `_modes`)."""
    if undamped:
        omega0 = lam0.imag
        omega1 = lam1.imag
        cosine0 = math.cos(omega0 * tau)
        sine0 = math.sin(omega0 * tau)
        cosine1 = math.cos(omega1 * tau)
        sine1 = math.sin(omega1 * tau)
        real0 = g0.real * cosine0 - g0.imag * sine0
        imag0 = g0.real * sine0 + g0.imag * cosine0
        real1 = g1.real * cosine1 - g1.imag * sine1
        imag1 = g1.real * sine1 + g1.imag * cosine1
        weighted0 = omega0 * imag0
        weighted1 = omega1 * imag1
        return (real0 + real1, -(weighted0 + weighted1),
                -(omega0 * omega0 * real0 + omega1 * omega1 * real1),
                omega0 * omega0 * weighted0 + omega1 * omega1 * weighted1)
    z0 = g0 * np.exp(lam0 * tau)
    z1 = g1 * np.exp(lam1 * tau)
    s0 = z0.real + z1.real
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    if orders >= 1:
        z0 = z0 * lam0
        z1 = z1 * lam1
        s1 = z0.real + z1.real
    if orders >= 2:
        z0 = z0 * lam0
        z1 = z1 * lam1
        s2 = z0.real + z1.real
    if orders >= 3:
        z0 = z0 * lam0
        z1 = z1 * lam1
        s3 = z0.real + z1.real
    return s0, s1, s2, s3


@inline
def _phasors2(g0, g1, lam0, lam1, tau, undamped):
    """F_i = G_i·e^{λ_i τ} of two modes (`_modes2`'s first step, its operations)."""
    if undamped:
        return (g0 * complex(math.cos(lam0.imag * tau), math.sin(lam0.imag * tau)),
                g1 * complex(math.cos(lam1.imag * tau), math.sin(lam1.imag * tau)))
    return g0 * np.exp(lam0 * tau), g1 * np.exp(lam1 * tau)


@inline
def _sums2(z0, z1, lam0, lam1, undamped):
    """Σ_i Re(λ_i^m·F_i), m = 0 … 3, of two modes from their phasors (`_modes2`'s sums,
    its operations in its order)."""
    if undamped:
        omega0 = lam0.imag
        omega1 = lam1.imag
        weighted0 = omega0 * z0.imag
        weighted1 = omega1 * z1.imag
        return (z0.real + z1.real, -(weighted0 + weighted1),
                -(omega0 * omega0 * z0.real + omega1 * omega1 * z1.real),
                omega0 * omega0 * weighted0 + omega1 * omega1 * weighted1)
    s0 = z0.real + z1.real
    z0 = z0 * lam0
    z1 = z1 * lam1
    s1 = z0.real + z1.real
    z0 = z0 * lam0
    z1 = z1 * lam1
    s2 = z0.real + z1.real
    z0 = z0 * lam0
    z1 = z1 * lam1
    return s0, s1, s2, z0.real + z1.real


@inline
def _small_step(lam, delta):
    """e^{λδ} for |λδ| ≤ `SERIES_REACH` by its power series (truncation below 3e-18
    relative): e^{Re λ·δ}·(cos, sin)(Im λ·δ), without calling exp, cos or sin."""
    a = lam.real * delta
    theta = lam.imag * delta
    t2 = theta * theta
    cosine = 1 - t2 * 0.5 * (1 - t2 * (1 / 12) * (1 - t2 * (1 / 30) * (1 - t2 * (1 / 56))))
    sine = theta * (1 - t2 * (1 / 6) * (1 - t2 * (1 / 20) * (1 - t2 * (1 / 42))))
    grow = 1 + a * (1 + a * 0.5 * (1 + a * (1 / 3) * (1 + a * 0.25 * (
        1 + a * 0.2 * (1 + a * (1 / 6) * (1 + a * (1 / 7)))))))
    return complex(grow * cosine, grow * sine)


@jit
def _better(best, best_tau, best_segment, segment, tau, magnitude):
    """The best value raised by a true value |q| at (segment, τ) (the first of equal ones)."""
    if magnitude > best:
        return magnitude, tau, segment
    return best, best_tau, best_segment


# --- screening (`screen`) ----------------------------------------------------------------


@jit
def _quadratic_reach(value, slope, bend, span):
    end = abs(value + span * (slope + span * bend / 2))
    top = max(abs(value), end)
    if bend != 0:
        vertex = -slope / bend
        if vertex > 0 and vertex < span:
            top = max(top, abs(value + vertex * (slope + vertex * bend / 2)))
    return top


@jit
def _sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0)


@jit
def _screen(tau_a, tau_b, q_a, q_b, slope_a, slope_b, bend_a, bend_b, m2, m3, limit, best):
    """0 dropped, 1 ambiguous, 2 a single-root bracket, 3 flat (its ends are crests);
    and the interval's reach (`screen.screen`)."""
    width = tau_b - tau_a
    sign_a = _sign(q_a)
    sign_b = _sign(q_b)
    magnitude_a = abs(q_a)
    magnitude_b = abs(q_b)
    half = width / 2
    taylor = max(
        _quadratic_reach(magnitude_a, sign_a * slope_a, sign_a * bend_a, half),
        _quadratic_reach(magnitude_b, -sign_b * slope_b, sign_b * bend_b, half),
    ) + m3 * half**3 / 6
    higher_end = max(magnitude_a, magnitude_b)
    reach = min(higher_end + m2 * width**2 / 8, taylor)
    if not (reach > limit and width > 0):
        return 0, reach
    monotone = (_sign(bend_a) == _sign(bend_b)) and (abs(bend_a) + abs(bend_b) > m3 * width)
    near_chord = min(abs(slope_a), abs(slope_b)) > m3 * width**2 / 2
    if monotone or near_chord:
        if slope_a * slope_b <= 0 and (slope_a != 0 or slope_b != 0):
            return 2, reach
        return 0, reach
    if reach - higher_end <= FLAT_TOLERANCE * best:
        return 3, reach
    return 1, reach


# --- refinement (`refine`) --------------------------------------------------------------


@jit
def _hermite_root(f_a, f_b, g_a, g_b):
    theta = f_a / (f_a - f_b)
    chord = theta
    for _ in range(HERMITE_STEPS):
        t2 = theta**2
        t3 = theta**3
        value = ((2 * t3 - 3 * t2 + 1) * f_a + (t3 - 2 * t2 + theta) * g_a
                 + (3 * t2 - 2 * t3) * f_b + (t3 - t2) * g_b)
        slope = ((6 * t2 - 6 * theta) * (f_a - f_b) + (3 * t2 - 4 * theta + 1) * g_a
                 + (3 * t2 - 2 * theta) * g_b)
        if slope != 0:
            theta = theta - value / slope
        else:
            theta = math.nan
        if not (math.isfinite(theta) and theta > 0 and theta < 1):
            theta = chord
    return theta


@inline
def _mode_range(wide, undamped, growth, decay, r, start, stop):
    """(lowest, highest) of Re F over a block from F at its ends, F = G·e^{λτ} with phase
    advancing by ω·w ≤ π, and r = |F| at its start (its largest): Re F is ±r where the
    phase passes 0 or π, else it is at an end (scaled by the envelope's growth e^{ζωw}
    over the block, or its decay 1/e^{ζωw}, where damped).

    By min and max alone, without a branch or a select on the data (those mispredict: the
    phase passes 0 or π at random; measured, they took most of the corners' time). Where
    damped, max(Re F_a, Re F_b·e^{ζωw}) if that is ≥ 0, else max(Re F_a·e^{−ζωw}, Re F_b),
    is the largest of the four (the first pair exceeds the second exactly where it is
    ≥ 0, also after rounding: the products round monotonically); the lowest likewise."""
    if wide:
        return -r, r
    slack = ARC_SLACK * r
    if undamped:
        high = max(start.real, stop.real)
        low = min(start.real, stop.real)
    else:
        high = max(max(start.real, stop.real * growth), max(start.real * decay, stop.real))
        low = min(min(start.real, stop.real * growth), min(start.real * decay, stop.real))
    # the phase passes 0 where Im F_a ≤ slack and Im F_b ≥ −slack: `zero` ≥ 0 (x − y ≥ 0
    # exactly where x ≥ y); then r raises `high`, else r − |zero|·2^1000 (far below) does
    # not: where |zero| is below r·2^−1000 the bound is r, looser, still a bound
    zero = min(min(slack - start.imag, stop.imag + slack), 0.0)
    high = max(high, r + zero * UNREACHABLE)
    pi = min(min(start.imag + slack, slack - stop.imag), 0.0)  # likewise at π
    low = min(low, -r - pi * UNREACHABLE)
    return low, high


@inline
def _rates2(tau, c1, c2, c3, degree, undamped, f0, f1, lam0, lam1):
    """q̇, q̈ of two modes at a grid point τ from its phasors F_i = G_i·e^{λ_i τ} (`_grid`'s
    operations in its order, so `_grid`'s values)."""
    slope = 0.0
    bend = 0.0
    if degree:
        slope = c1 + tau * (2 * c2 + tau * 3 * c3)
        bend = 2 * c2 + tau * 6 * c3
    if undamped:
        omega0 = lam0.imag
        omega1 = lam1.imag
        slope -= omega0 * f0.imag
        bend -= omega0 * omega0 * f0.real
        slope -= omega1 * f1.imag
        bend -= omega1 * omega1 * f1.real
    else:
        z = f0 * lam0
        slope += z.real
        bend += (z * lam0).real
        z = f1 * lam1
        slope += z.real
        bend += (z * lam1).real
    return slope, bend


# --- the workspace's helpers (arrays: called a few times per case) ----------------------


@jit
def _modes(f, row, n_modes, modes, tau, orders, undamped):
    """`_modes2` for any number of modes: G_i in segment row ``row``, λ_i in the mode rows
    from ``modes``."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    for i in range(n_modes):
        g = complex(f[row + OSC + 2 * i], f[row + OSC + 2 * i + 1])
        at = modes + i * MODE_WIDTH
        lam = complex(f[at + LAM], f[at + LAM + 1])
        if undamped:
            omega = lam.imag
            phase = omega * tau
            cosine = math.cos(phase)
            sine = math.sin(phase)
            real = g.real * cosine - g.imag * sine
            imag = g.real * sine + g.imag * cosine
            weighted = omega * imag
            s0 += real
            s1 += weighted
            s2 += omega * omega * real
            s3 += omega * omega * weighted
        else:
            z = g * np.exp(lam * tau)
            s0 += z.real
            if orders >= 1:
                z = z * lam
                s1 += z.real
            if orders >= 2:
                z = z * lam
                s2 += z.real
            if orders >= 3:
                z = z * lam
                s3 += z.real
    if undamped:
        return s0, -s1, -s2, s3
    return s0, s1, s2, s3


@jit
def _two(f, row, n_modes, modes):
    """G and λ of the two modes of a system of two (else zeros, unused) for `_modes2`."""
    if n_modes != 2:
        return 0j, 0j, 0j, 0j
    return (complex(f[row + OSC], f[row + OSC + 1]), complex(f[row + OSC + 2], f[row + OSC + 3]),
            complex(f[modes + LAM], f[modes + LAM + 1]),
            complex(f[modes + MODE_WIDTH + LAM], f[modes + MODE_WIDTH + LAM + 1]))


@jit
def _add_crest(f, iw, segment, tau, magnitude):
    """Offer a crest (a local maximum of |q|, or the window's end) and keep it; False if
    the crests are full even without those that can no longer qualify."""
    n = iw[N_CRESTS]
    at = iw[AT_CRESTS]
    if n == iw[HOLDS_CRESTS]:
        floor = f[BEST] * (1 - TIE_TOLERANCE)
        kept = 0
        for k in range(n):
            if f[at + 3 * k + 2] >= floor:
                f[at + 3 * kept] = f[at + 3 * k]
                f[at + 3 * kept + 1] = f[at + 3 * k + 1]
                f[at + 3 * kept + 2] = f[at + 3 * k + 2]
                kept += 1
        n = kept
        iw[N_CRESTS] = n
        if n == iw[HOLDS_CRESTS]:
            return False
    if magnitude > f[BEST]:
        f[BEST] = magnitude
        f[BEST_TAU] = tau
        iw[BEST_SEGMENT] = segment
    f[at + 3 * n] = segment
    f[at + 3 * n + 1] = tau
    f[at + 3 * n + 2] = magnitude
    iw[N_CRESTS] = n + 1
    return True


# --- step 0 ------------------------------------------------------------------------------


@jit
def _knot_values(f, iw, n_segments, n_modes, window, undamped, jumps):
    """q at the start and at the end of every segment (`bounds.knot_and_end_values`): the
    largest start inside the window raises the best value, the window's end is a crest;
    with ``jumps`` see `_one_sided_limits`. False if the crests are full."""
    width = _segment_width(n_modes)
    modes = iw[MODES]
    last = -1
    top = 0
    top_value = -1.0
    for s in range(n_segments):
        row = SEGMENTS + s * width
        value = f[row + C0]
        total = 0.0
        for i in range(n_modes):
            total += f[row + OSC + 2 * i]
        value += total
        f[row + Q_START] = value
        f[row + Q_END] = 0.0
        if f[row + T_START] <= window:
            last += 1
            magnitude = abs(value)
        else:
            magnitude = 0.0
        if magnitude > top_value:
            top_value = magnitude
            top = s
    if jumps:  # each segment closed on its own form, both limits at a knot
        return _one_sided_limits(f, iw, n_segments, n_modes, window, undamped)
    for s in range(n_segments - 1):
        f[SEGMENTS + s * width + Q_END] = f[SEGMENTS + (s + 1) * width + Q_START]
    if top_value > f[BEST]:
        f[BEST] = top_value
        f[BEST_TAU] = 0.0
        iw[BEST_SEGMENT] = top
    if last >= 0:
        row = SEGMENTS + last * width
        tau = window - f[row + T_START]
        q = _polynomial(f[row + C0], f[row + C1], f[row + C2], f[row + C3], tau)[0]
        q += _modes(f, row, n_modes, modes, tau, 0, undamped)[0]
        f[row + Q_END] = q
        return _add_crest(f, iw, last, tau, abs(q))
    return True


@jit
def _one_sided_limits(f, iw, n_segments, n_modes, window, undamped):
    """End values (own left limits) and knot candidates of a coordinate that may jump at
    its knots (`bounds._one_sided_limits`): at each knot inside the window the larger of
    the left limit and the right limit (the start of the last segment starting there; the
    right on equality), and the left limit at the window's end inside a segment. False if
    the crests are full."""
    width = _segment_width(n_modes)
    modes = iw[MODES]
    last = -1
    for s in range(n_segments):
        row = SEGMENTS + s * width
        if f[row + T_START] <= window:
            last = s
        length = f[row + LENGTH]
        if length > 0:
            q = _polynomial(f[row + C0], f[row + C1], f[row + C2], f[row + C3], length)[0]
            q += _modes(f, row, n_modes, modes, length, 0, undamped)[0]
            f[row + Q_END] = q
        else:
            f[row + Q_END] = f[row + Q_START]
    left_value = 0.0  # the rest's 0 before the first knot
    left_segment = -1
    left_tau = 0.0
    for s in range(n_segments):
        row = SEGMENTS + s * width
        holds = f[row + T_START] <= window and (
            s + 1 == n_segments or f[row + width + T_START] != f[row + T_START])
        if holds:
            right = abs(f[row + Q_START])
            if left_value > right:
                if not _add_crest(f, iw, left_segment, left_tau, left_value):
                    return False
            elif not _add_crest(f, iw, s, 0.0, right):
                return False
        if f[row + LENGTH] > 0:
            left_value = abs(f[row + Q_END])
            left_segment = s
            left_tau = f[row + LENGTH]
    if last >= 0 and f[SEGMENTS + last * width + LENGTH] > 0:
        return _add_crest(f, iw, left_segment, left_tau, left_value)
    return True


@jit
def _single_mode(f, iw, s, n_modes):
    """Crests of |c0 + a·cos(ωτ + φ)| on segment s (`single_mode.solve_single_mode`);
    False if the crests are full."""
    row = SEGMENTS + s * _segment_width(n_modes)
    modes = iw[MODES]
    c0 = f[row + C0]
    mode = 0
    largest = -1.0
    for i in range(n_modes):
        size = abs(complex(f[row + OSC + 2 * i], f[row + OSC + 2 * i + 1]))
        if size > largest:
            largest = size
            mode = i
    g = complex(f[row + OSC + 2 * mode], f[row + OSC + 2 * mode + 1])
    amplitude = abs(g)
    phase = math.atan2(g.imag, g.real)
    omega = f[modes + mode * MODE_WIDTH + LAM + 1]
    length = f[row + LENGTH]
    oscillates = amplitude > 0 and omega > 0
    safe_omega = omega if oscillates else 1.0
    for kind in range(2):
        if kind == 0:
            target = math.pi if c0 < 0 else 0.0
            height = abs(c0) + amplitude
        else:
            target = 0.0 if c0 < 0 else math.pi
            height = abs(abs(c0) - amplitude)
        angle = np.mod(target - phase, TWO_PI)
        if angle > TWO_PI * (1 - PHASE_WRAP):
            angle = 0.0
        tau = angle / safe_omega
        if c0 == 0:
            other = np.mod(target + math.pi - phase, TWO_PI)
            if other > TWO_PI * (1 - PHASE_WRAP):
                other = 0.0
            tau = min(tau, other / safe_omega)
        if oscillates and tau <= length and not _add_crest(f, iw, s, tau, height):
            return False
    return True


# --- step 1: the grid ---------------------------------------------------------------------


@jit
def _block_constants(f, iw, n_modes, h):
    """e^{λh}, e^{λw} and e^{λBh} (w = `BOUND_BLOCK`·h, B = `BLOCK`), e^{ζωw} and e^{ζωBh},
    whether ω·w and ω·B·h may exceed π, per mode for `_corners` and `_grid` (once per
    case)."""
    modes = iw[MODES]
    width = BOUND_BLOCK * h
    for i in range(n_modes):
        m = modes + i * MODE_WIDTH
        lam = complex(f[m + LAM], f[m + LAM + 1])
        # powers by squaring (rounding 4ε and 16ε, far inside `ROUNDING`)
        point = np.exp(lam * h)
        f[m + POINT] = point.real
        f[m + POINT + 1] = point.imag
        corner = point
        for _ in range(CORNER_SQUARINGS):
            corner = corner * corner
        f[m + CORNER_STEP] = corner.real
        f[m + CORNER_STEP + 1] = corner.imag
        leap = corner
        for _ in range(LEAP_SQUARINGS):
            leap = leap * leap
        f[m + LEAP] = leap.real
        f[m + LEAP + 1] = leap.imag
        # e^{ζωw}: the envelope's growth over a block; likewise over B points (`_corners`)
        f[m + GROWTH] = math.exp(-lam.real * width) if lam.real != 0 else 1.0
        f[m + WIDE] = 0.0 if lam.imag * width <= math.pi * (1 - ARC_SLACK) else 1.0
        leap = BLOCK * h
        f[m + LEAP_GROWTH] = math.exp(-lam.real * leap) if lam.real != 0 else 1.0
        f[m + LEAP_WIDE] = 0.0 if lam.imag * leap <= math.pi * (1 - ARC_SLACK) else 1.0


@inline
def _corner_polynomial(tau, c0, c1, c2, c3, degree):
    """P, P', P'' at a corner τ (the start of `_corner_sums`)."""
    if degree:
        return (c0 + tau * (c1 + tau * (c2 + tau * c3)), c1 + tau * (2 * c2 + tau * 3 * c3),
                2 * c2 + tau * 6 * c3)
    return c0, 0.0, 0.0


@inline
def _span_polynomial(tau_a, tau_b, width, c0, c1, c2, c3, degree):
    """(lowest, highest) of P over [τ_a, τ_b] (``width`` = τ_b − τ_a): its chord widened by
    its largest |P''| (linear in τ), the start of a span bound (`_corners`)."""
    p_a = c0
    p_b = c0
    bend_a = 0.0
    bend_b = 0.0
    if degree:
        p_a = c0 + tau_a * (c1 + tau_a * (c2 + tau_a * c3))
        bend_a = 2 * c2 + tau_a * 6 * c3
        p_b = c0 + tau_b * (c1 + tau_b * (c2 + tau_b * c3))
        bend_b = 2 * c2 + tau_b * 6 * c3
    gain = max(abs(bend_a), abs(bend_b)) * width * width / 8
    return min(p_a, p_b) - gain, max(p_a, p_b) + gain


@jit
def _leap_chain(f, modes, n, row, steps, b):
    """Carry the fast modes' e^{λ·aBh} of `_corners`' pass 1 (column `LEAP_NOW`) on by
    ``steps`` leaps (the chain of products pass 1 would have made), and put G·e^{λ·aBh}
    into corner row ``b`` (b < 0: into column `END`)."""
    for i in range(n):
        m = modes + i * MODE_WIDTH
        if f[m + LEAP_WIDE] == 0:
            continue
        chain = complex(f[m + LEAP_NOW], f[m + LEAP_NOW + 1])
        for _ in range(steps):
            chain = chain * complex(f[m + LEAP], f[m + LEAP + 1])
        f[m + LEAP_NOW] = chain.real
        f[m + LEAP_NOW + 1] = chain.imag
        now = complex(f[row + OSC + 2 * i], f[row + OSC + 2 * i + 1]) * chain
        if b < 0:
            f[m + END] = now.real
            f[m + END + 1] = now.imag
        else:
            f[b + i] = now.real
            f[b + n + i] = now.imag


@jit
def _leap_corner(f, modes, n, b, row, tau, c0, c1, c2, c3, degree):
    """q, q̇, q̈ of an undamped leap corner from the phasors in its corner row ``b``."""
    q, slope, bend = _corner_polynomial(tau, c0, c1, c2, c3, degree)
    for i in range(n):
        m = modes + i * MODE_WIDTH
        now = complex(f[b + i], f[b + n + i])
        q += now.real
        omega = f[m + LAM + 1]
        slope -= omega * now.imag
        bend -= omega * omega * now.real
    return q, slope, bend


@jit
def _corners(f, iw, n_segments, n_modes, h, undamped, degree):
    """q, q̇, q̈ at the block corners τ = k·w (w = `BOUND_BLOCK`·h) of the selected
    segments, keeping the phasors there and per block [k·w, (k + 1)·w] a rigorous bound on
    |q| (in the corner row's last column); the largest |q| evaluated, the first
    (segment, j) where it is, the number of corners evaluated, and a value the grid's
    largest |q| provably reaches (at least the first).

    Two levels: first the leap corners (every B = `BLOCK` points, G·e^{λaBh} afresh), with
    a rigorous bound on |q| over each run of B points between them (slow modes by their
    arc, modes whose phase may advance more than π over it by their modulus); then the
    corners between, e^{λw} from corner to corner, only in the runs whose bound exceeds
    the floor of the best value so far (of this search, of the corners evaluated and of
    the lower bounds of pass 1: it only rises, and stays below the grid's largest |q|,
    so below the floor `_phase` sets afterwards). The blocks of a run left out get the
    run's bound, so `_grid` leaves their insides out too: every value in them is below
    the floor (the block bounds' argument). The corners evaluated are computed as one
    pass over all corners would (the same chain of products), so they have the same
    values. A partial last run is always evaluated. Where damped, the corners stop where
    the decaying envelope from there on cannot reach the floor.

    Undamped, the modes whose phase may advance more than π over a run (the fast ones:
    measured, about 6 of 9 coupled modes of the 8-mode cranes, 0.3 % of Σ|G|) enter a
    run's bound as ±|G| whatever their phasor, so pass 1 carries only their e^{λaBh}
    (kept in the corner row), and a leap corner's value and phasors are made whole
    (`_leap_corner`) only where a run next to it is evaluated; the floor meanwhile rests
    on |P + Σ_slow Re F| − Σ_fast |G| ≤ |q| at each leap corner. A leap corner left
    unevaluated lies in a run whose bound is below the floor, so it is neither the grid's
    largest value nor a tie of it.

    Each corner in one loop over the modes: its phasors, its value and the bound of the
    span that ends there, with no call that takes an array per corner (each costs a
    reference count per array: measured, the three helpers this replaced took about a
    fifth of an 8-mode evaluation). Sums in the order of a corner value (P, then the
    modes in order) and of a span bound (P's range, then each mode's `_mode_range`)."""
    n = n_modes
    width = _segment_width(n)
    modes = iw[MODES]
    values = iw[AT_VALUES]
    corners = iw[AT_CORNERS]
    corner_width = 2 * n + 1
    block_width = BOUND_BLOCK * h
    leap_width = BLOCK * h
    per_leap = BLOCK // BOUND_BLOCK
    selected = COUNTS + 3 * n_segments
    top = -1.0
    top_segment = -1
    top_j = 0
    reached = 0.0  # a value |q| provably reaches at a grid point (pass 1's lower bounds)
    evaluated = 0
    point = 0
    block = 0
    for s in range(n_segments):
        if not iw[selected + s]:
            continue
        row = SEGMENTS + s * width
        c0 = f[row + C0]
        c1 = f[row + C1]
        c2 = f[row + C2]
        c3 = f[row + C3]
        count = iw[COUNTS + s]
        n_blocks = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        # 1. the leap corners k = 0, per_leap, … ≤ n_blocks, and the runs' bounds (kept in
        # the run's first corner row until its blocks' bounds replace them)
        lazy = False  # undamped with a fast mode: pass 1 leaves the fast modes out
        fast = 0.0  # Σ |G| of those
        for i in range(n):
            m = modes + i * MODE_WIDTH
            f[m + LEAP_NOW] = 1.0
            f[m + LEAP_NOW + 1] = 0.0
            if undamped and f[m + LEAP_WIDE] != 0:
                lazy = True
                fast += f[row + OSC + 2 * n + i]
        length = f[row + LENGTH]
        polynomial = abs(c0) + length * (abs(c1) + length * (abs(c2) + length * abs(c3)))
        settled = n_blocks  # the blocks from here on are left out (damped: see below)
        for k in range(0, n_blocks + 1, per_leap):
            inside = k < n_blocks  # else the segment's last corner: kept for its run
            bounded = k >= per_leap  # the run [k − per_leap, k] ends here
            j = k * BOUND_BLOCK
            q, slope, bend = _corner_polynomial(j * h, c0, c1, c2, c3, degree)
            low, high = _span_polynomial((k - per_leap) * block_width, k * block_width,
                                         leap_width, c0, c1, c2, c3, degree)
            rest = polynomial  # damped: the envelope's bound from this corner on
            b = corners + (block + k) * corner_width
            for i in range(n):
                m = modes + i * MODE_WIDTH
                if lazy and f[m + LEAP_WIDE] != 0:  # fast: left for `_leap_chain`
                    if bounded:
                        r = f[row + OSC + 2 * n + i]  # |G|: `_mode_range` of a wide mode
                        low += -r
                        high += r
                    continue
                leap_now = complex(f[m + LEAP_NOW], f[m + LEAP_NOW + 1])
                following = leap_now * complex(f[m + LEAP], f[m + LEAP + 1])
                f[m + LEAP_NOW] = following.real
                f[m + LEAP_NOW + 1] = following.imag
                start = complex(f[m + NOW], f[m + NOW + 1])  # the last leap corner's
                now = complex(f[row + OSC + 2 * i], f[row + OSC + 2 * i + 1]) * leap_now
                f[m + NOW] = now.real
                f[m + NOW + 1] = now.imag
                if inside:
                    q += now.real
                    if undamped:
                        omega = f[m + LAM + 1]
                        slope -= omega * now.imag
                        bend -= omega * omega * now.real
                    else:
                        lam = complex(f[m + LAM], f[m + LAM + 1])
                        f1 = now * lam
                        slope += f1.real
                        bend += (f1 * lam).real
                        rest += math.sqrt(now.real * now.real + now.imag * now.imag)
                    f[b + i] = now.real
                    f[b + n + i] = now.imag
                else:
                    f[m + END] = now.real
                    f[m + END + 1] = now.imag
                if bounded:
                    if undamped:
                        r = f[row + OSC + 2 * n + i]  # |G|
                    else:
                        r = math.sqrt(start.real * start.real + start.imag * start.imag)
                    growth = f[m + LEAP_GROWTH]
                    low_i, high_i = _mode_range(f[m + LEAP_WIDE] != 0, undamped, growth,
                                                1.0 / growth, r, start, now)
                    low += low_i
                    high += high_i
            if inside:
                if lazy:  # q of the slow modes only: |q| ≥ |that| − fast
                    reached = max(reached, abs(q) - fast)
                else:
                    v = values + 3 * (point + j)
                    f[v] = q
                    f[v + 1] = slope
                    f[v + 2] = bend
                    evaluated += 1
                    if abs(q) > top:
                        top = abs(q)
                        top_segment = s
                        top_j = j
            if bounded:
                f[corners + (block + k - per_leap) * corner_width + 2 * n] = max(high, -low)
            if not undamped and inside:
                # damped: |F_i| only decays, so |q| ≤ max |P| + Σ |F_i(τ_k)| from this
                # corner on (rounding of the chain: 4ε per product, fewer than k); where
                # that is below the floor, the blocks left are (their insides and corners
                # stay unevaluated), as `_grid2` does
                rest *= 1 + BOUND_SLACK + 4 * EPS * k
                if rest < max(f[BEST], top) * KEEP - ROUNDING * f[row + BOUND]:
                    for left in range(block + k, block + n_blocks):
                        f[corners + left * corner_width + 2 * n] = -math.inf
                    settled = k
                    break
        # 2. the corners between, in the runs that can reach the floor
        whole = -1 if lazy else n_blocks  # the leap corners up to this one are whole
        chained = 0  # the fast modes' column LEAP_NOW holds e^{λ·aBh} of leap a = this
        for k0 in range(0, settled, per_leap):
            k1 = min(k0 + per_leap, n_blocks)
            b0 = corners + (block + k0) * corner_width
            if k1 - k0 == per_leap:
                bound = f[b0 + 2 * n]
                floor = max(max(f[BEST], top), reached) * KEEP - ROUNDING * f[row + BOUND]
                if not bound > floor:
                    for k in range(k0, k1):
                        f[corners + (block + k) * corner_width + 2 * n] = bound
                    continue
            # the run's leap corners whole: its start, and its end (the next run's start,
            # whose value the screen reads beside this run's last block)
            for k in (k0, k1):
                if k > whole and k % per_leap == 0 and k < n_blocks:
                    j = k * BOUND_BLOCK
                    b = corners + (block + k) * corner_width
                    _leap_chain(f, modes, n, row, k // per_leap - chained, b)
                    chained = k // per_leap
                    q, slope, bend = _leap_corner(f, modes, n, b, row, j * h, c0, c1, c2, c3,
                                                  degree)
                    v = values + 3 * (point + j)
                    f[v] = q
                    f[v + 1] = slope
                    f[v + 2] = bend
                    evaluated += 1
                    whole = k
                    if abs(q) > top or (abs(q) == top and s == top_segment and j < top_j):
                        top = abs(q)
                        top_segment = s
                        top_j = j
            if lazy and k1 == n_blocks and k1 - k0 == per_leap:  # ends at the last corner
                _leap_chain(f, modes, n, row, k1 // per_leap - chained, -1)
                chained = k1 // per_leap
            for i in range(n):
                m = modes + i * MODE_WIDTH
                f[m + NOW] = f[b0 + i]
                f[m + NOW + 1] = f[b0 + n + i]
            for k in range(k0 + 1, k1 + 1):
                leap = k - k0 == per_leap
                inside = k < n_blocks and not leap  # a corner evaluated here
                j = k * BOUND_BLOCK
                q, slope, bend = _corner_polynomial(j * h, c0, c1, c2, c3, degree)
                low, high = _span_polynomial((k - 1) * block_width, k * block_width,
                                             block_width, c0, c1, c2, c3, degree)
                b = corners + (block + k) * corner_width
                for i in range(n):
                    m = modes + i * MODE_WIDTH
                    start = complex(f[m + NOW], f[m + NOW + 1])
                    if not leap:
                        now = start * complex(f[m + CORNER_STEP], f[m + CORNER_STEP + 1])
                    elif k < n_blocks:
                        now = complex(f[b + i], f[b + n + i])
                    else:
                        now = complex(f[m + END], f[m + END + 1])
                    f[m + NOW] = now.real
                    f[m + NOW + 1] = now.imag
                    if inside:
                        q += now.real
                        if undamped:
                            omega = f[m + LAM + 1]
                            slope -= omega * now.imag
                            bend -= omega * omega * now.real
                        else:
                            lam = complex(f[m + LAM], f[m + LAM + 1])
                            f1 = now * lam
                            slope += f1.real
                            bend += (f1 * lam).real
                        f[b + i] = now.real
                        f[b + n + i] = now.imag
                    if undamped:
                        r = f[row + OSC + 2 * n + i]  # |G|
                    else:
                        r = math.sqrt(start.real * start.real + start.imag * start.imag)
                    growth = f[m + GROWTH]
                    low_i, high_i = _mode_range(f[m + WIDE] != 0, undamped, growth,
                                                1.0 / growth, r, start, now)
                    low += low_i
                    high += high_i
                if inside:
                    v = values + 3 * (point + j)
                    f[v] = q
                    f[v + 1] = slope
                    f[v + 2] = bend
                    evaluated += 1
                    # the first of equal values (a later leap corner may hold one)
                    if abs(q) > top or (abs(q) == top and s == top_segment and j < top_j):
                        top = abs(q)
                        top_segment = s
                        top_j = j
                f[corners + (block + k - 1) * corner_width + 2 * n] = max(high, -low)
        point += count
        block += n_blocks
    return top, top_segment, top_j, evaluated, max(top, reached)


@jit
def _grid(f, iw, n_segments, n_modes, h, undamped, degree):
    """q, q̇, q̈ at the points inside the blocks (w = `BOUND_BLOCK`·h) of the selected
    segments whose bound (`_corners`) exceeds their segment's floor, from the corners'
    phasors by e^{λh} from point to point; the bound's column becomes 1 for those blocks,
    0 for the others. Phasors by multiplication: e^{λh} from point to point, e^{λw} from
    corner to corner and G·e^{λ a B h} afresh every B = `BLOCK` points (rounding
    (a + b)·ε, a, b < 100 as a rule). Returns the largest |q| evaluated, the first
    (segment, j) where it is, and the number of points evaluated."""
    n = n_modes
    width = _segment_width(n)
    modes = iw[MODES]
    values = iw[AT_VALUES]
    corners = iw[AT_CORNERS]
    corner_width = 2 * n + 1
    selected = COUNTS + 3 * n_segments
    top = -1.0
    top_segment = -1
    top_j = 0
    evaluated = 0
    point = 0
    block = 0
    for s in range(n_segments):
        if not iw[selected + s]:
            continue
        row = SEGMENTS + s * width
        c0 = f[row + C0]
        c1 = f[row + C1]
        c2 = f[row + C2]
        c3 = f[row + C3]
        floor = f[row + FLOOR]
        count = iw[COUNTS + s]
        n_blocks = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        for k in range(n_blocks):
            b = corners + (block + k) * corner_width
            if not f[b + 2 * n] > floor:
                f[b + 2 * n] = 0.0
                continue
            f[b + 2 * n] = 1.0
            for i in range(n):
                f[modes + i * MODE_WIDTH + NOW] = f[b + i]
                f[modes + i * MODE_WIDTH + NOW + 1] = f[b + n + i]
            first = k * BOUND_BLOCK + 1
            stop = min(k * BOUND_BLOCK + BOUND_BLOCK, count)
            evaluated += max(stop - first, 0)
            for j in range(first, stop):
                tau = j * h
                q = c0
                slope = 0.0
                bend = 0.0
                if degree:
                    q = c0 + tau * (c1 + tau * (c2 + tau * c3))
                    slope = c1 + tau * (2 * c2 + tau * 3 * c3)
                    bend = 2 * c2 + tau * 6 * c3
                for i in range(n):
                    m = modes + i * MODE_WIDTH
                    now = (complex(f[m + NOW], f[m + NOW + 1])
                           * complex(f[m + POINT], f[m + POINT + 1]))
                    f[m + NOW] = now.real
                    f[m + NOW + 1] = now.imag
                    q += now.real
                    if undamped:
                        omega = f[m + LAM + 1]
                        slope -= omega * now.imag
                        bend -= omega * omega * now.real
                    else:
                        lam = complex(f[m + LAM], f[m + LAM + 1])
                        f1 = now * lam
                        slope += f1.real
                        bend += (f1 * lam).real
                v = values + 3 * (point + j)
                f[v] = q
                f[v + 1] = slope
                f[v + 2] = bend
                if abs(q) > top:
                    top = abs(q)
                    top_segment = s
                    top_j = j
        point += count
        block += n_blocks
    return top, top_segment, top_j, evaluated


@jit
def _grid2(f, iw, n_segments, h, undamped, degree, at_corners):
    """`_corners` and `_grid` for two modes (corners of one level), with the phasors in
    local variables (the same operations in the same order, so the same values); where
    damped, |F| at a block's start by the envelope's decay e^{−ζωw} from block to block
    (no square root per block: rounding k·ε after k blocks, far inside `ROUNDING`). Each
    point keeps q and its phasors F_i; q̇ and q̈ are computed from them only at the ends of
    the intervals screened (`_rates2`, about one point in ten), by the operations `_grid`
    uses. Where damped, the corners stop where the decaying envelope from there on cannot
    reach the floor."""
    width = _segment_width(2)
    m0 = iw[MODES]
    m1 = m0 + MODE_WIDTH
    values = iw[AT_VALUES]
    corners = iw[AT_CORNERS]
    corner_width = 5
    block_width = BOUND_BLOCK * h
    corners_per_leap = BLOCK // BOUND_BLOCK
    selected = COUNTS + 3 * n_segments
    point0 = complex(f[m0 + POINT], f[m0 + POINT + 1])
    point1 = complex(f[m1 + POINT], f[m1 + POINT + 1])
    corner0 = complex(f[m0 + CORNER_STEP], f[m0 + CORNER_STEP + 1])
    corner1 = complex(f[m1 + CORNER_STEP], f[m1 + CORNER_STEP + 1])
    leap0 = complex(f[m0 + LEAP], f[m0 + LEAP + 1])
    leap1 = complex(f[m1 + LEAP], f[m1 + LEAP + 1])
    wide0 = f[m0 + WIDE] != 0
    wide1 = f[m1 + WIDE] != 0
    growth0 = f[m0 + GROWTH]
    growth1 = f[m1 + GROWTH]
    decay0 = 1.0 / growth0
    decay1 = 1.0 / growth1
    top = -1.0
    top_segment = -1
    top_j = 0
    evaluated = 0
    point = 0
    block = 0
    for s in range(n_segments):
        if not iw[selected + s]:
            continue
        row = SEGMENTS + s * width
        c0 = f[row + C0]
        c1 = f[row + C1]
        c2 = f[row + C2]
        c3 = f[row + C3]
        g0 = complex(f[row + OSC], f[row + OSC + 1])
        g1 = complex(f[row + OSC + 2], f[row + OSC + 3])
        amplitude0 = f[row + OSC + 4]
        amplitude1 = f[row + OSC + 5]
        floor = f[row + FLOOR]
        count = iw[COUNTS + s]
        n_blocks = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        radius0 = amplitude0  # |F| at the start of the block
        radius1 = amplitude1
        leap_now0 = 1.0 + 0j
        leap_now1 = 1.0 + 0j
        now0 = 0j
        now1 = 0j
        p_start = 0.0
        bend_start = 0.0
        length = f[row + LENGTH]
        polynomial = abs(c0) + length * (abs(c1) + length * (abs(c2) + length * abs(c3)))
        for k in range(n_blocks + 1 if at_corners else n_blocks):
            first = k * BOUND_BLOCK
            if at_corners:
                last0 = now0
                last1 = now1
                if k % corners_per_leap == 0:
                    now0 = g0 * leap_now0
                    leap_now0 = leap_now0 * leap0
                    now1 = g1 * leap_now1
                    leap_now1 = leap_now1 * leap1
                else:
                    now0 = now0 * corner0
                    now1 = now1 * corner1
                stop = first + 1 if k < n_blocks else first
            else:
                b = corners + (block + k) * corner_width
                if not f[b + 4] > floor:
                    f[b + 4] = 0.0
                    continue
                f[b + 4] = 1.0
                now0 = complex(f[b], f[b + 2])
                now1 = complex(f[b + 1], f[b + 3])
                first += 1
                stop = min(k * BOUND_BLOCK + BOUND_BLOCK, count)
                evaluated += max(stop - first, 0)
            for j in range(first, stop):
                if not at_corners:
                    now0 = now0 * point0
                    now1 = now1 * point1
                q = c0
                if degree:
                    tau = j * h
                    q = c0 + tau * (c1 + tau * (c2 + tau * c3))
                q += now0.real
                q += now1.real
                v = values + 5 * (point + j)  # q̇, q̈ only where screened (`_rates2`)
                f[v] = q
                f[v + 1] = now0.real
                f[v + 2] = now0.imag
                f[v + 3] = now1.real
                f[v + 4] = now1.imag
                if abs(q) > top:
                    top = abs(q)
                    top_segment = s
                    top_j = j
            if not at_corners:
                continue
            if k < n_blocks:
                evaluated += 1
                b = corners + (block + k) * corner_width
                f[b] = now0.real
                f[b + 1] = now1.real
                f[b + 2] = now0.imag
                f[b + 3] = now1.imag
            tau = k * block_width
            p_end = c0
            bend_end = 0.0
            if degree:
                p_end = c0 + tau * (c1 + tau * (c2 + tau * c3))
                bend_end = 2 * c2 + tau * 6 * c3
            if k >= 1:  # the block between the last corner and this one
                gain = max(abs(bend_start), abs(bend_end)) * block_width * block_width / 8
                high = max(p_start, p_end) + gain
                low = min(p_start, p_end) - gain
                low_i, high_i = _mode_range(wide0, undamped, growth0, decay0, radius0, last0,
                                            now0)
                low += low_i
                high += high_i
                low_i, high_i = _mode_range(wide1, undamped, growth1, decay1, radius1, last1,
                                            now1)
                low += low_i
                high += high_i
                if not undamped:
                    radius0 *= decay0
                    radius1 *= decay1
                f[corners + (block + k - 1) * corner_width + 4] = max(high, -low)
            p_start = p_end
            bend_start = bend_end
            if not undamped and k < n_blocks:
                # damped: |F_i| only decays, so |q| ≤ max |P| + Σ |F_i(τ_k)| from this
                # corner on; where that is below the floor the blocks left are (they would
                # be left out: their insides and their corners stay unevaluated)
                rest = (polynomial + radius0 + radius1) * (1 + BOUND_SLACK + 4 * EPS * k)
                if rest < max(f[BEST], top) * KEEP - ROUNDING * f[row + BOUND]:
                    for left in range(block + k, block + n_blocks):
                        f[corners + left * corner_width + 4] = -math.inf
                    break
        point += count
        block += n_blocks
    return top, top_segment, top_j, evaluated


# --- steps 1–3 for the selected segments ---------------------------------------------------


@jit
def _refine(f, row, n_modes, modes, undamped, low, high, f_low, f_high, g_low, g_high):
    """The crest (τ, q) in a single-root bracket of the segment in ``row``: safeguarded
    Halley on q̇ = 0 (`refine.refine_roots`)."""
    two = n_modes == 2
    g0, g1, lam0, lam1 = _two(f, row, n_modes, modes)
    reach = max(f[modes + MODULUS], f[modes + MODE_WIDTH + MODULUS]) if two else 0.0
    z0 = 0j
    z1 = 0j
    at = math.nan  # where z0, z1 hold F_i
    c0 = f[row + C0]
    c1 = f[row + C1]
    c2 = f[row + C2]
    c3 = f[row + C3]
    width = high - low
    x = low + width * _hermite_root(f_low, f_high, g_low * width, g_high * width)
    value = 0.0
    for _ in range(NEWTON_ITERATIONS):
        q, f1, slope, bend = _polynomial(c0, c1, c2, c3, x)
        if two:
            # the phasors carried from the last point by a short series where the step is
            # small (the iteration's second and later steps, as a rule), else afresh
            delta = x - at
            if abs(delta) * reach <= SERIES_REACH:
                z0 = z0 * _small_step(lam0, delta)
                z1 = z1 * _small_step(lam1, delta)
            else:
                z0, z1 = _phasors2(g0, g1, lam0, lam1, x, undamped)
            at = x
            s0, s1, s2, s3 = _sums2(z0, z1, lam0, lam1, undamped)
        else:
            s0, s1, s2, s3 = _modes(f, row, n_modes, modes, x, 3, undamped)
        q += s0
        f1 += s1
        slope += s2
        bend += s3
        if _sign(f1) == _sign(f_low):
            low = x
            f_low = f1
        else:
            high = x
        denominator = 2 * slope * slope - f1 * bend
        step = 2 * f1 * slope / denominator if denominator != 0 else math.inf
        if not (math.isfinite(step) and abs(step) < width):
            step = f1 / slope if slope != 0 else math.inf
        trial = x - step
        inside = trial >= low and trial <= high
        tolerance = max(NEWTON_STEP_ULPS * EPS * abs(x), NEWTON_STEP_TOLERANCE * width)
        done = (abs(step) <= tolerance and inside) or f1 == 0 or (high - low <= tolerance)
        exact = 0.0 if f1 == 0 else (-step if inside else 0.0)
        value = q + exact * (f1 + exact * (slope / 2 + exact * bend / 6))
        if inside:
            x = trial
        elif not done:
            x = 0.5 * (low + high)
        if done:
            break
    return x, value


@jit
def _subdivide(f, iw, n_segments, n_modes, n_intervals, undamped):
    """One round of `refine.subdivide`: the ambiguous intervals sampled at `POINTS` points
    (true values: they raise the best), their parts screened again. The number of new
    ambiguous intervals (now the current ones), or minus what ran out."""
    width = _segment_width(n_modes)
    modes = iw[MODES]
    two = n_modes == 2
    intervals = iw[AT_INTERVALS]
    samples = iw[AT_SAMPLES]
    best = f[BEST]
    best_tau = f[BEST_TAU]
    best_segment = iw[BEST_SEGMENT]
    for k in range(n_intervals):
        s = int(f[intervals + 3 * k])
        start = f[intervals + 3 * k + 1]
        stop = f[intervals + 3 * k + 2]
        row = SEGMENTS + s * width
        g0, g1, lam0, lam1 = _two(f, row, n_modes, modes)
        for p in range(POINTS):
            tau = start + (stop - start) * (p / SUBDIVISIONS)
            q, slope, bend, _ = _polynomial(f[row + C0], f[row + C1], f[row + C2],
                                            f[row + C3], tau)
            if two:
                s0, s1, s2, _ = _modes2(g0, g1, lam0, lam1, tau, 2, undamped)
            else:
                s0, s1, s2, _ = _modes(f, row, n_modes, modes, tau, 2, undamped)
            q += s0
            slope += s1
            bend += s2
            a = samples + 4 * (k * POINTS + p)
            f[a] = tau
            f[a + 1] = q
            f[a + 2] = slope
            f[a + 3] = bend
            best, best_tau, best_segment = _better(best, best_tau, best_segment, s, tau, abs(q))
    f[BEST] = best
    f[BEST_TAU] = best_tau
    iw[BEST_SEGMENT] = best_segment
    limit = best * KEEP
    fresh = iw[AT_FRESH]
    brackets = iw[AT_BRACKETS]
    n_brackets = iw[N_BRACKETS]
    n_fresh = 0
    for k in range(n_intervals):
        s = int(f[intervals + 3 * k])
        row = SEGMENTS + s * width
        m2 = f[row + CURVATURE]
        m3 = f[row + THIRD]
        for p in range(SUBDIVISIONS):
            a = samples + 4 * (k * POINTS + p)
            b = a + 4
            kind, reach = _screen(f[a], f[b], f[a + 1], f[b + 1], f[a + 2], f[b + 2],
                                  f[a + 3], f[b + 3], m2, m3, limit, best)
            if kind == 1:
                if n_fresh == iw[HOLDS_INTERVALS]:
                    return -FULL_INTERVALS
                r = fresh + 3 * n_fresh
                f[r] = s
                f[r + 1] = f[a]
                f[r + 2] = f[b]
                n_fresh += 1
            elif kind == 2:
                if n_brackets == iw[HOLDS_BRACKETS]:
                    return -FULL_BRACKETS
                r = brackets + 8 * n_brackets
                f[r] = s
                f[r + 1] = f[a]
                f[r + 2] = f[b]
                f[r + 3] = f[a + 2]
                f[r + 4] = f[b + 2]
                f[r + 5] = f[a + 3]
                f[r + 6] = f[b + 3]
                f[r + 7] = reach
                n_brackets += 1
            elif kind == 3:
                if not (_add_crest(f, iw, s, f[a], abs(f[a + 1]))
                        and _add_crest(f, iw, s, f[b], abs(f[b + 1]))):
                    return -FULL_CRESTS
    iw[N_BRACKETS] = n_brackets
    iw[AT_INTERVALS] = fresh
    iw[AT_FRESH] = intervals
    return n_fresh


@jit
def _phase(f, iw, n_segments, n_modes, h, undamped, degree):
    """Grid, screen, subdivide and refine the selected segments (one pass of `peak_abs`);
    `DONE` or what ran out.

    The grid is evaluated block by block (`BOUND_BLOCK` intervals): first at the blocks'
    corners, with a rigorous bound on |q| over each block; the points inside only for the
    blocks whose bound can reach the best value so far. A block left out holds no value
    within `TIE_TOLERANCE` of the maximum, so the answer is that of the whole grid."""
    width = _segment_width(n_modes)
    modes = iw[MODES]
    two = n_modes == 2
    selected = COUNTS + 3 * n_segments
    total = 0
    n_blocks = 0
    for s in range(n_segments):
        if iw[selected + s]:
            total += iw[COUNTS + s]
            n_blocks += (iw[COUNTS + s] + BOUND_BLOCK - 1) // BOUND_BLOCK
    if total == 0:
        return DONE
    if total > iw[HOLDS_POINTS] or n_blocks > iw[HOLDS_BLOCKS]:
        iw[NEEDED_POINTS] = total
        iw[NEEDED_BLOCKS] = n_blocks
        return FULL_POINTS
    if two:
        top, top_segment, top_j, at_corners = _grid2(f, iw, n_segments, h, undamped, degree,
                                                     True)
        reached = top
    else:
        top, top_segment, top_j, at_corners, reached = _corners(f, iw, n_segments, n_modes,
                                                                h, undamped, degree)
    reachable = max(f[BEST], reached) * KEEP
    for s in range(n_segments):
        row = SEGMENTS + s * width
        f[row + FLOOR] = reachable - ROUNDING * f[row + BOUND]
    if two:
        top_inside, segment_inside, j_inside, inside_points = _grid2(
            f, iw, n_segments, h, undamped, degree, False)
    else:
        top_inside, segment_inside, j_inside, inside_points = _grid(
            f, iw, n_segments, n_modes, h, undamped, degree)
    iw[TALLY_POINTS] += total
    iw[TALLY_EVALUATED] += at_corners + inside_points
    # the best grid value raises the best (the first of equal ones, as numpy's argmax)
    if top_inside > top or (top_inside == top and segment_inside >= 0 and (
            segment_inside < top_segment
            or (segment_inside == top_segment and j_inside < top_j))):
        top, top_segment, top_j = top_inside, segment_inside, j_inside
    if top_segment >= 0 and top > f[BEST]:
        f[BEST] = top
        f[BEST_TAU] = top_j * h
        iw[BEST_SEGMENT] = top_segment

    # intervals [j·h, (j+1)·h ∧ L] with an end that could reach the best value
    limit = f[BEST] * KEEP
    best = f[BEST]
    values = iw[AT_VALUES]
    value_width = _value_width(n_modes)
    corners = iw[AT_CORNERS]
    corner_width = 2 * n_modes + 1
    intervals = iw[AT_INTERVALS]
    brackets = iw[AT_BRACKETS]
    lam0 = complex(f[modes + LAM], f[modes + LAM + 1])
    lam1 = lam0
    if two:
        lam1 = complex(f[modes + MODE_WIDTH + LAM], f[modes + MODE_WIDTH + LAM + 1])
    n_intervals = 0
    n_brackets = 0
    offset = 0
    block = 0
    for s in range(n_segments):
        if not iw[selected + s]:
            continue
        row = SEGMENTS + s * width
        c1 = f[row + C1]
        c2 = f[row + C2]
        c3 = f[row + C3]
        count = iw[COUNTS + s]
        m2 = f[row + CURVATURE]
        m3 = f[row + THIRD]
        threshold = limit - (m2 * h**2 / 8 + ROUNDING * f[row + BOUND])
        end_hot = abs(f[row + Q_END]) > threshold
        n_blocks_s = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        rated = -1  # the grid point whose q̇, q̈ are in slope_b, bend_b (two modes)
        slope_b = 0.0
        bend_b = 0.0
        for k_block in range(n_blocks_s):
            if not f[corners + (block + k_block) * corner_width + 2 * n_modes]:
                continue  # a block that cannot reach the best value
            start = k_block * BOUND_BLOCK
            for j in range(start, min(start + BOUND_BLOCK, count)):
                v = values + value_width * (offset + j)
                last = j + 1 >= count
                hot = abs(f[v]) > threshold
                if last:
                    hot = hot or end_hot
                else:
                    hot = hot or abs(f[v + value_width]) > threshold
                if not hot:
                    continue
                tau_a = j * h
                q_a = f[v]
                if not two:
                    slope_a = f[v + 1]
                    bend_a = f[v + 2]
                elif rated == j:
                    slope_a = slope_b
                    bend_a = bend_b
                else:
                    slope_a, bend_a = _rates2(tau_a, c1, c2, c3, degree, undamped,
                                              complex(f[v + 1], f[v + 2]),
                                              complex(f[v + 3], f[v + 4]), lam0, lam1)
                if last:
                    tau_b = f[row + LENGTH]
                    _, slope_b, bend_b, _ = _polynomial(f[row + C0], f[row + C1], f[row + C2],
                                                        f[row + C3], tau_b)
                    if two:
                        g0, g1, _, _ = _two(f, row, n_modes, modes)
                        _, s1, s2, _ = _modes2(g0, g1, lam0, lam1, tau_b, 2, undamped)
                    else:
                        _, s1, s2, _ = _modes(f, row, n_modes, modes, tau_b, 2, undamped)
                    slope_b += s1
                    bend_b += s2
                    q_b = f[row + Q_END]
                else:
                    tau_b = tau_a + h
                    w = v + value_width
                    q_b = f[w]
                    if two:
                        slope_b, bend_b = _rates2((j + 1) * h, c1, c2, c3, degree, undamped,
                                                  complex(f[w + 1], f[w + 2]),
                                                  complex(f[w + 3], f[w + 4]), lam0, lam1)
                        rated = j + 1
                    else:
                        slope_b = f[w + 1]
                        bend_b = f[w + 2]
                kind, reach = _screen(tau_a, tau_b, q_a, q_b, slope_a, slope_b, bend_a, bend_b,
                                      m2, m3, limit, best)
                if kind == 1:
                    if n_intervals == iw[HOLDS_INTERVALS]:
                        return FULL_INTERVALS
                    r = intervals + 3 * n_intervals
                    f[r] = s
                    f[r + 1] = tau_a
                    f[r + 2] = tau_b
                    n_intervals += 1
                elif kind == 2:
                    if n_brackets == iw[HOLDS_BRACKETS]:
                        return FULL_BRACKETS
                    r = brackets + 8 * n_brackets
                    f[r] = s
                    f[r + 1] = tau_a
                    f[r + 2] = tau_b
                    f[r + 3] = slope_a
                    f[r + 4] = slope_b
                    f[r + 5] = bend_a
                    f[r + 6] = bend_b
                    f[r + 7] = reach
                    n_brackets += 1
                elif kind == 3:  # flat: its ends (true values) are its crests
                    if not (_add_crest(f, iw, s, tau_a, abs(q_a))
                            and _add_crest(f, iw, s, tau_b, abs(q_b))):
                        return FULL_CRESTS
        offset += count
        block += n_blocks_s
    iw[N_BRACKETS] = n_brackets

    # 2–3. subdivide ambiguous intervals, round by round (`refine.subdivide`)
    for _ in range(MAX_ROUNDS):
        if n_intervals == 0:
            break
        n_intervals = _subdivide(f, iw, n_segments, n_modes, n_intervals, undamped)
        if n_intervals < 0:
            return -n_intervals

    # the crest of every bracket that can still reach the best value
    limit = f[BEST] * KEEP
    brackets = iw[AT_BRACKETS]
    for k in range(iw[N_BRACKETS]):
        r = brackets + 8 * k
        if not f[r + 7] > limit:
            continue
        s = int(f[r])
        x, value = _refine(f, SEGMENTS + s * width, n_modes, modes, undamped, f[r + 1],
                           f[r + 2], f[r + 3], f[r + 4], f[r + 5], f[r + 6])
        if not _add_crest(f, iw, s, x, abs(value)):
            return FULL_CRESTS
    iw[N_BRACKETS] = 0
    return DONE


# --- one case ----------------------------------------------------------------------------


@jit
def _search_case(f, iw, n_segments, n_modes, window, undamped, degree, jumps):
    """The earliest crest within `TIE_TOLERANCE` of the maximum of |q| (into
    ``iw[RESULT_SEGMENT]``, ``f[RESULT_TAU]``) for the case in f; `DONE`, or what ran
    out (the search is then incomplete: `_chunk` repeats it with more room)."""
    width = _segment_width(n_modes)
    modes = iw[MODES]
    analytic = COUNTS + n_segments
    gridded = COUNTS + 2 * n_segments
    selected = COUNTS + 3 * n_segments
    f[BEST] = 0.0  # nothing seen yet: best 0 (|q| ≥ 0) at the rest (segment −1)
    f[BEST_TAU] = 0.0
    iw[BEST_SEGMENT] = -1
    iw[N_CRESTS] = 0
    iw[N_BRACKETS] = 0

    # 0. knot values and the window's end
    if not _knot_values(f, iw, n_segments, n_modes, window, undamped, jumps):
        return FULL_CRESTS

    # bounds on |q|, |q̈|, |q⃛| per segment; single-mode segments solved outright
    slack = 1 + BOUND_SLACK
    for i in range(n_modes):
        m = modes + i * MODE_WIDTH
        f[m + MODULUS] = abs(complex(f[m + LAM], f[m + LAM + 1]))
    any_analytic = False
    for s in range(n_segments):
        row = SEGMENTS + s * width
        length = f[row + LENGTH]
        magnitude = abs(f[row + C0])
        curve = 0.0
        cube = 0.0
        nonzero = 0
        amplitude_sum = 0.0
        for i in range(n_modes):
            re = f[row + OSC + 2 * i]
            im = f[row + OSC + 2 * i + 1]
            amplitude = math.sqrt(re * re + im * im)
            f[row + OSC + 2 * n_modes + i] = amplitude
            omega = f[modes + i * MODE_WIDTH + MODULUS]
            second = amplitude * (omega * omega)
            amplitude_sum += amplitude
            curve += second
            cube += second * omega
            if re != 0 or im != 0:
                nonzero += 1
        magnitude += amplitude_sum
        constant = True
        if degree:
            c1 = f[row + C1]
            c2 = f[row + C2]
            c3 = f[row + C3]
            magnitude += length * (abs(c1) + length * (abs(c2) + length * abs(c3)))
            curve += max(abs(2 * c2), abs(2 * c2 + 6 * c3 * length))
            cube += 6 * abs(c3)
            constant = c1 == 0 and c2 == 0 and c3 == 0
        f[row + BOUND] = magnitude * slack
        f[row + CURVATURE] = curve * slack
        f[row + THIRD] = cube * slack
        solved = undamped and nonzero <= 1 and constant and length > 0
        iw[analytic + s] = solved
        any_analytic = any_analytic or solved
    if any_analytic:
        for s in range(n_segments):
            if iw[analytic + s] and not _single_mode(f, iw, s, n_modes):
                return FULL_CRESTS
        for s in range(n_segments):  # the ends as values (`solve_single_mode`)
            if iw[analytic + s] and abs(f[SEGMENTS + s * width + Q_START]) > f[BEST]:
                f[BEST] = abs(f[SEGMENTS + s * width + Q_START])
                f[BEST_TAU] = 0.0
                iw[BEST_SEGMENT] = s
        for s in range(n_segments):
            row = SEGMENTS + s * width
            if iw[analytic + s] and abs(f[row + Q_END]) > f[BEST]:
                f[BEST] = abs(f[row + Q_END])
                f[BEST_TAU] = f[row + LENGTH]
                iw[BEST_SEGMENT] = s

    # 1. the grid step; the most promising segment first, then the rest
    fastest = 0.0
    for i in range(n_modes):
        fastest = max(fastest, f[modes + i * MODE_WIDTH + MODULUS])
    by_period = TWO_PI / fastest if fastest > 0 else math.inf
    step = min(by_period / POINTS_PER_PERIOD, window / POINTS_PER_WINDOW)
    _block_constants(f, iw, n_modes, step)
    first = 0
    score = -math.inf
    for s in range(n_segments):
        row = SEGMENTS + s * width
        count = math.ceil(f[row + LENGTH] / step)
        iw[COUNTS + s] = count
        iw[gridded + s] = count > 0 and iw[analytic + s] == 0
        iw[selected + s] = False
        if iw[gridded + s] and f[row + BOUND] > score:
            score = f[row + BOUND]
            first = s
    if iw[gridded + first] and f[SEGMENTS + first * width + BOUND] > f[BEST] * KEEP:
        iw[selected + first] = True
        status = _phase(f, iw, n_segments, n_modes, step, undamped, degree)
        if status != DONE:
            return status
    limit = f[BEST] * KEEP
    for s in range(n_segments):
        iw[selected + s] = (iw[gridded + s] != 0 and s != first
                            and f[SEGMENTS + s * width + BOUND] > limit)
    status = _phase(f, iw, n_segments, n_modes, step, undamped, degree)
    if status != DONE:
        return status

    # the earliest crest within TIE_TOLERANCE of the maximum (`earliest_top_crest`)
    segment = iw[BEST_SEGMENT]
    tau = f[BEST_TAU]
    top_value = f[BEST]
    if top_value > 0:
        earliest = math.inf
        chosen = -1.0
        floor = top_value * (1 - TIE_TOLERANCE)
        crests = iw[AT_CRESTS]
        for k in range(iw[N_CRESTS]):
            c = crests + 3 * k
            if f[c + 2] >= floor:
                s = int(f[c])
                row = SEGMENTS + s * width
                time = f[row + T_START] + f[c + 1]
                later = False
                if jumps:  # a knot's two limits share its time; the larger, the right
                    if f[c + 1] == f[row + LENGTH]:
                        time = (min(f[row + width + T_START], window) if s + 1 < n_segments
                                else window)
                    later = time == earliest and (f[c + 2] > chosen or (
                        f[c + 2] == chosen and s > segment))
                if time < earliest or later:
                    earliest = time
                    chosen = f[c + 2]
                    segment = s
                    tau = f[c + 1]
    iw[RESULT_SEGMENT] = segment
    f[RESULT_TAU] = tau
    return DONE


@jit
def _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps, first, stop,
           out_segment, out_tau, tally):
    """Cases first … stop − 1 with one pair of workspaces; ``tally`` (3,) adds the grid
    points of the cases' grids, the points evaluated (corners and blocks' insides) and the
    number of times a case was searched again with more room."""
    n_segments = t_start.shape[0]
    n_modes = lam.shape[0]
    width = _segment_width(n_modes)
    iw = np.zeros(COUNTS + 4 * n_segments, dtype=np.int64)
    points = 512
    blocks = 160
    crests = 32
    intervals = 32
    brackets = 32
    f = np.empty(_layout(iw, n_segments, n_modes, points, blocks, crests, intervals,
                         brackets))
    again = 0
    for c in range(first, stop):
        tallied_points = iw[TALLY_POINTS]
        tallied_evaluated = iw[TALLY_EVALUATED]
        while True:
            for s in range(n_segments):  # the case into f
                row = SEGMENTS + s * width
                f[row + T_START] = t_start[s, c]
                f[row + LENGTH] = t_length[s, c]
                f[row + C0] = poly[0, s, c]
                if degree:  # else τ's powers are 0 in every case (`Coordinate.degree`)
                    f[row + C1] = poly[1, s, c]
                    f[row + C2] = poly[2, s, c]
                    f[row + C3] = poly[3, s, c]
                else:
                    f[row + C1] = 0.0
                    f[row + C2] = 0.0
                    f[row + C3] = 0.0
                for i in range(n_modes):
                    f[row + OSC + 2 * i] = osc[i, s, c].real
                    f[row + OSC + 2 * i + 1] = osc[i, s, c].imag
            for i in range(n_modes):
                f[iw[MODES] + i * MODE_WIDTH + LAM] = lam[i, c].real
                f[iw[MODES] + i * MODE_WIDTH + LAM + 1] = lam[i, c].imag
            status = _search_case(f, iw, n_segments, n_modes, window[c], undamped, degree,
                                  jumps)
            if status == DONE:
                break
            # more room, and the case again from the start (outside the hot loops)
            again += 1
            iw[TALLY_POINTS] = tallied_points
            iw[TALLY_EVALUATED] = tallied_evaluated
            if status == FULL_POINTS:
                points = max(2 * points, iw[NEEDED_POINTS])
                blocks = max(2 * blocks, iw[NEEDED_BLOCKS])
            elif status == FULL_CRESTS:
                crests *= 2
            elif status == FULL_INTERVALS:
                intervals *= 2
            else:
                brackets *= 2
            f = np.empty(_layout(iw, n_segments, n_modes, points, blocks, crests,
                                 intervals, brackets))
        out_segment[c] = iw[RESULT_SEGMENT]
        out_tau[c] = f[RESULT_TAU]
    tally[0] += iw[TALLY_POINTS]
    tally[1] += iw[TALLY_EVALUATED]
    tally[2] += again


@jit
def search_batch(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps, first,
                 stop, out_segment, out_tau, tally):
    """Cases ``first`` … ``stop`` − 1 of a batch, one after the other, the arrays as
    `Coordinate` holds them (C order, no copies): (S, n), (S, n), (4, S, n), (M, S, n)
    complex, (M, n) complex, (n,); ``jumps`` as `Coordinate.jumps`; ``tally`` (3,) int64
    adds the grid points, the points evaluated and the cases searched again (`_chunk`)."""
    _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps, first, stop,
           out_segment, out_tau, tally)


@numba.njit(cache=True, parallel=True, nogil=True)
def search_batch_parallel(t_start, t_length, poly, osc, lam, window, undamped, degree,
                          jumps, chunks, out_segment, out_tau, tally):
    """`search_batch` on all cases in ``chunks`` chunks over the threads (compiled on
    first use only)."""
    n = t_start.shape[1]
    tallies = np.zeros((chunks, 3), dtype=np.int64)
    for chunk in numba.prange(chunks):
        _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps,
               chunk * n // chunks, (chunk + 1) * n // chunks, out_segment, out_tau,
               tallies[chunk])
    for chunk in range(chunks):
        tally[0] += tallies[chunk, 0]
        tally[1] += tallies[chunk, 1]
        tally[2] += tallies[chunk, 2]
