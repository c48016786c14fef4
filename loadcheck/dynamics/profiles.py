"""Slewing motion profiles: the angular acceleration φ̈(t) of one slewing cycle.

A profile is defined once, by its acceleration phase a(t) on [0, t_a] (zero afterwards,
with ∫a dt = ω); the cycle of Stölzner et al. (2020) Figure 4 — acceleration, coast t_B,
deceleration, rest — is then φ̈(t) = a(t) − d(t − t_a − t_B), d the same profile's phase
at the drive's deceleration (d = a when braking mirrors accelerating, the paper's case).
A new profile is one builder added to `PROFILES`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics.excitation import Excitation, FloatArray

AccelerationPhase = Callable[[FloatArray, FloatArray, FloatArray | None], Excitation]
"""(speed ω, acceleration time t_a, jerk time or None) → acceleration phase a(t)."""


def _rectangular(
    speed_rad_s: FloatArray, acceleration_time_s: FloatArray, jerk_time_s: FloatArray | None
) -> Excitation:
    """Constant ω̇ = ω/t_a on [0, t_a]: the paper's linear velocity ramp."""
    zero = np.zeros_like(speed_rad_s)
    knots = np.stack([zero, acceleration_time_s], axis=1)
    values = np.stack([speed_rad_s / acceleration_time_s, zero], axis=1)
    return Excitation(knots, values, np.zeros_like(knots))


def _jerk_limited(
    speed_rad_s: FloatArray, acceleration_time_s: FloatArray, jerk_time_s: FloatArray | None
) -> Excitation:
    """Trapezoidal acceleration: linear ramps over t_j at both ends of [0, t_a].

    The plateau A = ω/(t_a − t_j) keeps the mean over t_a at ω/t_a, so the speed
    reached is still ω.
    """
    if jerk_time_s is None:
        raise ValueError("profile 'jerk_limited' needs jerk_time_s")
    t_a, t_j = acceleration_time_s, jerk_time_s
    if np.any(t_j <= 0) or np.any(2 * t_j > t_a * (1 + 1e-12)):
        raise ValueError("jerk_time_s must be > 0 and at most half the acceleration time")
    plateau = speed_rad_s / (t_a - t_j)
    zero = np.zeros_like(t_a)
    knots = np.stack([zero, t_j, t_a - t_j, t_a], axis=1)
    values = np.stack([zero, plateau, plateau, zero], axis=1)
    slopes = np.stack([plateau / t_j, zero, -plateau / t_j, zero], axis=1)
    return Excitation(knots, values, slopes)


def largest_acceleration(
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    jerk_time_s: ArrayLike | None = None,
    deceleration_rad_s2: ArrayLike | None = None,
) -> FloatArray:
    """a_max, the largest angular acceleration (in magnitude) of the profile's phases: ω̇
    for ``rectangular``, the plateau ω/(t_a − t_j) for ``jerk_limited`` (t_a = ω/ω̇); with
    a ``deceleration_rad_s2`` the larger of the accelerating and the braking phase's."""
    phase = acceleration_phase(profile, speed_rad_s, acceleration_rad_s2, jerk_time_s)
    out = np.max(np.abs(phase.values), axis=1)
    if deceleration_rad_s2 is not None:
        stop = acceleration_phase(profile, speed_rad_s, deceleration_rad_s2, jerk_time_s)
        out = np.maximum(out, np.max(np.abs(stop.values), axis=1))
    return out


PROFILES: dict[str, AccelerationPhase] = {
    "rectangular": _rectangular,
    "jerk_limited": _jerk_limited,
}
"""Motion profiles: name → builder of the acceleration phase. One entry per profile."""


def acceleration_phase(
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    jerk_time_s: ArrayLike | None = None,
) -> Excitation:
    """The acceleration phase a(t) of ``profile``, batched; t_a = ω/ω̇."""
    try:
        builder = PROFILES[profile]
    except KeyError:
        known = ", ".join(sorted(PROFILES))
        raise ValueError(f"unknown motion profile {profile!r}; known: {known}") from None
    arrays = [np.asarray(speed_rad_s, dtype=float), np.asarray(acceleration_rad_s2, dtype=float)]
    if jerk_time_s is not None:
        arrays.append(np.asarray(jerk_time_s, dtype=float))
    arrays = [np.atleast_1d(a) for a in np.broadcast_arrays(*arrays)]
    speed, acceleration = arrays[0], arrays[1]
    if np.any(speed <= 0) or np.any(acceleration <= 0):
        raise ValueError("slewing speed and acceleration must be positive")
    jerk = arrays[2] if jerk_time_s is not None else None
    return builder(speed, speed / acceleration, jerk)


def slewing_acceleration(
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    coast_time_s: ArrayLike,
    jerk_time_s: ArrayLike | None = None,
    deceleration_rad_s2: ArrayLike | None = None,
) -> Excitation:
    """Angular acceleration φ̈(t) of one slewing cycle (paper Figure 4), batched.

    Acceleration for t_a = ω/ω̇, coast for t_B, deceleration for t_d = ω/ω̇_d, then
    rest: φ̈(t) = a(t) − d(t − t_a − t_B) with a(t) the profile's acceleration phase at
    ω̇ and d(t) the same profile's phase at the mean deceleration ω̇_d
    (``deceleration_rad_s2``; None: ω̇, the paper's symmetric cycle, d = a).
    ``rectangular``: +ω̇, then −ω̇_d, constant. ``jerk_limited``: ramps over
    ``jerk_time_s`` at each end of each phase, plateau raised so that the mean over the
    phase stays ω/t_a (ω/t_d). All arrays broadcast to one batch.
    """
    braking_given = deceleration_rad_s2 is not None
    speed, acceleration, coast, braking = np.broadcast_arrays(
        np.asarray(speed_rad_s, dtype=float),
        np.asarray(acceleration_rad_s2, dtype=float),
        np.asarray(coast_time_s, dtype=float),
        np.asarray(deceleration_rad_s2 if braking_given else acceleration_rad_s2,
                   dtype=float),
    )
    jerk = None
    if jerk_time_s is not None:
        jerk = np.broadcast_to(np.asarray(jerk_time_s, dtype=float), speed.shape)
    if np.any(coast < 0):
        raise ValueError("coast time t_B must not be negative")
    phase = acceleration_phase(profile, speed, acceleration, jerk)
    stop = acceleration_phase(profile, speed, braking, jerk) if braking_given else phase
    start_of_braking = np.atleast_1d(speed / acceleration + coast).reshape(-1, 1)
    # a(t) then −d(t − t_a − t_B): the braking phase starts once a has returned to zero
    return Excitation(
        np.concatenate([phase.t_knots, stop.t_knots + start_of_braking], axis=1),
        np.concatenate([phase.values, -stop.values], axis=1),
        np.concatenate([phase.slopes, -stop.slopes], axis=1),
    )
