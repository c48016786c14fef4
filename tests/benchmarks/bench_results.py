"""Benchmark of whole runs through the command line (issue: results at load-chart scale).

    python tests/benchmarks/bench_results.py [--quick] [--skip-large]

Every figure is a whole `loadcheck` process, as a user runs it, timed from outside with
its peak memory (max RSS of the child) read from the OS:

1. 2,000 configurations × 5 drives × 11 t_B (10,000 configuration × drive cases), every
   built-in method, `run --json`: wall time, peak memory, JSON bytes per configuration ×
   drive × method (targets: 10 s, 1 GB, 1.5 KB).
2. Marginal end-to-end cost of `stoelzner2020` per configuration × drive × t_B: two runs
   that differ only in the number of configurations, the time difference over the
   difference in the peak evaluations they report (``methods[].peak_search``; the
   default continuous t_B search evaluates far more than the 11 listed), against
   scipy's solve_ivp (DOP853, rtol 1e-10, restarted at every corner of the profile) on
   cases drawn the same way, measured in this run, in two forms: a plain-Python
   right-hand side with t_max from the events ẋ2 = 0 (the reference of bench_dynamics.py,
   the stronger one) and a numpy right-hand side with |x2| sampled densely (target: the
   CLI at least 10,000× faster).
3. `loadcheck run` on a small JSON input (the bundled example without its working range,
   56 cases per method; and the bundled example itself, 1,316): process start to exit,
   and the import time of that process (python -X importtime), with and without a
   bytecode cache, the floor of the libraries alone and the largest imports
   (`bench_start.py`; targets: 0.3 s and 0.15 s).
4. 200,000 configurations × 1 drive: finishes within 2 minutes and 4 GB, or is refused.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).parent))
_ENVIRONMENT = dict(os.environ)
import bench_start  # noqa: E402
from bench_dynamics import integrated_factors  # noqa: E402  (the stronger solve_ivp reference)

os.environ.clear()  # bench_dynamics pins BLAS threads for itself, not for the CLI runs here
os.environ.update(_ENVIRONMENT)

G = 9.81
LOADCHECK = [sys.executable, "-m", "loadcheck.cli"]


def crane(n_configurations: int, n_drives: int, seed: int = 1) -> dict:
    """A crane with random configurations in the vibration model's physical range."""
    rng = np.random.default_rng(seed)
    example = json.loads(Path(__file__).parents[2].joinpath(
        "templates", "example-crane.json").read_text())
    example.pop("working_range", None)
    configurations = []
    for i in range(n_configurations):
        rope = float(rng.uniform(3.0, 46.0))
        pendulum = math.sqrt(G / rope)
        configurations.append({
            "name": f"C{i}", "load_kg": float(rng.uniform(1000.0, 12000.0)),
            "radius_m": float(rng.uniform(15.0, 75.0)), "rope_length_m": rope,
            "omega1_rad_s": pendulum * float(rng.uniform(0.3, 0.9)),
            "omega2_rad_s": max(pendulum * float(rng.uniform(1.1, 3.0)),
                                float(rng.uniform(1.0, 4.5))),
        })
    drives = []
    for i in range(n_drives):
        speed = float(rng.uniform(0.01, 0.08))
        drives.append({"name": f"D{i}", "speed_rad_s": speed,
                       "acceleration_rad_s2": speed / float(rng.uniform(4.0, 12.0))})
    example["configurations"] = configurations
    example["drives"] = drives
    example["analysis"] = {"coast_times_s": [float(t) for t in range(0, 21, 2)]}
    return example


def timed(args: list[str]) -> tuple[float, float, int, str]:
    """(wall seconds, peak RSS in MB of this child, exit code, stderr) of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    start = time.perf_counter()
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of children is the largest child so far: run the largest case last
    return wall, max(peak, before) / 1024, done.returncode, done.stderr


def write(folder: Path, name: str, data: dict) -> Path:
    path = folder / name
    path.write_text(json.dumps(data))
    return path


def integrated_phi5(c: dict, d: dict, coast: float, duration: float = 60.0) -> float:
    """solve_ivp (DOP853, rtol 1e-10) on eq. 3 of one case and t_B, restarted at the
    corners of the rectangular profile; the largest |x2|."""
    m1, length, w1, w2, r = (c[k] for k in ("load_kg", "rope_length_m", "omega1_rad_s",
                                            "omega2_rad_s", "radius_m"))
    k1 = m1 * G / length
    a1, a2 = k1 - m1 * w1**2, k1 - m1 * w2**2
    m2 = -(k1**2) * m1 / (a1 * a2)
    k2 = -k1 * m1**2 * w1**2 * w2**2 / (a1 * a2)
    mass = np.array([[m1, m1], [0.0, m2]])
    stiffness = np.array([[k1, 0.0], [-k1, k2]])
    inverse = np.linalg.inv(mass)
    b = -np.array([m1, m2]) * r
    t_a = d["speed_rad_s"] / d["acceleration_rad_s2"]
    corners = [0.0, t_a, t_a + coast, 2 * t_a + coast, max(duration, 2 * t_a + coast)]
    accel = [d["acceleration_rad_s2"], 0.0, -d["acceleration_rad_s2"], 0.0]
    state = np.zeros(4)
    peak = 0.0
    for (t0, t1), a in zip(itertools.pairwise(corners), accel, strict=True):
        if t1 <= t0:
            continue
        force = inverse @ (b * a)

        def rhs(_t, y, force=force):
            return np.concatenate([y[2:], force - inverse @ stiffness @ y[:2]])

        sol = solve_ivp(rhs, (t0, t1), state, method="DOP853", rtol=1e-10, atol=1e-14,
                        dense_output=True)
        times = np.linspace(t0, t1, 2000)
        peak = max(peak, float(np.max(np.abs(sol.sol(times)[1]))))
        state = sol.y[:, -1]
    return peak


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    parser.add_argument("--skip-large", action="store_true", help="skip 200,000 configurations")
    options = parser.parse_args()
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    os.environ.update(env)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)

        print("1. 2,000 configurations × 5 drives × 11 t_B, every built-in method, run --json")
        n_conf = 400 if options.quick else 2000
        path = write(folder, "chart.json", crane(n_conf, 5))
        out = folder / "chart.summary.json"
        wall, peak, code, err = timed([*LOADCHECK, "run", str(path), "--json", str(out),
                                       "--quiet"])
        size = out.stat().st_size if out.exists() else 0
        methods = len(json.loads(out.read_text())["methods"]) if out.exists() else 0
        per_case = size / max(1, n_conf * 5 * methods)
        print(f"   exit {code}; {wall:.2f} s; peak memory {peak:.0f} MB; JSON {size / 1e6:.1f} MB"
              f" = {per_case:.0f} bytes per configuration × drive × method ({methods} methods)")
        if code not in (0, 1):
            print("   stderr:", err.strip()[:400])

        print("2. marginal cost of stoelzner2020 per configuration × drive × t_B, CLI vs solve_ivp")
        small, large = (50, 450) if options.quick else (100, 1100)
        times, searched = {}, {}
        for n in (small, large):
            p = write(folder, f"m{n}.json", crane(n, 5, seed=7))
            best = math.inf
            for _ in range(3):
                wall, _, code, err = timed([*LOADCHECK, "run", str(p), "--method",
                                            "stoelzner2020", "--json",
                                            str(folder / f"m{n}.out.json"), "--quiet"])
                best = min(best, wall)
            times[n] = best
            (info,) = json.loads((folder / f"m{n}.out.json").read_text())["methods"]
            searched[n] = sum(info["peak_search"].values())  # every case × t_B evaluated
        evaluations = searched[large] - searched[small]
        marginal = (times[large] - times[small]) / evaluations
        data = crane(6, 5, seed=7)  # drawn as the CLI runs' cases; t_B 0, 10 and 20 s
        dense, events = [], []
        for c in data["configurations"]:
            for d in data["drives"]:
                for coast in (0.0, 10.0, 20.0):
                    start = time.perf_counter()
                    integrated_phi5(c, d, coast)
                    dense.append(time.perf_counter() - start)
                    case = {k: np.array([v]) for k, v in (*c.items(), *d.items())
                            if isinstance(v, float)}
                    case["coast_time_s"] = np.array([coast])
                    start = time.perf_counter()
                    integrated_factors(case, 0, 60.0)
                    events.append(time.perf_counter() - start)
        print(f"   CLI {times[small]:.2f} s for {small} configurations, {times[large]:.2f} s for "
              f"{large}: {marginal * 1e6:.2f} µs per evaluation (median of {len(dense)} "
              "cycles for solve_ivp):")
        for label, runs in (
                ("solve_ivp, plain-Python right-hand side, t_max by events (bench_dynamics; "
                 "the stronger reference)", events),
                ("solve_ivp, numpy right-hand side, |x2| sampled at 2,000 points per phase",
                 dense)):
            ivp = float(np.median(runs))
            print(f"     {label}: {ivp * 1e3:.1f} ms; ratio {ivp / marginal:,.0f}×")

        print("3. loadcheck run on a small JSON input: the bundled example without its working "
              "range (56 cases per method) and as it is (1,316), tests/benchmarks/bench_start.py")
        bench_start.report(folder, runs=3 if options.quick else 5, top=8, indent="   ")

        if not options.skip_large:
            print("4. 200,000 configurations × 1 drive")
            path = write(folder, "huge.json", crane(200_000, 1, seed=3))
            wall, peak, code, err = timed([*LOADCHECK, "run", str(path), "--json",
                                           str(folder / "huge.out.json"), "--quiet"])
            print(f"   exit {code}; {wall:.1f} s; peak memory {peak:.0f} MB")
            if code not in (0, 1):
                print("   stderr:", err.strip()[:400])


if __name__ == "__main__":
    main()
