"""Refinement: subdividing ambiguous intervals, and the crest in each single-root bracket
by a safeguarded Halley iteration on q̇ = 0."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates, concat
from loadcheck.dynamics.peaks.coordinate import Coordinate
from loadcheck.dynamics.peaks.screen import screen
from loadcheck.dynamics.peaks.tuning import (
    HERMITE_STEPS,
    NEWTON_ITERATIONS,
    NEWTON_STEP_TOLERANCE,
    NEWTON_STEP_ULPS,
    SUBDIVISIONS,
)


def subdivide(
    row: Coordinate,
    intervals: tuple[NDArray, ...],
    curvature: FloatArray,
    third: FloatArray,
    search: Candidates,
) -> tuple[NDArray, ...]:
    """Sample ambiguous intervals finer and screen them again; the new ambiguous ones."""
    case, segment, start, stop = intervals
    fractions = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    tau = start[:, None] + (stop - start)[:, None] * fractions[None, :]
    cases = np.broadcast_to(case[:, None], tau.shape).ravel()
    segments = np.broadcast_to(segment[:, None], tau.shape).ravel()
    q, q_dot, q_ddot = (v.reshape(tau.shape) for v in row.at(cases, segments, tau.ravel(), 2))
    search.offer(cases, segments, tau.ravel(), np.abs(q).ravel())
    search.ambiguous = []
    left, right = (slice(None), slice(None, -1)), (slice(None), slice(1, None))
    screen(
        np.repeat(case, SUBDIVISIONS), np.repeat(segment, SUBDIVISIONS),
        tuple(a[part].ravel() for a in (tau, q, q_dot, q_ddot) for part in (left, right)),
        curvature, third, search,
    )
    return concat(search.ambiguous, 4)


def refine_roots(row: Coordinate, brackets: tuple[NDArray, ...], search: Candidates) -> None:
    """Safeguarded Halley iteration on q̇ = 0 in each single-root bracket; records the crests.

    Brackets that can no longer reach the best value (raised since they were found) are
    dropped first. From the Hermite start (error ≈ (ωh)³·h/400) one step leaves an error
    of order its cube, so an iteration usually ends after two evaluations of q … q⃛; the
    value at the root is the Taylor polynomial about the last point (error ∝ step⁴).
    """
    live = brackets[8] > search.limit(brackets[0])
    case, segment, low, high, f_low, f_high, g_low, g_high = (
        np.array(a[live]) for a in brackets[:8]
    )
    if case.size == 0:
        return
    width = high - low
    x = low + width * _hermite_root(f_low, f_high, g_low * width, g_high * width)
    value = np.zeros(case.size)
    active = np.arange(case.size)
    for _ in range(NEWTON_ITERATIONS):
        if active.size == 0:
            break
        c, s, xa = case[active], segment[active], x[active]
        q, f, slope, bend = row.at(c, s, xa, orders=3)
        same = np.sign(f) == np.sign(f_low[active])
        low[active] = np.where(same, xa, low[active])
        f_low[active] = np.where(same, f, f_low[active])
        high[active] = np.where(same, high[active], xa)
        denominator = 2 * slope * slope - f * bend
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(denominator != 0, 2 * f * slope / denominator, np.inf)
            step = np.where(np.isfinite(step) & (np.abs(step) < width[active]), step,
                            np.where(slope != 0, f / slope, np.inf))
        trial = xa - step
        lo, hi = low[active], high[active]
        inside = (trial >= lo) & (trial <= hi)
        # A Halley step below NEWTON_STEP_TOLERANCE·h leaves an error of order its cube
        # (times (ωh)²): far below rounding in the value and in t_max, so stop there.
        tolerance = np.maximum(NEWTON_STEP_ULPS * np.finfo(float).eps * np.abs(xa),
                               NEWTON_STEP_TOLERANCE * width[active])
        done = ((np.abs(step) <= tolerance) & inside) | (f == 0) | (hi - lo <= tolerance)
        exact = np.where(f == 0, 0.0, np.where(inside, -step, 0.0))
        value[active] = q + exact * (f + exact * (slope / 2 + exact * bend / 6))
        x[active] = np.where(inside, trial, np.where(done, xa, 0.5 * (lo + hi)))
        active = active[~done]
    search.crest(case, segment, x, np.abs(value))


def _hermite_root(
    f_a: FloatArray, f_b: FloatArray, g_a: FloatArray, g_b: FloatArray
) -> FloatArray:
    """Root θ in [0, 1] of the cubic Hermite interpolant of q̇ (values f, slopes g·h).

    A start for the iteration accurate to O(h⁴), found by a few Newton steps on the cubic
    from the chord's root; falls back to the chord's root where they stray.
    """
    theta = f_a / (f_a - f_b)
    chord = theta
    for _ in range(HERMITE_STEPS):
        t2, t3 = theta**2, theta**3
        value = ((2 * t3 - 3 * t2 + 1) * f_a + (t3 - 2 * t2 + theta) * g_a
                 + (3 * t2 - 2 * t3) * f_b + (t3 - t2) * g_b)
        slope = ((6 * t2 - 6 * theta) * (f_a - f_b) + (3 * t2 - 4 * theta + 1) * g_a
                 + (3 * t2 - 2 * theta) * g_b)
        with np.errstate(divide="ignore", invalid="ignore"):
            theta = theta - value / slope
        theta = np.where(np.isfinite(theta) & (theta > 0) & (theta < 1), theta, chord)
    return theta

