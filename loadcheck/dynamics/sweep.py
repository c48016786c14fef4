"""The coast-time sweep shared by the dynamic methods: every t_B of every case, batched.

A slewing cycle accelerates for t_a = ω/ω̇, coasts for t_B and decelerates; the methods
look for the t_B with the largest response of one coordinate (the boom tip's x2 for the
vibration model, the swing z for FEM 1.001). For a batch of cases (each with its own
linear system M·q̈ + K·q = b·φ̈) this module

- groups the cases by (drive profile, damping ratio): each group is one solver call;
- evaluates every listed t_B (``analysis.coast_times_s``) exactly (`peak_abs`);
- with ``analysis.coast_time_search = 'continuous'`` also searches the worst t_B between
  the smallest and largest listed value (`worst_coast_time`);
- searches a fixed window per case: ``analysis.duration_s``, or, if longer, the longest
  cycle and `PERIODS_AFTER_MOTION` damped periods of the slowest elastic mode after it;
- and says when the listed coast times miss the worst one (`CoastTimeSweep.missed_worst`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from loadcheck.dynamics.coast_time import worst_coast_time
from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.modal import modal_system
from loadcheck.dynamics.peaks import peak_abs
from loadcheck.dynamics.profiles import slewing_acceleration

if TYPE_CHECKING:
    from loadcheck.descriptors import Case

PERIODS_AFTER_MOTION = 2
"""The window holds the longest cycle and this many damped periods of the slowest mode."""

MISSED_WORST_TOLERANCE = 1e-6
"""The continuous search 'finds more' only when it exceeds the listed maximum by this."""


@dataclass(frozen=True)
class CoastTimeSweep:
    """The t_B sweep of one case: the response at t_max for each listed t_B, and the
    continuous search's worst t_B if it ran."""

    dof: int
    coast_times_s: FloatArray
    q_m: FloatArray
    """(k, n): every coordinate at t_max, per listed t_B."""
    t_max_s: FloatArray
    window_s: float
    window_extended: bool
    """True when ``analysis.duration_s`` was too short and the window was lengthened."""
    continuous: tuple[float, FloatArray, float] | None
    """(t_B, q at t_max, t_max) of the continuous search, if it ran."""

    @cached_property
    def peak(self) -> FloatArray:
        """|q_dof(t_max)| per listed t_B."""
        return np.abs(self.q_m[:, self.dof])

    def worst(self) -> tuple[float, FloatArray, float, bool]:
        """(t_B, q at t_max, t_max, found by the continuous search) of the largest peak."""
        return self._worst

    @cached_property
    def _worst(self) -> tuple[float, FloatArray, float, bool]:
        i = int(self.peak.argmax())
        if self.continuous is not None and abs(self.continuous[1][self.dof]) > self.peak[i]:
            t_b, q, t_max = self.continuous
            return t_b, q, t_max, True
        return float(self.coast_times_s[i]), self.q_m[i], float(self.t_max_s[i]), False

    def missed_worst(self, factor: str, scale: float) -> str | None:
        """The warning when the continuous search beats every listed t_B; `scale` turns
        |q_dof| into the factor the method reports."""
        if self.continuous is None:
            return None
        listed = float(np.max(self.peak)) * scale
        t_b, q, _ = self.continuous
        found = abs(float(q[self.dof])) * scale
        if not found > listed * (1 + MISSED_WORST_TOLERANCE):
            return None
        return (f"the listed coast times miss the worst case: t_B = {t_b:.4g} s gives {factor} "
                f"= {found:.4f}, {found / listed - 1:+.2%} above the listed values' "
                f"{listed:.4f} (continuous coast-time search); the factors use t_B = "
                f"{t_b:.4g} s")


def coast_time_sweeps(
    cases: Sequence[Case],
    mass: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    load: NDArray[np.float64],
    slowest_frequency_rad_s: NDArray[np.float64],
    dof: int,
) -> list[CoastTimeSweep]:
    """The sweep of every case; ``mass``, ``stiffness`` (n, d, d) and ``load`` (n, d) per case,
    ``slowest_frequency_rad_s`` (n,) of the slowest elastic mode (for the window)."""
    n = len(cases)
    drives = [c.drive for c in cases]
    analyses = [c.crane.analysis for c in cases]
    speed = np.array([d.speed_rad_s for d in drives])
    accel = np.array([d.acceleration_rad_s2 for d in drives])
    jerk = np.array([d.jerk_time_s or 0.0 for d in drives])
    coast_lists = [np.asarray(a.coast_times_s, dtype=float) for a in analyses]
    zeta = np.array([a.damping_ratio for a in analyses])
    period = 2 * np.pi / (slowest_frequency_rad_s * np.sqrt(1.0 - zeta**2))
    longest = np.array([c.max() for c in coast_lists])
    needed = 2 * speed / accel + longest + PERIODS_AFTER_MOTION * period
    duration = np.array([a.duration_s for a in analyses])
    window = np.maximum(duration, needed)

    case_of_row = np.repeat(np.arange(n), [c.size for c in coast_lists])
    coast_of_row = np.concatenate(coast_lists)
    q = np.empty((case_of_row.size, mass.shape[-1]))
    t_max = np.empty(case_of_row.size)
    continuous: dict[int, tuple[float, FloatArray, float]] = {}
    groups: dict[tuple[str, float], list[int]] = {}
    for i, case in enumerate(cases):
        groups.setdefault((case.drive.profile, float(zeta[i])), []).append(i)
    for (profile, damping), members in groups.items():
        member = np.array(members, dtype=np.intp)
        systems = modal_system(mass[member], stiffness[member], damping)
        position = np.full(n, -1, dtype=np.intp)
        position[member] = np.arange(member.size)
        rows = np.nonzero(position[case_of_row] >= 0)[0]
        c = case_of_row[rows]
        j = jerk[c] if profile == "jerk_limited" else None
        excitation = slewing_acceleration(profile, speed[c], accel[c], coast_of_row[rows], j)
        peak = peak_abs(systems.take(position[c]), load[c], excitation, dof, window[c])
        q[rows], t_max[rows] = peak.q, peak.t_max

        wanted = np.array([i for i in members
                           if analyses[i].coast_time_search == "continuous"
                           and coast_lists[i].max() > coast_lists[i].min()], dtype=np.intp)
        if wanted.size:
            jw = jerk[wanted] if profile == "jerk_limited" else None
            search = worst_coast_time(
                systems.take(position[wanted]), load[wanted], profile, speed[wanted],
                accel[wanted], jw, np.array([coast_lists[i].min() for i in wanted]),
                np.array([coast_lists[i].max() for i in wanted]), dof, window[wanted])
            for k, i in enumerate(wanted.tolist()):
                continuous[i] = (float(search.coast_time_s[k]), search.peak.q[k].copy(),
                                 float(search.peak.t_max[k]))

    starts = np.concatenate([[0], np.cumsum([c.size for c in coast_lists])])
    return [
        CoastTimeSweep(
            dof=dof, coast_times_s=coast_lists[i], q_m=q[starts[i]:starts[i + 1]],
            t_max_s=t_max[starts[i]:starts[i + 1]], window_s=float(window[i]),
            window_extended=bool(needed[i] > duration[i]), continuous=continuous.get(i))
        for i in range(n)
    ]


def damped_period_s(frequency_rad_s: float, damping_ratio: float) -> float:
    """2π/(ω·√(1 − ζ²)), the period of a damped mode."""
    return 2 * math.pi / (frequency_rad_s * math.sqrt(1.0 - damping_ratio**2))
