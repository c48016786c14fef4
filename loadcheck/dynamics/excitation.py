"""`Excitation`: a batch of piecewise-linear scalar functions s(t) (steps and ramps)."""

from __future__ import annotations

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

    def take(self, indices: ArrayLike) -> Excitation:
        """The cases at ``indices`` (repetition allowed)."""
        i = np.asarray(indices, dtype=np.intp)
        return Excitation(self.t_knots[i], self.values[i], self.slopes[i])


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
