"""The continuous t_B search of a whole batch in one compiled loop (`peaks.coast_kernel`):
the compiled path of `coast_time.worst_coast_time` and `combination.combination_sweep`.

The numpy driver (`coast_time.largest_over_coast_time`) stays the reference and the
fallback (cycles with rigid-body modes, ``LOADCHECK_SOLVER=numpy``, small searches). Here
each case's data are packed into one record (`coast_kernel._offsets`), the kernel runs the
same search case by case, and only the results come back. Loaded lazily, after the
compiled peak search has set numba's cache folder (`peaks.compiled`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

from loadcheck.dynamics import solver
from loadcheck.dynamics.excitation import FloatArray

THREADS_WAIT = ("OMP_WAIT_POLICY", "PASSIVE")
"""Set (where not set already) before numba starts its threads: between two parallel
loops the threads sleep instead of spinning. OpenMP's default spin kept a core busy
after each of the run's 80 or so loops: 1.4 s of a 10k run's 11 s CPU, taken from
whatever else runs, our own main thread included when the other core is busy (measured
interleaved, load 4.2–4.7: CPU 11.1–11.4 s spinning, 9.7–9.8 s sleeping). Waking the
threads costs microseconds per loop."""

SOURCES_STAMP = "coast_kernel-sources.sha256"
"""Beside the compiled t_B search's cache: the hash of the modules compiled into it."""


@cache
def coast_kernel() -> ModuleType:
    """The compiled t_B search, its cache checked against the modules compiled into it
    (numba checks a function against its own file only; this one compiles the peak
    search of `kernel` and the constants of `tuning` into its code)."""
    from loadcheck.dynamics.peaks import compiled

    os.environ.setdefault(*THREADS_WAIT)  # before numba's first parallel launch
    compiled._kernel()  # the cache folder, numba, the peak search's own cache check
    from loadcheck.dynamics.peaks import coast_kernel as module
    from loadcheck.dynamics.peaks import kernel, tuning

    try:
        folder = Path(module.search_batch._cache._cache_path)
    except AttributeError:  # numba's internals moved: its own source check only
        return module
    drop_stale(folder, [Path(kernel.__file__), Path(tuning.__file__), Path(module.__file__)])
    if not any(folder.glob("coast_kernel.search_batch-*.nbi")):
        solver.notify_compiling(compiled.COMPILING)
    return module


def drop_stale(folder: Path, sources: list[Path]) -> bool:
    """Remove the compiled t_B search's cached code where it was compiled from other
    sources (the stamp `SOURCES_STAMP` differs or is missing; `compiled.drop_stale`); True
    where removed."""
    from loadcheck.dynamics.peaks import compiled

    return compiled.drop_stale(folder, sources, "coast_kernel", SOURCES_STAMP)


@dataclass(frozen=True)
class CompiledTop:
    """Per case the worst t_B, the signed value there, its time t*, and (a coordinate's
    search) every coordinate and its rate at t*; the evaluations it took."""

    coast_time_s: FloatArray
    value: FloatArray
    t_max: FloatArray
    q: FloatArray
    q_dot: FloatArray
    evaluations: int


PARALLEL_FROM_CASES = 256
"""Batches from this many cases are split over the threads: a case costs some 100–300
evaluations of the peak search (0.3–1 ms), so the threads' start per call (well under a
millisecond) is paid many times over; the engine's chunks hold some 500–1,000 cases a
profile."""

PARALLEL_FROM_ROWS = 1024
"""Rows (`compiled_rows`) from this many are split over the threads: a row is one peak
search, some 2–3 µs, so a thousand rows pay the threads' start (tens of µs) many times
over; the listed t_B of an engine chunk are some 10,000 rows."""


def records(cycles, weights: FloatArray, rate_weights: FloatArray | None,
            modal_weights: FloatArray, modal_rate_weights: FloatArray | None,
            excitation_weight: FloatArray, window: FloatArray) -> np.ndarray:
    """One record per case (`coast_kernel._offsets`) from a `coast_time.CycleTables`:
    weights on the coordinates and on their rates (n, n_dof), on the modes (M, n), the
    excitation's weight and the window (n,)."""
    u_a, u_d = cycles.u_a, cycles.u_d
    a, d = cycles.accelerating, cycles.braking
    n = a.n_cases
    n_modes = u_a.lam.shape[0]
    n_dof = u_a.modes.shape[0]
    zeros_dof = np.zeros((n, n_dof))
    zeros_modes = np.zeros((n, n_modes))

    def pairs(z: np.ndarray) -> np.ndarray:  # complex (…, n) → (n, …, 2) as floats
        moved = np.moveaxis(z, -1, 0)
        return np.stack([moved.real, moved.imag], axis=-1).reshape(n, -1)

    parts = [
        np.column_stack([cycles.speed_rad_s, cycles.acceleration_rad_s2, window,
                         excitation_weight]),
        a.t_knots, a.values, a.slopes, d.t_knots, d.values, d.slopes,
        pairs(u_a.lam),
        np.moveaxis(u_a.modes, -1, 0).reshape(n, -1),
        modal_weights.T,
        zeros_modes if modal_rate_weights is None else modal_rate_weights.T,
        weights, zeros_dof if rate_weights is None else rate_weights,
        np.moveaxis(u_a.poly, -1, 0).reshape(n, -1),
        pairs(u_a.amplitude),
        np.moveaxis(u_d.poly, -1, 0).reshape(n, -1),
        pairs(u_d.amplitude),
        pairs(cycles.braking_rotation),
    ]
    return np.ascontiguousarray(np.concatenate(parts, axis=1))


def compiled_top(cycles, weights: FloatArray, modal_weights: FloatArray,
                 excitation_weight: FloatArray, window: FloatArray, low: FloatArray,
                 high: FloatArray, periods: FloatArray, dof: int, combination: bool,
                 constants: tuple[np.ndarray, np.ndarray],
                 listed: tuple[np.ndarray, FloatArray] | None = None,
                 rate_weights: FloatArray | None = None,
                 modal_rate_weights: FloatArray | None = None) -> CompiledTop:
    """`coast_time.largest_over_coast_time` of a batch in one compiled loop, with the
    evaluation of `coast_time.coast_time_problem` (``combination`` False: |q_dof|) or of
    `combination.combination_problem` (True: |w·q + v·q̇ + c·φ̈|, ``rate_weights`` v on
    the coordinates' rates and ``modal_rate_weights`` on the modes, None: 0). ``cycles`` a
    usable `coast_time.CycleTables`; ``constants`` the search's
    (`coast_time.compiled_constants`, with its tolerance on t_B); ``listed`` (case, t_B)
    rows evaluated with the first grid."""
    from loadcheck.dynamics.peaks import compiled

    kernel = coast_kernel()
    n = low.size
    u_a = cycles.u_a
    n_modes, n_dof = u_a.lam.shape[0], u_a.modes.shape[0]
    k_a, k_d = cycles.accelerating.n_knots, cycles.braking.n_knots
    packed = records(cycles, weights, rate_weights, modal_weights, modal_rate_weights,
                     excitation_weight, window)
    if packed.shape[1] != kernel.record_size(n_modes, n_dof, k_a, k_d):
        raise RuntimeError("t_B search: a case's record has the wrong size (internal)")
    if listed is None:
        flat, starts = np.zeros(0), np.zeros(n + 1, dtype=np.int64)
    else:
        order = np.argsort(listed[0], kind="stable")
        flat = np.ascontiguousarray(listed[1][order], dtype=float)
        starts = np.searchsorted(listed[0][order], np.arange(n + 1)).astype(np.int64)
    settings, limits = constants
    out = np.zeros((n, 3 + 2 * n_dof))
    tally = compiled._TALLY  # the compiled searches' tally (`compiled.grid_points`)
    searched = (kernel.COORDINATE if not combination
                else kernel.COMBINATION if rate_weights is None else kernel.RATED)
    arguments = (packed, n_modes, n_dof, k_a, k_d, searched, bool(u_a.undamped),
                 int(dof), np.ascontiguousarray(low, dtype=float),
                 np.ascontiguousarray(high, dtype=float),
                 np.ascontiguousarray(periods, dtype=float), flat, starts, settings, limits)
    if n >= PARALLEL_FROM_CASES and (threads := _threads()) > 1:
        evaluations = kernel.search_batch_parallel(*arguments, 8 * threads, out, tally)
    else:
        evaluations = kernel.search_batch(*arguments, out, tally)
    if evaluations < 0:
        raise RuntimeError("t_B search: a new point lies before the interval it was "
                           "computed for (please report this input)")
    solver.record("compiled", int(evaluations))
    return CompiledTop(coast_time_s=out[:, 0], value=out[:, 1], t_max=out[:, 2],
                       q=out[:, 3:3 + n_dof], q_dot=out[:, 3 + n_dof:],
                       evaluations=int(evaluations))


def compiled_rows(cycles, dof: int, window: FloatArray, case: np.ndarray, coast: FloatArray,
                  constants: tuple[np.ndarray, np.ndarray]
                  ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
                             FloatArray]:
    """Rows (case, t_B) of |q_dof| evaluated as the compiled loop evaluates them (the same
    bits as its results): (|q_dof|, its slope over t_B, the signed value, t_max, q and q̇
    at t_max); ``constants`` as `compiled_top`'s (the tolerance unused: rows only)."""
    from loadcheck.dynamics.peaks import compiled

    kernel = coast_kernel()
    u_a = cycles.u_a
    n_modes, n_dof = u_a.lam.shape[0], u_a.modes.shape[0]
    n = cycles.accelerating.n_cases
    unit = np.zeros((n, n_dof))
    unit[:, dof] = 1.0
    packed = records(cycles, unit, None, u_a.modes[dof], None, np.zeros(n), window)
    out = np.zeros((case.size, 4 + 2 * n_dof))
    settings, _limits = constants
    arguments = (packed, n_modes, n_dof, cycles.accelerating.n_knots,
                 cycles.braking.n_knots, kernel.COORDINATE, bool(u_a.undamped), int(dof),
                 np.ascontiguousarray(case, dtype=np.int64),
                 np.ascontiguousarray(coast, dtype=float), settings)
    if case.size >= PARALLEL_FROM_ROWS and (threads := _threads()) > 1:
        kernel.evaluate_rows_parallel(*arguments, 8 * threads, out, compiled._TALLY)
    else:
        kernel.evaluate_rows(*arguments, out, compiled._TALLY)
    solver.record("compiled", int(case.size))
    return (out[:, 0], out[:, 1], out[:, 2], out[:, 3], out[:, 4:4 + n_dof],
            out[:, 4 + n_dof:])


def _threads() -> int:
    import numba

    return int(numba.get_num_threads())
