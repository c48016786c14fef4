"""Benchmark: reading workbooks (targets: example well under 1 s, 1,000 configurations < 2 s).

Run: ``python tests/benchmarks/bench_workbook.py``. Prints, for the bundled example
workbook, for a generated workbook with 1,000 configurations (the example crane's
masses and drives, written by the template writer) and for a manufacturer's data sheet
read through a layout (1,000 mass items in 100 blocks with headings, blank rows and a
totals row, no Excel Table), the time of one full read — archive checks, openpyxl,
layout rules, units, validation — as the median of several runs, and the one-time cost
of the first read in a fresh process (imports, pint's registry).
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


def block_datasheet(path: Path, blocks: int = 100, per_block: int = 10) -> Path:
    """The German data sheet of docs/workbook-layouts.md with a long mass list."""
    sys.path.insert(0, str(REPO))
    from tests.loadcheck.readers.test_workbook_layouts import MASS_ROWS, german_datasheet

    rows: list[tuple] = list(MASS_ROWS[:2])
    total = moment = 0.0
    for block in range(blocks):
        rows.append((None, f"Gruppe {block + 1}", None, None, None))
        for item in range(per_block):
            mass, radius = 0.1 + 0.01 * item, -10.0 + 0.5 * item
            rows.append((block * per_block + item + 1, f"Teil {block}.{item}", mass, radius,
                         None))
            total, moment = total + mass, moment + mass * radius
        rows.append((None, None, None, None, None))
    rows.append((None, "Summe", round(total, 6), round(moment / total, 4), None))
    return german_datasheet(path, mass_rows=rows)


def median_read(path: Path, options: dict | None = None) -> tuple[float, float]:
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        read_workbook(path, options)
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
        sheet = block_datasheet(Path(folder) / "datenblatt.xlsx")
        layout = {"layout": REPO / "tests" / "loadcheck" / "readers" / "fixtures" /
                  "german-datasheet.layout.toml"}
        assert len(read_workbook(sheet, layout).crane.masses.items) == 1000
        rows = [
            ("example-crane.xlsx (8 configurations × 7 drives)", EXAMPLE, None),
            ("generated, 1,000 configurations × 7 drives", big, None),
            ("data sheet + layout, 1,000 mass items in 100 blocks", sheet, layout),
        ]
        print(f"workbook read, median of {RUNS} runs (min in brackets); Python "
              f"{sys.version.split()[0]}")
        for label, path, options in rows:
            median, fastest = median_read(path, options)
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
