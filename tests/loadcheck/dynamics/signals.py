"""Test-only operations on `Excitation`: its values s(t), a delayed copy, padded batches.

The production code never evaluates s(t) itself (the closed form works from the knots,
values and slopes); the tests use these to state what an excitation means.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics import Excitation


def values_at(excitation: Excitation, times: ArrayLike) -> np.ndarray:
    """s(t) at ``times`` (n_times,) or (n_cases, n_times) → (n_cases, n_times).

    Right-continuous: of repeated knots the last entry counts; s = 0 before the first
    knot; s holds its last value after the last one.
    """
    t = np.atleast_2d(np.asarray(times, dtype=float))
    t = np.broadcast_to(t, (excitation.n_cases, t.shape[1]))
    index = np.sum(t[:, :, None] >= excitation.t_knots[:, None, :], axis=2) - 1
    safe = np.maximum(index, 0)
    knot = np.take_along_axis(excitation.t_knots, safe, axis=1)
    value = np.take_along_axis(excitation.values, safe, axis=1)
    slope = np.take_along_axis(excitation.slopes, safe, axis=1)
    return np.where(index >= 0, value + slope * (t - knot), 0.0)


def shifted(excitation: Excitation, delay_s: ArrayLike) -> Excitation:
    """s(t − delay) per case (delay shape () or (n_cases,))."""
    delay = np.asarray(delay_s, dtype=float).reshape(-1, 1)
    return Excitation(excitation.t_knots + delay, excitation.values, excitation.slopes)


def concatenate(parts: Sequence[Excitation]) -> Excitation:
    """Stack batches with possibly different knot counts.

    Shorter ones are padded by repeating their last knot with its value and zero slope,
    which leaves s(t) unchanged.
    """
    width = max(p.n_knots for p in parts)
    knots, values, slopes = [], [], []
    for p in parts:
        pad = width - p.n_knots
        knots.append(np.pad(p.t_knots, ((0, 0), (0, pad)), mode="edge"))
        values.append(np.pad(p.values, ((0, 0), (0, pad)), mode="edge"))
        slopes.append(np.pad(p.slopes, ((0, 0), (0, pad))))
    return Excitation(np.concatenate(knots), np.concatenate(values), np.concatenate(slopes))
