"""High coupled modes of the N-mode model by their static response (mode-acceleration
method, `loadcheck.dynamics.structure_modes.quasi_static_split`): the bound on what their
dynamics add, checked against an independent integration (scipy solve_ivp) of the whole
N + 1 system written from the physics (load, structure modes, ring torque from the angular
momentum), never exceeded and not vacuous; the cycle's variations in closed form."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from loadcheck.constants import GRAVITY_M_S2
from loadcheck.dynamics import Excitation, modal_system, response, slewing_acceleration
from loadcheck.dynamics.structure_modes import (
    LOAD,
    STRUCTURE,
    NModeModel,
    StructureModes,
    cycle_variation,
    frozen_mode_bound,
    quasi_static_split,
)


def test_cycle_variation_in_closed_form() -> None:
    speed, accel, braking = np.array([0.02]), np.array([0.004]), np.array([0.003])
    v, j, v1 = cycle_variation("rectangular", speed, accel, None, braking)
    assert v[0] == pytest.approx(2 * (0.004 + 0.003))
    assert j[0] == pytest.approx(2 * (0.004 + 0.003))
    assert v1[0] == 0.0
    jerk = np.array([1.0])
    v, j, v1 = cycle_variation("jerk_limited", speed, accel, jerk, braking)
    a = 0.02 / (0.02 / 0.004 - 1.0)  # plateau ω/(t_a − t_j)
    d = 0.02 / (0.02 / 0.003 - 1.0)
    assert v[0] == pytest.approx(2 * (a + d))
    assert j[0] == pytest.approx(0.0, abs=1e-15)
    assert v1[0] == pytest.approx(4 * (a + d) / 1.0)


@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_one_mode_bound_is_reached_by_a_step_and_never_exceeded(zeta: float) -> None:
    """ξ̈ + 2ζΩξ̇ + Ω²ξ = g·H(t): |ξ − g/Ω²| ≤ |g|·β, reached (undamped) after the step."""
    omega, g = 7.0, 3.0
    step = Excitation(np.array([[0.0]]), np.array([[1.0]]), np.array([[0.0]]))
    v, j, v1 = 1.0, 1.0, 0.0
    beta = frozen_mode_bound(omega, zeta, v, j, v1)
    t = np.linspace(0.0, 6.0, 4001)
    sol = solve_ivp(lambda _t, y: [y[1], g - 2 * zeta * omega * y[1] - omega**2 * y[0]],
                    (0.0, 6.0), [0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-13)
    error = np.abs(sol.y[0] - g / omega**2)
    assert np.max(error) <= abs(g) * beta * (1 + 1e-8)
    assert np.max(error) >= 0.9 * abs(g) * beta  # tight: the step's own static response
    assert step.n_cases == 1


def _crane(rng: np.random.Generator, n_modes: int):
    m1 = rng.uniform(2e3, 1e4)
    length = rng.uniform(2.0, 30.0)
    radius = rng.uniform(15.0, 60.0)
    low = rng.uniform(2.0, 4.0)
    omega = np.sort(low * np.concatenate([[1.0], rng.uniform(1.5, 12.0, n_modes - 1)]))
    mass = rng.uniform(5e3, 3e4, n_modes) * np.linspace(1.0, 3.0, n_modes)
    phi = rng.choice([-1.0, 1.0], n_modes) / np.sqrt(mass)
    share = np.full(n_modes, 0.12 / (n_modes - 1))
    share[0] = 0.85
    gamma = share * radius / phi
    j_s = 1.1 * np.sum(gamma**2)
    return m1, length, radius, omega, phi, gamma, j_s


def _full_integration(m1, length, radius, omega, phi, gamma, j_s, zeta, excitation, times):
    """The whole system by solve_ivp in the load's displacement y relative to the slewing
    crane and the modal coordinates η: m1·ÿ + k1·x1 = −m1·r·φ̈, η̈ + ω²·η = −Γ·φ̈ + φ·k1·x1
    (x1 = y − φᵀη), ζ on every coupled mode; outputs x2 = φᵀη, x1 and the ring torque,
    the rate of the angular momentum of the turned parts and the load, T = J_s·φ̈ +
    Σ Γ_i·η̈_i + m1·r·(r·φ̈ + ÿ) from the integrated accelerations (with damping its
    damping forces in them); undamped it is the model's elastic T = (J_s − Σ Γ_i²)·φ̈ −
    Σ Γ_i·ω_i²·η_i − r·(1 − Σ p_i)·k1·x1 (checked)."""
    k1 = m1 * GRAVITY_M_S2 / length
    n = omega.size
    mass = np.diag(np.r_[m1, np.ones(n)])
    stiffness = np.zeros((n + 1, n + 1))
    stiffness[0, 0] = k1
    stiffness[0, 1:] = stiffness[1:, 0] = -k1 * phi
    stiffness[1:, 1:] = np.diag(omega**2) + k1 * np.outer(phi, phi)
    force = np.r_[-m1 * radius, -gamma]
    w2, psi = eigh(stiffness, mass)
    damping = mass @ psi @ np.diag(2 * zeta * np.sqrt(w2)) @ psi.T @ mass
    m_inv = np.linalg.inv(mass)

    knots, values, slopes = (excitation.t_knots[0], excitation.values[0],
                             excitation.slopes[0])

    def accel(t: float) -> float:
        k = np.searchsorted(knots, t, side="right") - 1
        return 0.0 if k < 0 else values[k] + slopes[k] * (t - knots[k])

    def rhs(t, state):
        u, v = state[:n + 1], state[n + 1:]
        return np.r_[v, m_inv @ (force * accel(t) - damping @ v - stiffness @ u)]

    edges = np.unique(np.r_[0.0, knots[knots > 0], times[-1]])
    state = np.zeros(2 * (n + 1))
    out = np.zeros((2 * (n + 1), times.size))
    for a, b in itertools.pairwise(edges):
        inside = (times >= a) & (times < b) if b < times[-1] else (times >= a)
        wanted = times[inside]
        if wanted.size == 0 or wanted[-1] < b:
            wanted = np.r_[wanted, b]
        sol = solve_ivp(rhs, (a, b), state, t_eval=wanted, rtol=1e-11, atol=1e-14,
                        method="DOP853", first_step=1e-4)
        out[:, inside] = sol.y[:, :np.count_nonzero(inside)]
        state = sol.y[:, -1]
    u, v = out[:n + 1], out[n + 1:]
    phi_dd = np.array([accel(t) for t in times])
    acc = m_inv @ (force[:, None] * phi_dd - damping @ v - stiffness @ u)
    x2 = phi @ u[1:]
    x1 = u[0] - x2
    p_sum = np.sum(gamma * phi) / radius
    torque = j_s * phi_dd + gamma @ acc[1:] + m1 * radius * (radius * phi_dd + acc[0])
    if zeta == 0:
        elastic = ((j_s - np.sum(gamma**2)) * phi_dd - (gamma * omega**2) @ u[1:]
                   - radius * (1 - p_sum) * k1 * x1)
        assert np.max(np.abs(elastic - torque)) <= 1e-6 * np.max(np.abs(torque))
    return x2, x1, torque, phi_dd


@pytest.mark.parametrize(("profile", "zeta", "seed"), [
    ("rectangular", 0.0, 1), ("rectangular", 0.03, 2), ("jerk_limited", 0.0, 3),
    ("jerk_limited", 0.05, 4)])
def test_kept_modes_with_static_share_against_the_whole_system(profile, zeta, seed) -> None:
    """Random cranes with 5 structure modes, the split told to freeze all it may (a loose
    tolerance): x2, x1 and the ring torque of the kept modes plus the frozen ones' static
    share (loadcheck's solver) differ from the whole system's (solve_ivp) by at most the
    bound at every instant (the torque with its damping forces where damped: on the kept
    modes by `damping_force_weights`, the frozen ones' in the bound); and the bound is not
    vacuous."""
    rng = np.random.default_rng(seed)
    m1, length, radius, omega, phi, gamma, j_s = _crane(rng, 5)
    speed, acceleration, coast = 0.02, 0.004, 2.0
    jerk = 1.0 if profile == "jerk_limited" else None
    k1 = m1 * GRAVITY_M_S2 / length
    model = NModeModel(np.array([m1]), np.array([k1]), np.array([radius]),
                       StructureModes(omega[None], phi[None], gamma[None]))
    mass, stiffness, load = model.matrices()
    torque_w, torque_c = model.torque_coefficients(np.array([j_s]))
    outputs = np.zeros((1, 3, 6))
    outputs[0, 0, STRUCTURE] = outputs[0, 1, LOAD] = 1.0
    outputs[0, 2] = torque_w[0]
    references = np.ones((1, 3))
    variation = cycle_variation(profile, [speed], [acceleration],
                                None if jerk is None else [jerk])
    split = quasi_static_split(mass, stiffness, load, outputs, references, zeta, variation,
                               tolerance=np.inf, damping_forces=[False, False, True])
    assert split.kept[0] == 2  # everything above the lowest pair frozen

    excitation = slewing_acceleration(profile, [speed], [acceleration], [coast],
                                      None if jerk is None else [jerk])
    times = np.linspace(0.0, 25.0, 2501) + 1e-6  # off the knots
    x2, x1, torque, phi_dd = _full_integration(m1, length, radius, omega, phi, gamma, j_s,
                                               zeta, excitation, times)
    rows = np.array([0])
    r_mass, r_stiffness, r_load = split.reduced(rows)
    reduced = modal_system(r_mass, r_stiffness, zeta)
    xi, xi_dot = (part[0] for part in response(reduced, r_load, excitation, times))
    errors = []
    for o, (whole, direct) in enumerate(((x2, 0.0), (x1, 0.0), (torque, torque_c))):
        w, c = split.output(rows, outputs[:, o], direct)
        kept = w[0] @ xi + c[0] * phi_dd
        if o == 2:  # the torque's damping forces on the kept modes
            kept = kept + reduced.damping_force_weights(w)[0] @ xi_dot
        error = np.max(np.abs(kept - whole))
        scale = np.max(np.abs(whole))
        assert error <= split.bound[0, o] * (1 + 1e-6) + 1e-7 * scale, (o, error,
                                                                        split.bound[0, o])
        errors.append(error / split.bound[0, o])
    assert max(errors) > 0.05  # the bound is not vacuous


def test_the_lowest_pair_is_never_frozen_one_mode_is_the_paper() -> None:
    """One structure mode: the two coupled modes stay dynamic whatever the tolerance, so
    the N-mode model stays eq. 3 (stoelzner2020's numbers, tests/plugins)."""
    model = NModeModel(np.array([5e3]), np.array([5e3 * 9.81 / 10]), np.array([40.0]),
                       StructureModes([[30.0]], [[1 / np.sqrt(2e4)]],
                                      [[40.0 * np.sqrt(2e4)]]))
    mass, stiffness, load = model.matrices()
    outputs = np.zeros((1, 1, 2))
    outputs[0, 0, STRUCTURE] = 1.0
    split = quasi_static_split(mass, stiffness, load, outputs, np.ones((1, 1)), 0.0,
                               cycle_variation("jerk_limited", [0.02], [0.004], [2.0]),
                               tolerance=np.inf)
    assert split.kept[0] == 2 and not split.frozen()[0]
    assert split.bound[0, 0] == 0.0


def test_tolerance_chooses_the_frozen_modes_by_the_deciding_output_only() -> None:
    rng = np.random.default_rng(7)
    m1, length, radius, omega, phi, gamma, _ = _crane(rng, 6)
    k1 = m1 * GRAVITY_M_S2 / length
    model = NModeModel(np.array([m1]), np.array([k1]), np.array([radius]),
                       StructureModes(omega[None], phi[None], gamma[None]))
    mass, stiffness, load = model.matrices()
    outputs = np.zeros((1, 2, 7))
    outputs[0, 0, STRUCTURE] = outputs[0, 1, LOAD] = 1.0
    x1m, x2m, _ = model.quasi_static(radius * 0.004)
    references = np.abs(np.array([[x2m[0], x1m[0]]]))
    variation = cycle_variation("jerk_limited", [0.02], [0.004], [1.0])
    for tolerance in (1e-5, 1e-4, 1e-3, 1e-2):
        for deciding in ([True, False], [False, True]):
            split = quasi_static_split(mass, stiffness, load, outputs, references, 0.0,
                                       variation, tolerance, deciding=deciding)
            o = deciding.index(True)
            assert split.bound[0, o] <= tolerance * references[0, o]
            if split.kept[0] > 2:  # one more frozen mode would break the tolerance
                wider = quasi_static_split(mass, stiffness, load, outputs[:, o:o + 1],
                                           references[:, o:o + 1], 0.0, variation,
                                           np.inf)
                assert wider.kept[0] == 2
