"""Where the compiled peak search spends its time: perf sampling of the kernel (issue 23).

    python tests/benchmarks/profile_kernel.py [--profile damped] [--seconds 15]

Compiles the kernel afresh in an empty cache folder (a minute or more: perf needs the
addresses of the functions, which only a fresh compile knows), writes them to
/tmp/perf-PID.map for perf, samples this process with `perf record` while it searches
4,000 random cases again and again, and prints the share of the samples per function.
Needs perf (linux-tools) and the right to sample (root or perf_event_paranoid ≤ 1).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

PROFILES = {"rectangular": ("rectangular", 0.0), "jerk-limited": ("jerk_limited", 0.0),
            "damped": ("rectangular", 0.05)}


def perf_map(kernel) -> Path:
    """/tmp/perf-PID.map: the start, size and name of every compiled function."""
    symbols = []
    for compiled_code in kernel.search_batch.overloads.values():
        library = compiled_code.library
        for function in library._final_module.functions:
            if not function.is_declaration:
                address = library.get_pointer_to_function(function.name)
                if address:
                    symbols.append((address, function.name))
    symbols.sort()
    path = Path(f"/tmp/perf-{os.getpid()}.map")
    ends = [a for a, _ in symbols[1:]] + [symbols[-1][0] + 4096]
    with path.open("w") as out:
        for (address, name), end in zip(symbols, ends, strict=True):
            short = re.sub(r"B\d+v\d+B.*", "", name.split("kernel")[-1]).lstrip("0123456789")
            if "Literal_5bbool_5d_28" in name:  # _grid's two passes
                short += "(corners)" if "28True" in name else "(insides)"
            out.write(f"{address:x} {end - address:x} {short or name[:60]}\n")
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=sorted(PROFILES), default="rectangular")
    parser.add_argument("--seconds", type=float, default=15.0)
    args = parser.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="loadcheck-profile-")
    sys.path.insert(0, str(Path(__file__).parent))
    from bench_solver import cases

    from loadcheck.dynamics.peaks import compiled

    profile, zeta = PROFILES[args.profile]
    row = cases(np.random.default_rng(23), 4000, profile, zeta)
    window = np.full(4000, 60.0)
    start = time.perf_counter()
    compiled.earliest_top_crest(row, window)
    print(f"fresh compile and first call: {time.perf_counter() - start:.1f} s "
          f"(load {os.getloadavg()[0]:.1f})")
    perf_map(compiled._kernel())
    data = Path(os.environ["NUMBA_CACHE_DIR"]) / "perf.data"
    stop = threading.Event()

    def search() -> None:
        while not stop.is_set():
            compiled.earliest_top_crest(row, window)

    worker = threading.Thread(target=search)
    worker.start()
    subprocess.run(["perf", "record", "-F", "2000", "-o", str(data), "-p", str(os.getpid()),
                    "--", "sleep", str(args.seconds)], check=True, capture_output=True)
    stop.set()
    worker.join()
    report = subprocess.run(["perf", "report", "-i", str(data), "--no-children",
                             "--sort", "symbol", "--stdio"], capture_output=True, text=True,
                            check=True).stdout
    print(f"share of the samples per function ({args.profile}, load "
          f"{os.getloadavg()[0]:.1f}):")
    for line in report.splitlines():
        found = re.match(r"\s+([\d.]+)%\s+\[\.\]\s+(\S+)", line)
        if found and float(found.group(1)) >= 0.5:
            print(f"   {float(found.group(1)):5.1f} %  {found.group(2)[:60]}")
    shutil.rmtree(os.environ["NUMBA_CACHE_DIR"], ignore_errors=True)


if __name__ == "__main__":
    main()
