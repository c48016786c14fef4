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
below the best value so far times `KEEP` is left out (`_grid`), which changes nothing:
every value in it is below the tie floor, so it could neither raise the best nor be a
crest within `TIE_TOLERANCE` of it.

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

jit = numba.njit(cache=True, fastmath=False, nogil=True)
inline = numba.njit(cache=True, fastmath=False, nogil=True, inline="always")
"""For the helpers called per grid point or block: no call boundary (numba counts the
references of every array handed across one)."""

# --- the running best value and the crests of one case ---------------------------------
# state: float array [best, best_tau]; best_segment in an int array [best_segment, n_crests]
# crests: (capacity, 3) float array of (segment, τ, |q|)


@jit
def _offer(state, index, segment, tau, magnitude):
    if magnitude > state[0]:
        state[0] = magnitude
        state[1] = tau
        index[0] = segment


@jit
def _room(state, index, crests):
    """``crests`` with room for one more: those that can no longer qualify dropped, or
    a bigger buffer (called only when it is full)."""
    n = index[1]
    floor = state[0] * (1 - TIE_TOLERANCE)
    kept = 0
    for k in range(n):
        if crests[k, 2] >= floor:
            crests[kept, 0] = crests[k, 0]
            crests[kept, 1] = crests[k, 1]
            crests[kept, 2] = crests[k, 2]
            kept += 1
    index[1] = kept
    if kept < crests.shape[0]:
        return crests
    bigger = np.empty((2 * kept, 3))
    bigger[:kept] = crests[:kept]
    return bigger


@jit
def _crest(state, index, crests, segment, tau, magnitude):
    """Offer a crest and keep it (``crests`` has room: `_room`)."""
    _offer(state, index, segment, tau, magnitude)
    n = index[1]
    crests[n, 0] = segment
    crests[n, 1] = tau
    crests[n, 2] = magnitude
    index[1] = n + 1


# --- the coordinate at a point ---------------------------------------------------------


@jit
def _at(poly, osc, lam, segment, tau, orders, undamped, out):
    """q, q̇, … up to ``orders`` at τ on ``segment`` into out[0..orders] (`Coordinate.at`)."""
    c0 = poly[segment, 0]
    c1 = poly[segment, 1]
    c2 = poly[segment, 2]
    c3 = poly[segment, 3]
    out[0] = c0 + tau * (c1 + tau * (c2 + tau * c3))
    if orders >= 1:
        out[1] = c1 + tau * (2 * c2 + tau * 3 * c3)
    if orders >= 2:
        out[2] = 2 * c2 + tau * 6 * c3
    if orders >= 3:
        out[3] = 6 * c3
    n_modes = lam.shape[0]
    if undamped:
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        s3 = 0.0
        for i in range(n_modes):
            g = osc[segment, i]
            omega = lam[i].imag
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
        out[0] += s0
        if orders >= 1:
            out[1] += -s1
        if orders >= 2:
            out[2] += -s2
        if orders >= 3:
            out[3] += s3
    else:
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        s3 = 0.0
        for i in range(n_modes):
            z = osc[segment, i] * np.exp(lam[i] * tau)
            s0 += z.real
            if orders >= 1:
                z = z * lam[i]
                s1 += z.real
            if orders >= 2:
                z = z * lam[i]
                s2 += z.real
            if orders >= 3:
                z = z * lam[i]
                s3 += z.real
        out[0] += s0
        if orders >= 1:
            out[1] += s1
        if orders >= 2:
            out[2] += s2
        if orders >= 3:
            out[3] += s3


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


@jit
def _refine(poly, osc, lam, undamped, segment, low, high, f_low, f_high, g_low, g_high, work):
    """The crest (τ, q) in a single-root bracket: safeguarded Halley on q̇ = 0."""
    width = high - low
    x = low + width * _hermite_root(f_low, f_high, g_low * width, g_high * width)
    value = 0.0
    for _ in range(NEWTON_ITERATIONS):
        _at(poly, osc, lam, segment, x, 3, undamped, work)
        q = work[0]
        f = work[1]
        slope = work[2]
        bend = work[3]
        if _sign(f) == _sign(f_low):
            low = x
            f_low = f
        else:
            high = x
        denominator = 2 * slope * slope - f * bend
        step = 2 * f * slope / denominator if denominator != 0 else math.inf
        if not (math.isfinite(step) and abs(step) < width):
            step = f / slope if slope != 0 else math.inf
        trial = x - step
        inside = trial >= low and trial <= high
        tolerance = max(NEWTON_STEP_ULPS * EPS * abs(x), NEWTON_STEP_TOLERANCE * width)
        done = (abs(step) <= tolerance and inside) or f == 0 or (high - low <= tolerance)
        exact = 0.0 if f == 0 else (-step if inside else 0.0)
        value = q + exact * (f + exact * (slope / 2 + exact * bend / 6))
        if inside:
            x = trial
        elif not done:
            x = 0.5 * (low + high)
        if done:
            break
    return x, value


# --- one case ------------------------------------------------------------------------
# Buffers that grow, handed down and back (numba has no cheap growable container):
# crests (·, 3): segment, τ, |q|; values (·, 3): q, q̇, q̈ at the grid points;
# ambiguous, fresh (·, 3): segment, τ_a, τ_b; brackets (·, 8): segment, τ_a, τ_b, q̇_a,
# q̇_b, q̈_a, q̈_b, reach; flats, found (·, 3): segment, τ, q; samples (·, 4): τ, q, q̇, q̈.


@jit
def _ensure(buffer, rows):
    if rows <= buffer.shape[0]:
        return buffer
    bigger = np.empty((max(rows, 2 * buffer.shape[0]), buffer.shape[1]))
    bigger[:buffer.shape[0]] = buffer
    return bigger


@inline
def _mode_range(wide, undamped, growth, amplitude, start, stop):
    """(lowest, highest) of Re F over a block from F at its ends, F = G·e^{λτ} with phase
    advancing by ω·w ≤ π: Re F is ±|F| where the phase passes 0 or π, else it is at an end
    (scaled by the envelope's growth e^{ζωw} over the block where damped)."""
    if undamped:
        r = amplitude
    else:
        r = math.sqrt(start.real * start.real + start.imag * start.imag)
    if wide:
        return -r, r
    slack = ARC_SLACK * r
    if start.imag <= slack and stop.imag >= -slack:  # the phase passes 0
        high = r
    elif undamped:
        high = max(start.real, stop.real)
    else:
        high = max(start.real, stop.real * growth)
        if high < 0:
            high = max(start.real / growth, stop.real)
    if start.imag >= -slack and stop.imag <= slack:  # … passes π
        low = -r
    elif undamped:
        low = min(start.real, stop.real)
    else:
        low = min(start.real, stop.real * growth)
        if low > 0:
            low = min(start.real / growth, stop.real)
    return low, high


@jit
def _grid(selected, poly, osc, lam, undamped, degree, h, counts, values, corners, phasor,
          block_work, amplitudes, floor, at_corners):
    """q, q̇, q̈ on the grids τ_j = j·h of the selected segments, block by block
    (w = `BOUND_BLOCK`·h); the largest |q| evaluated.

    ``at_corners``: at the corners τ = k·w only, with the phasors there and per block
    [k·w, (k + 1)·w] a rigorous bound on |q| (in the corner's last column). Else at the
    points inside the blocks whose bound exceeds ``floor`` (per segment), from the corner's
    phasors; the last column becomes 1 for those blocks, 0 for the others. Phasors by
    multiplication: e^{λh} from point to point, e^{λw} from corner to corner and
    G·e^{λ a B h} afresh every B = `BLOCK` points (rounding (a + b)·ε, a, b < 100 as a
    rule). ``phasor`` (6M,): now, at the last corner, e^{λw}, e^{λ a B h}, e^{λBh}, e^{λh}
    (the last three set by `_block_constants`); ``block_work`` (2M,): e^{ζωw} and whether
    ω·w may exceed π (then the plain bound). Returns the largest |q| evaluated, the first
    (segment, j) where it is, and the number of points evaluated."""
    n = lam.shape[0]
    width = BOUND_BLOCK * h
    corners_per_leap = BLOCK // BOUND_BLOCK
    top = -1.0
    top_segment = -1
    top_j = 0
    evaluated = 0
    point = 0
    block = 0
    for s in range(selected.shape[0]):
        if not selected[s]:
            continue
        c0 = poly[s, 0]
        c1 = poly[s, 1]
        c2 = poly[s, 2]
        c3 = poly[s, 3]
        count = counts[s]
        n_blocks = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        for i in range(n):
            phasor[3 * n + i] = 1.0
        p_start = 0.0
        bend_start = 0.0
        for k in range(n_blocks + 1 if at_corners else n_blocks):
            first = k * BOUND_BLOCK
            if at_corners:
                for i in range(n):
                    phasor[n + i] = phasor[i]
                    if k % corners_per_leap == 0:
                        phasor[i] = osc[s, i] * phasor[3 * n + i]
                        phasor[3 * n + i] = phasor[3 * n + i] * phasor[4 * n + i]
                    else:
                        phasor[i] = phasor[i] * phasor[2 * n + i]
                stop = first + 1 if k < n_blocks else first
            else:
                b = block + k
                if not corners[b, 2 * n] > floor[s]:
                    corners[b, 2 * n] = 0.0
                    continue
                corners[b, 2 * n] = 1.0
                for i in range(n):
                    phasor[i] = complex(corners[b, i], corners[b, n + i])
                first += 1
                stop = min(k * BOUND_BLOCK + BOUND_BLOCK, count)
                evaluated += max(stop - first, 0)
            for j in range(first, stop):
                if not at_corners:
                    for i in range(n):
                        phasor[i] = phasor[i] * phasor[5 * n + i]
                tau = j * h
                q = c0
                slope = 0.0
                bend = 0.0
                if degree:
                    q = c0 + tau * (c1 + tau * (c2 + tau * c3))
                    slope = c1 + tau * (2 * c2 + tau * 3 * c3)
                    bend = 2 * c2 + tau * 6 * c3
                if undamped:
                    for i in range(n):
                        f = phasor[i]
                        omega = lam[i].imag
                        q += f.real
                        slope -= omega * f.imag
                        bend -= omega * omega * f.real
                else:
                    for i in range(n):
                        f = phasor[i]
                        q += f.real
                        f1 = f * lam[i]
                        slope += f1.real
                        bend += (f1 * lam[i]).real
                values[point + j, 0] = q
                values[point + j, 1] = slope
                values[point + j, 2] = bend
                if abs(q) > top:
                    top = abs(q)
                    top_segment = s
                    top_j = j
            if not at_corners:
                continue
            evaluated += 1 if k < n_blocks else 0
            if k < n_blocks:
                for i in range(n):
                    corners[block + k, i] = phasor[i].real
                    corners[block + k, n + i] = phasor[i].imag
            tau = k * width
            p_end = c0
            bend_end = 0.0
            if degree:
                p_end = c0 + tau * (c1 + tau * (c2 + tau * c3))
                bend_end = 2 * c2 + tau * 6 * c3
            if k >= 1:  # the block between the last corner and this one
                gain = max(abs(bend_start), abs(bend_end)) * width * width / 8
                high = max(p_start, p_end) + gain
                low = min(p_start, p_end) - gain
                for i in range(n):
                    low_i, high_i = _mode_range(block_work[n + i] != 0, undamped,
                                                block_work[i], amplitudes[s, i],
                                                phasor[n + i], phasor[i])
                    low += low_i
                    high += high_i
                corners[block + k - 1, 2 * n] = max(high, -low)
            p_start = p_end
            bend_start = bend_end
        point += count
        block += n_blocks
    return top, top_segment, top_j, evaluated


@jit
def _block_constants(lam, h, phasor, block_work):
    """e^{λw}, e^{λBh}, e^{λh} (w = `BOUND_BLOCK`·h, B = `BLOCK`) into ``phasor``, e^{ζωw}
    and the wide-arc flags into ``block_work``, for `_grid` (once per case)."""
    n = lam.shape[0]
    width = BOUND_BLOCK * h
    for i in range(n):
        # powers by squaring (rounding 4ε and 16ε, far inside `ROUNDING`)
        point = np.exp(lam[i] * h)
        phasor[5 * n + i] = point
        corner = point
        for _ in range(CORNER_SQUARINGS):
            corner = corner * corner
        phasor[2 * n + i] = corner
        leap = corner
        for _ in range(LEAP_SQUARINGS):
            leap = leap * leap
        phasor[4 * n + i] = leap
        # e^{ζωw}: the envelope's growth over a block
        block_work[i] = math.exp(-lam[i].real * width) if lam[i].real != 0 else 1.0
        block_work[n + i] = 0.0 if lam[i].imag * width <= math.pi * (1 - ARC_SLACK) else 1.0


@jit
def _phase(selected, t_length, poly, osc, lam, undamped, degree, h, counts, bound,
           curvature, third, end_values, amplitudes, state, index, work, phasor, buffers):
    """Grid, screen, subdivide and refine the selected segments (one pass of `peak_abs`).

    The grid is evaluated block by block (`BOUND_BLOCK` intervals): first at the blocks'
    corners, with a rigorous bound on |q| over each block; the points inside only for the
    blocks whose bound can reach the best value so far. A block left out holds no value
    within `TIE_TOLERANCE` of the maximum, so the answer is that of the whole grid."""
    crests, values, ambiguous, fresh, brackets, flats, found, samples, corners = buffers
    n_segments = selected.shape[0]
    n_modes = lam.shape[0]
    total = 0
    n_blocks = 0
    for s in range(n_segments):
        if selected[s]:
            total += counts[s]
            n_blocks += (counts[s] + BOUND_BLOCK - 1) // BOUND_BLOCK
    if total == 0:
        return buffers
    if total > values.shape[0]:
        values = _ensure(values, total)
    if n_blocks > corners.shape[0]:
        corners = _ensure(corners, n_blocks)
    block_work = work[4 + n_segments:]
    floor = work[4:4 + n_segments]
    top, top_segment, top_j, at_corners = _grid(
        selected, poly, osc, lam, undamped, degree, h, counts, values, corners, phasor,
        block_work, amplitudes, floor, True)
    reachable = max(state[0], top) * KEEP
    for s in range(n_segments):
        floor[s] = reachable - ROUNDING * bound[s]
    top_inside, segment_inside, j_inside, inside_points = _grid(
        selected, poly, osc, lam, undamped, degree, h, counts, values, corners, phasor,
        block_work, amplitudes, floor, False)
    index[2] += total
    index[3] += at_corners + inside_points
    # the best grid value raises the best (the first of equal ones, as numpy's argmax)
    if top_inside > top or (top_inside == top and segment_inside >= 0 and (
            segment_inside < top_segment
            or (segment_inside == top_segment and j_inside < top_j))):
        top, top_segment, top_j = top_inside, segment_inside, j_inside
    if top_segment >= 0:
        _offer(state, index, top_segment, top_j * h, top)

    # intervals [j·h, (j+1)·h ∧ L] with an end that could reach the best value
    limit = state[0] * KEEP
    best = state[0]
    n_ambiguous = 0
    n_brackets = 0
    n_flats = 0
    offset = 0
    block = 0
    for s in range(n_segments):
        if not selected[s]:
            continue
        count = counts[s]
        threshold = limit - (curvature[s] * h**2 / 8 + ROUNDING * bound[s])
        end_hot = abs(end_values[s]) > threshold
        n_blocks_s = (count + BOUND_BLOCK - 1) // BOUND_BLOCK
        for k_block in range(n_blocks_s):
            if not corners[block + k_block, 2 * n_modes]:
                continue  # a block that cannot reach the best value
            start = k_block * BOUND_BLOCK
            for j in range(start, min(start + BOUND_BLOCK, count)):
                last = j + 1 >= count
                hot = abs(values[offset + j, 0]) > threshold
                if last:
                    hot = hot or end_hot
                else:
                    hot = hot or abs(values[offset + j + 1, 0]) > threshold
                if not hot:
                    continue
                tau_a = j * h
                q_a = values[offset + j, 0]
                slope_a = values[offset + j, 1]
                bend_a = values[offset + j, 2]
                if last:
                    tau_b = t_length[s]
                    _at(poly, osc, lam, s, tau_b, 2, undamped, work)
                    q_b = end_values[s]
                    slope_b = work[1]
                    bend_b = work[2]
                else:
                    tau_b = tau_a + h
                    q_b = values[offset + j + 1, 0]
                    slope_b = values[offset + j + 1, 1]
                    bend_b = values[offset + j + 1, 2]
                kind, reach = _screen(tau_a, tau_b, q_a, q_b, slope_a, slope_b, bend_a, bend_b,
                                      curvature[s], third[s], limit, best)
                if kind == 1:
                    if n_ambiguous + 1 > ambiguous.shape[0]:
                        ambiguous = _ensure(ambiguous, n_ambiguous + 1)
                    ambiguous[n_ambiguous, 0] = s
                    ambiguous[n_ambiguous, 1] = tau_a
                    ambiguous[n_ambiguous, 2] = tau_b
                    n_ambiguous += 1
                elif kind == 2:
                    if n_brackets + 1 > brackets.shape[0]:
                        brackets = _ensure(brackets, n_brackets + 1)
                    brackets[n_brackets, 0] = s
                    brackets[n_brackets, 1] = tau_a
                    brackets[n_brackets, 2] = tau_b
                    brackets[n_brackets, 3] = slope_a
                    brackets[n_brackets, 4] = slope_b
                    brackets[n_brackets, 5] = bend_a
                    brackets[n_brackets, 6] = bend_b
                    brackets[n_brackets, 7] = reach
                    n_brackets += 1
                elif kind == 3:
                    if n_flats + 2 > flats.shape[0]:
                        flats = _ensure(flats, n_flats + 2)
                    flats[n_flats, 0] = s
                    flats[n_flats, 1] = tau_a
                    flats[n_flats, 2] = q_a
                    flats[n_flats + 1, 0] = s
                    flats[n_flats + 1, 1] = tau_b
                    flats[n_flats + 1, 2] = q_b
                    n_flats += 2
        offset += count
        block += n_blocks_s
    for k in range(n_flats):
        if index[1] == crests.shape[0]:
            crests = _room(state, index, crests)
        _crest(state, index, crests, int(flats[k, 0]), flats[k, 1], abs(flats[k, 2]))

    # 2–3. subdivide ambiguous intervals, round by round (`refine.subdivide`)
    points = SUBDIVISIONS + 1
    for _ in range(MAX_ROUNDS):
        if n_ambiguous == 0:
            break
        if n_ambiguous * points > samples.shape[0]:
            samples = _ensure(samples, n_ambiguous * points)
        for k in range(n_ambiguous):
            s = int(ambiguous[k, 0])
            start = ambiguous[k, 1]
            stop = ambiguous[k, 2]
            for p in range(points):
                tau = start + (stop - start) * (p / SUBDIVISIONS)
                _at(poly, osc, lam, s, tau, 2, undamped, work)
                row = k * points + p
                samples[row, 0] = tau
                samples[row, 1] = work[0]
                samples[row, 2] = work[1]
                samples[row, 3] = work[2]
                _offer(state, index, s, tau, abs(work[0]))
        limit = state[0] * KEEP
        best = state[0]
        n_fresh = 0
        n_flats = 0
        for k in range(n_ambiguous):
            s = int(ambiguous[k, 0])
            for p in range(SUBDIVISIONS):
                a = samples[k * points + p]
                b = samples[k * points + p + 1]
                kind, reach = _screen(a[0], b[0], a[1], b[1], a[2], b[2], a[3], b[3],
                                      curvature[s], third[s], limit, best)
                if kind == 1:
                    if n_fresh + 1 > fresh.shape[0]:
                        fresh = _ensure(fresh, n_fresh + 1)
                    fresh[n_fresh, 0] = s
                    fresh[n_fresh, 1] = a[0]
                    fresh[n_fresh, 2] = b[0]
                    n_fresh += 1
                elif kind == 2:
                    if n_brackets + 1 > brackets.shape[0]:
                        brackets = _ensure(brackets, n_brackets + 1)
                    r = brackets[n_brackets]
                    r[0] = s
                    r[1] = a[0]
                    r[2] = b[0]
                    r[3] = a[2]
                    r[4] = b[2]
                    r[5] = a[3]
                    r[6] = b[3]
                    r[7] = reach
                    n_brackets += 1
                elif kind == 3:
                    if n_flats + 2 > flats.shape[0]:
                        flats = _ensure(flats, n_flats + 2)
                    flats[n_flats, 0] = s
                    flats[n_flats, 1] = a[0]
                    flats[n_flats, 2] = a[1]
                    flats[n_flats + 1, 0] = s
                    flats[n_flats + 1, 1] = b[0]
                    flats[n_flats + 1, 2] = b[1]
                    n_flats += 2
        for k in range(n_flats):
            if index[1] == crests.shape[0]:
                crests = _room(state, index, crests)
            _crest(state, index, crests, int(flats[k, 0]), flats[k, 1], abs(flats[k, 2]))
        ambiguous, fresh = fresh, ambiguous
        n_ambiguous = n_fresh

    # the crest of every bracket that can still reach the best value
    limit = state[0] * KEEP
    if n_brackets > found.shape[0]:
        found = _ensure(found, n_brackets)
    n_found = 0
    for k in range(n_brackets):
        if not brackets[k, 7] > limit:
            continue
        s = int(brackets[k, 0])
        x, value = _refine(poly, osc, lam, undamped, s, brackets[k, 1], brackets[k, 2],
                           brackets[k, 3], brackets[k, 4], brackets[k, 5], brackets[k, 6], work)
        found[n_found, 0] = s
        found[n_found, 1] = x
        found[n_found, 2] = abs(value)
        n_found += 1
    for k in range(n_found):
        if index[1] == crests.shape[0]:
            crests = _room(state, index, crests)
        _crest(state, index, crests, int(found[k, 0]), found[k, 1], found[k, 2])
    return crests, values, ambiguous, fresh, brackets, flats, found, samples, corners


@jit
def _single_mode(s, poly, osc, lam, t_length, state, index, crests):
    """Crests of |c0 + a·cos(ωτ + φ)| on segment s (`single_mode.solve_single_mode`)."""
    n_modes = lam.shape[0]
    c0 = poly[s, 0]
    mode = 0
    largest = -1.0
    for i in range(n_modes):
        if abs(osc[s, i]) > largest:
            largest = abs(osc[s, i])
            mode = i
    g = osc[s, mode]
    amplitude = abs(g)
    phase = math.atan2(g.imag, g.real)
    omega = lam[mode].imag
    length = t_length[s]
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
        if oscillates and tau <= length:
            if index[1] == crests.shape[0]:
                crests = _room(state, index, crests)
            _crest(state, index, crests, s, tau, height)
    return crests


@jit
def _one_sided_limits(t_start, t_length, poly, osc, lam, window, undamped, start_values,
                      end_values, state, index, work, crests):
    """End values (own left limits) and knot candidates of a coordinate that may jump at
    its knots (`bounds._one_sided_limits`): at each knot inside the window the larger of
    the left limit and the right limit (the start of the last segment starting there; the
    right on equality), and the left limit at the window's end inside a segment."""
    n_segments = t_start.shape[0]
    left_value = 0.0  # the rest's 0 before the first knot
    left_segment = -1
    left_tau = 0.0
    last = -1
    for s in range(n_segments):
        if t_start[s] <= window:
            last = s
        if t_length[s] > 0:
            _at(poly, osc, lam, s, t_length[s], 0, undamped, work)
            end_values[s] = work[0]
        else:
            end_values[s] = start_values[s]
    for s in range(n_segments):
        holds = t_start[s] <= window and (s + 1 == n_segments or t_start[s + 1] != t_start[s])
        if holds:
            right = abs(start_values[s])
            if index[1] == crests.shape[0]:
                crests = _room(state, index, crests)
            if left_value > right:
                _crest(state, index, crests, left_segment, left_tau, left_value)
            else:
                _crest(state, index, crests, s, 0.0, right)
        if t_length[s] > 0:
            left_value = abs(end_values[s])
            left_segment = s
            left_tau = t_length[s]
    if last >= 0 and t_length[last] > 0:
        if index[1] == crests.shape[0]:
            crests = _room(state, index, crests)
        _crest(state, index, crests, left_segment, left_tau, left_value)
    return crests


@numba.njit(cache=True, nogil=True, inline="always")  # no call boundary per case
def _search_case(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps,
                 segment_work, flags, counts, state, index, work, moduli, phasor, buffers):
    """(segment, τ) of the earliest crest within `TIE_TOLERANCE` of the maximum of |q|."""
    n_segments = t_start.shape[0]
    n_modes = lam.shape[0]
    start_values = segment_work[0]
    end_values = segment_work[1]
    bound = segment_work[2]
    curvature = segment_work[3]
    third = segment_work[4]
    analytic = flags[0]
    gridded = flags[1]
    selected = flags[2]
    state[0] = 0.0  # best, its τ
    state[1] = 0.0
    index[0] = -1  # best segment, number of crests (index[2:]: the tally, kept)
    index[1] = 0
    crests = buffers[0]

    # 0. knot values and the window's end
    last = -1
    top = 0
    top_value = -1.0
    for s in range(n_segments):
        value = poly[s, 0]
        total = 0.0
        for i in range(n_modes):
            total += osc[s, i].real
        value += total
        start_values[s] = value
        end_values[s] = 0.0
        if t_start[s] <= window:
            last += 1
            magnitude = abs(value)
        else:
            magnitude = 0.0
        if magnitude > top_value:
            top_value = magnitude
            top = s
    if jumps:  # each segment closed on its own form, both limits at a knot
        crests = _one_sided_limits(t_start, t_length, poly, osc, lam, window, undamped,
                                   start_values, end_values, state, index, work, crests)
    else:
        for s in range(n_segments - 1):
            end_values[s] = start_values[s + 1]
        if top_value > state[0]:
            _offer(state, index, top, 0.0, top_value)
        if last >= 0:
            _at(poly, osc, lam, last, window - t_start[last], 0, undamped, work)
            end_values[last] = work[0]
            if index[1] == crests.shape[0]:
                crests = _room(state, index, crests)
            _crest(state, index, crests, last, window - t_start[last], abs(work[0]))

    # bounds on |q|, |q̈|, |q⃛| per segment; single-mode segments solved outright
    slack = 1 + BOUND_SLACK
    for i in range(n_modes):
        moduli[0, i] = abs(lam[i])
    for s in range(n_segments):
        length = t_length[s]
        magnitude = abs(poly[s, 0])
        curve = 0.0
        cube = 0.0
        nonzero = 0
        amplitude_sum = 0.0
        for i in range(n_modes):
            g = osc[s, i]
            amplitude = math.sqrt(g.real * g.real + g.imag * g.imag)
            moduli[1 + s, i] = amplitude
            omega = moduli[0, i]
            second = amplitude * (omega * omega)
            amplitude_sum += amplitude
            curve += second
            cube += second * omega
            if osc[s, i] != 0:
                nonzero += 1
        magnitude += amplitude_sum
        constant = True
        if degree:
            a1 = abs(poly[s, 1])
            a2 = abs(poly[s, 2])
            a3 = abs(poly[s, 3])
            magnitude += length * (a1 + length * (a2 + length * a3))
            curve += max(abs(2 * poly[s, 2]), abs(2 * poly[s, 2] + 6 * poly[s, 3] * length))
            cube += 6 * a3
            constant = poly[s, 1] == 0 and poly[s, 2] == 0 and poly[s, 3] == 0
        bound[s] = magnitude * slack
        curvature[s] = curve * slack
        third[s] = cube * slack
        analytic[s] = undamped and nonzero <= 1 and constant and length > 0
    for s in range(n_segments):
        if analytic[s]:
            crests = _single_mode(s, poly, osc, lam, t_length, state, index, crests)
    for s in range(n_segments):
        if analytic[s]:
            _offer(state, index, s, 0.0, abs(start_values[s]))
    for s in range(n_segments):
        if analytic[s]:
            _offer(state, index, s, t_length[s], abs(end_values[s]))

    # 1. the grid step; the most promising segment first, then the rest
    fastest = 0.0
    for i in range(n_modes):
        fastest = max(fastest, abs(lam[i]))
    by_period = TWO_PI / fastest if fastest > 0 else math.inf
    step = min(by_period / POINTS_PER_PERIOD, window / POINTS_PER_WINDOW)
    _block_constants(lam, step, phasor, work[4 + n_segments:])
    first = 0
    score = -math.inf
    for s in range(n_segments):
        counts[s] = math.ceil(t_length[s] / step)
        gridded[s] = counts[s] > 0 and not analytic[s]
        selected[s] = False
        if gridded[s] and bound[s] > score:
            score = bound[s]
            first = s
    buffers = (crests, buffers[1], buffers[2], buffers[3], buffers[4], buffers[5],
               buffers[6], buffers[7], buffers[8])
    if gridded[first] and bound[first] > state[0] * KEEP:
        selected[first] = True
        buffers = _phase(selected, t_length, poly, osc, lam, undamped, degree, step, counts,
                         bound, curvature, third, end_values, moduli[1:], state, index, work,
                         phasor, buffers)
    limit = state[0] * KEEP
    for s in range(n_segments):
        selected[s] = gridded[s] and s != first and bound[s] > limit
    buffers = _phase(selected, t_length, poly, osc, lam, undamped, degree, step, counts,
                     bound, curvature, third, end_values, moduli[1:], state, index, work,
                     phasor, buffers)
    crests = buffers[0]

    # the earliest crest within TIE_TOLERANCE of the maximum (`earliest_top_crest`)
    segment = index[0]
    tau = state[1]
    top_value = state[0]
    if top_value > 0:
        earliest = math.inf
        chosen = -1.0
        floor = top_value * (1 - TIE_TOLERANCE)
        for k in range(index[1]):
            if crests[k, 2] >= floor:
                s = int(crests[k, 0])
                time = t_start[s] + crests[k, 1]
                if jumps:  # a knot's two limits share its time; the larger, the right
                    if crests[k, 1] == t_length[s]:
                        time = min(t_start[s + 1], window) if s + 1 < n_segments else window
                    later = time == earliest and (crests[k, 2] > chosen or (
                        crests[k, 2] == chosen and s > segment))
                else:
                    later = False
                if time < earliest or later:
                    earliest = time
                    chosen = crests[k, 2]
                    segment = s
                    tau = crests[k, 1]
    return segment, tau, buffers


@jit
def _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps, first, stop,
           out_segment, out_tau, tally):
    """Cases first … stop − 1 with one set of scratch space; ``tally`` (2,) adds the grid
    points of the cases' grids and the points evaluated (corners and blocks' insides)."""
    n_segments = t_start.shape[1]
    n_modes = lam.shape[1]
    segment_work = np.empty((5, n_segments))
    flags = np.zeros((3, n_segments), dtype=np.bool_)
    counts = np.zeros(n_segments, dtype=np.int64)
    state = np.zeros(2)
    index = np.zeros(4, dtype=np.int64)
    work = np.empty(4 + n_segments + 2 * n_modes)
    moduli = np.empty((n_segments + 1, n_modes))  # |λ_i|; |G_si| of segment s in row 1 + s
    phasor = np.empty(6 * n_modes, dtype=np.complex128)
    buffers = (np.empty((32, 3)), np.empty((256, 3)), np.empty((32, 3)),
               np.empty((32, 3)), np.empty((32, 8)), np.empty((8, 3)),
               np.empty((32, 3)), np.empty((64, 4)), np.empty((64, 2 * n_modes + 1)))
    for c in range(first, stop):
        segment, tau, buffers = _search_case(
            t_start[c], t_length[c], poly[c], osc[c], lam[c], window[c], undamped, degree,
            jumps, segment_work, flags, counts, state, index, work, moduli, phasor, buffers)
        out_segment[c] = segment
        out_tau[c] = tau
    tally[0] += index[2]
    tally[1] += index[3]


@jit
def search_batch(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps,
                 out_segment, out_tau, tally):
    """Every case of a batch, one after the other: arrays cases first, (n, S),
    (n, S, 4), (n, S, M) complex, (n, M) complex, (n,); ``jumps`` as `Coordinate.jumps`;
    ``tally`` (2,) int64 adds the grid points and the points evaluated."""
    _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps, 0,
           t_start.shape[0], out_segment, out_tau, tally)


@numba.njit(cache=True, parallel=True, nogil=True)
def search_batch_parallel(t_start, t_length, poly, osc, lam, window, undamped, degree,
                          jumps, chunks, out_segment, out_tau, tally):
    """`search_batch` in ``chunks`` chunks over the threads (compiled on first use only)."""
    n = t_start.shape[0]
    tallies = np.zeros((chunks, 2), dtype=np.int64)
    for chunk in numba.prange(chunks):
        _chunk(t_start, t_length, poly, osc, lam, window, undamped, degree, jumps,
               chunk * n // chunks, (chunk + 1) * n // chunks, out_segment, out_tau,
               tallies[chunk])
    for chunk in range(chunks):
        tally[0] += tallies[chunk, 0]
        tally[1] += tallies[chunk, 1]
