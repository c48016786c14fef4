"""Benchmark of the compiled peak search against the numpy path (issue 23).

    python tests/benchmarks/bench_solver.py [--quick] [--rounds N] [--search-only]

1. µs per evaluation of the search alone (`peak_abs`'s search step on the same
   `Coordinate`s), numpy path and compiled (one thread: CPU; the parallel kernel on
   2 threads against the serial one on the whole batch: wall, its first call compiles
   it), rectangular, jerk-limited and damped random vibration-model cases over the 60 s
   window; CPU time, the numpy
   path on batches of `BATCH` cases, the compiled search on slices of `SLICE` of them,
   the best of n per call with the calls taking turns, in several rounds, each line with
   the machine's load; the compiled path's grid points per evaluation and those its block
   bounds left to evaluate.
2. What starting the compiled path costs a process: importing numba and loading the
   cached machine code (warm cache), and the first compile (an empty cache folder),
   each in a fresh process; from these and (1) the break-even number of evaluations,
   the basis of `loadcheck.dynamics.solver.COMPILED_FROM_EVALUATIONS`.
Whole-process comparisons (tune on the example) are timed from outside the process.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from loadcheck.dynamics import modal_system, slewing_acceleration
from loadcheck.dynamics.closed_form import modal_segments
from loadcheck.dynamics.peaks import compiled
from loadcheck.dynamics.peaks.coordinate import Coordinate
from loadcheck.dynamics.peaks.search import _numpy_search
from loadcheck.dynamics.vibration_model import STRUCTURE, identify

ROOT = Path(__file__).resolve().parents[2]


def cases(rng: np.random.Generator, n: int, profile: str, zeta: float) -> Coordinate:
    rope = rng.uniform(0.7, 46.0, n)
    pendulum = np.sqrt(9.81 / rope)
    speed, acceleration = rng.uniform(0.01, 0.045, n), rng.uniform(0.0012, 0.004, n)
    p = identify(rng.uniform(1000.0, 12000.0, n), rope, pendulum * rng.uniform(0.3, 0.95, n),
                 np.maximum(pendulum * rng.uniform(1.05, 3.0, n), rng.uniform(1, 4.5, n)))
    jerk = rng.uniform(0.05, 0.5, n) * speed / acceleration if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, speed, acceleration, rng.uniform(0.0, 20.0, n), jerk)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    table = modal_segments(system, p.load_vector(rng.uniform(10.0, 75.0, n)), s)
    return Coordinate.of(table, STRUCTURE, np.full(n, 60.0))


def load() -> str:
    """The machine's load average (1 min), to print beside every figure."""
    return f"load {os.getloadavg()[0]:.1f}"


BATCH = 8000
"""Cases per timed call of the numpy path: its cost per evaluation falls with the batch
(its per-call work is shared; with 1,000 cases it is ~40 % higher than with 8,000)."""

SLICE = 1000
"""Cases per timed call of the compiled search (the same cases, in slices): its cost per
evaluation does not depend on the batch, but a call of a few ms fits in a time slice of
the scheduler, so that on a busy machine the best of a few repeats is one that other
processes did not interrupt (a longer call resumes on caches they have emptied)."""


def subset(row: Coordinate, part: slice) -> Coordinate:
    """Cases ``part`` as a `Coordinate` of their own, its arrays in C order as
    `Coordinate.of` makes them (a view would be copied by every search call)."""
    c = np.ascontiguousarray
    return Coordinate(t_start=c(row.t_start[:, part]), length=c(row.length[:, part]),
                      poly=c(row.poly[:, :, part]), osc=c(row.osc[:, :, part]),
                      lam=c(row.lam[:, part]), undamped=row.undamped, degree=row.degree)


def interleaved_best(calls, repeats: int) -> list[float]:
    """CPU seconds of each call, the best of ``repeats``, the calls taking turns (so that
    a busy spell of the machine hits all of them alike)."""
    best = [np.inf] * len(calls)
    for _ in range(repeats):
        for k, call in enumerate(calls):
            start = time.process_time()
            call()
            best[k] = min(best[k], time.process_time() - start)
    return best


def per_evaluation(n: int, repeats: int, rounds: int) -> dict[str, float]:
    import numba

    rng = np.random.default_rng(23)
    window = np.full(BATCH, 60.0)
    source = np.zeros(BATCH, dtype=np.intp)
    compiled.earliest_top_crest(cases(rng, 16, "rectangular", 0.0), np.full(16, 60.0))
    n_batches = max(n // BATCH, 1)
    profiles = [(name, [cases(rng, BATCH, profile, zeta) for _ in range(n_batches)])
                for name, profile, zeta in (
                    ("rectangular", "rectangular", 0.0), ("jerk-limited", "jerk_limited", 0.0),
                    ("damped ζ = 0.05", "rectangular", 0.05))]
    n = n_batches * BATCH
    parts = [slice(start, start + SLICE) for start in range(0, BATCH, SLICE)]
    print(f"1. µs per evaluation, {n} cases per profile, CPU: the numpy path on batches of "
          f"{BATCH}, the compiled search on slices of {SLICE} of them, the best of {repeats} "
          f"per call, the calls taking turns; {rounds} rounds; wall 1, wall 2: the whole "
          "batch at once, wall time, the serial kernel and the parallel one on 2 threads "
          "taking turns, best of the repeats (the machine's other work competes for the "
          "threads: see the load)")
    print(f"{'round':<7}{'cases':<18}{'numpy':>8}{'compiled':>12}{'wall 1':>8}{'wall 2':>8}"
          f"{'ratio':>9}{'grid points':>13}{'evaluated':>11}   load")
    numpy_mean = []
    ratios: dict[str, list[float]] = {name: [] for name, _ in profiles}
    parallel_from = compiled.PARALLEL_FROM_CASES
    again = compiled.searched_again()
    for r in range(rounds):
        for name, batches in profiles:
            reference = one = wall = serial_wall = 0.0
            numba.set_num_threads(1)
            before = compiled.grid_points()
            for row in batches:
                slices = [(subset(row, part), window[part]) for part in parts]
                times = interleaved_best(
                    [lambda row=row: _numpy_search(row, window, source)]
                    + [lambda piece=piece, w=w: compiled.earliest_top_crest(piece, w)
                       for piece, w in slices], repeats)
                reference += times[0]
                one += sum(times[1:])
            after = compiled.grid_points()
            points, evaluated = ((b - a) / (n * repeats)
                                 for a, b in zip(before, after, strict=True))
            threads = min(2, numba.config.NUMBA_NUM_THREADS)
            for row in batches:  # the whole batch, wall: serial and parallel taking turns
                best = [np.inf, np.inf]
                for _ in range(repeats):
                    for k, (from_cases, n_threads) in enumerate(((n + 1, 1), (0, threads))):
                        compiled.PARALLEL_FROM_CASES = from_cases
                        numba.set_num_threads(n_threads)
                        start = time.perf_counter()
                        compiled.earliest_top_crest(row, window)
                        best[k] = min(best[k], time.perf_counter() - start)
                serial_wall += best[0]
                wall += best[1]
            compiled.PARALLEL_FROM_CASES = parallel_from
            us = 1e6 / n
            ratios[name].append(reference / one)
            print(f"{r + 1:<7}{name:<18}{reference * us:>8.2f}{one * us:>12.2f}"
                  f"{serial_wall * us:>8.2f}{wall * us:>8.2f}{reference / one:>9.2f}"
                  f"{points:>13.1f}{evaluated:>11.1f}   {load()}")
            numpy_mean.append((reference - one) / n)
    print("   ratio numpy / compiled (1 thread), lowest and median of the rounds: " + "; ".join(
        f"{name} {min(v):.2f}, {float(np.median(v)):.2f}" for name, v in ratios.items()))
    print(f"   cases searched again with more room: {compiled.searched_again() - again}")
    return {"saved_s_per_evaluation": float(np.mean(numpy_mean))}


START = ("import time; t = time.perf_counter(); import numpy as np; "
         "from loadcheck.dynamics.peaks import compiled; from loadcheck.dynamics.peaks."
         "coordinate import Coordinate; t0 = time.perf_counter(); k = compiled._kernel(); "
         "k.search_batch(np.zeros((1, 1)), np.ones((1, 1)), np.zeros((4, 1, 1)), "
         "np.zeros((2, 1, 1), complex), np.array([[1j], [2j]]), np.ones(1), True, 0, False, "
         "0, 1, np.zeros(1, np.int64), np.zeros(1), np.zeros(3, np.int64)); "
         "print(time.perf_counter() - t0)")


def start_cost(cache: str | None) -> float:
    env = {**os.environ}
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    done = subprocess.run([sys.executable, "-c", START], capture_output=True, text=True,
                          check=True, env=env, cwd=ROOT)
    return float(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--search-only", action="store_true",
                        help="(1) only, without the start costs in fresh processes")
    args = parser.parse_args()
    n, repeats = (2000, 3) if args.quick else (8000, 5)
    saved = per_evaluation(n, repeats, args.rounds)["saved_s_per_evaluation"]
    if args.search_only:
        return
    warm = sorted(start_cost(None) for _ in range(3))[1]
    with tempfile.TemporaryDirectory() as empty:
        first = start_cost(empty)
    print("2. starting the compiled path in a fresh process")
    print(f"   numba imported and the cached code loaded (warm cache, median of 3): "
          f"{warm:.2f} s ({load()})")
    print(f"   first compile (empty cache folder): {first:.1f} s ({load()})")
    print(f"   break-even: {warm / saved:,.0f} evaluations "
          f"(warm start / numpy − compiled per evaluation)")


if __name__ == "__main__":
    main()
