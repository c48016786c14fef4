"""Benchmark of drive tuning (issue: the slewing ramp that keeps Φ5 within the design value).

    python tests/benchmarks/bench_tuning.py [--skip-cli]

The bundled example crane (8 configurations × 7 drives), coast times searched
continuously between 0 and 20 s, every jerk time t_j on the 0.05 s grid up to t_a/2
(606 drive variants, 4,848 cases of the vibration model):

1. the jerk-time grid (what the issue's 20 s target is about): `tuning.tune` without
   the acceleration-time search and without the check, in this process;
2. the whole ``loadcheck tune`` command as a user runs it (a child process): the grid,
   the search for the acceleration time of every drive that has no feasible t_j (all
   seven at the example's Φ5 = 1.5), and the check through ``loadcheck run``.

The machine may be shared: every figure is given as wall time and as CPU time
(`time.process_time` in this process, `resource.getrusage(RUSAGE_CHILDREN)` for the
child).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from loadcheck import tuning
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins

EXAMPLE = Path(__file__).parents[2] / "templates" / "example-crane.json"
TARGET_S = 20.0


def explicit_example(folder: Path) -> Path:
    """The example's 8 explicit configurations × 7 drives (issue 15's benchmark); the
    example's working range adds 180 configurations (`--with-working-range`)."""
    data = json.loads(EXAMPLE.read_text(encoding="utf-8"))
    data.pop("working_range", None)
    path = folder / "example-explicit.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def grid_stage(source: Path) -> None:
    registry = load_plugins()
    loaded = read_input(source, registry, {})
    wall, cpu = time.perf_counter(), time.process_time()
    result = tuning.tune(loaded, registry, check=False, search_acceleration_time=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    variants = sum(len(d.curve) for d in result.drives)
    cases = variants * len(result.configuration_names)
    print(f"1. jerk-time grid: {len(result.configuration_names)} configurations × "
          f"{len(result.drives)} drives, {variants} (drive, t_j) variants, {cases} cases, "
          f"t_B continuous {result.coast_time_range_s[0]:g}…{result.coast_time_range_s[1]:g} s")
    print(f"   wall {wall:.1f} s, CPU {cpu:.1f} s (target {TARGET_S:g} s); "
          f"{cpu / cases * 1e3:.2f} ms CPU per case")


def whole_command(source: Path) -> None:
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "tuning.json"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "loadcheck.cli", "tune", str(source),
                               "--json", str(out), "--quiet"], capture_output=True, text=True)
        wall = time.perf_counter() - wall
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(f"2. loadcheck tune {source.name} (grid, acceleration-time search, check): "
          f"exit {done.returncode}, wall {wall:.1f} s, CPU {cpu:.1f} s, peak memory "
          f"{after.ru_maxrss / 1024:.0f} MB")
    for line in done.stdout.splitlines():
        if "would" in line or "check" in line:
            print("   " + line.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-cli", action="store_true", help="only the jerk-time grid")
    parser.add_argument("--with-working-range", action="store_true",
                        help="the example as shipped, its working range included")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        source = EXAMPLE if args.with_working_range else explicit_example(Path(folder))
        grid_stage(source)
        if not args.skip_cli:
            whole_command(source)


if __name__ == "__main__":
    main()
