"""Benchmark of the slewing-ring and drive torque peaks (`loadcheck.dynamics.combination`).

    python tests/benchmarks/bench_ring_torque.py [--continuous] [--solver numpy|compiled]

On the example crane's cases (every configuration × drive, 11 listed t_B): the CPU time
of ``stoelzner2020``'s whole evaluation and of its two torque sweeps (`ring_torques`:
T_ring and T_ring + J_drive·φ̈, each over time and t_B) beside the x2 sweep alone, per
solver path (``LOADCHECK_SOLVER`` set in turn, both by default). Then the rows: every
`largest_combination` row the torque sweeps search is counted (µs per row of the whole
sweep), and the largest batch the sweeps hand to it (the continuous search's t_B grid) is
searched alone (µs per row of `largest_combination` itself). ``--continuous``: the same
with ``analysis.coast_time_search = 'continuous'``. CPU time best-of-3 of this process on
one thread (BLAS and numba threads pinned to 1 below); the compiled path is warmed first
(numba's start and cache load are not in its figures).
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
              "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import time  # noqa: E402

from loadcheck.plugins import stoelzner2020 as vm  # noqa: E402

from loadcheck.configurations import configurations_of  # noqa: E402
from loadcheck.descriptors import Case  # noqa: E402
from loadcheck.dynamics import combination  # noqa: E402
from loadcheck.dynamics.solver import SOLVER_ENV  # noqa: E402
from loadcheck.testing import example_input  # noqa: E402


def best_of(work, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        start = time.process_time()
        work()
        times.append(time.process_time() - start)
    return min(times)


class Rows:
    """Counts the rows `combination_sweep` hands to `largest_combination` and keeps the
    arguments of its largest call."""

    def __init__(self) -> None:
        self.original = combination.largest_combination
        self.rows = 0
        self.largest: tuple = ()

    def __call__(self, system, load, excitation, weights, excitation_weight, t_end):
        n = max(system.n_cases, excitation.n_cases)
        self.rows += n
        if not self.largest or n > self.largest[2].n_cases:
            self.largest = (system, load, excitation, weights, excitation_weight, t_end)
        return self.original(system, load, excitation, weights, excitation_weight, t_end)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--continuous", action="store_true")
    parser.add_argument("--solver", choices=("numpy", "compiled"), action="append")
    args = parser.parse_args()
    crane = example_input().crane
    if args.continuous:
        analysis = crane.analysis.model_copy(update={"coast_time_search": "continuous"})
        crane = crane.model_copy(update={"analysis": analysis})
    configurations = [c for c in configurations_of(crane) if c.structure_modes is None
                      or not c.structure_modes]
    cases = [Case(crane, c, d) for c in configurations for d in crane.drives]
    parameters = vm.case_parameters([c.configuration for c in cases])
    sweeps = vm.vibration_model_sweeps(cases)[1]
    search = crane.analysis.coast_time_search
    print(f"{len(cases)} cases × {len(crane.analysis.coast_times_s)} listed t_B ({search}):")

    rows = Rows()
    combination.largest_combination = rows
    vm.ring_torques(cases, parameters, sweeps.window_s)
    combination.largest_combination = rows.original
    n_rows, batch = rows.rows, rows.largest
    n_batch = batch[2].n_cases

    for solver in args.solver or ("numpy", "compiled"):
        os.environ[SOLVER_ENV] = solver
        if solver == "compiled":  # numba's start and cache load, outside the figures
            combination.largest_combination(*(_first(a) for a in batch))
        whole = best_of(lambda: vm.evaluate_cases(cases))
        x2 = best_of(lambda: vm.vibration_model_sweeps(cases))
        torques = best_of(lambda: vm.ring_torques(cases, parameters, sweeps.window_s))
        alone = best_of(lambda: combination.largest_combination(*batch))
        print(f" {solver}:")
        print(f"  stoelzner2020 evaluate_cases   {whole:7.2f} s")
        print(f"  x2 sweep alone                 {x2:7.2f} s")
        print(f"  ring + drive torque sweeps     {torques:7.2f} s "
              f"({torques / len(cases) * 1e3:.2f} ms per case, {n_rows} rows: "
              f"{torques / n_rows * 1e6:.1f} µs per row)")
        print(f"  largest_combination alone     {alone:7.3f} s "
              f"({n_batch} rows of the largest batch: {alone / n_batch * 1e6:.1f} µs per row)")


def _first(argument):
    """The first case of a batched argument (a warm-up of the compiled path)."""
    import numpy as np

    if not isinstance(argument, np.ndarray) and hasattr(argument, "take"):
        return argument.take(np.zeros(1, dtype=np.intp))  # a system, an excitation
    array = np.asarray(argument)
    return array[:1] if array.ndim else array


if __name__ == "__main__":
    main()
