"""The compiled peak search (`kernel`), loaded on first use, with its cache folder.

numba caches the machine code beside the source (``__pycache__``) where the installation
is writable, else in ``$XDG_CACHE_HOME/loadcheck/numba`` (``~/.cache/loadcheck/numba``),
set here as ``NUMBA_CACHE_DIR`` before numba is imported (an explicit ``NUMBA_CACHE_DIR``
is kept). The first run on a machine compiles (30–80 s measured, minutes on a busy
machine) and says so.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

from loadcheck.dynamics import solver
from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.coordinate import Coordinate, IndexArray

COMPILING = "compiling the solver, first run only (about a minute)"


def cache_folder() -> Path:
    """Where numba keeps the compiled search."""
    configured = os.environ.get("NUMBA_CACHE_DIR")
    if configured:
        return Path(configured)
    here = Path(__file__).parent
    if os.access(here, os.W_OK) and (not (here / "__pycache__").exists()
                                     or os.access(here / "__pycache__", os.W_OK)):
        return here / "__pycache__"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "loadcheck" / "numba"


@cache
def _kernel() -> ModuleType:
    folder = cache_folder()
    if folder.name != "__pycache__":
        folder.mkdir(parents=True, exist_ok=True)
        os.environ["NUMBA_CACHE_DIR"] = str(folder)
    import numba.core.config

    if folder.name != "__pycache__":
        numba.core.config.CACHE_DIR = str(folder)  # numba may have been imported before
    from loadcheck.dynamics.peaks import kernel, tuning

    try:
        drop_stale(Path(kernel.search_batch._cache._cache_path), [Path(tuning.__file__)])
    except AttributeError:  # numba's internals moved: its own source check only
        pass
    if not _cached(kernel):
        solver.notify_compiling(COMPILING)
    return kernel


CONSTANTS_STAMP = "kernel-constants.sha256"
"""In the kernel's cache folder: the hash of the constants module it was compiled with."""


def drop_stale(folder: Path, sources: Sequence[Path], module: str = "kernel",
               stamp_name: str = CONSTANTS_STAMP) -> bool:
    """Remove a compiled module's cached machine code if it was compiled from other sources.

    numba checks a cached function against its own source file only, but the kernel
    compiles the constants of `loadcheck.dynamics.peaks.tuning` into its code (and the t_B
    loop `coast_kernel` the kernel and those constants): after an edit of such a module
    alone (an editable install) the old code would run on. The hash of ``sources`` is kept
    beside the cache (``stamp_name``); where it differs or is missing, the index and data
    files of ``module`` there are removed (compiled again at the first call) and the new
    hash written. A folder that cannot be written is left as it is. True where something
    was removed."""
    digest = hashlib.sha256(b"".join(path.read_bytes() for path in sources)).hexdigest()
    stamp = folder / stamp_name
    try:
        if stamp.read_text("ascii").strip() == digest:
            return False
    except OSError:
        pass  # no stamp yet: a cache from before it, or none
    removed = False
    try:
        for path in [*folder.glob(f"{module}.*.nbi"), *folder.glob(f"{module}.*.nbc")]:
            path.unlink()
            removed = True
        folder.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest + "\n", "ascii")
    except OSError:
        return removed
    return removed


def _cached(kernel: ModuleType) -> bool:
    """Whether numba has an index of the search's compiled code (a warm cache)."""
    try:
        path = Path(kernel.search_batch._cache._cache_path)
    except AttributeError:  # numba's internals moved: no notice rather than a failure
        return True
    return any(path.glob("kernel.search_batch-*.nbi"))


PARALLEL_FROM_CASES = 50_000
"""Batches from this size are split over the threads (`search_batch_parallel`). Measured
on the 2 shared cores of the development machine, threads did not pay below it (numba's
OpenMP start per call, and cores busy with other work); smaller batches run on one. On
whole batches of 8,000 (`tests/benchmarks/bench_solver.py`), 2 threads took 0.85–0.97 µs
per evaluation (wall) at load 3, about half the serial CPU time, but 1.3–1.5× the serial
wall time at load 6.7: they pay where the second core is free."""


def earliest_top_crest(row: Coordinate, window: FloatArray) -> tuple[IndexArray, FloatArray]:
    """(segment, τ) per case of the earliest crest within `TIE_TOLERANCE` of max |q|,
    segment −1 where q = 0 throughout: what the numpy path's `Candidates` ends with."""
    kernel = _kernel()
    n = row.n_cases
    segment = np.empty(n, dtype=np.int64)
    tau = np.empty(n)
    arrays = _arrays(row, window)
    if n >= PARALLEL_FROM_CASES and (threads := _threads()) > 1:
        kernel.search_batch_parallel(*arrays, 8 * threads, segment, tau, _TALLY)
    else:
        kernel.search_batch(*arrays, 0, n, segment, tau, _TALLY)
    return segment.astype(np.intp, copy=False), tau


def _arrays(row: Coordinate, window: FloatArray) -> tuple:
    """The kernel's arguments: the `Coordinate`'s arrays as they are (C order: copied
    only where a view is not), the window, the flags. The kernel reads case c's values
    across the rows (t_start[s, c], …): no transposed copies (they cost 5–6 % of the
    search, measured)."""
    return (
        np.ascontiguousarray(row.t_start, dtype=float),
        np.ascontiguousarray(row.length, dtype=float),
        np.ascontiguousarray(row.poly, dtype=float),
        np.ascontiguousarray(row.osc, dtype=complex),
        np.ascontiguousarray(row.lam, dtype=complex),
        np.ascontiguousarray(window, dtype=float), bool(row.undamped), int(row.degree),
        bool(row.jumps),
    )


_TALLY = np.zeros(3, dtype=np.int64)


def grid_points() -> tuple[int, int]:
    """Grid points on the grids of this process's compiled searches so far, and of those
    the points evaluated (the blocks' corners and the insides of blocks whose bound can
    reach the best value): what the block bounds save."""
    return int(_TALLY[0]), int(_TALLY[1])


def searched_again() -> int:
    """How often a compiled search of this process ran out of room in its workspace and
    searched the case again from the start with more (`kernel._chunk`)."""
    return int(_TALLY[2])


def _threads() -> int:
    import numba

    return int(numba.get_num_threads())
