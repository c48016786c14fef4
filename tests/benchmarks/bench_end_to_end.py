"""Issue 23's end-to-end target: the marginal cost of one evaluation of `stoelzner2020`
through the CLI against scipy's solve_ivp on the same cases, in one run.

    python tests/benchmarks/bench_end_to_end.py [--small 100] [--large 600] [--drives 5]
        [--repeat 2] [--solver numpy|compiled] [--ivp-cases 30]

Two ``loadcheck run --method stoelzner2020 --json`` processes on random charts drawn as
`bench_results.crane` draws them (seed 7; the bigger chart holds the smaller one's
configurations first), differing only in the number of configurations. The marginal cost
is the difference in time over the difference in exact peak evaluations the runs report
(``methods[].peak_search``: every case × t_B the search evaluated, the hoist load's own
peak included); everything else the method does per case (the ring torque, the checks,
the records, the JSON) is in the difference too, so the figure is conservative. Both the
child's CPU time (user + system: the machine may be shared) and its wall time are given,
the least of `--repeat` runs each. The t_B search is the default (continuous over
0–20 s); ``--discrete`` searches the 11 listed t_B instead.

The reference is `bench_dynamics.integrated_factors`: solve_ivp (DOP853, rtol 1e-10,
atol 1e-14) on eq. 3 of one case at one t_B, restarted at every corner of the
rectangular profile, t_max by the events ẋ2 = 0 — one evaluation, the same quantity.
Timed as CPU time in this process on `--ivp-cases` cases of the same chart at t_B drawn
from 0–20 s. Nothing is asserted; not collected by pytest.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
_ENVIRONMENT = dict(os.environ)
from bench_dynamics import integrated_factors  # noqa: E402
from bench_results import crane  # noqa: E402
from bench_whole_run import MEASURE  # noqa: E402

os.environ.clear()  # bench_dynamics pins BLAS threads for itself, not for the CLI runs here
os.environ.update(_ENVIRONMENT)

METHOD = "stoelzner2020"


def chart(configurations: int, drives: int, discrete: bool, drawn: int) -> dict:
    """The first `configurations` of a chart of `drawn` random configurations (so that
    the charts differ in their number of configurations only)."""
    data = crane(drawn, drives, seed=7)
    data["configurations"] = data["configurations"][:configurations]
    data["analysis"]["duration_s"] = 60.0
    if discrete:
        data["analysis"]["coast_time_search"] = "discrete"
    return data


def run(path: Path, out: Path, solver: str) -> tuple[float, float, int]:
    """(CPU seconds, wall seconds, peak-search evaluations) of one CLI process."""
    command = [sys.executable, "-c", MEASURE, "run", str(path), "--method", METHOD,
               "--json", str(out), "--quiet", "--max-work", "inf", "--max-memory", "inf"]
    env = dict(os.environ, LOADCHECK_SOLVER=solver, SOURCE_DATE_EPOCH="0")
    done = subprocess.run(command, capture_output=True, text=True, check=False, env=env)
    line = next((x for x in done.stderr.splitlines() if x.startswith("BENCH ")), None)
    if line is None:
        raise SystemExit(f"loadcheck run failed:\n{done.stderr[-3000:]}")
    _, _code, wall, cpu, _rss = line.split()
    summary = json.loads(out.read_text(encoding="utf-8"))
    (method,) = summary["methods"]
    return float(cpu), float(wall), sum(method["peak_search"].values())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--small", type=int, default=100)
    parser.add_argument("--large", type=int, default=600)
    parser.add_argument("--drives", type=int, default=5)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--solver", choices=("numpy", "compiled"), default="numpy")
    parser.add_argument("--ivp-cases", type=int, default=30)
    parser.add_argument("--discrete", action="store_true")
    args = parser.parse_args()
    print(f"loadcheck end to end against solve_ivp; Python {platform.python_version()}, "
          f"{os.cpu_count()} CPUs, load average "
          f"{' '.join(f'{x:.1f}' for x in os.getloadavg())}; solver path {args.solver}; "
          f"t_B {'listed (discrete)' if args.discrete else 'continuous'}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        got = {}
        for n in (args.small, args.large):
            path = folder / f"chart-{n}.json"
            path.write_text(json.dumps(chart(n, args.drives, args.discrete,
                                                    args.large)), encoding="utf-8")
            runs = [run(path, folder / f"out-{n}.json", args.solver) for _ in range(args.repeat)]
            cpu, wall = min(r[0] for r in runs), min(r[1] for r in runs)
            got[n] = (cpu, wall, runs[0][2])
            print(f"  {n} configurations × {args.drives} drives: CPU {cpu:.2f} s, wall "
                  f"{wall:.2f} s, {runs[0][2]:,} peak evaluations")
    evaluations = got[args.large][2] - got[args.small][2]
    marginal_cpu = (got[args.large][0] - got[args.small][0]) / evaluations
    marginal_wall = (got[args.large][1] - got[args.small][1]) / evaluations
    print(f"  marginal per evaluation: CPU {marginal_cpu * 1e6:.2f} µs, wall "
          f"{marginal_wall * 1e6:.2f} µs")

    data = chart(args.ivp_cases, args.drives, args.discrete, args.large)
    rng = np.random.default_rng(11)
    drives = data["drives"]
    times = []
    for k, c in enumerate(data["configurations"]):
        d = drives[k % len(drives)]
        case = {key: np.array([v]) for key, v in (*c.items(), *d.items())
                if isinstance(v, float)}
        case["coast_time_s"] = np.array([float(rng.uniform(0.0, 20.0))])
        start = time.process_time()
        integrated_factors(case, 0, 60.0)
        times.append(time.process_time() - start)
    ivp = float(np.median(times))
    print(f"  solve_ivp (DOP853, rtol 1e-10, events ẋ2 = 0), one case at one t_B over 60 s: "
          f"median CPU {ivp * 1e3:.1f} ms of {len(times)}")
    print(f"  ratio: CPU {ivp / marginal_cpu:,.0f}×, wall "
          f"{ivp / marginal_wall if marginal_wall > 0 else math.inf:,.0f}× "
          "(target ≥ 10,000×)")


if __name__ == "__main__":
    main()
