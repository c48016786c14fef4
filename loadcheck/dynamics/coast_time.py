"""The worst coast time t_B anywhere in a range, not only at listed values.

For a slewing cycle φ̈(t) = a(t) − d(t − D), D = t_a + t_B (d the braking phase, = a
unless the drive brakes at another rate), the response is q(t; t_B) = u_a(t) − u(t − D)
with u the response to the braking phase d alone, so

    ∂q/∂t_B (t) = u̇(t − D).

The peak f(t_B) = max_t |q_k(t; t_B)| over a fixed window is continuous in t_B, and
where its maximiser t* is unique its slope is (envelope theorem)

    f'(t_B) = sign(q_k(t*))·u̇_k(t* − D).

Where the maximiser jumps from one peak to another, f' can only jump upwards (f is the
upper envelope of smooth branches), so every interior local maximum of f lies where f'
passes through zero from + to −. The search samples f and f' on a grid of t_B finer
than the fastest period, brackets every such sign change and refines it with the
Illinois variant of regula falsi on f' = 0 (the secant on the exact slope: Newton's
step would need f'', which the envelope theorem does not give); each evaluation of f is
an exact `peak_abs`. The ends of the range are candidates too.

It stops where the answer is known: the grid is first `COARSE_PER_PERIOD` per period,
and an interval of it gets its midpoint (the `GRID_PER_PERIOD` grid) only where f could
come within `PROMISING` of the best value found (extrapolated along the slope at either
end); a bracket is refined only where the tangents at its ends could reach that far; a
refinement ends at `COAST_TIME_TOLERANCE_S` on t_B (bracket width or step).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.modal import ModalSystem
from loadcheck.dynamics.peaks import Peak, peak_abs
from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE
from loadcheck.dynamics.profiles import acceleration_phase, slewing_acceleration
from loadcheck.dynamics.response import response

GRID_PER_PERIOD = 16
"""Coast-time grid points per period of the fastest mode where f could be near its top."""

COARSE_PER_PERIOD = 8
"""… and everywhere (every other point of the fine grid)."""

PROMISING = 1e-2
"""A t_B interval is searched further only if a straight line along f's slope at one of
its ends, over the interval's width, comes within this fraction of the best value found
(for f concave there an upper bound; 1 % keeps a wide margin for the curvature): the
global maximum lies 1e-9 or less below the best, local maxima further below cannot win."""

GRID_MAX = 4000
"""Grid points at most per case (ranges longer than that get a coarser grid)."""

ITERATIONS = 80
"""Illinois steps at most per bracket."""

COAST_TIME_TOLERANCE_S = 1e-9
"""A bracket narrower than this (absolute, seconds) settles its t_B. At the maximum f is
flat (an error δ in t_B changes it by about ½·ω²·f·δ²), but the simultaneous coordinate
(x1 at t_max of x2) is not: it moves by about ω·δ relative, 1e-8 at δ = 1e-9 s and
ω = 10 rad/s at worst, 1e-10 and less as a rule (tested against a 1e-12 relative bracket)."""


@dataclass(frozen=True)
class CoastTimeSearch:
    """Worst coast time per case and the peak there (a `Peak` of the batch); the
    evaluations of f it took (`peak_abs` cases, the final one included)."""

    coast_time_s: FloatArray
    peak: Peak
    evaluations: int = 0


def worst_coast_time(
    system: ModalSystem,
    load: ArrayLike,
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    jerk_time_s: ArrayLike | None,
    coast_time_min_s: ArrayLike,
    coast_time_max_s: ArrayLike,
    dof: int,
    t_end: ArrayLike,
    tolerance_s: float = COAST_TIME_TOLERANCE_S,
    deceleration_rad_s2: ArrayLike | None = None,
) -> CoastTimeSearch:
    """t_B in [min, max] with the largest max_t |q_dof(t)| over [0, t_end], per case.

    Arrays have shape (n_cases,) or broadcast to it; ``system`` has one system per case
    (or one for all). ``t_end`` is fixed per case, the same for every t_B. A bracket of
    t_B is settled at ``tolerance_s`` (absolute) or at 1e-12 relative width, whichever
    is wider (0: the relative width alone).
    """
    n_cases, low, high, periods, evaluate = coast_time_problem(
        system, load, profile, speed_rad_s, acceleration_rad_s2, jerk_time_s,
        coast_time_min_s, coast_time_max_s, dof, t_end, deceleration_rad_s2)
    evaluations = 0

    def counted(case: np.ndarray, coast: np.ndarray) -> tuple[FloatArray, FloatArray]:
        nonlocal evaluations
        evaluations += case.size
        _, value, slope = evaluate(case, coast)
        return value, slope

    span = high - low
    n_intervals = np.clip(np.ceil(span / (periods / COARSE_PER_PERIOD)), 1,
                          GRID_MAX // 2).astype(int)
    case = np.repeat(np.arange(n_cases), n_intervals + 1)
    offsets = np.concatenate([np.linspace(0.0, 1.0, n + 1) for n in n_intervals])
    coast = low[case] + span[case] * offsets
    value, slope = counted(case, coast)
    _argmax_per_case(case, value, n_cases)  # every case has a coast time

    # the midpoints of the intervals where f could come near the best value
    left = _interval_starts(case)
    width = coast[left + 1] - coast[left]
    reach = np.maximum(value[left] + np.abs(slope[left]) * width,
                       value[left + 1] + np.abs(slope[left + 1]) * width)
    best = _best_per_case(case, value, n_cases)
    near = left[(reach >= best[case[left]] * (1 - PROMISING)) & (width > 0)]
    if near.size:
        middle = 0.5 * (coast[near] + coast[near + 1])
        v, g = counted(case[near], middle)
        order = np.lexsort((np.concatenate([coast, middle]),
                            np.concatenate([case, case[near]])))
        case = np.concatenate([case, case[near]])[order]
        coast = np.concatenate([coast, middle])[order]
        value = np.concatenate([value, v])[order]
        slope = np.concatenate([slope, g])[order]
        best = _best_per_case(case, value, n_cases)

    # brackets of f' from + to − whose tangents could reach near the best value
    left = _interval_starts(case)
    left = left[(slope[left] > 0) & (slope[left + 1] < 0)]
    g_a, g_b = slope[left], slope[left + 1]
    rise = (value[left + 1] - value[left] - g_b * (coast[left + 1] - coast[left])) / (g_a - g_b)
    top = value[left] + g_a * np.maximum(rise, 0.0)  # where the tangents at the ends meet
    index = left[top >= best[case[left]] * (1 - PROMISING)]
    if index.size:
        bracket_case = case[index]
        lo, hi = coast[index].copy(), coast[index + 1].copy()
        g_lo, g_hi = slope[index].copy(), slope[index + 1].copy()
        side = np.zeros(index.size, dtype=int)
        x = lo.copy()
        value_x = np.zeros(index.size)
        active = np.arange(index.size)
        for iteration in range(ITERATIONS):
            if active.size == 0:
                break
            a, bb, ga, gb = lo[active], hi[active], g_lo[active], g_hi[active]
            trial = (a * gb - bb * ga) / (gb - ga)
            trial = np.where((trial > a) & (trial < bb), trial, 0.5 * (a + bb))
            v, g = counted(bracket_case[active], trial)
            moved = np.abs(trial - x[active])
            x[active], value_x[active] = trial, v
            left_side = g > 0
            # Illinois: halve the stale end's slope when the same end is kept twice
            keep_side = np.where(left_side, 1, -1)
            stale = side[active] == keep_side
            lo[active] = np.where(left_side, trial, a)
            g_lo[active] = np.where(left_side, g, np.where(stale, ga / 2, ga))
            hi[active] = np.where(left_side, bb, trial)
            g_hi[active] = np.where(left_side, np.where(stale, gb / 2, gb), g)
            side[active] = keep_side
            settled = np.maximum(tolerance_s, 1e-12 * (1 + np.abs(trial)))
            done = (hi[active] - lo[active] <= settled) | (g == 0)
            if iteration:  # a step below the tolerance: superlinear, so converged
                done |= moved <= settled
            active = active[~done]
        # a refined maximum stands for its bracket: the bracket's ends (on its slopes,
        # within the tie tolerance of it where f is flat) are no candidates of their own
        candidate = np.ones(case.size, dtype=bool)
        candidate[index] = candidate[index + 1] = False
        best_coast = _earliest_top(np.concatenate([case[candidate], bracket_case]),
                                   np.concatenate([coast[candidate], x]),
                                   np.concatenate([value[candidate], value_x]), n_cases)
    else:
        best_coast = _earliest_top(case, coast, value, n_cases)

    final, _, _ = evaluate(np.arange(n_cases), best_coast)
    return CoastTimeSearch(coast_time_s=best_coast, peak=final,
                           evaluations=evaluations + n_cases)


Evaluate = Callable[[np.ndarray, np.ndarray], tuple[Peak, FloatArray, FloatArray]]


def coast_time_problem(
    system: ModalSystem,
    load: ArrayLike,
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    jerk_time_s: ArrayLike | None,
    coast_time_min_s: ArrayLike,
    coast_time_max_s: ArrayLike,
    dof: int,
    t_end: ArrayLike,
    deceleration_rad_s2: ArrayLike | None = None,
) -> tuple[int, FloatArray, FloatArray, FloatArray, Evaluate]:
    """The arguments of `worst_coast_time` checked and broadcast: (n_cases, t_B min, t_B
    max, the fastest mode's period per case, and f: rows (case, t_B) → the `Peak`, |q| and
    its slope over t_B by the envelope theorem). ``deceleration_rad_s2`` the braking
    phase's mean rate (None: the acceleration)."""
    speed, acceleration, low, high, window = (
        np.atleast_1d(np.asarray(a, dtype=float))
        for a in np.broadcast_arrays(
            speed_rad_s, acceleration_rad_s2, coast_time_min_s, coast_time_max_s, t_end
        )
    )
    n_cases = speed.size
    jerk = None if jerk_time_s is None else np.broadcast_to(
        np.asarray(jerk_time_s, dtype=float), (n_cases,)
    )
    # the braking phase's mean deceleration (None: the acceleration, d = a)
    braking = acceleration if deceleration_rad_s2 is None else np.broadcast_to(
        np.asarray(deceleration_rad_s2, dtype=float), (n_cases,))
    if np.any(low < 0) or np.any(high < low):
        raise ValueError("the coast-time range must satisfy 0 ≤ min ≤ max")
    if system.n_cases == 1 and n_cases > 1:
        system = system.take(np.zeros(n_cases, dtype=np.intp))
    b = np.broadcast_to(np.atleast_2d(np.asarray(load, dtype=float)), (n_cases, system.n_dof))

    def evaluate(case: np.ndarray, coast: np.ndarray) -> tuple[Peak, FloatArray, FloatArray]:
        """Peak, |q| and the slope of |q| over t_B for rows (case, t_B)."""
        j = None if jerk is None else jerk[case]
        excitation = slewing_acceleration(profile, speed[case], acceleration[case], coast, j,
                                          deceleration_rad_s2=braking[case])
        rows = system.take(case)
        peak = peak_abs(rows, b[case], excitation, dof, window[case])
        start_of_braking = speed[case] / acceleration[case] + coast
        # ∂q/∂t_B = u̇_d(t − D), u_d the response to the braking phase d alone
        phase = acceleration_phase(profile, speed[case], braking[case], j)
        _, u_dot = response(rows, b[case], phase, (peak.t_max - start_of_braking)[:, None])
        slope = np.sign(peak.value) * u_dot[:, dof, 0]
        return peak, np.abs(peak.value), slope

    omega = np.max(system.natural_frequencies_rad_s, axis=1)
    periods = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    return n_cases, low, high, periods, evaluate


def _interval_starts(case: np.ndarray) -> np.ndarray:
    """Rows i with row i + 1 of the same case (rows grouped by case, t_B ascending)."""
    return np.flatnonzero(case[:-1] == case[1:])


def _best_per_case(case: np.ndarray, value: FloatArray, n_cases: int) -> FloatArray:
    best = np.full(n_cases, -np.inf)
    np.maximum.at(best, case, value)
    return best


def _earliest_top(case: np.ndarray, coast: FloatArray, value: FloatArray,
                  n_cases: int) -> FloatArray:
    """Per case the shortest t_B whose peak is within `TIE_TOLERANCE` of the largest found:
    equal maxima recur over t_B (undamped free vibration after the cycle, exactly for one
    mode), and rounding must not choose among them."""
    top = np.full(n_cases, -np.inf)
    np.maximum.at(top, case, value)
    qualifies = value >= top[case] * (1 - TIE_TOLERANCE)
    case, coast = case[qualifies], coast[qualifies]
    order = np.lexsort((coast, case))
    first = np.ones(order.size, dtype=bool)
    first[1:] = case[order][1:] != case[order][:-1]
    return coast[order[first]]


def _argmax_per_case(case: np.ndarray, value: FloatArray, n_cases: int) -> np.ndarray:
    """Row of the largest value of each case (rows grouped by case, ascending)."""
    order = np.lexsort((-value, case))
    first = np.ones(order.size, dtype=bool)
    first[1:] = case[order][1:] != case[order][:-1]
    rows = order[first]
    if rows.size != n_cases:
        raise ValueError("every case needs at least one coast time")
    return rows
