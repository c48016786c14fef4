"""Calibration of `loadcheck.budget`: measured time and peak memory against the estimate.

Runs ``loadcheck run`` in a fresh process on the example crane as shipped (its working
range included) and on variants of it without the working range (coast-time range,
duration, ω2, number of configurations, selected method) and prints, per run,
the estimated work and memory, the wall time and the peak resident memory of the child
(``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss`` of a fresh interpreter per run).
Seconds per work unit and bytes per unit follow as ratios. Nothing is asserted.

    .venv/bin/python tests/benchmarks/bench_budget.py [--quick] [--issue]

``--issue`` adds issue 13's input itself (8 configurations × 7 drives, continuous t_B
over 0–3600 s, duration 3600 s, ω2 = 100 rad/s, every method): 20.6 min and 1.35 GB on
this shared machine, estimated 19 min and 1 GB. Figures measured for the calibration
are in `loadcheck.budget`'s docstring.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = json.loads((REPO / "templates" / "example-crane.json").read_text(encoding="utf-8"))

MEASURE = """
import resource, sys, time
from loadcheck.cli import main
start = time.perf_counter()
code = main(sys.argv[1:])
wall = time.perf_counter() - start
print("BENCH", code, wall, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
      file=sys.stderr)
"""


def variant(configurations: int, drives: int, coast_max_s: float, duration_s: float,
            omega2: float | None, continuous: bool) -> dict:
    """The example with exactly `configurations` × `drives` cases (its working range left
    out, so that the size is the one asked for)."""
    data = copy.deepcopy(EXAMPLE)
    data.pop("working_range", None)
    base = data["configurations"]
    data["configurations"] = []
    for i in range(configurations):
        c = dict(base[i % len(base)])
        c["name"] = f"c{i}"
        if omega2 is not None:
            c["omega2_rad_s"] = omega2
        data["configurations"].append(c)
    data["drives"] = [dict(data["drives"][j % len(data["drives"])], name=f"d{j}")
                      for j in range(drives)]
    data["analysis"] = {"coast_times_s": [0.0, coast_max_s], "duration_s": duration_s,
                        "coast_time_search": "continuous" if continuous else "discrete"}
    data["method_options"] = {}
    return data


def measure(data: dict, method: str, folder: Path,
            limited: bool = False) -> tuple[int, float, int, str]:
    """Estimate (``validate``, no limits) and run; `limited` runs with the default limits."""
    path = folder / "crane.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    methods = [] if method == "all" else ["--method", method]
    estimate = subprocess.run([sys.executable, "-m", "loadcheck.cli", "validate", str(path),
                               *methods, "--max-work", "inf", "--max-memory", "inf"],
                              capture_output=True, text=True, cwd=REPO)
    line = next((x for x in estimate.stdout.splitlines() if "estimate" in x), estimate.stdout)
    proc = subprocess.run([sys.executable, "-c", MEASURE, "run", str(path), *methods,
                           *([] if limited else ["--max-work", "inf", "--max-memory", "inf"]),
                           "--json", str(folder / "out.json")],
                          capture_output=True, text=True, cwd=REPO)
    bench = [x for x in proc.stderr.splitlines() if x.startswith("BENCH")]
    if not bench:
        return -1, float("nan"), 0, proc.stderr.strip()[-300:]
    _, code, wall, rss = bench[-1].split()
    return int(code), float(wall), int(rss), line.strip()


def shipped(coast_max_s: float, duration_s: float, continuous: bool) -> dict:
    """The example as shipped: its explicit configurations and its working range."""
    data = copy.deepcopy(EXAMPLE)
    data["analysis"] = {"coast_times_s": [0.0, coast_max_s], "duration_s": duration_s,
                        "coast_time_search": "continuous" if continuous else "discrete"}
    return data


def main() -> None:
    quick = "--quick" in sys.argv
    runs = [
        # (configurations, drives, t_B max, duration, ω2, continuous, method)
        (1, 1, 20.0, 60.0, None, False, "stoelzner2020"),
        (8, 7, 20.0, 60.0, None, False, "stoelzner2020"),
        (8, 7, 20.0, 60.0, None, True, "stoelzner2020"),
        (1, 1, 360.0, 360.0, 100.0, True, "stoelzner2020"),
        (2, 1, 360.0, 360.0, 100.0, True, "stoelzner2020"),
        (1, 1, 360.0, 360.0, 100.0, True, "fem1001:1998"),
        (1, 1, 3600.0, 3600.0, 100.0, True, "stoelzner2020"),
        (8, 7, 20.0, 60.0, None, True, "fem1001:1998"),
        (1000, 1, 20.0, 60.0, None, False, "stoelzner2020"),
        (1000, 1, 20.0, 60.0, None, False, "iso8686-3:2018"),
        (200_000, 1, 20.0, 60.0, None, False, "all"),  # refused up front (exit 2)
    ]
    if quick:
        runs = runs[:4]
    if "--issue" in sys.argv:
        runs.append((8, 7, 3600.0, 3600.0, 100.0, True, "all"))
    # the example as shipped (8 explicit + the working range's configurations × 7 drives)
    examples = [(20.0, 60.0, False, "stoelzner2020"), (20.0, 60.0, False, "all")]
    if not quick:
        examples.append((20.0, 60.0, True, "stoelzner2020"))
    with tempfile.TemporaryDirectory() as tmp:
        for t_b, duration, continuous, method in examples:
            start = time.perf_counter()
            code, wall, rss, estimate = measure(shipped(t_b, duration, continuous), method,
                                                Path(tmp))
            print(f"example (working range) t_B≤{t_b:g} {'cont' if continuous else 'disc'} "
                  f"T={duration:g} {method}: exit {code}, {wall:.2f} s, "
                  f"{rss / 1e6:.0f} MB peak | {estimate} "
                  f"(bench {time.perf_counter() - start:.1f} s)", flush=True)
        for n_conf, n_drive, t_b, duration, omega2, continuous, method in runs:
            data = variant(n_conf, n_drive, t_b, duration, omega2, continuous)
            start = time.perf_counter()
            # 200,000 configurations run with the default limits: refused up front
            code, wall, rss, estimate = measure(data, method, Path(tmp),
                                                limited=n_conf >= 200_000)
            print(f"{n_conf}×{n_drive} t_B≤{t_b:g} {'cont' if continuous else 'disc'} "
                  f"T={duration:g} ω2={omega2} {method}: exit {code}, {wall:.2f} s, "
                  f"{rss / 1e6:.0f} MB peak | {estimate} "
                  f"(bench {time.perf_counter() - start:.1f} s)", flush=True)


if __name__ == "__main__":
    main()
