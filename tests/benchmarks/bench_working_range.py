"""A load chart at full scale through ``loadcheck run --json --pdf`` (issue 14's target:
at most 30 s and 2 GB, the PDF at most 30 pages plus the optional appendix).

    python tests/benchmarks/bench_working_range.py [--radii 50] [--fractions 4]
        [--ropes 10] [--appendix] [--keep DIR]

The bundled example crane (its seven drives, its eleven t_B) with its explicit
configurations removed and a working range of `--radii` radii from 5 to 75 m ×
`--fractions` load fractions × `--ropes` rope lengths from 0.7 to 46 m: by default
50 × 4 × 10 = 2,000 configurations × 7 drives = 14,000 cases × 11 t_B = 154,000 solved
coast-time cases. Prints wall time, CPU time (user + system of the run's process: the
machine may be shared, so the wall time alone can mislead), peak resident memory, the
PDF's pages and the size of the outputs, and the time of the PDF alone (in-process,
from the same run). Not collected by pytest.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pypdf import PdfReader

REPO = Path(__file__).resolve().parents[2]


def working_range_input(folder: Path, radii: int, fractions: int, ropes: int) -> Path:
    """The example crane with a working range of radii × fractions × rope lengths only."""
    data = json.loads((REPO / "templates" / "example-crane.json").read_text(encoding="utf-8"))
    block = data["working_range"]
    block["radii_m"] = [round(float(r), 3) for r in np.linspace(5.0, 75.0, radii)]
    block["load_fractions"] = [round(float(f), 4) for f in np.linspace(1.0, 0.25, fractions)][::-1]
    block["rope_lengths_m"] = [round(float(r), 3) for r in np.geomspace(0.7, 46.0, ropes)]
    data["configurations"] = []
    path = folder / f"range-{radii}x{fractions}x{ropes}.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radii", type=int, default=50)
    parser.add_argument("--fractions", type=int, default=4)
    parser.add_argument("--ropes", type=int, default=10)
    parser.add_argument("--appendix", action="store_true", help="also print every case")
    parser.add_argument("--keep", type=Path, help="write the outputs here and keep them")
    args = parser.parse_args()

    folder = args.keep or Path(tempfile.mkdtemp(prefix="bench-range-"))
    folder.mkdir(parents=True, exist_ok=True)
    source = working_range_input(folder, args.radii, args.fractions, args.ropes)
    data = json.loads(source.read_text(encoding="utf-8"))
    drives, coast = len(data["drives"]), len(data["analysis"]["coast_times_s"])
    configurations = args.radii * args.fractions * args.ropes
    print(f"loadcheck benchmark, working range; Python {platform.python_version()}, "
          f"{platform.machine()}, {os.cpu_count()} CPUs, load average "
          f"{' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"{args.radii} radii × {args.fractions} load fractions × {args.ropes} rope lengths "
          f"= {configurations} configurations × {drives} drives = {configurations * drives} "
          f"cases × {coast} t_B = {configurations * drives * coast} coast-time cases")

    summary_path, pdf_path = folder / "range.json", folder / "range.pdf"
    script = Path(sys.executable).with_name("loadcheck")
    command = [str(script) if script.exists() else "loadcheck", "run", str(source), "--json",
               str(summary_path), "--pdf", str(pdf_path), "--quiet"]
    if args.appendix:
        command.append("--appendix")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode not in (0, 1) or not pdf_path.exists():
        print(done.stdout, done.stderr, sep="\n")
        raise SystemExit(f"loadcheck run exited with {done.returncode}")
    pages = len(PdfReader(pdf_path).pages)
    print(f"loadcheck run --json --pdf{' --appendix' if args.appendix else ''}: "
          f"wall {wall:.1f} s, CPU {cpu:.1f} s, peak RSS {after.ru_maxrss / 1024:.0f} MB "
          f"(exit {done.returncode})")
    print(f"PDF {pages} pages, {pdf_path.stat().st_size / 1e6:.2f} MB; JSON "
          f"{summary_path.stat().st_size / 1e6:.1f} MB")

    # the PDF alone, in this process, from the summary just written
    from loadcheck.plugin_manager import load_plugins
    from loadcheck.report import ReportOptions, write_pdf
    from loadcheck.results import LoadSummary

    summary = LoadSummary.model_validate_json(summary_path.read_text(encoding="utf-8"))
    registry = load_plugins()
    cpu0, start = time.process_time(), time.perf_counter()
    write_pdf(folder / "range-again.pdf", summary, registry,
              ReportOptions(appendix=args.appendix))
    print(f"PDF alone (figures hook included): wall {time.perf_counter() - start:.1f} s, "
          f"CPU {time.process_time() - cpu0:.1f} s")
    same = (folder / "range-again.pdf").read_bytes() == pdf_path.read_bytes()
    print(f"same input, same PDF bytes: {same}")
    if not args.keep:
        print(f"(outputs in {folder})")


if __name__ == "__main__":
    main()
