"""Step 0 of the search: free lower bounds (true values at the knots and the window's end)
and rigorous upper bounds on |q|, |q̈| and |q⃛| per segment."""

from __future__ import annotations

import numpy as np

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates
from loadcheck.dynamics.peaks.coordinate import Coordinate, IndexArray, mode_sum
from loadcheck.dynamics.peaks.tuning import BOUND_SLACK


def knot_and_end_values(
    row: Coordinate, window: FloatArray, search: Candidates
) -> tuple[FloatArray, FloatArray]:
    """q at the start and at the end (inside the window) of every segment, (S, n) each.

    Start values are P(0) + Σ Re(G_i): no trigonometry. A segment's end is the next one's
    start (q is continuous), except for the segment the window ends in, evaluated there:
    that point is a candidate for t_max (a maximum at the edge of the window). All are
    true values of q and raise the best values.

    With ``row.jumps`` (q may jump at a knot) see `_one_sided_limits`.
    """
    n = row.n_cases
    case = np.arange(n)
    start = row.poly[0] + mode_sum(row.osc.real)
    if row.jumps:
        return start, _one_sided_limits(row, window, start, search)
    inside = row.t_start <= window
    last = np.count_nonzero(inside, axis=0) - 1  # the segment holding t_end (−1: rest)
    held = last >= 0
    end = np.zeros_like(start)
    end[:-1] = start[1:]
    c, s = case[held], last[held]
    tau_end = window[held] - row.t_start[s, c]
    at_end = row.at(c, s, tau_end, 0)[0]
    end[s, c] = at_end
    magnitude = np.where(inside, np.abs(start), 0.0)
    top = np.argmax(magnitude, axis=0)
    search.offer_distinct(case, top, np.zeros(n), magnitude[top, case])
    search.crest(c, s, tau_end, np.abs(at_end))
    return start, end


def _one_sided_limits(row: Coordinate, window: FloatArray, start: FloatArray,
                      search: Candidates) -> FloatArray:
    """End values of a coordinate that may jump at its knots, and its knot candidates.

    A segment's end value is its own closed form at τ = L (its left limit). At every knot
    inside the window the values there are the left limit (of the last segment of
    positive length before it; the rest, 0, before the first knot) and the right limit
    (the start of the last segment starting there: of repeated knots the last entry
    counts, `Excitation`); the larger in magnitude is a crest, the right limit where the
    two are equal (the excitation is right-continuous: the knot's own value). Both carry
    the knot's time (`Coordinate.crest_time`), so of candidates at one time the tie rule
    (`Candidates.earliest_top_crest`) keeps the larger. The window's end, inside a
    segment, is that segment's left limit there. All are true values of q.
    """
    n = row.n_cases
    case = np.arange(n)
    inside = row.t_start <= window
    positive = row.length > 0  # inside the window only
    end = start.copy()
    s_end, c_end = np.nonzero(positive)
    end[s_end, c_end] = row.at(c_end, s_end, row.length[s_end, c_end], 0)[0]
    n_segments = row.t_start.shape[0]
    holds = inside.copy()  # the last segment starting at its knot
    holds[:-1] &= row.t_start[1:] != row.t_start[:-1]
    left_value = np.zeros(n)  # the left limit at the next knot: the rest's 0 at first
    left_segment = np.full(n, -1, dtype=np.intp)
    left_tau = np.zeros(n)
    found: list[tuple[IndexArray, IndexArray, FloatArray, FloatArray]] = []
    for s in range(n_segments):
        right = np.abs(start[s])
        keep_left = left_value > right
        c = np.nonzero(holds[s])[0]
        left_wins = keep_left[c]
        found.append((c, np.where(left_wins, left_segment[c], s),
                      np.where(left_wins, left_tau[c], 0.0),
                      np.where(left_wins, left_value[c], right[c])))
        p = positive[s]
        left_value = np.where(p, np.abs(end[s]), left_value)
        left_segment = np.where(p, s, left_segment)
        left_tau = np.where(p, row.length[s], left_tau)
    last = np.count_nonzero(inside, axis=0) - 1  # the segment holding t_end
    c = np.nonzero((last >= 0) & positive[np.maximum(last, 0), case])[0]
    found.append((c, left_segment[c], left_tau[c], left_value[c]))
    crest_case, crest_segment, crest_tau, crest_value = (
        np.concatenate([f[i] for f in found]) for i in range(4))
    search.crest(crest_case, crest_segment, crest_tau, crest_value)
    return end


def segment_bounds(row: Coordinate) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Bounds on |q|, |q̈| and |q⃛| over each segment, (S, n) each.

    |P| plus Σ|G_i| (the envelopes e^{−ζωτ} are ≤ 1), times |λ_i|² and |λ_i|³ for the
    derivatives; the polynomial's part bounded term by term over the segment's length.
    """
    poly = row.poly
    lengths = row.length
    amplitude = np.abs(row.osc)  # (M, S, n)
    omega = np.abs(row.lam)[:, None, :]
    magnitude = np.abs(poly[0]) + mode_sum(amplitude)
    second = amplitude * omega**2
    curvature = mode_sum(second)
    third = mode_sum(second * omega)
    if row.degree:
        absolute = np.abs(poly)
        magnitude += lengths * (absolute[1] + lengths * (absolute[2] + lengths * absolute[3]))
        curvature += np.maximum(np.abs(2 * poly[2]), np.abs(2 * poly[2] + 6 * poly[3] * lengths))
        third += 6 * absolute[3]
    slack = 1 + BOUND_SLACK
    return magnitude * slack, curvature * slack, third * slack
