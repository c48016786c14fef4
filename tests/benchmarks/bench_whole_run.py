"""The whole-run targets of issues 20 and 23: 10,000 configuration × drive cases of a
working range, every built-in method, continuous t_B (the default), through the CLI.

    python tests/benchmarks/bench_whole_run.py [--radii 36] [--fractions 4] [--ropes 10]
        [--solver numpy|compiled|both] [--csv] [--keep DIR] [--profile] [--profile-dump FILE]

The bundled example crane (its seven drives, its t_B range 0–20 s, its 60 s window) with
its explicit configurations removed, its ``coast_time_search`` removed (the default,
continuous) and a working range of `--radii` radii from 5 to 75 m × `--fractions` load
fractions × `--ropes` rope lengths from 0.7 to 46 m: by default 36 × 4 × 10 = 1,440
configurations × 7 drives = 10,080 cases. ``loadcheck run --json`` with both limits lifted
(``--max-work inf --max-memory inf``), one fresh process per solver path: wall time, CPU
time of the child, peak resident memory of the child (``ru_maxrss`` of a fresh
interpreter per run), the budget's estimate (`loadcheck.budget.estimate`) beside it, and
the evaluations of each method's peak search (``methods[].peak_search``).

``--profile`` runs the same input once more in this process under cProfile (the path
``--profile-solver`` names, numpy unless told; compiled: after a warm-up call, so numba's
start is not in it) and prints where the time goes: the peak search against the rest.
Nothing is asserted; not collected by pytest.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import os
import platform
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]

MEASURE = """
import resource, sys, time
from loadcheck.cli import main
start = time.perf_counter()
code = main(sys.argv[1:])
wall = time.perf_counter() - start
usage = resource.getrusage(resource.RUSAGE_SELF)
print("BENCH", code, wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024,
      file=sys.stderr)
"""


def working_range_input(folder: Path, radii: int, fractions: int, ropes: int) -> Path:
    """The example crane with a working range of radii × fractions × rope lengths only,
    continuous t_B (the default)."""
    data = json.loads((REPO / "templates" / "example-crane.json").read_text(encoding="utf-8"))
    block = data["working_range"]
    block["radii_m"] = [round(float(r), 3) for r in np.linspace(5.0, 75.0, radii)]
    block["load_fractions"] = [round(float(f), 4)
                               for f in np.linspace(1.0, 0.25, fractions)][::-1]
    block["rope_lengths_m"] = [round(float(r), 3) for r in np.geomspace(0.7, 46.0, ropes)]
    data["configurations"] = []
    data["analysis"].pop("coast_time_search", None)
    path = folder / f"range-{radii}x{fractions}x{ropes}.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def estimate(source: Path, exports: tuple[str, ...]) -> str:
    from loadcheck.budget import estimate as budget_estimate
    from loadcheck.crane import CraneDefinition
    from loadcheck.engine import searching_methods, select_methods
    from loadcheck.plugin_manager import load_plugins

    crane = CraneDefinition.model_validate_json(source.read_text(encoding="utf-8"))
    selected = select_methods(load_plugins())
    return budget_estimate(crane, [r.descriptor.id for r in selected], exports=exports,
                           searching=searching_methods(selected)).describe()


def run_cli(source: Path, out: Path, solver: str, csv: Path | None) -> dict:
    """One fresh ``loadcheck run`` process: exit code, wall, CPU, peak RSS."""
    command = [sys.executable, "-c", MEASURE, "run", str(source), "--json", str(out),
               "--quiet", "--max-work", "inf", "--max-memory", "inf"]
    if csv is not None:
        command += ["--csv", str(csv)]
    env = dict(os.environ, LOADCHECK_SOLVER=solver, SOURCE_DATE_EPOCH="0")
    done = subprocess.run(command, capture_output=True, text=True, check=False, env=env)
    line = next((x for x in done.stderr.splitlines() if x.startswith("BENCH ")), None)
    if line is None:
        raise SystemExit(f"loadcheck run failed:\n{done.stderr[-3000:]}")
    _, code, wall, cpu, rss = line.split()
    return {"code": int(code), "wall": float(wall), "cpu": float(cpu), "rss": int(rss)}


def profile(source: Path, out: Path, top: int, solver: str = "numpy",
            dump: Path | None = None) -> None:
    from loadcheck.cli import main as cli_main

    os.environ["LOADCHECK_SOLVER"] = solver
    if solver == "compiled":
        from loadcheck.dynamics.coast_time_compiled import coast_kernel

        coast_kernel()  # numba's import and the caches' load, outside the profile
    profiler = cProfile.Profile()
    start = time.perf_counter()
    profiler.runcall(cli_main, ["run", str(source), "--json", str(out), "--quiet",
                                "--max-work", "inf", "--max-memory", "inf"])
    print(f"in-process under cProfile: {time.perf_counter() - start:.1f} s")
    if dump is not None:
        profiler.dump_stats(dump)
    stats = pstats.Stats(profiler)
    stats.sort_stats("cumulative").print_stats(top)
    stats.sort_stats("tottime").print_stats(top)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radii", type=int, default=36)
    parser.add_argument("--fractions", type=int, default=4)
    parser.add_argument("--ropes", type=int, default=10)
    parser.add_argument("--solver", choices=("numpy", "compiled", "both"), default="both")
    parser.add_argument("--csv", action="store_true", help="also write the CSVs")
    parser.add_argument("--keep", type=Path, help="write the outputs here and keep them")
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--profile-solver", choices=("numpy", "compiled"), default="numpy")
    parser.add_argument("--top", type=int, default=30)
    parser.add_argument("--profile-dump", type=Path,
                        help="also write the profile's statistics here (pstats)")
    args = parser.parse_args()

    folder = args.keep or Path(tempfile.mkdtemp(prefix="bench-whole-"))
    folder.mkdir(parents=True, exist_ok=True)
    source = working_range_input(folder, args.radii, args.fractions, args.ropes)
    configurations = args.radii * args.fractions * args.ropes
    print(f"loadcheck whole run; Python {platform.python_version()}, {platform.machine()}, "
          f"{os.cpu_count()} CPUs, load average "
          f"{' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"{configurations} configurations × 7 drives = {configurations * 7} cases, "
          "continuous t_B, every built-in method")
    print(estimate(source, ("csv",) if args.csv else ()))
    solvers = ("numpy", "compiled") if args.solver == "both" else (args.solver,)
    for solver in solvers:
        out = folder / f"summary-{solver}.json"
        csv = folder / f"csv-{solver}" if args.csv else None
        got = run_cli(source, out, solver, csv)
        summary = json.loads(out.read_text(encoding="utf-8"))
        searched = {m["id"]: m.get("peak_search") for m in summary["methods"]}
        print(f"{solver}: exit {got['code']}, wall {got['wall']:.1f} s, CPU {got['cpu']:.1f} s, "
              f"peak RSS {got['rss'] / 1e6:.0f} MB, JSON {out.stat().st_size / 1e6:.1f} MB; "
              f"peak-search evaluations {searched}")
    if args.profile:
        profile(source, folder / "summary-profile.json", args.top, args.profile_solver,
                args.profile_dump)
    if not args.keep:
        print(f"(outputs in {folder})")


if __name__ == "__main__":
    main()
