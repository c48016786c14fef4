"""The largest |w·q(t) + c·s(t)| over time and coast time: a linear combination of the
response and the excitation, such as the slewing-ring torque T_ring = (J_s − m2·r²)·φ̈ −
r·k2·x2 or the drive torque T_ring + J_drive·φ̈.

Over time (`largest_combination`): on each segment of the excitation the combination is
a closed form P(τ) + Σ Re(G_i·e^{λ_i τ}) (P of degree ≤ 3: the response's polynomial
part plus c·s, which is linear there), searched exactly by the peak search
(`loadcheck.dynamics.peaks`, exact to rounding, the earliest of crests within its
`TIE_TOLERANCE`). s jumps at the knots of a rectangular profile: the search then closes
each segment on its own form (`Coordinate.jumps`), both one-sided limits at every knot
being candidates, in one search per case; at a knot the larger limit counts, and the
value reported is that side's (its sign too).

Over the coast time (`combination_sweep`): every listed t_B exactly; with the continuous
search also the range between the smallest and largest listed value. There f(t_B) =
max_t |T(t; t_B)| is the upper envelope of branches smooth in t_B (a crest, or a knot's
one-sided limit), whose kinks are never maxima. It is sampled with `GRID_PER_PERIOD`
points per period of the fastest mode, so that a smooth maximum between two points lies
at most 1 − cos(π/GRID_PER_PERIOD) (7.6 % for 8) above them; every grid maximum within
`REFINE_WITHIN` of the best is refined on its two neighbours'
interval by successive parabolic interpolation (golden-section steps where the parabola
fails), to `COAST_TIME_TOLERANCE_S` or `VALUE_TOLERANCE`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics.closed_form import modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem, modal_system
from loadcheck.dynamics.peaks.coordinate import Coordinate
from loadcheck.dynamics.peaks.search import search_coordinate
from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE
from loadcheck.dynamics.profiles import slewing_acceleration
from loadcheck.dynamics.sweep import SlewingDrive, SweepSettings

GRID_PER_PERIOD = 8
"""Coast-time grid points per period of the fastest mode (continuous search)."""
GRID_MAX = 4000
"""Coast-time grid points at most per case."""
REFINE_WITHIN = 0.10
"""Grid maxima within this fraction of the best are refined (more than the 7.6 % a smooth
maximum can lie above its grid neighbours)."""
COAST_TIME_TOLERANCE_S = 1e-8
"""A bracket of t_B narrower than this (absolute, seconds) is settled; at a smooth maximum
the value is then off by about ½·f·(ω·1e-8)², far below rounding."""
VALUE_TOLERANCE = 1e-12
"""… or once the parabola through its three points promises less than this fraction more
(it converges superlinearly at a smooth maximum)."""
REFINE_ITERATIONS = 60
"""Interpolation steps at most per bracket."""
GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class CombinationPeak:
    """The largest |w·q + c·s| per case: its signed value and its time."""

    value: FloatArray
    t_max: FloatArray


def largest_combination(system: ModalSystem, load: ArrayLike, excitation: Excitation,
                        weights: ArrayLike, excitation_weight: ArrayLike, t_end: ArrayLike
                        ) -> CombinationPeak:
    """The largest |w·q(t) + c·s(t)| per case over [0, t_end], from rest, and its time;
    ``weights`` (n_cases, n_dof) or (n_dof,), ``excitation_weight`` (n_cases,) or scalar."""
    n = max(system.n_cases, excitation.n_cases)
    table = modal_segments(system, load, excitation)
    if excitation.n_cases != n:
        excitation = excitation.take(np.zeros(n, dtype=np.intp))
    w = np.broadcast_to(np.asarray(weights, dtype=float), (n, table.n_dof))
    c = np.broadcast_to(np.asarray(excitation_weight, dtype=float), (n,))
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,)).copy()
    if np.any(~np.isfinite(window)) or np.any(window <= 0):
        raise ValueError("the end of the window t_end must be positive and finite")
    if np.any(excitation.t_knots < 0):
        raise ValueError("excitation knots must not be negative (the window starts at 0)")
    row = Coordinate.of_combination(table, w, excitation.values, excitation.slopes, c,
                                    window)
    if system.n_cases == 1:
        source = np.zeros(n, dtype=np.intp)
    else:  # cases of one decomposed system share the search's phasor tables
        source = np.arange(n) if system.source is None else system.source
    segment, tau, _path = search_coordinate(row, window, np.asarray(source, dtype=np.intp))
    case = np.arange(n)
    rest = segment < 0  # nothing but rest in the window: 0 throughout
    held = np.maximum(segment, 0)
    tau = np.where(rest, 0.0, tau)
    value = np.where(rest, 0.0, row.at(case, held, tau, 0)[0])
    times = np.where(rest, 0.0, row.crest_time(case, held, tau, window))
    return CombinationPeak(value, times)


@dataclass(frozen=True)
class CombinationSweep:
    """The largest |w·q + c·s| over time and coast time per case: signed value, its t_B
    and its time."""

    value: FloatArray
    coast_time_s: FloatArray
    t_max: FloatArray


@dataclass(frozen=True)
class SlewingCycles:
    """The slewing cycles of a batch of cases with one profile (arrays (n,)), from which
    any coast time's excitation is built."""

    profile: str
    speed_rad_s: FloatArray
    acceleration_rad_s2: FloatArray
    jerk_time_s: FloatArray | None
    deceleration_rad_s2: FloatArray | None = None
    """The braking phase's mean deceleration (None: the acceleration)."""

    def excitation(self, case: np.ndarray, coast_time_s: FloatArray) -> Excitation:
        jerk = None if self.jerk_time_s is None else self.jerk_time_s[case]
        braking = (None if self.deceleration_rad_s2 is None
                   else self.deceleration_rad_s2[case])
        return slewing_acceleration(self.profile, self.speed_rad_s[case],
                                    self.acceleration_rad_s2[case], coast_time_s, jerk,
                                    deceleration_rad_s2=braking)


def combination_sweep(system: ModalSystem, load: ArrayLike, cycles: SlewingCycles,
                      weights: ArrayLike, excitation_weight: ArrayLike, t_end: ArrayLike,
                      listed_coast_times_s: Sequence[ArrayLike],
                      continuous: ArrayLike) -> CombinationSweep:
    """The largest |w·q(t) + c·φ̈(t)| over [0, t_end] and over the coast times, per case:
    every listed t_B of the case, and where ``continuous`` is True also the range between
    its smallest and largest listed t_B (module docstring). ``system`` one per case (or
    one for all); ``load`` (n, n_dof); arrays (n,)."""
    n = cycles.speed_rad_s.size
    if system.n_cases == 1 and n > 1:
        system = system.take(np.zeros(n, dtype=np.intp))
    b = np.broadcast_to(np.atleast_2d(np.asarray(load, dtype=float)), (n, system.n_dof))
    w = np.broadcast_to(np.asarray(weights, dtype=float), (n, system.n_dof))
    c = np.broadcast_to(np.asarray(excitation_weight, dtype=float), (n,))
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,))
    searched = np.broadcast_to(np.asarray(continuous, dtype=bool), (n,))

    def evaluate(case: np.ndarray, coast: FloatArray) -> CombinationPeak:
        return largest_combination(system.take(case), b[case], cycles.excitation(case, coast),
                                   w[case], c[case], window[case])

    listed = [np.atleast_1d(np.asarray(t, dtype=float)) for t in listed_coast_times_s]
    case = np.repeat(np.arange(n), [t.size for t in listed])
    coast = np.concatenate(listed)
    found = evaluate(case, coast)
    rows_case, rows_coast = [case], [coast]
    rows_value, rows_time = [found.value], [found.t_max]

    low = np.array([t.min() for t in listed])
    high = np.array([t.max() for t in listed])
    wanted = np.flatnonzero(searched & (high > low))
    if wanted.size:
        omega = np.max(system.natural_frequencies_rad_s[wanted], axis=1)
        step = 2 * np.pi / omega / GRID_PER_PERIOD
        counts = np.clip(np.ceil((high[wanted] - low[wanted]) / step), 1, GRID_MAX)
        counts = counts.astype(np.intp) + 1
        g_case = np.repeat(wanted, counts)
        g_coast = np.concatenate([np.linspace(lo, hi, k) for lo, hi, k in
                                  zip(low[wanted], high[wanted], counts, strict=True)])
        grid = evaluate(g_case, g_coast)
        magnitude = np.abs(grid.value)
        rows_case.append(g_case)
        rows_coast.append(g_coast)
        rows_value.append(grid.value)
        rows_time.append(grid.t_max)
        best = np.zeros(n)
        np.maximum.at(best, g_case, magnitude)
        # interior grid maxima (≥ both neighbours of the same case) near the best
        same_left = np.r_[False, g_case[1:] == g_case[:-1]]
        same_right = np.r_[g_case[:-1] == g_case[1:], False]
        left = np.r_[-np.inf, magnitude[:-1]]
        right = np.r_[magnitude[1:], -np.inf]
        peak = (same_left & same_right & (magnitude >= left) & (magnitude >= right)
                & (magnitude >= best[g_case] * (1 - REFINE_WITHIN)))
        k = np.flatnonzero(peak)
        lo, mid, hi = [g_coast[k - 1]], [g_coast[k]], [g_coast[k + 1]]
        f_lo, f_mid, f_hi = [magnitude[k - 1]], [magnitude[k]], [magnitude[k + 1]]
        b_case = [g_case[k]]
        # a grid maximum at an end of the range: halve towards the end until a point
        # rises above both (a bracket) or the end itself is the maximum
        first, last = ~same_left, ~same_right
        edge = np.flatnonzero((first | last) & ~(first & last)
                              & (magnitude >= best[g_case] * (1 - REFINE_WITHIN)))
        inward = np.where(first[edge], edge + 1, edge - 1)
        edge = edge[magnitude[edge] >= magnitude[inward]]
        inward = np.where(first[edge], edge + 1, edge - 1)
        found_edge = _edge_brackets(evaluate, g_case[edge], g_coast[edge], magnitude[edge],
                                    g_coast[inward], magnitude[inward])
        e_case, e_coast, e_value, e_time, brackets = found_edge
        rows_case.append(e_case)
        rows_coast.append(e_coast)
        rows_value.append(e_value)
        rows_time.append(e_time)
        for part, extra in zip((b_case, lo, mid, hi, f_lo, f_mid, f_hi), brackets,
                               strict=True):
            part.append(extra)
        b_case, lo, mid, hi, f_lo, f_mid, f_hi = (np.concatenate(x) for x in (
            b_case, lo, mid, hi, f_lo, f_mid, f_hi))
        if b_case.size:
            r_case, r_coast, r_value, r_time = _refine(evaluate, b_case, lo, mid, hi, f_lo,
                                                       f_mid, f_hi)
            rows_case.append(r_case)
            rows_coast.append(r_coast)
            rows_value.append(r_value)
            rows_time.append(r_time)
    all_case = np.concatenate(rows_case)
    all_value = np.concatenate(rows_value)
    all_coast = np.concatenate(rows_coast)
    all_time = np.concatenate(rows_time)
    # the shortest t_B of the values within the tie tolerance of the largest
    top = np.zeros(n)
    np.maximum.at(top, all_case, np.abs(all_value))
    qualifies = np.abs(all_value) >= top[all_case] * (1 - TIE_TOLERANCE)
    order = np.lexsort((all_coast, ~qualifies, all_case))
    first = np.ones(order.size, dtype=bool)
    first[1:] = all_case[order][1:] != all_case[order][:-1]
    chosen = order[first]
    value, coast_out, time_out = np.zeros(n), np.zeros(n), np.zeros(n)
    value[all_case[chosen]] = all_value[chosen]
    coast_out[all_case[chosen]] = all_coast[chosen]
    time_out[all_case[chosen]] = all_time[chosen]
    return CombinationSweep(value=value, coast_time_s=coast_out, t_max=time_out)


EDGE_HALVINGS = 10
"""Halvings at most towards an end of the coast-time range whose grid value is a maximum
(then the maximum lies within 2⁻¹⁰ of a grid step of the end, the end a candidate)."""


def _edge_brackets(evaluate, case: np.ndarray, end: FloatArray, f_end: FloatArray,
                   inner: FloatArray, f_inner: FloatArray):
    """For grid maxima at an end of the range (|value| at the end ≥ at its neighbour
    ``inner``): the midpoint, halved towards the end while it lies below the end, until it
    rises above both (a bracket end < m < inner, either order). Returns the points
    evaluated (cases, t_B, signed values, times) and the brackets (case, low, middle,
    high, |value| at each)."""
    cases, coasts, values, times = [np.zeros(0, dtype=np.intp)], [np.zeros(0)], [
        np.zeros(0)], [np.zeros(0)]
    brackets: list[list[np.ndarray]] = [[] for _ in range(7)]
    other, f_other = inner.copy(), f_inner.copy()
    active = np.arange(case.size)
    for _ in range(EDGE_HALVINGS):
        if active.size == 0:
            break
        middle = 0.5 * (end[active] + other[active])
        found = evaluate(case[active], middle)
        f = np.abs(found.value)
        cases.append(case[active])
        coasts.append(middle)
        values.append(found.value)
        times.append(found.t_max)
        rises = f >= f_end[active]
        k = active[rises]
        low_end = end[k] < other[k]
        for target, value in zip(brackets, (
                case[k], np.where(low_end, end[k], other[k]), middle[rises],
                np.where(low_end, other[k], end[k]),
                np.where(low_end, f_end[k], f_other[k]), f[rises],
                np.where(low_end, f_other[k], f_end[k])), strict=True):
            target.append(value)
        other[active[~rises]], f_other[active[~rises]] = middle[~rises], f[~rises]
        active = active[~rises]
    bracket = [np.concatenate(b) if b else np.zeros(0) for b in brackets]
    bracket[0] = bracket[0].astype(np.intp)
    return (np.concatenate(cases), np.concatenate(coasts), np.concatenate(values),
            np.concatenate(times), bracket)


def _refine(evaluate, case: np.ndarray, low: FloatArray, middle: FloatArray,
            high: FloatArray, f_low: FloatArray, f_middle: FloatArray, f_high: FloatArray
            ) -> tuple[np.ndarray, FloatArray, FloatArray, FloatArray]:
    """The largest |value| in each bracket low < middle < high (|value| at middle at least
    at both ends) by successive parabolic interpolation, a golden-section step where the
    parabola's vertex is unusable; a bracket is settled once it is narrower than
    `COAST_TIME_TOLERANCE_S` or the parabola promises less than `VALUE_TOLERANCE` of the
    value. Every point evaluated is returned (cases, t_B, signed values, times)."""
    a, m, b = low.copy(), middle.copy(), high.copy()
    fa, fm, fb = f_low.copy(), f_middle.copy(), f_high.copy()
    cases, coasts, values, times = [], [], [], []
    active = np.arange(case.size)
    for _ in range(REFINE_ITERATIONS):
        if active.size == 0:
            break
        xa, xm, xb = a[active], m[active], b[active]
        ya, ym, yb = fa[active], fm[active], fb[active]
        left, right = xm - xa, xb - xm
        p = left**2 * (ym - yb) - right**2 * (ym - ya)
        q = left * (ym - yb) + right * (ym - ya)
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = xm - 0.5 * p / q
            # the parabola's value at its vertex over the middle's
            gain = np.where(q > 0, (0.5 * p / q) ** 2 * q / (left * right * (xb - xa)), 0.0)
        usable = (q > 0) & (vertex > xa) & (vertex < xb) & np.isfinite(vertex)
        golden = np.where(right > left, xm + (1 - GOLDEN) * right, xm - (1 - GOLDEN) * left)
        trial = np.where(usable & (np.abs(vertex - xm) > 0.25 * COAST_TIME_TOLERANCE_S),
                         vertex, golden)
        done = ((xb - xa) <= COAST_TIME_TOLERANCE_S) | (
            usable & (gain <= VALUE_TOLERANCE * np.maximum(ym, 1e-300)))
        go = ~done
        active, trial = active[go], trial[go]
        if active.size == 0:
            break
        found = evaluate(case[active], trial)
        f = np.abs(found.value)
        cases.append(case[active])
        coasts.append(trial)
        values.append(found.value)
        times.append(found.t_max)
        xm = m[active]
        better = f >= fm[active]
        below = trial < xm
        # better: the trial becomes the middle, the old middle an end; else an end
        new_a = np.where(better, np.where(below, a[active], xm), np.where(below, trial,
                                                                            a[active]))
        new_fa = np.where(better, np.where(below, fa[active], fm[active]),
                          np.where(below, f, fa[active]))
        new_b = np.where(better, np.where(below, xm, b[active]), np.where(below, b[active],
                                                                            trial))
        new_fb = np.where(better, np.where(below, fm[active], fb[active]),
                          np.where(below, fb[active], f))
        m[active] = np.where(better, trial, xm)
        fm[active] = np.where(better, f, fm[active])
        a[active], fa[active], b[active], fb[active] = new_a, new_fa, new_b, new_fb
    if not cases:
        empty = np.zeros(0)
        return np.zeros(0, dtype=np.intp), empty, empty, empty
    return (np.concatenate(cases), np.concatenate(coasts), np.concatenate(values),
            np.concatenate(times))


def combination_sweeps(drives: Sequence[SlewingDrive], analyses: Sequence[SweepSettings],
                       mass: FloatArray, stiffness: FloatArray, load: FloatArray,
                       weights: FloatArray, excitation_weights: Mapping[str, FloatArray],
                       t_end: FloatArray) -> dict[str, CombinationSweep]:
    """`combination_sweep` of every case of a batch, for each named excitation weight
    (e.g. the ring torque's J_s − m2·r² and the drive torque's J_s − m2·r² + J_drive),
    with the same ``weights`` (n, n_dof) on the coordinates: the cases grouped by (drive
    profile, damping ratio), one modal decomposition per group; each case's listed t_B
    (``analysis.coast_times_s``) and, with ``coast_time_search = 'continuous'``, the
    range between them. ``mass``, ``stiffness`` (n, d, d), ``load`` (n, d), ``t_end`` (n,)."""
    n = len(drives)
    out = {name: CombinationSweep(np.zeros(n), np.zeros(n), np.zeros(n))
           for name in excitation_weights}
    groups: dict[tuple[str, float], list[int]] = {}
    for i, (drive, analysis) in enumerate(zip(drives, analyses, strict=True)):
        groups.setdefault((drive.profile, float(analysis.damping_ratio)), []).append(i)
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,))
    for (profile, zeta), rows in groups.items():
        idx = np.array(rows, dtype=np.intp)
        chosen = [drives[i] for i in rows]
        cycles = SlewingCycles(
            profile, np.array([d.speed_rad_s for d in chosen], dtype=float),
            np.array([d.acceleration_rad_s2 for d in chosen], dtype=float),
            np.array([d.jerk_time_s for d in chosen], dtype=float)
            if profile == "jerk_limited" else None,
            np.array([getattr(d, "deceleration_rad_s2", None) or d.acceleration_rad_s2
                      for d in chosen], dtype=float))
        system = modal_system(mass[idx], stiffness[idx], zeta)
        listed = [analyses[i].coast_times_s for i in rows]
        searched = np.array([analyses[i].coast_time_search == "continuous" for i in rows])
        for name, weight in excitation_weights.items():
            found = combination_sweep(system, load[idx], cycles, weights[idx],
                                      np.asarray(weight, dtype=float)[idx], window[idx],
                                      listed, searched)
            for target, part in ((out[name].value, found.value),
                                 (out[name].coast_time_s, found.coast_time_s),
                                 (out[name].t_max, found.t_max)):
                target[idx] = part
    return out
