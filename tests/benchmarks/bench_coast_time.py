"""Benchmark of the continuous coast-time search (issue 23): evaluations and CPU time per
case, the search that stops early against the whole 16-per-period grid it replaced
(`tests/loadcheck/dynamics/coast_time_reference.py`), on the same random vibration-model
cases (t_B in [0, 20] s, 60 s window), on the path ``LOADCHECK_SOLVER`` chooses.

    python tests/benchmarks/bench_coast_time.py [--cases N] [--only whole|early]
    python tests/benchmarks/bench_coast_time.py --paths [--cases N] [--repeats R]

``--only``: one of the two searches alone, nothing printed (a whole process to time from
outside, e.g. with /usr/bin/time).

``--paths``: the same search on three paths, interleaved ``--repeats`` times, CPU µs per
evaluation and the wall time: the numpy driver with the numpy peak search (the
reference), the numpy driver with the compiled peak search per batch of rows (the
compiled path before the whole-batch loop), and the whole batch in one compiled loop
(`loadcheck.dynamics.coast_time_compiled`; its threads from
`coast_time_compiled.PARALLEL_FROM_CASES` cases, CPU of all threads counted).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from loadcheck.dynamics import modal_system  # noqa: E402
from loadcheck.dynamics.coast_time import worst_coast_time  # noqa: E402
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, identify  # noqa: E402
from tests.loadcheck.dynamics.coast_time_reference import grid_search  # noqa: E402
from tests.loadcheck.dynamics.conftest import random_vibration_model  # noqa: E402


def _old_compiled(arguments: tuple) -> int:
    """The numpy driver with the compiled peak search per batch of rows: evaluations."""
    from loadcheck.dynamics.coast_time import coast_time_problem, largest_over_coast_time

    _n, low, high, periods, problem = coast_time_problem(*arguments)

    def evaluate(case, coast):
        peak, value, slope = problem(case, coast)
        return value, slope, (peak.t_max, peak.q, peak.value)

    return largest_over_coast_time(evaluate, low, high, periods).evaluations


def paths(n: int, repeats: int) -> None:
    """``--paths`` (module docstring)."""
    import os

    print(f"load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}; {n} cases each")
    print(f"{'cases':<28}{'numpy':>16}{'numpy driver + kernel':>24}{'compiled loop':>18}"
          "   (CPU µs per evaluation, wall s)")
    for profile, zeta, dof in (("rectangular", 0.0, STRUCTURE), ("jerk_limited", 0.0, LOAD),
                               ("rectangular", 0.04, STRUCTURE)):
        rng = np.random.default_rng(5 + len(profile) + int(100 * zeta) + dof)
        cases = [random_vibration_model(rng) for _ in range(n)]
        get = lambda k, cases=cases: np.array([c[k] for c in cases])  # noqa: E731
        p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                     get("omega2_rad_s"))
        system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
        jerk = get("jerk_time_s") if profile == "jerk_limited" else None
        arguments = (system, p.load_vector(get("radius_m")), profile, get("speed_rad_s"),
                     get("acceleration_rad_s2"), jerk, 0.0, 20.0, dof, 60.0)
        os.environ["LOADCHECK_SOLVER"] = "compiled"
        worst_coast_time(*arguments)  # numba's start and cache load, outside the timing
        _old_compiled(arguments)
        figures: dict[str, list[str]] = {"numpy": [], "kernel": [], "loop": []}
        for _ in range(repeats):
            for name in figures:
                os.environ["LOADCHECK_SOLVER"] = "numpy" if name == "numpy" else "compiled"
                wall, cpu = time.perf_counter(), time.process_time()
                count = (_old_compiled(arguments) if name == "kernel"
                         else worst_coast_time(*arguments).evaluations)
                cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
                figures[name].append(f"{cpu / count * 1e6:.2f}/{wall:.2f}")
        label = f"{profile} ζ={zeta} {'x2' if dof == STRUCTURE else 'x1'}"
        print(f"{label:<28}" + " | ".join(f"{'  '.join(v):>{w}}" for v, w in
                                          zip(figures.values(), (16, 22, 18), strict=True)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100)
    parser.add_argument("--only", choices=("whole", "early"))
    parser.add_argument("--paths", action="store_true")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    n = args.cases
    if args.paths:
        paths(n, args.repeats)
        return
    if args.only is None:
        print(f"{'cases':<28}{'evaluations/case':>22}{'ms/case (CPU)':>20}{'largest diff':>14}")
    for profile, zeta, dof in (("rectangular", 0.0, STRUCTURE), ("jerk_limited", 0.0, STRUCTURE),
                               ("rectangular", 0.05, STRUCTURE), ("rectangular", 0.0, LOAD),
                               ("jerk_limited", 0.03, LOAD)):
        rng = np.random.default_rng(11 + len(profile) + int(100 * zeta) + dof)
        cases = [random_vibration_model(rng) for _ in range(n)]
        get = lambda k, cases=cases: np.array([c[k] for c in cases])  # noqa: E731
        p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                     get("omega2_rad_s"))
        system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
        jerk = get("jerk_time_s") if profile == "jerk_limited" else None
        arguments = (system, p.load_vector(get("radius_m")), profile, get("speed_rad_s"),
                     get("acceleration_rad_s2"), jerk, 0.0, 20.0, dof, 60.0)
        if args.only:
            (grid_search if args.only == "whole" else worst_coast_time)(*arguments)
            continue
        start = time.process_time()
        whole = grid_search(*arguments)
        before = time.process_time() - start
        start = time.process_time()
        found = worst_coast_time(*arguments)
        after = time.process_time() - start
        diff = np.max(np.abs(np.abs(found.peak.value) / np.abs(whole.peak.value) - 1))
        name = f"{profile} ζ={zeta} {'x2' if dof == STRUCTURE else 'x1'}"
        print(f"{name:<28}{whole.evaluations / n:>10.1f} → {found.evaluations / n:>7.1f}"
              f"{before / n * 1e3:>10.2f} → {after / n * 1e3:>6.2f}{diff:>14.1e}")


if __name__ == "__main__":
    main()
