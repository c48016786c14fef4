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
    modal equations are η̈ + 2ζω·η̇ + ω²·η = (Φ⁻¹M⁻¹b)·s(t). ``source`` (n_cases,) or
    None: see below.
    """

    mass: FloatArray
    stiffness: FloatArray
    omega_squared: FloatArray
    modes: FloatArray
    modes_inverse: FloatArray
    rigid: NDArray[np.bool_]
    damping_ratio: float
    source: NDArray[np.intp] | None = None
    """Which decomposed system each case repeats (set by `take`; None: not known to repeat
    one). Cases of one source share their frequencies, so a solver may share work."""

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
        if self.n_dof == 2:  # the adjugate: LAPACK's per-matrix cost is high for 2×2
            (m00, m01), (m10, m11) = self.mass[:, 0].T, self.mass[:, 1].T
            determinant = m00 * m11 - m01 * m10
            x0 = (m11 * b[:, 0] - m01 * b[:, 1]) / determinant
            x1 = (m00 * b[:, 1] - m10 * b[:, 0]) / determinant
            phi = self.modes_inverse
            return np.stack([phi[:, 0, 0] * x0 + phi[:, 0, 1] * x1,
                             phi[:, 1, 0] * x0 + phi[:, 1, 1] * x1], axis=1)
        mass_inverse_b = np.linalg.solve(self.mass, b[:, :, None])
        return (self.modes_inverse @ mass_inverse_b)[:, :, 0]

    def damping_force_weights(self, weights: ArrayLike) -> FloatArray:
        """The weights v on q̇ of the damping forces that belong with elastic forces w·q.

        A force taken from the masses' accelerations, u·M·q̈ = u·b·s − u·K·q − u·C·q̇ (the
        slewing-ring torque: the rate of the turned parts' angular momentum), has the
        elastic part w·q with w = −u·K and the damping part v·q̇ with v = −u·C. The
        classical damping here is M⁻¹C = Φ·diag(2ζω)·Φ⁻¹, and (w·Φ)_i = −ω_i²·(u·M·Φ)_i, so
        v = Σ_i (2ζ/ω_i)·(w·Φ)_i·Φ⁻¹_i over the elastic modes, from w alone (u need not be
        known). A rigid-body mode carries no elastic force ((w·Φ)_i = 0 for w = −u·K) and
        no damping. ``weights`` (n_cases, n) or (n,); returns (n_cases, n), zero for ζ = 0.
        Raises ValueError where w loads a rigid-body mode (then w is no elastic force)."""
        w = np.broadcast_to(np.asarray(weights, dtype=float), (self.n_cases, self.n_dof))
        on_modes = np.einsum("cd,cdi->ci", w, self.modes)  # (w·Φ)_i
        scale = np.max(np.abs(w), axis=1, keepdims=True) * np.max(
            np.abs(self.modes), axis=(1, 2))[:, None]
        if np.any(self.rigid & (np.abs(on_modes) > 1e-9 * scale)):
            raise ValueError("the weights load a rigid-body mode: they are no elastic force, "
                             "so no damping force belongs with them")
        if self.damping_ratio == 0.0:
            return np.zeros_like(w)
        omega = np.sqrt(self.omega_squared)
        factor = np.where(self.rigid, 0.0,
                          2 * self.damping_ratio / np.where(self.rigid, 1.0, omega))
        return np.einsum("ci,cid->cd", on_modes * factor, self.modes_inverse)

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
            source=i if self.source is None else self.source[i],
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
    if m.shape[1] == 2:
        eigenvalues, vectors = _eig_2x2(_solve_2x2(m, k))
    else:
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
    if vectors.shape[1] == 2:
        condition, inverse = _condition_and_inverse_2x2(vectors)
    else:
        condition, inverse = np.linalg.cond(vectors), None
    if np.any(~(condition <= CONDITION_LIMIT)):
        raise ValueError("M⁻¹K is defective (repeated modes without independent shapes)")
    return ModalSystem(
        mass=m,
        stiffness=k,
        omega_squared=omega_squared,
        modes=vectors,
        modes_inverse=np.linalg.inv(vectors) if inverse is None else inverse,
        rigid=rigid,
        damping_ratio=float(damping_ratio),
    )


def _solve_2x2(mass: FloatArray, stiffness: FloatArray) -> FloatArray:
    """M⁻¹K for a batch of 2×2 matrices by the adjugate (LAPACK's per-matrix cost is high)."""
    (a, b), (c, d) = mass[:, 0].T, mass[:, 1].T
    determinant = a * d - b * c
    if np.any(determinant == 0):
        raise ValueError("the mass matrix is singular")
    adjugate = np.empty_like(mass)
    adjugate[:, 0, 0], adjugate[:, 0, 1] = d, -b
    adjugate[:, 1, 0], adjugate[:, 1, 1] = -c, a
    return (adjugate @ stiffness) / determinant[:, None, None]


def _eig_2x2(dynamic: FloatArray) -> tuple[NDArray[np.complex128], FloatArray]:
    """Eigenvalues and unit eigenvectors of a batch of real 2×2 matrices, in closed form.

    λ = (tr ± √Δ)/2 with Δ = (a − d)² + 4bc, the smaller root as det/λ_big (no
    cancellation, exactly 0 for a singular matrix). The eigenvector of λ is (b, λ − a) or
    (λ − d, c), whichever is longer (both solve (A − λI)v = 0); e1, e2 for A = λI.
    Complex roots come back complex, for the caller's check.
    """
    a, b = dynamic[:, 0, 0], dynamic[:, 0, 1]
    c, d = dynamic[:, 1, 0], dynamic[:, 1, 1]
    trace = a + d
    determinant = a * d - b * c
    discriminant = (a - d) ** 2 + 4 * b * c
    root = np.sqrt(np.abs(discriminant))
    real = discriminant >= 0
    big = 0.5 * (trace + np.where(trace < 0, -root, root))
    with np.errstate(divide="ignore", invalid="ignore"):
        small = np.where(big != 0, determinant / big, 0.0)
    eigenvalues = np.where(
        real[:, None],
        np.stack([big, small], axis=1),
        (0.5 * trace)[:, None] + 0.5j * np.stack([root, -root], axis=1),
    )
    vectors = np.zeros_like(dynamic)
    for i in range(2):
        lam = eigenvalues[:, i].real
        first = np.stack([b, lam - a], axis=1)
        second = np.stack([lam - d, c], axis=1)
        n_first = np.hypot(first[:, 0], first[:, 1])
        n_second = np.hypot(second[:, 0], second[:, 1])
        pick = np.where((n_first >= n_second)[:, None], first, second)
        norm = np.maximum(n_first, n_second)
        unit = np.eye(2)[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            vectors[:, :, i] = np.where((norm > 0)[:, None], pick / norm[:, None], unit)
    return eigenvalues, vectors


def _condition_and_inverse_2x2(vectors: FloatArray) -> tuple[FloatArray, FloatArray]:
    """2-norm condition number and inverse of unit-column 2×2 matrices, in closed form.

    With unit columns at an angle θ the singular values are √(1 ± |cos θ|).
    """
    cosine = np.abs(np.einsum("ci,ci->c", vectors[:, :, 0], vectors[:, :, 1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        condition = np.sqrt((1 + cosine) / (1 - cosine))
        (a, b), (c, d) = vectors[:, 0].T, vectors[:, 1].T
        determinant = a * d - b * c
        inverse = np.empty_like(vectors)
        inverse[:, 0, 0], inverse[:, 0, 1] = d, -b
        inverse[:, 1, 0], inverse[:, 1, 1] = -c, a
        inverse /= determinant[:, None, None]
    return np.where(np.isfinite(condition), condition, np.inf), inverse
