"""The continuous t_B search compiled: whole batches of cases in one numba loop.

The same search as `loadcheck.dynamics.coast_time.largest_over_coast_time` (its docstring
holds the argument: first grid and the listed t_B, two halvings where f could come near
the best value, rounds of Hermite/Illinois brackets and kinked intervals, the earliest
top crest), case by case, with the same constants and the same decisions in the same
order. Each evaluation (case, t_B) builds its row's closed-form segments by superposing
the responses to the two phases, q = u_a(t) − u_d(t − D) (`coast_time.CycleTables`, the
reference), directly in the peak search's workspace (`kernel`), calls its per-case search
(`kernel._search_case`), and takes the slope over t_B by the envelope theorem: for a
coordinate q_dof, sign(q)·u̇_d(t* − D); for a combination w·q + v·q̇ + c·φ̈
(`combination`; v the rate weights of the damping forces, `RATED`), w·u̇_a(t*) + v·ü_a(t*)
from the start of braking on, w·u̇_d(t_end − D) + v·ü_d(t_end − D) + c·ḋ(t_end − D) at
the window's end, 0 before. A rigid-body mode moves on as a line after t_a, shifted to
each braking knot (`_poly`). Only the results leave it.

Per case its data are packed into one record (`_offsets`): the two phases' knots,
values and slopes, λ, Φ, the weights, the tables of u_a and u_d and e^{λ·t_j} of the
braking knots, so that an evaluation hands one array across a call, not twenty.

Values differ from the numpy path's by rounding only (the superposition's and the peak
search's, `kernel`); the search's decisions are the numpy path's wherever the values
are not within rounding of a threshold. Imported only by `coast_time_compiled` after the
cache folder is set (`compiled._kernel`); importing it imports numba.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from loadcheck.dynamics.peaks import kernel as pk
from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE

jit = numba.njit(cache=True, fastmath=False, nogil=True)

# the t_B search's constants, as `coast_time` holds them (handed in: `search_batch`)
(GRID_MAX, LEVELS, KINK_ROUNDS, ITERATIONS, COARSE, FINE) = range(6)
(PROMISING, KINK, KINK_WIDTH, TOLERANCE, KNOT_TOLERANCE, KINK_VALUE_TOLERANCE,
 BEST_ROUNDING) = range(7)

# a record's scalars, then its arrays (offsets: `_offsets`)
SPEED, ACCELERATION, WINDOW, EXCITATION_WEIGHT = range(4)
SCALARS = 4

# the per-point columns of a case's search
P_COAST, P_VALUE, P_SLOPE, P_SIGNED, P_TIME, P_SEGMENT, P_TAU, P_ROOT = range(8)
P_WIDTH = 8

# what is searched (``combination``): a coordinate q_dof, w·q + c·φ̈, w·q + v·q̇ + c·φ̈
COORDINATE, COMBINATION, RATED = range(3)


@jit
def _offsets(n_modes, n_dof, k_a, k_d):
    """Where a record's arrays start: knots, values, slopes of a (k_a) and d (k_d); λ (Re,
    Im per mode); Φ (dof × mode); the modal weights on q and on q̇; the weights on the
    coordinates (dof) and on their rates; u_a's polynomials (mode × 4 × (k_a + 1)) and
    amplitudes (Re, Im per mode and segment), u_d's likewise; e^{λ·t_j} (Re, Im per mode
    and braking knot); the record's size."""
    at = SCALARS
    a_knots = at
    at += 3 * k_a
    d_knots = at
    at += 3 * k_d
    lam = at
    at += 2 * n_modes
    modes = at
    at += n_dof * n_modes
    weight = at
    at += 2 * n_modes
    coordinate_weight = at
    at += 2 * n_dof
    ua_poly = at
    at += 4 * n_modes * (k_a + 1)
    ua_amp = at
    at += 2 * n_modes * (k_a + 1)
    ud_poly = at
    at += 4 * n_modes * (k_d + 1)
    ud_amp = at
    at += 2 * n_modes * (k_d + 1)
    rotation = at
    at += 2 * n_modes * k_d
    return (a_knots, d_knots, lam, modes, weight, coordinate_weight, ua_poly, ua_amp,
            ud_poly, ud_amp, rotation, at)


def record_size(n_modes: int, n_dof: int, k_a: int, k_d: int) -> int:
    """Floats in one case's record."""
    return int(_offsets(n_modes, n_dof, k_a, k_d)[-1])


@jit
def _amplitude(rec, off, k_a, k_d, i, s, coast_length):
    """The modal amplitude of mode i on coordinate segment s (table segment s + 1) of the
    row whose coast lasts ``coast_length`` (`CycleTables.table`): u_a's before the braking,
    A_a·e^{λ(D − t_a)}·e^{λ t_j} − A_d,j from braking knot j on."""
    if s < k_a:
        at = off[7] + 2 * (i * (k_a + 1) + s + 1)
        return complex(rec[at], rec[at + 1])
    j = s - k_a
    at = off[7] + 2 * (i * (k_a + 1) + k_a)
    lam = complex(rec[off[2] + 2 * i], rec[off[2] + 2 * i + 1])
    at_braking = complex(rec[at], rec[at + 1]) * np.exp(lam * coast_length)
    r = off[10] + 2 * (i * k_d + j)
    d = off[9] + 2 * (i * (k_d + 1) + j + 1)
    return at_braking * complex(rec[r], rec[r + 1]) - complex(rec[d], rec[d + 1])


@jit
def _poly(rec, off, n_modes, k_a, k_d, i, p, s, coast_length):
    """The table's polynomial coefficient p of mode i on coordinate segment s: u_a's before
    the braking, from it on −u_d's plus u_a's line after t_a shifted to the segment's start
    (a rigid-body mode's η_a + η̇_a·(t − t_a); 0 for an elastic mode)."""
    if s < k_a:
        return rec[off[6] + (i * 4 + p) * (k_a + 1) + s + 1]
    value = -rec[off[8] + (i * 4 + p) * (k_d + 1) + s + 1 - k_a]
    if p > 1:
        return value
    last = off[6] + (i * 4) * (k_a + 1) + k_a  # u_a's η_a at t_a, then η̇_a
    rate = rec[last + (k_a + 1)]
    if p == 1:
        return value + rate
    return value + (rec[last] + rate * (coast_length + rec[off[1] + s - k_a]))


@jit
def _fill(f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination):
    """The row (case, t_B) into the peak search's workspace: segment starts and lengths
    in the window, the coordinate's polynomial and modal amplitudes, λ; returns (its
    degree, whether it jumps at a knot, D, the coast's length D − t_a as the table has
    it)."""
    width = pk._segment_width(n_modes)
    window = rec[WINDOW]
    c = rec[EXCITATION_WEIGHT]
    a_knots = off[0]
    d_knots = off[1]
    weight = off[4]
    n_segments = k_a + k_d
    start = rec[SPEED] / rec[ACCELERATION] + coast
    coast_length = (rec[d_knots] + start) - rec[a_knots + k_a - 1]
    rated = combination == RATED
    degree = 0
    scale = 0.0
    for s in range(n_segments):
        row = pk.SEGMENTS + s * width
        t = rec[a_knots + s] if s < k_a else rec[d_knots + s - k_a] + start
        f[row + pk.T_START] = t
        for p in range(4):
            total = 0.0
            for i in range(n_modes):
                total += (_poly(rec, off, n_modes, k_a, k_d, i, p, s, coast_length)
                          * rec[weight + i])
            if rated and p < 3:  # v·η̇: the polynomial's derivative
                for i in range(n_modes):
                    total += ((p + 1) * _poly(rec, off, n_modes, k_a, k_d, i, p + 1, s,
                                              coast_length)) * rec[weight + n_modes + i]
            f[row + pk.C0 + p] = total
        if combination:
            value = rec[a_knots + k_a + s] if s < k_a else -rec[d_knots + k_d + s - k_a]
            slope = (rec[a_knots + 2 * k_a + s] if s < k_a
                     else -rec[d_knots + 2 * k_d + s - k_a])
            f[row + pk.C0] += value * c
            f[row + pk.C1] += slope * c
            scale = max(scale, abs(value))
        for p in range(1, 4):
            if f[row + pk.C0 + p] != 0:
                degree = max(degree, p)
    for i in range(n_modes):  # the amplitudes; e^{λ(D − t_a)} once per mode
        w = rec[weight + i]
        lam = complex(rec[off[2] + 2 * i], rec[off[2] + 2 * i + 1])
        v_lam = rec[weight + n_modes + i] * lam  # v·η̇: λ times the amplitude
        for s in range(k_a):
            at = off[7] + 2 * (i * (k_a + 1) + s + 1)
            amplitude = complex(rec[at], rec[at + 1])
            g = amplitude * w + amplitude * v_lam if rated else amplitude * w
            f[pk.SEGMENTS + s * width + pk.OSC + 2 * i] = g.real
            f[pk.SEGMENTS + s * width + pk.OSC + 2 * i + 1] = g.imag
        at = off[7] + 2 * (i * (k_a + 1) + k_a)
        at_braking = complex(rec[at], rec[at + 1]) * np.exp(lam * coast_length)
        for j in range(k_d):
            r = off[10] + 2 * (i * k_d + j)
            d = off[9] + 2 * (i * (k_d + 1) + j + 1)
            amplitude = at_braking * complex(rec[r], rec[r + 1]) - complex(rec[d], rec[d + 1])
            g = amplitude * w + amplitude * v_lam if rated else amplitude * w
            row = pk.SEGMENTS + (k_a + j) * width
            f[row + pk.OSC + 2 * i] = g.real
            f[row + pk.OSC + 2 * i + 1] = g.imag
    jumps = False
    for s in range(n_segments):  # lengths inside the window (`segment_lengths`)
        row = pk.SEGMENTS + s * width
        t = f[row + pk.T_START]
        end = min(f[row + width + pk.T_START], window) if s + 1 < n_segments else window
        f[row + pk.LENGTH] = max(end - min(t, window), 0.0)
        if combination and c != 0 and s + 1 < n_segments:  # `excitation_jumps`
            value = rec[a_knots + k_a + s] if s < k_a else -rec[d_knots + k_d + s - k_a]
            slope = (rec[a_knots + 2 * k_a + s] if s < k_a
                     else -rec[d_knots + 2 * k_d + s - k_a])
            following = (rec[a_knots + k_a + s + 1] if s + 1 < k_a
                         else -rec[d_knots + k_d + s + 1 - k_a])
            reached = value + slope * (f[row + width + pk.T_START] - t)
            if abs(following - reached) > 1e-12 * scale:
                jumps = True
    modes = iw[pk.MODES]
    for i in range(n_modes):
        f[modes + i * pk.MODE_WIDTH + pk.LAM] = rec[off[2] + 2 * i]
        f[modes + i * pk.MODE_WIDTH + pk.LAM + 1] = rec[off[2] + 2 * i + 1]
    return degree, jumps, start, coast_length


@jit
def _rate(rec, off, n_modes, n_dof, knots, k, poly, amp, t, weights_at, rated):
    """Σ_d w_d·u̇_d(t), plus Σ_d v_d·ü_d(t) where ``rated`` (the weights v on the rates
    after w), of a phase's response u (knots at ``knots``, k of them; its table's
    polynomials and amplitudes at ``poly``, ``amp``; 0 before its first knot), the weights
    at ``weights_at`` (`coast_time.rates_at`, `combination._response_rate`)."""
    segment = 0
    for j in range(k):
        if t >= rec[knots + j]:
            segment += 1
    start = rec[knots + segment - 1] if segment > 0 else rec[knots]
    tau = max(t - start, 0.0) if segment > 0 else 0.0
    total = 0.0
    on_rates = 0.0
    for d in range(n_dof):
        w = rec[weights_at + d]
        v = rec[weights_at + n_dof + d] if rated else 0.0
        if w == 0 and v == 0:
            continue
        q_dot = 0.0
        q_ddot = 0.0
        for i in range(n_modes):
            lam = complex(rec[off[2] + 2 * i], rec[off[2] + 2 * i + 1])
            base = poly + i * 4 * (k + 1) + segment
            c1 = rec[base + (k + 1)]
            c2 = rec[base + 2 * (k + 1)]
            c3 = rec[base + 3 * (k + 1)]
            a = amp + 2 * (i * (k + 1) + segment)
            growth = complex(rec[a], rec[a + 1]) * np.exp(lam * tau) * lam
            phi = rec[off[3] + d * n_modes + i]
            q_dot += phi * ((c1 + tau * (2 * c2 + tau * 3 * c3)) + growth.real)
            if v != 0:
                growth = growth * lam
                q_ddot += phi * ((2 * c2 + tau * 6 * c3) + growth.real)
        total += w * q_dot
        on_rates += v * q_ddot
    return total + on_rates if rated else total


@jit
def _value(f, n_modes, modes, row, tau, undamped):
    """The coordinate at τ on a segment row (`Coordinate.at`, order 0)."""
    c0 = f[row + pk.C0]
    c1 = f[row + pk.C1]
    c2 = f[row + pk.C2]
    c3 = f[row + pk.C3]
    total = c0 + tau * (c1 + tau * (c2 + tau * c3))
    oscillation = 0.0
    for i in range(n_modes):
        g = complex(f[row + pk.OSC + 2 * i], f[row + pk.OSC + 2 * i + 1])
        lam = complex(f[modes + i * pk.MODE_WIDTH + pk.LAM],
                      f[modes + i * pk.MODE_WIDTH + pk.LAM + 1])
        if undamped:
            phase = lam.imag * tau
            oscillation += g.real * math.cos(phase) - g.imag * math.sin(phase)
        else:
            oscillation += (g * np.exp(lam * tau)).real
    return total + oscillation


@jit
def _evaluate(f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped, dof,
              knot_tolerance):
    """One row (case, t_B): (status of the peak search, |f|, f' over t_B, the signed value,
    t*, segment, τ). status other than `kernel.DONE`: the workspace was too small
    (`_evaluated` grows it)."""
    degree, jumps, start, coast_length = _fill(f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast,
                                    combination)
    n_segments = k_a + k_d
    window = rec[WINDOW]
    status = pk._search_case(f, iw, n_segments, n_modes, window, undamped, degree, jumps)
    if status != pk.DONE:
        return status, 0.0, 0.0, 0.0, 0.0, -1, 0.0
    segment = iw[pk.RESULT_SEGMENT]
    tau = f[pk.RESULT_TAU]
    width = pk._segment_width(n_modes)
    if segment < 0:  # rest throughout the window
        return pk.DONE, 0.0, 0.0, 0.0, 0.0, segment, 0.0
    row = pk.SEGMENTS + segment * width
    if combination:
        value = _value(f, n_modes, iw[pk.MODES], row, tau, undamped)
    else:
        value = _state(rec, off, n_modes, k_a, k_d, segment, tau, coast_length, dof)[0]
    time = f[row + pk.T_START] + tau
    if combination and jumps and tau == f[row + pk.LENGTH]:
        time = (min(f[row + width + pk.T_START], window) if segment + 1 < n_segments
                else window)
    sign = 1.0 if value > 0 else (-1.0 if value < 0 else 0.0)
    if not combination:  # ∂q/∂t_B = u̇_d(t* − D)
        slope = _rate(rec, off, n_modes, n_dof, off[1], k_d, off[8], off[9], time - start,
                      off[5], False)
        return pk.DONE, abs(value), sign * slope, value, time, segment, tau
    at_end = time >= window - knot_tolerance * (1 + window)
    slope = 0.0
    if at_end:
        tau_d = window - start
        slope = _rate(rec, off, n_modes, n_dof, off[1], k_d, off[8], off[9], tau_d, off[5],
                      combination == RATED)
        k = -1
        for j in range(k_d):
            if rec[off[1] + j] <= tau_d:
                k = j
        if k >= 0:
            slope += rec[EXCITATION_WEIGHT] * rec[off[1] + 2 * k_d + k]
    elif time >= start - knot_tolerance * (1 + start):
        slope = _rate(rec, off, n_modes, n_dof, off[0], k_a, off[6], off[7], time, off[5],
                      combination == RATED)
    return pk.DONE, abs(value), sign * slope, value, time, segment, tau


@jit
def _state(rec, off, n_modes, k_a, k_d, s, tau, coast_length, d):
    """q_d and q̇_d on coordinate segment s at τ of the row (`ModalSegments.evaluate`: η_i
    from the table's polynomial and amplitude, q = Φ·η mode by mode)."""
    q = 0.0
    q_dot = 0.0
    for i in range(n_modes):
        c0 = _poly(rec, off, n_modes, k_a, k_d, i, 0, s, coast_length)
        c1 = _poly(rec, off, n_modes, k_a, k_d, i, 1, s, coast_length)
        c2 = _poly(rec, off, n_modes, k_a, k_d, i, 2, s, coast_length)
        c3 = _poly(rec, off, n_modes, k_a, k_d, i, 3, s, coast_length)
        lam = complex(rec[off[2] + 2 * i], rec[off[2] + 2 * i + 1])
        growth = _amplitude(rec, off, k_a, k_d, i, s, coast_length) * np.exp(lam * tau)
        eta = c0 + tau * (c1 + tau * (c2 + tau * c3)) + growth.real
        growth = growth * lam
        eta_dot = c1 + tau * (2 * c2 + tau * 3 * c3) + growth.real
        phi = rec[off[3] + d * n_modes + i]
        q += phi * eta
        q_dot += phi * eta_dot
    return q, q_dot


@jit
def _grown(iw, status, n_segments, n_modes):
    """A larger workspace for what ran out (as `kernel._chunk` grows it)."""
    points = iw[pk.HOLDS_POINTS]
    blocks = iw[pk.HOLDS_BLOCKS]
    crests = iw[pk.HOLDS_CRESTS]
    intervals = iw[pk.HOLDS_INTERVALS]
    brackets = iw[pk.HOLDS_BRACKETS]
    if status == pk.FULL_POINTS:
        points = max(2 * points, iw[pk.NEEDED_POINTS])
        blocks = max(2 * blocks, iw[pk.NEEDED_BLOCKS])
    elif status == pk.FULL_CRESTS:
        crests *= 2
    elif status == pk.FULL_INTERVALS:
        intervals *= 2
    else:
        brackets *= 2
    return np.empty(pk._layout(iw, n_segments, n_modes, points, blocks, crests, intervals,
                              brackets))


@jit
def _evaluated(f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped,
               dof, knot_tolerance, tally):
    """`_evaluate`, the workspace grown and the row searched again until it fits: (the
    workspace, |f|, f', the signed value, t*, segment, τ)."""
    while True:
        points = iw[pk.TALLY_POINTS]
        evaluated = iw[pk.TALLY_EVALUATED]
        status, value, slope, signed, time, segment, tau = _evaluate(
            f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped, dof,
            knot_tolerance)
        if status == pk.DONE:
            return f, value, slope, signed, time, segment, tau
        iw[pk.TALLY_POINTS] = points
        iw[pk.TALLY_EVALUATED] = evaluated
        tally[2] += 1
        f = _grown(iw, status, k_a + k_d, n_modes)


@jit
def _bound(pts, i):
    """`coast_time._bound` of interval i (points i, i + 1)."""
    g_a = pts[i, P_SLOPE]
    g_b = pts[i + 1, P_SLOPE]
    v_a = pts[i, P_VALUE]
    v_b = pts[i + 1, P_VALUE]
    width = pts[i + 1, P_COAST] - pts[i, P_COAST]
    if g_a > 0 and g_b < 0:
        rise = (v_b - v_a - g_b * width) / (g_a - g_b)
        return v_a + g_a * min(max(rise, 0.0), width)
    if (g_a > 0 and g_b == 0) or (g_a == 0 and g_b < 0):
        return max(v_a + g_a * width, v_b - g_b * width)
    return max(v_a, v_b)


@jit
def _reach(pts, i):
    """`coast_time._reach` of interval i."""
    width = pts[i + 1, P_COAST] - pts[i, P_COAST]
    return max(pts[i, P_VALUE] + abs(pts[i, P_SLOPE]) * width,
               pts[i + 1, P_VALUE] + abs(pts[i + 1, P_SLOPE]) * width)


@jit
def _hermite_top(a, b, f_a, f_b, g_a, g_b):
    """`coast_time._hermite_top` of one bracket (nan where unusable)."""
    h = b - a
    delta = f_b - f_a
    c3 = 3 * ((g_a + g_b) * h - 2 * delta)
    b2 = 2 * (3 * delta - (2 * g_a + g_b) * h)
    c0 = g_a * h
    disc = b2 * b2 - 4 * c3 * c0
    if not disc >= 0:
        return math.nan
    denominator = math.sqrt(disc) - b2
    if denominator == 0:
        return math.nan
    s = 2 * c0 / denominator
    if (s > 0 and s < 1 and g_a != 0 and g_b != 0
            and abs(g_a - g_b) * h > 1e-8 * max(f_a, f_b)):
        return a + s * h
    return math.nan


@jit
def _kinked(lo, hi, true_lo, true_hi, f_lo, f_hi, period, kink):
    """`coast_time._Bracket.kinked` of one bracket."""
    small = min(abs(true_lo), abs(true_hi))
    large = max(abs(true_lo), abs(true_hi))
    width = hi - lo
    phase = 2 * math.pi * width / period
    off = abs(f_hi - f_lo - 0.5 * (true_lo + true_hi) * width) > (
        (kink + phase * phase / 6) * 0.5 * (small + large) * width
        + 1e-12 * max(f_lo, f_hi))
    return small > 0 and off


@jit
def _meeting(lo, hi, true_lo, true_hi, f_lo, f_hi):
    """`coast_time._Bracket.meeting` of one bracket (its middle where the slopes are equal,
    as numpy's NaN gives there)."""
    if true_lo == true_hi:
        return 0.5 * (lo + hi)
    meet = (f_hi - f_lo + true_lo * lo - true_hi * hi) / (true_lo - true_hi)
    if meet > lo and meet < hi:
        return meet
    return 0.5 * (lo + hi)


@jit
def _meeting_value(lo, hi, true_lo, true_hi, f_lo, f_hi):
    """`coast_time._Bracket.meeting_value` of one bracket."""
    return f_lo + true_lo * (_meeting(lo, hi, true_lo, true_hi, f_lo, f_hi) - lo)


@jit
def _next_trial(lo, hi, g_lo, g_hi, true_lo, true_hi, f_lo, f_hi, repeated, kink_mode):
    """`coast_time._Bracket.next_trial` of one bracket."""
    if kink_mode and not repeated:
        return _meeting(lo, hi, true_lo, true_hi, f_lo, f_hi)
    difference = g_hi - g_lo
    secant = (lo * g_hi - hi * g_lo) / difference if difference != 0 else math.nan
    if not (secant > lo and secant < hi):
        secant = 0.5 * (lo + hi)
    cubic = _hermite_top(lo, hi, f_lo, f_hi, true_lo, true_hi)
    if math.isfinite(cubic) and not repeated:
        return cubic
    return secant


@jit
def _insert(pts, n, new, after, n_new):
    """The points with the new ones, each after the interval it was computed for (row
    ``after`` of the old points, one per interval), after old points of equal t_B (as
    `coast_time._Points.insert`); (points, count), count −1 where a new point lies before
    its interval's start."""
    position = np.empty(n_new, dtype=np.int64)
    for k in range(n_new):
        i = after[k]
        x = new[k, P_COAST]
        if pts[i, P_COAST] > x:
            return pts, -1
        p = i + 1
        while p < n and pts[p, P_COAST] <= x:
            p += 1
        position[k] = p
    order = np.argsort(position, kind="mergesort")
    total = n + n_new
    capacity = pts.shape[0]
    if total > capacity:
        capacity = 2 * total
    out = np.empty((capacity, P_WIDTH))
    source = 0
    target = 0
    for k in range(n_new):
        j = order[k]
        while source < position[j]:
            out[target] = pts[source]
            source += 1
            target += 1
        out[target] = new[j]
        target += 1
    while source < n:
        out[target] = pts[source]
        source += 1
        target += 1
    return out, total


@jit
def _put(new, k, coast, value, slope, signed, time, segment, tau, root):
    new[k, P_COAST] = coast
    new[k, P_VALUE] = value
    new[k, P_SLOPE] = slope
    new[k, P_SIGNED] = signed
    new[k, P_TIME] = time
    new[k, P_SEGMENT] = segment
    new[k, P_TAU] = tau
    new[k, P_ROOT] = root


@jit
def _search_case(f, iw, rec, off, n_modes, n_dof, k_a, k_d, combination, undamped, dof,
                 low, high, period, listed, settings, limits, tally):
    """The t_B search of one case (`coast_time.largest_over_coast_time`): (the workspace,
    the points, the chosen one's row, the evaluations; the row is −1 after an internal
    error)."""
    grid_max, levels, kink_rounds, iterations, coarse, fine = (
        limits[GRID_MAX], limits[LEVELS], limits[KINK_ROUNDS], limits[ITERATIONS],
        limits[COARSE], limits[FINE])
    promising, kink, kink_width, tolerance = (
        settings[PROMISING], settings[KINK], settings[KINK_WIDTH], settings[TOLERANCE])
    knot_tolerance = settings[KNOT_TOLERANCE]
    kink_value_tolerance = settings[KINK_VALUE_TOLERANCE]
    best_rounding = settings[BEST_ROUNDING]
    evaluations = 0
    span = high - low
    per_grid = span / (period / coarse)  # clipped before the ceiling (no int overflow)
    n_intervals = int(max(math.ceil(min(per_grid, float(grid_max // 4))), 1))
    n_grid = n_intervals + 1
    start_points = np.empty(n_grid + listed.size)
    inverse = 1.0 / n_intervals
    for k in range(n_grid):
        start_points[k] = low + span * (k * inverse if k < n_intervals else 1.0)
    for k in range(listed.size):
        start_points[n_grid + k] = listed[k]
    start_points = np.sort(start_points)
    n = 0
    pts = np.empty((2 * start_points.size + 64, P_WIDTH))
    for k in range(start_points.size):
        if n and start_points[k] == pts[n - 1, P_COAST]:
            continue
        coast = start_points[k]
        f, value, slope, signed, time, segment, tau = _evaluated(
            f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped, dof,
            knot_tolerance, tally)
        _put(pts, n, coast, value, slope, signed, time, segment, tau, 0.0)
        n += 1
    evaluations += n
    best = -math.inf
    for k in range(n):
        best = max(best, pts[k, P_VALUE])
    finest = (span / n_intervals) / (fine // coarse) * (1 + 1e-9)

    for _level in range(levels):
        near_best = best * (1 - promising)
        after = np.empty(n, dtype=np.int64)
        n_new = 0
        for i in range(n - 1):
            width = pts[i + 1, P_COAST] - pts[i, P_COAST]
            if _bound(pts, i) >= near_best and width > finest:
                after[n_new] = i
                n_new += 1
        if n_new == 0:
            break
        new = np.empty((n_new, P_WIDTH))
        for k in range(n_new):
            i = after[k]
            coast = 0.5 * (pts[i, P_COAST] + pts[i + 1, P_COAST])
            f, value, slope, signed, time, segment, tau = _evaluated(
                f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped,
                dof, knot_tolerance, tally)
            _put(new, k, coast, value, slope, signed, time, segment, tau, 0.0)
        evaluations += n_new
        pts, n = _insert(pts, n, new, after, n_new)
        if n < 0:
            return f, pts, -1, evaluations
        for k in range(n_new):
            best = max(best, new[k, P_VALUE])

    for _round in range(kink_rounds):
        near_best = best * (1 - promising)
        brackets = np.empty(n, dtype=np.int64)
        kinked = np.empty(n, dtype=np.int64)
        n_brackets = 0
        n_kinked = 0
        for i in range(n - 1):
            g_a = pts[i, P_SLOPE]
            g_b = pts[i + 1, P_SLOPE]
            v_a = pts[i, P_VALUE]
            v_b = pts[i + 1, P_VALUE]
            width = pts[i + 1, P_COAST] - pts[i, P_COAST]
            settled = max(tolerance, 1e-12 * (1 + abs(pts[i, P_COAST])))
            open_ = width > settled and pts[i, P_ROOT] == 0 and pts[i + 1, P_ROOT] == 0
            sign_change = (g_a > 0 and g_b <= 0) or (g_a >= 0 and g_b < 0)
            trapezoid = 0.5 * (g_a + g_b) * width
            phase = 2 * math.pi * width / period
            off_by = abs(v_b - v_a - trapezoid) > (
                (kink + phase * phase / 6) * 0.5 * (abs(g_a) + abs(g_b)) * width
                + 1e-12 * max(v_a, v_b))
            wide = width > max(settled, kink_width * finest)
            # a kinked bracket, while wide and not in the last round: halved
            split = off_by and wide and _round < kink_rounds - 1
            if open_ and sign_change and not split and _bound(pts, i) >= near_best:
                brackets[n_brackets] = i
                n_brackets += 1
                continue
            if wide and off_by and _reach(pts, i) >= near_best:
                kinked[n_kinked] = i
                n_kinked += 1
        if n_brackets == 0 and n_kinked == 0:
            break
        n_new = n_kinked + n_brackets
        new = np.empty((n_new, P_WIDTH))
        after = np.empty(n_new, dtype=np.int64)
        for k in range(n_kinked):
            i = kinked[k]
            after[k] = i
            coast = 0.5 * (pts[i, P_COAST] + pts[i + 1, P_COAST])
            f, value, slope, signed, time, segment, tau = _evaluated(
                f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast, combination, undamped,
                dof, knot_tolerance, tally)
            _put(new, k, coast, value, slope, signed, time, segment, tau, 0.0)
            evaluations += 1
        for k in range(n_brackets):
            i = brackets[k]
            after[n_kinked + k] = i
            lo = pts[i, P_COAST]
            hi = pts[i + 1, P_COAST]
            g_lo = pts[i, P_SLOPE]
            g_hi = pts[i + 1, P_SLOPE]
            true_lo = g_lo
            true_hi = g_hi
            f_lo = pts[i, P_VALUE]
            f_hi = pts[i + 1, P_VALUE]
            side = 0
            repeated = False
            kink_mode = _kinked(lo, hi, true_lo, true_hi, f_lo, f_hi, period, kink)
            x = lo
            x_value = -math.inf
            x_slope = 0.0
            x_signed = 0.0
            x_time = 0.0
            x_segment = -1
            x_tau = 0.0
            trial = _next_trial(lo, hi, g_lo, g_hi, true_lo, true_hi, f_lo, f_hi, repeated,
                                kink_mode)
            for _ in range(iterations):
                f, value, slope, signed, time, segment, tau = _evaluated(
                    f, iw, rec, off, n_modes, n_dof, k_a, k_d, trial, combination,
                    undamped, dof, knot_tolerance, tally)
                evaluations += 1
                # the last point, or where the bracket had a kink the best one (the last
                # of those equal to rounding)
                if not kink_mode or value >= x_value * (1 - best_rounding):
                    x, x_value, x_slope, x_signed = trial, value, slope, signed
                    x_time, x_segment, x_tau = time, segment, tau
                latest = trial
                # `_Bracket.update`
                ga = g_lo
                gb = g_hi
                flat = slope == 0
                to_left = slope > 0 or (flat and (ga == 0 or (gb != 0 and f_lo <= f_hi)))
                keep_side = 1 if to_left else -1
                stale = side == keep_side and not flat
                repeated = stale
                if to_left:
                    lo = trial
                    g_lo = slope
                    g_hi = gb / 2 if stale else gb
                    true_lo = slope
                    f_lo = value
                else:
                    hi = trial
                    g_lo = ga / 2 if stale else ga
                    g_hi = slope
                    true_hi = slope
                    f_hi = value
                side = 0 if flat else keep_side
                kink_mode = kink_mode or _kinked(lo, hi, true_lo, true_hi, f_lo, f_hi, period,
                                                 kink)
                trial = _next_trial(lo, hi, g_lo, g_hi, true_lo, true_hi, f_lo, f_hi,
                                    repeated, kink_mode)
                settled = max(tolerance, 1e-12 * (1 + abs(latest)))
                width = hi - lo
                better = max(f_lo, f_hi)
                smooth_stop = width <= settled or (abs(trial - latest) <= settled
                                                   and g_lo != 0 and g_hi != 0)
                if (not kink_mode and smooth_stop and _meeting_value(
                        lo, hi, true_lo, true_hi, f_lo, f_hi) - better
                        > kink_value_tolerance * better):
                    # a stop whose tangents leave room: a kink the trapezoid missed
                    kink_mode = True
                    trial = _next_trial(lo, hi, g_lo, g_hi, true_lo, true_hi, f_lo, f_hi,
                                        repeated, kink_mode)
                if kink_mode:
                    slower = min(abs(true_lo), abs(true_hi))
                    if ((slower * width <= kink_value_tolerance * better and width <= settled)
                            or width <= 1e-12 * (1 + abs(latest))):
                        break
                elif smooth_stop:
                    break
            _put(new, n_kinked + k, x, x_value, x_slope, x_signed, x_time, x_segment, x_tau,
                 1.0)
        pts, n = _insert(pts, n, new, after, n_new)
        if n < 0:
            return f, pts, -1, evaluations
        for k in range(n_new):
            best = max(best, new[k, P_VALUE])

    # `_earliest_top_near`: the earliest within the tie tolerance, or the best refined
    # maximum of its crest (within a quarter period after it, before a point below)
    top = -math.inf
    for k in range(n):
        top = max(top, pts[k, P_VALUE])
    floor = top * (1 - TIE_TOLERANCE)
    first = 0
    for k in range(n):
        if pts[k, P_VALUE] >= floor:
            first = k
            break
    start = pts[first, P_COAST]
    end = math.inf  # the earliest crest ends at the next point below the tolerance
    for k in range(first + 1, n):
        if pts[k, P_VALUE] < floor:
            end = pts[k, P_COAST]
            break
    chosen = first
    chosen_value = -math.inf
    found = False
    for k in range(n):
        if (pts[k, P_ROOT] != 0 and pts[k, P_VALUE] >= floor and pts[k, P_COAST] >= start
                and pts[k, P_COAST] < end and pts[k, P_COAST] <= start + period / 4):
            if not found or pts[k, P_VALUE] > chosen_value:
                chosen = k
                chosen_value = pts[k, P_VALUE]
                found = True
    return f, pts, chosen, evaluations


@jit
def _cases(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, low, high, period,
           listed, listed_start, settings, limits, first, stop, out, tally):
    """Cases ``first`` … ``stop`` − 1 with one workspace; the evaluations (−1: an internal
    error, a point out of order)."""
    n_segments = k_a + k_d
    iw = np.zeros(pk.COUNTS + 4 * n_segments, dtype=np.int64)
    f = np.empty(pk._layout(iw, n_segments, n_modes, 512, 160, 32, 32, 32))
    off = _offsets(n_modes, n_dof, k_a, k_d)
    evaluations = 0
    for c in range(first, stop):
        rec = records[c]
        f, pts, row, count = _search_case(
            f, iw, rec, off, n_modes, n_dof, k_a, k_d, combination, undamped, dof, low[c],
            high[c], period[c], listed[listed_start[c]:listed_start[c + 1]], settings,
            limits, tally)
        if row < 0:
            return -1
        evaluations += count
        coast = pts[row, P_COAST]
        out[c, 0] = coast
        out[c, 1] = pts[row, P_SIGNED]
        out[c, 2] = pts[row, P_TIME]
        if not combination:  # every coordinate and its rate there
            segment = int(pts[row, P_SEGMENT])
            start = rec[SPEED] / rec[ACCELERATION] + coast
            coast_length = (rec[off[1]] + start) - rec[off[0] + k_a - 1]
            for d in range(n_dof):
                q = 0.0
                q_dot = 0.0
                if segment >= 0:
                    q, q_dot = _state(rec, off, n_modes, k_a, k_d, segment, pts[row, P_TAU],
                                      coast_length, d)
                out[c, 3 + d] = q
                out[c, 3 + n_dof + d] = q_dot
    tally[0] += iw[pk.TALLY_POINTS]
    tally[1] += iw[pk.TALLY_EVALUATED]
    return evaluations


@jit
def search_batch(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, low, high,
                 period, listed, listed_start, settings, limits, out, tally):
    """The worst t_B of every case of a batch (`coast_time.largest_over_coast_time` with
    the evaluation of `coast_time.coast_time_problem`, ``combination`` False, q_dof, or
    of `combination.combination_problem`, True): ``records`` (n, `record_size`), one per
    case (`coast_time_compiled`); ``low``, ``high``, ``period`` (n,); ``listed`` the listed
    t_B of case c at ``listed_start[c]:listed_start[c + 1]``; ``settings`` (PROMISING,
    KINK, KINK_WIDTH, the tolerance on t_B, the knot tolerance), ``limits`` (GRID_MAX,
    LEVELS, KINK_ROUNDS, ITERATIONS, the coarse and the fine grid per period). Into
    ``out`` (n, 3 + 2·n_dof): t_B, the signed value, t*, then q and q̇ at t* (a
    coordinate only). Returns the evaluations (−1: an internal error)."""
    return _cases(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, low, high,
                  period, listed, listed_start, settings, limits, 0, records.shape[0], out,
                  tally)


@numba.njit(cache=True, parallel=True, nogil=True)
def search_batch_parallel(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, low,
                          high, period, listed, listed_start, settings, limits, chunks, out,
                          tally):
    """`search_batch` in ``chunks`` chunks over the threads."""
    n = records.shape[0]
    counts = np.zeros(chunks, dtype=np.int64)
    tallies = np.zeros((chunks, 3), dtype=np.int64)
    for chunk in numba.prange(chunks):
        counts[chunk] = _cases(records, n_modes, n_dof, k_a, k_d, combination, undamped,
                               dof, low, high, period, listed, listed_start, settings,
                               limits, chunk * n // chunks, (chunk + 1) * n // chunks, out,
                               tallies[chunk])
    total = 0
    for chunk in range(chunks):
        if counts[chunk] < 0:
            return -1
        total += counts[chunk]
        tally[0] += tallies[chunk, 0]
        tally[1] += tallies[chunk, 1]
        tally[2] += tallies[chunk, 2]
    return total


@jit
def _rows(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, case, coast,
          settings, first, stop, out, tally):
    """Rows ``first`` … ``stop`` − 1 of `evaluate_rows` with one workspace."""
    n_segments = k_a + k_d
    iw = np.zeros(pk.COUNTS + 4 * n_segments, dtype=np.int64)
    f = np.empty(pk._layout(iw, n_segments, n_modes, 512, 160, 32, 32, 32))
    off = _offsets(n_modes, n_dof, k_a, k_d)
    for k in range(first, stop):
        rec = records[case[k]]
        f, value, slope, signed, time, segment, tau = _evaluated(
            f, iw, rec, off, n_modes, n_dof, k_a, k_d, coast[k], combination, undamped, dof,
            settings[KNOT_TOLERANCE], tally)
        out[k, 0] = value
        out[k, 1] = slope
        out[k, 2] = signed
        out[k, 3] = time
        if not combination:
            start = rec[SPEED] / rec[ACCELERATION] + coast[k]
            coast_length = (rec[off[1]] + start) - rec[off[0] + k_a - 1]
            for d in range(n_dof):
                q = 0.0
                q_dot = 0.0
                if segment >= 0:
                    q, q_dot = _state(rec, off, n_modes, k_a, k_d, segment, tau, coast_length,
                                      d)
                out[k, 4 + d] = q
                out[k, 4 + n_dof + d] = q_dot
    tally[0] += iw[pk.TALLY_POINTS]
    tally[1] += iw[pk.TALLY_EVALUATED]


@jit
def evaluate_rows(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, case, coast,
                  settings, out, tally):
    """Rows (case, t_B) evaluated as the search evaluates them (`_evaluate`): into ``out``
    (rows, 4 + 2·n_dof) |f|, f', the signed value, t*, then q and q̇ at t* (a coordinate
    only)."""
    _rows(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, case, coast,
          settings, 0, case.size, out, tally)


@numba.njit(cache=True, parallel=True, nogil=True)
def evaluate_rows_parallel(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof,
                           case, coast, settings, chunks, out, tally):
    """`evaluate_rows` in ``chunks`` chunks over the threads (each row the same bits: a
    row is evaluated on its own, whatever the chunk)."""
    n = case.size
    tallies = np.zeros((chunks, 3), dtype=np.int64)
    for chunk in numba.prange(chunks):
        _rows(records, n_modes, n_dof, k_a, k_d, combination, undamped, dof, case, coast,
              settings, chunk * n // chunks, (chunk + 1) * n // chunks, out, tallies[chunk])
    for chunk in range(chunks):
        tally[0] += tallies[chunk, 0]
        tally[1] += tallies[chunk, 1]
        tally[2] += tallies[chunk, 2]
