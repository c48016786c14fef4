"""The coast-time sweep shared by the dynamic methods: every t_B of every case, batched.

A slewing cycle accelerates for t_a = ω/ω̇, coasts for t_B and decelerates; the methods
look for the t_B with the largest response of one coordinate (the boom tip's x2 for the
vibration model, the swing z for FEM 1.001). For a batch of cases (each with its own
linear system M·q̈ + K·q = b·φ̈) this module

- groups the cases by (drive profile, damping ratio): each group is one solver call;
- evaluates every listed t_B (``analysis.coast_times_s``) exactly (`peak_abs`);
- with ``analysis.coast_time_search = 'continuous'`` also searches the worst t_B between
  the smallest and largest listed value (`worst_coast_time`);
- searches a fixed window per case: ``analysis.duration_s``, or, if longer, the longest
  cycle and `PERIODS_AFTER_MOTION` damped periods of the slowest elastic mode after it.

The result is columnar (`CoastTimeSweeps`), so that a method computes its factors for
the whole batch at once; ``sweeps[i]`` gives one case's `CoastTimeSweep`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property, partial
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics import solver
from loadcheck.dynamics.coast_time import (
    CycleTables,
    compiled_constants,
    cycle_tables,
    worst_coast_time,
)
from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.modal import ModalSystem, modal_system
from loadcheck.dynamics.peaks import Peak, peak_abs
from loadcheck.dynamics.profiles import slewing_acceleration


class SlewingDrive(Protocol):
    """What the sweep reads of a drive setting (`loadcheck.crane.Drive` is one)."""

    speed_rad_s: float
    acceleration_rad_s2: float
    jerk_time_s: float | None
    profile: str


class SweepSettings(Protocol):
    """What the sweep reads of the analysis settings (`loadcheck.crane.Analysis` is one)."""

    coast_times_s: Sequence[float]
    duration_s: float
    damping_ratio: float
    coast_time_search: Literal["discrete", "continuous"]

PERIODS_AFTER_MOTION = 2
"""The window holds the longest cycle and this many damped periods of the slowest mode."""

def window_s(speed_rad_s: FloatArray, acceleration_rad_s2: FloatArray,
             braking_rad_s2: FloatArray, longest_coast_time_s: FloatArray,
             damping_ratio: FloatArray, duration_s: FloatArray,
             slowest_frequency_rad_s: FloatArray) -> FloatArray:
    """The window searched per case: the analysis's duration, or where longer the longest
    cycle (t_a + t_d + the largest t_B) and `PERIODS_AFTER_MOTION` damped periods of the
    slowest mode after it."""
    period = 2 * np.pi / (slowest_frequency_rad_s * np.sqrt(1.0 - damping_ratio**2))
    needed = (speed_rad_s / acceleration_rad_s2 + speed_rad_s / braking_rad_s2
              + longest_coast_time_s + PERIODS_AFTER_MOTION * period)
    return np.maximum(duration_s, needed)


PROBES_PER_PERIOD = 4
"""Probe t_B per period of the fastest mode where a case is decided above a value
(`coast_time_sweeps`'s ``decided_above``): a quarter of the continuous search's grid."""
PROBES_MAX = 1000

@dataclass(frozen=True)
class CoastTimeSweep:
    """The t_B sweep of one case: the response at t_max for each listed t_B, and the
    continuous search's worst t_B if it ran (one row of `CoastTimeSweeps`)."""

    dof: int
    coast_times_s: FloatArray
    q_m: FloatArray
    """(k, n): every coordinate at t_max, per listed t_B."""
    t_max_s: FloatArray
    window_s: float
    window_extended: bool
    """True when ``analysis.duration_s`` was too short and the window was lengthened."""
    continuous: tuple[float, FloatArray, float] | None
    """(t_B, q at t_max, t_max) of the continuous search, if it ran."""

    @cached_property
    def peak(self) -> FloatArray:
        """|q_dof(t_max)| per listed t_B."""
        return np.abs(self.q_m[:, self.dof])


@dataclass(frozen=True)
class Worst:
    """The worst t_B of every case of a `CoastTimeSweeps` (the largest |q_dof|)."""

    coast_time_s: FloatArray
    q: FloatArray
    """(cases, n): every coordinate at t_max."""
    t_max_s: FloatArray
    continuous: NDArray[np.bool_]
    """True where the continuous search found it (above every listed t_B)."""


@dataclass(frozen=True)
class CoastTimeSweeps:
    """The t_B sweeps of a batch of cases, as columns: rows ``starts[i]:starts[i + 1]``
    are case i's listed t_B. ``sweeps[i]`` is case i's `CoastTimeSweep`."""

    dof: int
    coast_times_s: FloatArray
    """(rows,): the listed t_B of every case, one after another."""
    q_m: FloatArray
    """(rows, n): every coordinate at t_max, per row."""
    t_max_s: FloatArray
    starts: NDArray[np.intp]
    """(cases + 1,): where each case's rows start."""
    window_s: FloatArray
    window_extended: NDArray[np.bool_]
    continuous_case: NDArray[np.intp]
    """The cases for which the continuous search ran, ascending."""
    continuous_coast_time_s: FloatArray
    continuous_q: FloatArray
    continuous_t_max_s: FloatArray

    def __len__(self) -> int:
        return self.starts.size - 1

    def __getitem__(self, i: int) -> CoastTimeSweep:
        rows = slice(int(self.starts[i]), int(self.starts[i + 1]))
        k = int(np.searchsorted(self.continuous_case, i))
        found = k < self.continuous_case.size and self.continuous_case[k] == i
        return CoastTimeSweep(
            dof=self.dof, coast_times_s=self.coast_times_s[rows], q_m=self.q_m[rows],
            t_max_s=self.t_max_s[rows], window_s=float(self.window_s[i]),
            window_extended=bool(self.window_extended[i]),
            continuous=(float(self.continuous_coast_time_s[k]), self.continuous_q[k],
                        float(self.continuous_t_max_s[k])) if found else None)

    def __iter__(self) -> Iterator[CoastTimeSweep]:
        return (self[i] for i in range(len(self)))

    @cached_property
    def peak(self) -> FloatArray:
        """|q_dof(t_max)| per row."""
        return np.abs(self.q_m[:, self.dof])

    @cached_property
    def listed_worst_row(self) -> NDArray[np.intp]:
        """(cases,): the row of each case's largest listed peak (the first of equals)."""
        return segment_argmax(self.peak, self.starts)

    @cached_property
    def has_continuous(self) -> NDArray[np.bool_]:
        """(cases,): True where the continuous search ran."""
        out = np.zeros(len(self), dtype=bool)
        out[self.continuous_case] = True
        return out

    def worst(self) -> Worst:
        """Per case the t_B of the largest peak: a listed one, or the continuous search's
        where it is larger."""
        row = self.listed_worst_row
        coast, q, t_max = self.coast_times_s[row], self.q_m[row], self.t_max_s[row]
        found = np.zeros(len(self), dtype=bool)
        c = self.continuous_case
        if c.size:
            better = np.abs(self.continuous_q[:, self.dof]) > self.peak[row[c]]
            chosen = c[better]
            found[chosen] = True
            coast[chosen] = self.continuous_coast_time_s[better]
            q[chosen] = self.continuous_q[better]
            t_max[chosen] = self.continuous_t_max_s[better]
        return Worst(coast_time_s=coast, q=q, t_max_s=t_max, continuous=found)



def segment_argmax(values: FloatArray, starts: NDArray[np.intp]) -> NDArray[np.intp]:
    """Index of the largest value of each segment ``starts[i]:starts[i + 1]`` (every
    segment non-empty; the first of equal values). A NaN counts as the largest, as in
    `numpy.argmax`, so that it reaches the result (and there becomes a case error)."""
    if np.any(np.diff(starts) <= 0):
        raise ValueError("every case needs at least one listed coast time")
    key = np.where(np.isnan(values), np.inf, values)
    top = np.maximum.reduceat(key, starts[:-1])
    owner = np.repeat(np.arange(starts.size - 1), np.diff(starts))
    hits = np.flatnonzero(key == top[owner])  # at least the maximum itself, per segment
    first = np.ones(hits.size, dtype=bool)
    first[1:] = owner[hits[1:]] != owner[hits[:-1]]
    return hits[first]


def coast_time_sweeps(
    drives: Sequence[SlewingDrive],
    analyses: Sequence[SweepSettings],
    mass: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    load: NDArray[np.float64],
    slowest_frequency_rad_s: NDArray[np.float64],
    dof: int,
    decided_above: NDArray[np.float64] | None = None,
    search_undecided: bool = True,
) -> CoastTimeSweeps:
    """The sweeps of every case: its drive setting and analysis settings, ``mass``,
    ``stiffness`` (n, d, d) and ``load`` (n, d) per case, ``slowest_frequency_rad_s`` (n,) of
    the slowest elastic mode (for the window).

    ``decided_above`` (n,), for a decision only (``loadcheck tune``): a case whose |q_dof|
    exceeds it at some t_B needs no larger one. Its continuous search is skipped when a
    listed t_B exceeds it, or a probe of `PROBES_PER_PERIOD` t_B per period of the fastest
    mode does (`_probe`; the probe's largest is then the case's continuous result, a
    lower bound of the search's, above ``decided_above``); every other case is searched
    exactly as without it. NaN or +inf: never decided (the exact search).
    ``search_undecided=False`` (with ``decided_above``): no continuous search at all, the
    listed t_B and the probe only (every value a lower bound of the search's; a cheap
    first stage of a decision that several coordinates can make)."""
    n = len(drives)
    if len(analyses) != n:
        raise ValueError(f"{n} drives but {len(analyses)} analysis settings")
    # the cases of a batch share a few drives and (as a rule) one analysis: their values
    # once per distinct object, then spread to the cases
    drive_of, drives = _distinct(drives)
    analysis_of, analyses = _distinct(analyses)
    speed = np.array([d.speed_rad_s for d in drives])[drive_of]
    accel = np.array([d.acceleration_rad_s2 for d in drives])[drive_of]
    braking = np.array([getattr(d, "deceleration_rad_s2", None) or d.acceleration_rad_s2
                        for d in drives])[drive_of]  # the mean deceleration, else ω̇
    jerk = np.array([d.jerk_time_s or 0.0 for d in drives])[drive_of]
    profiles = [d.profile for d in drives]
    listed = [np.asarray(a.coast_times_s, dtype=float) for a in analyses]
    zeta = np.array([a.damping_ratio for a in analyses])[analysis_of]
    longest = np.array([c.max() for c in listed])[analysis_of]
    shortest = np.array([c.min() for c in listed])[analysis_of]
    sizes = np.array([c.size for c in listed], dtype=np.intp)[analysis_of]
    duration = np.array([a.duration_s for a in analyses])[analysis_of]
    window = window_s(speed, accel, braking, longest, zeta, duration,
                      slowest_frequency_rad_s)
    searched = np.array([a.coast_time_search == "continuous" for a in analyses])[analysis_of]

    case_of_row = np.repeat(np.arange(n), sizes)
    if len(listed) == 1:
        coast_of_row = np.tile(listed[0], n)
    else:
        coast_of_row = np.concatenate([listed[k] for k in analysis_of.tolist()])
    q = np.empty((case_of_row.size, mass.shape[-1]))
    t_max = np.empty(case_of_row.size)
    continuous: dict[int, tuple[float, FloatArray, float]] = {}
    profile_of = np.array([profiles.index(p) for p in profiles], dtype=np.intp)[drive_of]
    keys = np.stack([profile_of.astype(float), zeta])
    for key in np.unique(keys, axis=1).T:
        member = np.flatnonzero((profile_of == int(key[0])) & (zeta == key[1]))
        profile, damping = profiles[int(key[0])], float(key[1])
        systems = modal_system(mass[member], stiffness[member], damping)
        position = np.full(n, -1, dtype=np.intp)
        position[member] = np.arange(member.size)
        rows = np.nonzero(position[case_of_row] >= 0)[0]
        c = case_of_row[rows]
        jm = jerk[member] if profile == "jerk_limited" else None
        tables = None  # once per group where the rows or the search use them
        if (solver.choose(rows.size) == "compiled"
                or np.any(searched[member] & (longest[member] > shortest[member]))):
            tables = cycle_tables(systems, load[member], profile, speed[member],
                                  accel[member], braking[member], jm)
        peak = _listed_peaks(systems, load[member], profile, speed[member], accel[member],
                             braking[member], jm, window[member], position[c],
                             coast_of_row[rows], dof, tables)
        q[rows], t_max[rows] = peak.q, peak.t_max

        wanted = member[searched[member] & (longest[member] > shortest[member])]
        if decided_above is not None and wanted.size:
            listed_top = np.full(n, -np.inf)
            np.maximum.at(listed_top, c, np.abs(peak.q[:, dof]))
            limit = decided_above[wanted]
            wanted = wanted[~(listed_top[wanted] > limit)]  # decided by a listed t_B
            probing = wanted[np.isfinite(decided_above[wanted])]
            if probing.size:
                at = position[probing]  # the probed cases in the group
                peaks = partial(_listed_peaks, systems, load[member], profile, speed[member],
                                accel[member], braking[member], jm, window[member])
                found = _probe(lambda k, coast, peaks=peaks, at=at, tables=tables:
                               peaks(at[k], coast, dof, tables),
                               systems.natural_frequencies_rad_s[at], shortest[probing],
                               longest[probing], dof)
                over = np.abs(found[1][:, dof]) > decided_above[probing]
                for k in np.flatnonzero(over).tolist():
                    continuous[int(probing[k])] = (float(found[0][k]), found[1][k].copy(),
                                                   float(found[2][k]))
                wanted = np.setdiff1d(wanted, probing[over])
            if not search_undecided:
                wanted = wanted[:0]
        if wanted.size:
            jw = jerk[wanted] if profile == "jerk_limited" else None
            search = worst_coast_time(
                systems.take(position[wanted]), load[wanted], profile, speed[wanted],
                accel[wanted], jw, shortest[wanted], longest[wanted], dof, window[wanted],
                deceleration_rad_s2=braking[wanted],
                cycles=tables if wanted.size == member.size else None)
            for k, i in enumerate(wanted.tolist()):
                continuous[i] = (float(search.coast_time_s[k]), search.peak.q[k].copy(),
                                 float(search.peak.t_max[k]))

    starts = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
    ordered = sorted(continuous)
    n_dof = mass.shape[-1]
    return CoastTimeSweeps(
        dof=dof, coast_times_s=coast_of_row, q_m=q, t_max_s=t_max, starts=starts,
        window_s=window, window_extended=window > duration,
        continuous_case=np.array(ordered, dtype=np.intp),
        continuous_coast_time_s=np.array([continuous[i][0] for i in ordered], dtype=float),
        continuous_q=np.array([continuous[i][1] for i in ordered],
                              dtype=float).reshape(-1, n_dof),
        continuous_t_max_s=np.array([continuous[i][2] for i in ordered], dtype=float))


def _listed_peaks(systems: ModalSystem, load: FloatArray, profile: str, speed: FloatArray,
                  acceleration: FloatArray, braking: FloatArray, jerk: FloatArray | None,
                  window: FloatArray, case: NDArray[np.intp], coast: FloatArray, dof: int,
                  tables: CycleTables | None = None) -> Peak:
    """The peak of q_dof at listed rows (case, t_B) of a group (arrays per case of the
    group): `peak_abs` of each row's cycle, or on the compiled path each row's table
    superposed from the two phases' responses and searched as the compiled t_B loop
    evaluates it (`coast_time_compiled.compiled_rows`; ``tables`` the group's
    `cycle_tables` where built already)."""
    if solver.choose(case.size) == "compiled":
        if tables is None:
            tables = cycle_tables(systems, load, profile, speed, acceleration, braking, jerk)
        if tables.usable:
            from loadcheck.dynamics.coast_time_compiled import compiled_rows

            _, _, value, t_max, q, q_dot = compiled_rows(tables, dof, window, case, coast,
                                                         compiled_constants(0.0))
            return Peak(t_max, q, q_dot, value, solver="compiled")
    excitation = slewing_acceleration(profile, speed[case], acceleration[case], coast,
                                      None if jerk is None else jerk[case],
                                      deceleration_rad_s2=braking[case])
    return peak_abs(systems.take(case), load[case], excitation, dof, window[case])


def _probe(peaks: Callable[[NDArray[np.intp], FloatArray], Peak],
           frequencies_rad_s: FloatArray, low: FloatArray, high: FloatArray, dof: int
           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per case the largest |q_dof| over `PROBES_PER_PERIOD` evenly spaced t_B per period
    of the fastest mode between ``low`` and ``high`` (at most `PROBES_MAX`): (its t_B, q
    at t_max, t_max). ``peaks`` evaluates rows (case, t_B) of the full cycle, braking
    included, as the listed t_B are (`_listed_peaks`: on the compiled path through the
    compiled rows); ``frequencies_rad_s`` (cases, modes). Each value is an exact peak: a
    lower bound of the continuous search's maximum."""
    omega = np.max(frequencies_rad_s, axis=1)
    period = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    span = high - low
    n_probe = np.clip(np.ceil(span / (period / PROBES_PER_PERIOD)), 1, PROBES_MAX
                      ).astype(int) + 1
    case = np.repeat(np.arange(low.size), n_probe)
    coast = low[case] + span[case] * np.concatenate([np.linspace(0.0, 1.0, k)
                                                     for k in n_probe])
    peak = peaks(case, coast)
    best = segment_argmax(np.abs(peak.q[:, dof]),
                          np.concatenate([[0], np.cumsum(n_probe)]).astype(np.intp))
    return coast[best], peak.q[best], peak.t_max[best]


def _distinct(objects: Sequence[object]) -> tuple[NDArray[np.intp], list]:
    """(index of each object among the distinct ones, the distinct ones by identity)."""
    seen: dict[int, int] = {}
    distinct: list = []
    index = []
    for o in objects:
        k = seen.get(id(o))
        if k is None:
            k = seen[id(o)] = len(distinct)
            distinct.append(o)
        index.append(k)
    return np.array(index, dtype=np.intp), distinct


def damped_period_s(frequency_rad_s: float, damping_ratio: float) -> float:
    """2π/(ω·√(1 − ζ²)), the period of a damped mode."""
    return 2 * math.pi / (frequency_rad_s * math.sqrt(1.0 - damping_ratio**2))
