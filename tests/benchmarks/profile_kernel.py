"""Where the compiled peak search spends its time: perf sampling of the kernel (issue 23).

    python tests/benchmarks/profile_kernel.py [--profile damped] [--seconds 15]
        [--annotate '_grid2(corners)']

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
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

PROFILES = {"rectangular": ("rectangular", 0.0), "jerk-limited": ("jerk_limited", 0.0),
            "damped": ("rectangular", 0.05)}


def elf_sizes(data: bytes) -> dict[str, int]:
    """Size of every function symbol of an ELF64 little-endian object file (numba's
    compiled object), from its symbol table."""
    shoff, = struct.unpack_from("<Q", data, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", data, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + k * shentsize)
                for k in range(shnum)]
    sizes = {}
    for _, kind, _, _, offset, size, link, _, _, entsize in sections:
        if kind != 2:  # SHT_SYMTAB
            continue
        strings = sections[link][4]
        for at in range(offset, offset + size, entsize):
            name_at, info, _, _, _, symbol_size = struct.unpack_from("<IBBHQQ", data, at)
            if info & 0xF == 2:  # STT_FUNC
                end = data.index(b"\0", strings + name_at)
                sizes[data[strings + name_at:end].decode()] = symbol_size
    return sizes


def perf_map(kernel) -> Path:
    """/tmp/perf-PID.map: the start, size and name of every compiled function (sizes from
    the compiled object's symbol table: the gaps between numba's modules hold other code,
    which a size up to the next symbol would count to the function before the gap)."""
    symbols = []
    for compiled_code in kernel.search_batch.overloads.values():
        library = compiled_code.library
        sizes = elf_sizes(library._get_compiled_object())
        for function in library._final_module.functions:
            if not function.is_declaration:
                address = library.get_pointer_to_function(function.name)
                if address and sizes.get(function.name):
                    symbols.append((address, function.name, sizes[function.name]))
    symbols.sort()
    path = Path(f"/tmp/perf-{os.getpid()}.map")
    with path.open("w") as out:
        for address, name, size in symbols:
            out.write(f"{address:x} {size:x} {short_name(name)}\n")
            FUNCTIONS.append((short_name(name), address, size))
    return path


FUNCTIONS: list[tuple[str, int, int]] = []
"""(short name, address, size) of the compiled functions, filled by `perf_map`."""


def short_name(name: str) -> str:
    short = re.sub(r"B\d+v\d+B.*", "", name.split("kernel")[-1]).lstrip("0123456789")
    if "Literal_5bbool_5d_28" in name:  # _grid's two passes
        short += "(corners)" if "28True" in name else "(insides)"
    return short or name[:60]


def annotate(data: Path, wanted: str) -> None:
    """The instructions of function ``wanted`` with their share of its samples (the
    machine code read back from memory and disassembled by objdump)."""
    import ctypes

    found = [(a, n) for name, a, n in FUNCTIONS if name == wanted]
    if not found:
        print(f"no compiled function {wanted!r}")
        return
    address, size = found[0]
    code = Path(os.environ["NUMBA_CACHE_DIR"]) / "code.bin"
    code.write_bytes(ctypes.string_at(address, size))
    listing = subprocess.run(["objdump", "-D", "-b", "binary", "-mi386:x86-64",
                              f"--adjust-vma={address:#x}", str(code)], capture_output=True,
                             text=True, check=True).stdout
    ips = subprocess.run(["perf", "script", "-i", str(data), "-F", "ip"],
                         capture_output=True, text=True, check=True).stdout.split()
    counts: dict[int, int] = {}
    for ip in ips:
        at = int(ip, 16)
        if address <= at < address + size:
            counts[at] = counts.get(at, 0) + 1
    total = sum(counts.values())
    print(f"{wanted}: {total} samples of {len(ips)}; instructions with ≥ 0.7 % of them")
    lines = [line for line in listing.splitlines() if re.match(r"\s+[0-9a-f]+:", line)]
    for k, line in enumerate(lines):
        at = int(line.split(":")[0], 16)
        share = counts.get(at, 0) / max(total, 1)
        if share >= 0.007:
            for before in lines[max(k - 2, 0):k]:
                print(f"          {before.strip()[:90]}")
            print(f"  {100 * share:5.1f} % {line.strip()[:90]}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=sorted(PROFILES), default="rectangular")
    parser.add_argument("--seconds", type=float, default=15.0)
    parser.add_argument("--annotate", metavar="FUNCTION",
                        help="also the instructions of this function, e.g. '_grid2(corners)'")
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
    if args.annotate:
        annotate(data, args.annotate)
    shutil.rmtree(os.environ["NUMBA_CACHE_DIR"], ignore_errors=True)


if __name__ == "__main__":
    main()
