"""The vibration model on the structure's own modes: loadcheck's extension of eq. 3 of
Stölzner et al. (2020) from one structure mode to N.

The structure alone (an FE modal analysis without the hoist load, the slewing drive
locked, the trolley at the load radius r) has mass-normalised modes φ_i (φ_iᵀ·M·φ_i = 1),
frequencies ω_i, the tangential displacement φ_i(s) at the load suspension point s, and
the participation Γ_i = φ_iᵀ·M·e in the rigid rotation about the slewing axis (e: the
tangential displacement per radian of the parts the drive turns, their distance from the
axis; zero on a top-slewing crane's tower). With the structure's displacement relative to
the rigidly slewing crane u = Σ φ_i·η_i and the load's swing x1 relative to s:

    M·ü + K·u = −M·e·φ̈ + k1·x1·δ_s            (the rope pulls at s, k1 = m1·g/l, eq. 1)
    m1·(r·φ̈ + ü_s + ẍ1) = −k1·x1

Projected on the modes, η̈_i + ω_i²·η_i = −Γ_i·φ̈ + φ_i(s)·k1·x1. With the mode's share of
the suspension point's displacement x2,i = φ_i(s)·η_i, the modal mass at s
m_i = 1/φ_i(s)² and the participation p_i = Γ_i·φ_i(s)/r (times m_i):

    m_i·(ẍ2,i + ω_i²·x2,i) − k1·x1 = −m_i·p_i·r·φ̈         (i = 1 … N)
    m1·(ẍ1 + ẍ2) + k1·x1          = −m1·r·φ̈              (x2 = Σ x2,i)

One mode with p = 1 is eq. 3 with m2 = m_i, k2 = m_i·ω_i² (x_A = r·φ). A complete set of
modes has Σ Γ_i² = eᵀ·M·e = J_s (the turned parts' inertia about the axis) and Σ p_i = 1
(e_s = r). A mode with φ_i(s) = 0 does not move s and is not moved by the rope; it is kept
in its own coordinate η_i (scaled by 1/√m1 to metres), because it still loads the ring.

Slewing-ring torque on the turned parts (angular momentum about the axis, the rope's
force k1·x1 acting at r): T = J_s·φ̈ + Σ Γ_i·η̈_i − r·k1·x1; with the modal equations

    T = (J_s − Σ Γ_i²)·φ̈ − Σ Γ_i·ω_i²·η_i − r·(1 − Σ p_i)·k1·x1
      = (J_s − r²·Σ p_i²·m_i)·φ̈ − r·Σ p_i·m_i·ω_i²·x2,i − r·(1 − Σ p_i)·k1·x1,

whose quasi-static limit (φ̈ constant) is (J_s + m1·r²)·φ̈ exactly, for any set of modes.
For one mode with p = 1 it is (J_s − m2·r²)·φ̈ − r·k2·x2, the two-mass model's.

Coordinates of the system built here: q = [x1, x2, ξ_j for every other mode j], where
ξ_j = x2,j (or η_j/√m1 for a mode with φ_j(s) = 0) and the first mode with φ(s) ≠ 0 is
eliminated through x2 = Σ x2,i, so that x2 is a coordinate the peak search can take.
M·q̈ + K·q = b·φ̈, M and K not symmetric (as eq. 3), solved by `loadcheck.dynamics`.
Everything is batched over configurations with the same number of modes N; arrays, never
a `Case`.

High coupled modes by their static response (`quasi_static_split`): in the coupled modes
ξ (q = Φ·ξ) a frozen mode is ξ_k = g_k·φ̈/Ω_k², off by at most |g_k|·β_k
(`frozen_mode_bound`, from the variations of φ̈ and φ⃛ over the cycle, `cycle_variation`);
the highest modes are frozen while that bound, weighted into each output, stays below a
tolerance of the output's quasi-static value. Derivation and figures: docs/modal-input.md.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from loadcheck.constants import GRAVITY_M_S2
from loadcheck.dynamics.excitation import FloatArray

LOAD = 0
"""Index of x1, the hoist load's swing relative to the suspension point."""
STRUCTURE = 1
"""Index of x2 = Σ x2,i, the suspension point's lateral displacement."""

COMPLETENESS_LOW = 0.90
"""Σ Γ_i² below this fraction of J_s: modes missing (the seismic 90 % rule of EN 1998,
here on the turned inertia)."""
COMPLETENESS_HIGH = 1.0
"""Σ Γ_i² above this fraction of J_s: the modes and the mass table disagree."""
COMPLETENESS_ROUNDING = 1e-6
"""Σ Γ_i² may exceed J_s by this fraction (rounding of an FE program's output)."""


@dataclass(frozen=True)
class StructureModes:
    """The structure's own modes for a batch of n configurations with N modes each.

    ``omega_rad_s``, ``phi_s`` (1/√kg), ``gamma`` (√kg·m): (n, N), modes by ascending ω.
    """

    omega_rad_s: FloatArray
    phi_s: FloatArray
    gamma: FloatArray

    def __post_init__(self) -> None:
        arrays = [np.atleast_2d(np.asarray(a, dtype=float))
                  for a in (self.omega_rad_s, self.phi_s, self.gamma)]
        arrays = [np.ascontiguousarray(a) for a in np.broadcast_arrays(*arrays)]
        omega, phi, gamma = arrays
        problem = modes_problem(omega, phi, gamma)
        if problem is not None:
            raise ValueError(problem)
        object.__setattr__(self, "omega_rad_s", omega)
        object.__setattr__(self, "phi_s", phi)
        object.__setattr__(self, "gamma", gamma)

    @property
    def n_modes(self) -> int:
        return int(self.omega_rad_s.shape[1])

    def modal_mass_kg(self) -> FloatArray:
        """m_i = 1/φ_i(s)², the mode's mass at the suspension point (inf where φ_i(s) = 0)."""
        with np.errstate(divide="ignore"):
            return 1.0 / self.phi_s**2

    def participation(self, radius_m: ArrayLike) -> FloatArray:
        """p_i = Γ_i·φ_i(s)/r, (n, N)."""
        r = np.asarray(radius_m, dtype=float).reshape(-1, 1)
        return self.gamma * self.phi_s / r

    def captured_inertia_kg_m2(self) -> FloatArray:
        """Σ Γ_i², the part of the turned inertia the modes carry, (n,)."""
        return np.sum(self.gamma**2, axis=1)


def modes_problem(omega: FloatArray, phi_s: FloatArray, gamma: FloatArray) -> str | None:
    """What is wrong with a batch of modes as a sentence, or None: at least one mode,
    finite values, ω > 0 ascending, and one mode at least that moves the suspension point."""
    if omega.ndim != 2 or omega.shape[1] < 1:
        return "at least one structure mode is needed"
    if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(phi_s))
            and np.all(np.isfinite(gamma))):
        return "structure modes must be finite numbers"
    if np.any(omega <= 0):
        return "every structure mode needs ω > 0 (the structure is held by the locked drive)"
    if np.any(np.diff(omega, axis=1) <= 0):
        return "structure modes must be listed by strictly ascending ω"
    if np.any(np.all(phi_s == 0, axis=1)):
        return ("no structure mode moves the suspension point (every φ(s) = 0): the hoist "
                "load would not couple to the structure")
    return None


def completeness(captured_kg_m2: ArrayLike, turned_inertia_kg_m2: ArrayLike) -> FloatArray:
    """Σ Γ_i² / J_s, the fraction of the turned inertia the modes carry."""
    return np.asarray(captured_kg_m2, dtype=float) / np.asarray(turned_inertia_kg_m2,
                                                                  dtype=float)


def completeness_warning(fraction: float, n_modes: int) -> str | None:
    """The seismic rule on the turned inertia: below 90 % add modes, above 100 % the modes
    and the mass table disagree; None in between."""
    if fraction < COMPLETENESS_LOW:
        return (f"the {n_modes} structure mode(s) carry Σ Γ_i² = {fraction:.1%} of the turned "
                f"inertia J_s = Σ m_i·r_i² of the mass table, less than "
                f"{COMPLETENESS_LOW:.0%}: add modes (the response of the modes left out is "
                "missing)")
    if fraction > COMPLETENESS_HIGH * (1 + COMPLETENESS_ROUNDING):
        return (f"the structure modes carry Σ Γ_i² = {fraction:.1%} of the turned inertia "
                "J_s = Σ m_i·r_i² of the mass table, more than all of it: the modes and the "
                "mass table disagree (Γ about the slewing axis for the turned parts only? "
                "the same masses?)")
    return None


@dataclass(frozen=True)
class NModeModel:
    """The pendulum on N structure modes for a batch of n configurations (SI units).

    ``load_mass_kg`` m1, ``rope_stiffness_n_per_m`` k1, ``radius_m`` r: (n,); ``modes``
    the structure's modes (n, N).
    """

    load_mass_kg: FloatArray
    rope_stiffness_n_per_m: FloatArray
    radius_m: FloatArray
    modes: StructureModes

    def __post_init__(self) -> None:
        n = self.modes.omega_rad_s.shape[0]
        for name in ("load_mass_kg", "rope_stiffness_n_per_m", "radius_m"):
            value = np.broadcast_to(np.asarray(getattr(self, name), dtype=float), (n,))
            if np.any(~(value > 0)) or not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be positive and finite")
            object.__setattr__(self, name, np.ascontiguousarray(value))

    @property
    def n_cases(self) -> int:
        return int(self.radius_m.size)

    @property
    def n_dof(self) -> int:
        return self.modes.n_modes + 1

    # ---- the coordinates ------------------------------------------------------------

    def _moves_s(self) -> NDArray[np.bool_]:
        """(n, N): the modes that move the suspension point (φ_i(s) ≠ 0)."""
        return self.modes.phi_s != 0

    def _pivot(self) -> NDArray[np.intp]:
        """(n,): the mode eliminated through x2 = Σ x2,i (the first that moves s)."""
        return np.argmax(self._moves_s(), axis=1)

    def _scale(self) -> FloatArray:
        """c_i with ξ_i = c_i·η_i: φ_i(s), or 1/√m1 for a mode with φ_i(s) = 0, (n, N)."""
        free = 1.0 / np.sqrt(self.load_mass_kg)[:, None]
        return np.where(self._moves_s(), self.modes.phi_s, free)

    def _columns(self) -> NDArray[np.intp]:
        """(n, N): the column of q holding ξ_i (the pivot's is x2's, 1)."""
        big_n = self.modes.omega_rad_s.shape[1]
        pivot = self._pivot()
        index = np.arange(big_n)[None, :]
        column = np.where(index < pivot[:, None], index + 2, index + 1)
        return np.where(index == pivot[:, None], 1, column)

    def _transform(self) -> FloatArray:
        """S with [x1, ξ_1 … ξ_N] = S·q, (n, N+1, N+1)."""
        n, big_n = self.modes.omega_rad_s.shape
        s = np.zeros((n, big_n + 1, big_n + 1))
        s[:, 0, 0] = 1.0
        cases = np.arange(n)
        column = self._columns()
        pivot = self._pivot()
        moves = self._moves_s().astype(float)
        for i in range(big_n):
            s[cases, i + 1, column[:, i]] = 1.0
        # ξ_pivot = x2 − Σ_{j ≠ pivot, φ_j(s) ≠ 0} ξ_j
        for j in range(big_n):
            other = (j != pivot)
            s[cases[other], pivot[other] + 1, column[other, j]] -= moves[other, j]
        return s

    def _modal_matrices(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """M, K, b in the coordinates [x1, ξ_1 … ξ_N] (rows: the load, then each mode)."""
        m1, k1, r = self.load_mass_kg, self.rope_stiffness_n_per_m, self.radius_m
        n, big_n = self.modes.omega_rad_s.shape
        moves = self._moves_s()
        omega2 = self.modes.omega_rad_s**2
        scale = self._scale()
        with np.errstate(divide="ignore"):
            row_weight = np.where(moves, 1.0 / np.where(moves, self.modes.phi_s, 1.0)**2, 1.0)
        mass = np.zeros((n, big_n + 1, big_n + 1))
        stiffness = np.zeros_like(mass)
        load = np.zeros((n, big_n + 1))
        mass[:, 0, 0] = m1
        mass[:, 0, 1:] = m1[:, None] * moves  # m1·ẍ2 = m1·Σ ẍ2,i
        stiffness[:, 0, 0] = k1
        load[:, 0] = -m1 * r
        diagonal = np.arange(1, big_n + 1)
        # mode rows: ξ̈_i + ω_i²·ξ_i − c_i·φ_i(s)·k1·x1 = −c_i·Γ_i·φ̈, times m_i where φ_i(s) ≠ 0
        mass[:, diagonal, diagonal] = row_weight
        stiffness[:, diagonal, diagonal] = row_weight * omega2
        stiffness[:, 1:, 0] = -row_weight * scale * self.modes.phi_s * k1[:, None]
        load[:, 1:] = -row_weight * scale * self.modes.gamma
        return mass, stiffness, load

    def matrices(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """M (n, N+1, N+1), K (n, N+1, N+1) and b (n, N+1) with M·q̈ + K·q = b·φ̈,
        q = [x1, x2, ξ of the other modes]. For one mode with p = 1: eq. 3 as
        `loadcheck.dynamics.vibration_model.TwoMassParameters` builds it."""
        mass, stiffness, load = self._modal_matrices()
        s = self._transform()
        return mass @ s, stiffness @ s, load

    # ---- what the coordinates mean --------------------------------------------------

    def mode_displacements(self, q: ArrayLike) -> FloatArray:
        """x2,i = φ_i(s)·η_i of every mode from q (n, N+1) or (n, N+1, T): (n, N[, T])."""
        q = np.asarray(q, dtype=float)
        s = self._transform()
        modal = np.einsum("nij,nj...->ni...", s, q)[:, 1:]
        moves = self._moves_s()
        return modal * (moves[..., None] if modal.ndim == 3 else moves)

    def torque_coefficients(self, turned_inertia_kg_m2: ArrayLike
                            ) -> tuple[FloatArray, FloatArray]:
        """(t, f) with the slewing-ring torque T = t·q + f·φ̈: t (n, N+1) on q,
        f = J_s − Σ Γ_i² (n,)."""
        j_s = np.broadcast_to(np.asarray(turned_inertia_kg_m2, dtype=float), (self.n_cases,))
        k1, r = self.rope_stiffness_n_per_m, self.radius_m
        p_sum = np.sum(self.modes.participation(r), axis=1)
        modal = np.empty((self.n_cases, self.n_dof))
        modal[:, 0] = -r * (1.0 - p_sum) * k1
        # −Γ_i·ω_i²·η_i with η_i = ξ_i/c_i
        modal[:, 1:] = -self.modes.gamma * self.modes.omega_rad_s**2 / self._scale()
        t = np.einsum("ni,nij->nj", modal, self._transform())
        return t, j_s - self.modes.captured_inertia_kg_m2()

    def ring_torque(self, q: ArrayLike, angular_acceleration_rad_s2: ArrayLike,
                    turned_inertia_kg_m2: ArrayLike, q_dot: ArrayLike | None = None,
                    rate_weights: ArrayLike | None = None) -> FloatArray:
        """T_ring = (J_s − Σ Γ_i²)·φ̈ − Σ Γ_i·ω_i²·η_i − r·(1 − Σ p_i)·k1·x1 (module
        docstring) from q (n, N+1[, T]) and φ̈ (n[, T]); with damping plus its damping
        forces v·q̇, ``rate_weights`` v (n, N+1) of `ModalSystem.damping_force_weights` on
        the elastic part's weights (`torque_coefficients`), ``q_dot`` shaped as q.

        T_ring is the rate of the angular momentum of the turned parts and the load,
        J_s·φ̈ + Σ Γ_i·η̈_i + m1·r·(r·φ̈ + ẍ1 + ẍ2) = u·M·q̈ + (J_s + m1·r²)·φ̈, and
        M·q̈ = b·φ̈ − K·q − C·q̇: its elastic part is t·q with t = −u·K, its damping part
        v·q̇ with v = −u·C."""
        t, f = self.torque_coefficients(turned_inertia_kg_m2)
        q = np.asarray(q, dtype=float)
        accel = np.asarray(angular_acceleration_rad_s2, dtype=float)
        rated = q_dot is not None and rate_weights is not None
        if q.ndim == 3:
            out = np.einsum("nj,njt->nt", t, q) + f[:, None] * accel
            if rated:
                out = out + np.einsum("nj,njt->nt", np.asarray(rate_weights, dtype=float),
                                      np.asarray(q_dot, dtype=float))
            return out
        out = np.einsum("nj,nj->n", t, q) + f * accel
        if rated:
            out = out + np.einsum("nj,nj->n", np.asarray(rate_weights, dtype=float),
                                  np.asarray(q_dot, dtype=float))
        return out

    def quasi_static(self, mean_acceleration_m_s2: ArrayLike
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """x1,m, x2,m and x2,i,m under a constant tangential acceleration a = r·φ̈:
        x1,m = −m1·a/k1 (eq. 7 corrected), x2,i,m = −(m1 + m_i·p_i)·a/(m_i·ω_i²), x2,m =
        Σ x2,i,m = −a·(m1·Σ φ_i(s)²/ω_i² + Σ p_i/ω_i²); one mode with p = 1: eq. 8."""
        a = np.broadcast_to(np.asarray(mean_acceleration_m_s2, dtype=float), (self.n_cases,))
        m1, k1 = self.load_mass_kg, self.rope_stiffness_n_per_m
        phi, omega2 = self.modes.phi_s, self.modes.omega_rad_s**2
        p = self.modes.participation(self.radius_m)
        # (m1 + m_i·p_i)/(m_i·ω_i²) = (m1·φ_i(s)² + p_i)/ω_i², finite where φ_i(s) = 0
        per_mode = -a[:, None] * (m1[:, None] * phi**2 + p) / omega2
        return -m1 * a / k1, np.sum(per_mode, axis=1), per_mode


def paper_frequency_choice(coupled_omega_rad_s: ArrayLike, pendulum_rad_s: ArrayLike
                           ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The coupled modes Stölzner et al. (2020) §3 would read as ω1 and ω2: ω1 the lowest
    coupled frequency (boom tip and load in phase: below √(g/l)), ω2 the lowest above
    √(g/l) (out of phase). (n, N+1) ascending → indices (n,), (n,), 0-based.

    Below √(g/l) the load's swing x1 = m1·ω²·x2/(k1 − m1·ω²) has the sign of x2, above it
    the opposite: the phase rule and the frequency rule are one. Raises ValueError when no
    coupled frequency lies above √(g/l) or the lowest does not lie below it."""
    omega = np.atleast_2d(np.asarray(coupled_omega_rad_s, dtype=float))
    pendulum = np.broadcast_to(np.asarray(pendulum_rad_s, dtype=float), omega.shape[:1])
    above = omega > pendulum[:, None]
    if np.any(above[:, 0]) or not np.all(np.any(above, axis=1)):
        raise ValueError("the coupled frequencies do not straddle √(g/l)")
    return np.zeros(omega.shape[0], dtype=np.intp), np.argmax(above, axis=1)


def coupled_frequencies(load_kg: ArrayLike, rope_length_m: ArrayLike, omega_rad_s: ArrayLike,
                        phi_s: ArrayLike) -> FloatArray:
    """Natural frequencies of the crane with its hoist load, ascending, (n, N+1).

    In the load's displacement relative to the slewing crane y = x1 + x2 and the modal
    coordinates η the system is symmetric: M = diag(m1, 1, …), K = [[k1, −k1·φᵀ],
    [−k1·φ, diag(ω²) + k1·φ·φᵀ]] (φ = φ(s)); the eigenvalues of M^{-1/2}·K·M^{-1/2} by
    `numpy.linalg.eigvalsh`, batched. The Rayleigh quotient of [1, 0, …] is g/l, so the
    lowest lies below √(g/l) and the highest above it.
    """
    omega = np.atleast_2d(np.asarray(omega_rad_s, dtype=float))
    phi = np.broadcast_to(np.atleast_2d(np.asarray(phi_s, dtype=float)), omega.shape)
    m1 = np.broadcast_to(np.asarray(load_kg, dtype=float), omega.shape[:1])
    length = np.broadcast_to(np.asarray(rope_length_m, dtype=float), omega.shape[:1])
    k1 = m1 * GRAVITY_M_S2 / length
    n, big_n = omega.shape
    a = np.zeros((n, big_n + 1, big_n + 1))
    a[:, 0, 0] = k1 / m1
    coupling = -(k1 / np.sqrt(m1))[:, None] * phi
    a[:, 0, 1:] = coupling
    a[:, 1:, 0] = coupling
    a[:, 1:, 1:] = k1[:, None, None] * phi[:, :, None] * phi[:, None, :]
    index = np.arange(1, big_n + 1)
    a[:, index, index] += omega**2
    return np.sqrt(np.clip(np.linalg.eigvalsh(a), 0.0, None))


def paper_frequencies(load_kg: ArrayLike, rope_length_m: ArrayLike, omega_rad_s: ArrayLike,
                      phi_s: ArrayLike) -> tuple[FloatArray, FloatArray, NDArray[np.intp],
                                                 NDArray[np.intp]]:
    """ω1, ω2 by the rule of Stölzner et al. (2020) §3 from the coupled crane, and their
    coupled mode numbers (1-based): `paper_frequency_choice` on `coupled_frequencies`."""
    coupled = coupled_frequencies(load_kg, rope_length_m, omega_rad_s, phi_s)
    length = np.broadcast_to(np.asarray(rope_length_m, dtype=float), coupled.shape[:1])
    first, second = paper_frequency_choice(coupled, np.sqrt(GRAVITY_M_S2 / length))
    rows = np.arange(coupled.shape[0])
    return coupled[rows, first], coupled[rows, second], first + 1, second + 1


@dataclass(frozen=True)
class PaperReduction:
    """The paper's two-mass model fitted to a crane given by its structure modes: ω1, ω2
    by the §3 rule (`paper_frequencies`), their coupled mode numbers (1-based), and m2, k2
    from eqs. 5–6 (`loadcheck.dynamics.vibration_model.identify`), all (n,)."""

    omega1_rad_s: FloatArray
    omega2_rad_s: FloatArray
    omega1_mode: NDArray[np.intp]
    omega2_mode: NDArray[np.intp]
    structure_stiffness_n_per_m: FloatArray
    structure_mass_kg: FloatArray


def paper_reduction(load_kg: ArrayLike, rope_length_m: ArrayLike, omega_rad_s: ArrayLike,
                    phi_s: ArrayLike) -> PaperReduction:
    """`PaperReduction` of a batch of configurations with the same number of modes."""
    from loadcheck.dynamics.vibration_model import identify

    w1, w2, n1, n2 = paper_frequencies(load_kg, rope_length_m, omega_rad_s, phi_s)
    two = identify(load_kg, rope_length_m, w1, w2)
    return PaperReduction(w1, w2, n1, n2, two.structure_stiffness_n_per_m,
                          two.structure_mass_kg)


def first_mode_share(gamma: ArrayLike) -> FloatArray:
    """Γ_1²/Σ Γ_i²: the first structure mode's share of the inertia the modes carry (the
    paper's one-mode reduction is poor below 90 %), (n,)."""
    g = np.atleast_2d(np.asarray(gamma, dtype=float))
    return g[:, 0] ** 2 / np.sum(g**2, axis=1)


REDUCTION_SHARE = 0.90
"""The paper's one-mode reduction is poor where the structure's first mode carries less
than this share of Σ Γ_i² (`first_mode_share`)."""
REDUCTION_DIFFERENCE = 0.05
"""… or where its Φ5,s differs from the N-mode model's by more than this fraction."""


def reduction_notes(first_share: float, omega1_mode: int, omega2_mode: int, n_modes: int
                    ) -> list[str]:
    """What the two-mass model says of a crane given by its structure modes: which coupled
    modes it took as ω1, ω2 (the paper's rule), and a warning where the structure's first
    mode carries under `REDUCTION_SHARE` of Σ Γ_i²."""
    out = [f"ω1, ω2 taken from the {n_modes} structure mode(s) by the paper's rule (§3): "
           f"coupled modes {omega1_mode} and {omega2_mode} of {n_modes + 1} (ω1 the lowest, "
           "ω2 the lowest above √(g/l)); m2, k2 from eqs. 5–6"]
    if first_share < REDUCTION_SHARE:
        out.append(f"the two-mass reduction is poor here: the structure's first mode carries "
                   f"{first_share:.0%} of Σ Γ_i² (under {REDUCTION_SHARE:.0%}); the N-mode "
                   "model stoelzner2020-nmode couples the load to every mode given")
    return out


# ---- quasi-static entry of the high coupled modes (mode-acceleration method) -----------

QUASI_STATIC_TOLERANCE = 1e-4
"""A coupled mode enters quasi-statically only while what the dynamics of all such modes
could add stays below this fraction of every reported quantity's quasi-static value:
Φ5,s and the load's own peak move by at most 1e-4 (they are printed to 4 decimals), the
ring torque by 1e-4 of T_rig. That is 100 times below the 1e-2 a crane's modal frequencies
are known to (``analysis.frequency_uncertainty``, 2 %), and as close as 6 structure
modes reproduce a detailed crane's history (1e-4)."""
KEPT_DYNAMIC_AT_LEAST = 2
"""The lowest coupled modes always solved dynamically: the pendulum's and the first
structure mode's pair, the paper's two-mass model (so one structure mode is eq. 3)."""


def cycle_variation(profile: str, speed_rad_s: ArrayLike, acceleration_rad_s2: ArrayLike,
                    jerk_time_s: ArrayLike | None = None,
                    deceleration_rad_s2: ArrayLike | None = None
                    ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(V, J, V') of a slewing cycle φ̈(t) = a(t) − d(t − t_a − t_B), each (n,), for every
    coast time t_B at once: V the total variation of φ̈ (its jumps and ramps), J the sum
    of its jumps' magnitudes, V' the total variation of φ⃛ on the ramps (its slope
    changes, the first from rest). Each is at most the acceleration phase's plus the
    braking phase's value, whatever t_B (triangle inequality); that sum is returned.
    Rectangular: V = J = 2·(ω̇ + ω̇_d), V' = 0; jerk-limited: J = 0, V' = 4·(A + A_d)/t_j."""
    from loadcheck.dynamics.profiles import acceleration_phase

    phases = [acceleration_phase(profile, speed_rad_s, acceleration_rad_s2, jerk_time_s)]
    if deceleration_rad_s2 is not None:
        phases.append(acceleration_phase(profile, speed_rad_s, deceleration_rad_s2,
                                         jerk_time_s))
    else:
        phases.append(phases[0])
    total_v = total_j = total_v1 = 0.0
    for e in phases:
        t, v, s = e.t_knots, e.values, e.slopes
        length = np.diff(t, axis=1)
        before = np.zeros_like(v)  # s just before each knot (0 before the first)
        before[:, 1:] = v[:, :-1] + s[:, :-1] * length
        jumps = np.abs(v - before)
        ramps = np.sum(np.abs(s[:, :-1]) * length, axis=1)
        slope_before = np.zeros_like(s)
        slope_before[:, 1:] = s[:, :-1]
        total_j = total_j + np.sum(jumps, axis=1)
        total_v = total_v + np.sum(jumps, axis=1) + ramps
        total_v1 = total_v1 + np.sum(np.abs(s - slope_before), axis=1)
    return total_v, total_j, total_v1


def frozen_mode_bound(omega_rad_s: ArrayLike, damping_ratio: ArrayLike, variation: ArrayLike,
                      jumps: ArrayLike, slope_variation: ArrayLike) -> FloatArray:
    """β_k ≥ sup_t |ξ_k(t) − g_k·φ̈(t)/Ω_k²| / |g_k|: what the dynamics of a coupled mode
    ξ̈ + 2ζΩ·ξ̇ + Ω²·ξ = g·φ̈ (from rest) can add to its quasi-static response g·φ̈/Ω², over
    the whole cycle and every t_B; arrays broadcast ((n, d) Ω, (n, 1) the rest).

    With S(u) the step response and R(u) = 1/Ω² − S(u) = e^{−ζΩu}·(cos Ω_d·u + ζ/√(1−ζ²)·
    sin Ω_d·u)/Ω², the error is −g·∫R(t−τ)·dφ̈(τ) (by parts), so |·| ≤ |g|·R̄·V with R̄ =
    sup|R| = 1/(Ω²·√(1−ζ²)): under a jump Δφ̈ the dynamic part is at most its static
    response, summed over the jumps. Once more by parts on the ramps, with P(u) = ∫₀ᵘR =
    (h(u) + 2ζΩ·S(u))/Ω² (h the impulse response): |·| ≤ |g|·(P̄·V' + R̄·J), P̄ =
    (1/√(1−ζ²) + 2ζ·(1 + 1/√(1−ζ²)))/Ω³ — for a jerk-limited profile smaller by about
    1/(Ω·t_j). The smaller of the two."""
    omega = np.asarray(omega_rad_s, dtype=float)
    zeta = np.asarray(damping_ratio, dtype=float)
    root = 1.0 / np.sqrt(1.0 - zeta**2)
    r_bar = root / omega**2
    p_bar = (root + 2.0 * zeta * (1.0 + root)) / omega**3
    first = r_bar * np.asarray(variation, dtype=float)
    second = p_bar * np.asarray(slope_variation, dtype=float) + r_bar * np.asarray(
        jumps, dtype=float)
    return np.minimum(first, second)


@dataclass(frozen=True)
class QuasiStaticSplit:
    """The coupled modes of a batch of n systems M·q̈ + K·q = b·φ̈ (d degrees of freedom),
    the lowest ``kept`` of each solved dynamically, the others quasi-statically.

    q = Φ·ξ, ξ̈_k + 2ζΩ_k·ξ̇_k + Ω_k²·ξ_k = g_k·φ̈; a frozen mode is ξ_k = g_k·φ̈/Ω_k².
    An output y = w·q + c·φ̈ is then Σ_kept (w·Φ)_k·ξ_k + (c + Σ_frozen (w·Φ)_k·g_k/Ω_k²)·φ̈,
    off by at most Σ_frozen |(w·Φ)_k·g_k|·β_k (`frozen_mode_bound`): ``bound`` (n, outputs).
    """

    frequency_rad_s: FloatArray
    """Ω (n, d), ascending."""
    modes: FloatArray
    """Φ (n, d, d)."""
    modal_load: FloatArray
    """g = Φ⁻¹·M⁻¹·b (n, d)."""
    kept: NDArray[np.intp]
    """(n,): the coupled modes solved dynamically (the lowest; d where none is frozen)."""
    bound: FloatArray
    """(n, outputs): the bound on each output's error from the frozen modes' dynamics."""
    references: FloatArray
    """(n, outputs): the quasi-static magnitudes the tolerance is relative to."""

    @property
    def n_dof(self) -> int:
        return int(self.frequency_rad_s.shape[1])

    def frozen(self) -> NDArray[np.bool_]:
        """(n,): True where some mode enters quasi-statically."""
        return self.kept < self.n_dof

    def groups(self) -> list[tuple[NDArray[np.intp], int | None]]:
        """The cases in groups to solve together: (rows, None) where no mode is frozen
        (the whole system), then (rows, kept) per number of kept modes; no empty group."""
        frozen = self.frozen()
        out: list[tuple[NDArray[np.intp], int | None]] = [(np.flatnonzero(~frozen), None)]
        out += [(np.flatnonzero(frozen & (self.kept == k)), k)
                for k in np.unique(self.kept[frozen]).tolist()]
        return [(rows, kept) for rows, kept in out if rows.size]

    def reduced(self, rows: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """M = I, K = diag(Ω²), b = g of the kept modes of ``rows`` (all with equal kept)."""
        rows = np.asarray(rows, dtype=np.intp)
        k = int(self.kept[rows[0]])
        if np.any(self.kept[rows] != k):
            raise ValueError("the rows must keep equally many modes")
        omega2 = self.frequency_rad_s[rows, :k] ** 2
        mass = np.broadcast_to(np.eye(k), (rows.size, k, k)).copy()
        stiffness = np.zeros_like(mass)
        index = np.arange(k)
        stiffness[:, index, index] = omega2
        return mass, stiffness, self.modal_load[rows, :k].copy()

    def output(self, rows: ArrayLike, weights: ArrayLike, direct: ArrayLike = 0.0
               ) -> tuple[FloatArray, FloatArray]:
        """(w on the kept ξ (rows, kept), c + the frozen modes' static share (rows,)) of
        the output w·q + c·φ̈; ``weights`` (rows, d) or (d,)."""
        rows = np.asarray(rows, dtype=np.intp)
        k = int(self.kept[rows[0]])
        w = np.broadcast_to(np.asarray(weights, dtype=float), (rows.size, self.n_dof))
        on_modes = np.einsum("nj,njk->nk", w, self.modes[rows])
        static = on_modes[:, k:] * self.modal_load[rows, k:] / self.frequency_rad_s[rows,
                                                                                  k:] ** 2
        c = np.broadcast_to(np.asarray(direct, dtype=float), (rows.size,))
        return on_modes[:, :k].copy(), c + np.sum(static, axis=1)

    def state(self, rows: ArrayLike, xi: ArrayLike, acceleration_rad_s2: ArrayLike
              ) -> FloatArray:
        """q = Φ_kept·ξ + Φ_frozen·g/Ω²·φ̈ (rows, d) from the kept ξ (rows, kept) and φ̈."""
        rows = np.asarray(rows, dtype=np.intp)
        k = int(self.kept[rows[0]])
        phi = self.modes[rows]
        frozen = (self.modal_load[rows, k:] / self.frequency_rad_s[rows, k:] ** 2
                  * np.asarray(acceleration_rad_s2, dtype=float).reshape(-1, 1))
        return (np.einsum("njk,nk->nj", phi[:, :, :k], np.asarray(xi, dtype=float))
                + np.einsum("njk,nk->nj", phi[:, :, k:], frozen))


def quasi_static_split(mass: ArrayLike, stiffness: ArrayLike, load: ArrayLike,
                       outputs: ArrayLike, references: ArrayLike, damping_ratio: ArrayLike,
                       variation: tuple[ArrayLike, ArrayLike, ArrayLike],
                       tolerance: float = QUASI_STATIC_TOLERANCE,
                       kept_at_least: int = KEPT_DYNAMIC_AT_LEAST,
                       deciding: ArrayLike | None = None,
                       damping_forces: ArrayLike | None = None) -> QuasiStaticSplit:
    """Which coupled modes of each system may enter quasi-statically: the highest ones, as
    many as keep Σ_frozen |(w_o·Φ)_k·g_k|·β_k ≤ ``tolerance``·``references``[o] for every
    output o (``outputs`` (n, o, d) the weights w_o on q, ``references`` (n, o) their
    quasi-static magnitudes); never the lowest ``kept_at_least``. ``variation`` = (V, J, V')
    of each case's cycle (`cycle_variation`), ``damping_ratio`` ζ (n,) on every coupled
    mode. ``deciding`` (o,) bool: the outputs whose tolerance chooses the frozen modes
    (default all); ``bound`` is given for every output. ``damping_forces`` (o,) bool: the
    outputs that are elastic forces searched with their damping forces v·q̇
    (`ModalSystem.damping_force_weights`, (v·Φ)_k = (2ζ/Ω_k)·(w·Φ)_k): a frozen mode's
    rate part is left out too, |(v·Φ)_k·ξ̇_k| ≤ (2ζ/Ω_k)·|(w·Φ)_k·g_k|·V/Ω_d,k (|ξ̇_k| ≤
    |g_k|·V/Ω_d,k: `coast_time_lipschitz`), added to its bound. The decomposition is
    `loadcheck.dynamics.modal_system`'s."""
    from loadcheck.dynamics.modal import modal_system

    system = modal_system(mass, stiffness)
    n, d = system.omega_squared.shape
    if np.any(system.rigid):
        raise ValueError("a rigid-body mode cannot enter quasi-statically")
    omega = system.natural_frequencies_rad_s
    g = system.participation(load)
    w = np.broadcast_to(np.asarray(outputs, dtype=float), (n, *np.shape(outputs)[-2:]))
    on_modes = np.einsum("noj,njk->nok", w, system.modes)  # (n, o, d)
    v, j, v1 = (np.broadcast_to(np.asarray(x, dtype=float), (n,))[:, None] for x in variation)
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (n,))[:, None]
    beta = frozen_mode_bound(omega, zeta, v, j, v1)  # (n, d)
    per_mode = np.abs(on_modes * g[:, None, :]) * beta[:, None, :]  # (n, o, d)
    if damping_forces is not None:
        rate = 2.0 * zeta / omega * v / (omega * np.sqrt(1.0 - zeta**2))  # (n, d)
        forces = np.asarray(damping_forces, dtype=bool)
        per_mode[:, forces] += np.abs(on_modes * g[:, None, :])[:, forces] * rate[:, None, :]
    from_top = np.cumsum(per_mode[:, :, ::-1], axis=2)[:, :, ::-1]  # Σ_{j ≥ k}
    ref = np.broadcast_to(np.asarray(references, dtype=float), from_top.shape[:2])
    chooses = (np.ones(from_top.shape[1], dtype=bool) if deciding is None
               else np.asarray(deciding, dtype=bool))
    allowed = np.all((from_top <= tolerance * ref[:, :, None])[:, chooses], axis=1)  # (n, d)
    allowed[:, :min(kept_at_least, d)] = False
    # the frozen set is a top range: the first k from which every higher mode is allowed
    suffix_ok = np.cumprod(allowed[:, ::-1], axis=1)[:, ::-1].astype(bool)
    kept = np.where(np.any(suffix_ok, axis=1), np.argmax(suffix_ok, axis=1), d)
    kept = kept.astype(np.intp)
    with_top = np.concatenate([from_top, np.zeros((n, from_top.shape[1], 1))], axis=2)
    bound = np.take_along_axis(with_top, kept[:, None, None].repeat(with_top.shape[1], 1),
                               axis=2)[:, :, 0]
    return QuasiStaticSplit(omega, system.modes, g, kept, bound, np.array(ref))


# ------------------------------------------- the continuous t_B search, screened first

SCREEN_STOP_STEPS = 1.0
"""The screen halves an interval of t_B while it is wider than this many steps of the
continuous search's coarse grid (a quarter period of the fastest coupled mode,
`loadcheck.dynamics.coast_time.COARSE_PER_PERIOD`). Measured on 300 8-mode cases of
tests/benchmarks/bench_nmode.py (peak searches per case): 0.5 / 1 / 2 give 247 / 254 /
267 (0.25 and 4 gave 262 and 307 before `FreeVibrationBound`); 0.5 costs more rounds."""


SCREEN_SLOPE_MAX = 0.15
"""A case is screened (its intervals halved) only where f can change by at most this
fraction of its best listed value over a coarse step (L·T/4, T the fastest mode's
period); steeper, the bound closes little and the halving costs more than it saves
(measured: tests/benchmarks/bench_nmode.py). Its intervals are still closed where the
bound allows, at the listed t_B's spacing."""


def phase_variation(profile: str, speed_rad_s: ArrayLike, rate_rad_s2: ArrayLike,
                    jerk_time_s: ArrayLike | None = None) -> FloatArray:
    """(n,) the total variation of one phase of the profile (its jumps and ramps, from
    rest): 2·ω̇ for a rectangular phase, twice its plateau for a jerk-limited one."""
    from loadcheck.dynamics.profiles import acceleration_phase

    e = acceleration_phase(profile, speed_rad_s, rate_rad_s2, jerk_time_s)
    t, v, s = e.t_knots, e.values, e.slopes
    length = np.diff(t, axis=1)
    before = np.zeros_like(v)  # the phase just before each knot (0 before the first)
    before[:, 1:] = v[:, :-1] + s[:, :-1] * length
    return np.sum(np.abs(v - before), axis=1) + np.sum(np.abs(s[:, :-1]) * length, axis=1)


def require_settled_window(window_s: ArrayLike, speed_rad_s: ArrayLike,
                           acceleration_rad_s2: ArrayLike, deceleration_rad_s2: ArrayLike,
                           longest_coast_time_s: ArrayLike) -> None:
    """Refuse (ValueError) a window that ends before the braking phase of the longest t_B
    searched is over, t_end < t_a + t_B + t_d: `coast_time_lipschitz`'s bound rests on the
    braking response having settled at the window's end (past it the slope over t_B can
    exceed L by orders of magnitude), so the screen must not run on such a window. The
    sweeps' window (`loadcheck.dynamics.sweep.window_s`) always holds it."""
    speed = np.asarray(speed_rad_s, dtype=float)
    braking_ends = (speed / np.asarray(acceleration_rad_s2, dtype=float)
                    + np.asarray(longest_coast_time_s, dtype=float)
                    + speed / np.asarray(deceleration_rad_s2, dtype=float))
    short = np.asarray(window_s, dtype=float) < braking_ends * (1 - 1e-12)
    if np.any(short):
        k = int(np.flatnonzero(short)[0])
        raise ValueError(
            f"{int(short.sum())} case(s) of the t_B screen have a window that ends before "
            f"the braking of their longest t_B is over (first: t_end = "
            f"{np.asarray(window_s, dtype=float).ravel()[k]:.6g} s < t_a + t_B + t_d = "
            f"{braking_ends.ravel()[k]:.6g} s): the screen's bound does not hold there")


def coast_time_lipschitz(system, load: ArrayLike, weights: ArrayLike,
                         variation: ArrayLike, rate_weights: ArrayLike | None = None,
                         phase_rates: ArrayLike | None = None) -> FloatArray:
    """(n,) L with |f(t_B) − f(t_B')| ≤ L·|t_B − t_B'| for f(t_B) = max_t |w·q(t; t_B) +
    v·q̇(t; t_B) + c·φ̈(t; t_B)| over a fixed window [0, t_end] that holds the cycle and
    settles after it (the coast-time sweep's window), c any (the direct term does not
    enter L), v the ``rate_weights`` (None: 0; the damping forces of a torque).

    With φ̈ = a(t) − d(t − D), D = t_a + t_B: T = A(t) − B(t − D), A = w·u_a + v·u̇_a +
    c·a, B = w·u_d + v·u̇_d + c·d (u_a, u_d the responses to each phase alone). Moving D by
    δ moves every point of T after D by δ (B rides along) and changes it by A(t + δ) −
    A(t), where a = 0 and A is smooth: at most L_A·δ, L_A = sup|Ȧ| there; the points
    before D do not change (and those in [D, D + δ) are A's, within L_A·δ of A(D)); at the
    window's end B has settled (d = 0), smooth, at most L_B·δ, L_B = sup|Ḃ| there. Mode by
    mode, ξ̈ + 2ζω·ξ̇ + ω²·ξ = g·s(t) from rest is ξ = Re Z, Z = (g/(iω_d))·∫ e^{λu}·
    s(t − u) du (λ = −ζω + iω_d, ω_d = ω·√(1 − ζ²)); where s(t) = 0, by parts, λZ =
    (g/(iω_d))·∫ e^{λu} ds(t − u), so |λZ| ≤ |g|·V/ω_d (V the phase's total variation),
    and there Ż = λZ: the mode's part of Ȧ is Re(((w·Φ)_j + (v·Φ)_j·λ_j)·λ_j·Z_j). So L =
    Σ_j |(w·Φ)_j + (v·Φ)_j·λ_j|·|g_j|·V/ω_d,j with ``variation`` V = max(V_a, V_d) (n,)
    (v = 0: |(w·Φ)_j·g_j|·V/ω_d,j, a bound on |ξ̇_j| alone). Infinite where a rigid mode
    enters (no bound: nothing is screened out). ``phase_rates`` (n, d), where given:
    |λ_j·Z_j| at the end of each phase itself, the larger of the two (`phase_end_rates`;
    after the phase it only decays), in place of its bound |g_j|·V/ω_d,j.

    Holds only for f of this form: weights on q, q̇ and φ̈, none on q̈ (that would need a
    bound on q⃛, which jumps with φ̇̈), and a window that holds the braking phase for every
    t_B searched (the sweep's window is sized by the largest t_B; the callers check it with
    `require_settled_window`). ``variation`` is not used where ``phase_rates`` is given."""
    omega = system.natural_frequencies_rad_s
    g = system.participation(load)
    zeta = system.damping_ratio
    damped = omega * np.sqrt(1.0 - zeta**2)
    w = np.broadcast_to(np.asarray(weights, dtype=float), (omega.shape[0], system.n_dof))
    on_modes = np.einsum("nj,njk->nk", w, system.modes)
    if rate_weights is not None:
        v = np.broadcast_to(np.asarray(rate_weights, dtype=float), w.shape)
        lam = -zeta * omega + 1j * damped
        on_modes = on_modes + np.einsum("nj,njk->nk", v, system.modes) * lam
    if phase_rates is not None:
        weight = np.abs(on_modes)
        rates = np.asarray(phase_rates, dtype=float)
        with np.errstate(invalid="ignore"):
            return np.sum(np.where(weight > 0, weight * rates, 0.0), axis=1)
    weight = np.abs(on_modes) * np.abs(g)
    with np.errstate(divide="ignore", invalid="ignore"):
        per_mode = np.where(weight > 0, weight / damped, 0.0)
    per_mode[(damped <= 0) & (weight > 0)] = np.inf
    return np.sum(per_mode, axis=1) * np.asarray(variation, dtype=float)


def phase_end_rates(system, load: ArrayLike, profile: str, speed_rad_s: ArrayLike,
                    acceleration_rad_s2: ArrayLike, jerk_time_s: ArrayLike | None,
                    deceleration_rad_s2: ArrayLike) -> FloatArray:
    """(n, d) the larger of |λ_j·Z_j| at the end of the acceleration phase and at the end
    of the braking phase, each alone from rest (`phase_end_moduli`)."""
    accelerating, braking = phase_end_moduli(system, load, profile, speed_rad_s,
                                             acceleration_rad_s2, jerk_time_s,
                                             deceleration_rad_s2)
    return np.maximum(accelerating, braking)


def phase_end_moduli(system, load: ArrayLike, profile: str, speed_rad_s: ArrayLike,
                     acceleration_rad_s2: ArrayLike, jerk_time_s: ArrayLike | None,
                     deceleration_rad_s2: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(R_a, R_d), each (n, d): |λ_j·Z_j| at the end of the acceleration phase and at the
    end of the braking phase, each phase alone from rest (`coast_time_lipschitz`: ξ_j =
    Re Z_j, and after its phase Ż = λZ, so |λZ| only decays): from the exact ξ, ξ̇ there,
    Z = ξ − i·(ξ̇ + ζω·ξ)/ω_d, |λZ| = ω·|Z| (ω·√(ξ² + (ξ̇/ω)²) undamped); infinite for a
    rigid mode (it does not settle)."""
    from loadcheck.dynamics.profiles import acceleration_phase
    from loadcheck.dynamics.response import response

    omega = system.natural_frequencies_rad_s
    zeta = system.damping_ratio
    damped = omega * np.sqrt(1.0 - zeta**2)
    out = []
    for rate in (acceleration_rad_s2, deceleration_rad_s2):
        phase = acceleration_phase(profile, speed_rad_s, rate, jerk_time_s)
        end = phase.t_knots[:, -1:]
        q, q_dot = response(system, load, phase, end)
        xi = np.einsum("nij,nj->ni", system.modes_inverse, q[:, :, 0])
        xi_dot = np.einsum("nij,nj->ni", system.modes_inverse, q_dot[:, :, 0])
        with np.errstate(divide="ignore", invalid="ignore"):
            modulus = omega * np.hypot(xi, (xi_dot + zeta * omega * xi) / damped)
        out.append(np.where(damped > 0, modulus, np.inf))
    return out[0], out[1]


def phase_lengths(profile: str, speed_rad_s: ArrayLike, acceleration_rad_s2: ArrayLike,
                  jerk_time_s: ArrayLike | None, deceleration_rad_s2: ArrayLike
                  ) -> tuple[FloatArray, FloatArray]:
    """(t_a, t_d), each (n,): the lengths of the acceleration and the braking phase (their
    last knots)."""
    from loadcheck.dynamics.profiles import acceleration_phase

    return tuple(acceleration_phase(profile, speed_rad_s, rate, jerk_time_s).t_knots[:, -1]
                 for rate in (acceleration_rad_s2, deceleration_rad_s2))


FAST_MODE_TURN = 4.0
"""A mode with ω·(b − a) above this enters `FreeVibrationBound.top` by its amplitude
(its deviation from the chord at most 2ρ), below it by its curvature (ω²ρ·(b − a)²/8,
the smaller of the two exactly there)."""


@dataclass(frozen=True)
class FreeVibrationBound:
    """A bound on how far f(t_B) = max_t |w·q(t; t_B) + v·q̇(t; t_B) + c·φ̈(t; t_B)| over a
    fixed window [0, t_end] (c any, v the rate weights or 0) rises above its chord between
    two t_B, mode by mode, from the free vibration after each phase of the cycle
    (`coast_time_curvature_free` builds it).

    ``omega_rad_s`` (n, d) the coupled modes' ω_j; ``rates`` (2, n, d), per phase
    (acceleration, braking) |(w·Φ)_j + (v·Φ)_j·λ_j|·R_j with R_j = |λ_j·Z_j| at the
    phase's end (`phase_end_moduli`; inf for a rigid mode that enters); ``room_s`` (n,)
    t_end − t_a − t_d (`free_curvature_width`).

    With D = t_a + t_B, T(t; D) = A(t) − B(t − D) (`coast_time_lipschitz`: A = w·u_a +
    v·u̇_a + c·a, B = w·u_d + v·u̇_d + c·d, B = 0 before its phase starts). For D in
    [D_a, D_b] (the ends a, b) every T(t; D) of the window is a member of one of three
    families, each member's |·| at D_a and D_b at most f(a) and f(b):
    - t < D: T = A(t), the same for every D and a value of f(b)'s window (t < D_b), so
      |A(t)| ≤ f(b); for t < D_a also of f(a)'s, so below the chord; for D_a ≤ t < D it is
      also the member τ = 0− (below) at the earlier t_B = y = t − t_a, so |A(t)| ≤ U(y).
      The bound U (chord plus concave bends, below) is concave with U(b) ≥ f(b), so for
      y ≤ t_B ≤ b, U(t_B) ≥ min(U(y), U(b)) ≥ min(U(y), f(b)) ≥ |A(t)|;
    - t = D + τ with 0 ≤ τ ≤ t_d + (b − a), τ fixed: h_τ(D) = A(D + τ) − B(τ); B(τ) does
      not move (both one-sided limits at φ̈'s jumps are members, as the searches take
      both), and A is the free vibration after its phase (a = 0 for t > t_a): mode j
      adds Re(((w·Φ)_j + (v·Φ)_j·λ_j)·Z_j(D + τ)), Ż = λZ, |λ| = ω, so a sinusoid-like
      term of amplitude ρ_j ≤ rate_j/ω_j and curvature ≤ ω_j·rate_j (acceleration
      rates); a member for every D in [D_a, D_b] where D_b + t_d + (b − a) ≤ t_end, i.e.
      b − a ≤ ``room_s`` − b;
    - t ≥ D_b + t_d, t fixed: both phases over, B(t − D) the free vibration after its
      phase, the same with the braking rates.
    A member's deviation from its chord is the sum of its modes', each at most
    min(ω_j·rate_j·(t_B − a)·(b − t_B)/2, 2·rate_j/ω_j); so f, the largest magnitude of
    the members, lies below its own chord plus that sum. Unlike `coast_time_curvature`
    it needs no smoothness of B in D (φ̈'s jumps ride along with the braking phase), so
    it holds for the torques; for a coordinate the smaller of the two counts."""

    omega_rad_s: FloatArray
    rates: FloatArray
    room_s: FloatArray

    def curvature(self) -> FloatArray:
        """(n,) M: every member's curvature in t_B, max over the phases of Σ_j ω_j·rate_j."""
        with np.errstate(invalid="ignore"):
            per_mode = np.where(np.isinf(self.rates), np.inf, np.where(
                self.rates > 0, self.rates * self.omega_rad_s[None], 0.0))
        return np.max(np.sum(per_mode, axis=2), axis=0)

    def top(self, case: NDArray[np.intp], f_a: FloatArray, f_b: FloatArray,
            a: FloatArray, b: FloatArray) -> FloatArray:
        """The most f can reach on each [a, b] (t_B) of ``case`` with f(a), f(b) there:
        the chord with the slow modes' curvature (`chord_bend_top`) plus the fast modes'
        2·rate_j/ω_j (ω_j·(b − a) > `FAST_MODE_TURN`); inf where the window has no room."""
        width = b - a
        omega = self.omega_rad_s[case]
        rates = self.rates[:, case]
        fast = omega * width[:, None] > FAST_MODE_TURN
        with np.errstate(invalid="ignore", divide="ignore"):
            bend = np.where(np.isinf(rates), np.inf,
                            np.where(~fast & (rates > 0), rates * omega, 0.0))
            amplitude = np.where(fast & (rates > 0), 2 * rates / omega, 0.0)
        slow = np.max(np.sum(bend, axis=2), axis=0)
        jump = np.max(np.sum(amplitude, axis=2), axis=0)
        held = width <= self.room_s[case] - b
        return np.where(held, chord_bend_top(f_a, f_b, width, slow) + jump, np.inf)

    def take(self, rows: ArrayLike) -> FreeVibrationBound:
        return FreeVibrationBound(self.omega_rad_s[rows], self.rates[:, rows],
                                  self.room_s[rows])


def coast_time_curvature_free(system, weights: ArrayLike,
                              phase_moduli: tuple[ArrayLike, ArrayLike],
                              room_s: ArrayLike, rate_weights: ArrayLike | None = None
                              ) -> FreeVibrationBound:
    """The `FreeVibrationBound` of f(t_B) = max_t |w·q + v·q̇ + c·φ̈| (``weights`` w,
    ``rate_weights`` v, None: 0; c any) from ``phase_moduli`` (R_a, R_d) of
    `phase_end_moduli` and ``room_s`` of `free_curvature_width`."""
    omega = system.natural_frequencies_rad_s
    zeta = system.damping_ratio
    w = np.broadcast_to(np.asarray(weights, dtype=float), (omega.shape[0], system.n_dof))
    on_modes = np.einsum("nj,njk->nk", w, system.modes).astype(complex)
    if rate_weights is not None:
        v = np.broadcast_to(np.asarray(rate_weights, dtype=float), w.shape)
        lam = -zeta * omega + 1j * omega * np.sqrt(1.0 - zeta**2)
        on_modes = on_modes + np.einsum("nj,njk->nk", v, system.modes) * lam
    size = np.abs(on_modes)
    rates = np.stack([np.where(size > 0, size * np.asarray(m, dtype=float), 0.0)
                      for m in phase_moduli])
    return FreeVibrationBound(np.asarray(omega, dtype=float), rates,
                              np.asarray(room_s, dtype=float))


def free_curvature_width(window_s: ArrayLike, phase_lengths_s: tuple[ArrayLike, ArrayLike]
                         ) -> FloatArray:
    """(n,) t_end − t_a − t_d: `coast_time_curvature_free` holds on [a, b] where b − a ≤
    this − b (the window holds the braking of D_b = t_a + b and b − a after it)."""
    accelerating, braking = phase_lengths_s
    return (np.asarray(window_s, dtype=float) - np.asarray(accelerating, dtype=float)
            - np.asarray(braking, dtype=float))


def coast_time_curvature(system, load: ArrayLike, weights: ArrayLike,
                         braking_variation: ArrayLike) -> FloatArray:
    """(n,) M with f(t_B) ≤ max(f(a), f(b)) + M·(b − a)²/8 on every [a, b], for f(t_B) =
    max_t |w·q(t; t_B)| over a fixed window (a coordinate's peak: no rate weights, no
    direct term).

    For a fixed t, q(t; t_B) = u_a(t) − u_d(t − D), D = t_a + t_B, with u_d the response to
    the braking phase alone from rest (0 before it starts): u_d and u̇_d are continuous
    and ü_d is bounded, so h_t(D) = w·q(t; D) has |∂²h_t/∂D²| = |w·ü_d(t − D)| ≤ M, and
    ±h_t lie below their chord plus M·(D − a)·(b − D)/2. f is the largest of the |h_t| =
    max(h_t, −h_t) over the window, so it lies below max(f(a), f(b)) + M·(b − a)²/8. Mode
    by mode, ξ̇ = g·∫ h(u) ds(t − u) with h the impulse response (h(0) = 0), so ξ̈ = g·∫
    ḣ(u) ds(t − u), |ḣ| ≤ 1/√(1 − ζ²): M = Σ_j |(w·Φ)_j·g_j|·V_d/√(1 − ζ²), V_d the
    braking phase's total variation (``braking_variation``, (n,)). Near the top of f, where
    its slope is small, this is far tighter than the Lipschitz bound
    (`coast_time_lipschitz`): the slow modes that carry f enter by ω·(b − a)/4 times less.

    Not for a combination with the excitation or with rates: c·d(t − D) and v·u̇_d jump or
    kink with D at the braking phase's knots."""
    omega = system.natural_frequencies_rad_s
    g = system.participation(load)
    w = np.broadcast_to(np.asarray(weights, dtype=float), (omega.shape[0], system.n_dof))
    weight = np.abs(np.einsum("nj,njk->nk", w, system.modes) * g)
    spread = 1.0 / np.sqrt(1.0 - system.damping_ratio**2)
    return np.sum(weight, axis=1) * spread * np.asarray(braking_variation, dtype=float)


def cycle_phase_variation(profile: str, speed_rad_s: ArrayLike, acceleration_rad_s2: ArrayLike,
                          jerk_time_s: ArrayLike | None, deceleration_rad_s2: ArrayLike
                          ) -> FloatArray:
    """max(V_a, V_d): the larger total variation of the cycle's two phases (n,)."""
    return np.maximum(phase_variation(profile, speed_rad_s, acceleration_rad_s2, jerk_time_s),
                      phase_variation(profile, speed_rad_s, deceleration_rad_s2, jerk_time_s))


Evaluation = Callable[[NDArray[np.intp], FloatArray], tuple[FloatArray, tuple]]
"""Rows (case, t_B) → (f ≥ 0 there, the caller's kept arrays: one row per input row)."""
RunSearch = Callable[[NDArray[np.intp], FloatArray, FloatArray],
                     tuple[FloatArray, FloatArray, tuple]]
"""Runs (case, t_B low, t_B high) → (worst t_B, f there, kept arrays), one row per run."""


@dataclass(frozen=True)
class ScreenedSearch:
    """Per case the worst t_B of a screened continuous search (`screened_search`), f and
    the caller's kept arrays there; the screen's evaluations and the share of each case's
    range it handed to the search."""

    coast_time_s: FloatArray
    value: FloatArray
    kept: tuple
    evaluations: int
    searched_fraction: FloatArray


def screened_search(evaluate: Evaluation, search_runs: RunSearch, low: FloatArray,
                    high: FloatArray, periods: FloatArray, lipschitz: FloatArray,
                    listed_case: ArrayLike, listed_coast_time_s: ArrayLike,
                    listed_value: ArrayLike, curvature: FloatArray | None = None,
                    free: FreeVibrationBound | None = None) -> ScreenedSearch:
    """The continuous t_B search (``search_runs``, e.g. `worst_coast_time`) only on the
    parts of [low, high] where f could reach the best value found to within
    `TIE_TOLERANCE`, by a rigorous bound: every part left out provably stays below (1 −
    TIE_TOLERANCE) times a value found, so it holds neither the worst t_B nor a tie of
    it (which the tie rule, the shortest t_B, would pick). The search over the whole
    range also refines crests within `PROMISING` (1e-3) of its best; those below the tie
    band cannot be the answer, so the screen leaves them out. Inside the runs it is the
    same grid-and-refine search as on the whole range, so the two agree to that search's
    resolution (either may find a narrow branch the other's grid steps over), not bit
    for bit.

    f is Lipschitz in t_B with ``lipschitz`` (`coast_time_lipschitz`), so on [a, b] f ≤ (f(a) +
    f(b) + L·(b − a))/2; for a coordinate's peak also f ≤ max(f(a), f(b)) + M·(b − a)²/8 with
    ``curvature`` M (`coast_time_curvature`; None: not used), and for any f, f ≤ its chord plus
    its modes' deviations with ``free`` (`FreeVibrationBound.top`, where the window has room);
    the smallest bound counts (the curvature ones by their largest over [a, b],
    `chord_bend_top`). From the listed t_B (``listed_*``: case, t_B, f there, already exact) and
    both ends, the intervals whose bound reaches (1 − TIE_TOLERANCE)·best are halved (one exact
    evaluation per midpoint) down to `SCREEN_STOP_STEPS` coarse steps of the search
    (``periods``/4, the fastest mode's); those still open are merged into runs and searched,
    each as a case of its own. A case's worst t_B is that of its best run (of runs within
    `TIE_TOLERANCE` of it, the shortest t_B), or a screen point's where one is larger (only by
    the search's own resolution). Every value is an exact peak at the t_B reported."""
    from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE

    n = low.size
    lc = np.asarray(listed_case, dtype=np.intp)
    lt = np.asarray(listed_coast_time_s, dtype=float)
    lv = np.asarray(listed_value, dtype=float)
    inside = (lt >= low[lc]) & (lt <= high[lc])
    case, coast, value = lc[inside], lt[inside], lv[inside]
    ends_case = np.concatenate([np.arange(n), np.arange(n)])
    ends = np.concatenate([low, high])
    known = set(zip(case.tolist(), coast.tolist(), strict=True))
    missing = np.array([(c, t) not in known for c, t in zip(ends_case.tolist(), ends.tolist(),
                                                            strict=True)], dtype=bool)
    evaluations = 0
    new_case, new_coast = ends_case[missing], ends[missing]
    stop = SCREEN_STOP_STEPS * periods / 4
    listed_best = np.full(n, -np.inf)
    np.maximum.at(listed_best, case, value)
    step_change = lipschitz * periods / 4
    if curvature is not None:
        step_change = np.minimum(step_change, curvature * (periods / 4) ** 2 / 8)
    if free is not None:
        step_change = np.minimum(step_change, free.curvature() * (periods / 4) ** 2 / 8)
    halved = ~(step_change > SCREEN_SLOPE_MAX * listed_best)
    while True:
        if new_case.size:
            v, _kept = evaluate(new_case, new_coast)
            evaluations += new_case.size
            case = np.concatenate([case, new_case])
            coast = np.concatenate([coast, new_coast])
            value = np.concatenate([value, v])
        order = np.lexsort((coast, case))
        case, coast, value = case[order], coast[order], value[order]
        best = np.full(n, -np.inf)
        np.maximum.at(best, case, value)
        left = np.flatnonzero(case[:-1] == case[1:])
        c = case[left]
        width = coast[left + 1] - coast[left]
        reach = 0.5 * (value[left] + value[left + 1] + lipschitz[c] * width)
        if curvature is not None:
            reach = np.minimum(reach, chord_bend_top(value[left], value[left + 1], width,
                                                     curvature[c]))
        floor = best[c] * (1 - TIE_TOLERANCE)
        if free is not None:  # where the cheaper bounds leave the interval open
            k = np.flatnonzero(~(reach < floor))
            reach[k] = np.minimum(reach[k], free.top(c[k], value[left[k]],
                                                     value[left[k] + 1], coast[left[k]],
                                                     coast[left[k] + 1]))
        open_ = ~(reach < floor)  # NaN or inf: open
        split = open_ & (width > stop[c]) & halved[c]
        if not np.any(split):
            break
        new_case = c[split]
        new_coast = 0.5 * (coast[left[split]] + coast[left[split] + 1])

    # the open intervals, merged into runs per case
    opened = left[open_ & (width > 0)]
    start = np.r_[True, (opened[1:] != opened[:-1] + 1)
                  | (case[opened[1:]] != case[opened[:-1]])] if opened.size else opened
    end = np.r_[start[1:], True] if opened.size else opened
    owner = case[opened[start]] if opened.size else np.zeros(0, dtype=np.intp)
    run_low = coast[opened[start]] if opened.size else np.zeros(0)
    run_high = coast[opened[end] + 1] if opened.size else np.zeros(0)
    searched = np.zeros(n)
    np.add.at(searched, owner, run_high - run_low)
    span = high - low
    fraction = np.where(span > 0, searched / np.where(span > 0, span, 1.0), 0.0)

    out_coast = np.full(n, np.nan)
    out_value = np.full(n, -np.inf)
    out_kept: tuple | None = None
    if owner.size:
        found_coast, found_value, found_kept = search_runs(owner, run_low, run_high)
        top = np.full(n, -np.inf)
        np.maximum.at(top, owner, found_value)
        tied = np.flatnonzero(found_value >= top[owner] * (1 - TIE_TOLERANCE))
        tied = tied[np.lexsort((found_coast[tied], owner[tied]))]
        first = tied[np.r_[True, owner[tied][1:] != owner[tied][:-1]]]
        k = owner[first]
        out_coast[k], out_value[k] = found_coast[first], found_value[first]
        out_kept = tuple(_rows_of(part, n, k, first) for part in found_kept)
    # a screen point above every run (the search's resolution only): evaluated again
    order = np.lexsort((coast, -value, case))
    best_row = order[np.r_[True, case[order][1:] != case[order][:-1]]]
    above = best_row[value[best_row] > out_value[case[best_row]] * (1 + TIE_TOLERANCE)]
    if above.size:
        k = case[above]
        v, kept = evaluate(k, coast[above])
        evaluations += above.size
        out_coast[k], out_value[k] = coast[above], v
        if out_kept is None:
            out_kept = tuple(_rows_of(part, n, k, np.arange(k.size)) for part in kept)
        else:
            for target, part in zip(out_kept, kept, strict=True):
                target[k] = part
    if out_kept is None:  # every case with a range has a run (f is continuous)
        raise RuntimeError("screened t_B search: no run was searched (a screen without "
                           "open intervals; please report this input)")
    return ScreenedSearch(out_coast, out_value, out_kept, evaluations, fraction)


def chord_bend_top(f_a: FloatArray, f_b: FloatArray, width: FloatArray,
                   curvature: FloatArray) -> FloatArray:
    """The largest, over [a, b] (``width`` b − a), of the chord from f(a) to f(b) plus
    M·(t − a)·(b − t)/2 (M ``curvature``, ≥ 0, inf: no bound): with the bend β = M·w²/2
    and Δ = f(b) − f(a), (f(a) + f(b))/2 + β/4 + Δ²/(4β) where |Δ| < β (the top inside),
    else max(f(a), f(b)); at most max(f(a), f(b)) + M·w²/8."""
    bend = np.asarray(curvature, dtype=float) * np.asarray(width, dtype=float) ** 2 / 2
    rise = f_b - f_a
    inside = np.abs(rise) < bend
    safe = np.where(inside, bend, 1.0)
    with np.errstate(invalid="ignore"):
        top = np.where(np.isinf(bend), np.inf,
                       0.5 * (f_a + f_b) + 0.25 * safe + rise**2 / (4 * safe))
    return np.where(inside, top, np.maximum(f_a, f_b))


def _rows_of(part: np.ndarray, n: int, cases: NDArray[np.intp], rows: NDArray[np.intp]
             ) -> np.ndarray:
    """An (n, …) array holding ``part[rows]`` at ``cases`` (NaN, or 0, elsewhere)."""
    out = np.full((n, *part.shape[1:]), np.nan) if part.dtype.kind == "f" else np.zeros(
        (n, *part.shape[1:]), dtype=part.dtype)
    out[cases] = part[rows]
    return out
