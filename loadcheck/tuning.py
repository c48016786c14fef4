"""Drive tuning: the jerk time of the slewing ramp that keeps the dynamic factors within a
target (``loadcheck tune``).

Each drive keeps its speed ω and its mean acceleration ω̇ (t_a = ω/ω̇); its acceleration
phase is rounded with the ``jerk_limited`` profile: linear ramps over t_j at both ends
and the plateau raised to ω/(t_a − t_j), so that the mean stays ω̇. Every t_j that is a
multiple of `JERK_STEP_S` up to t_a/2 is evaluated (t_j = 0 is the ``rectangular``
profile) with one method, over every configuration the engine runs
(`loadcheck.engine.configurations_of`: a working range too) and every coast time between
the smallest and the largest listed t_B (``coast_time_search = 'continuous'``). A t_j is
**feasible** when every governing factor of the method, by magnitude, is at most the
target in every one of them.

The dynamic factor is not monotone in t_j: a longer ramp smooths each change of
acceleration (one-mass peak factor 1 + |sin(ω_n·t_j/2)|/(ω_n·t_j/2)) but raises the
plateau (factor t_a/(t_a − t_j), 2 at t_j = t_a/2). So the answer is a set of feasible
intervals (runs of consecutive feasible grid values); the recommendation is the middle
grid value of the widest one, the most tolerant to an error in the natural frequencies;
ties go to the shorter t_j.

If no t_j is feasible, the smallest largest-factor and its t_j are reported, and the
shortest acceleration time t_a ≥ the drive's own, on a `ACCELERATION_STEP_S` grid at the
drive's speed, for which some t_j is feasible. There the factors are measured against
the quasi-static response at the drive's *stated* ω̇ (the design basis of the static
calculation): a factor f at the slower mean acceleration ω̇' = ω/t_a counts as
f·ω̇'/ω̇, the load on the structure relative to the one the static calculation used.

The (drive, t_j) variants go to the method's ``evaluate`` in batches of cases (chunks of
`CHUNK_CASES`), each case exact (without the quantities the tuning does not use, the
slewing-ring torque). By default only the cases the answer needs are computed
(`_BoundedCurve`, a branch and bound over t_j): the curve is exact at the feasible t_j and
at the smallest largest factor, and elsewhere a lower bound (the largest factor of the
configurations computed there) that proves the t_j neither; ``exact_curve`` (``loadcheck
tune --exact-curve``) computes every case. The answers are the same.

The acceleration-time search (`_OrderedSearch`, all drives in one batch) rests on one
fact: an exact peak at one coast time t_B is a lower bound of the largest over t_B, which
the continuous search finds (its decision probes rest on the same), so a candidate (t_a,
t_j) over the target at one evaluation is infeasible. The factors so screened are those on
the inertia forces (roles structure_inertia and load_inertia, each the largest over t_B of
its own peak, as in every built-in method), every factor of a method that honours no t_B.
A candidate is screened first by one evaluation at the (configuration, t_B) that dropped
the same (else the nearest) t_j last, those t_B shifted by the change of t_a (the same
start of braking; from further than one grid step the unshifted ones too); a survivor
then at every configuration, each at the t_B over the target there last (at the drive's
own t_a: the curve's worst t_B); only the survivors of both are judged in full, at their
first configuration, then at the others in a few large batches (`JUDGE_STAGE`), dropped
once over the target at one. In the full evaluation the method is told the target
(`loadcheck.descriptors.Case.checked_factor_limit`, decision exits): it may stop a case
at the first listed or probed t_B over it instead of searching on (a decision, not a
value); a case within the target is computed exactly, so the answers are those of the
search that computes every case exactly (tested).

Searches (``acceleration_search``): ``'in order'`` (the default) judges every grid t_a in
order, so its answer is the exhaustive search's and its minimality proven. ``'bisection'``
gallops (1, 2, 4, … grid steps up from the drive's own t_a) to a bracket, then
bisects, judging at each t_a visited only as many t_j as it takes to find a feasible one;
the grid t_a just below its answer is always judged infeasible. Its answer rests on
feasibility being monotone in t_a (a longer t_a never makes a feasible drive
infeasible), not always right; with ``prove_minimality`` (the default) the shorter t_a it
skipped are then screened and judged, and the answer is the exhaustive search's; without,
the output says per drive that minimality rests on that assumption (``loadcheck tune
--acceleration-search monotone``). ``'exhaustive'`` judges every grid t_a in turn,
configuration by configuration: the reference of the tests. The factor reported at the t_a
needed is evaluated over every configuration in a batch of its own, so it does not depend
on the search's batches.
`tune` checks its own answer by running the method with the recommended settings
through `loadcheck.engine.run`, the path of ``loadcheck run``.
"""

from __future__ import annotations

import bisect
import copy
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import datetime
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from loadcheck import budget, engine
from loadcheck.constants import __version__
from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.descriptors import (
    Case,
    LoadedInput,
    MethodDescriptor,
    MethodResult,
    NotApplicable,
    coast_time_search_of,
    coast_times_searched,
)
from loadcheck.dynamics.solver import compile_notice, compiled_preferred, evaluations_by_path
from loadcheck.errors import InputError, Problem, UsageError
from loadcheck.input_blocks import MAX_TIME_S
from loadcheck.plugin_manager import PluginRegistry

JERK_STEP_S = 0.05
"""Grid of the jerk times t_j: every multiple of this up to t_a/2."""
ACCELERATION_STEP_S = 0.1
"""Grid of the acceleration times of the search when no t_j is feasible."""
ACCELERATION_SEARCH_LIMIT = 5.0
"""The search goes up to this multiple of the drive's own t_a (and at most MAX_TIME_S)."""
ACCELERATION_CHUNK = 10
"""Acceleration times screened at once (one batch of the method)."""
TARGET_MIN, TARGET_MAX = 1.0, 3.0
"""Targets accepted: a dynamic factor; above 3 no drive needs tuning, below 1 none can."""
DEFAULT_METHOD = "stoelzner2020"
CHUNK_CASES = 512
"""Cases handed to the method at once. Smaller than the engine's chunk: the continuous
coast-time search holds its whole t_B grid of a batch at once; on the bundled example
512 cases need about 0.4 GB and 12 s CPU for the jerk-time grid, 4,096 cases 1.7 GB
and 17 s."""
PROBLEMS_SHOWN = 10
"""Cases the method failed on that the printed summary and the PDF list (the JSON: all)."""
DECISION_MARGIN = 1e-12
"""A case judged only against the target is told a limit this much (relative) above it,
so that a value the method stops at counts as over the target after the rounding of the
basis ratio; a case between the two is computed exactly."""
COAST_TIME_CRANES_KEPT = 4096
"""Crane copies with other listed coast times (the screens') and basis ratios of drive
variants the evaluator keeps for reuse; the screens' t_B sets nearly all differ, so
beyond this many the store starts afresh (the memory stays bounded)."""
CHECK_TOLERANCE = 1e-9
"""The check passes when the rerun's factors are at most the target × (1 + this)."""

BASIS_NOTE = (
    "The acceleration time needed is searched on a {step:g} s grid at the drive's speed; "
    "there the factors are measured against the static calculation's rigid-body loads of "
    "the drive as stated (basis {basis}: {meaning}), so that a gentler ramp counts as the "
    "real reduction it is: a method's factor f at the slower ω̇' = ω/t_a (relative to that "
    "ramp's own largest acceleration a_max') counts as f·a_max'/a, a the basis acceleration "
    "of the stated drive."
)
BASIS_MEANING = {
    "stated_mean": "the stated mean ω̇",
    "profile_max": "the largest acceleration of the stated profile, a_max",
    "drive_torque_limit": "the drive torque limit's acceleration, the same for every t_a",
}
"""What each static acceleration basis is, for `BASIS_NOTE`."""

ACCELERATION_SEARCHES = ("in order", "exhaustive", "bisection")
"""`tune`'s acceleration-time searches; the first is the default."""

SEARCH_NOTE = {
    "in order": (
        "The acceleration time needed is searched over every grid t_a in order (minimality "
        "proven: every shorter grid t_a is judged infeasible). A t_j is dropped at the first "
        "evaluation over the target: one at the configuration and coast time t_B that "
        "dropped the same (else the nearest) t_j at a shorter t_a, then one at every "
        "configuration at the t_B over the target there last (exact peaks at one t_B, lower "
        "bounds of the largest over t_B that the continuous search finds, as its decision "
        "probes; it rests on that search finding the largest peak), then in full."),
    "bisection": (
        "The acceleration time needed is searched by galloping (1, 2, 4, … grid steps "
        "up from the drive's own t_a) to a bracket, then bisection; at each t_a visited "
        "t_j are judged exactly (screens as in the search in order, then in full) until "
        "one is feasible, and the grid t_a "
        "just below the answer is judged infeasible. Shorter t_a not visited are, with the "
        "proof (the default), screened and judged (feasibility is not always monotone in "
        "t_a); without it (--acceleration-search monotone) they are taken as infeasible on "
        "the assumption that feasibility is monotone in t_a."),
    "exhaustive": "The acceleration time needed is searched over every grid t_a in turn.",
}
"""How the acceleration-time search went, for the notes (per `tune`'s search)."""


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class CurvePoint:
    """The largest governing factor over the range at one jerk time."""

    jerk_time_s: float
    governing_factor: float | None
    """Largest magnitude of the method's governing factors over every configuration and
    coast time; None when the method failed on a case."""
    governing_configuration: str | None
    governing_factor_name: str | None
    feasible: bool
    exact: bool = True
    """Whether every configuration was computed at this t_j. False (the bounded curve,
    `_BoundedCurve`): `governing_factor` is a lower bound, the largest over the
    configurations computed there (each exact), which already proves the t_j infeasible
    and not the smallest largest factor; the exact value is at least this."""

    @property
    def factor_text(self) -> str:
        """The factor as printed: '5.823', '≥ 5.823' for a lower bound, '–' for none."""
        if self.governing_factor is None:
            return "–"
        return ("" if self.exact else "≥ ") + f"{self.governing_factor:.3f}"


@dataclass(frozen=True)
class AccelerationTimeNeeded:
    """The shortest acceleration time for which some t_j is feasible (factors against the
    quasi-static response at the drive's stated ω̇)."""

    acceleration_time_s: float
    acceleration_rad_s2: float
    jerk_time_s: float
    """The recommended t_j at that t_a (middle of the widest feasible interval)."""
    feasible_jerk_times_s: tuple[tuple[float, float], ...]
    governing_factor: float
    """Largest governing factor there, relative to the stated ω̇."""
    governing_configuration: str


@dataclass(frozen=True)
class AccelerationTimeSearch:
    """How the shortest acceleration time was searched, and what its minimality rests on."""

    strategy: str
    """'in order' (every grid t_a in order, screened in batches), 'exhaustive' (every
    grid t_a in turn) or 'galloping and bisection'."""
    judged: int
    """Grid acceleration times judged in full (every t_j, every configuration)."""
    shorter_judged: int
    """Of the grid t_a shorter than the answer: judged in full (all infeasible)."""
    shorter_screened_out: int
    """… not judged, but proven infeasible by the screen (structure factor at the listed
    coast times, a lower bound of the full search's, over the target at every t_j)."""
    shorter_assumed: int
    """… neither: infeasible by the assumption that feasibility is monotone in t_a."""
    visited: tuple[tuple[float, bool], ...] = ()
    """The t_a galloping and bisection judged, in turn, and whether each had a feasible
    t_j (empty for the searches in order)."""

    @property
    def minimality(self) -> str:
        """'proven' when every shorter grid t_a is judged or screened out, else 'assumed'."""
        return "proven" if self.shorter_assumed == 0 else "assumed"

    def short_text(self) -> str:
        """E.g. 'minimality assumed (of 86 shorter t_a: 10 judged, 0 screened out)'."""
        shorter = self.shorter_judged + self.shorter_screened_out + self.shorter_assumed
        if self.strategy in ("exhaustive", "in order"):
            return f"minimality proven (all {shorter} shorter t_a judged)"
        head = (f"minimality {self.minimality} (of {shorter} shorter t_a: "
                f"{self.shorter_judged} judged, {self.shorter_screened_out} screened out")
        if self.shorter_assumed == 0:
            return head + ")"
        return head + (f", {self.shorter_assumed} assumed infeasible: the ASSUMPTION that "
                       "feasibility is monotone in t_a)")

    def text(self) -> str:
        shorter = self.shorter_judged + self.shorter_screened_out + self.shorter_assumed
        if self.strategy in ("exhaustive", "in order"):
            return f"every grid t_a judged in turn ({self.judged}); minimality proven"
        head = (f"{self.strategy}: {self.judged} grid t_a judged in full; of the {shorter} "
                f"shorter ones {self.shorter_judged} judged, {self.shorter_screened_out} "
                "proven infeasible by the screen")
        if self.shorter_assumed == 0:
            return head + "; minimality proven"
        return head + (f", {self.shorter_assumed} assumed infeasible (feasibility monotone "
                       "in t_a): minimality rests on that assumption")


@dataclass(frozen=True)
class DriveTuning:
    """The tuning of one drive."""

    drive: Drive
    curve: tuple[CurvePoint, ...]
    feasible_jerk_times_s: tuple[tuple[float, float], ...]
    jerk_time_s: float | None
    """Recommended t_j: the middle grid value of the widest feasible interval, or None."""
    governing_factor: float | None
    """Largest factor at the recommended t_j, or the smallest largest-factor reached."""
    governing_configuration: str | None
    governing_jerk_time_s: float | None
    """The t_j at which `governing_factor` is reached."""
    needed: AccelerationTimeNeeded | None = None
    searched_up_to_s: float | None = None
    """Longest acceleration time searched when no t_j is feasible at the drive's own."""
    problems: tuple[str, ...] = ()
    acceleration_search: AccelerationTimeSearch | None = None
    """How the acceleration time needed was searched (None: not searched)."""

    @property
    def acceleration_time_s(self) -> float:
        return self.drive.acceleration_time_s

    @property
    def feasible(self) -> bool:
        return self.jerk_time_s is not None


@dataclass(frozen=True)
class DriveCheck:
    """The rerun of one drive with its recommended settings through `engine.run`."""

    drive: str
    acceleration_time_s: float
    jerk_time_s: float
    governing_factor: float | None
    """Largest governing factor of the rerun (relative to the stated ω̇ for a drive whose
    recommendation needs a longer t_a)."""
    governing_configuration: str | None
    passed: bool
    problems: tuple[str, ...] = ()


@dataclass(frozen=True)
class TuningCheck:
    passed: bool
    drives: tuple[DriveCheck, ...]


@dataclass(frozen=True)
class Tuning:
    """The answer of ``loadcheck tune``."""

    method: str
    method_title: str
    method_source: str
    """Where the method came from: '--method', 'design.proof_method' or 'default'."""
    target: float
    target_source: str
    crane: CraneDefinition
    file_name: str
    sha256: str
    created: datetime
    configuration_names: tuple[str, ...]
    coast_time_range_s: tuple[float, float]
    drives: tuple[DriveTuning, ...]
    coast_time_search: str = "continuous"
    """How the method searched t_B: 'continuous', 'discrete' (the listed ones) or 'none'
    (the method honours no coast time; `loadcheck.descriptors.coast_time_search_of`)."""
    coast_times_searched: str = ""
    """The same in words, for the text and the PDF."""
    check: TuningCheck | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)
    curve: str = "exact"
    """How the tuning curves were computed: 'exact' (every configuration at every t_j) or
    'bounded' (the default of `tune`: exact where a t_j is feasible or the smallest largest
    factor, else a lower bound that proves it is neither; `CurvePoint.exact`)."""

    @property
    def all_feasible(self) -> bool:
        return all(d.feasible for d in self.drives)

    @property
    def static_basis(self) -> str:
        """The verdict's static acceleration basis the factors are measured against."""
        return self.crane.design.static_acceleration_basis or "stated_mean"

    @property
    def problems(self) -> list[str]:
        return [p for d in self.drives for p in d.problems]

    def to_json(self) -> dict[str, Any]:
        """The JSON form: method, target, and per drive the recommendation."""
        return {
            "method": self.method,
            "static_acceleration_basis": self.static_basis,
            "target": self.target,
            "target_source": self.target_source,
            "method_source": self.method_source,
            "loadcheck_version": __version__,
            "input": {"file_name": self.file_name, "sha256": self.sha256},
            "created": self.created.isoformat(),
            "jerk_time_step_s": JERK_STEP_S,
            "coast_time_search": self.coast_time_search,
            "coast_times_s": list(self.coast_time_range_s),
            "configurations": len(self.configuration_names),
            "tuning_curves": self.curve,
            "drives": [_drive_json(d) for d in self.drives],
            "check": None if self.check is None else {
                "passed": self.check.passed,
                "drives": [_check_json(c) for c in self.check.drives],
            },
            "notes": list(self.notes),
        }

    def to_json_bytes(self) -> bytes:
        return (json.dumps(self.to_json(), indent=2, ensure_ascii=False) + "\n").encode()


def drive_settings(jerk_time_s: float) -> dict[str, Any]:
    """The drive fields to enter for a jerk time (t_j = 0: the rectangular profile)."""
    if jerk_time_s == 0:
        return {"profile": "rectangular"}
    return {"profile": "jerk_limited", "jerk_time_s": jerk_time_s}


def settings_text(jerk_time_s: float) -> str:
    """The settings as the engineer types them, e.g. ``profile = "jerk_limited", …``."""
    settings = drive_settings(jerk_time_s)
    return ", ".join(f"{k} = {json.dumps(v)}" for k, v in settings.items())


def _drive_json(d: DriveTuning) -> dict[str, Any]:
    needed = d.needed
    return {
        "name": d.drive.name,
        "speed_rad_s": d.drive.speed_rad_s,
        "acceleration_rad_s2": d.drive.acceleration_rad_s2,
        "acceleration_time_s": d.acceleration_time_s,
        "jerk_time_s": d.jerk_time_s,
        "feasible_jerk_times_s": [list(i) for i in d.feasible_jerk_times_s],
        "governing_factor": d.governing_factor,
        "governing_configuration": d.governing_configuration,
        "governing_jerk_time_s": d.governing_jerk_time_s,
        "acceleration_time_s_needed": None if needed is None else needed.acceleration_time_s,
        "settings": None if d.jerk_time_s is None else drive_settings(d.jerk_time_s),
        "at_acceleration_time_needed": None if needed is None else {
            "acceleration_time_s": needed.acceleration_time_s,
            "acceleration_rad_s2": needed.acceleration_rad_s2,
            "jerk_time_s": needed.jerk_time_s,
            "feasible_jerk_times_s": [list(i) for i in needed.feasible_jerk_times_s],
            "governing_factor": needed.governing_factor,
            "governing_configuration": needed.governing_configuration,
            "settings": {"acceleration_rad_s2": needed.acceleration_rad_s2,
                         **drive_settings(needed.jerk_time_s)},
            "basis": "loads against the static calculation's rigid-body loads on the static "
                     "basis (design.static_acceleration_basis) of the stated "
                     f"acceleration_rad_s2 = {d.drive.acceleration_rad_s2!r}",
        },
        "acceleration_time_searched_up_to_s": d.searched_up_to_s,
        "acceleration_time_search": None if d.acceleration_search is None else {
            "strategy": d.acceleration_search.strategy,
            "minimality": d.acceleration_search.minimality,
            "judged": d.acceleration_search.judged,
            "shorter_judged": d.acceleration_search.shorter_judged,
            "shorter_screened_out": d.acceleration_search.shorter_screened_out,
            "shorter_assumed_infeasible": d.acceleration_search.shorter_assumed,
            "assumption": None if d.acceleration_search.shorter_assumed == 0 else
            "feasibility monotone in t_a (a longer t_a never makes a feasible drive "
            "infeasible): the shorter t_a not judged are taken as infeasible",
            "visited": [list(v) for v in d.acceleration_search.visited],
            "text": d.acceleration_search.text(),
        },
        "tuning_curve": {
            "jerk_time_s": [p.jerk_time_s for p in d.curve],
            "governing_factor": [p.governing_factor for p in d.curve],
            "governing_factor_name": [p.governing_factor_name for p in d.curve],
            "governing_configuration": [p.governing_configuration for p in d.curve],
            "feasible": [p.feasible for p in d.curve],
            "governing_factor_is": ["exact" if p.exact else "lower bound" for p in d.curve],
        },
        "problems": list(d.problems),
    }


def _check_json(c: DriveCheck) -> dict[str, Any]:
    return {
        "name": c.drive,
        "acceleration_time_s": c.acceleration_time_s,
        "jerk_time_s": c.jerk_time_s,
        "governing_factor": c.governing_factor,
        "governing_configuration": c.governing_configuration,
        "passed": c.passed,
        "problems": list(c.problems),
    }


# --------------------------------------------------------------------------- grids


def jerk_time_grid(drive: Drive) -> list[float]:
    """Every multiple of `JERK_STEP_S` from 0 up to t_a/2 that the profile accepts.

    t_a/2 itself (the triangular profile) is in when the drive's t_a = ω/ω̇, computed
    in floating point, holds two ramps of it.
    """
    t_a = drive.speed_rad_s / drive.acceleration_rad_s2
    if getattr(drive, "deceleration_rad_s2", None):  # the ramps must fit in braking too
        t_a = min(t_a, drive.speed_rad_s / drive.deceleration_rad_s2)
    grid = []
    k = 0
    while True:
        t_j = round(k * JERK_STEP_S, 10)
        if 2 * t_j > t_a or t_a - t_j < t_j:
            return grid
        grid.append(t_j)
        k += 1


def drive_variant(drive: Drive, jerk_time_s: float,
                  acceleration_rad_s2: float | None = None) -> Drive:
    """The drive with the ramp of `jerk_time_s` (0: rectangular), same ω, same or given ω̇."""
    update: dict[str, Any] = dict(drive_settings(jerk_time_s))
    update.setdefault("jerk_time_s", None)
    if acceleration_rad_s2 is not None:
        update["acceleration_rad_s2"] = acceleration_rad_s2
    return drive.model_copy(update=update)


def feasible_intervals(grid: Sequence[float], feasible: Sequence[bool]
                       ) -> list[tuple[int, int]]:
    """Runs of consecutive feasible grid points, as (first index, last index)."""
    runs: list[tuple[int, int]] = []
    start: int | None = None
    for i, ok in enumerate(feasible):
        if ok and start is None:
            start = i
        if not ok and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(feasible) - 1))
    return runs


def recommended_index(runs: Sequence[tuple[int, int]]) -> int | None:
    """The middle grid point of the widest run; ties (equal runs, or the two middles of
    an even run) go to the shorter jerk time."""
    if not runs:
        return None
    first, last = max(runs, key=lambda r: (r[1] - r[0], -r[0]))
    return first + (last - first) // 2


# --------------------------------------------------------------------------- evaluation


@dataclass(frozen=True)
class _Evaluated:
    """Governing factors (magnitudes) of a list of (configuration, drive) cases."""

    values: NDArray[np.float64]
    """(cases, governing factors); NaN where the case failed."""
    failures: dict[int, str]
    coast_times_s: list[tuple[float, ...]] = field(default_factory=list)
    """Per case the worst t_B the method reports (its quantities ``coast_time…_s`` within
    the searched range, e.g. of each factor): where a neighbouring case is tried first."""


class _Evaluator:
    """One method on one crane: batches of (configuration, drive) through ``evaluate``."""

    def __init__(self, method: MethodDescriptor, crane: CraneDefinition):
        self.method = method
        self.crane = crane
        self.options = MappingProxyType(copy.deepcopy(dict(crane.method_options.get(method.id,
                                                                                     {}))))
        self.cases_evaluated = 0
        self._at_coast_time: dict[tuple[float, ...] | None, CraneDefinition] = {}
        self._bases: dict[tuple[str, int], tuple[Configuration | None, float]] = {}
        """Per stated drive (and configuration where the basis depends on it) the basis
        acceleration of `basis_ratio`: a handful of entries."""
        self._per_configuration = (crane.design.static_acceleration_basis
                                   == "drive_torque_limit")
        listed = crane.analysis.coast_times_s
        self.coast_time_range_s = (float(min(listed)), float(max(listed)))

    def at_coast_time(self, coast_times_s: tuple[float, ...] | None) -> CraneDefinition:
        """The crane with these listed coast times t_B (None: its own), searched at them
        alone (``coast_time_search = 'discrete'``): a case's factors there are the exact
        peaks at those t_B, each a lower bound of a factor that is the largest over t_B."""
        crane = self._at_coast_time.get(coast_times_s)
        if crane is None:
            if len(self._at_coast_time) >= COAST_TIME_CRANES_KEPT:  # nearly all differ:
                self._at_coast_time.clear()  # keep the memory bounded
            update: dict[str, Any] = {"coast_time_search": "discrete"}
            if coast_times_s:
                update["coast_times_s"] = list(coast_times_s)
            crane = self.crane.model_copy(update={
                "analysis": self.crane.analysis.model_copy(update=update)})
            self._at_coast_time[coast_times_s] = crane
        return crane

    def __call__(self, pairs: Sequence[tuple[Configuration, Drive]],
                 progress: Callable[[int], None] | None = None,
                 decide_above: float | None = None,
                 coast_times_s: Sequence[tuple[float, ...] | None] | None = None
                 ) -> _Evaluated:
        """The governing factors of the cases (against the static basis). With
        ``decide_above`` (a factor against the static basis, or inf) only whether they stay
        within it matters: each case gets the `Case.checked_factor_limit` that says so to
        the method (`DECISION_MARGIN` above it), and a case over it may come back with
        any value above ``decide_above``; the values within it are exact. None: exact
        results with every quantity. ``coast_times_s``: per case the t_B to evaluate it
        at (`at_coast_time`; None: the listed ones) instead of the crane's search."""
        names = self.method.checked
        values = np.full((len(pairs), len(names)), np.nan)
        coast: dict[str, NDArray[np.float64]] = {}
        failures: dict[int, str] = {}
        for start in range(0, len(pairs), CHUNK_CASES):
            budget.check_memory()  # the memory limit of --max-memory, chunk by chunk
            part = pairs[start:start + CHUNK_CASES]
            ratios = np.array([self._ratio(c, d) for c, d in part])
            limits = [None] * len(ratios) if decide_above is None else (
                [math.inf] * len(ratios) if math.isinf(decide_above)
                else (decide_above * (1 + DECISION_MARGIN) / ratios).tolist())
            cranes = [self.crane] * len(part) if coast_times_s is None else [
                self.at_coast_time(t) for t in coast_times_s[start:start + CHUNK_CASES]]
            chunk = [Case(crane=crane, configuration=c, drive=d, options=self.options,
                          checked_factor_limit=limit)
                     for (c, d), limit, crane in zip(part, limits, cranes, strict=True)]
            answers = engine.evaluate_cases(self.method, chunk)
            values[start:start + len(chunk)] = (answers.governing_values(names)
                                                * ratios[:, None])
            for b in answers.batches:
                for name, column in b.quantities.items():
                    if name.startswith("coast_time") and name.endswith("_s"):
                        coast.setdefault(name, np.full(len(pairs), np.nan))[
                            start + b.position] = column
            for k, outcome in enumerate(answers.each):
                if isinstance(outcome, NotApplicable):
                    failures[start + k] = f"{self.method.id} does not apply: {outcome.reason}"
                elif isinstance(outcome, str):
                    failures[start + k] = outcome
            for k, outcome in enumerate(answers.each):
                if isinstance(outcome, MethodResult):
                    for name, v in outcome.quantities.items():
                        if name.startswith("coast_time") and name.endswith("_s"):
                            coast.setdefault(name, np.full(len(pairs), np.nan))[
                                start + k] = v
            self.cases_evaluated += len(chunk)
            if progress is not None:
                progress(len(chunk))
        low, high = self.coast_time_range_s
        columns = np.array(list(coast.values())).reshape(len(coast), len(pairs))
        inside = np.isfinite(columns) & (columns >= low) & (columns <= high)
        rows = np.where(inside, columns, np.nan).T.tolist()
        times = [tuple(sorted({t for t in row if t == t})) for row in rows]  # NaN ≠ NaN
        return _Evaluated(values, failures, times)

    def _ratio(self, configuration: Configuration, drive: Drive) -> float:
        """`basis_ratio`, its basis acceleration kept per stated drive (and configuration,
        where the basis depends on it)."""
        mine = configuration if self._per_configuration else None
        key = (drive.name, id(mine))
        found = self._bases.get(key)
        if found is None or found[0] is not mine:
            found = (mine, self.basis_acceleration(configuration, drive))
            self._bases[key] = found
        return drive.largest_acceleration_rad_s2 / found[1]

    def basis_ratio(self, configuration: Configuration, drive: Drive) -> float:
        """a_max of the variant over the acceleration of the static calculation's
        rigid-body loads for the stated drive (`basis_acceleration`): turns a method
        factor (relative to a_max) into the load relative to what the static calculation
        used."""
        return drive.largest_acceleration_rad_s2 / self.basis_acceleration(configuration,
                                                                           drive)

    def basis_acceleration(self, configuration: Configuration, drive: Drive) -> float:
        """The acceleration of the static calculation's rigid-body loads for the stated
        drive of the variant's name (`design.static_acceleration_basis`, the verdict's
        basis; 'stated_mean' without one)."""
        design = self.crane.design
        stated = next((d for d in self.crane.drives if d.name == drive.name), drive)
        basis = design.static_acceleration_basis or "stated_mean"
        if basis == "profile_max":
            return stated.largest_acceleration_rad_s2
        if basis == "drive_torque_limit" and design.drive_torque_limit_nm is not None:
            r = configuration.radius_m
            return design.drive_torque_limit_nm / (
                self.crane.structure_inertia_at(r) + configuration.load_kg * r**2)
        return stated.acceleration_rad_s2


def _failure_text(configuration: Configuration, drive: Drive, jerk_time_s: float,
                  reason: str) -> str:
    return (f"{configuration.name}, {drive.name}, t_a = {drive.acceleration_time_s:.4g} s, "
            f"t_j = {jerk_time_s:g} s: {reason}")


# --------------------------------------------------------------------------- the curve

CURVE_STAGE = 8
"""Configurations at which the bounded curve next computes the t_j of a drive with the
smallest lower bound (those likeliest to be the largest there first), before the rest of
them in one batch."""


@dataclass(frozen=True)
class _Curve:
    """The tuning grid's cases as computed, (configurations, drive variants) by position."""

    values: NDArray[np.float64]
    """(configurations, variants, governing factors) on the static basis; NaN where a case
    failed or was not computed."""
    computed: NDArray[np.bool_]
    failures: dict[int, str]
    """By case row (configuration × variants + variant)."""
    coast_times_s: list[tuple[float, ...]]
    """By case row, the worst t_B the method reported (empty where not computed)."""


def _exact_curve(evaluate: _Evaluator, configurations: Sequence[Configuration],
                 variants: Sequence[Drive], progress: Callable[[int], None]) -> _Curve:
    """Every (configuration, variant) case computed exactly, in one batch."""
    done = 0

    def step(n: int) -> None:
        nonlocal done
        done += n
        progress(done)

    got = evaluate([(c, v) for c in configurations for v in variants], step,
                   decide_above=math.inf)
    shape = (len(configurations), len(variants))
    return _Curve(got.values.reshape(*shape, -1), np.ones(shape, dtype=bool), got.failures,
                  got.coast_times_s)


class _BoundedCurve:
    """The tuning curves with exact values only where the answer needs them (branch and
    bound over the t_j of each drive, all drives in one batch per round).

    A t_j's largest factor M(t_j) (over the configurations) is at least the exact factor of
    any one configuration there. The answer needs M exactly only at the t_j that are
    feasible (M ≤ target) or the smallest largest factor (an infeasible drive: the first
    t_j of the smallest M, as `np.nanargmin`). Every other t_j needs only a proof that it
    is neither: a configuration whose exact factor is above the target and above the best
    M found (or equal to it at a later t_j). Rounds, per drive: the middle t_j at every
    configuration (the first best M); then every t_j not yet so proven is computed at one
    more configuration (the one largest at the nearest t_j where it was computed), except
    the one with the smallest lower bound, which is computed at `CURVE_STAGE` more, then at
    all of them (its exact M). With a best M within the target every t_j within it is
    computed in full (at 1, 2, 4, … more configurations per round). Every case computed is
    computed exactly (``decide_above`` inf), in batches whose composition does not change
    a case's values on the compiled path (`tune`'s), so the exact points and the answer are
    those of `_exact_curve` bit for bit (tested). On the numpy reference path
    (``LOADCHECK_SOLVER=numpy``) a case's values move with its batch by a few ulps (up to
    4e-16 relative measured, as the exact curve's own do with `CHUNK_CASES`), and so may
    the bounded curve's against the exact one. A drive where the method fails on a case is
    computed in full (its failures all listed, as the exact curve's)."""

    def __init__(self, evaluate: _Evaluator, configurations: Sequence[Configuration],
                 variants: Sequence[Drive], sizes: Sequence[int], target: float,
                 progress: Callable[[int], None]):
        self.evaluate = evaluate
        self.configurations = configurations
        self.variants = variants
        self.target = target
        self.progress = progress
        self.blocks = []
        offset = 0
        for size in sizes:
            self.blocks.append((offset, size))
            offset += size
        shape = (len(configurations), len(variants))
        self.values = np.full((*shape, len(evaluate.method.checked)), np.nan)
        self.largest = np.full(shape, -np.inf)
        """Per case the largest governing factor (−inf where not computed)."""
        self.computed = np.zeros(shape, dtype=bool)
        self.failed = np.zeros(shape, dtype=bool)
        self.staged = np.zeros(len(variants), dtype=bool)
        """Whether the t_j had its `CURVE_STAGE` configurations as the smallest bound."""
        self.failures: dict[int, str] = {}
        self.coast: list[tuple[float, ...]] = [()] * (shape[0] * shape[1])

    def run(self) -> _Curve:
        finished = [False] * len(self.blocks)
        while True:
            cells: list[tuple[int, int]] = []
            for d, (offset, size) in enumerate(self.blocks):
                wanted = [] if finished[d] else self._next(offset, size)
                finished[d] = not wanted
                cells += wanted
            if not cells:
                break
            self._compute(cells, finished)
        self.progress(self.computed.size)  # every case settled: computed or not needed
        return _Curve(self.values, self.computed, self.failures, self.coast)

    def _compute(self, cells: list[tuple[int, int]], finished: list[bool]) -> None:
        n_var = len(self.variants)
        got = self.evaluate([(self.configurations[c], self.variants[v]) for c, v in cells],
                            decide_above=math.inf)
        conf = np.array([c for c, _ in cells], dtype=np.intp)
        var = np.array([v for _, v in cells], dtype=np.intp)
        self.values[conf, var] = got.values
        self.largest[conf, var] = np.where(np.isnan(got.values), -np.inf,
                                           got.values).max(axis=1)
        self.computed[conf, var] = True
        for j, reason in got.failures.items():
            self.failed[conf[j], var[j]] = True
            self.failures[int(conf[j]) * n_var + int(var[j])] = reason
        for j, times in enumerate(got.coast_times_s):
            self.coast[int(conf[j]) * n_var + int(var[j])] = times
        settled = int(self.computed.sum()) + sum(
            int((~self.computed[:, offset:offset + size]).sum())
            for (offset, size), done in zip(self.blocks, finished, strict=True) if done)
        self.progress(settled)

    def _next(self, offset: int, size: int) -> list[tuple[int, int]]:
        """The cases of one drive to compute next (none: its answer is proven)."""
        computed = self.computed[:, offset:offset + size]
        if self.failed[:, offset:offset + size].any():  # every case, as the exact curve
            c, k = np.nonzero(~computed)
            return list(zip(c.tolist(), (k + offset).tolist(), strict=True))
        complete = computed.all(axis=0)
        if not complete.any():  # the middle t_j at every configuration: the first best M
            k = size // 2
            return [(c, offset + k) for c in np.flatnonzero(~computed[:, k]).tolist()]
        largest = self.largest[:, offset:offset + size]
        known = largest.max(axis=0)  # a lower bound of M; M itself where complete
        exact = np.where(complete, known, np.inf)
        k_best = int(np.argmin(exact))  # ties: the shorter t_j, as np.nanargmin
        best = exact[k_best]
        index = np.arange(size)
        proven = (known > self.target) & ((known > best) | ((known == best)
                                                            & (index > k_best)))
        open_ = np.flatnonzero(~complete & ~proven)
        if open_.size == 0:
            return []
        estimate = _nearest_computed(largest, computed)
        started = open_[np.isfinite(known[open_])]
        smallest = int(started[np.argmin(known[started])]) if started.size else None
        cells = []
        for k in open_.tolist():
            left = np.flatnonzero(~computed[:, k])
            order = left[np.lexsort((left, -estimate[left, k]))]
            if k == smallest:
                count = len(order) if self.staged[offset + k] else CURVE_STAGE
                self.staged[offset + k] = True
            elif best <= self.target:  # within the target: every t_j settled in full
                count = max(1, int(computed[:, k].sum()))
            else:
                count = 1
            cells += [(int(c), offset + k) for c in order[:count]]
        return cells


def _nearest_computed(largest: NDArray[np.float64], computed: NDArray[np.bool_]
                      ) -> NDArray[np.float64]:
    """Per (configuration, t_j) the configuration's factor at the nearest t_j where it was
    computed (ties: the shorter), −inf where nowhere: which configuration to try first."""
    n = computed.shape[1]
    index = np.arange(n)
    left = np.maximum.accumulate(np.where(computed, index, -1), axis=1)
    right = np.minimum.accumulate(np.where(computed, index, n)[:, ::-1], axis=1)[:, ::-1]
    use_left = (left >= 0) & ((right >= n) | (index - left <= right - index))
    nearest = np.clip(np.where(use_left, left, right), 0, n - 1)
    found = np.take_along_axis(largest, nearest, axis=1)
    return np.where((left >= 0) | (right < n), found, -np.inf)


# --------------------------------------------------------------------------- tune


Progress = Callable[[int, int], None]


def tune(
    loaded: LoadedInput,
    registry: PluginRegistry,
    method_id: str | None = None,
    target: float | None = None,
    *,
    created: datetime | None = None,
    check: bool = True,
    search_acceleration_time: bool = True,
    acceleration_search: str = "in order",
    prove_minimality: bool = True,
    decision_exits: bool = True,
    exact_curve: bool = False,
    progress: Progress | None = None,
) -> Tuning:
    """Tune every drive of the input (module docstring); check the answer with `run`.

    ``search_acceleration_time=False`` skips the search for the acceleration time a
    drive without a feasible t_j needs (the jerk-time grid alone).
    ``acceleration_search``: 'in order' (the default: every grid t_a in order, the
    candidates screened by one evaluation at a neighbour's killer, then at every
    configuration, the survivors judged in full; `_OrderedSearch.run`), 'exhaustive' (every
    grid t_a in turn, candidates judged configuration by configuration: the reference) or
    'bisection' (galloping and bisection over t_a, `_OrderedSearch.run_bisection`); with it
    ``prove_minimality`` checks the shorter t_a that bisection skipped, so that the answer
    is the exhaustive one, and ``prove_minimality=False`` rests minimality on the
    monotonicity assumption (not always right: feasibility is not always monotone in t_a,
    see `AccelerationTimeSearch`; the output says so). ``decision_exits`` (the default;
    the searches in order and by bisection always use them) tells the method the target
    in the exhaustive search (`Case.checked_factor_limit`): a case over it may stop at the
    first listed or probed t_B over it, a case within it is exact, so the answers are those
    without (tested). Identical answers on the example and random cranes
    (tests; figures in tests/benchmarks/bench_tuning.py). ``exact_curve`` computes every
    point of the tuning curves exactly (`_exact_curve`); by default (`_BoundedCurve`) only
    the points the answer needs are (feasible t_j, the smallest largest factor), the
    others are lower bounds that prove them neither (`CurvePoint.exact`): the same answer.
    """
    if acceleration_search not in ACCELERATION_SEARCHES:
        raise UsageError(f"acceleration_search {acceleration_search!r}: give one of "
                         + ", ".join(repr(a) for a in ACCELERATION_SEARCHES))
    notice = getattr(progress, "notice", None)  # a first compile, on the progress line
    with compiled_preferred(), compile_notice(notice):  # long: the compiled search pays
        return _tune(loaded, registry, method_id, target, created=created, check=check,
                     search_acceleration_time=search_acceleration_time,
                     acceleration_search=acceleration_search,
                     prove_minimality=prove_minimality, decision_exits=decision_exits,
                     exact_curve=exact_curve, progress=progress)


def _tune(
    loaded: LoadedInput,
    registry: PluginRegistry,
    method_id: str | None,
    target: float | None,
    *,
    created: datetime | None,
    check: bool,
    search_acceleration_time: bool,
    acceleration_search: str,
    prove_minimality: bool,
    decision_exits: bool,
    exact_curve: bool,
    progress: Progress | None,
) -> Tuning:
    crane = loaded.crane
    searched_before = evaluations_by_path()
    method_id, method_source = _choose_method(loaded, registry, method_id)
    method = registry.methods[method_id].descriptor
    engine.check_method_options(loaded, registry)
    target, target_source = _choose_target(loaded, target)
    full = _with_search(crane, "continuous")
    configurations = engine.configurations_of(full)
    evaluate = _Evaluator(method, full)

    grids = [jerk_time_grid(d) for d in crane.drives]
    variants = [(i, t_j, drive_variant(d, t_j))
                for i, (d, grid) in enumerate(zip(crane.drives, grids, strict=True))
                for t_j in grid]
    total = len(configurations) * len(variants)

    def settled(done: int) -> None:
        if progress is not None:
            progress(done, total)

    drive_variants = [v for _, _, v in variants]
    curve = _exact_curve(evaluate, configurations, drive_variants, settled) if exact_curve \
        else _BoundedCurve(evaluate, configurations, drive_variants,
                           [len(g) for g in grids], target, settled).run()
    n_conf, n_var = len(configurations), len(variants)
    failed = np.zeros((n_conf, n_var), dtype=bool)
    failure_texts: dict[int, list[str]] = {}
    for row, reason in sorted(curve.failures.items()):  # in the exact curve's order
        c, v = divmod(row, n_var)
        failed[c, v] = True
        i, t_j, variant = variants[v]
        failure_texts.setdefault(i, []).append(
            _failure_text(configurations[c], variant, t_j, reason))

    tunings = []
    killers: list[dict[float, _Killer]] = []
    worst: list[list[dict[float, _Killer]]] = []
    offset = 0
    for i, (drive, grid) in enumerate(zip(crane.drives, grids, strict=True)):
        block = curve.values[:, offset:offset + len(grid)]
        block_failed = failed[:, offset:offset + len(grid)]
        coast = [curve.coast_times_s[c * n_var + offset + k]
                 for c in range(n_conf) for k in range(len(grid))]
        killers.append(_curve_killers(method, block, coast, grid, drive.acceleration_time_s))
        worst.append(_curve_worst(block, coast, grid, drive.acceleration_time_s))
        tunings.append(_drive_tuning(drive, grid, block, block_failed,
                                     curve.computed[:, offset:offset + len(grid)],
                                     configurations, method, target,
                                     tuple(failure_texts.get(i, ()))))
        offset += len(grid)
    wanted = [i for i, t in enumerate(tunings) if search_acceleration_time
              and not t.feasible and t.governing_factor is not None]
    if acceleration_search in ("in order", "bisection") and wanted:
        search = _OrderedSearch([tunings[i] for i in wanted], configurations, evaluate,
                                method, target, [killers[i] for i in wanted],
                                [worst[i] for i in wanted])
        found = search.run() if acceleration_search == "in order" \
            else search.run_bisection(prove_minimality)
        for i, t in zip(wanted, found, strict=True):
            tunings[i] = t
    elif wanted:
        screen = _Evaluator(method, _with_search(crane, "discrete"))
        for i in wanted:
            tunings[i] = _search_acceleration_time(tunings[i], configurations, evaluate,
                                                   screen, method, target, decision_exits)
    searched = coast_times_searched(method, crane.analysis.coast_times_s, "continuous")
    notes = [
        f"Jerk times t_j: every multiple of {JERK_STEP_S:g} s up to t_a/2 (t_j = 0: the "
        "rectangular profile); feasible where every governing factor "
        f"({', '.join(method.checked)}) is at most the target {target:g} over every "
        f"configuration ({n_conf}) and {searched}.",
        "Recommended: the middle grid value of the widest feasible interval (the most "
        "tolerant to an error in the natural frequencies); ties: the shorter t_j.",
    ]
    if any(not t.feasible for t in tunings):
        basis = crane.design.static_acceleration_basis or "stated_mean"
        notes.append(BASIS_NOTE.format(step=ACCELERATION_STEP_S, basis=basis,
                                       meaning=BASIS_MEANING[basis]))
    searched_t_a = [t for t in tunings if t.acceleration_search is not None]
    if searched_t_a:
        notes.append(SEARCH_NOTE[acceleration_search] + " " + "; ".join(
            f"{t.drive.name}: {t.acceleration_search.short_text()}"  # type: ignore[union-attr]
            for t in searched_t_a) + ".")
    notes.append(_curve_note(tunings, exact_curve))
    notes.append(_solver_note(searched_before))
    search = coast_time_search_of(method, "continuous")
    if crane.analysis.coast_time_search != "continuous" and search == "continuous":
        notes.append("The input's analysis.coast_time_search is 'discrete'; tuning searches "
                     "the coast times continuously, and so does its check.")
    elif search == "discrete" and len(set(crane.analysis.coast_times_s)) > 1:
        notes.append(f"{method.id} does not honour analysis.coast_time_search: only the "
                     "listed coast times were searched.")
    elif search == "none":
        notes.append(f"{method.id} honours no coast time: its factors do not depend on "
                     "t_B, so none was searched.")
    result = Tuning(
        method=method.id, method_title=method.title, method_source=method_source,
        target=target, target_source=target_source, crane=crane,
        file_name=loaded.file_name, sha256=loaded.sha256,
        created=created or engine.run_time(),
        configuration_names=tuple(c.name for c in configurations),
        coast_time_range_s=(float(min(crane.analysis.coast_times_s)),
                            float(max(crane.analysis.coast_times_s))),
        drives=tuple(tunings), notes=tuple(notes), coast_time_search=search,
        coast_times_searched=searched, curve="exact" if exact_curve else "bounded")
    if check:
        result = _replace(result, check=check_tuning(result, loaded, registry))
    return result


def _curve_note(tunings: Sequence[DriveTuning], exact_curve: bool) -> str:
    """Which tuning curve was computed: every point exactly, or lower bounds where the
    answer needs no exact value."""
    if exact_curve:
        return ("Tuning curves: exact at every t_j (every configuration computed; "
                "--exact-curve).")
    counts = "; ".join(f"{t.drive.name}: {sum(p.exact for p in t.curve)} of {len(t.curve)}"
                       for t in tunings)
    return ("Tuning curves: exact (every configuration computed) at the feasible t_j and "
            "at the smallest largest factor; at the other t_j (marked ≥) a lower bound, "
            "the largest exact factor of the configurations computed there, which already "
            "proves that t_j infeasible and, for a drive with no feasible t_j, no smaller "
            "than the smallest (branch and bound: the same answer as the exact curve; "
            "--exact-curve computes every point). "
            f"Exact points: {counts}. Method failures are looked for only in the cases "
            "computed; a drive with one is computed in full.")


def _solver_note(before: dict[str, int]) -> str:
    """Which peak search computed the tuning (numba-compiled or the numpy reference)."""
    done = {path: n - before.get(path, 0) for path, n in evaluations_by_path().items()}
    parts = [f"{PATH_NAMES[path]} ({n:,} evaluations)" for path, n in sorted(done.items())
             if n > 0]
    return "Peak search: " + (", ".join(parts) if parts else "none needed") + "."


PATH_NAMES = {"compiled": "compiled (numba)", "numpy": "numpy reference path"}


def _replace(tuning: Tuning, **changes: Any) -> Tuning:
    from dataclasses import replace

    return replace(tuning, **changes)


def _with_search(crane: CraneDefinition, search: str) -> CraneDefinition:
    analysis = crane.analysis.model_copy(update={"coast_time_search": search})
    return crane.model_copy(update={"analysis": analysis})


def _choose_method(loaded: LoadedInput, registry: PluginRegistry, method_id: str | None
                   ) -> tuple[str, str]:
    known = ", ".join(sorted(registry.methods)) or "none"
    if method_id is not None:
        if method_id not in registry.methods:
            raise UsageError(f"--method {method_id!r}: no such method is registered; "
                             f"registered: {known}")
        return method_id, "--method"
    proof = getattr(loaded.crane.design, "proof_method", None)
    if proof is not None:
        if proof not in registry.methods:
            where = loaded.locations.get("design.proof_method", "design.proof_method")
            raise InputError(loaded.file_name, [Problem(
                where, f"the proof method {proof!r} is not registered; registered: {known}; "
                       "or choose the method with --method")])
        return proof, "design.proof_method"
    if DEFAULT_METHOD not in registry.methods:
        raise UsageError(f"the default method {DEFAULT_METHOD!r} is not registered; choose "
                         f"one with --method (registered: {known})")
    return DEFAULT_METHOD, "default"


def check_target(value: float, where: str) -> str | None:
    """Why `value` cannot be a target (None when it can)."""
    if not math.isfinite(value):
        return f"{where}: {value} is not a number; give a dynamic factor from " \
               f"{TARGET_MIN:g} to {TARGET_MAX:g}"
    if value < TARGET_MIN:
        return (f"{where}: {value:g} is below {TARGET_MIN:g}; no drive setting brings a "
                f"dynamic factor below the rigid-body value (give {TARGET_MIN:g} to "
                f"{TARGET_MAX:g})")
    if value > TARGET_MAX:
        return (f"{where}: {value:g} is above {TARGET_MAX:g}; give a dynamic factor from "
                f"{TARGET_MIN:g} to {TARGET_MAX:g} (the Φ5 the static calculation uses)")
    return None


def _choose_target(loaded: LoadedInput, target: float | None) -> tuple[float, str]:
    if target is not None:
        problem = check_target(target, "--target")
        if problem:
            raise UsageError(problem)
        return float(target), "--target"
    value = loaded.crane.design.phi5_assumed
    where = loaded.locations.get("design.phi5_assumed", "design.phi5_assumed")
    problem = check_target(value, "the target design.phi5_assumed")
    if problem:
        raise InputError(loaded.file_name, [Problem(where, problem + "; or give --target")])
    return float(value), "design.phi5_assumed"


def _largest(values: NDArray[np.float64], failed: NDArray[np.bool_]
             ) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.intp]]:
    """Per column of (configurations, points, factors): the largest factor over the
    configurations and factors (NaN where any case failed), its configuration and factor."""
    per_case = np.where(np.isnan(values), -np.inf, values)
    best_factor = per_case.argmax(axis=2)
    per_conf = np.take_along_axis(per_case, best_factor[..., None], axis=2)[..., 0]
    conf = per_conf.argmax(axis=0)
    largest = per_conf[conf, np.arange(per_conf.shape[1])]
    largest = np.where(failed.any(axis=0) | ~np.isfinite(largest), np.nan, largest)
    factor = best_factor[conf, np.arange(per_conf.shape[1])]
    return largest, conf, factor


def _drive_tuning(drive: Drive, grid: list[float], values: NDArray[np.float64],
                  failed: NDArray[np.bool_], computed: NDArray[np.bool_],
                  configurations: Sequence[Configuration], method: MethodDescriptor,
                  target: float, problems: tuple[str, ...]) -> DriveTuning:
    """The drive's answer from its (configurations, t_j, factors) cases; where not every
    configuration was computed at a t_j (``computed``), its point is the lower bound the
    computed ones give (`_BoundedCurve`), infeasible and not the smallest."""
    largest, conf, factor = _largest(values, failed)
    exact = computed.all(axis=0)
    # NaN (a failed case) is never feasible, nor is a lower bound (it is over the target)
    feasible = [bool(v <= target) and bool(e) for v, e in zip(largest, exact, strict=True)]
    curve = tuple(
        CurvePoint(
            jerk_time_s=t_j,
            governing_factor=None if np.isnan(largest[k]) else float(largest[k]),
            governing_configuration=None if np.isnan(largest[k])
            else configurations[conf[k]].name,
            governing_factor_name=None if np.isnan(largest[k])
            else method.checked[factor[k]],
            feasible=feasible[k], exact=bool(exact[k]))
        for k, t_j in enumerate(grid))
    runs = feasible_intervals(grid, feasible)
    pick = recommended_index(runs)
    if pick is None:
        exact_largest = np.where(exact, largest, np.nan)
        finite = ~np.isnan(exact_largest)
        pick_best = int(np.nanargmin(exact_largest)) if finite.any() else None
    else:
        pick_best = pick
    return DriveTuning(
        drive=drive, curve=curve,
        feasible_jerk_times_s=tuple((grid[a], grid[b]) for a, b in runs),
        jerk_time_s=None if pick is None else grid[pick],
        governing_factor=None if pick_best is None else curve[pick_best].governing_factor,
        governing_configuration=None if pick_best is None
        else curve[pick_best].governing_configuration,
        governing_jerk_time_s=None if pick_best is None else grid[pick_best],
        problems=problems)


# --------------------------------------------------------------------------- t_a search


def acceleration_time_grid(drive: Drive) -> list[float]:
    """t_a on the `ACCELERATION_STEP_S` grid above the drive's own, up to the limit."""
    own = drive.acceleration_time_s
    limit = min(MAX_TIME_S, ACCELERATION_SEARCH_LIMIT * own)
    k = math.floor(own / ACCELERATION_STEP_S + 1e-9) + 1
    out = []
    while (t_a := round(k * ACCELERATION_STEP_S, 10)) <= limit:
        out.append(t_a)
        k += 1
    return out


def _screen_order(tuning: DriveTuning, configurations: Sequence[Configuration]) -> list[int]:
    """Configurations by how often they govern the drive's curve, most often first."""
    index = {c.name: k for k, c in enumerate(configurations)}
    count = [0] * len(configurations)
    for point in tuning.curve:
        if point.governing_configuration is not None:
            count[index[point.governing_configuration]] += 1
    return sorted(range(len(configurations)), key=lambda k: -count[k])


def _reported_factor(configurations: Sequence[Configuration], evaluate: _Evaluator,
                     variant: Drive) -> tuple[float, str]:
    """The largest factor of a feasible variant over every configuration and its
    configuration (ties: the first), evaluated as one batch of its own: the value
    reported does not depend on which other cases a search batched it with."""
    got = evaluate([(c, variant) for c in configurations], decide_above=math.inf)
    per_configuration = got.values.max(axis=1)
    best = int(np.argmax(per_configuration))
    return float(per_configuration[best]), configurations[best].name


def _search_acceleration_time(
    tuning: DriveTuning, configurations: Sequence[Configuration], evaluate: _Evaluator,
    screen: _Evaluator, method: MethodDescriptor, target: float, decision_exits: bool = True,
) -> DriveTuning:
    """The shortest grid t_a ≥ the drive's own for which some t_j is feasible.

    Candidates (t_a, t_j) are taken `ACCELERATION_CHUNK` acceleration times at a time:
    screened with the listed coast times on the structure factor, configuration by
    configuration (each candidate dropped at the first configuration over the target),
    then evaluated in full, one t_a after the other, until one has a feasible t_j.
    Configurations are tried in the order of how many candidates they ruled out so far.
    With `decision_exits` the method is told the target (`Case.checked_factor_limit`):
    it may stop a case once a factor exceeds it; without, every case is computed exactly
    (the reference of the tests).
    """
    drive = tuning.drive
    kills = np.array([float(-k) for k in range(len(configurations))]) * 1e-9
    for k, c in enumerate(_screen_order(tuning, configurations)):
        kills[c] = (len(configurations) - k) * 1e-6  # the curve's order until kills count
    structure = method.roles["structure_inertia"]
    screened = [method.checked.index(structure)] if structure in method.checked else []
    problems: list[str] = []

    def rule_out(evaluator: _Evaluator, alive: NDArray[np.bool_], factors: list[int] | None,
                 largest: NDArray[np.float64], where: NDArray[np.intp]) -> None:
        """Drop the candidates over the target: `factors` those governing factors only (a
        screen: a failed case is left to the full stage), None: the full evaluation."""
        for c in np.argsort(-kills, kind="stable"):
            rows = np.nonzero(alive)[0]
            if rows.size == 0:
                return
            got = evaluator([(configurations[c], candidates[r][2]) for r in rows],
                            decide_above=target if decision_exits else None)
            scaled = got.values  # the evaluator gives loads on the static basis
            if factors is not None:
                over = np.any(np.nan_to_num(scaled[:, factors], nan=-np.inf) > target, axis=1)
            else:
                problems.extend(_failure_text(configurations[c], candidates[rows[k]][2],
                                              candidates[rows[k]][1], reason)
                                for k, reason in got.failures.items())
                value = scaled.max(axis=1)
                over = np.isnan(value) | (value > target)
                better = ~over & ((value > largest[rows])  # ties: the first configuration
                                  | ((value == largest[rows]) & (c < where[rows])))
                largest[rows[better]], where[rows[better]] = value[better], c
            alive[rows[over]] = False
            kills[c] += np.count_nonzero(over)

    t_as = acceleration_time_grid(drive)
    for start in range(0, len(t_as), ACCELERATION_CHUNK):
        candidates: list[tuple[float, float, Drive]] = []
        for t_a in t_as[start:start + ACCELERATION_CHUNK]:
            acceleration = drive.speed_rad_s / t_a
            slower = drive_variant(drive, 0.0, acceleration)
            candidates += [(t_a, t_j, drive_variant(drive, t_j, acceleration))
                           for t_j in jerk_time_grid(slower)]
        t_a_of = np.array([c[0] for c in candidates])
        alive = np.ones(len(candidates), dtype=bool)
        largest = np.full(len(candidates), -np.inf)
        where = np.full(len(candidates), len(configurations), dtype=np.intp)
        if screened:
            rule_out(screen, alive, screened, largest, where)
        for t_a in t_as[start:start + ACCELERATION_CHUNK]:
            this = alive & (t_a_of == t_a)
            if not this.any():
                continue
            rule_out(evaluate, this, None, largest, where)
            if not this.any():
                continue
            rows = np.nonzero(t_a_of == t_a)[0]
            grid = [candidates[r][1] for r in rows]
            runs = feasible_intervals(grid, [bool(this[r]) for r in rows])
            pick = int(rows[recommended_index(runs)])  # type: ignore[index]
            factor, governing = _reported_factor(configurations, evaluate,
                                                 candidates[pick][2])
            needed = AccelerationTimeNeeded(
                acceleration_time_s=t_a, acceleration_rad_s2=candidates[pick][2]
                .acceleration_rad_s2, jerk_time_s=candidates[pick][1],
                feasible_jerk_times_s=tuple((grid[a], grid[b]) for a, b in runs),
                governing_factor=factor, governing_configuration=governing)
            shorter = t_as.index(t_a)
            return _replace_drive(tuning, needed=needed,
                                  problems=tuning.problems + tuple(problems),
                                  acceleration_search=AccelerationTimeSearch(
                                      "exhaustive", shorter + 1, shorter, 0, 0))
    return _replace_drive(tuning, searched_up_to_s=t_as[-1] if t_as else None,
                          problems=tuning.problems + tuple(problems),
                          acceleration_search=AccelerationTimeSearch(
                              "exhaustive", len(t_as), len(t_as), 0, 0))


def _replace_drive(tuning: DriveTuning, **changes: Any) -> DriveTuning:
    from dataclasses import replace

    return replace(tuning, **changes)



# --------------------------------------------------------------------------- t_a search, in order

BISECTION_GROUP = 4
"""Candidates per acceleration time that galloping and bisection judges at once, stopping
at the first group with a feasible one."""
SCREEN_FIRST = 8
"""Configurations (those that dropped the most candidates so far) at which the candidates
left by the block screen are screened first in one batch, before the others (twice as
many in each next batch: a working range's many configurations)."""
JUDGE_STAGE = 8
"""Configurations at which the candidates left after their first configuration are judged
in full in one batch (those that dropped the most so far; twice as many in each next
batch): a batch of the continuous search costs about 20 ms of set-up whatever its size,
and a case over the target is cheap (decision exits), so few large batches beat one per
configuration."""


@dataclass
class _Point:
    """The candidates (t_j) of one drive at one grid acceleration time, as judged so far."""

    drive: int
    t_a: float
    jerk_times_s: list[float]
    variants: list[Drive]
    feasible: NDArray[np.bool_]
    settled: NDArray[np.bool_]
    first: NDArray[np.intp]
    """Per candidate the configuration its full evaluation starts with."""
    judged: bool = False
    """Whether some candidate was judged in full (else all dropped by the screens)."""
    bound: NDArray[np.float64] | None = None
    """Per candidate the largest screened factor found so far (a lower bound of its own)."""


class _OrderedSearch:
    """The shortest grid t_a ≥ each drive's own with a feasible t_j, every grid t_a judged
    in order (the exhaustive search's answers; module docstring), for all drives at once.

    Each round takes the next grid t_a of every drive still searching (all drives in one
    batch). Every candidate (t_a, t_j) is screened first by one evaluation at the
    (configuration, t_B) that dropped the same t_j at the t_a before (else the nearest
    t_j; at the first grid t_a: the configuration largest there of those the curve
    computed, and its worst t_B, shifted to the same start of braking), and the
    survivors once more at a neighbour's: the exact peak at one coast time is a lower
    bound of the largest over t_B that the full evaluation finds, so a candidate over the
    target there is infeasible (on the factors of the inertia forces,
    `screened_columns`). The survivors
    are screened at every configuration (`_screen_configurations`), then judged in full
    (decision exits) at their first configuration and then at the others in stages of
    `JUDGE_STAGE`, 2·`JUDGE_STAGE`, … configurations per batch, until a t_a has a
    feasible t_j. `run_bisection`: galloping and bisection with the same screens and
    judgement."""

    def __init__(self, tunings: Sequence[DriveTuning], configurations: Sequence[Configuration],
                 evaluate: _Evaluator, method: MethodDescriptor, target: float,
                 killers: Sequence[dict[float, _Killer]],
                 worst: Sequence[Sequence[dict[float, _Killer]]]):
        self.tunings = list(tunings)
        self.configurations = configurations
        self.evaluate = evaluate
        self.target = target
        self.kill_columns = screened_columns(method)
        self.killers = [dict(k) for k in killers]
        """Per drive, per t_j: the (configuration, t_B) that dropped it last (t_B: the
        worst ones the method reported; None: the listed coast times)."""
        self.worst: list[list[dict[float, _Killer]]] = [
            [dict(w) for w in per_drive] for per_drive in worst]
        """Per drive, per configuration, per t_j: the t_B over the target there last (at
        the drive's own t_a: the curve's worst t_B), where that configuration is
        screened first."""
        self.kills = np.zeros(len(configurations))
        self.problems: list[list[str]] = [[] for _ in tunings]

    # ---- guesses

    def _killer(self, drive: int, t_j: float) -> _Killer:
        known = self.killers[drive]
        if t_j in known:
            return known[t_j]
        if not known:
            return int(np.argmax(self.kills)), None, self.tunings[drive].acceleration_time_s
        return _nearest(known, t_j)

    def _record(self, drive: int, t_j: float, configuration: int,
                coast_times_s: tuple[float, ...] | None, t_a: float) -> None:
        self.killers[drive][t_j] = (configuration, coast_times_s or None, t_a)
        if coast_times_s:
            self.worst[drive][configuration][t_j] = (configuration, coast_times_s, t_a)

    def _coast_times(self, guess: _Killer, t_a: float) -> tuple[float, ...] | None:
        """The killer's t_B shifted by its t_a − this one (the same start of braking
        t_a + t_B: where the worst t_B moves to), within the searched range; from a
        killer further than one grid step away the unshifted t_B too (the shift is a
        poorer guess there)."""
        _, times, t_a_before = guess
        if times is None:
            return None
        low, high = self.evaluate.coast_time_range_s
        shifted = {min(max(t + t_a_before - t_a, low), high) for t in times}
        if abs(t_a - t_a_before) > 1.5 * ACCELERATION_STEP_S:
            shifted |= set(times)
        return tuple(sorted(shifted))

    # ---- the screen: one evaluation per candidate

    def _screen(self, rows: list[tuple[_Point, int]],
                guesses: list[_Killer]) -> NDArray[np.bool_]:
        """Which of the candidates are over the target at their guessed (configuration,
        t_B); those are settled infeasible, and their guess recorded as their killer."""
        if not rows or not self.kill_columns:
            return np.zeros(len(rows), dtype=bool)
        got = self.evaluate([(self.configurations[c], p.variants[k])
                             for (p, k), (c, _, _) in zip(rows, guesses, strict=True)],
                            decide_above=self.target,
                            coast_times_s=[self._coast_times(g, p.t_a)
                                           for (p, _), g in zip(rows, guesses, strict=True)])
        values = np.nan_to_num(got.values[:, self.kill_columns], nan=-np.inf)
        over = np.any(values > self.target, axis=1)
        for (p, k), v in zip(rows, values.max(axis=1).tolist(), strict=True):
            p.bound[k] = max(p.bound[k], v)  # type: ignore[index]
        for i in np.flatnonzero(over).tolist():
            (p, k), (c, t, _) = rows[i], guesses[i]
            p.settled[k] = True
            self.kills[c] += 1
            self._record(p.drive, p.jerk_times_s[k], c, got.coast_times_s[i] or t, p.t_a)
        return over

    def _screen_block(self, points: list[_Point]) -> None:
        """Screen every candidate of the new points: at the killer of its t_j, then the
        survivors at a dropped neighbour's killer (the t_j beside it, the same t_j at the
        t_a before) where that differs."""
        rows = [(p, k) for p in points for k in range(len(p.jerk_times_s))]
        guesses = [self._killer(p.drive, p.jerk_times_s[k]) for p, k in rows]
        over = self._screen(rows, guesses)
        first_guess = {(id(p), k): g for (p, k), g in zip(rows, guesses, strict=True)}
        killed_by = {(id(p), k): self.killers[p.drive][p.jerk_times_s[k]]
                     for (p, k), o in zip(rows, over, strict=True) if o}
        before = {(p.drive, p.t_a): q for p, q in zip(points[1:], points[:-1], strict=False)
                  if p.drive == q.drive}
        again, second = [], []
        for (p, k), o in zip(rows, over, strict=True):
            if o:
                continue
            p.first[k] = first_guess[(id(p), k)][0]
            q = before.get((p.drive, p.t_a))
            options = [(id(p), k - 1), (id(p), k + 1)]
            if q is not None and p.jerk_times_s[k] in q.jerk_times_s:
                options.append((id(q), q.jerk_times_s.index(p.jerk_times_s[k])))
            for key in options:
                guess = killed_by.get(key)
                if guess is not None and guess[:2] != first_guess[(id(p), k)][:2]:
                    again.append((p, k))
                    second.append(guess)
                    break
        self._screen(again, second)

    # ---- the full evaluation

    def _judge(self, rows: list[tuple[_Point, int]]) -> None:
        """Settle the candidates: in full with decision exits, at their own first
        configuration, then at the others in stages of `JUDGE_STAGE`, 2·`JUDGE_STAGE`, …
        (by kills) per batch; a candidate over the target at one is dropped from the
        next stages."""
        if not rows:
            return
        n_conf = len(self.configurations)
        alive = np.ones(len(rows), dtype=bool)
        done = np.zeros((len(rows), n_conf), dtype=bool)

        def one_round(index: NDArray[np.intp], confs: NDArray[np.intp]) -> None:
            got = self.evaluate([(self.configurations[c], rows[i][0].variants[rows[i][1]])
                                 for i, c in zip(index.tolist(), confs.tolist(), strict=True)],
                                decide_above=self.target)
            for j, reason in got.failures.items():
                p, k = rows[int(index[j])]
                self.problems[p.drive].append(_failure_text(
                    self.configurations[int(confs[j])], p.variants[k], p.jerk_times_s[k],
                    reason))
            value = got.values.max(axis=1)
            over = np.isnan(value) | (value > self.target)
            done[index, confs] = True
            alive[index[over]] = False
            for j in np.flatnonzero(over).tolist():
                p, k = rows[int(index[j])]
                c = int(confs[j])
                self.kills[c] += 1
                self._record(p.drive, p.jerk_times_s[k], c, got.coast_times_s[j], p.t_a)

        self._screen_configurations(rows, alive)
        one_round(np.flatnonzero(alive),
                  np.array([p.first[k] for p, k in rows], dtype=np.intp)[alive])
        order = np.argsort(-self.kills, kind="stable")
        start, size = 0, JUDGE_STAGE
        while start < n_conf:  # the other configurations, a stage of them in one batch
            confs = order[start:start + size]
            index, which = np.nonzero(alive[:, None] & ~done[:, confs])
            if index.size:
                one_round(index, confs[which])
            start, size = start + size, 2 * size
        for (p, k), a in zip(rows, alive, strict=True):
            p.feasible[k] = bool(a)
            p.settled[k] = True
            p.judged = True

    def _screen_configurations(self, rows: list[tuple[_Point, int]],
                               alive: NDArray[np.bool_]) -> None:
        """Drop the candidates over the target at some configuration, each evaluated at the
        t_B over the target there last for the nearest t_j (`worst`, shifted as
        `_coast_times`; the listed t_B where none is known): exact peaks at those t_B,
        lower bounds of the factors searched over t_B. First at the `SCREEN_FIRST`
        configurations that dropped the most, then at twice as many of the next each time
        (a working range's many configurations: the survivors of the first few are
        few), each stage one batch, before any is searched in full (a search within the
        target costs about 30 times as much)."""
        if not self.kill_columns:
            return
        order = np.argsort(-self.kills, kind="stable").tolist()
        start, size = 0, SCREEN_FIRST
        while start < len(order):
            self._screen_at(rows, alive, order[start:start + size])
            start, size = start + size, 2 * size

    def _screen_at(self, rows: list[tuple[_Point, int]], alive: NDArray[np.bool_],
                   confs: Sequence[int]) -> None:
        """`_screen_configurations` at these configurations, of the candidates alive."""
        pairs = [(i, c) for i in np.flatnonzero(alive).tolist() for c in confs]
        if not pairs:
            return
        times = []
        for i, c in pairs:
            p, k = rows[i]
            known = self.worst[p.drive][c]
            times.append(self._coast_times(_nearest(known, p.jerk_times_s[k]), p.t_a)
                         if known else None)
        got = self.evaluate([(self.configurations[c], rows[i][0].variants[rows[i][1]])
                             for i, c in pairs], decide_above=self.target,
                            coast_times_s=times)
        values = np.nan_to_num(got.values[:, self.kill_columns], nan=-np.inf)
        over = np.any(values > self.target, axis=1)
        for (i, _), v in zip(pairs, values.max(axis=1).tolist(), strict=True):
            p, k = rows[i]
            p.bound[k] = max(p.bound[k], v)  # type: ignore[index]
        for j in np.flatnonzero(over).tolist():
            i, c = pairs[j]
            if not alive[i]:
                continue
            alive[i] = False
            p, k = rows[i]
            p.first[k] = c
            self.kills[c] += 1
            self._record(p.drive, p.jerk_times_s[k], c, got.coast_times_s[j] or None, p.t_a)

    # ---- the search

    def _point(self, drive: int, t_a: float) -> _Point:
        base = self.tunings[drive].drive
        acceleration = base.speed_rad_s / t_a
        grid = jerk_time_grid(drive_variant(base, 0.0, acceleration))
        return _Point(drive, t_a, grid, [drive_variant(base, t_j, acceleration) for t_j in grid],
                      np.zeros(len(grid), dtype=bool), np.zeros(len(grid), dtype=bool),
                      np.zeros(len(grid), dtype=np.intp), bound=np.zeros(len(grid)))

    def run(self) -> list[DriveTuning]:
        n = len(self.tunings)
        grids = [acceleration_time_grid(t.drive) for t in self.tunings]
        points: list[list[_Point]] = [[] for _ in range(n)]
        current = [0] * n  # per drive the first grid t_a not yet settled
        answer: list[int | None] = [None] * n
        active = [d for d in range(n) if grids[d]]
        while active:  # one grid t_a per drive and round: its killers are the freshest
            new = [self._point(d, grids[d][current[d]]) for d in active]
            for p in new:
                points[p.drive].append(p)
            self._screen_block(new)
            rows: list[tuple[_Point, int]] = []
            for d in active:
                p = points[d][current[d]]
                rows += [(p, int(k)) for k in np.flatnonzero(~p.settled)]
            self._judge(rows)
            still = []
            for d in active:
                p = points[d][current[d]]
                if p.feasible.any():
                    answer[d] = current[d]
                    continue
                p.variants = []  # settled infeasible: its drive variants are not needed
                current[d] += 1
                if current[d] < len(grids[d]):
                    still.append(d)
            active = still
        return [self._result(d, grids[d], points[d], answer[d]) for d in range(n)]

    # ---- galloping and bisection

    def run_bisection(self, prove: bool) -> list[DriveTuning]:
        """The shortest grid t_a with a feasible t_j by galloping (1, 2, 4, … grid steps
        up from the drive's own t_a: the t_a visited below the answer are cheap, most
        candidates dropped by the screens) to a bracket, then bisection, all
        drives in one batch per step; each t_a it visits is judged exactly (screen, then
        in full). The grid t_a just below the answer is always judged infeasible. The
        answer rests on feasibility being monotone in t_a (a longer t_a never turns a
        feasible drive infeasible). With ``prove`` every shorter t_a not visited is then
        screened and its survivors judged (all drives, all those t_a in one batch): the
        answer is the smallest feasible one, the exhaustive search's."""
        n = len(self.tunings)
        grids = [acceleration_time_grid(t.drive) for t in self.tunings]
        points: list[dict[int, _Point]] = [{} for _ in range(n)]
        steps = {d: _bracket(0, len(grids[d])) for d in range(n) if grids[d]}
        wanted = {d: next(s) for d, s in steps.items()}
        bracket: dict[int, tuple[int, int | None]] = {}
        trail: list[list[tuple[float, bool]]] = [[] for _ in range(n)]
        likely: list[float | None] = [None] * n
        """Per drive the t_j judged first: nearest the one found feasible last; before one
        is found (None), those with the smallest screened factor (`_Point.bound`) first."""
        while wanted:
            new = []
            for d, k in wanted.items():
                if k not in points[d]:
                    points[d][k] = self._point(d, grids[d][k])
                    new.append(points[d][k])
            self._screen_block(new)
            self._any_feasible([points[d][k] for d, k in wanted.items()], likely)
            following = {}
            for d, k in wanted.items():
                feasible = bool(points[d][k].feasible.any())
                trail[d].append((grids[d][k], feasible))
                try:
                    following[d] = steps[d].send(feasible)
                except StopIteration as done:
                    bracket[d] = done.value
            wanted = following
        answers: list[int | None] = [None] * n
        for d, (_, hi) in bracket.items():
            answers[d] = hi
        visited = [len(p) for p in points]

        if prove:
            new = [self._point(d, grids[d][k]) for d in range(n)
                   for k in range(len(grids[d]) if answers[d] is None else answers[d])
                   if k not in points[d]]
            for p in new:
                points[p.drive][grids[p.drive].index(p.t_a)] = p
            self._screen_block(new)
            self._judge([(p, int(k)) for p in new for k in np.flatnonzero(~p.settled)])
            for d in range(n):
                answers[d] = next((k for k in sorted(points[d])
                                   if points[d][k].feasible.any()), None)
        # the answer's every t_j, for its feasible intervals
        self._judge([(p, int(k)) for d, hi in enumerate(answers) if hi is not None
                     for p in (points[d][hi],) for k in np.flatnonzero(~p.settled)])
        out = []
        for d in range(n):
            hi = answers[d]
            shorter = [points[d].get(k) for k in range(len(grids[d]) if hi is None else hi)]
            judged = sum(1 for p in shorter if p is not None and p.judged)
            screened = sum(1 for p in shorter if p is not None and not p.judged)
            info = AccelerationTimeSearch(
                "galloping and bisection", judged=visited[d], shorter_judged=judged,
                shorter_screened_out=screened,
                shorter_assumed=len(shorter) - judged - screened, visited=tuple(trail[d]))
            out.append(self._result(d, grids[d], points[d], hi, info))
        return out

    def _any_feasible(self, points: list[_Point], likely: list[float | None]) -> None:
        """Judge the points' candidates far enough to know whether each point has a feasible
        t_j: in groups of `BISECTION_GROUP` per point, nearest the drive's ``likely`` t_j
        first (None: the smallest screened factor first, the likeliest within the target),
        all points in one batch, a point leaving once one is feasible (and ``likely``
        moving to it)."""
        order = {id(p): np.argsort(p.bound if likely[p.drive] is None  # type: ignore[arg-type]
                                   else np.abs(np.asarray(p.jerk_times_s) - likely[p.drive]),
                                   kind="stable") for p in points}
        open_ = [p for p in points if not p.feasible.any() and not p.settled.all()]
        while open_:
            rows = []
            for p in open_:
                left = [int(k) for k in order[id(p)] if not p.settled[k]]
                rows += [(p, k) for k in left[:BISECTION_GROUP]]
            self._judge(rows)
            for p in open_:
                if p.feasible.any():
                    likely[p.drive] = p.jerk_times_s[int(np.flatnonzero(p.feasible)[0])]
            open_ = [p for p in open_ if not p.feasible.any() and not p.settled.all()]

    def _result(self, d: int, t_as: list[float], points: Sequence[_Point] | dict[int, _Point],
                hi: int | None, info: AccelerationTimeSearch | None = None) -> DriveTuning:
        tuning = self.tunings[d]
        problems = tuning.problems + tuple(self.problems[d])
        if hi is None:
            return _replace_drive(tuning, searched_up_to_s=t_as[-1] if t_as else None,
                                  problems=problems, acceleration_search=info or
                                  AccelerationTimeSearch("in order", len(t_as), len(t_as), 0, 0))
        point = points[hi]
        grid = point.jerk_times_s
        runs = feasible_intervals(grid, [bool(f) for f in point.feasible])
        pick = recommended_index(runs)
        assert pick is not None
        factor, governing = _reported_factor(self.configurations, self.evaluate,
                                             point.variants[pick])
        needed = AccelerationTimeNeeded(
            acceleration_time_s=point.t_a,
            acceleration_rad_s2=point.variants[pick].acceleration_rad_s2,
            jerk_time_s=grid[pick],
            feasible_jerk_times_s=tuple((grid[a], grid[b]) for a, b in runs),
            governing_factor=factor, governing_configuration=governing)
        return _replace_drive(tuning, needed=needed, problems=problems,
                              acceleration_search=info or AccelerationTimeSearch(
                                  "in order", hi + 1, hi, 0, 0))


def _nearest(known: dict[float, _Killer], t_j: float) -> _Killer:
    """The entry of ``t_j``, else of the nearest jerk time known (ties: the shorter)."""
    if t_j in known:
        return known[t_j]
    keys = sorted(known)
    k = bisect.bisect_left(keys, t_j)
    near = [keys[i] for i in (k - 1, k) if 0 <= i < len(keys)]
    return known[min(near, key=lambda x: (abs(x - t_j), x))]


def _bracket(start: int, size: int):  # type: ignore[no-untyped-def]
    """The grid indices galloping and bisection visit from ``start`` (a generator: each
    yield an index, sent whether it is feasible); returns (largest infeasible index
    visited or −1, smallest feasible one or None), adjacent when the latter exists."""
    lo, hi, step, i = -1, None, 1, start
    if (yield start):  # gallop down to an infeasible t_a (or the first)
        hi = start
        while hi > 0:
            i = max(hi - step, 0)
            step *= 2
            if not (yield i):
                lo = i
                break
            hi = i
    else:
        lo = start
        while i < size - 1:
            i = min(i + step, size - 1)
            step *= 2
            if (yield i):
                hi = i
                break
            lo = i
    if hi is not None:
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if (yield mid):
                hi = mid
            else:
                lo = mid
    return lo, hi


_Killer = tuple[int, tuple[float, ...] | None, float]
"""A configuration, the coast times t_B at which it was over the target (None: the
listed ones) and the acceleration time t_a of the candidate it dropped."""


def screened_columns(method: MethodDescriptor) -> list[int]:
    """The checked factors a single evaluation at some t_B bounds from below: those on the
    inertia forces (roles structure_inertia, load_inertia), each the largest over t_B of
    its own peak (every built-in method's), or every one of a method that honours no t_B."""
    if coast_time_search_of(method, "continuous") == "none":
        return list(range(len(method.checked)))
    names = {method.roles.get(r) for r in ("structure_inertia", "load_inertia")}
    return [k for k, name in enumerate(method.checked) if name in names]


def _curve_worst(values: NDArray[np.float64], coast: Sequence[tuple[float, ...]],
                 grid: Sequence[float], t_a: float) -> list[dict[float, _Killer]]:
    """Per configuration, per t_j of the curve: its worst t_B (configuration-major
    ``coast`` as `_curve_killers`'s), where the search screens that configuration first."""
    return [{t_j: (c, coast[c * len(grid) + k], t_a) for k, t_j in enumerate(grid)
             if coast[c * len(grid) + k]} for c in range(values.shape[0])]


def _curve_killers(method: MethodDescriptor, values: NDArray[np.float64],
                   coast: Sequence[tuple[float, ...]], grid: Sequence[float], t_a: float
                   ) -> dict[float, _Killer]:
    """Per t_j of the curve the configuration with the largest screened factor (of those
    the curve computed there: NaN where it did not) and its worst t_B: where the in-order
    search looks first at the next t_a. ``values`` (configurations, t_j, factors),
    ``coast`` the worst t_B by case (configuration-major; empty where not computed)."""
    columns = screened_columns(method)
    out: dict[float, _Killer] = {}
    if not columns:
        return out
    for k, t_j in enumerate(grid):
        per_conf = np.nan_to_num(values[:, k, columns], nan=-np.inf).max(axis=1)
        c = int(np.argmax(per_conf))
        out[t_j] = (c, coast[c * len(grid) + k] if coast else None, t_a)
    return out


# --------------------------------------------------------------------------- check


def recommended_crane(tuning: Tuning) -> tuple[CraneDefinition, dict[str, float]]:
    """The crane with every drive that has a recommendation set to it (at the t_a needed
    where its own has none), with the continuous coast-time search; and per drive name
    the recommended drive's static basis over the stated drive's (`basis_scale`), which
    turns the run's checked factors into factors against the stated drive's basis."""
    drives: list[Drive] = []
    scale: dict[str, float] = {}
    for d in tuning.drives:
        if d.jerk_time_s is not None:
            drives.append(drive_variant(d.drive, d.jerk_time_s))
        elif d.needed is not None:
            drives.append(drive_variant(d.drive, d.needed.jerk_time_s,
                                        d.needed.acceleration_rad_s2))
        else:
            continue
        scale[d.drive.name] = basis_scale(tuning.crane, d.drive, drives[-1])
    crane = _with_search(tuning.crane, "continuous")
    return crane.model_copy(update={"drives": drives}), scale


def basis_scale(crane: CraneDefinition, stated: Drive, variant: Drive) -> float:
    """The static basis acceleration of ``variant`` over that of the ``stated`` drive
    (`design.static_acceleration_basis`, as `engine.run` takes it): the stated mean ω̇'s
    ratio, a_max's under 'profile_max', 1 under 'drive_torque_limit' (the basis does not
    depend on the drive). A run's checked factors (relative to its own basis) times this
    are relative to the stated drive's basis, as `tune` reports them."""
    basis = crane.design.static_acceleration_basis or "stated_mean"
    if basis == "profile_max":
        return variant.largest_acceleration_rad_s2 / stated.largest_acceleration_rad_s2
    if basis == "drive_torque_limit":
        return 1.0
    return variant.acceleration_rad_s2 / stated.acceleration_rad_s2


def check_tuning(tuning: Tuning, loaded: LoadedInput, registry: PluginRegistry
                 ) -> TuningCheck | None:
    """Run the method with the recommended settings through `engine.run` (the path of
    ``loadcheck run``) and compare every governing factor with the target."""
    crane, scale = recommended_crane(tuning)
    if not crane.drives:
        return None
    rerun = LoadedInput(crane=crane, file_name=loaded.file_name, sha256=loaded.sha256,
                        reader=loaded.reader, locations=dict(loaded.locations))
    summary = engine.run(rerun, registry, [tuning.method], created=tuning.created)
    results = summary.method_results(tuning.method)
    checks = []
    for k, drive in enumerate(crane.drives):
        rows = [i for i, d in enumerate(summary.cases.drive) if d == k]
        problems = tuple(f"{summary.configuration_names[summary.cases.configuration[i]]}: "
                         f"{results.reason[i]}" for i in rows if results.status[i] != "ok")
        values = [(results.governing_value[i] * scale[drive.name], i) for i in rows
                  if results.status[i] == "ok" and results.governing_value[i] is not None]
        worst = max(values, default=None)
        checks.append(DriveCheck(
            drive=drive.name, acceleration_time_s=drive.acceleration_time_s,
            jerk_time_s=drive.jerk_time_s or 0.0,
            governing_factor=None if worst is None else worst[0],
            governing_configuration=None if worst is None
            else summary.configuration_names[summary.cases.configuration[worst[1]]],
            passed=not problems and worst is not None
            and worst[0] <= tuning.target * (1 + CHECK_TOLERANCE),
            problems=problems))
    return TuningCheck(passed=all(c.passed for c in checks), drives=tuple(checks))


# --------------------------------------------------------------------------- text


def _range_text(tuning: Tuning) -> str:
    low, high = tuning.coast_time_range_s
    return f"every coast time t_B from {low:g} s to {high:g} s (continuous search)"


def summary_lines(tuning: Tuning) -> list[str]:
    """What ``loadcheck tune`` prints: per drive the answer and the settings to enter."""
    lines = [f"drive tuning with {tuning.method} ({tuning.method_source}), target "
             f"{tuning.target:g} ({tuning.target_source}), {len(tuning.configuration_names)} "
             f"configurations, {tuning.coast_times_searched or _range_text(tuning)}",
             f"  loads against the static calculation's rigid-body loads on the basis "
             f"{tuning.static_basis}"
             + ("" if tuning.crane.design.static_acceleration_basis else
                " (no design.static_acceleration_basis given: the stated mean ω̇)"),
             "  tuning curves: " + ("exact at every t_j" if tuning.curve == "exact" else
                                    "exact where the answer needs it, elsewhere lower "
                                    "bounds (≥; --exact-curve: exact at every t_j); method "
                                    "failures looked for in the cases computed only")]
    for d in tuning.drives:
        head = f"  {d.drive.name} (t_a = {d.acceleration_time_s:.4g} s): "
        bounds = sum(not p.exact for p in d.curve)
        curve = (f"      curve: {len(d.curve) - bounds} of {len(d.curve)} t_j exact, "
                 f"{bounds} lower bounds (≥)") if bounds else None
        if d.feasible:
            intervals = ", ".join(f"{a:g}…{b:g} s" for a, b in d.feasible_jerk_times_s)
            lines.append(head + f"t_j = {d.jerk_time_s:g} s, largest factor "
                         f"{d.governing_factor:.3f} ({d.governing_configuration}); feasible "
                         f"t_j {intervals}")
            lines.append(f"      enter: {settings_text(d.jerk_time_s)}")  # type: ignore[arg-type]
            lines += [curve] if curve else []
            continue
        if d.governing_factor is None:
            lines.append(head + "no result (the method failed on every jerk time)")
        else:
            lines.append(head + f"no t_j reaches {tuning.target:g}: the smallest largest "
                         f"factor is {d.governing_factor:.3f} at t_j = "
                         f"{d.governing_jerk_time_s:g} s ({d.governing_configuration})")
        lines += [curve] if curve else []
        if d.needed is not None:
            n = d.needed
            lines.append(f"      t_a = {n.acceleration_time_s:g} s (ω̇ = "
                         f"{n.acceleration_rad_s2:.5g} rad/s²) would, with t_j = "
                         f"{n.jerk_time_s:g} s: largest factor {n.governing_factor:.3f} "
                         f"against the static basis ({tuning.static_basis})")
            lines.append(f"      enter: acceleration_rad_s2 = {n.acceleration_rad_s2!r}, "
                         f"{settings_text(n.jerk_time_s)}")
            if d.acceleration_search is not None:
                lines.append(f"      shortest t_a: {d.acceleration_search.short_text()}")
        elif d.searched_up_to_s is not None:
            lines.append(f"      no acceleration time up to {d.searched_up_to_s:g} s reaches "
                         "it either")
    problems = tuning.problems
    for problem in problems[:PROBLEMS_SHOWN]:
        lines.append(f"  problem: {problem}")
    if len(problems) > PROBLEMS_SHOWN:
        lines.append(f"  … and {len(problems) - PROBLEMS_SHOWN} more problems (in the JSON)")
    if tuning.check is not None:
        state = "passed" if tuning.check.passed else "FAILED"
        lines.append(f"check ({tuning.method} rerun with the recommended settings, as "
                     f"loadcheck run): {state}")
        for c in tuning.check.drives:
            value = "–" if c.governing_factor is None else f"{c.governing_factor:.3f}"
            lines.append(f"  {c.drive}: largest factor {value} "
                         f"({c.governing_configuration}) {'≤' if c.passed else '>'} "
                         f"{tuning.target:g}")
    return lines


def exit_code(tuning: Tuning) -> int:
    """As ``loadcheck run``: 4 when the method failed on a case, 6 when the check found a
    factor above the target (a bug), 1 when a drive cannot reach the target at its own
    acceleration time, else 0."""
    if tuning.problems:
        return 4
    if tuning.check is not None and not tuning.check.passed:
        return 6
    return 0 if tuning.all_feasible else 1
