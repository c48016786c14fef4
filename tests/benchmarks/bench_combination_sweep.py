"""Benchmark of the ring-torque and drive-torque sweeps over t_B (`combination_sweep`).

    python tests/benchmarks/bench_combination_sweep.py [--repeat 3] [--save F.npz]
                                                       [--compare F.npz]

On the example crane's cases with the continuous t_B search (every configuration × drive,
the range between the listed t_B): the evaluations of max_t |T(t; t_B)| per case (rows
handed to `largest_combination`, the listed t_B included) and the CPU time per case of
`stoelzner2020`'s two torque sweeps (`ring_torques`), best of ``--repeat``, on the path
``LOADCHECK_SOLVER`` chooses. ``--save`` writes the values, t_B and times found;
``--compare`` reads such a file (e.g. written by an older commit) and prints how far the
values found now lie from it, relative, higher and lower apart. BLAS threads pinned to 1.
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from loadcheck.plugins import stoelzner2020 as vm  # noqa: E402

from loadcheck.configurations import configurations_of  # noqa: E402
from loadcheck.descriptors import Case  # noqa: E402
from loadcheck.dynamics import combination  # noqa: E402
from loadcheck.testing import example_input  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--save")
    parser.add_argument("--compare")
    args = parser.parse_args()
    crane = example_input().crane
    analysis = crane.analysis.model_copy(update={"coast_time_search": "continuous"})
    crane = crane.model_copy(update={"analysis": analysis})
    configurations = [c for c in configurations_of(crane) if not c.structure_modes]
    cases = [Case(crane, c, d) for c in configurations for d in crane.drives]
    parameters = vm.case_parameters([c.configuration for c in cases])
    window = vm.vibration_model_sweeps(cases)[1].window_s

    evaluations = 0
    original = combination.largest_combination

    def counted(system, load, excitation, *rest):
        nonlocal evaluations
        evaluations += excitation.n_cases
        return original(system, load, excitation, *rest)

    combination.largest_combination = counted
    times = []
    for _ in range(args.repeat):
        evaluations = 0
        start = time.process_time()
        found, _warnings = vm.ring_torques(cases, parameters, window)
        times.append(time.process_time() - start)
    combination.largest_combination = original
    n = len(cases)
    print(f"{n} cases, continuous t_B, ring + drive torque sweeps "
          f"(load {os.getloadavg()[0]:.1f}):")
    print(f"  evaluations per case and sweep  {evaluations / (2 * n):8.1f}")
    print(f"  CPU per case (both sweeps)      {min(times) / n * 1e3:8.2f} ms "
          f"(best of {args.repeat}; all {', '.join(f'{t:.2f}' for t in times)} s)")
    if args.save:
        np.savez(args.save, **found)
    if args.compare:
        before = np.load(args.compare)
        for name in ("slewing_ring_torque_nm", "drive_torque_nm"):
            now, then = np.abs(found[name]), np.abs(before[name])
            ratio = now / then - 1
            print(f"  {name}: higher {np.count_nonzero(ratio > 1e-10)} (up to "
                  f"{max(ratio.max(), 0):.2e}), lower {np.count_nonzero(ratio < -1e-10)} "
                  f"(down to {min(ratio.min(), 0):.2e}), largest |diff| "
                  f"{np.abs(ratio).max():.2e}")


if __name__ == "__main__":
    main()
