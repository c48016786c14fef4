"""Exact response of linear multi-degree-of-freedom systems to slewing motion profiles.

The shared solver of the vibration model (Stölzner et al. 2020, eq. 3) and of the FEM
1.001 two-degree-of-freedom model (eq. 2): it solves

    M·q̈ + C·q̇ + K·q = b·s(t),    q(0) = q̇(0) = 0,

for a batch of cases at once, by modal superposition of closed-form step and ramp
responses — no ODE integrator. s(t) is a piecewise-linear scalar (`Excitation`), b a load
vector, M and K need not be symmetric (eq. 3 is not), C is given by a modal damping
ratio ζ on every elastic mode.

Contract details (refinements of the shared API, same meaning):

- `Excitation` stores, per case, ascending knots ``t_knots`` (n_cases, n_knots) and for
  each knot the value ``values`` and slope ``slopes`` of s(t) just after it, so segment k is
  [t_k, t_k+1) and the entry of the last knot describes t ≥ t_last; its slope must be 0
  (s holds its last value, zero for every slewing profile). s = 0 before the first knot.
  Repeated knots (zero-length segments) are allowed, so cases with different numbers of
  knots can be padded into one batch (`Excitation.concatenate`). `end_time_s` is the last
  knot.
- `Peak` also carries ``q_dot`` (n_cases, n), the velocities at t_max.
- `slewing_acceleration` builds the cycle from one acceleration phase a(t) (defined once
  per profile in `PROFILES`): φ̈(t) = a(t) − a(t − t_a − t_B).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = [
    "PROFILES",
    "Excitation",
    "ModalSystem",
    "Peak",
    "modal_system",
    "peak_abs",
    "response",
    "slewing_acceleration",
]


@dataclass(frozen=True)
class Excitation:
    """A piecewise-linear scalar s(t) per case (steps and ramps), vectorised over cases.

    ``t_knots``, ``values``, ``slopes``: shape (n_cases, n_knots). On [t_k, t_k+1)
    s(t) = values[:, k] + slopes[:, k]·(t − t_k); for t ≥ t_last s = values[:, -1]
    (slopes[:, -1] must be 0); s = 0 before t_0.
    """

    t_knots: FloatArray
    values: FloatArray
    slopes: FloatArray

    @property
    def n_cases(self) -> int:
        """Number of cases in the batch."""
        return int(self.t_knots.shape[0])

    @property
    def end_time_s(self) -> FloatArray:
        """End of the motion: the last knot of each case, shape (n_cases,)."""
        return self.t_knots[:, -1]

    def __call__(self, times: ArrayLike) -> FloatArray:
        """s(t) at ``times`` (n_times,) or (n_cases, n_times) → (n_cases, n_times)."""
        raise NotImplementedError

    def shifted(self, delay_s: ArrayLike) -> Excitation:
        """s(t − delay) per case."""
        raise NotImplementedError

    def scaled(self, factor: ArrayLike) -> Excitation:
        """factor·s(t) per case."""
        raise NotImplementedError

    @staticmethod
    def concatenate(parts: Sequence[Excitation]) -> Excitation:
        """Stack batches with possibly different knot counts (pads with repeated knots)."""
        raise NotImplementedError


AccelerationPhase = Callable[..., Excitation]
"""Builder of one acceleration phase a(t) on [0, t_a] (zero afterwards) of a profile."""

PROFILES: dict[str, AccelerationPhase] = {}
"""Motion profiles: name → builder of the acceleration phase. One entry per profile."""


def slewing_acceleration(
    profile: str,
    speed_rad_s: ArrayLike,
    acceleration_rad_s2: ArrayLike,
    coast_time_s: ArrayLike,
    jerk_time_s: ArrayLike | None = None,
) -> Excitation:
    """Angular acceleration φ̈(t) of one slewing cycle (paper Figure 4), batched.

    Acceleration for t_a = ω/ω̇, coast for t_B, deceleration for t_a, then rest.
    ``rectangular``: ±ω̇ constant. ``jerk_limited``: the acceleration ramps over
    ``jerk_time_s`` at each end of each phase, plateau raised so that the mean over t_a
    stays ω/t_a. Arrays broadcast to one batch.
    """
    raise NotImplementedError


@dataclass(frozen=True)
class ModalSystem:
    """Eigen-decomposition of M⁻¹K for a batch: M⁻¹K = Φ·diag(ω²)·Φ⁻¹.

    ``mass``, ``stiffness``: (n_cases, n, n); ``omega_squared``: (n_cases, n) real ≥ 0;
    ``modes`` Φ and ``modes_inverse`` Φ⁻¹: (n_cases, n, n); ``rigid``: (n_cases, n) True
    for zero-frequency modes (no damping there); ``damping_ratio`` ζ of elastic modes.
    """

    mass: FloatArray
    stiffness: FloatArray
    omega_squared: FloatArray
    modes: FloatArray
    modes_inverse: FloatArray
    rigid: NDArray[np.bool_]
    damping_ratio: float

    @property
    def n_cases(self) -> int:
        return int(self.mass.shape[0])

    @property
    def n_dof(self) -> int:
        return int(self.mass.shape[-1])

    @property
    def natural_frequencies_rad_s(self) -> FloatArray:
        """ω of each mode, shape (n_cases, n)."""
        return np.sqrt(self.omega_squared)


def modal_system(
    mass: ArrayLike, stiffness: ArrayLike, damping_ratio: float = 0.0
) -> ModalSystem:
    """Modal decomposition of M⁻¹K; ValueError unless the eigenvalues are real and ≥ 0."""
    raise NotImplementedError


@dataclass(frozen=True)
class Peak:
    """Global maximum of |q_dof(t)| over [0, t_end] per case.

    ``t_max`` (n_cases,); ``q``, ``q_dot`` (n_cases, n) every coordinate at t_max;
    ``value`` (n_cases,) = q_dof(t_max), signed.
    """

    t_max: FloatArray
    q: FloatArray
    q_dot: FloatArray
    value: FloatArray


def response(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, times: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Exact q(t), q̇(t) of M·q̈ + C·q̇ + K·q = b·s(t) from rest, shape (n_cases, n, n_times)."""
    raise NotImplementedError


def peak_abs(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, dof: int, t_end: ArrayLike
) -> Peak:
    """Global max of |q_dof| over [0, t_end] per case, to 1e-9 relative (analytic refine)."""
    raise NotImplementedError
