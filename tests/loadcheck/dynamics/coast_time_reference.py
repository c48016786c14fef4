"""The continuous coast-time search as it was before it stopped early (issue 23): the
whole 16-per-period grid of t_B, every bracket refined to 1e-9 s or 1e-12 relative width.
The reference the current search is tested against (`test_coast_time`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics.coast_time import (
    COAST_TIME_TOLERANCE_S,
    GRID_MAX,
    GRID_PER_PERIOD,
    ITERATIONS,
    CoastTimeSearch,
    _argmax_per_case,
    _earliest_top,
    coast_time_problem,
)
from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.modal import ModalSystem
from loadcheck.dynamics.peaks import Peak


def grid_search(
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
) -> CoastTimeSearch:
    """t_B in [min, max] with the largest max_t |q_dof(t)| over [0, t_end], per case.

    Arrays have shape (n_cases,) or broadcast to it; ``system`` has one system per case
    (or one for all). ``t_end`` is fixed per case, the same for every t_B. A bracket of
    t_B is settled at ``tolerance_s`` (absolute) or at 1e-12 relative width, whichever
    is wider (0: the relative width alone).
    """
    n_cases, low, high, period, problem = coast_time_problem(
        system, load, profile, speed_rad_s, acceleration_rad_s2, jerk_time_s,
        coast_time_min_s, coast_time_max_s, dof, t_end)
    evaluations = 0

    def evaluate(case: np.ndarray, coast: np.ndarray) -> tuple[Peak, FloatArray, FloatArray]:
        nonlocal evaluations
        evaluations += case.size
        return problem(case, coast)

    span = high - low
    n_grid = np.clip(np.ceil(span / (period / GRID_PER_PERIOD)), 1, GRID_MAX).astype(int) + 1
    case = np.repeat(np.arange(n_cases), n_grid)
    offsets = np.concatenate([np.linspace(0.0, 1.0, n) for n in n_grid])
    coast = low[case] + span[case] * offsets
    _, value, slope = evaluate(case, coast)

    _argmax_per_case(case, value, n_cases)  # every case has a coast time

    starts = np.cumsum(n_grid) - n_grid
    same_case = np.ones(case.size - 1, dtype=bool)
    same_case[starts[1:] - 1] = False
    rising = (slope[:-1] > 0) & (slope[1:] < 0) & same_case
    index = np.nonzero(rising)[0]
    if index.size:
        bracket_case = case[index]
        lo, hi = coast[index].copy(), coast[index + 1].copy()
        g_lo, g_hi = slope[index].copy(), slope[index + 1].copy()
        side = np.zeros(index.size, dtype=int)
        x = lo.copy()
        value_x = np.zeros(index.size)
        active = np.arange(index.size)
        for _ in range(ITERATIONS):
            if active.size == 0:
                break
            a, bb, ga, gb = lo[active], hi[active], g_lo[active], g_hi[active]
            trial = (a * gb - bb * ga) / (gb - ga)
            trial = np.where((trial > a) & (trial < bb), trial, 0.5 * (a + bb))
            _, v, g = evaluate(bracket_case[active], trial)
            x[active], value_x[active] = trial, v
            left = g > 0
            # Illinois: halve the stale end's slope when the same end is kept twice
            keep_side = np.where(left, 1, -1)
            stale = side[active] == keep_side
            lo[active] = np.where(left, trial, a)
            g_lo[active] = np.where(left, g, np.where(stale, ga / 2, ga))
            hi[active] = np.where(left, bb, trial)
            g_hi[active] = np.where(left, np.where(stale, gb / 2, gb), g)
            side[active] = keep_side
            width = hi[active] - lo[active]
            done = (width <= np.maximum(tolerance_s, 1e-12 * (1 + np.abs(trial)))) | (g == 0)
            active = active[~done]
        best_coast = _earliest_top(np.concatenate([case, bracket_case]),
                                   np.concatenate([coast, x]),
                                   np.concatenate([value, value_x]), n_cases)
    else:
        best_coast = _earliest_top(case, coast, value, n_cases)

    final, _, _ = evaluate(np.arange(n_cases), best_coast)
    return CoastTimeSearch(coast_time_s=best_coast, peak=final, evaluations=evaluations)
