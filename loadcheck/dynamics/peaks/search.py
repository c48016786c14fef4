"""`peak_abs`: the search's steps in order, over a batch of cases (`loadcheck.dynamics.peaks`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics import solver
from loadcheck.dynamics.closed_form import ModalSegments, modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray
from loadcheck.dynamics.modal import ModalSystem
from loadcheck.dynamics.peaks.bounds import knot_and_end_values, segment_bounds
from loadcheck.dynamics.peaks.candidates import Candidates, concat
from loadcheck.dynamics.peaks.coordinate import Coordinate, IndexArray
from loadcheck.dynamics.peaks.grid import Grid, Tables, target_step
from loadcheck.dynamics.peaks.refine import refine_roots, subdivide
from loadcheck.dynamics.peaks.single_mode import single_mode_segments, solve_single_mode
from loadcheck.dynamics.peaks.tuning import BLOCK, MAX_ROUNDS


@dataclass(frozen=True)
class Peak:
    """Global maximum of |q_dof(t)| over [0, t_end] per case.

    ``t_max`` (n_cases,) the earliest crest within `TIE_TOLERANCE` of the maximum;
    ``q``, ``q_dot`` (n_cases, n) every coordinate at t_max; ``value`` (n_cases,) =
    q_dof(t_max), signed; ``solver`` the path that searched it (`loadcheck.dynamics.solver`).
    """

    t_max: FloatArray
    q: FloatArray
    q_dot: FloatArray
    value: FloatArray
    solver: str = "numpy"


def peak_abs(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, dof: int, t_end: ArrayLike
) -> Peak:
    """Global max of |q_dof(t)| over [0, t_end] per case, from rest at t = 0.

    Exact closed form with analytic refinement (`loadcheck.dynamics.peaks`); the value is
    correct to rounding, far inside 1e-9 relative; of crests within `TIE_TOLERANCE` of each
    other the earliest is reported. Knots must not be negative.
    """
    table = modal_segments(system, load, excitation)
    source = (np.zeros(table.n_cases, dtype=np.intp) if system.n_cases == 1
              else system.source)
    return peak_of_table(table, source, dof, t_end)


def peak_of_table(table: ModalSegments, source: IndexArray | None, dof: int,
                  t_end: ArrayLike) -> Peak:
    """`peak_abs` of a closed-form table (`modal_segments`, or a t_B sweep's rows built
    by superposition, `loadcheck.dynamics.coast_time.CycleTables`); ``source`` as
    `search_coordinate`'s (None: every case its own)."""
    n_cases = table.n_cases
    n_dof = table.n_dof
    if not 0 <= dof < n_dof:
        raise ValueError(f"dof {dof} is not a coordinate of a {n_dof}-DOF system")
    if np.any(table.t_start < 0):
        raise ValueError("excitation knots must not be negative (the window starts at 0)")
    window = np.broadcast_to(np.asarray(t_end, dtype=float), (n_cases,)).copy()
    if np.any(~np.isfinite(window)) or np.any(window <= 0):
        raise ValueError("the end of the window t_end must be positive and finite")
    row = Coordinate.of(table, dof, window)
    segment, tau, path = search_coordinate(row, window, source)
    case = np.arange(n_cases)
    rest = segment < 0  # nothing but rest in the window: q = 0 throughout
    t_max = np.where(rest, 0.0, row.t_start[np.maximum(segment, 0), case] + tau)
    q, q_dot = table.evaluate(case, segment + 1, np.where(rest, 0.0, tau), orders=1)
    return Peak(t_max=t_max, q=q, q_dot=q_dot, value=q[:, dof], solver=path)


def search_coordinate(row: Coordinate, window: FloatArray, source: IndexArray
                      ) -> tuple[IndexArray, FloatArray, str]:
    """(segment, τ) of each case's earliest top crest of any `Coordinate`, and the path
    that searched it: the one `loadcheck.dynamics.solver` chooses for that many cases.
    ``source`` (n,): cases with equal entries (one decomposed system) share phasor tables.
    """
    path = solver.choose(row.n_cases)
    if path == "compiled":
        from loadcheck.dynamics.peaks.compiled import earliest_top_crest

        segment, tau = earliest_top_crest(row, window)
    else:
        segment, tau = _numpy_search(row, window, source)
    solver.record(path, row.n_cases)
    return segment, tau, path


def _numpy_search(
    row: Coordinate, window: FloatArray, source: IndexArray
) -> tuple[IndexArray, FloatArray]:
    """The numpy path (the reference): (segment, τ) of each case's earliest top crest."""
    n_cases = row.n_cases
    search = Candidates.empty(n_cases)

    start_values, end_values = knot_and_end_values(row, window, search)
    bound, curvature, third = segment_bounds(row)
    analytic = single_mode_segments(row)
    if np.any(analytic):
        solve_single_mode(row, analytic, start_values, end_values, search)
    step = target_step(row, window)
    counts = np.ceil(row.length / step).astype(np.intp)  # j·h < L; 0 for L = 0
    gridded = (counts > 0) & ~analytic
    blocks = -(-counts // BLOCK)
    tables = Tables.of(row, step, source, int(np.max(blocks[gridded], initial=0)))
    grid = Grid(row, tables, step, counts, bound, curvature, third, end_values)

    # the most promising segment of each case first, refined to its crests (a high best
    # value prunes the most), then the rest that can still matter
    score = np.where(gridded, bound, -np.inf)
    first = np.zeros_like(gridded)
    first[np.argmax(score, axis=0), np.arange(n_cases)] = True
    for selection in (first & gridded, ~first & gridded):
        selection &= bound > search.limit(slice(None))
        grid.sample(np.where(selection, blocks, 0), search)
        ambiguous = concat(search.ambiguous, 4)
        for _ in range(MAX_ROUNDS):
            if ambiguous[0].size == 0:
                break
            ambiguous = subdivide(row, ambiguous, curvature, third, search)
        refine_roots(row, concat(search.brackets, 9), search)
        search.ambiguous, search.brackets = [], []

    return search.earliest_top_crest(row, window)

