"""Benchmark: reading workbooks (targets: example well under 1 s, 1,000 configurations < 2 s).

Run: ``python tests/benchmarks/bench_workbook.py``. Prints, for the bundled example
workbook and for a generated workbook with 1,000 configurations (the example crane's
masses and drives, written by the template writer), the time of one full read
— archive checks, openpyxl, layout, units, validation — as the median of several runs,
and the one-time cost of the first read in a fresh process (imports, pint's registry).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from loadcheck.crane import CraneDefinition
from loadcheck.readers.template_writer import template_bytes
from loadcheck.readers.workbook import read_workbook

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "templates" / "example-crane.xlsx"
RUNS = 7


def big_crane(configurations: int) -> CraneDefinition:
    data = json.loads((REPO / "templates" / "example-crane.json").read_text(encoding="utf-8"))
    base = data["configurations"]
    data["configurations"] = [
        dict(base[i % len(base)], name=f"configuration {i + 1}",
             load_kg=1000.0 + (i % 97) * 100.0)
        for i in range(configurations)
    ]
    return CraneDefinition.model_validate(data)


def median_read(path: Path) -> tuple[float, float]:
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        read_workbook(path)
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def first_read_in_a_new_process(path: Path) -> float:
    code = ("import time; t = time.perf_counter(); "
            "from loadcheck.readers.workbook import read_workbook; "
            f"read_workbook(__import__('pathlib').Path({str(path)!r})); "
            "print(time.perf_counter() - t)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True)
    return float(out.stdout.strip())


def main() -> None:
    read_workbook(EXAMPLE)  # warm: imports, pint registry, layout
    with tempfile.TemporaryDirectory() as folder:
        big = Path(folder) / "crane-1000.xlsx"
        start = time.perf_counter()
        big.write_bytes(template_bytes(big_crane(1000)))
        written = time.perf_counter() - start
        assert len(read_workbook(big).crane.configurations) == 1000
        rows = [
            ("example-crane.xlsx (8 configurations × 7 drives)", EXAMPLE),
            ("generated, 1,000 configurations × 7 drives", big),
        ]
        print(f"workbook read, median of {RUNS} runs (min in brackets); Python "
              f"{sys.version.split()[0]}")
        for label, path in rows:
            median, fastest = median_read(path)
            size = path.stat().st_size / 1024
            print(f"  {label:<50} {median * 1000:7.1f} ms  ({fastest * 1000:.1f} ms)"
                  f"  {size:,.0f} KiB")
        print(f"  first read in a new process (imports + pint registry), example: "
              f"{first_read_in_a_new_process(EXAMPLE) * 1000:.0f} ms")
        print(f"  first read in a new process, 1,000 configurations: "
              f"{first_read_in_a_new_process(big) * 1000:.0f} ms")
        print(f"  writing the 1,000-configuration workbook: {written * 1000:.0f} ms")


if __name__ == "__main__":
    main()
