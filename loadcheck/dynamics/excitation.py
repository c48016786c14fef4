"""`Excitation`: a batch of piecewise-linear scalar functions s(t) (steps and ramps)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Excitation:
    """A piecewise-linear scalar s(t) per case (steps and ramps), vectorised over cases.

    ``t_knots``, ``values``, ``slopes``: shape (n_cases, n_knots), knots ascending. On
    [t_k, t_k+1) s(t) = values[:, k] + slopes[:, k]·(t − t_k); for t ≥ t_last s holds
    values[:, -1] (slopes[:, -1] must be 0); s = 0 before t_0. s is right-continuous, so
    of repeated knots (zero-length segments) the last entry counts.
    """

    t_knots: FloatArray
    values: FloatArray
    slopes: FloatArray

    def __post_init__(self) -> None:
        t = np.atleast_2d(np.asarray(self.t_knots, dtype=float))
        v = np.broadcast_to(np.asarray(self.values, dtype=float), t.shape).copy()
        s = np.broadcast_to(np.asarray(self.slopes, dtype=float), t.shape).copy()
        if t.shape[1] < 1:
            raise ValueError("an excitation needs at least one knot")
        if not np.all(np.isfinite(t)) or not np.all(np.isfinite(v)) or not np.all(np.isfinite(s)):
            raise ValueError("excitation knots, values and slopes must be finite")
        if np.any(np.diff(t, axis=1) < 0):
            raise ValueError("excitation knots must be ascending")
        if np.any(s[:, -1] != 0):
            raise ValueError("the slope after the last knot must be 0 (s holds its last value)")
        object.__setattr__(self, "t_knots", t)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "slopes", s)

    @property
    def n_cases(self) -> int:
        """Number of cases in the batch."""
        return int(self.t_knots.shape[0])

    @property
    def n_knots(self) -> int:
        """Number of knots per case (equal across the batch, padded if need be)."""
        return int(self.t_knots.shape[1])

    @property
    def end_time_s(self) -> FloatArray:
        """End of the motion: the last knot of each case, shape (n_cases,)."""
        return self.t_knots[:, -1]

    def segment_index(self, times: FloatArray) -> NDArray[np.intp]:
        """Index of the last knot ≤ t per case and time (−1 before the first knot)."""
        return np.sum(times[:, :, None] >= self.t_knots[:, None, :], axis=2) - 1

    def __call__(self, times: ArrayLike) -> FloatArray:
        """s(t) at ``times`` (n_times,) or (n_cases, n_times) → (n_cases, n_times)."""
        t = _as_case_times(times, self.n_cases)
        index = self.segment_index(t)
        safe = np.maximum(index, 0)
        knot = np.take_along_axis(self.t_knots, safe, axis=1)
        value = np.take_along_axis(self.values, safe, axis=1)
        slope = np.take_along_axis(self.slopes, safe, axis=1)
        return np.where(index >= 0, value + slope * (t - knot), 0.0)

    def shifted(self, delay_s: ArrayLike) -> Excitation:
        """s(t − delay) per case (delay shape () or (n_cases,))."""
        delay = np.asarray(delay_s, dtype=float).reshape(-1, 1)
        return Excitation(self.t_knots + delay, self.values, self.slopes)

    def scaled(self, factor: ArrayLike) -> Excitation:
        """factor·s(t) per case (factor shape () or (n_cases,))."""
        f = np.asarray(factor, dtype=float).reshape(-1, 1)
        return Excitation(
            np.broadcast_to(self.t_knots, np.broadcast_shapes(self.t_knots.shape, f.shape)),
            self.values * f,
            self.slopes * f,
        )

    def __neg__(self) -> Excitation:
        return Excitation(self.t_knots, -self.values, -self.slopes)

    def __add__(self, other: Excitation) -> Excitation:
        """Pointwise sum: knots are the union, values and slopes add."""
        n = max(self.n_cases, other.n_cases)
        knots = np.sort(
            np.concatenate(
                [
                    np.broadcast_to(self.t_knots, (n, self.n_knots)),
                    np.broadcast_to(other.t_knots, (n, other.n_knots)),
                ],
                axis=1,
            ),
            axis=1,
        )
        value = np.zeros_like(knots)
        slope = np.zeros_like(knots)
        for part in (self, other):
            full = part if part.n_cases == n else part._broadcast(n)
            index = full.segment_index(knots)
            safe = np.maximum(index, 0)
            at = np.take_along_axis(full.t_knots, safe, axis=1)
            v = np.take_along_axis(full.values, safe, axis=1)
            s = np.take_along_axis(full.slopes, safe, axis=1)
            value += np.where(index >= 0, v + s * (knots - at), 0.0)
            slope += np.where(index >= 0, s, 0.0)
        return Excitation(knots, value, slope)

    def _broadcast(self, n_cases: int) -> Excitation:
        shape = (n_cases, self.n_knots)
        return Excitation(
            np.broadcast_to(self.t_knots, shape),
            np.broadcast_to(self.values, shape),
            np.broadcast_to(self.slopes, shape),
        )

    def take(self, indices: ArrayLike) -> Excitation:
        """The cases at ``indices`` (repetition allowed)."""
        i = np.asarray(indices, dtype=np.intp)
        return Excitation(self.t_knots[i], self.values[i], self.slopes[i])

    @staticmethod
    def concatenate(parts: Sequence[Excitation]) -> Excitation:
        """Stack batches with possibly different knot counts.

        Shorter ones are padded by repeating their last knot with its value and zero
        slope, which leaves s(t) unchanged.
        """
        if not parts:
            raise ValueError("nothing to concatenate")
        width = max(p.n_knots for p in parts)
        knots, values, slopes = [], [], []
        for p in parts:
            pad = width - p.n_knots
            knots.append(np.pad(p.t_knots, ((0, 0), (0, pad)), mode="edge"))
            values.append(np.pad(p.values, ((0, 0), (0, pad)), mode="edge"))
            slopes.append(np.pad(p.slopes, ((0, 0), (0, pad))))
        return Excitation(
            np.concatenate(knots), np.concatenate(values), np.concatenate(slopes)
        )


def _as_case_times(times: ArrayLike, n_cases: int) -> FloatArray:
    """Times as shape (n_cases, n_times) from (n_times,) or (n_cases, n_times)."""
    t = np.asarray(times, dtype=float)
    if t.ndim == 0:
        t = t.reshape(1, 1)
    elif t.ndim == 1:
        t = t.reshape(1, -1)
    if t.shape[0] not in (1, n_cases):
        raise ValueError(f"times have {t.shape[0]} rows for {n_cases} cases")
    return np.broadcast_to(t, (n_cases, t.shape[1]))
