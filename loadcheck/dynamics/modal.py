"""Modal decomposition M⁻¹K = Φ·diag(ω²)·Φ⁻¹ of a batch of (non-symmetric) systems."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from loadcheck.dynamics.excitation import FloatArray

RIGID_MODE_TOLERANCE = 1e-12
"""ω² below this fraction of the largest ω² of a case is a rigid-body (zero) mode."""

COMPLEX_TOLERANCE = 1e-9
"""Imaginary or negative parts of ω² beyond this fraction of the largest are refused."""

CONDITION_LIMIT = 1e10
"""Eigenvector matrices worse conditioned than this are taken as defective."""


@dataclass(frozen=True)
class ModalSystem:
    """Eigen-decomposition of M⁻¹K for a batch, modes sorted by ascending ω.

    ``mass``, ``stiffness``: (n_cases, n, n); ``omega_squared``: (n_cases, n) real ≥ 0,
    exactly 0 for rigid-body modes; ``modes`` Φ and ``modes_inverse`` Φ⁻¹: (n_cases, n, n),
    q = Φ·η; ``rigid``: (n_cases, n) True for zero-frequency modes (undamped, their
    response is a polynomial); ``damping_ratio`` ζ of every elastic mode, so that the
    modal equations are η̈ + 2ζω·η̇ + ω²·η = (Φ⁻¹M⁻¹b)·s(t).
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
        """Number of cases in the batch."""
        return int(self.mass.shape[0])

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return int(self.mass.shape[-1])

    @property
    def natural_frequencies_rad_s(self) -> FloatArray:
        """ω of each mode, shape (n_cases, n)."""
        return np.sqrt(self.omega_squared)

    def participation(self, load: ArrayLike) -> FloatArray:
        """Modal loads Φ⁻¹·M⁻¹·b per case, shape (n_cases, n); b shape (n,) or (n_cases, n)."""
        b = np.asarray(load, dtype=float)
        b = np.broadcast_to(np.atleast_2d(b), (self.n_cases, self.n_dof))
        mass_inverse_b = np.linalg.solve(self.mass, b[:, :, None])
        return (self.modes_inverse @ mass_inverse_b)[:, :, 0]

    def take(self, indices: ArrayLike) -> ModalSystem:
        """The systems at ``indices`` (repetition allowed), without decomposing again."""
        i = np.asarray(indices, dtype=np.intp)
        return ModalSystem(
            self.mass[i],
            self.stiffness[i],
            self.omega_squared[i],
            self.modes[i],
            self.modes_inverse[i],
            self.rigid[i],
            self.damping_ratio,
        )


def modal_system(mass: ArrayLike, stiffness: ArrayLike, damping_ratio: float = 0.0) -> ModalSystem:
    """Modal decomposition of M⁻¹K for a batch of mass and stiffness matrices.

    ``mass``, ``stiffness``: (n_cases, n, n) or (n, n), not necessarily symmetric.
    Raises ValueError unless every eigenvalue ω² is real and ≥ 0 and the eigenvectors
    are independent. Eigenvalues within `RIGID_MODE_TOLERANCE` of zero are rigid-body
    modes (singular K, as in the FEM 1.001 model) and are set to exactly 0.
    """
    if not 0.0 <= damping_ratio < 1.0:
        raise ValueError(f"damping ratio ζ = {damping_ratio!r} must be in [0, 1)")
    m = np.asarray(mass, dtype=float)
    k = np.asarray(stiffness, dtype=float)
    if m.ndim == 2:
        m = m[None]
    if k.ndim == 2:
        k = k[None]
    m, k = np.broadcast_arrays(m, k)
    m, k = np.ascontiguousarray(m), np.ascontiguousarray(k)
    if m.ndim != 3 or m.shape[1] != m.shape[2]:
        raise ValueError(f"mass and stiffness must be square matrices, got shape {m.shape}")
    if not (np.all(np.isfinite(m)) and np.all(np.isfinite(k))):
        raise ValueError("mass and stiffness matrices must be finite")
    try:
        dynamic = np.linalg.solve(m, k)
    except np.linalg.LinAlgError as error:
        raise ValueError("the mass matrix is singular") from error
    eigenvalues, vectors = np.linalg.eig(dynamic)
    scale = np.max(np.abs(eigenvalues), axis=1, keepdims=True)
    scale = np.where(scale > 0, scale, 1.0)
    if np.any(np.abs(np.imag(eigenvalues)) > COMPLEX_TOLERANCE * scale):
        raise ValueError("M⁻¹K has complex eigenvalues: the system is not a vibrating one")
    omega_squared = np.real(eigenvalues)
    if np.any(omega_squared < -COMPLEX_TOLERANCE * scale):
        raise ValueError("M⁻¹K has a negative eigenvalue: the system is unstable")
    vectors = np.real(vectors)
    rigid = omega_squared <= RIGID_MODE_TOLERANCE * scale
    omega_squared = np.where(rigid, 0.0, omega_squared)
    order = np.argsort(omega_squared, axis=1, kind="stable")
    omega_squared = np.take_along_axis(omega_squared, order, axis=1)
    rigid = np.take_along_axis(rigid, order, axis=1)
    vectors = np.take_along_axis(vectors, order[:, None, :], axis=2)
    if np.any(np.linalg.cond(vectors) > CONDITION_LIMIT):
        raise ValueError("M⁻¹K is defective (repeated modes without independent shapes)")
    return ModalSystem(
        mass=m,
        stiffness=k,
        omega_squared=omega_squared,
        modes=vectors,
        modes_inverse=np.linalg.inv(vectors),
        rigid=rigid,
        damping_ratio=float(damping_ratio),
    )
