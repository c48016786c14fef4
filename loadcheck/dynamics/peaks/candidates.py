"""The running best value per case and the crests found: what the search prunes against."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.coordinate import Coordinate, IndexArray
from loadcheck.dynamics.peaks.tuning import KEEP, TIE_TOLERANCE


@dataclass
class Candidates:
    """The running best value per case (for pruning) and the crests found so far.

    ``ambiguous`` and ``brackets`` collect the intervals the screening passes on (to
    subdivision and to root refinement), as lists of arrays joined by `concat`.
    """

    best: FloatArray
    best_segment: IndexArray
    best_tau: FloatArray
    crests: list[tuple[IndexArray, IndexArray, FloatArray, FloatArray]] = field(
        default_factory=list
    )
    ambiguous: list[tuple[NDArray, ...]] = field(default_factory=list)
    brackets: list[tuple[NDArray, ...]] = field(default_factory=list)

    @classmethod
    def empty(cls, n_cases: int) -> Candidates:
        """Nothing seen yet: best 0 (|q| ≥ 0) at the rest (segment −1)."""
        return cls(np.zeros(n_cases), np.full(n_cases, -1, dtype=np.intp), np.zeros(n_cases))

    def offer(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """Raise the best values by true values |q| at (case, segment, τ)."""
        top = self.best.copy()
        np.maximum.at(top, case, magnitude)
        wins = (magnitude == top[case]) & (magnitude > self.best[case])
        self.best_segment[case[wins]] = segment[wins]
        self.best_tau[case[wins]] = tau[wins]
        self.best = top

    def offer_distinct(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """`offer` for cases that occur once each."""
        wins = magnitude > self.best[case]
        self.best_segment[case[wins]] = segment[wins]
        self.best_tau[case[wins]] = tau[wins]
        self.best[case[wins]] = magnitude[wins]

    def crest(
        self, case: IndexArray, segment: IndexArray, tau: FloatArray, magnitude: FloatArray
    ) -> None:
        """Record local maxima of |q| (or the window's end): candidates for t_max."""
        self.offer(case, segment, tau, magnitude)
        self.crests.append((case, segment, tau, magnitude))

    def limit(self, case: IndexArray | slice) -> FloatArray:
        """What a candidate of these cases must be able to reach to be kept."""
        return self.best[case] * KEEP

    def earliest_top_crest(self, row: Coordinate, window: FloatArray
                           ) -> tuple[IndexArray, FloatArray]:
        """(segment, τ) per case of the earliest crest within `TIE_TOLERANCE` of the maximum.

        The maximum is the best value of all true values seen; should no recorded crest
        come within the tolerance of it (it cannot, up to rounding), the best point itself
        is taken. Where q = 0 throughout, the segment is −1 (the rest, t_max = 0). With
        ``row.jumps`` the two one-sided limits at a knot share one time
        (`Coordinate.crest_time`): of crests at the earliest time the largest |q| is
        taken, and of equal ones the later segment (the right limit).
        """
        segment, tau = self.best_segment.copy(), self.best_tau.copy()
        if not self.crests:
            return segment, tau
        case, seg, t, value = (np.concatenate([c[i] for c in self.crests]) for i in range(4))
        top = self.best.copy()
        np.maximum.at(top, case, value)
        qualifies = (value >= top[case] * (1 - TIE_TOLERANCE)) & (top[case] > 0)
        case, seg, t = case[qualifies], seg[qualifies], t[qualifies]
        if row.jumps:
            time = row.crest_time(case, seg, t, window)
            first = np.lexsort((-seg, -value[qualifies], time, case))
            chosen = first[np.r_[True, case[first][1:] != case[first][:-1]]]
            segment[case[chosen]] = seg[chosen]
            tau[case[chosen]] = t[chosen]
            return segment, tau
        time = row.t_start[seg, case] + t
        earliest = np.full(segment.size, np.inf)
        np.minimum.at(earliest, case, time)
        chosen = np.nonzero(time == earliest[case])[0]  # (repeats pick the same time)
        segment[case[chosen]] = seg[chosen]
        tau[case[chosen]] = t[chosen]
        return segment, tau


def concat(parts: list[tuple[NDArray, ...]], width: int) -> tuple[NDArray, ...]:
    """Join lists of (case, segment, τ_a, τ_b[, q̇_a, q̇_b, q̈_a, q̈_b, bound]) arrays."""
    if not parts:
        index = np.zeros(0, dtype=np.intp)
        return (index, index, *(np.zeros(0) for _ in range(width - 2)))
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(width))
