"""How long the PDF report takes and how long it is: the demo's (target < 2 s, a body of at
most 24 pages) and a 1,000-configuration one (concise by default; `--appendix` also
measures the appendix with every case).

    python tests/benchmarks/bench_report.py [--configurations 1000] [--repeat 5] [--appendix]

Prints, for the bundled example (all registered methods) the time of the PDF alone
(figures hook included) and of the whole ``loadcheck demo``, and for a crane with many
configurations (the example's eight, repeated with small changes, × its seven drives) the
time of the run and of the PDF, its pages and its size. Not collected by pytest.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from loadcheck import __version__, engine
from loadcheck.cli import example_input_path
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.report import ReportOptions, write_pdf

REPO = Path(__file__).resolve().parents[2]


def many_configurations(count: int, folder: Path) -> Path:
    """The example crane with `count` configurations, as a JSON input file."""
    data = json.loads((REPO / "templates" / "example-crane.json").read_text(encoding="utf-8"))
    base = data["configurations"]
    data["configurations"] = [
        {**base[i % len(base)], "name": f"{base[i % len(base)]['name']} #{i + 1}",
         "load_kg": base[i % len(base)]["load_kg"] * (1 - 0.0002 * (i // len(base)))}
        for i in range(count)
    ]
    path = folder / f"crane-{count}.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def timed(function, repeat: int) -> tuple[list[float], object]:
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return times, result


def line(label: str, times: list[float]) -> str:
    return (f"{label:<44} min {min(times):7.3f} s   median {statistics.median(times):7.3f} s"
            f"   ({len(times)} runs)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--configurations", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--appendix", action="store_true",
                        help="also time the PDFs with the appendix (every case)")
    args = parser.parse_args()
    os.environ.setdefault("SOURCE_DATE_EPOCH", "1700000000")
    registry = load_plugins()
    print(f"loadcheck {__version__}, Python {platform.python_version()}, "
          f"methods: {', '.join(sorted(registry.methods))}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        loaded = read_input(example_input_path(), registry, {})
        summary = engine.run(loaded, registry)
        target = folder / "demo.pdf"
        times, pages = timed(lambda: write_pdf(target, summary, registry), args.repeat)
        print(f"demo: {len(summary.configuration_names)} configurations (explicit and "
              "generated) × "
              f"{len(summary.crane.drives)} drives × {len(summary.methods)} methods = "
              f"{summary.case_count * len(summary.methods)} results; {pages} pages, "
              f"{target.stat().st_size / 1024:.0f} KiB")
        print(line("demo PDF (figures hook + layout + write)", times))
        appendix = ReportOptions(appendix=True)
        app_times, app_pages = timed(lambda: write_pdf(target, summary, registry, appendix), 1)
        print(line("demo PDF with --appendix", app_times) + f"; {app_pages} pages")
        demo_times = []
        for _ in range(max(1, args.repeat // 2)):
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "loadcheck.cli", "demo", "--out",
                            str(folder / "demo")], check=False, capture_output=True)
            demo_times.append(time.perf_counter() - start)
        print(line("whole `loadcheck demo` (process, run, JSON, PDF)", demo_times))

        path = many_configurations(args.configurations, folder)
        start = time.perf_counter()
        big = engine.run(read_input(path, registry, {}), registry)
        run_time = time.perf_counter() - start
        target = folder / "many.pdf"
        big_times, big_pages = timed(lambda: write_pdf(target, big, registry), 1)
        print(f"{args.configurations} configurations × {len(big.crane.drives)} drives × "
              f"{len(big.methods)} methods = {big.case_count * len(big.methods)} results: "
              f"run {run_time:.2f} s")
        print(line(f"{args.configurations}-configuration PDF", big_times)
              + f"; {big_pages} pages, {target.stat().st_size / 1024 / 1024:.1f} MiB, "
              f"{big_times[0] / big_pages * 1000:.1f} ms per page")
        if args.appendix:
            app_times, app_pages = timed(lambda: write_pdf(target, big, registry, appendix), 1)
            print(line(f"{args.configurations}-configuration PDF with --appendix", app_times)
                  + f"; {app_pages} pages")


if __name__ == "__main__":
    main()
