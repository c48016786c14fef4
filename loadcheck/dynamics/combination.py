"""The largest |w·q(t) + v·q̇(t) + c·s(t)| over time and coast time: a linear combination
of the response, its rate and the excitation, such as the slewing-ring torque T_ring =
(J_s − m2·r²)·φ̈ − r·k2·x2 − r·Σ(C·q̇) (its elastic and, with damping, its damping forces
on both masses: `ModalSystem.damping_force_weights`) or the drive torque T_ring +
J_drive·φ̈.

Over time (`largest_combination`): on each segment of the excitation the combination is
a closed form P(τ) + Σ Re(G_i·e^{λ_i τ}) (P of degree ≤ 3: the response's polynomial
part plus c·s, which is linear there), searched exactly by the peak search
(`loadcheck.dynamics.peaks`, exact to rounding, the earliest of crests within its
`TIE_TOLERANCE`). s jumps at the knots of a rectangular profile: the search then closes
each segment on its own form (`Coordinate.jumps`), both one-sided limits at every knot
being candidates, in one search per case; at a knot the larger limit counts, and the
value reported is that side's (its sign too).

Over the coast time (`combination_sweep`): every listed t_B exactly; with the continuous
search also the range between the smallest and largest listed value, by the one t_B
search of `loadcheck.dynamics.coast_time` (`largest_over_coast_time`) on the slope of
f(t_B) = max over the fixed window [0, t_end] of |T(t; t_B)| by the envelope theorem.

The slope. With φ̈(t; t_B) = a(t) − d(t − D), D = t_a + t_B, the response is q = u_a(t) −
u_d(t − D) (u_a the response to the acceleration phase alone, u_d to the braking phase
alone, both from rest) and T(t) = w·q(t) + v·q̇(t) + c·φ̈(t) (below, w·u̇ stands for
w·u̇ + v·ü: the rate of the combination's response part). f is the upper envelope of branches
smooth in t_B: crests of T inside a segment and one-sided limits at the segment ends. At
the maximiser t*:

- t* < D (the acceleration phase or the coast, the fixed knot t_a included): T there does
  not depend on t_B, f' = 0;
- t* ≥ D (the coast's end D⁻, D⁺, the braking phase's knots D + s_k, crests after D), not
  the window's end: the branch moves with the braking, t* = D + s at fixed s, and
  dT/dt_B = w·u̇_a(t*) + c·ȧ(t*) = w·u̇_a(t*) (a = 0 after t_a). At a smooth crest Ṫ(t*)
  = 0, so this equals the partial derivative at fixed t, w·u̇_d(t* − D) + c·ḋ(t* − D),
  which follows from it by subtracting Ṫ; at a moving knot it is the one-sided limit's
  derivative. u̇_a(t*) is the response to the acceleration phase alone, computed directly;
- t* = t_end (fixed): ∂T/∂t_B = w·u̇_d(t_end − D) + c·ḋ(t_end − D), ḋ the braking
  phase's slope there (0 for rectangular profiles and after the braking phase);

f' = sign(T(t*))·(that). The place of t* is classified from the reported time within
`KNOT_TOLERANCE`·(1 + t) seconds (rounding of a knot's time: the limit at D comes back as
the segment's start plus its length); a wrong class where two branches meet changes a
slope at a kink only, never a value (every value is an exact evaluation). Where the
maximiser jumps between branches f has an upward kink, so interior maxima are where f'
goes from + to − (`loadcheck.dynamics.coast_time`). Tested against central finite
differences (`test_combination`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics import solver
from loadcheck.dynamics.closed_form import ModalSegments, modal_segments
from loadcheck.dynamics.coast_time import (
    KNOT_TOLERANCE,
    CycleTables,
    compiled_constants,
    cycle_tables,
    earliest_top_rows,
    first_grid_size,
    largest_over_coast_time,
    rates_at,
)
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem, modal_system
from loadcheck.dynamics.peaks.coordinate import Coordinate
from loadcheck.dynamics.peaks.search import search_coordinate
from loadcheck.dynamics.profiles import acceleration_phase, slewing_acceleration
from loadcheck.dynamics.sweep import SlewingDrive, SweepSettings

COAST_TIME_TOLERANCE_S = 1e-6
"""A bracket of t_B narrower than this (absolute, seconds) is settled; at a smooth maximum
the value is then off by about ½·(ω·1e-6)² of it, 5e-11 at ω = 10 rad/s (only the value
is kept, no simultaneous coordinate, unlike `coast_time.COAST_TIME_TOLERANCE_S`). Not so
at a kink of f where the maximiser jumps to the window's end (a window that ends during
braking, with a steep c·ḋ there): the step rule of the bracket search can stop early
there and keep the steep side's last trial, up to 1.1e-6 low (found for jerk-limited
braking 5× faster than the acceleration, ζ = 0.3, an 18 s window; both solver paths)."""


@dataclass(frozen=True)
class CombinationPeak:
    """The largest |w·q + c·s| per case: its signed value and its time."""

    value: FloatArray
    t_max: FloatArray


def largest_combination(system: ModalSystem, load: ArrayLike, excitation: Excitation,
                        weights: ArrayLike, excitation_weight: ArrayLike, t_end: ArrayLike,
                        rate_weights: ArrayLike | None = None) -> CombinationPeak:
    """The largest |w·q(t) + v·q̇(t) + c·s(t)| per case over [0, t_end], from rest, and its
    time; ``weights`` w and ``rate_weights`` v (None: 0) (n_cases, n_dof) or (n_dof,),
    ``excitation_weight`` (n_cases,) or scalar."""
    n = max(system.n_cases, excitation.n_cases)
    table = modal_segments(system, load, excitation)
    if excitation.n_cases != n:
        excitation = excitation.take(np.zeros(n, dtype=np.intp))
    if system.n_cases == 1:
        source = np.zeros(n, dtype=np.intp)
    else:  # cases of one decomposed system share the search's phasor tables
        source = np.arange(n) if system.source is None else system.source
    return combination_peak(table, excitation, np.asarray(source, dtype=np.intp), weights,
                            excitation_weight, t_end, rate_weights)


def combination_peak(table: ModalSegments, excitation: Excitation, source: np.ndarray,
                     weights: ArrayLike, excitation_weight: ArrayLike, t_end: ArrayLike,
                     rate_weights: ArrayLike | None = None) -> CombinationPeak:
    """`largest_combination` of a closed-form table and its excitation (one row each);
    ``source`` as `search_coordinate`'s."""
    n = table.n_cases
    w = np.broadcast_to(np.asarray(weights, dtype=float), (n, table.n_dof))
    v = (None if rate_weights is None
         else np.broadcast_to(np.asarray(rate_weights, dtype=float), (n, table.n_dof)))
    c = np.broadcast_to(np.asarray(excitation_weight, dtype=float), (n,))
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,)).copy()
    if np.any(~np.isfinite(window)) or np.any(window <= 0):
        raise ValueError("the end of the window t_end must be positive and finite")
    if np.any(excitation.t_knots < 0):
        raise ValueError("excitation knots must not be negative (the window starts at 0)")
    row = Coordinate.of_combination(table, w, excitation.values, excitation.slopes, c,
                                    window, v)
    segment, tau, _path = search_coordinate(row, window, source)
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

    def phases(self, case: np.ndarray) -> tuple[Excitation, Excitation]:
        """The acceleration phase a and the braking phase d (both positive, from 0)."""
        jerk = None if self.jerk_time_s is None else self.jerk_time_s[case]
        speed = self.speed_rad_s[case]
        accelerating = acceleration_phase(self.profile, speed,
                                          self.acceleration_rad_s2[case], jerk)
        if self.deceleration_rad_s2 is None:
            return accelerating, accelerating
        return accelerating, acceleration_phase(self.profile, speed,
                                                self.deceleration_rad_s2[case], jerk)

    def take(self, case: np.ndarray) -> SlewingCycles:
        """The cycles of the cases at ``case``."""
        jerk, braking = self.jerk_time_s, self.deceleration_rad_s2
        return SlewingCycles(self.profile, self.speed_rad_s[case],
                             self.acceleration_rad_s2[case],
                             None if jerk is None else jerk[case],
                             None if braking is None else braking[case])

    def start_of_braking(self, case: np.ndarray, coast_time_s: FloatArray) -> FloatArray:
        """D = t_a + t_B."""
        return self.speed_rad_s[case] / self.acceleration_rad_s2[case] + coast_time_s


def combination_sweep(system: ModalSystem, load: ArrayLike, cycles: SlewingCycles,
                      weights: ArrayLike, excitation_weight: ArrayLike, t_end: ArrayLike,
                      listed_coast_times_s: Sequence[ArrayLike],
                      continuous: ArrayLike, rate_weights: ArrayLike | None = None,
                      tables: CycleTables | None = None) -> CombinationSweep:
    """The largest |w·q(t) + v·q̇(t) + c·φ̈(t)| over [0, t_end] and over the coast times,
    per case: every listed t_B of the case, and where ``continuous`` is True also the
    range between its smallest and largest listed t_B (module docstring). ``system`` one
    per case (or one for all); ``load``, ``weights`` w, ``rate_weights`` v (None: 0)
    (n, n_dof); arrays (n,). ``tables``: the cases' `cycle_tables` (of ``system``,
    ``load`` and ``cycles``) where the caller has built them, else built here as needed."""
    n = cycles.speed_rad_s.size
    if system.n_cases == 1 and n > 1:
        system = system.take(np.zeros(n, dtype=np.intp))
    b = np.broadcast_to(np.atleast_2d(np.asarray(load, dtype=float)), (n, system.n_dof))
    w = np.broadcast_to(np.asarray(weights, dtype=float), (n, system.n_dof))
    v = np.broadcast_to(np.asarray(0.0 if rate_weights is None else rate_weights,
                                   dtype=float), (n, system.n_dof))
    rated = rate_weights is not None
    c = np.broadcast_to(np.asarray(excitation_weight, dtype=float), (n,))
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,))
    searched = np.broadcast_to(np.asarray(continuous, dtype=bool), (n,))
    # the cases share a few lists of t_B (as a rule one): each converted once
    arrays: dict[int, tuple[FloatArray, float, float]] = {}
    listed, low_list, high_list = [], [], []
    for t in listed_coast_times_s:
        known = arrays.get(id(t))
        if known is None:
            array = np.atleast_1d(np.asarray(t, dtype=float))
            known = arrays[id(t)] = (array, array.min(), array.max())
        listed.append(known[0])
        low_list.append(known[1])
        high_list.append(known[2])
    low, high = np.array(low_list), np.array(high_list)
    value, coast_out, time_out = np.zeros(n), np.zeros(n), np.zeros(n)

    discrete = np.flatnonzero(~(searched & (high > low)))
    if discrete.size:
        case = np.repeat(discrete, [listed[i].size for i in discrete])
        coast = np.concatenate([listed[i] for i in discrete])
        found = largest_combination(system.take(case), b[case], cycles.excitation(case, coast),
                                    w[case], c[case], window[case],
                                    v[case] if rated else None)
        row = earliest_top_rows(case, coast, np.abs(found.value), n)
        chosen = case[row]
        value[chosen], coast_out[chosen], time_out[chosen] = (
            found.value[row], coast[row], found.t_max[row])

    wanted = np.flatnonzero(searched & (high > low))
    every = wanted.size == n  # the caller's tables are these cases' (else built anew)
    if wanted.size and _compiled_sweep(system.take(wanted), b[wanted], cycles.take(wanted),
                                       w[wanted], c[wanted], window[wanted],
                                       [listed[i] for i in wanted], low[wanted],
                                       high[wanted], (value, coast_out, time_out, wanted),
                                       v[wanted] if rated else None,
                                       tables if every else None):
        wanted = wanted[:0]
    if wanted.size:
        problem = combination_problem(system.take(wanted), b[wanted], cycles.take(wanted),
                                      w[wanted], c[wanted], window[wanted],
                                      v[wanted] if rated else None, tables if every else None)

        def evaluate(local: np.ndarray, coast: FloatArray
                     ) -> tuple[FloatArray, FloatArray, tuple[np.ndarray, ...]]:
            found, magnitude, slope = problem(local, coast)
            return magnitude, slope, (found.value, found.t_max)

        omega = np.max(system.natural_frequencies_rad_s[wanted], axis=1)
        periods = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
        local_listed = np.repeat(np.arange(wanted.size), [listed[i].size for i in wanted])
        top = largest_over_coast_time(
            evaluate, low[wanted], high[wanted], periods, COAST_TIME_TOLERANCE_S,
            listed=(local_listed, np.concatenate([listed[i] for i in wanted])))
        value[wanted], time_out[wanted] = top.kept
        coast_out[wanted] = top.coast_time_s
    return CombinationSweep(value=value, coast_time_s=coast_out, t_max=time_out)


def _compiled_sweep(system: ModalSystem, load: FloatArray, cycles: SlewingCycles,
                    weights: FloatArray, excitation_weight: FloatArray, t_end: FloatArray,
                    listed: list[FloatArray], low: FloatArray, high: FloatArray,
                    into: tuple[FloatArray, FloatArray, FloatArray, np.ndarray],
                    rate_weights: FloatArray | None, tables: CycleTables | None = None
                    ) -> bool:
    """The continuous search of `combination_sweep` in one compiled loop
    (`coast_time_compiled`) where the solver takes the compiled path and the rows'
    tables superpose (`CycleTables.usable`): the results into ``into`` (value, t_B, t*
    and the cases' rows there); False where it does not run (the numpy driver then).
    ``tables`` the cases' `cycle_tables` where built already."""
    omega = np.max(system.natural_frequencies_rad_s, axis=1)
    periods = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    if solver.choose(first_grid_size(low, high, periods)) != "compiled":
        return False
    rows = tables if tables is not None else phase_tables(system, load, cycles)
    if not rows.usable:
        return False
    from loadcheck.dynamics.coast_time_compiled import compiled_top

    modes = rows.u_a.modes  # the modal weights as `Coordinate.of_combination` forms them
    found = compiled_top(rows, weights, np.einsum("dmn,nd->mn", modes, weights),
                         excitation_weight, t_end, low, high, periods, 0, True,
                         compiled_constants(COAST_TIME_TOLERANCE_S),
                         listed=(np.repeat(np.arange(low.size), [t.size for t in listed]),
                                 np.concatenate(listed)),
                         rate_weights=rate_weights,
                         modal_rate_weights=None if rate_weights is None
                         else np.einsum("dmn,nd->mn", modes, rate_weights))
    value, coast_out, time_out, wanted = into
    value[wanted], coast_out[wanted], time_out[wanted] = (found.value, found.coast_time_s,
                                                          found.t_max)
    return True


def combination_problem(system: ModalSystem, load: FloatArray, cycles: SlewingCycles,
                        weights: FloatArray, excitation_weight: FloatArray,
                        t_end: FloatArray, rate_weights: FloatArray | None = None,
                        tables: CycleTables | None = None
                        ) -> Callable[[np.ndarray, FloatArray],
                                      tuple[CombinationPeak, FloatArray, FloatArray]]:
    """f for rows (case, t_B) of a batch (one system per case, arrays (n,) or (n, n_dof)):
    the largest |w·q + v·q̇ + c·φ̈| over [0, t_end] (`CombinationPeak`; ``rate_weights`` v,
    None: 0), its magnitude and its slope over t_B by the envelope theorem (module
    docstring). ``tables`` the cases' `cycle_tables` where built already."""
    # u_a and u_d, the responses to the acceleration and the braking phase alone
    rows = tables if tables is not None else phase_tables(system, load, cycles)
    braking, phase_responses = rows.braking, (rows.u_a, rows.u_d)
    source = np.arange(cycles.speed_rad_s.size) if system.source is None else system.source

    def evaluate(case: np.ndarray, coast: FloatArray
                 ) -> tuple[CombinationPeak, FloatArray, FloatArray]:
        rates = None if rate_weights is None else rate_weights[case]
        if rows.usable:  # each row's table by superposition
            excitation = rows.excitation(case, coast)
            found = combination_peak(rows.table(case, excitation), excitation, source[case],
                                     weights[case], excitation_weight[case], t_end[case],
                                     rates)
        else:
            found = largest_combination(system.take(case), load[case],
                                        cycles.excitation(case, coast), weights[case],
                                        excitation_weight[case], t_end[case], rates)
        slope = combination_slope(found, case, cycles.start_of_braking(case, coast),
                                  t_end[case], weights[case], excitation_weight[case],
                                  braking, phase_responses, rates)
        return found, np.abs(found.value), slope

    return evaluate


def phase_tables(system: ModalSystem, load: FloatArray, cycles: SlewingCycles) -> CycleTables:
    """`cycle_tables` of the cases' cycles: u_a and u_d, the responses to the acceleration
    and the braking phase alone."""
    return cycle_tables(system, load, cycles.profile, cycles.speed_rad_s,
                        cycles.acceleration_rad_s2,
                        cycles.acceleration_rad_s2 if cycles.deceleration_rad_s2 is None
                        else cycles.deceleration_rad_s2, cycles.jerk_time_s)


def combination_slope(found: CombinationPeak, case: np.ndarray, start_of_braking: FloatArray,
                      t_end: FloatArray, weights: FloatArray, excitation_weight: FloatArray,
                      braking: Excitation,
                      phase_responses: tuple[ModalSegments, ModalSegments],
                      rate_weights: FloatArray | None = None) -> FloatArray:
    """The slope over t_B of f = max_t |T(t; t_B)| at the maximiser ``found`` (rows; the
    module docstring): 0 before the braking starts, w·u̇_a(t*) + v·ü_a(t*) from it on,
    w·u̇_d(t_end − D) + v·ü_d(t_end − D) + c·ḋ(t_end − D) at the window's end (v the
    ``rate_weights``, None: 0). ``case`` each row's case in ``braking`` (the braking phase
    d) and ``phase_responses`` (u_a, u_d of each case)."""
    t = found.t_max
    at_end = t >= t_end - KNOT_TOLERANCE * (1 + t_end)
    moving = ~at_end & (t >= start_of_braking - KNOT_TOLERANCE * (1 + start_of_braking))
    slope = np.zeros(t.size)
    accelerating_response, braking_response = phase_responses
    rows = np.flatnonzero(moving)
    if rows.size:
        slope[rows] = _response_rate(accelerating_response, case[rows], t[rows],
                                     weights[rows], rate_weights, rows)
    rows = np.flatnonzero(at_end)
    if rows.size:
        tau = t_end[rows] - start_of_braking[rows]
        slope[rows] = (_response_rate(braking_response, case[rows], tau, weights[rows],
                                      rate_weights, rows)
                       + excitation_weight[rows] * _slope_at(braking.take(case[rows]), tau))
    return np.sign(found.value) * slope


def _response_rate(table: ModalSegments, case: np.ndarray, t: FloatArray,
                   weights: FloatArray, rate_weights: FloatArray | None, rows: np.ndarray
                   ) -> FloatArray:
    """w·u̇(t) + v·ü(t) of the response ``table`` (v = ``rate_weights[rows]``, None: 0)."""
    if rate_weights is None:
        u_dot, = rates_at(table, case, t, 1)
        return np.einsum("ij,ij->i", weights, u_dot)
    u_dot, u_ddot = rates_at(table, case, t, 2)
    return (np.einsum("ij,ij->i", weights, u_dot)
            + np.einsum("ij,ij->i", rate_weights[rows], u_ddot))


def _slope_at(phase: Excitation, tau: FloatArray) -> FloatArray:
    """ṡ(τ) of each case's phase (0 before its first knot; right-continuous)."""
    k = np.sum(phase.t_knots <= tau[:, None], axis=1) - 1
    inside = k >= 0
    return np.where(inside, phase.slopes[np.arange(tau.size), np.maximum(k, 0)], 0.0)


def cycle_groups(drives: Sequence[SlewingDrive], analyses: Sequence[SweepSettings]
                 ) -> list[tuple[float, np.ndarray, SlewingCycles]]:
    """The cases of a batch grouped by (drive profile, damping ratio), in order of first
    appearance: per group ζ, the cases' indices and their slewing cycles (the braking
    phase's deceleration where a drive states one, else its acceleration)."""
    groups: dict[tuple[str, float], list[int]] = {}
    for i, (drive, analysis) in enumerate(zip(drives, analyses, strict=True)):
        groups.setdefault((drive.profile, float(analysis.damping_ratio)), []).append(i)
    out = []
    for (profile, zeta), rows in groups.items():
        chosen = [drives[i] for i in rows]
        cycles = SlewingCycles(
            profile, np.array([d.speed_rad_s for d in chosen], dtype=float),
            np.array([d.acceleration_rad_s2 for d in chosen], dtype=float),
            np.array([d.jerk_time_s for d in chosen], dtype=float)
            if profile == "jerk_limited" else None,
            np.array([getattr(d, "deceleration_rad_s2", None) or d.acceleration_rad_s2
                      for d in chosen], dtype=float))
        out.append((zeta, np.array(rows, dtype=np.intp), cycles))
    return out


def combination_sweeps(drives: Sequence[SlewingDrive], analyses: Sequence[SweepSettings],
                       mass: FloatArray, stiffness: FloatArray, load: FloatArray,
                       weights: FloatArray, excitation_weights: Mapping[str, FloatArray],
                       t_end: FloatArray, damping_forces: bool = False
                       ) -> dict[str, CombinationSweep]:
    """`combination_sweep` of every case of a batch, for each named excitation weight
    (e.g. the ring torque's J_s − m2·r² and the drive torque's J_s − m2·r² + J_drive),
    with the same ``weights`` (n, n_dof) on the coordinates: the cases grouped by (drive
    profile, damping ratio), one modal decomposition per group; each case's listed t_B
    (``analysis.coast_times_s``) and, with ``coast_time_search = 'continuous'``, the
    range between them. ``mass``, ``stiffness`` (n, d, d), ``load`` (n, d), ``t_end`` (n,).

    ``damping_forces``: the ``weights`` are elastic forces (w = −u·K, e.g. the ring
    torque's −r·k2 on x2), and the damping forces that go with them under the group's
    damping ratio are added on q̇ (`ModalSystem.damping_force_weights`); off, the
    combination is w·q + c·φ̈ as given (a coordinate, not a force)."""
    n = len(drives)
    out = {name: CombinationSweep(np.zeros(n), np.zeros(n), np.zeros(n))
           for name in excitation_weights}
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n,))
    for zeta, idx, cycles in cycle_groups(drives, analyses):
        system = modal_system(mass[idx], stiffness[idx], zeta)
        listed = [analyses[i].coast_times_s for i in idx]
        searched = np.array([analyses[i].coast_time_search == "continuous" for i in idx])
        rates = (system.damping_force_weights(weights[idx])
                 if damping_forces and zeta > 0 else None)
        # u_a and u_d once for every named weight (they differ in c only)
        tables = phase_tables(system, load[idx], cycles) if np.any(searched) else None
        for name, weight in excitation_weights.items():
            found = combination_sweep(system, load[idx], cycles, weights[idx],
                                      np.asarray(weight, dtype=float)[idx], window[idx],
                                      listed, searched, rates, tables)
            for target, part in ((out[name].value, found.value),
                                 (out[name].coast_time_s, found.coast_time_s),
                                 (out[name].t_max, found.t_max)):
                target[idx] = part
    return out
