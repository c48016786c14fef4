"""Steps 2–3 of the search: which grid intervals could hold the maximum, and which of
those hold exactly one crest (a bracket for the refinement) or need subdividing."""

from __future__ import annotations

import numpy as np

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates
from loadcheck.dynamics.peaks.coordinate import IndexArray
from loadcheck.dynamics.peaks.tuning import FLAT_TOLERANCE


def screen(
    case: IndexArray,
    segment: IndexArray,
    ends: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
                FloatArray, FloatArray],
    curvature: FloatArray,
    third: FloatArray,
    search: Candidates,
) -> None:
    """Sort intervals [τ_a, τ_b] of (case, segment) into ambiguous ones and brackets.

    ``ends`` = (τ_a, τ_b, q_a, q_b, q̇_a, q̇_b, q̈_a, q̈_b), 1-D arrays. An interval is kept
    if it could reach the best value: by the gain bound M2·w²/8 above its higher end, or
    (tighter) by the Taylor polynomial of degree 2 from each end over its half plus
    M3·(w/2)³/6. A kept interval holds at most one zero of q̇ if q̈ keeps its sign there
    (same sign at both ends and |q̈(a)| + |q̈(b)| > M3·w), or if both |q̇| at the ends
    exceed M3·w²/2 (then q̇ stays near its chord). Adds (case, segment, τ_a, τ_b) of the
    ambiguous intervals, and of the single-root brackets with their ends' q̇, q̈ and
    their bound on |q|, to ``search``.
    """
    tau_a, tau_b, q_a, q_b, slope_a, slope_b, bend_a, bend_b = ends
    width = tau_b - tau_a
    pair = segment * curvature.shape[1] + case
    m2 = curvature.reshape(-1)[pair]
    m3 = third.reshape(-1)[pair]
    sign_a, sign_b = np.sign(q_a), np.sign(q_b)
    magnitude_a, magnitude_b = np.abs(q_a), np.abs(q_b)
    half = width / 2
    taylor = np.maximum(
        _quadratic_reach(magnitude_a, sign_a * slope_a, sign_a * bend_a, half),
        _quadratic_reach(magnitude_b, -sign_b * slope_b, sign_b * bend_b, half),
    ) + m3 * half**3 / 6
    reach = np.minimum(np.maximum(magnitude_a, magnitude_b) + m2 * width**2 / 8, taylor)
    keep = (reach > search.limit(case)) & (width > 0)
    monotone = (np.sign(bend_a) == np.sign(bend_b)) & (np.abs(bend_a) + np.abs(bend_b) > m3 * width)
    near_chord = np.minimum(np.abs(slope_a), np.abs(slope_b)) > m3 * width**2 / 2
    clear = monotone | near_chord
    # A flat stretch (e.g. near-critical damping settling on its static value) keeps every
    # interval near the best value ambiguous round after round. Once an ambiguous
    # interval cannot rise more than FLAT_TOLERANCE·best above its ends, its ends (true
    # values, offered) settle it: record them as candidates and stop dividing it.
    higher_end = np.maximum(magnitude_a, magnitude_b)
    flat = keep & ~clear & (reach - higher_end <= FLAT_TOLERANCE * search.best[case])
    if np.any(flat):
        f = np.nonzero(flat)[0]
        search.crest(np.concatenate([case[f], case[f]]), np.concatenate([segment[f]] * 2),
                     np.concatenate([tau_a[f], tau_b[f]]),
                     np.concatenate([magnitude_a[f], magnitude_b[f]]))
    ambiguous = np.nonzero(keep & ~clear & ~flat)[0]
    search.ambiguous.append((case[ambiguous], segment[ambiguous], tau_a[ambiguous],
                             tau_b[ambiguous]))
    single = np.nonzero(keep & clear & (slope_a * slope_b <= 0)
                        & ((slope_a != 0) | (slope_b != 0)))[0]
    search.brackets.append((
        case[single], segment[single], tau_a[single], tau_b[single], slope_a[single],
        slope_b[single], bend_a[single], bend_b[single], reach[single],
    ))


def _quadratic_reach(
    value: FloatArray, slope: FloatArray, bend: FloatArray, span: FloatArray
) -> FloatArray:
    """max of |v + s·δ + b·δ²/2| over δ in [0, span] (the Taylor part of a bound).

    Called with v = |q| at an interval's end and s, b the slope and curvature of
    sign(q)·q towards the interval's inside (so that the remainder M3·δ³/6 completes a
    rigorous bound on |q| over the half next to that end).
    """
    end = np.abs(value + span * (slope + span * bend / 2))
    with np.errstate(divide="ignore", invalid="ignore"):  # b = 0: no vertex, never inside
        vertex = -slope / bend
        top = np.abs(value + vertex * (slope + vertex * bend / 2))
    inside = (vertex > 0) & (vertex < span)
    return np.maximum(np.maximum(np.abs(value), end), np.where(inside, top, 0.0))

