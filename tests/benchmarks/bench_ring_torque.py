"""Benchmark of the slewing-ring and drive torque peaks (`loadcheck.dynamics.combination`).

    python tests/benchmarks/bench_ring_torque.py [--continuous]

On the example crane's cases (every configuration × drive, 11 listed t_B): the CPU time
of ``stoelzner2020``'s whole evaluation and of its two torque sweeps (`ring_torques`:
T_ring and T_ring + J_drive·φ̈, each over time and t_B) beside the x2 sweep alone.
``--continuous``: the same with ``analysis.coast_time_search = 'continuous'``.
CPU time best-of-3 of this process on one thread (BLAS threads pinned to 1 below).
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import time  # noqa: E402

from loadcheck.plugins import stoelzner2020 as vm  # noqa: E402

from loadcheck.configurations import configurations_of  # noqa: E402
from loadcheck.descriptors import Case  # noqa: E402
from loadcheck.testing import example_input  # noqa: E402


def best_of(work, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        start = time.process_time()
        work()
        times.append(time.process_time() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--continuous", action="store_true")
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
    whole = best_of(lambda: vm.evaluate_cases(cases))
    x2 = best_of(lambda: vm.vibration_model_sweeps(cases))
    torques = best_of(lambda: vm.ring_torques(cases, parameters, sweeps.window_s))
    search = crane.analysis.coast_time_search
    print(f"{len(cases)} cases × {len(crane.analysis.coast_times_s)} listed t_B ({search}):")
    print(f"  stoelzner2020 evaluate_cases   {whole:7.2f} s")
    print(f"  x2 sweep alone                 {x2:7.2f} s")
    print(f"  ring + drive torque sweeps     {torques:7.2f} s "
          f"({torques / len(cases) * 1e3:.2f} ms per case)")


if __name__ == "__main__":
    main()
