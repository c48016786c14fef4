"""The worst coast time t_B anywhere in a range, not only at listed values: one search
for every quantity that is a largest magnitude over a fixed time window (the structure's
x2, the hoist load's x1, the slewing-ring and drive torques of `combination`).

For a slewing cycle φ̈(t) = a(t) − d(t − D), D = t_a + t_B (d the braking phase, = a
unless the drive brakes at another rate), the response is q(t; t_B) = u_a(t) − u(t − D)
with u the response to the braking phase d alone, so

    ∂q/∂t_B (t) = u̇(t − D).

The peak f(t_B) = max_t |q_k(t; t_B)| over a fixed window is continuous in t_B, and
where its maximiser t* is unique its slope is (envelope theorem)

    f'(t_B) = sign(q_k(t*))·u̇_k(t* − D).

(A combination with the excitation has maxima at φ̈'s moving knots too; its slope is
derived in `combination`.) Where the maximiser jumps from one branch to another, f' can
only jump upwards (f is the upper envelope of branches smooth in t_B), so every interior
local maximum of f lies where f' passes through zero from + to −. Where the maximiser
does not depend on t_B (before the braking starts) f is flat, f' = 0, and a branch that
does can rise above it between two samples: a + next to a 0, or a 0 next to a −, brackets
a maximum too.

The search (`largest_over_coast_time`) takes any evaluation (case, t_B) → (f, f', what the
caller keeps); each evaluation is exact, so every value reported is a true value at the
t_B reported. It stops where the answer is known:

1. f and f' on a grid of `COARSE_PER_PERIOD` (4) points per period of the fastest mode
   (and the caller's listed t_B). A crest inside an interval then lies within a quarter
   period of both ends, where one smooth branch is concave: where f' goes from + to −
   the tangents at the ends bound it, elsewhere the larger end value does (`_bound`).
2. An interval is halved, twice at most (to `GRID_PER_PERIOD` = 16 per period), where
   that bound comes within `PROMISING` of the best value found.
3. Rounds: every bracket of f' from + to − (+ to 0, 0 to −) whose bound comes that close
   is refined: the maximum of the cubic through f and f' at its ends (Hermite), Illinois
   regula falsi on f' where the cubic keeps one end twice (Newton's step would need f'',
   which the envelope theorem does not give), bisection where an end is flat; it ends at
   the caller's absolute tolerance on t_B (`COAST_TIME_TOLERANCE_S` here), once the
   bracket is that narrow or the next step would move less. An interval whose change of
   f is far off the trapezoid of its end slopes (`KINK`) holds a kink, a second branch
   that can carry a maximum of its own, and is halved while the tangent at either end
   could reach near the best, a bracket among them (two crests either side of a trough
   would leave one unrefined) until it is narrow (`KINK_WIDTH`) or the last round; a
   crest at a kink is refined by the tangents at its ends and settled on its value
   (`_illinois`). The rounds end when no bracket or kinked interval is left
   (`KINK_ROUNDS` at most).
4. Of values within `TIE_TOLERANCE` of the largest, the shortest t_B's crest (the best
   point within a quarter period after it: its refined maximum).

An evaluation's closed-form table of a row (case, t_B) is built from the responses to
the two phases, u_a and u_d, computed once per case (`CycleTables`, by the superposition
above), not carried through every knot of its φ̈ again.

On the compiled path (`loadcheck.dynamics.solver`) the whole search of a batch runs in one
compiled loop (`coast_time_compiled`, `peaks.coast_kernel`): the same steps and decisions
case by case, each row's table superposed in the peak search's workspace; this module's
driver stays the reference and the fallback.

The bounds hold for smooth branches; a branch that rises above the others and falls
back within one interval of the final grid, unseen at its ends, is missed, as on any
grid (16 per period near the top).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics import solver
from loadcheck.dynamics.closed_form import ComplexArray, ModalSegments, modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem
from loadcheck.dynamics.peaks import Peak, peak_abs
from loadcheck.dynamics.peaks.search import peak_of_table
from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE
from loadcheck.dynamics.profiles import acceleration_phase, slewing_acceleration

GRID_PER_PERIOD = 16
"""Coast-time grid points per period of the fastest mode where f could be near its top."""

COARSE_PER_PERIOD = 4
"""… and everywhere (every fourth point of the fine grid): a crest inside an interval
lies within a quarter period of both its ends, where a smooth branch is concave and the
tangents at the ends bound it."""

PROMISING = 1e-3
"""An interval or bracket of t_B is searched further only if f could come within this
fraction of the best value found there: on one smooth branch (concave within a quarter
period of its crest) the tangents at its ends bound it, where f' goes from + to −, and
otherwise its larger end value does; 0.1 % is the margin for branches that are not quite
concave (several modes, damping). Kinked intervals are judged by `_reach`, the tangent at
either end extrapolated across them."""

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
    evaluations of f it took (`peak_abs` cases)."""

    coast_time_s: FloatArray
    peak: Peak
    evaluations: int = 0


Evaluation = Callable[[np.ndarray, FloatArray],
                      tuple[FloatArray, FloatArray, tuple[np.ndarray, ...]]]
"""Rows (case, t_B) → (f ≥ 0, its slope f' over t_B, the arrays the caller keeps: one row
per input row, first axis)."""


@dataclass(frozen=True)
class CoastTimeTop:
    """Per case the worst t_B found, f there and the caller's kept arrays there; the
    evaluations it took (rows handed to the evaluation)."""

    coast_time_s: FloatArray
    value: FloatArray
    kept: tuple[np.ndarray, ...]
    evaluations: int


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
    cycles: CycleTables | None = None,
) -> CoastTimeSearch:
    """t_B in [min, max] with the largest max_t |q_dof(t)| over [0, t_end], per case.

    Arrays have shape (n_cases,) or broadcast to it; ``system`` has one system per case
    (or one for all). ``t_end`` is fixed per case, the same for every t_B. A bracket of
    t_B is settled at ``tolerance_s`` (absolute) or at 1e-12 relative width, whichever
    is wider (0: the relative width alone). ``cycles``: the cases' `cycle_tables` where
    the caller has built them already (of the same system, load and drive arrays, one
    row per case), else built here.
    """
    parts = _problem(system, load, profile, speed_rad_s, acceleration_rad_s2, jerk_time_s,
                     coast_time_min_s, coast_time_max_s, dof, t_end, deceleration_rad_s2,
                     cycles)
    low, high, periods, problem = parts.low, parts.high, parts.periods, parts.evaluate
    if parts.cycles.usable and solver.choose(first_grid_size(low, high, periods)) == "compiled":
        from loadcheck.dynamics.coast_time_compiled import compiled_top

        n = low.size
        unit = np.zeros((n, parts.cycles.u_a.modes.shape[0]))
        unit[:, dof] = 1.0
        found = compiled_top(parts.cycles, unit, parts.cycles.u_a.modes[dof], np.zeros(n),
                             parts.window, low, high, periods, dof, False,
                             compiled_constants(tolerance_s))
        return CoastTimeSearch(coast_time_s=found.coast_time_s,
                               peak=Peak(found.t_max, found.q, found.q_dot, found.q[:, dof],
                                         solver="compiled"),
                               evaluations=found.evaluations)
    paths: list[str] = []

    def evaluate(case: np.ndarray, coast: FloatArray
                 ) -> tuple[FloatArray, FloatArray, tuple[np.ndarray, ...]]:
        peak, value, slope = problem(case, coast)
        if not paths:
            paths.append(peak.solver)
        return value, slope, (peak.t_max, peak.q, peak.q_dot, peak.value)

    top = largest_over_coast_time(evaluate, low, high, periods, tolerance_s)
    t_max, q, q_dot, value = top.kept
    return CoastTimeSearch(coast_time_s=top.coast_time_s,
                           peak=Peak(t_max, q, q_dot, value, solver=paths[0]),
                           evaluations=top.evaluations)


def largest_over_coast_time(
    evaluate: Evaluation,
    low: FloatArray,
    high: FloatArray,
    periods: FloatArray,
    tolerance_s: float = COAST_TIME_TOLERANCE_S,
    listed: tuple[np.ndarray, FloatArray] | None = None,
) -> CoastTimeTop:
    """Per case the t_B in [``low``, ``high``] with the largest f (module docstring), f
    and f' from ``evaluate``; ``periods`` the fastest mode's period per case (inf: none);
    ``listed`` (case, t_B) rows evaluated with the first grid, candidates like it. A
    bracket is settled at ``tolerance_s`` (absolute) or 1e-12 relative width, whichever is
    wider. Of values within `TIE_TOLERANCE` of the largest the shortest t_B is taken (of a
    crest's points the best: `_earliest_top_near`)."""
    n_cases = low.size
    evaluations = 0

    def counted(case: np.ndarray, coast: FloatArray
                ) -> tuple[FloatArray, FloatArray, tuple[np.ndarray, ...]]:
        nonlocal evaluations
        evaluations += case.size
        return evaluate(case, coast)

    span = high - low
    n_intervals = np.clip(np.ceil(span / (periods / COARSE_PER_PERIOD)), 1,
                          GRID_MAX // 4).astype(int)
    case = np.repeat(np.arange(n_cases), n_intervals + 1)
    coast = low[case] + span[case] * _unit_grids(n_intervals)
    if listed is not None:
        case = np.concatenate([case, listed[0]])
        coast = np.concatenate([coast, listed[1]])
        order = np.lexsort((coast, case))
        case, coast = case[order], coast[order]
        unique = np.r_[True, (case[1:] != case[:-1]) | (coast[1:] != coast[:-1])]
        case, coast = case[unique], coast[unique]
    points = _Points(case, coast, *counted(case, coast), n_cases)
    _argmax_per_case(case, points.value, n_cases)  # every case has a coast time
    finest = (span / n_intervals) / (GRID_PER_PERIOD // COARSE_PER_PERIOD) * (1 + 1e-9)

    # the midpoints of the intervals where f could come near the best value, halving
    # down to the finest grid
    for _level in range(LEVELS):
        left = _interval_starts(points.case)
        width = points.coast[left + 1] - points.coast[left]
        near = left[(_bound(points, left) >= points.near_best(left))
                    & (width > finest[points.case[left]])]
        if near.size == 0:
            break
        middle = 0.5 * (points.coast[near] + points.coast[near + 1])
        points.insert(near, points.case[near], middle, *counted(points.case[near], middle))

    # brackets of f' from + to − (or + to 0, 0 to −: a branch rising above a flat one)
    # whose tangents could reach near the best value, refined; intervals where f is no
    # single smooth branch (a kink: the maximiser moved to another branch) halved
    for _round in range(KINK_ROUNDS):
        left = _interval_starts(points.case)
        c = points.case[left]
        g_a, g_b = points.slope[left], points.slope[left + 1]
        v_a, v_b = points.value[left], points.value[left + 1]
        width = points.coast[left + 1] - points.coast[left]
        settled = np.maximum(tolerance_s, 1e-12 * (1 + np.abs(points.coast[left])))
        open_ = (width > settled) & ~points.root[left] & ~points.root[left + 1]
        sign_change = ((g_a > 0) & (g_b <= 0)) | ((g_a >= 0) & (g_b < 0))
        # a smooth branch changes by the trapezoid of its slopes (to (ω·width)²/12 of
        # it within a quarter period of a crest); f off that by far holds a kink
        trapezoid = 0.5 * (g_a + g_b) * width
        phase = 2 * np.pi * width / periods[c]
        off = np.abs(v_b - v_a - trapezoid) > (
            (KINK + phase**2 / 6) * 0.5 * (np.abs(g_a) + np.abs(g_b)) * width
            + 1e-12 * np.maximum(v_a, v_b))
        wide = width > np.maximum(settled, KINK_WIDTH * finest[c])
        # a kinked bracket can hold two crests (either side of a trough's kink): halved
        # like a kinked interval while wide, refined when narrow or in the last round
        split = off & wide & (_round < KINK_ROUNDS - 1)
        bracket = left[open_ & sign_change & ~split
                       & (_bound(points, left) >= points.near_best(left))]
        kinked = left[wide & off & ~np.isin(left, bracket)
                      & (_reach(points, left) >= points.near_best(left))]
        if bracket.size == 0 and kinked.size == 0:
            break
        if bracket.size:
            at = points.case[bracket]
            x, value_x, slope_x, kept_x = _illinois(
                counted, at, points.coast[bracket], points.coast[bracket + 1],
                points.slope[bracket], points.slope[bracket + 1], points.value[bracket],
                points.value[bracket + 1], tolerance_s, periods[at])
        if kinked.size:
            middle = 0.5 * (points.coast[kinked] + points.coast[kinked + 1])
            value_k, slope_k, kept_k = counted(points.case[kinked], middle)
            if bracket.size:  # one insertion of both (their intervals differ)
                points.insert(np.concatenate([kinked, bracket]),
                              np.concatenate([points.case[kinked], at]),
                              np.concatenate([middle, x]), np.concatenate([value_k, value_x]),
                              np.concatenate([slope_k, slope_x]),
                              tuple(np.concatenate([a, b])
                                    for a, b in zip(kept_k, kept_x, strict=True)),
                              root=np.r_[np.zeros(kinked.size, dtype=bool),
                                         np.ones(bracket.size, dtype=bool)])
            else:
                points.insert(kinked, points.case[kinked], middle, value_k, slope_k, kept_k)
        elif bracket.size:
            points.insert(bracket, at, x, value_x, slope_x, kept_x, root=True)

    row = _earliest_top_near(points.case, points.coast, points.value, points.root,
                             periods, n_cases)
    return CoastTimeTop(coast_time_s=points.coast[row], value=points.value[row],
                        kept=tuple(k[row] for k in points.kept), evaluations=evaluations)


LEVELS = 2
"""Halvings of the `COARSE_PER_PERIOD` grid where f could come near the best value (4 →
8 → 16 = `GRID_PER_PERIOD` per period)."""

KINK = 0.25
"""An interval whose change of f is off the trapezoid of its end slopes by more than this
fraction, plus (ω·width)²/6, of the trapezoid of their magnitudes holds a kink (one smooth
branch within a quarter period of a crest is off by at most (ω·width)²/12: 1.3 % on the
finest grid, 21 % on the coarse one)."""

KINK_WIDTH = 1 / 64
"""… and is halved, while wider than this fraction of the finest grid step."""

KINK_ROUNDS = 8
"""Rounds at most of halving kinked intervals and refining the brackets they open."""
KNOT_TOLERANCE = 1e-12
"""A combination's maximiser t* within this·(1 + t) seconds of the start of braking D or of
the window's end t_end counts as there (`loadcheck.dynamics.combination`: the slope's three
places)."""


def compiled_constants(tolerance_s: float) -> tuple[np.ndarray, np.ndarray]:
    """The constants of this search as the compiled loop takes them
    (`loadcheck.dynamics.coast_time_compiled`), handed in per call so that an edit here
    needs no recompile: the float settings (`PROMISING`, `KINK`, `KINK_WIDTH`, the
    tolerance on t_B, `KNOT_TOLERANCE`, `KINK_VALUE_TOLERANCE`, `BEST_ROUNDING`) and the
    integer limits (`GRID_MAX`, `LEVELS`, `KINK_ROUNDS`, `ITERATIONS`, `COARSE_PER_PERIOD`,
    `GRID_PER_PERIOD`)."""
    settings = np.array([PROMISING, KINK, KINK_WIDTH, tolerance_s, KNOT_TOLERANCE,
                         KINK_VALUE_TOLERANCE, BEST_ROUNDING])
    limits = np.array([GRID_MAX, LEVELS, KINK_ROUNDS, ITERATIONS, COARSE_PER_PERIOD,
                       GRID_PER_PERIOD], dtype=np.int64)
    return settings, limits


class _Points:
    """The evaluated points of a search, grouped by case, t_B ascending: f, f', the
    caller's kept arrays, and which are refined maxima (the roots of f')."""

    def __init__(self, case: np.ndarray, coast: FloatArray, value: FloatArray,
                 slope: FloatArray, kept: tuple[np.ndarray, ...], n_cases: int) -> None:
        self.case, self.coast, self.value, self.slope, self.kept = (
            case, coast, value, slope, kept)
        self.root = np.zeros(case.size, dtype=bool)
        self.n_cases = n_cases
        self.best = _best_per_case(case, value, n_cases)

    def near_best(self, rows: np.ndarray) -> FloatArray:
        """The value a point must be able to reach to be searched further."""
        return self.best[self.case[rows]] * (1 - PROMISING)

    def insert(self, after: np.ndarray, case: np.ndarray, coast: FloatArray,
               value: FloatArray, slope: FloatArray, kept: tuple[np.ndarray, ...],
               root: bool | np.ndarray = False) -> None:
        """New points, each inside the interval that starts at row ``after`` (rows of
        the points before this insertion, one new point per interval at most): the
        order stays (case, t_B) ascending, a new point after old ones of equal t_B. A
        point before its interval's start would break the order: refused (an internal
        error, never a result out of order)."""
        if np.any((self.case[after] != case) | (self.coast[after] > coast)):
            raise RuntimeError("t_B search: a new point lies before the interval it was "
                               "computed for (please report this input)")
        position = after + 1
        # a new t_B equal to the interval's right end (rounding) goes after it, as a
        # stable sort on (case, t_B) would put it
        while True:
            inside = position < self.case.size
            level = np.zeros(position.size, dtype=bool)
            level[inside] = ((self.case[position[inside]] == case[inside])
                             & (self.coast[position[inside]] <= coast[inside]))
            if not np.any(level):
                break
            position = position + level
        order = np.argsort(position, kind="stable")
        position = position[order]
        self.case = np.insert(self.case, position, case[order])
        self.coast = np.insert(self.coast, position, coast[order])
        self.value = np.insert(self.value, position, value[order])
        self.slope = np.insert(self.slope, position, slope[order])
        self.kept = tuple(np.insert(a, position, b[order], axis=0)
                          for a, b in zip(self.kept, kept, strict=True))
        self.root = np.insert(self.root, position,
                              np.broadcast_to(np.asarray(root, dtype=bool), case.shape)[order])
        np.maximum.at(self.best, case, value)


def _bound(points: _Points, left: np.ndarray) -> FloatArray:
    """The most f can reach in each interval on one smooth branch concave there (a crest
    inside lies within a quarter period of both ends): where f' goes from + to −, where
    the tangents at the ends meet; from + to 0 or 0 to − (a branch rising above a flat
    one), the sloped end's tangent across the interval; else the larger end value."""
    g_a, g_b = points.slope[left], points.slope[left + 1]
    v_a, v_b = points.value[left], points.value[left + 1]
    width = points.coast[left + 1] - points.coast[left]
    both = (g_a > 0) & (g_b < 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        rise = np.where(both, (v_b - v_a - g_b * width) / np.where(both, g_a - g_b, 1.0),
                        0.0)
    one = ((g_a > 0) & (g_b == 0)) | ((g_a == 0) & (g_b < 0))
    return np.where(both, v_a + g_a * np.clip(rise, 0.0, width),
                    np.where(one, np.maximum(v_a + g_a * width, v_b - g_b * width),
                             np.maximum(v_a, v_b)))


def _reach(points: _Points, left: np.ndarray) -> FloatArray:
    """The most f could reach in each interval along the slope at either end (for f
    concave there an upper bound: a crest inside lies within a quarter period of both)."""
    width = points.coast[left + 1] - points.coast[left]
    return np.maximum(points.value[left] + np.abs(points.slope[left]) * width,
                      points.value[left + 1] + np.abs(points.slope[left + 1]) * width)


def _illinois(evaluate: Evaluation, case: np.ndarray, lo: FloatArray, hi: FloatArray,
              g_lo: FloatArray, g_hi: FloatArray, f_lo: FloatArray, f_hi: FloatArray,
              tolerance_s: float, periods: FloatArray
              ) -> tuple[FloatArray, FloatArray, FloatArray, tuple[np.ndarray, ...]]:
    """The maximum of f in each bracket lo < hi (f' ≥ 0 at lo, ≤ 0 at hi, not both 0).

    A smooth crest: the maximum of the cubic through f and f' at both ends (Hermite)
    while that is well conditioned and the last step did not keep the same end again,
    else the Illinois variant of regula falsi on f', a bisection where an end's slope is
    0; settled at ``tolerance_s`` (or 1e-12 relative width) on its width, or once the
    next step from a sloped bracket would move less (both steps converge superlinearly
    there). Returns the last point.

    A kink (`_Bracket.kinked`, and once found kept: f off the trapezoid of the end slopes,
    the search's own kink test, with ``periods`` the fastest mode's per bracket; or a
    smooth stop whose end tangents still meet more than `KINK_VALUE_TOLERANCE` above the
    better end, where the trapezoid test is blind): f is one branch on one side and
    another on the other, e.g. where the crest of a combination reaches the window's end,
    and f' jumps where they meet. Regula falsi on f' creeps
    towards the jump in steps far shorter than the distance left, so a short step proves
    nothing there. The step is where the tangents at the ends meet (where two straight
    branches cross), or regula falsi with the stale end's slope halved (steps that
    double) where one end has moved twice. Settled once the bracket is within
    ``tolerance_s`` and the slower end's slope times its width (the most f can still gain
    on a concave branch) is within `KINK_VALUE_TOLERANCE` of the better end's f, or at
    1e-12 relative width. Returns the best point evaluated.
    """
    state = _Bracket(lo.copy(), hi.copy(), g_lo.copy(), g_hi.copy(), g_lo.copy(),
                     g_hi.copy(), f_lo.copy(), f_hi.copy(), np.zeros(case.size, dtype=int),
                     periods)
    x = lo.copy()
    value_x = np.full(case.size, -np.inf)
    slope_x = np.zeros(case.size)
    kept_x: tuple[np.ndarray, ...] | None = None
    active = np.arange(case.size)
    trial = state.next_trial(active)
    for _ in range(ITERATIONS):
        if active.size == 0:
            break
        v, g, k = evaluate(case[active], trial)
        if kept_x is None:
            kept_x = tuple(np.zeros((case.size, *part.shape[1:]), dtype=part.dtype)
                           for part in k)
        # the last point, or where the bracket had a kink the best one (the last of those
        # equal to rounding: on a flat top the latest is the nearest)
        take = ~state.kink[active] | (v >= value_x[active] * (1 - BEST_ROUNDING))
        rows = active[take]
        for target, part in zip(kept_x, k, strict=True):
            target[rows] = part[take]
        x[rows], value_x[rows], slope_x[rows] = trial[take], v[take], g[take]
        state.update(active, trial, v, g)
        latest, trial = trial, state.next_trial(active)
        settled = np.maximum(tolerance_s, 1e-12 * (1 + np.abs(latest)))
        width = state.hi[active] - state.lo[active]
        better = np.maximum(state.f_lo[active], state.f_hi[active])
        smooth_stop = (width <= settled) | (
            (np.abs(trial - latest) <= settled) & (state.g_lo[active] != 0)
            & (state.g_hi[active] != 0))
        # a stop whose tangents still leave room above the better end: a kink the
        # trapezoid test missed (a short step proves nothing there)
        missed = (~state.kink[active] & smooth_stop
                  & (state.meeting_value(active) - better > KINK_VALUE_TOLERANCE * better))
        if np.any(missed):
            state.kink[active[missed]] = True
            trial[missed] = state.next_trial(active[missed])
        slower = np.minimum(np.abs(state.true_lo[active]), np.abs(state.true_hi[active]))
        kink_done = (((slower * width <= KINK_VALUE_TOLERANCE * better) & (width <= settled))
                     | (width <= 1e-12 * (1 + np.abs(latest))))
        done = np.where(state.kink[active], kink_done, smooth_stop)
        active, trial = active[~done], trial[~done]
    assert kept_x is not None
    return x, value_x, slope_x, kept_x


BEST_ROUNDING = 1e-13
"""Values of a kinked bracket this close (relative) count as equal: the later is kept."""

KINK_VALUE_TOLERANCE = 1e-12
"""A kinked bracket is settled once f can gain at most this fraction of the better end's
value in it: the slower end's slope times the width (the tangent bounds a concave branch,
and the kink lies inside)."""


@dataclass
class _Bracket:
    """Brackets of f' = 0 being refined: ends, f' there (Illinois-halved and true), f there,
    and which end the last step replaced (1 low, −1 high, 0 none or a flat point)."""

    lo: FloatArray
    hi: FloatArray
    g_lo: FloatArray
    g_hi: FloatArray
    true_lo: FloatArray
    true_hi: FloatArray
    f_lo: FloatArray
    f_hi: FloatArray
    side: np.ndarray
    periods: FloatArray
    repeated: np.ndarray | None = None
    kink: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        # a bracket once kinked stays so (as it narrows, a kink can pass both tests)
        self.kink = self.kinked(np.arange(self.lo.size))

    def kinked(self, active: np.ndarray) -> np.ndarray:
        """Brackets with both ends sloped whose change of f is off the trapezoid of their
        true end slopes by more than one smooth branch allows (`KINK`, the test of
        `largest_over_coast_time`; exact on a parabola)."""
        g_a, g_b = self.true_lo[active], self.true_hi[active]
        small = np.minimum(np.abs(g_a), np.abs(g_b))
        large = np.maximum(np.abs(g_a), np.abs(g_b))
        width = self.hi[active] - self.lo[active]
        f_a, f_b = self.f_lo[active], self.f_hi[active]
        phase = 2 * np.pi * width / self.periods[active]
        off = np.abs(f_b - f_a - 0.5 * (g_a + g_b) * width) > (
            (KINK + phase**2 / 6) * 0.5 * (small + large) * width
            + 1e-12 * np.maximum(f_a, f_b))
        return (small > 0) & off

    def meeting(self, active: np.ndarray) -> FloatArray:
        """Where the tangents at the true ends meet (inside the bracket; else its middle)."""
        a, b = self.lo[active], self.hi[active]
        ga, gb = self.true_lo[active], self.true_hi[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            meet = (self.f_hi[active] - self.f_lo[active] + ga * a - gb * b) / (ga - gb)
        return np.where((meet > a) & (meet < b), meet, 0.5 * (a + b))

    def meeting_value(self, active: np.ndarray) -> FloatArray:
        """The tangents' value where they meet: the most f reaches in the bracket on
        concave branches, with or without a kink between them."""
        return (self.f_lo[active]
                + self.true_lo[active] * (self.meeting(active) - self.lo[active]))

    def next_trial(self, active: np.ndarray) -> FloatArray:
        a, b, ga, gb = self.lo[active], self.hi[active], self.g_lo[active], self.g_hi[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            secant = (a * gb - b * ga) / (gb - ga)
        secant = np.where((secant > a) & (secant < b), secant, 0.5 * (a + b))
        cubic = _hermite_top(a, b, self.f_lo[active], self.f_hi[active],
                             self.true_lo[active], self.true_hi[active])
        repeated = (np.zeros(active.size, dtype=bool) if self.repeated is None
                    else self.repeated[active])
        smooth = np.where(np.isfinite(cubic) & ~repeated, cubic, secant)
        # a kink: the tangents' meeting point, unless one end has moved twice (then regula
        # falsi with that slope halved: steps that double, towards the other end)
        return np.where(self.kink[active] & ~repeated, self.meeting(active), smooth)

    def update(self, active: np.ndarray, trial: FloatArray, v: FloatArray,
               g: FloatArray) -> None:
        ga, gb = self.g_lo[active], self.g_hi[active]
        # a flat point (f' = 0: the maximiser does not move with t_B) replaces the flat
        # end; between two sloped ends the lower one
        flat = g == 0
        to_left = (g > 0) | (flat & ((ga == 0) | ((gb != 0)
                                                 & (self.f_lo[active] <= self.f_hi[active]))))
        # Illinois: halve the stale end's slope when the same end is kept twice
        keep_side = np.where(to_left, 1, -1)
        stale = (self.side[active] == keep_side) & ~flat
        if self.repeated is None:
            self.repeated = np.zeros(self.lo.size, dtype=bool)
        self.repeated[active] = stale
        self.lo[active] = np.where(to_left, trial, self.lo[active])
        self.hi[active] = np.where(to_left, self.hi[active], trial)
        self.g_lo[active] = np.where(to_left, g, np.where(stale, ga / 2, ga))
        self.g_hi[active] = np.where(to_left, np.where(stale, gb / 2, gb), g)
        self.true_lo[active] = np.where(to_left, g, self.true_lo[active])
        self.true_hi[active] = np.where(to_left, self.true_hi[active], g)
        self.f_lo[active] = np.where(to_left, v, self.f_lo[active])
        self.f_hi[active] = np.where(to_left, self.f_hi[active], v)
        self.side[active] = np.where(flat, 0, keep_side)
        self.kink[active] |= self.kinked(active)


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
    parts = _problem(system, load, profile, speed_rad_s, acceleration_rad_s2, jerk_time_s,
                     coast_time_min_s, coast_time_max_s, dof, t_end, deceleration_rad_s2)
    return parts.low.size, parts.low, parts.high, parts.periods, parts.evaluate


@dataclass(frozen=True)
class _Problem:
    """`coast_time_problem`'s parts, with the cycles' tables and the window per case
    (what the compiled search, `coast_time_compiled`, needs besides)."""

    low: FloatArray
    high: FloatArray
    periods: FloatArray
    evaluate: Evaluate
    cycles: CycleTables
    window: FloatArray


def first_grid_size(low: FloatArray, high: FloatArray, periods: FloatArray) -> int:
    """Rows of the search's first grid (`largest_over_coast_time`): what decides its path
    (`solver.choose`)."""
    span = high - low
    n_intervals = np.clip(np.ceil(span / (periods / COARSE_PER_PERIOD)), 1, GRID_MAX // 4)
    return int(np.sum(n_intervals + 1))


def _problem(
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
    cycles: CycleTables | None = None,
) -> _Problem:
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

    # u_a and u_d, the responses to the acceleration and the braking phase alone, once
    # per case: each row's table by superposition (`CycleTables`)
    if cycles is None:
        cycles = cycle_tables(system, b, profile, speed, acceleration, braking, jerk)
    elif cycles.accelerating.n_cases != n_cases:
        raise ValueError(f"{cycles.accelerating.n_cases} cycle tables for {n_cases} cases")
    braking_response = cycles.u_d
    source = np.arange(n_cases) if system.source is None else system.source

    def evaluate(case: np.ndarray, coast: np.ndarray) -> tuple[Peak, FloatArray, FloatArray]:
        """Peak, |q| and the slope of |q| over t_B for rows (case, t_B); on the compiled
        path as the compiled loop evaluates them (`coast_time_compiled.compiled_rows`)."""
        if cycles.usable and solver.choose(case.size) == "compiled":
            from loadcheck.dynamics.coast_time_compiled import compiled_rows

            magnitude, slope, value, t_max, q, q_dot = compiled_rows(
                cycles, dof, window, case, coast, compiled_constants(0.0))
            return Peak(t_max, q, q_dot, value, solver="compiled"), magnitude, slope
        if cycles.usable:
            excitation = cycles.excitation(case, coast)
            peak = peak_of_table(cycles.table(case, excitation), source[case], dof,
                                 window[case])
        else:
            j = None if jerk is None else jerk[case]
            excitation = slewing_acceleration(profile, speed[case], acceleration[case], coast,
                                              j, deceleration_rad_s2=braking[case])
            peak = peak_abs(system.take(case), b[case], excitation, dof, window[case])
        start_of_braking = speed[case] / acceleration[case] + coast
        # ∂q/∂t_B = u̇_d(t − D) (0 before the braking starts)
        u_dot = rate_at(braking_response, case, peak.t_max - start_of_braking)
        slope = np.sign(peak.value) * u_dot[:, dof]
        return peak, np.abs(peak.value), slope

    omega = np.max(system.natural_frequencies_rad_s, axis=1)
    periods = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    return _Problem(low, high, periods, evaluate, cycles, window)


@dataclass(frozen=True)
class CycleTables:
    """The slewing cycles of a batch of cases (one profile) with the responses to their
    two phases, from which the closed-form table of any row (case, t_B) follows by
    superposition, q(t) = u_a(t) − u_d(t − D), D = t_a + t_B, without carrying the state
    through every knot again (`closed_form.modal_segments`, the reference it equals to
    rounding).

    The acceleration phase a has returned to 0 at its last knot t_a, so from there u_a
    is free vibration: on the row's segment that starts at D + t_j (knot j of the braking
    phase d) the modal amplitude is A_a·e^{λ(D + t_j − t_a)} − A_d,j (A_a of u_a's last
    segment, A_d,j of u_d's segment j) and the polynomial is −P_d,j; before D the row's
    segments are u_a's. A rigid-body mode (ω = 0) moves on at its rate after t_a,
    η_a + η̇_a·(t − t_a): its polynomial there is that line, shifted to the segment's start
    D + t_j, minus P_d,j (0 for the elastic modes, whose polynomial part is 0 after t_a)."""

    accelerating: Excitation
    braking: Excitation
    speed_rad_s: FloatArray
    acceleration_rad_s2: FloatArray
    u_a: ModalSegments
    u_d: ModalSegments

    @cached_property
    def braking_rotation(self) -> ComplexArray:
        """e^{λ·t_j} per mode, knot t_j of the braking phase and case, (M, K_d, n)."""
        return np.exp(self.u_a.lam[:, None, :] * self.braking.t_knots.T[None])

    @property
    def usable(self) -> bool:
        """a that ends at rest (u_a is free vibration after it, its polynomial part zero,
        a rigid-body mode's a line) and d that starts at its first knot 0 (`table` rotates
        u_a from t_a to D + t_j by the coast and t_j): the superposition's premises."""
        a, d = self.accelerating, self.braking
        return (bool(np.all(a.values[:, -1] == 0)) and bool(np.all(a.slopes[:, -1] == 0))
                and bool(np.all(d.t_knots[:, 0] == 0)))

    def excitation(self, case: np.ndarray, coast: FloatArray) -> Excitation:
        """φ̈ of rows (case, t_B), as `slewing_acceleration` builds it."""
        a, d = self.accelerating, self.braking
        start = (self.speed_rad_s[case] / self.acceleration_rad_s2[case] + coast)[:, None]
        return Excitation(np.concatenate([a.t_knots[case], d.t_knots[case] + start], axis=1),
                          np.concatenate([a.values[case], -d.values[case]], axis=1),
                          np.concatenate([a.slopes[case], -d.slopes[case]], axis=1))

    def table(self, case: np.ndarray, excitation: Excitation) -> ModalSegments:
        """The closed-form table of rows (case, their φ̈ from `excitation`)."""
        u_a, u_d = self.u_a, self.u_d
        k_a = self.accelerating.n_knots
        n_modes = u_a.poly.shape[0]
        n_segments = excitation.n_knots + 1
        t_start = np.empty((case.size, n_segments))
        t_start[:, 0] = excitation.t_knots[:, 0]
        t_start[:, 1:] = excitation.t_knots
        degree = max(u_a.degree, u_d.degree)
        poly = np.zeros((n_modes, 4, n_segments, case.size))
        poly[:, :degree + 1, :k_a + 1] = u_a.poly[:, :degree + 1, :, case]
        poly[:, :degree + 1, k_a + 1:] = -u_d.poly[:, :degree + 1, 1:, case]
        amplitude = np.empty((n_modes, n_segments, case.size), dtype=complex)
        amplitude[:, :k_a + 1] = u_a.amplitude[:, :, case]
        lam = u_a.lam[:, case]
        # u_a after t_a: free vibration, at D: A_a·e^{λ(D − t_a)}, at D + t_j: that
        # times e^{λ·t_j} (per case, `braking_rotation`)
        coast = excitation.t_knots[:, k_a] - excitation.t_knots[:, k_a - 1]
        at_braking = u_a.amplitude[:, k_a, case] * np.exp(lam * coast)
        amplitude[:, k_a + 1:] = (at_braking[:, None, :] * self.braking_rotation[:, :, case]
                                  - u_d.amplitude[:, 1:, case])
        if u_a.degree == 3:  # rigid-body modes: η_a + η̇_a·(t − t_a) after t_a
            rate = u_a.poly[:, 1, k_a, case]
            shift = coast[None, :] + self.braking.t_knots[case].T  # t_j + D − t_a, (K_d, n)
            poly[:, 0, k_a + 1:] += (u_a.poly[:, 0, k_a, case][:, None, :]
                                     + rate[:, None, :] * shift[None])
            poly[:, 1, k_a + 1:] += rate[:, None, :]
        return ModalSegments(t_start=t_start, poly=poly, amplitude=amplitude, lam=lam,
                             decay=u_a.decay[:, case], omega_d=u_a.omega_d[:, case],
                             modes=u_a.modes[:, :, case], undamped=u_a.undamped,
                             degree=degree)


def cycle_tables(system: ModalSystem, load: FloatArray, profile: str, speed: FloatArray,
                 acceleration: FloatArray, braking: FloatArray,
                 jerk: FloatArray | None) -> CycleTables:
    """`CycleTables` of a batch (one system per case, arrays (n,), ``load`` (n, n_dof));
    ``braking`` the braking phase's mean deceleration (where it equals the acceleration,
    the two phases and their responses are one)."""
    accelerating = acceleration_phase(profile, speed, acceleration, jerk)
    u_a = modal_segments(system, load, accelerating)
    if braking is acceleration or np.array_equal(braking, acceleration):
        return CycleTables(accelerating, accelerating, speed, acceleration, u_a, u_a)
    stopping = acceleration_phase(profile, speed, braking, jerk)
    return CycleTables(accelerating, stopping, speed, acceleration, u_a,
                       modal_segments(system, load, stopping))


def _hermite_top(a: FloatArray, b: FloatArray, f_a: FloatArray, f_b: FloatArray,
                 g_a: FloatArray, g_b: FloatArray) -> FloatArray:
    """The maximum in (a, b) of the cubic with f and f' given at both ends (nan where it
    has none inside, an end's slope is 0, or rounding of f would decide it: the slopes'
    change over the bracket under 1e-8 of f)."""
    h = b - a
    delta = f_b - f_a
    # p'(s)·… = 3C·s² + 2B·s + g_a·h on s = (t − a)/h; its root where p'' < 0
    c3 = 3 * ((g_a + g_b) * h - 2 * delta)
    b2 = 2 * (3 * delta - (2 * g_a + g_b) * h)
    c0 = g_a * h
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b2**2 - 4 * c3 * c0
        s = 2 * c0 / (np.sqrt(disc) - b2)
    usable = ((disc >= 0) & (s > 0) & (s < 1) & (g_a != 0) & (g_b != 0)
              & (np.abs(g_a - g_b) * h > 1e-8 * np.maximum(f_a, f_b)))
    return np.where(usable, a + s * h, np.nan)


def rate_at(table: ModalSegments, case: np.ndarray, t: FloatArray) -> FloatArray:
    """q̇ (rows, n_dof) of the response ``table`` of each row's case at its time t (0
    before the first knot: at rest)."""
    return rates_at(table, case, t, 1)[0]


def rates_at(table: ModalSegments, case: np.ndarray, t: FloatArray, orders: int
             ) -> list[FloatArray]:
    """q̇, q̈, … up to ``orders`` (rows, n_dof each), as `rate_at`."""
    segment = np.sum(t[:, None] >= table.t_start[case, 1:], axis=1)
    tau = np.maximum(t - table.t_start[case, segment], 0.0)
    return table.evaluate(case, segment, np.where(segment > 0, tau, 0.0), orders=orders)[1:]


def _interval_starts(case: np.ndarray) -> np.ndarray:
    """Rows i with row i + 1 of the same case (rows grouped by case, t_B ascending)."""
    return np.flatnonzero(case[:-1] == case[1:])


def _best_per_case(case: np.ndarray, value: FloatArray, n_cases: int) -> FloatArray:
    best = np.full(n_cases, -np.inf)
    np.maximum.at(best, case, value)
    return best


def _earliest_top(case: np.ndarray, coast: FloatArray, value: FloatArray,
                  n_cases: int) -> FloatArray:
    """Per case the shortest t_B whose peak is within `TIE_TOLERANCE` of the largest found
    (`earliest_top_rows`)."""
    return coast[earliest_top_rows(case, coast, value, n_cases)]


def earliest_top_rows(case: np.ndarray, coast: FloatArray, value: FloatArray,
                       n_cases: int) -> np.ndarray:
    """Per case the row of the shortest t_B whose value is within `TIE_TOLERANCE` of the
    largest found: equal maxima recur over t_B (undamped free vibration after the cycle,
    exactly for one mode), and rounding must not choose among them."""
    top = np.full(n_cases, -np.inf)
    np.maximum.at(top, case, value)
    rows = np.flatnonzero(value >= top[case] * (1 - TIE_TOLERANCE))
    order = rows[np.lexsort((coast[rows], case[rows]))]
    first = np.ones(order.size, dtype=bool)
    first[1:] = case[order][1:] != case[order][:-1]
    return order[first]


def _earliest_top_near(case: np.ndarray, coast: FloatArray, value: FloatArray,
                       root: np.ndarray, periods: FloatArray, n_cases: int) -> np.ndarray:
    """Per case the row of the shortest t_B whose value is within `TIE_TOLERANCE` of the
    largest (`earliest_top_rows`), or, if a refined maximum (``root``) of the same crest
    qualifies too (within a quarter period after it and before the next point below the
    tolerance), of the best such: the earliest of equal crests, and of that crest the
    refined maximum, not a point on its flank within the tolerance of it (nor one that
    rounding favours where f is flat). Rows ordered by case, then t_B."""
    first = earliest_top_rows(case, coast, value, n_cases)
    start = np.full(n_cases, np.inf)
    start[case[first]] = coast[first]
    top = _best_per_case(case, value, n_cases)
    within = value >= top[case] * (1 - TIE_TOLERANCE)
    # where the earliest crest ends: the next point of its case below the tolerance (two
    # crests of equal height can lie within a quarter period where modes are commensurate)
    below = np.flatnonzero(~within)
    after = np.searchsorted(below, first)
    end = np.full(n_cases, np.inf)
    ends = after < below.size
    next_below = below[after[ends]]
    same = case[next_below] == case[first[ends]]
    end[case[first[ends][same]]] = coast[next_below[same]]
    rows = np.flatnonzero(root & within & (coast >= start[case]) & (coast < end[case])
                          & (coast <= start[case] + periods[case] / 4))
    order = rows[np.lexsort((coast[rows], -value[rows], case[rows]))]
    pick = np.ones(order.size, dtype=bool)
    pick[1:] = case[order][1:] != case[order][:-1]
    out = np.full(n_cases, -1, dtype=np.intp)
    out[case[first]] = first
    out[case[order[pick]]] = order[pick]
    return out


def _unit_grids(n_intervals: np.ndarray) -> FloatArray:
    """Per case n + 1 points evenly spaced over [0, 1] (as `numpy.linspace`), one case
    after another."""
    n = np.repeat(n_intervals, n_intervals + 1)
    start = np.repeat(np.cumsum(n_intervals + 1) - (n_intervals + 1), n_intervals + 1)
    step = np.arange(n.size) - start
    out = step * (1.0 / n)  # numpy.linspace's arithmetic: k·(1/n), the end exactly 1
    out[step == n] = 1.0
    return out


def _argmax_per_case(case: np.ndarray, value: FloatArray, n_cases: int) -> np.ndarray:
    """Row of the largest value of each case (rows grouped by case, ascending)."""
    order = np.lexsort((-value, case))
    first = np.ones(order.size, dtype=bool)
    first[1:] = case[order][1:] != case[order][:-1]
    rows = order[first]
    if rows.size != n_cases:
        raise ValueError("every case needs at least one coast time")
    return rows
