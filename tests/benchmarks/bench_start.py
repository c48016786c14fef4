"""Benchmark of the start of a JSON run (issue: results at load-chart scale, item 5).

    python tests/benchmarks/bench_start.py [--runs N] [--top K]

Target: ``loadcheck run`` on a small JSON input takes at most 0.3 s from process start
to exit, of which imports at most 0.15 s. Every figure is a whole ``loadcheck`` process
timed from outside; the import time is that of ``python -X importtime`` (the sum of the
top-level modules' cumulative times), which includes the class bodies executed at
import (pydantic schema building, dataclasses).

Inputs: the bundled example crane without its working range (8 configurations × 7
drives, 56 cases per method: the small input), and the bundled example as it is (its
working range makes 1,316 cases per method).

Python's bytecode cache changes the figures: a regular ``pip install`` compiles every
module once, while an environment with ``PYTHONDONTWRITEBYTECODE=1`` and an editable
install compiles loadcheck's own modules from source on every start. Both are measured:
"cached" uses a bytecode cache in a temporary folder (``PYTHONPYCACHEPREFIX``, warmed by
one run first), "uncached" sets ``PYTHONDONTWRITEBYTECODE=1`` without a cache prefix.
The floor is the import of numpy, pydantic (BaseModel) and pluggy alone.
Medians and minima of several runs: the machine has two cores, other work disturbs it.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).parents[2]
LOADCHECK = [sys.executable, "-m", "loadcheck.cli"]
IMPORT_LINE = re.compile(r"import time:\s+(\d+) \|\s+(\d+) \| (\s*)(\S+)")


def small_input(folder: Path) -> Path:
    """The bundled example crane without its working range: 56 cases per method."""
    data = json.loads((ROOT / "templates" / "example-crane.json").read_text())
    data.pop("working_range", None)
    path = folder / "small-crane.json"
    path.write_text(json.dumps(data))
    return path


def wall_times(args: list[str], env: dict[str, str], runs: int) -> list[float]:
    walls = []
    for _ in range(runs):
        start = time.perf_counter()
        done = subprocess.run(args, capture_output=True, env=env, check=False)
        walls.append(time.perf_counter() - start)
        if done.returncode not in (0, 1):
            raise SystemExit(f"{args}: exit {done.returncode}: {done.stderr.decode()[:400]}")
    return walls


def import_profile(args: list[str], env: dict[str, str]) -> tuple[float, dict[str, tuple]]:
    """(top-level import seconds, module -> (self s, cumulative s, depth)) of one process."""
    done = subprocess.run([sys.executable, "-X", "importtime", *args[1:]],
                          capture_output=True, text=True, env=env, check=False)
    total = 0.0
    modules: dict[str, tuple] = {}
    for match in IMPORT_LINE.finditer(done.stderr):
        own, cumulative = int(match.group(1)) / 1e6, int(match.group(2)) / 1e6
        depth = len(match.group(3)) // 2
        modules[match.group(4)] = (own, cumulative, depth)
        if depth == 0:
            total += cumulative
    return total, modules


def figure(values: list[float]) -> str:
    return f"median {statistics.median(values):.3f} s (min {min(values):.3f})"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=9, help="processes per figure")
    parser.add_argument("--top", type=int, default=15, help="largest imports to list")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        base = dict(os.environ, SOURCE_DATE_EPOCH="0")
        base.pop("PYTHONPYCACHEPREFIX", None)
        cached = dict(base, PYTHONPYCACHEPREFIX=str(folder / "pycache"))
        cached.pop("PYTHONDONTWRITEBYTECODE", None)
        uncached = dict(base, PYTHONDONTWRITEBYTECODE="1")
        small = small_input(folder)
        example = ROOT / "templates" / "example-crane.json"
        one = ["--method", "iso8686-3:2018"]
        runs = {
            "small input (56 cases), iso8686-3:2018": [*LOADCHECK, "run", str(small), *one,
                                                        "--quiet"],
            "small input (56 cases), every built-in method": [*LOADCHECK, "run", str(small),
                                                              "--quiet"],
            "bundled example (1,316 cases), iso8686-3:2018": [*LOADCHECK, "run", str(example),
                                                              *one, "--quiet"],
        }
        floor = [sys.executable, "-c", "import numpy, pluggy; from pydantic import BaseModel"]
        empty = [sys.executable, "-c", "pass"]
        for args in runs.values():  # warm the bytecode cache and the file system
            subprocess.run(args, capture_output=True, env=cached, check=False)
        print(f"loadcheck run, process start to exit ({options.runs} runs each)")
        for name, args in runs.items():
            for label, env in (("cached", cached), ("uncached", uncached)):
                print(f"  {name}, {label} bytecode: "
                      f"{figure(wall_times(args, env, options.runs))}")
        print(f"  python -c pass: {figure(wall_times(empty, cached, options.runs))}")
        print(f"  numpy + pydantic.BaseModel + pluggy alone: "
              f"{figure(wall_times(floor, cached, options.runs))}")

        print(f"imports (python -X importtime, sum of top-level cumulative; {options.runs} runs)")
        target = runs["small input (56 cases), iso8686-3:2018"]
        profiles: dict[str, list[dict[str, tuple]]] = {}
        for label, args, env in (("loadcheck run, cached", target, cached),
                                 ("loadcheck run, uncached", target, uncached),
                                 ("numpy + pydantic.BaseModel + pluggy", floor, cached)):
            totals = []
            profiles[label] = []
            for _ in range(options.runs):
                total, modules = import_profile(args, env)
                totals.append(total)
                profiles[label].append(modules)
            print(f"  {label}: {figure(totals)}")

        print("largest imports of the small JSON run, cached (median cumulative / self, ms)")
        cumulative: dict[str, list[float]] = defaultdict(list)
        own: dict[str, list[float]] = defaultdict(list)
        for modules in profiles["loadcheck run, cached"]:
            for module, (self_s, cumulative_s, _) in modules.items():
                cumulative[module].append(cumulative_s)
                own[module].append(self_s)
        ranked = sorted(cumulative, key=lambda m: -statistics.median(cumulative[m]))
        for module in ranked[:options.top]:
            print(f"  {statistics.median(cumulative[module]) * 1e3:7.1f} "
                  f"{statistics.median(own[module]) * 1e3:6.1f}  {module}")
        heavy = ("openpyxl", "pint", "reportlab", "tqdm", "scipy", "loadcheck.report",
                 "loadcheck.readers.workbook")
        loaded = set(profiles["loadcheck run, cached"][0])
        print("  workbook/PDF/progress modules imported:",
              sorted(m for m in loaded if m.startswith(heavy)) or "none")


if __name__ == "__main__":
    main()
