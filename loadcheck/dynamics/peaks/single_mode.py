"""Segments solved outright: undamped, a constant P and one oscillating mode.

|q| = |c0 + a·cos(ωτ + φ)| peaks at |c0| + a where cos(ωτ + φ) = sign(c0), or at the
opposite crest or an end (the FEM 1.001 rope force: no search at all).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates
from loadcheck.dynamics.peaks.coordinate import Coordinate, mode_sum
from loadcheck.dynamics.peaks.tuning import PHASE_WRAP


def single_mode_segments(row: Coordinate) -> NDArray[np.bool_]:
    """Segments solved in closed form: undamped, constant P, at most one mode in q."""
    if not row.undamped:
        return np.zeros(row.length.shape, dtype=bool)
    few_modes = mode_sum((row.osc != 0).astype(np.intp)) <= 1
    if row.degree:
        few_modes &= (row.poly[1] == 0) & (row.poly[2] == 0) & (row.poly[3] == 0)
    return few_modes & (row.length > 0)


def solve_single_mode(
    row: Coordinate,
    analytic: NDArray[np.bool_],
    start_values: FloatArray,
    end_values: FloatArray,
    search: Candidates,
) -> None:
    """Exact maxima of |c0 + a·cos(ωτ + φ)| on [0, L]: crests where cos = ±1, else ends.

    The first crest of each kind after τ = 0 is the earliest of its (equal) repetitions.
    An end is offered as a value (it is a knot, the neighbour segment holds its crest,
    or the window's end, already a candidate).
    """
    segment, case = np.nonzero(analytic)
    c0 = row.poly[0, segment, case]
    osc = row.osc[:, segment, case]  # (M, m), one nonzero entry at most
    mode = np.argmax(np.abs(osc), axis=0)
    g = osc[mode, np.arange(case.size)]
    amplitude = np.abs(g)
    phase = np.angle(g)
    omega = row.lam[mode, case].imag
    length = row.length[segment, case]
    oscillates = (amplitude > 0) & (omega > 0)
    safe_omega = np.where(oscillates, omega, 1.0)
    two_pi = 2 * np.pi
    for target, height in (
        (np.where(c0 < 0, np.pi, 0.0), np.abs(c0) + amplitude),  # cos = sign(c0)
        (np.where(c0 < 0, 0.0, np.pi), np.abs(np.abs(c0) - amplitude)),  # the other crest
    ):
        angle = np.mod(target - phase, two_pi)
        angle = np.where(angle > two_pi * (1 - PHASE_WRAP), 0.0, angle)
        tau = angle / safe_omega
        if np.any(c0 == 0):  # both crests are equal when c0 = 0: the first of the two
            other = np.mod(target + np.pi - phase, two_pi)
            other = np.where(other > two_pi * (1 - PHASE_WRAP), 0.0, other) / safe_omega
            tau = np.where(c0 == 0, np.minimum(tau, other), tau)
        hit = oscillates & (tau <= length)
        search.crest(case[hit], segment[hit], tau[hit], height[hit])
    search.offer(case, segment, np.zeros(case.size), np.abs(start_values[segment, case]))
    search.offer(case, segment, length, np.abs(end_values[segment, case]))
