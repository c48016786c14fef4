"""Benchmark of the start of a JSON run (issue: results at load-chart scale, item 5).

    python tests/benchmarks/bench_start.py [--runs N] [--top K]

Target: ``loadcheck run`` on a small JSON input takes at most 0.3 s from process start
to exit, of which imports at most 0.15 s. Every figure is a whole ``loadcheck`` process
timed from outside. The import time is that of ``python -X importtime`` (the sum of the
top-level modules' cumulative times): it includes the class bodies run at import
(pydantic schema building, dataclasses) but not the plugin modules' own bodies, which
pluggy imports through ``importlib`` (about 2 ms; what they import is counted).

Inputs: the bundled example crane without its working range (8 configurations × 7
drives, 56 cases per method: the small input), and the bundled example as it is (its
working range makes 1,316 cases per method).

Python's bytecode cache changes the figures: a regular ``pip install`` compiles every
module once, while an environment with ``PYTHONDONTWRITEBYTECODE=1`` and an editable
install compiles loadcheck's own modules from source at every start. Both are measured:
"cached" uses a bytecode cache in a temporary folder (``PYTHONPYCACHEPREFIX``, warmed by
one run first), "uncached" sets ``PYTHONDONTWRITEBYTECODE=1`` without a cache prefix.
The floor is what the libraries a run cannot do without cost by themselves: numpy,
pydantic (``import pydantic`` alone loads almost nothing, so also one ``BaseModel``
subclass), pluggy and ``importlib.metadata`` (the entry points of the plugins).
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
FLOORS = {
    "import numpy, pydantic, pluggy": "import numpy, pydantic, pluggy",
    "... + one pydantic BaseModel": "import numpy, pluggy\nfrom pydantic import BaseModel\n"
                                    "class M(BaseModel):\n    x: float = 1.0",
    "... + importlib.metadata": "import numpy, pluggy, importlib.metadata\n"
                                "from pydantic import BaseModel\n"
                                "class M(BaseModel):\n    x: float = 1.0",
}
"""Import floors: the libraries a JSON run needs, without loadcheck."""
NOT_NEEDED = ("openpyxl", "pint", "reportlab", "tqdm", "scipy", "loadcheck.report",
              "loadcheck.readers.workbook", "loadcheck.tuning", "loadcheck.units")


def small_input(folder: Path) -> Path:
    """The bundled example crane without its working range: 56 cases per method."""
    data = json.loads((ROOT / "templates" / "example-crane.json").read_text())
    data.pop("working_range", None)
    path = folder / "small-crane.json"
    path.write_text(json.dumps(data))
    return path


def environments(folder: Path) -> dict[str, dict[str, str]]:
    """``cached`` (bytecode cache in `folder`) and ``uncached`` process environments."""
    base = dict(os.environ, SOURCE_DATE_EPOCH="0")
    base.pop("PYTHONPYCACHEPREFIX", None)
    cached = dict(base, PYTHONPYCACHEPREFIX=str(folder / "pycache"))
    cached.pop("PYTHONDONTWRITEBYTECODE", None)
    return {"cached": cached, "uncached": dict(base, PYTHONDONTWRITEBYTECODE="1")}


def wall_times(args: list[str], env: dict[str, str], runs: int) -> list[float]:
    """Seconds from process start to exit, `runs` times."""
    walls = []
    for _ in range(runs):
        start = time.perf_counter()
        done = subprocess.run(args, capture_output=True, env=env, check=False)
        walls.append(time.perf_counter() - start)
        if done.returncode not in (0, 1):
            raise SystemExit(f"{args}: exit {done.returncode}: {done.stderr.decode()[:400]}")
    return walls


def import_profile(args: list[str], env: dict[str, str]) -> tuple[float, dict[str, tuple]]:
    """(top-level import seconds, module -> (own s, cumulative s, importers nearest first))
    of one process."""
    done = subprocess.run([args[0], "-X", "importtime", *args[1:]],
                          capture_output=True, text=True, env=env, check=False)
    lines = [(int(m.group(1)) / 1e6, int(m.group(2)) / 1e6, len(m.group(3)) // 2,
              m.group(4)) for m in IMPORT_LINE.finditer(done.stderr)]
    total = sum(cumulative for _, cumulative, depth, _ in lines if depth == 0)
    modules: dict[str, tuple] = {}
    for i, (own, cumulative, depth, name) in enumerate(lines):
        # importtime prints a module after everything it imported: the importer of line i
        # is the next line one level up
        importers = []
        for _, _, up_depth, up_name in lines[i + 1:]:
            if up_depth < depth:
                importers.append(up_name)
                depth = up_depth
            if depth == 0:
                break
        modules[name] = (own, cumulative, importers)
    return total, modules


GROUPS = {
    "loadcheck": ("loadcheck",),
    "numpy": ("numpy",),
    "pydantic": ("pydantic", "pydantic_core", "annotated_types", "typing_extensions",
                 "typing_inspection"),
    "importlib.metadata (+ email, zipfile)": ("importlib.metadata", "email", "zipfile",
                                              "csv", "_csv", "socket", "calendar"),
    "pluggy": ("pluggy",),
}
"""Modules counted to each library in the breakdown."""


def group_of(module: str, importers: list[str]) -> str:
    """The library of `module`, else of its nearest importer that has one."""
    for candidate in (module, *importers):
        for name, prefixes in GROUPS.items():
            if any(candidate == p or candidate.startswith(p + ".") for p in prefixes):
                return name
    if module in ("site", "encodings") or "site" in importers or "encodings" in importers:
        return "interpreter start (site)"
    return "standard library imported by loadcheck.cli"


def figure(values: list[float]) -> str:
    return f"median {statistics.median(values):.3f} s (min {min(values):.3f})"


def report(folder: Path, runs: int, top: int, indent: str = "") -> None:
    """Measure and print every figure of this benchmark."""
    envs = environments(folder)
    small = small_input(folder)
    example = ROOT / "templates" / "example-crane.json"
    one = ["--method", "iso8686-3:2018", "--quiet"]
    commands = {
        "small input (56 cases), iso8686-3:2018": [*LOADCHECK, "run", str(small), *one],
        "small input (56 cases), every built-in method": [*LOADCHECK, "run", str(small),
                                                          "--quiet"],
        "bundled example (1,316 cases), iso8686-3:2018": [*LOADCHECK, "run", str(example),
                                                          *one],
    }
    for args in commands.values():  # fills the bytecode cache and the file cache
        subprocess.run(args, capture_output=True, env=envs["cached"], check=False)
    print(f"{indent}loadcheck run, process start to exit ({runs} runs each)")
    for name, args in commands.items():
        for label, env in envs.items():
            print(f"{indent}  {name}, {label} bytecode: {figure(wall_times(args, env, runs))}")
    print(f"{indent}  python -c pass: "
          f"{figure(wall_times([sys.executable, '-c', 'pass'], envs['cached'], runs))}")

    print(f"{indent}imports (python -X importtime: sum of the top-level modules' cumulative "
          f"times; {runs} runs each)")
    target = commands["small input (56 cases), iso8686-3:2018"]
    profiles: dict[str, list[dict[str, tuple]]] = {}
    measured = [(f"loadcheck run, small input, {label} bytecode", target, env)
                for label, env in envs.items()]
    measured += [(f"floor: {name}", [sys.executable, "-c", code], envs["cached"])
                 for name, code in FLOORS.items()]
    for label, args, env in measured:
        totals = []
        profiles[label] = []
        for _ in range(runs):
            total, modules = import_profile(args, env)
            totals.append(total)
            profiles[label].append(modules)
        print(f"{indent}  {label}: {figure(totals)}")

    run = profiles["loadcheck run, small input, cached bytecode"]
    print(f"{indent}largest imports of that run, cached bytecode (median ms: cumulative, own)")
    cumulative: dict[str, list[float]] = defaultdict(list)
    own: dict[str, list[float]] = defaultdict(list)
    for modules in run:
        for module, (self_s, cumulative_s, _) in modules.items():
            cumulative[module].append(cumulative_s)
            own[module].append(self_s)
    for title, values in (("cumulative", cumulative), ("own time", own)):
        ranked = sorted(values, key=lambda m: -statistics.median(values[m]))[:top]
        print(f"{indent}  by {title}: " + ", ".join(
            f"{m} {statistics.median(cumulative[m]) * 1e3:.1f}/"
            f"{statistics.median(own[m]) * 1e3:.1f}" for m in ranked))
    groups: dict[str, float] = defaultdict(float)
    for module, values in own.items():
        groups[group_of(module, run[0].get(module, (0, 0, []))[2])] += statistics.median(values)
    print(f"{indent}  own times by library (a standard-library module counts to the "
          f"library that first imported it): " + ", ".join(
        f"{name} {seconds * 1e3:.1f}" for name, seconds in
        sorted(groups.items(), key=lambda item: -item[1])) + " ms")
    loaded = sorted(m for m in run[0] if m.startswith(NOT_NEEDED))
    print(f"{indent}  workbook, PDF, tuning, unit or progress modules loaded: {loaded or 'none'}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=9, help="processes per figure")
    parser.add_argument("--top", type=int, default=12, help="largest imports to list")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        report(Path(tmp), options.runs, options.top)


if __name__ == "__main__":
    main()
