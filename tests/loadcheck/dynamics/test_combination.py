"""The largest |w·q(t) + c·s(t)| over time and coast time (`loadcheck.dynamics.combination`),
e.g. the slewing-ring torque (J_s − m2·r²)·φ̈ − r·k2·x2.

Checked against brute force: the exact response (`response`) sampled densely over t, with
both one-sided limits at every knot, and over a dense grid of coast times; and against an
independent integration (scipy solve_ivp) of eq. 3 with the torque evaluated on it.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loadcheck.dynamics import modal_system, response, slewing_acceleration
from loadcheck.dynamics.combination import (
    SlewingCycles,
    combination_problem,
    combination_sweep,
    largest_combination,
)
from loadcheck.dynamics.vibration_model import STRUCTURE, identify

from .signals import values_at

RADIUS_M = 50.0
WINDOW_S = 60.0


def two_mass(zeta: float = 0.0):
    p = identify([8000.0], [10.0], [0.6], [1.9])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    weights = np.zeros(2)
    weights[STRUCTURE] = -RADIUS_M * p.structure_stiffness_n_per_m[0]
    return p, system, p.load_vector([RADIUS_M]), weights


def dense_largest(system, load, excitation, weights, c, window, points=400_001):
    """max |w·q + c·s| sampled densely, plus both limits at every knot (exact values)."""
    times = np.linspace(0.0, window, points)
    knots = excitation.t_knots[0]
    knots = knots[knots <= window]
    every = np.concatenate([times, knots])
    q, _ = response(system, load, excitation, every[None, :])
    s = values_at(excitation, every)[0]
    combined = weights @ q[0] + c * s
    # left limits: s just before each knot (the response is continuous)
    before = values_at(excitation, np.nextafter(knots, -np.inf))[0]
    left = weights @ q[0][:, times.size:] + c * before
    values = np.concatenate([combined, left])
    at = np.concatenate([every, knots])
    i = int(np.argmax(np.abs(values)))
    return values[i], at[i]


@pytest.mark.parametrize(("profile", "jerk", "coast", "zeta", "direct"), [
    ("rectangular", None, 3.0, 0.0, 4e6),
    ("rectangular", None, 0.0, 0.0, 4e6),
    ("rectangular", None, 5.0, 0.02, 4e6),
    ("rectangular", None, 3.0, 0.0, 4e7),  # the φ̈ term governs: a knot's left limit
    ("jerk_limited", 1.5, 3.0, 0.0, 4e6),
    ("jerk_limited", 1.0, 7.0, 0.03, 4e7),
])
def test_largest_combination_against_dense_sampling(profile, jerk, coast, zeta, direct):
    p, system, load, weights = two_mass(zeta)
    c = direct - p.structure_mass_kg[0] * RADIUS_M**2
    excitation = slewing_acceleration(profile, 0.01, 0.002, coast, jerk)
    found = largest_combination(system, load, excitation, weights, c, WINDOW_S)
    value, at = dense_largest(system, load, excitation, weights, c, WINDOW_S)
    # the search is exact: never below the dense maximum, above it by the sampling's miss
    assert abs(found.value[0]) >= abs(value) * (1 - 1e-12)
    assert abs(found.value[0]) == pytest.approx(abs(value), rel=1e-7)
    assert np.sign(found.value[0]) == np.sign(value)
    assert found.t_max[0] == pytest.approx(at, abs=2e-3)


def test_left_limit_at_a_knot_is_found():
    """With a large direct term and no coast the largest |T| is just before the end of
    braking (s = −ω̇ there, 0 after, where the search takes a segment's end value from the
    next one's start): the left limit's value, at the knot t = 2·t_a."""
    _p, system, load, weights = two_mass()
    c = 1e9
    excitation = slewing_acceleration("rectangular", 0.01, 0.002, 0.0)
    found = largest_combination(system, load, excitation, weights, c, WINDOW_S)
    end_of_braking = 10.0
    q, _ = response(system, load, excitation, [[end_of_braking]])
    left = weights @ q[0][:, 0] + c * -0.002
    assert found.value[0] == pytest.approx(left, rel=1e-12)
    assert found.t_max[0] == pytest.approx(end_of_braking, abs=1e-12)
    value, _ = dense_largest(system, load, excitation, weights, c, WINDOW_S)
    assert abs(found.value[0]) >= abs(value) * (1 - 1e-12)


def test_history_against_integration():
    """T(t) = w·q(t) + c·φ̈(t) of the exact response against solve_ivp of eq. 3
    integrated piece by piece, and its largest magnitude against the largest over the
    integration's dense output and the knots."""
    p, system, load, weights = two_mass(0.0)
    m1, k1 = p.load_mass_kg[0], p.rope_stiffness_n_per_m[0]
    m2, k2 = p.structure_mass_kg[0], p.structure_stiffness_n_per_m[0]
    c = 4e6 - m2 * RADIUS_M**2
    excitation = slewing_acceleration("jerk_limited", 0.01, 0.002, 4.0, 1.2)
    knots = [*excitation.t_knots[0].tolist(), WINDOW_S]
    state = np.zeros(4)
    best = 0.0
    for k in range(len(knots) - 1):
        start, stop = knots[k], knots[k + 1]
        if stop <= start:
            continue
        value, slope = excitation.values[0, k], excitation.slopes[0, k]

        def rhs(t, y, start=start, value=value, slope=slope):
            x1, x2, v1, v2 = y
            base = RADIUS_M * (value + slope * (t - start))
            a2 = (k1 * x1 - k2 * x2 - m2 * base) / m2
            a1 = (-k1 * x1 - m1 * base) / m1 - a2
            return [v1, v2, a1, a2]

        solution = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-12,
                             atol=1e-14, dense_output=True)
        t = np.linspace(start, stop, 4001)
        y = solution.sol(t)
        torque = c * (value + slope * (t - start)) + weights[STRUCTURE] * y[1]
        exact_q, _ = response(system, load, excitation, t[None, :])
        exact = weights @ exact_q[0] + c * values_at(excitation, t)[0]
        scale = np.max(np.abs(torque))
        np.testing.assert_allclose(exact[1:-1], torque[1:-1], atol=1e-8 * scale)
        best = max(best, float(np.max(np.abs(torque))))
        state = solution.y[:, -1]
    found = largest_combination(system, load, excitation, weights, c, WINDOW_S)
    assert abs(found.value[0]) >= best * (1 - 1e-9)
    assert abs(found.value[0]) == pytest.approx(best, rel=1e-6)


@pytest.mark.parametrize(("profile", "jerk", "zeta"), [("rectangular", None, 0.05),
                                                       ("jerk_limited", 1.2, 0.02)])
def test_damped_ring_torque_is_the_rate_of_angular_momentum(profile, jerk, zeta):
    """With damping the ring torque is the rate of the turned parts' angular momentum,
    J_rest·φ̈ + r·(m1·(r·φ̈ + ẍ1 + ẍ2) + m2·(r·φ̈ + ẍ2)), taken from the accelerations of an
    independent integration (solve_ivp) of eq. 3 with the classical damping matrix
    C = M·Φ·diag(2ζω)·Φ⁻¹: the exact w·q + v·q̇ + c·φ̈ with the damping forces v
    (`ModalSystem.damping_force_weights`) agrees with it at every sample and in its peak.
    The elastic forces alone (v = 0) do not: they differ by ~2ζ of the dynamic part."""
    p, system, load, weights = two_mass(zeta)
    m1, k1 = p.load_mass_kg[0], p.rope_stiffness_n_per_m[0]
    m2, k2 = p.structure_mass_kg[0], p.structure_stiffness_n_per_m[0]
    mass, stiffness = p.mass_matrix()[0], p.stiffness_matrix()[0]
    values, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    damping = (mass @ vectors @ np.diag(2 * zeta * np.sqrt(values.real))
               @ np.linalg.inv(vectors)).real
    c = 4e6 - m2 * RADIUS_M**2  # J_rest = J_s − m2·r²
    rates = system.damping_force_weights(weights)
    excitation = slewing_acceleration(profile, 0.01, 0.002, 4.0, jerk)
    knots = [*excitation.t_knots[0].tolist(), WINDOW_S]
    state, best, elastic_gap, scale = np.zeros(4), 0.0, 0.0, 0.0
    for k in range(len(knots) - 1):
        start, stop = knots[k], knots[k + 1]
        if stop <= start:
            continue
        value, slope = excitation.values[0, k], excitation.slopes[0, k]

        def accelerations(t, y, start=start, value=value, slope=slope):
            x1, x2, v1, v2 = y
            base = RADIUS_M * (value + slope * (t - start))
            c1, c2 = damping @ np.array([v1, v2])
            a2 = (k1 * x1 - k2 * x2 - m2 * base - c2) / m2
            a1 = (-k1 * x1 - m1 * base - c1) / m1 - a2
            return a1, a2, base

        def rhs(t, y, accelerations=accelerations):
            a1, a2, _ = accelerations(t, y)
            return [y[2], y[3], a1, a2]

        solution = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-12,
                             atol=1e-14, dense_output=True)
        every = np.linspace(start, stop, 2001)  # the ends: this piece's one-sided limits
        y = solution.sol(every)
        a1, a2, base = accelerations(every, y)
        phi_ddot = base / RADIUS_M
        torque = c * phi_ddot + RADIUS_M * (m1 * (base + a1 + a2) + m2 * (base + a2))
        best = max(best, float(np.max(np.abs(torque))))
        t, torque, phi_ddot = every[1:-1], torque[1:-1], phi_ddot[1:-1]
        q, q_dot = response(system, load, excitation, t[None, :])
        exact = weights @ q[0] + rates[0] @ q_dot[0] + c * values_at(excitation, t)[0]
        elastic = weights @ q[0] + c * values_at(excitation, t)[0]
        dynamic = np.max(np.abs(torque - c * phi_ddot))
        np.testing.assert_allclose(exact, torque, atol=1e-8 * max(dynamic, 1.0))
        elastic_gap = max(elastic_gap, float(np.max(np.abs(elastic - torque))))
        scale = max(scale, dynamic)
        state = solution.y[:, -1]
    assert elastic_gap > zeta * scale  # the damping forces are not negligible here
    found = largest_combination(system, load, excitation, weights, c, WINDOW_S, rates)
    assert abs(found.value[0]) >= best * (1 - 1e-9)
    assert abs(found.value[0]) == pytest.approx(best, rel=1e-6)


@pytest.mark.parametrize(("profile", "jerk", "zeta"), [("rectangular", None, 0.0),
                                                       ("jerk_limited", 1.5, 0.02)])
def test_sweep_against_brute_force_over_time_and_coast_time(profile, jerk, zeta):
    """The continuous sweep's value is at least every listed and gridded t_B's and within
    the brute force's resolution of the largest over a dense t_B grid."""
    p, system, load, weights = two_mass(zeta)
    c = 4e6 - p.structure_mass_kg[0] * RADIUS_M**2
    cycles = SlewingCycles(profile, np.array([0.01]), np.array([0.002]),
                           None if jerk is None else np.array([jerk]))
    listed = [np.array([0.0, 2.0, 4.0, 6.0])]
    found = combination_sweep(system, load, cycles, weights, np.array([c]),
                              np.array([WINDOW_S]), listed, np.array([True]))
    discrete = combination_sweep(system, load, cycles, weights, np.array([c]),
                                 np.array([WINDOW_S]), listed, np.array([False]))
    brute_coast = np.linspace(0.0, 6.0, 1201)  # 5 ms apart, far inside a period
    brute = largest_combination(system.take(np.zeros(brute_coast.size, dtype=np.intp)),
                                np.repeat(load, brute_coast.size, axis=0),
                                slewing_acceleration(profile, 0.01, 0.002, brute_coast, jerk),
                                weights, c, WINDOW_S)
    k = int(np.argmax(np.abs(brute.value)))
    assert abs(found.value[0]) >= abs(brute.value[k]) * (1 - 1e-9)
    assert abs(found.value[0]) == pytest.approx(abs(brute.value[k]), rel=1e-4)
    assert found.coast_time_s[0] == pytest.approx(brute_coast[k], abs=0.02)
    assert abs(found.value[0]) >= abs(discrete.value[0]) * (1 - 1e-12)
    # the discrete sweep is the largest over the listed t_B, at one of them
    assert discrete.coast_time_s[0] in listed[0]
    at_listed = largest_combination(system.take(np.zeros(4, dtype=np.intp)),
                                    np.repeat(load, 4, axis=0),
                                    slewing_acceleration(profile, 0.01, 0.002, listed[0], jerk),
                                    weights, c, WINDOW_S)
    assert abs(discrete.value[0]) == pytest.approx(np.max(np.abs(at_listed.value)), rel=1e-12)
    # the time reported gives back the value
    excitation = slewing_acceleration(profile, 0.01, 0.002, found.coast_time_s, jerk)
    q, _ = response(system, load, excitation, found.t_max[:, None])
    s = values_at(excitation, found.t_max[:, None])[0, 0]
    s_left = values_at(excitation, np.nextafter(found.t_max, -np.inf)[:, None])[0, 0]
    again = [weights @ q[0][:, 0] + c * s, weights @ q[0][:, 0] + c * s_left]
    assert min(abs(a - found.value[0]) for a in again) <= 1e-9 * abs(found.value[0])


def test_batch_does_not_change_a_case():
    """A case gives the same value alone and within a batch of other cases."""
    p, system, load, weights = two_mass()
    c = 4e6 - p.structure_mass_kg[0] * RADIUS_M**2
    coast = np.array([0.0, 1.3, 3.0, 8.5])
    batch = largest_combination(system.take(np.zeros(4, dtype=np.intp)),
                                np.repeat(load, 4, axis=0),
                                slewing_acceleration("rectangular", 0.01, 0.002, coast),
                                weights, c, WINDOW_S)
    for i, t_b in enumerate(coast):
        alone = largest_combination(system, load,
                                    slewing_acceleration("rectangular", 0.01, 0.002, t_b),
                                    weights, c, WINDOW_S)
        assert alone.value[0] == pytest.approx(batch.value[i], rel=1e-12)
        assert alone.t_max[0] == pytest.approx(batch.t_max[i], abs=1e-9)


# --- one search per case for a combination that jumps at its knots ---------------------


def test_equal_limits_at_a_knot_give_the_right_one():
    """T = c·s alone, s rising to +a just before t = 1 s and jumping to −a there: the two
    limits at the knot are equal in magnitude and the largest |T|; the right limit (the
    excitation's own value at the knot, which is right-continuous) is reported."""
    from loadcheck.dynamics import Excitation

    _p, system, load, _weights = two_mass()
    a, c = 0.002, 1e6
    s = Excitation(np.array([[0.0, 1.0, 2.0]]), np.array([[0.0, -a, 0.0]]),
                   np.array([[a, a, 0.0]]))
    found = largest_combination(system, load, s, np.zeros(2), c, WINDOW_S)
    assert found.t_max[0] == 1.0
    assert found.value[0] == pytest.approx(-c * a, rel=1e-15)
    # mirrored (−a rising to 0, then +a falling): the larger limit, the left one, wins
    s = Excitation(np.array([[0.0, 1.0, 2.0]]), np.array([[0.0, 0.5 * a, 0.0]]),
                   np.array([[a, -0.5 * a, 0.0]]))
    found = largest_combination(system, load, s, np.zeros(2), c, WINDOW_S)
    assert found.t_max[0] == 1.0
    assert found.value[0] == pytest.approx(c * a, rel=1e-15)


def test_a_window_ending_at_a_knot_takes_both_limits():
    """The window ends exactly where braking starts (t_a + t_B): there s jumps from 0 to
    −ω̇_d (twice ω̇), and with a direct term far above the structure's the right limit
    governs."""
    _p, system, load, weights = two_mass()
    c = 1e10
    excitation = slewing_acceleration("rectangular", 0.01, 0.002, 3.0,
                                      deceleration_rad_s2=0.004)
    start_of_braking = 8.0
    found = largest_combination(system, load, excitation, weights, c, start_of_braking)
    q, _ = response(system, load, excitation, [[start_of_braking]])
    right = weights @ q[0][:, 0] + c * -0.004
    assert found.t_max[0] == start_of_braking
    assert found.value[0] == pytest.approx(right, rel=1e-12)
    value, _ = dense_largest(system, load, excitation, weights, c, start_of_braking)
    assert abs(found.value[0]) >= abs(value) * (1 - 1e-12)


def test_each_row_is_one_search(monkeypatch):
    """The solver path is chosen by the number of rows (not rows × segments), and every
    row is searched once."""
    from loadcheck.dynamics import solver

    asked = []
    choose = solver.choose
    monkeypatch.setattr(solver, "choose", lambda n: asked.append(n) or choose(n))
    monkeypatch.delenv(solver.SOLVER_ENV, raising=False)
    _p, system, load, weights = two_mass()
    coast = np.linspace(0.0, 9.0, 7)
    largest_combination(system.take(np.zeros(7, dtype=np.intp)), np.repeat(load, 7, axis=0),
                        slewing_acceleration("rectangular", 0.01, 0.002, coast), weights,
                        1e6, WINDOW_S)
    assert asked == [7]


# --- The slope of f(t_B) = max_t |T(t; t_B)| and the one t_B search (issues 20, 23) ------
# f' by the envelope theorem (`combination_problem`) against central finite differences,
# and `combination_sweep`'s continuous search against brute force over t_B.

SLOPE_SETTINGS = [  # profile, jerk time, damping ratio, deceleration (None: = acceleration)
    ("rectangular", None, 0.0, None),
    ("jerk_limited", 1.5, 0.0, None),
    ("rectangular", None, 0.04, None),
    ("rectangular", None, 0.0, 0.0035),  # braking faster than accelerating
    ("jerk_limited", 1.0, 0.02, 0.0013),  # … slower, damped
]
SPEED, ACCELERATION = 0.01, 0.002  # t_a = 5 s


def _torque_problem(profile, jerk, zeta, deceleration, direct, window, n):
    p, system, load, weights = two_mass(zeta)
    c = direct - p.structure_mass_kg[0] * RADIUS_M**2
    cycles = SlewingCycles(profile, np.full(n, SPEED), np.full(n, ACCELERATION),
                           None if jerk is None else np.full(n, jerk),
                           None if deceleration is None else np.full(n, deceleration))
    rates = system.damping_force_weights(weights)  # the ring torque's damping forces
    problem = combination_problem(system.take(np.zeros(n, dtype=np.intp)),
                                  np.repeat(load, n, axis=0), cycles,
                                  np.tile(weights, (n, 1)), np.full(n, c), np.full(n, window),
                                  np.repeat(rates, n, axis=0))
    omega = float(np.max(system.natural_frequencies_rad_s))
    return problem, cycles, omega


def test_the_slope_over_t_b_is_the_finite_difference():
    """At random t_B away from kinks (the maximiser on one branch over ±h, both one-sided
    differences alike), f' equals the central difference of f, in all three places of
    the maximiser: before the braking starts (f' = 0), from it on (crests and φ̈'s moving
    knots) and at the window's end (a window that ends during or just after braking)."""
    rng = np.random.default_rng(2023)
    h = 1e-5
    places = {"before": 0, "moving": 0, "end": 0}
    for profile, jerk, zeta, deceleration in SLOPE_SETTINGS:
        braking_time = SPEED / (deceleration or ACCELERATION)
        for direct, window, longest in (
                (4e6, WINDOW_S, 8.0), (4e7, WINDOW_S, 8.0),
                # windows that end during braking: the maximiser at the end (the braking
                # from D to the end growing with t_B) for a part of the t_B
                (1e6, 5.0 + 3.0 + 0.5 * braking_time, 3.0),
                (4e7, 5.0 + 3.0 + 0.5 * braking_time, 3.0)):
            n = 40
            coast = rng.uniform(h, longest, n)
            problem, cycles, omega = _torque_problem(profile, jerk, zeta, deceleration,
                                                     direct, window, n)
            case = np.arange(n)
            found, f, slope = problem(case, coast)
            up, f_up, _ = problem(case, coast + h)
            down, f_down, _ = problem(case, coast - h)
            central = (f_up - f_down) / (2 * h)
            right, left = (f_up - f) / h, (f - f_down) / h
            start = cycles.start_of_braking(case, coast)
            place = np.where(found.t_max >= window - 1e-9, "end",
                             np.where(found.t_max >= start - 1e-9, "moving", "before"))
            one_branch = ((np.abs(up.t_max - found.t_max) <= 1.5 * h)
                          & (np.abs(down.t_max - found.t_max) <= 1.5 * h)
                          & (np.abs(right - left) <= 1e-3 * omega * f))
            scale = omega * f
            for k in np.flatnonzero(one_branch):
                assert abs(slope[k] - central[k]) <= 1e-6 * scale[k] + 1e-4 * abs(central[k]), (
                    profile, place[k], coast[k], slope[k], central[k])
                if place[k] == "before":
                    assert slope[k] == 0.0
                places[str(place[k])] += 1
    assert all(count >= 5 for count in places.values()), places


def _brute_force_sweep(problem, low, high, points=1601, fine=201):
    """max over t_B of f on a dense grid, then a fine grid around each of its five highest
    local maxima (and the ends)."""
    coast = np.linspace(low, high, points)
    _, f, _ = problem(np.zeros(points, dtype=np.intp), coast)
    interior = np.flatnonzero((f[1:-1] >= f[:-2]) & (f[1:-1] >= f[2:])) + 1
    best = interior[np.argsort(f[interior])[::-1][:5]]
    top = f.max()
    step = coast[1] - coast[0]
    for k in best:
        around = np.linspace(max(coast[k] - step, low), min(coast[k] + step, high), fine)
        _, g, _ = problem(np.zeros(fine, dtype=np.intp), around)
        top = max(top, g.max())
    return top


@pytest.mark.parametrize(("profile", "jerk", "zeta", "deceleration"), SLOPE_SETTINGS)
@pytest.mark.parametrize("direct", [4e6, 4e7])
def test_the_continuous_sweep_against_brute_force_over_t_b(profile, jerk, zeta,
                                                           deceleration, direct):
    """`combination_sweep` (the one t_B search on the envelope theorem's slope) never
    below a dense t_B grid refined around its highest maxima, and its value a true value:
    the largest |T| over time at the t_B it reports."""
    p, system, load, weights = two_mass(zeta)
    c = direct - p.structure_mass_kg[0] * RADIUS_M**2
    cycles = SlewingCycles(profile, np.array([SPEED]), np.array([ACCELERATION]),
                           None if jerk is None else np.array([jerk]),
                           None if deceleration is None else np.array([deceleration]))
    listed = [np.array([0.0, 2.0, 4.0, 6.0, 8.0])]
    found = combination_sweep(system, load, cycles, weights, np.array([c]),
                              np.array([WINDOW_S]), listed, np.array([True]),
                              system.damping_force_weights(weights))
    problem, _, _ = _torque_problem(profile, jerk, zeta, deceleration, direct, WINDOW_S, 1)
    brute = _brute_force_sweep(problem, 0.0, 8.0)
    ours = abs(found.value[0])
    assert ours >= brute * (1 - 1e-9)
    assert ours <= brute * (1 + 1e-5)  # the brute force resolves the top to ~1e-6
    assert 0.0 <= found.coast_time_s[0] <= 8.0
    again, _, _ = problem(np.zeros(1, dtype=np.intp), found.coast_time_s)
    assert again.value[0] == pytest.approx(found.value[0], rel=1e-12)
    assert again.t_max[0] == pytest.approx(found.t_max[0], abs=1e-9)
