"""How much a run will cost, estimated before anything is computed, and the limits.

A run (`estimate`) costs, per case (configuration × drive) and method that searches
coast times (`loadcheck.engine.searching_methods`; every method when not told, an upper
bound), the exact peak evaluations of its t_B searches times the cost of one; every
other method a record per case:

    seconds = searches × evaluations × EVALUATION_S × (oscillations / 30)^0.35

- searches: per case of each method, `RUN_SEARCHES` (the vibration model's x2, x1 and
  two torques, FEM 1.001's swing);
- evaluations of one search: ``coast_time_search = 'continuous'``: its first grid,
  `COARSE_PER_PERIOD` points per period of the fastest mode over the t_B range (at most
  `GRID_MAX` / 4 intervals), the listed t_B, and what follows, `RUN_ITERATIONS` per period
  of the range; listed t_B alone: the vectorised batch (`LISTED_WORK`);
- oscillations: window × ω_fast / 2π, the window the longer of ``analysis.duration_s``
  and the slewing cycle (2·t_a + t_B,max); ω_fast the larger of ω2 (vibration model,
  Stölzner et al. 2020 §3) and ω_r = √(g/l + k1/m2) of the FEM 1.001 two-mass model,
  m2 = (Σ m_i r_i² + J_drive)/r². The peak search bounds whole stretches of the window
  at once, so an evaluation costs less than in proportion to the oscillations;
- the binding method runs again on the configurations given by ω1, ω2
  (`SENSITIVITY_RUNS`, its checked factors alone: `SENSITIVITY_SEARCHES`); every case
  and method costs `RECORD_WORK`, mass items and exports their share.

Work units are `SECONDS_PER_WORK` each (the limits are in them). The memory of a run is
the interpreter (`BASE_BYTES`), one result record per case and method (`RECORD_BYTES`),
and the cases in flight: the engine hands a method `run_chunk_cases` cases at once,
fewer than `CHUNK_CASES` where the continuous search's grid would hold more than
`RUN_ROWS_IN_FLIGHT` rows, each row `ROW_BYTES` (more over long windows), or the
ring-torque search's `RING_CASE_BYTES` a case, whichever is more.

Measured for the run estimate (numpy path, CPU time, this 2-core machine shared with
other work): ``tests/benchmarks/bench_whole_run.py`` (10,080 cases of the example's
working range, continuous t_B, every built-in method) and the single-case points in the
constants' notes. The tune estimate (`estimate_tune`) keeps its own model below.

Calibration: ``tests/benchmarks/bench_budget.py`` runs ``loadcheck run`` in a fresh
process on variants of the example crane and prints wall time and peak RSS beside the
estimate. Issue 13's input (56 cases, continuous t_B over 0–3600 s, duration 3600 s,
ω2 = 100 rad/s, all four methods of then) took 20.6 min and 1.35 GB peak on this machine;
the estimate gives 15 min and 1.6 GB. The refinement of many brackets is not predictable
from the inputs, so the estimate is an average; ``--time-limit`` bounds the rest. The
defaults allow about two minutes and 4 GB; raise them with ``--max-work`` /
``--max-memory`` or ``LOADCHECK_MAX_WORK`` / ``LOADCHECK_MAX_MEMORY`` ('inf' switches a
limit off).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from loadcheck.configurations import ResolvedConfiguration, configurations_of
from loadcheck.constants import GRAVITY_M_S2
from loadcheck.crane import CraneDefinition
from loadcheck.errors import LimitError, UsageError

MAX_WORK_ENV = "LOADCHECK_MAX_WORK"
MAX_MEMORY_ENV = "LOADCHECK_MAX_MEMORY"

GRID_PER_PERIOD = 16
"""Continuous t_B search: grid points per period of the fastest mode (as the search)."""
GRID_MAX = 4000
"""Continuous t_B search: grid points at most per case (as the search)."""
REFINE_FACTOR = 1.5
"""Continuous search: evaluations per grid point, refinement of brackets included."""
LISTED_WORK = 0.04
LISTED_WORK_PER_PERIOD = 0.00104
"""A listed coast time of one case, in work units: the vectorised batch needs about 4 µs
per case and listed t_B over a 60 s window (issue 10) and 122 µs over 3600 s (56 cases ×
20,000 listed t_B, duration 3600 s, the two dynamic methods: 274 s): about
2 µs + 0.052 µs per oscillation of the window."""
LISTED_BYTES = 8_000
"""Peak memory per case and listed coast time in flight (the same run: 8.7 GB for
56 × 20,000)."""
TABLE_ROW_BYTES = 300
"""A kept t_B-sweep table row of one case (a handful of numbers, in the JSON too)."""
ITEM_WORK = 1.5e-6 / 5.0e-5
ITEM_BYTES = 160
"""Per case, method and mass item (its rigid-body and design force columns, in the JSON
too): 1,316 cases × 4 methods with 1,000 items against 8 took 7.6 s and 840 MB more
(a 184 MB JSON): 1.5 µs and 160 bytes each."""
COLUMNS_PER_METHOD = 40
"""Columns of a method's CSV or sheet, for the export estimate (the built-in methods:
23 to 39)."""
EXPORT_WORK_PER_CELL = {"csv": 2e-6 / 5.0e-5, "xlsx": 5e-5 / 5.0e-5}
EXPORT_BYTES_PER_CELL = {"csv": 40, "xlsx": 60}
"""The exports per cell: 1,316 cases × 4 methods, 158,000 cells: CSV 0.2 s, XLSX 7.7 s
(openpyxl's writer, about 50 µs a cell); a few tens of bytes each in memory."""
TUNE_CHUNK_CASES = 512
"""As `loadcheck.tuning.CHUNK_CASES`."""
TUNE_BATCH_FACTOR = 0.019
"""The tuning's jerk-time grid (batched, exact, factors only) against `estimate`'s case by
case continuous search (measured, CPU, compiled search, warm cache, at a load of 4 to 7 on
2 cores: the example's 8 configurations × 606 jerk times, 4,848 cases, 4.7 to 5.0 s, 1.0 ms
a case against 56 ms counted)."""
TUNE_CURVE_COMPLETIONS = 5
"""The bounded tuning curve (`loadcheck.tuning._BoundedCurve`, the default) computes about
this many jerk times per drive at every configuration (the middle one, the smallest
largest factor and the few whose lower bound came below it) …"""
TUNE_CURVE_PROBES = 2
"""… and every other jerk time at about this many configurations (measured: the example's
7 drives, 606 jerk times: 1,442 cases with its 8 configurations, 7,163 with its working
range's 188, against 4,848 and 113,928 for the exact curve). A drive with many feasible
t_j computes each of them in full: at most the exact curve's cases."""
TUNE_SEARCH_SPAN = 2.5
"""The acceleration-time search is counted up to this multiple of each drive's t_a (the
example's seven drives need 1.7 to 3.2 times theirs at Φ5 = 1.5)."""
TUNE_CANDIDATE_FACTOR = 0.001
"""One candidate (t_a, t_j) of the acceleration-time search against one configuration's
case by case continuous search. Measured (CPU, compiled, warm cache, the default in-order
search: one grid t_a per drive and round, a screen of one evaluation per candidate, the
survivors screened at every configuration, the few left judged in full in a few batches;
load 1.7 to 3.3 on 2 cores): the example's 8 configurations × 7 drives, all seven
searched, about 86,000 candidates screened: 12.2 s for the whole tune without its check,
about 8.5 s of it the search (with its working range's 188 configurations about 14 s),
against 160,741 candidates counted up to `TUNE_SEARCH_SPAN` × t_a."""
TUNE_SEARCH_MEMORY_FACTOR = 2.0
"""The tuning holds about twice the sweep memory of a run per case in flight (the audit's
one case with t_a = 200 s, 2,001 jerk times: 1.3 GB peak, 0.62 GB counted as a run's)."""
TUNE_RESULT_BYTES = 2_000
"""Per configuration and jerk time of the tuning grid (its factors and failures)."""

SECONDS_PER_WORK = 5.0e-5
"""Measured wall time per work unit of one dynamic method (see the module docstring)."""
RECORD_WORK = 60e-6 / SECONDS_PER_WORK
"""One case × method end to end with the columnar results, about 60 µs (2,000
configurations × 5 drives × the 4 built-in methods, 11 listed t_B: 2.1 s, 52 µs each,
tests/benchmarks/bench_results.py)."""
RECORD_BYTES = 7_500
"""Peak memory per case × method of the columnar results with their JSON (40,000 ×
4: 0.9 GB during the run, 1.27 GB with the 171 MB JSON, over a 110 MB interpreter)."""
SEARCH_BYTES_PER_EVALUATION = 4_000.0
"""Peak memory of the sweep per coast time searched, for the cases a method evaluates at
once (`CHUNK_CASES`; issue 13's input: 0.7–1.35 GB peak for 56 cases × 6,002 coast
times, 2–4 kB each)."""
CHUNK_CASES = 4096
"""As `loadcheck.engine.CHUNK_CASES` (not imported: the engine imports the plugins)."""
BASE_BYTES = 150_000_000
"""The interpreter with numpy, pydantic and the plugins loaded (measured 65 MB), with
room for the report."""

DEFAULT_MAX_WORK = 2.4e6
"""About two minutes of work at `SECONDS_PER_WORK`."""
DEFAULT_MAX_MEMORY_BYTES = 4.0e9
"""A sixth of this 24 GB machine: room for the rest of the system and for a PDF; raise
it for larger load charts (``--max-memory 12G``)."""

OUT_OF_MEMORY = (
    "the run ran out of memory: the input is too large for this machine. Check the input's "
    "size with 'loadcheck validate' (it prints the estimate), then split the input, select "
    "fewer methods (--method) or lower the estimate's driver it names"
)


def case_count(crane: CraneDefinition) -> int:
    """The configuration × drive cases of one method: every configuration the engine runs
    (the explicit ones and the working range's)."""
    return len(configurations_of(crane)) * len(crane.drives)


@dataclass(frozen=True)
class Estimate:
    """The estimated cost of a run, and the input that drives it."""

    cases: int
    methods: int
    work: float
    """Work units over all cases and methods."""
    memory_bytes: float
    driver: str
    """Which input makes the cost, in a sentence."""
    evaluations: float = 0.0
    """Exact peak evaluations of the t_B searches over all cases (0: not estimated)."""
    compiled: bool = False
    """Whether the run's continuous t_B searches take the compiled path (`compiled_run`);
    the work is then that path's."""

    @property
    def seconds(self) -> float:
        return self.work * SECONDS_PER_WORK

    def describe(self) -> str:
        path = ", compiled search" if self.compiled else ""
        return (f"estimate: {self.cases:,} cases × {self.methods} methods, work "
                f"{self.work:.3g} units (about {_duration(self.seconds)}{path}), memory about "
                f"{self.memory_bytes / 1e9:.2g} GB; cost driven by {self.driver}")


@dataclass(frozen=True)
class Limits:
    max_work: float = DEFAULT_MAX_WORK
    max_memory_bytes: float = DEFAULT_MAX_MEMORY_BYTES


def fastest_frequencies_rad_s(
    crane: CraneDefinition, configurations: Sequence[ResolvedConfiguration] | None = None,
) -> NDArray[np.float64]:
    """ω_fast per configuration: the larger of ω2 and the FEM 1.001 model's ω_r (rad/s)."""
    if configurations is None:
        configurations = configurations_of(crane)
    omega2 = np.array([c.omega2_rad_s for c in configurations])
    load = np.array([c.load_kg for c in configurations])
    radius = np.array([c.radius_m for c in configurations])
    length = np.array([c.rope_length_m for c in configurations])
    radii, at = np.unique(radius, return_inverse=True)  # a working range repeats its radii
    inertia = np.array([crane.structure_inertia_at(r) for r in radii.tolist()])[at]
    if np.all(inertia <= 0):
        return omega2
    m2 = np.where(inertia > 0, inertia, np.inf) / radius**2
    omega_r = np.sqrt(GRAVITY_M_S2 / length * (1.0 + load / m2))
    return np.maximum(omega2, omega_r)


@dataclass(frozen=True)
class _PerConfiguration:
    """The sweep's cost per configuration of one dynamic method (one drive)."""

    work: NDArray[np.float64]
    searched: NDArray[np.float64]
    """Coast times searched case by case (continuous search)."""
    listed: int
    periods: NDArray[np.float64]
    omega: NDArray[np.float64]
    window_s: float


def _per_configuration(crane: CraneDefinition, configurations: Sequence[ResolvedConfiguration],
                       continuous: bool) -> _PerConfiguration:
    analysis = crane.analysis
    t_b = list(analysis.coast_times_s)
    t_b_range = max(t_b) - min(t_b)
    longest_cycle = 2 * max(d.acceleration_time_s for d in crane.drives) + max(t_b)
    window_s = max(analysis.duration_s, longest_cycle)
    omega = fastest_frequencies_rad_s(crane, configurations)
    periods = np.maximum(1.0, window_s * omega / (2 * math.pi))
    listed_work = len(t_b) * (LISTED_WORK + LISTED_WORK_PER_PERIOD * periods)
    searched = np.zeros_like(omega)
    if continuous:
        searched = np.clip(GRID_PER_PERIOD * t_b_range * omega / (2 * math.pi), 2.0,
                           GRID_MAX) * REFINE_FACTOR
    work = listed_work + searched * (1.0 + np.log2(periods)) + RECORD_WORK
    return _PerConfiguration(work, searched, len(t_b), periods, omega, window_s)


RUN_SEARCHES = {"stoelzner2020": 4, "stoelzner2020-nmode": 4, "fem1001:1998": 1}
"""t_B searches per case of the built-in methods that search coast times: the vibration
model searches the structure's peak x2, the hoist load's own peak x1, the slewing-ring and
the drive torque (`loadcheck.dynamics.combination`); FEM 1.001 its swing. Another
searching method counts as `RUN_SEARCHES_OTHER`."""
RUN_SEARCHES_OTHER = 4
"""… a method the table does not name (as many as the vibration model: an upper bound)."""
SENSITIVITY_SEARCHES = {"stoelzner2020": 2}
"""Searches per case of the frequency-sensitivity reruns, which ask for the checked
factors alone (`loadcheck.descriptors.Case.checked_factor_limit` = +inf): the vibration
model's x2 and x1, no torque; a method not named searches as in the run."""
APPLIES_WITH_STRUCTURE_MODES = frozenset({"stoelzner2020-nmode"})
"""Methods that search only configurations given by their structure modes (the others do
not apply there and cost a record)."""
COARSE_PER_PERIOD = 4
"""The continuous search's first grid: points per period of the fastest mode over the t_B
range (as `loadcheck.dynamics.coast_time.COARSE_PER_PERIOD`), at most `GRID_MAX` / 4
intervals."""
RUN_ITERATIONS = 3.0
"""Evaluations of the continuous search beyond its first grid (halving near the top,
refinement of the brackets, kinked intervals) per period of the fastest mode over the t_B
range: 10,080 cases of the example's working range (7.8 periods a range on average) took
3,137,046 evaluations for 5 searches a case (the vibration model's 4, FEM 1.001's 1), its
first grids and 3 listed sweeps: 3.03 per period (bench_whole_run.py)."""
RUN_ITERATIONS_COARSE = 0.16
"""The same where the range holds more periods than `GRID_MAX` grid points can follow
(the grid is then coarser than the maxima, and few brackets are found): ω2 = 100 rad/s,
one case, t_B over 0–360 s: 4,856 evaluations a search for 4,001 grid points and 5,730
periods; over 0–3600 s: 12,900 for 57,300 (measured with a 16-per-period grid; an upper
bound of the search that starts at 4 per period)."""
EVALUATION_S = 6.6e-6
"""CPU seconds per exact evaluation of the t_B search on the numpy path, its driver
included, at `EVALUATION_OSCILLATIONS` oscillations in the window: 10,080 cases of the
example's working range, continuous t_B over 0–20 s, a 60 s window (about 30
oscillations): 6.5 µs for the x2, x1 and swing searches, 6.8 µs for the torques (the
compiled path: 4.2 µs), measured at a load of 3.5 on 2 cores."""
COMPILED_EVALUATION_S = 2.2e-6
"""… on the compiled path (`RUN_COMPILED_FROM_EVALUATIONS`, or ``LOADCHECK_SOLVER=compiled``),
where the whole t_B search of a batch runs in one compiled loop
(`loadcheck.dynamics.coast_time_compiled`): CPU of both threads, driver included. The
10,080 cases above (3.14 million evaluations, listed t_B included): 9.4–9.6 s CPU in all,
about 2.5 s of it outside the searches and 1 s numba's start, so some 2.0–2.2 µs per
evaluation (load 4.7–5.3, interleaved with 11.0–11.3 s before the listed rows ran over
the threads and the threads slept between loops); one thread, random vibration-model
cases: 2.3–3.2 µs (``tests/benchmarks/bench_coast_time.py --paths``, load 3.2). The
estimate of that run, 12 s, stays above what it measures."""
COMPILED_START_S = 1.0
"""numba's import and the compiled searches' cache load, once per process (warm cache)."""
RUN_COMPILED_FROM_EVALUATIONS = 1_000_000
"""A run whose t_B searches this estimate puts at this many peak evaluations or more uses
the compiled search throughout (`loadcheck.engine`): from a million evaluations (some 7 s
on the numpy path, under 3 s compiled) it saves far more than numba's warm start of
`COMPILED_START_S`. The bundled example and the demo (about 0.5 million estimated) stay
below it: no numba, no compile."""
EVALUATION_OSCILLATIONS = 30.0
EVALUATION_GROWTH = 0.35
"""An evaluation costs (oscillations / `EVALUATION_OSCILLATIONS`)^0.35 times more over a
longer window (measured, ω2 = 100 rad/s: 72 µs at 5,952 oscillations, 114 µs at 57,519;
the peak search bounds whole stretches of the window at once)."""
SENSITIVITY_RUNS = 4
"""The binding method runs again on every configuration given by ω1, ω2 with each moved
down and up (`loadcheck.plausibility.FREQUENCY_MOVES`)."""
RUN_ROWS_IN_FLIGHT = 131_072
"""Case × t_B rows of the continuous search's first (grid) batch at once at most: the
engine hands out fewer cases than `CHUNK_CASES` when the grid would exceed it
(`run_chunk_cases`), which bounds the search's working memory. Measured on the 10,080
cases (127 grid points a case): 4,096 cases at once, 1.36 GB peak; 1,024, 0.84 GB and
7 % more CPU time."""
ROW_BYTES = 2_000
"""Peak memory per row in flight of the search's grid batch at few oscillations."""
ROW_OSCILLATION_BYTES = 16.0
ROW_OSCILLATION_CAP_BYTES = 1.0e9
"""… and per row and oscillation of the window, bounded (the search works through long
windows in pieces): one case, 4,001 grid points, 5,952 oscillations: 0.5 GB; 57,519:
1.1 GB."""
RING_CASE_BYTES = 450_000
"""Peak memory per case in flight of the ring-torque search (200 explicit configurations ×
1 drive, 800 cases of the frequency sensitivity in one chunk: 0.6 GB)."""


def _frequency_given_share(configurations: Sequence[ResolvedConfiguration]) -> float:
    """The share of configurations given by ω1, ω2 (as
    `loadcheck.plausibility.frequency_given`, which this layer cannot import)."""
    if not configurations:
        return 0.0
    given = sum(1 for c in configurations if c.source == "configurations"
                and "structure_mass_kg" in c.derived and "omega1_rad_s" not in c.derived)
    return given / len(configurations)


@dataclass(frozen=True)
class _RunCost:
    """Per configuration, one t_B search of one drive: CPU seconds, its evaluations, the
    rows it may hold in flight (a grid of `GRID_PER_PERIOD` per period over the range at
    most, or the listed t_B), oscillations of the window."""

    seconds: NDArray[np.float64]
    grid: NDArray[np.float64]
    evaluations: NDArray[np.float64]
    oscillations: NDArray[np.float64]
    omega: NDArray[np.float64]
    window_s: float
    listed: int


def _run_cost(crane: CraneDefinition, configurations: Sequence[ResolvedConfiguration]
              ) -> _RunCost:
    analysis = crane.analysis
    t_b = list(analysis.coast_times_s)
    span = max(t_b) - min(t_b)
    longest_cycle = 2 * max(d.acceleration_time_s for d in crane.drives) + max(t_b)
    window_s = max(analysis.duration_s, longest_cycle)
    omega = fastest_frequencies_rad_s(crane, configurations)
    oscillations = np.maximum(1.0, window_s * omega / (2 * math.pi))
    per_evaluation = EVALUATION_S * np.maximum(
        1.0, oscillations / EVALUATION_OSCILLATIONS) ** EVALUATION_GROWTH
    if analysis.coast_time_search == "continuous":
        periods = span * omega / (2 * math.pi)
        # rows in flight: the points the search may hold, its grid halved to
        # GRID_PER_PERIOD everywhere at most (it halves only near the top)
        grid = np.clip(np.ceil(GRID_PER_PERIOD * periods), 1, GRID_MAX) + 1
        first = np.clip(np.ceil(COARSE_PER_PERIOD * periods), 1, GRID_MAX // 4) + 1
        maxima = np.maximum(1.0, periods)
        coarse = COARSE_PER_PERIOD * maxima > GRID_MAX // 4
        evaluations = first + len(t_b) + maxima * np.where(
            coarse, RUN_ITERATIONS_COARSE, RUN_ITERATIONS)
        seconds = evaluations * per_evaluation
    else:
        grid = np.full_like(omega, float(len(t_b)))
        evaluations = grid.copy()
        seconds = np.asarray(len(t_b) * (LISTED_WORK + LISTED_WORK_PER_PERIOD * oscillations)
                             * SECONDS_PER_WORK, dtype=float)
    return _RunCost(seconds, grid, evaluations, oscillations, omega, window_s, len(t_b))


def _searches(method_id: str, table: dict[str, int] | None = None) -> int:
    """t_B searches per case of a searching method (`RUN_SEARCHES`)."""
    if table is not None and method_id in table:
        return table[method_id]
    return RUN_SEARCHES.get(method_id, RUN_SEARCHES_OTHER)


def run_chunk_cases(crane: CraneDefinition,
                    configurations: Sequence[ResolvedConfiguration] | None = None) -> int:
    """Cases the engine hands a method at once: `CHUNK_CASES`, fewer where the continuous
    t_B search's grid would put more than `RUN_ROWS_IN_FLIGHT` rows in flight (its working
    memory; listed t_B are counted the same way)."""
    if configurations is None:
        configurations = configurations_of(crane)
    if not configurations or not crane.drives:
        return CHUNK_CASES
    rows = float(np.mean(_run_cost(crane, configurations).grid))
    return int(max(64, min(CHUNK_CASES, RUN_ROWS_IN_FLIGHT // max(1.0, rows))))


def estimate(crane: CraneDefinition, method_ids: Sequence[str], *,
             exports: Sequence[str] = (), keep_tables: str = "governing",
             searching: Sequence[str] | None = None) -> Estimate:
    """The work and memory of running `method_ids` on every case of `crane`, with the
    `exports` asked for (``csv``, ``xlsx``) and the per-case tables kept.

    `searching`: the methods among them that search coast times (the dynamic ones,
    `MethodDescriptor.honours("coast_times")`); None counts every method as one (an upper
    bound). The others cost a record per case. The binding method (``design.proof_method``)
    runs again on its configurations given by ω1, ω2 (`SENSITIVITY_RUNS`).
    """
    analysis = crane.analysis
    continuous = analysis.coast_time_search == "continuous"
    configurations = configurations_of(crane)
    cost = _run_cost(crane, configurations)
    drives = len(crane.drives)
    methods = max(1, len(method_ids))
    dynamic = list(method_ids) if searching is None else [m for m in method_ids
                                                          if m in set(searching)]
    cases = len(configurations) * drives
    items = len(crane.masses.items)
    record_items = cases * methods * items  # a force and a design force per item and case
    with_modes = (sum(1 for c in configurations if c.structure_modes) / len(configurations)
                  if configurations else 0.0)
    searches = sum(_searches(m) * (with_modes if m in APPLIES_WITH_STRUCTURE_MODES else 1.0)
                   for m in dynamic)
    proof = crane.design.proof_method
    moved = 0.0  # the sensitivity's cases
    if proof in dynamic and analysis.frequency_uncertainty > 0:
        moved = SENSITIVITY_RUNS * _frequency_given_share(configurations)
        searches += moved * _searches(proof, SENSITIVITY_SEARCHES)
    seconds = float(cost.seconds.sum()) * drives * searches
    evaluations = float(cost.evaluations.sum()) * drives * searches
    compiled = continuous and bool(dynamic) and compiled_run(evaluations)
    if compiled:  # the searches in one compiled loop, numba's start once
        seconds = seconds * (COMPILED_EVALUATION_S / EVALUATION_S) + COMPILED_START_S
    work = (seconds / SECONDS_PER_WORK + cases * methods * RECORD_WORK
            + record_items * ITEM_WORK)
    cells = cases * methods * COLUMNS_PER_METHOD
    work += sum(cells * EXPORT_WORK_PER_CELL[kind] for kind in exports)
    in_flight = min(cases, run_chunk_cases(crane, configurations))
    rows = in_flight * float(np.mean(cost.grid)) if len(configurations) else 0.0
    oscillations = float(np.max(cost.oscillations)) if len(configurations) else 0.0
    search = (rows * ROW_BYTES
              + min(rows * oscillations * ROW_OSCILLATION_BYTES, ROW_OSCILLATION_CAP_BYTES))
    ring_cases = min(max(cases, moved * cases), run_chunk_cases(crane, configurations))
    in_flight_bytes = max(search, ring_cases * RING_CASE_BYTES) if dynamic else 0.0
    tables = cases if keep_tables == "all" else min(cases, 2 * (1 + drives))
    memory = (BASE_BYTES + cases * methods * RECORD_BYTES + record_items * ITEM_BYTES
              + in_flight_bytes
              + in_flight * cost.listed * LISTED_BYTES
              + tables * methods * cost.listed * TABLE_ROW_BYTES
              + sum(cells * EXPORT_BYTES_PER_CELL[kind] for kind in exports))
    worst = int(np.argmax(cost.seconds)) if len(configurations) else 0
    driver = (f"{cases:,} cases ({len(configurations):,} configurations × "
              f"{drives} drives)")
    if items > 50:
        driver += f" × {items:,} mass items"
    if cost.listed > 100:
        driver += f"; {cost.listed:,} listed coast times"
    if exports:
        driver += f"; {cells:,} exported cells ({', '.join(exports)})"
    if len(configurations) and cost.seconds[worst] > 0.5:
        t_b = analysis.coast_times_s
        over = f" (continuous search over {max(t_b) - min(t_b):g} s)" if continuous else ""
        driver += (f"; per case up to {cost.evaluations[worst]:,.0f} coast times "
                   f"searched{over} × {cost.oscillations[worst]:,.0f} oscillations (window "
                   f"{cost.window_s:g} s, ω = {cost.omega[worst]:.3g} rad/s, configuration "
                   f"{configurations[worst].name!r})")
    return Estimate(cases, methods, work, memory, driver, evaluations, compiled)


def compiled_run(evaluations: float) -> bool:
    """Whether a run of this many estimated t_B evaluations takes the compiled path:
    ``LOADCHECK_SOLVER`` where set, else from `RUN_COMPILED_FROM_EVALUATIONS`."""
    from loadcheck.dynamics import solver

    try:
        forced = solver.requested_solver()
    except solver.SolverChoiceError:
        forced = None  # refused where the run starts, with its message
    if forced is not None:
        return forced == "compiled"
    return evaluations >= RUN_COMPILED_FROM_EVALUATIONS


def estimate_tune(crane: CraneDefinition, jerk_times: int, candidates: int,
                  exact_curve: bool = False) -> Estimate:
    """The work and memory of ``loadcheck tune`` with one method.

    `jerk_times`: the (drive, t_j) variants of the grid, the bounded curve's cases
    (`TUNE_CURVE_COMPLETIONS`, `TUNE_CURVE_PROBES`; ``exact_curve``: each variant on every
    configuration) evaluated exactly under the continuous coast-time search
    (`TUNE_BATCH_FACTOR` of the case by case search `estimate` counts); `candidates`:
    the (t_a, t_j) candidates of the acceleration-time search up to `TUNE_SEARCH_SPAN` ×
    each drive's t_a (the search,
    needed only for a drive with no feasible t_j, ends at the first t_a with a feasible
    t_j, which the estimate cannot know), each at `TUNE_CANDIDATE_FACTOR` of one
    configuration's search (most are decided over the target by one evaluation at a
    neighbour's configuration and t_B, the rest at their first configuration in full). A
    search that goes further is not in the
    estimate: ``--time-limit`` bounds its time, and the memory limit is checked after
    every chunk as in a run. The check run with the recommended settings adds one case
    per configuration and drive.
    """
    configurations = configurations_of(crane)
    continuous_cost = _per_configuration(crane, configurations, True)
    continuous = float(continuous_cost.work.sum())
    curve = len(configurations) * jerk_times
    if not exact_curve:
        curve = min(curve, len(configurations) * len(crane.drives) * TUNE_CURVE_COMPLETIONS
                    + jerk_times * TUNE_CURVE_PROBES)
    checked = curve / len(configurations) + len(crane.drives)
    cases = round(len(configurations) * checked) + candidates
    items = len(crane.masses.items)
    work = (continuous * TUNE_BATCH_FACTOR * checked
            + continuous / len(configurations) * TUNE_CANDIDATE_FACTOR * candidates
            + len(configurations) * len(crane.drives) * items * ITEM_WORK)
    in_flight = min(cases, TUNE_CHUNK_CASES)
    share = in_flight / max(1, len(configurations) * checked)
    memory = (BASE_BYTES + len(configurations) * jerk_times * TUNE_RESULT_BYTES
              + float(continuous_cost.searched.sum()) * checked * share
              * SEARCH_BYTES_PER_EVALUATION * TUNE_SEARCH_MEMORY_FACTOR
              + in_flight * len(crane.analysis.coast_times_s) * LISTED_BYTES)
    driver = (f"{len(configurations):,} configurations × {jerk_times:,} jerk times under "
              "the continuous t_B search ("
              + ("every case: --exact-curve" if exact_curve else
                 f"about {curve:,} of those cases for the bounded curve") +
              f"), and up to {candidates:,} candidates of the acceleration-time search")
    return Estimate(cases, 1, work, memory, driver)


def check(found: Estimate, limits: Limits) -> None:
    """Refuse a run over either limit, saying how big it is and how to go on."""
    problems = []
    if found.work > limits.max_work:
        problems.append(
            f"the run would take about {_duration(found.seconds)}: work {found.work:.3g} "
            f"units over the limit {limits.max_work:.3g} (--max-work or {MAX_WORK_ENV})")
    if found.memory_bytes > limits.max_memory_bytes:
        problems.append(
            f"it would need about {found.memory_bytes / 1e9:.3g} GB of memory, over the limit "
            f"{limits.max_memory_bytes / 1e9:.3g} GB (--max-memory or {MAX_MEMORY_ENV})")
    if problems:
        raise LimitError(
            "; ".join(problems) + f". The cost is driven by {found.driver}. Shorten the "
            "duration or the coast-time range, search coast times 'discrete', split the "
            "input, select fewer methods (--method), or raise the limit if the machine can "
            "take it ('inf' for none)")


# -- enforced during the run ------------------------------------------------------------


class _Guard:
    limit_bytes: float = math.inf
    limits: Limits | None = None


_guard = _Guard()


@contextlib.contextmanager
def enforced(limits: Limits) -> Iterator[None]:
    """While the body runs, `check_memory` (called by the engine and the tuning after each
    chunk of cases) stops the run once the process holds more than the memory limit."""
    previous = _guard.limit_bytes
    _guard.limit_bytes = limits.max_memory_bytes
    try:
        yield
    finally:
        _guard.limit_bytes = previous


def resident_bytes() -> float:
    """The memory the process holds now (resident set), or its peak where the current
    value is not available."""
    try:
        with open("/proc/self/statm", "rb") as handle:
            return int(handle.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError, AttributeError):
        pass
    try:
        import resource

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return float(peak if sys.platform == "darwin" else peak * 1024)
    except (ImportError, OSError, ValueError):
        return 0.0


def check_memory() -> None:
    """Stop with the size-limit message when the process holds more than the limit."""
    limit = _guard.limit_bytes
    if math.isinf(limit):
        return
    held = resident_bytes()
    if held > limit:
        raise LimitError(
            f"the run was stopped: it held {held / 1e9:.3g} GB of memory, over the limit "
            f"{limit / 1e9:.3g} GB (--max-memory or {MAX_MEMORY_ENV}); nothing was written. "
            "The estimate was below the limit, so the input is larger than it looks: split "
            "it, select fewer methods (--method), or raise the limit if the machine can "
            "take it ('inf' for none)")


def limits_of(max_work: str | None, max_memory: str | None) -> Limits:
    """The limits from the options, else the environment, else the defaults."""
    work = _number(max_work, "--max-work", MAX_WORK_ENV, DEFAULT_MAX_WORK, bytes_=False)
    memory = _number(max_memory, "--max-memory", MAX_MEMORY_ENV, DEFAULT_MAX_MEMORY_BYTES,
                     bytes_=True)
    return Limits(work, memory)


_SUFFIX = {"": 1.0, "k": 1e3, "m": 1e6, "g": 1e9, "t": 1e12}


def _number(option: str | None, flag: str, env: str, default: float, *, bytes_: bool) -> float:
    raw, name = (option, flag) if option is not None else (os.environ.get(env), env)
    if raw is None or not raw.strip():
        return default
    text = raw.strip().lower()
    if text in {"inf", "infinity", "none"}:
        return math.inf
    match = re.fullmatch(r"([0-9.]+(?:e[+-]?[0-9]+)?)\s*([kmgt]?)b?", text)
    value = float("nan")
    if match:
        try:
            value = float(match.group(1)) * _SUFFIX[match.group(2)]
        except ValueError:
            pass
    if not value > 0:
        example = "8G or 8e9" if bytes_ else "1e7"
        raise UsageError(f"{name} = {raw!r}: give a number greater than 0 (e.g. {example}) "
                         "or 'inf' for no limit")
    return value


def _duration(seconds: float) -> str:
    if seconds < 1:
        return "under a second"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"
