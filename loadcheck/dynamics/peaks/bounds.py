"""Step 0 of the search: free lower bounds (true values at the knots and the window's end)
and rigorous upper bounds on |q|, |q̈| and |q⃛| per segment."""

from __future__ import annotations

import numpy as np

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates
from loadcheck.dynamics.peaks.coordinate import Coordinate, mode_sum
from loadcheck.dynamics.peaks.tuning import BOUND_SLACK


def knot_and_end_values(
    row: Coordinate, window: FloatArray, search: Candidates
) -> tuple[FloatArray, FloatArray]:
    """q at the start and at the end (inside the window) of every segment, (S, n) each.

    Start values are P(0) + Σ Re(G_i): no trigonometry. A segment's end is the next one's
    start (q is continuous), except for the segment the window ends in, evaluated there:
    that point is a candidate for t_max (a maximum at the edge of the window). All are
    true values of q and raise the best values.
    """
    n = row.n_cases
    case = np.arange(n)
    start = row.poly[0] + mode_sum(row.osc.real)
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
