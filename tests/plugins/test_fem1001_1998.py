"""FEM 1.001 (1998) two-mass model: closed forms, an independent integration, the plugin.

The reference here integrates eq. 2 with its sign misprint corrected (the rope pulls back),
m1·(ẍ + z̈) = −k1·z and m2·ẍ = k1·z + F, with scipy's DOP853 segment by segment
(restarted at every kink of the force history), never through the plugin's matrices or
the shared solver, and finds max |z| on its dense output by sampling and refining.
"""

from __future__ import annotations

import ast
import inspect
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from loadcheck.plugins import fem1001_1998 as fem
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from loadcheck import GRAVITY_M_S2
from loadcheck.configurations import configurations_of
from loadcheck.crane import CraneDefinition, Drive
from loadcheck.descriptors import Case
from loadcheck.dynamics import modal_system, response, slewing_acceleration
from loadcheck.dynamics.sweep import coast_time_sweeps
from loadcheck.engine import run
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.json_reader import parse_json
from loadcheck.records import case_records
from loadcheck.standards_data import load_editions
from loadcheck.testing import example_input, load_registry, results_by_case

METHOD = "fem1001:1998"
RTOL = 1e-6

# ----------------------------------------------------------------- reference integration


def rectangular_phi_ddot(drive: Drive, coast_s: float) -> list[tuple[float, float, float]]:
    """φ̈ as (start, end, value at start, slope) pieces: +ω̇ for t_a, 0, −ω̇ for t_a."""
    t_a = drive.acceleration_time_s
    a = drive.acceleration_rad_s2
    if drive.profile == "rectangular":
        return [(0.0, t_a, a, 0.0), (t_a, t_a + coast_s, 0.0, 0.0),
                (t_a + coast_s, 2 * t_a + coast_s, -a, 0.0)]
    # jerk-limited: ramps of t_j at both ends of each phase, plateau a_p·(t_a − t_j) = ω
    t_j = drive.jerk_time_s
    assert t_j is not None
    a_p = drive.speed_rad_s / (t_a - t_j)
    pieces = []
    for start, sign in ((0.0, 1.0), (t_a + coast_s, -1.0)):
        pieces += [
            (start, start + t_j, 0.0, sign * a_p / t_j),
            (start + t_j, start + t_a - t_j, sign * a_p, 0.0),
            (start + t_a - t_j, start + t_a, sign * a_p, -sign * a_p / t_j),
        ]
    pieces.insert(3, (t_a, t_a + coast_s, 0.0, 0.0))
    return pieces


def integrate_two_mass(
    m1: float, m2: float, k1: float, force_pieces, t_end: float, *,
    damping_ratio: float = 0.0, speed_held_after_s: float | None = None,
) -> list:
    """Dense solutions of y = [z, x, ż, ẋ], one per segment of the force history.

    `force_pieces` are (start, end, F at start, dF/dt). With `speed_held_after_s` the drive
    holds m2's speed from that time on (ẍ = 0). Damping (tests of ζ > 0) acts on the
    swing: 2ζω_r·ż in the swing equation, the modal damping of the elastic mode.
    """
    omega_r = math.sqrt(k1 / m1 + k1 / m2)
    knots = sorted({0.0, t_end, *[p[0] for p in force_pieces], *[p[1] for p in force_pieces]}
                   | ({speed_held_after_s} if speed_held_after_s is not None else set()))
    knots = [k for k in knots if k <= t_end]

    def force(t: float) -> float:
        for start, end, value, slope in force_pieces:
            if start <= t < end:
                return value + slope * (t - start)
        return 0.0

    def rhs(t, y, held):
        z, _, z_dot, _ = y
        x_ddot = 0.0 if held else (k1 * z + force(t)) / m2
        # m1·(ẍ + z̈) = −k1·z − (damping of the swing)
        z_ddot = -k1 * z / m1 - 2 * damping_ratio * omega_r * z_dot - x_ddot
        return [z_dot, y[3], z_ddot, x_ddot]

    state = np.zeros(4)
    segments = []
    for a, b in itertools.pairwise(knots):
        if b - a <= 0:
            continue
        mid = 0.5 * (a + b)
        held = speed_held_after_s is not None and mid > speed_held_after_s
        sol = solve_ivp(rhs, (a, b), state, method="DOP853", rtol=1e-12, atol=1e-15,
                        dense_output=True, args=(held,),
                        max_step=(b - a) / 4 if b - a > 0 else np.inf)
        assert sol.success
        segments.append((a, b, sol.sol))
        state = sol.y[:, -1]
    return segments


def max_abs_swing(segments, omega: float) -> tuple[float, float]:
    """(max |z|, its time) over all segments: samples at 1/200 period, then refinement."""
    best = (0.0, 0.0)
    for a, b, sol in segments:
        n = max(8, int((b - a) * omega / (2 * math.pi) * 200))
        t = np.linspace(a, b, n + 1)
        z = np.abs(sol(t)[0])
        for i in np.argsort(z)[-3:]:
            lo, hi = t[max(i - 1, 0)], t[min(i + 1, n)]
            res = minimize_scalar(lambda s, sol=sol: -abs(sol(s)[0]), bounds=(lo, hi),
                                  method="bounded", options={"xatol": 1e-12})
            for cand in (t[i], res.x):
                value = abs(sol(cand)[0])
                if value > best[0]:
                    best = (value, float(cand))
    return best


def reference_psi_load(model: fem.TwoMassModel, drive: Drive, coast_s: float,
                       damping_ratio: float = 0.0, horizon_s: float = 60.0) -> float:
    """max |k1·z| / (m1·a_m) of the force-excited cycle by numerical integration."""
    m1, m2, k1, r = (model.load_mass_kg, model.reduced_mass_kg, model.rope_stiffness_n_m,
                     model.radius_m)
    f = (m1 + m2) * r
    pieces = [(s, e, f * v, f * k) for s, e, v, k in rectangular_phi_ddot(drive, coast_s)]
    t_end = max(horizon_s, pieces[-1][1] + 3 * model.period_r_s)
    segments = integrate_two_mass(m1, m2, k1, pieces, t_end, damping_ratio=damping_ratio)
    z_max, _ = max_abs_swing(segments, model.omega_r_rad_s)
    t_a = drive.acceleration_time_s
    a_max = (drive.acceleration_rad_s2 if drive.profile == "rectangular"
             else drive.speed_rad_s / (t_a - drive.jerk_time_s))
    return z_max * k1 / (m1 * r * a_max)


def reference_speed_held(m1: float, m2: float, k1: float, t_a: float) -> float:
    """Rope-force ratio of the chart's variant: step force for t_a, then ẍ = 0."""
    a_m = 1.0
    pieces = [(0.0, t_a, (m1 + m2) * a_m, 0.0)]
    omega_a = math.sqrt(k1 / m1)
    t_end = t_a + 3 * 2 * math.pi / omega_a
    segments = integrate_two_mass(m1, m2, k1, pieces, t_end, speed_held_after_s=t_a)
    z_max, _ = max_abs_swing(segments, math.sqrt(k1 / m1 + k1 / m2))
    return z_max * k1 / (m1 * a_m)


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def edition():
    (found,) = [e for e in load_editions().of_kind(fem.KIND) if e.data.method_id == METHOD]
    return found


@pytest.fixture
def example_crane(example_data) -> CraneDefinition:
    """The example at its 11 listed t_B (the paper's, as the guideline's tests here)."""
    example_data["analysis"]["coast_time_search"] = "discrete"
    return CraneDefinition.model_validate(example_data)


def model_with(m1: float, m2: float, rope_length_m: float, radius_m: float = 50.0):
    return fem.TwoMassModel(load_mass_kg=m1, reduced_mass_kg=m2,
                            rope_stiffness_n_m=m1 * GRAVITY_M_S2 / rope_length_m,
                            radius_m=radius_m)


def drive(speed: float, accel: float, **extra) -> Drive:
    return Drive(name="d", speed_rad_s=speed, acceleration_rad_s2=accel, **extra)


def sweep_crane(coast_times_s: Sequence[float], damping_ratio: float = 0.0,
                duration_s: float = 60.0) -> CraneDefinition:
    """A crane that only carries the analysis settings the coast-time sweep reads."""
    return CraneDefinition.model_validate({
        "crane": {"manufacturer": "test", "model": "sweep", "type": "top_slewing"},
        "masses": {"items": [{"name": "jib", "mass_kg": 1000.0, "radius_m": 10.0}]},
        "drives": [{"name": "d", "speed_rad_s": 0.02, "acceleration_rad_s2": 0.004}],
        "configurations": [{"name": "c", "load_kg": 1000.0, "radius_m": 10.0,
                            "rope_length_m": 10.0, "omega1_rad_s": 0.5,
                            "omega2_rad_s": 2.0}],
        "analysis": {"coast_times_s": [float(t) for t in coast_times_s],
                     "damping_ratio": damping_ratio, "duration_s": duration_s},
        "design": {"phi5_assumed": 1.5},
    })


def fem_results(edition, cases: list[Case]) -> list:
    """The method's results for a batch of cases, one per case in their order."""
    return results_by_case(fem.evaluate_cases(edition, cases), cases)


def psi_load_sweep(model: fem.TwoMassModel, d: Drive, coast_times_s: Sequence[float],
                   damping_ratio: float = 0.0, duration_s: float = 60.0
                   ) -> tuple[np.ndarray, np.ndarray]:
    """psi_load = max |k1·z|/(m1·a_m) and t_max at each t_B, through the coast-time sweep
    both dynamic methods share (the plugin's own path, with the model's matrices)."""
    crane = sweep_crane(coast_times_s, damping_ratio, duration_s)
    case = Case(crane, configurations_of(crane)[0], d)
    (sweep,) = coast_time_sweeps(
        [case.drive], [case.crane.analysis], model.mass_matrix()[None],
        model.stiffness_matrix()[None],
        model.load_vector()[None], np.array([model.omega_r_rad_s]), fem.SWING)
    a_max = (d.acceleration_rad_s2 if d.profile == "rectangular"
             else d.speed_rad_s / (d.acceleration_time_s - d.jerk_time_s))
    scale = model.rope_stiffness_n_m / (model.load_mass_kg * model.radius_m * a_max)
    return sweep.peak * scale, sweep.t_max_s


JUST_THE_CYCLE_S = 1e-3
"""A duration_s shorter than any cycle: the sweep's window is then the cycle and the
periods after it, nothing more."""


def swing_history(model: fem.TwoMassModel, d: Drive, coast_s: float, times, zeta=0.0):
    """z(t), ż(t) of the model from the shared solver."""
    system = modal_system(model.mass_matrix()[None], model.stiffness_matrix()[None], zeta)
    excitation = slewing_acceleration(d.profile, np.array([d.speed_rad_s]),
                                      np.array([d.acceleration_rad_s2]), np.array([coast_s]),
                                      None if d.jerk_time_s is None
                                      else np.array([d.jerk_time_s]))
    q, q_dot = response(system, model.load_vector()[None], excitation, np.asarray(times))
    return q[0, fem.SWING], q_dot[0, fem.SWING]


# --------------------------------------------------------------------------- the model


def test_reduced_mass_and_frequencies_by_hand(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)
    model = fem.TwoMassModel.of(crane, configurations_of(crane)[0])
    # Σ m_i r_i² + J = 10 t·30² + 20 t·10² + 50 000 = 11 050 000 kg·m², r = 40 m
    assert fem.reduced_mass_kg(crane, 40.0) == pytest.approx(11_050_000 / 1600)
    assert model.reduced_mass_kg == pytest.approx(6906.25)
    assert model.rope_stiffness_n_m == pytest.approx(2000 * 9.81 / 10)
    assert model.mass_ratio == pytest.approx(2000 / 6906.25)
    assert model.omega_a_rad_s == pytest.approx(math.sqrt(0.981))
    assert model.omega_b_rad_s == pytest.approx(math.sqrt(1962 / 6906.25))
    assert model.omega_r_rad_s == pytest.approx(math.sqrt(0.981 + 1962 / 6906.25))
    assert model.period_r_s == pytest.approx(2 * math.pi / math.sqrt(0.981 + 1962 / 6906.25))
    assert model.load_vector()[1] == pytest.approx((2000 + 6906.25) * 40)


def test_modes_are_rigid_body_and_swing_at_omega_r():
    model = model_with(2000.0, 7000.0, 10.0)
    eig = np.sort(np.linalg.eigvals(np.linalg.solve(model.mass_matrix(),
                                                    model.stiffness_matrix())).real)
    assert eig[0] == pytest.approx(0.0, abs=1e-12)
    assert eig[1] == pytest.approx(model.omega_r_rad_s**2, rel=1e-12)


def test_free_pendulum_oscillates_at_omega_r():
    """Released from a swing z0 at rest, z(t) = z0·cos(ω_r·t) with the corrected sign."""
    model = model_with(3000.0, 5000.0, 8.0)
    m, k = model.mass_matrix(), model.stiffness_matrix()

    def rhs(t, y):
        return [*y[2:], *np.linalg.solve(m, -k @ y[:2])]

    t = np.linspace(0, 3 * model.period_r_s, 301)
    sol = solve_ivp(rhs, (0, t[-1]), [0.1, 0.0, 0.0, 0.0], t_eval=t, method="DOP853",
                    rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(sol.y[0], 0.1 * np.cos(model.omega_r_rad_s * t), atol=1e-9)


def test_printed_sign_of_eq_2_would_make_the_pendulum_unstable():
    """m1·(ẍ + z̈) = +k1·z as printed: M⁻¹K gets a negative eigenvalue when m1 < m2."""
    model = model_with(2000.0, 7000.0, 10.0)
    k1 = model.rope_stiffness_n_m
    printed = np.array([[-k1, 0.0], [-k1, 0.0]])  # both lines as printed, F moved right
    eig = np.linalg.eigvals(np.linalg.solve(model.mass_matrix(), printed)).real
    assert eig.min() < 0


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("mu", [0.05, 0.4, 1.0, 3.0])
def test_step_force_rope_force_ratio_is_one_minus_cos(mu):
    model = model_with(2000.0, 2000.0 / mu, 6.0, radius_m=40.0)
    d = drive(speed=0.2, accel=0.002)  # t_a = 100 s: one long step
    t = np.linspace(0, 8 * model.period_r_s, 500)
    z, _ = swing_history(model, d, 0.0, t)
    ratio = -model.rope_stiffness_n_m * z / (model.load_mass_kg * 40.0 * 0.002)
    np.testing.assert_allclose(ratio, 1 - np.cos(model.omega_r_rad_s * t), atol=1e-9)
    assert ratio.max() == pytest.approx(2.0, abs=1e-3)


@pytest.mark.parametrize("theta", [0.3, 1.0, 2.0, math.pi, 4.0, 5.5, 2 * math.pi])
def test_rope_force_oscillates_with_two_sin_half_theta_after_the_force_stops(theta):
    model = model_with(2500.0, 9000.0, 5.0, radius_m=75.0)
    accel = 0.003
    d = drive(speed=accel * theta / model.omega_r_rad_s, accel=accel)
    t_a = d.acceleration_time_s
    t = np.linspace(t_a, t_a + 3 * model.period_r_s, 400)  # coasting
    z, z_dot = swing_history(model, d, 10 * model.period_r_s, t)
    amplitude = np.hypot(z, z_dot / model.omega_r_rad_s)
    scale = model.load_mass_kg * 75.0 * accel / model.rope_stiffness_n_m
    np.testing.assert_allclose(amplitude / scale, 2 * abs(math.sin(theta / 2)), atol=1e-9)
    psi, _ = psi_load_sweep(model, d, [10 * model.period_r_s], duration_s=JUST_THE_CYCLE_S)
    # the cycle's maximum is at least the larger of the two single-step maxima
    assert psi[0] >= max(1 - math.cos(min(theta, math.pi)), 2 * abs(math.sin(theta / 2))) - 1e-9


# --------------------------------------------------------------------------- vs integration


@pytest.mark.parametrize(("config", "drive_index", "coast_s"), [
    (0, 0, 0.0), (1, 2, 4.0), (2, 4, 10.0), (4, 1, 2.0), (5, 6, 18.0), (7, 3, 12.0),
    (7, 5, 20.0),
])
def test_psi_load_agrees_with_numerical_integration(example_crane, config, drive_index,
                                                    coast_s):
    configuration = configurations_of(example_crane)[config]
    d = example_crane.drives[drive_index]
    model = fem.TwoMassModel.of(example_crane, configuration)
    psi, t_max = psi_load_sweep(model, d, [coast_s])
    assert psi[0] == pytest.approx(reference_psi_load(model, d, coast_s), rel=RTOL)
    # and the whole swing history, not only its peak
    f = (model.load_mass_kg + model.reduced_mass_kg) * model.radius_m
    pieces = [(s, e, f * v, f * k) for s, e, v, k in rectangular_phi_ddot(d, coast_s)]
    segments = integrate_two_mass(model.load_mass_kg, model.reduced_mass_kg,
                                  model.rope_stiffness_n_m, pieces, 60.0)
    t = np.linspace(0, 60.0, 997)
    z_ref = np.concatenate([sol(t[(t >= a) & ((t < b) | (b == 60.0))])[0]
                            for a, b, sol in segments])
    z, _ = swing_history(model, d, coast_s, t)
    scale = model.load_mass_kg * model.radius_m * d.acceleration_rad_s2 / model.rope_stiffness_n_m
    np.testing.assert_allclose(z / scale, z_ref / scale, atol=RTOL)
    assert 0 <= t_max[0] <= max(60.0, 2 * d.acceleration_time_s + coast_s + 2 * model.period_r_s)


def guideline_reference(model: fem.TwoMassModel, d: Drive) -> tuple[float, float]:
    """(psi_load, its time) of the guideline's case by integration: F = (m1 + m2)·r·φ̈
    over the acceleration phase, then ẍ = 0 (m2 at constant speed), relative to r·a_max."""
    m1, m2, k1, r = (model.load_mass_kg, model.reduced_mass_kg, model.rope_stiffness_n_m,
                     model.radius_m)
    f = (m1 + m2) * r
    t_a = d.acceleration_time_s
    pieces = [(s, e, f * v, f * k) for s, e, v, k in rectangular_phi_ddot(d, 0.0)
              if e <= t_a * (1 + 1e-12)]
    omega_a = math.sqrt(k1 / m1)
    t_end = t_a + 2 * 2 * math.pi / omega_a
    segments = integrate_two_mass(m1, m2, k1, pieces, t_end, speed_held_after_s=t_a)
    z_max, t_z = max_abs_swing(segments, model.omega_r_rad_s)
    a_max = (d.acceleration_rad_s2 if d.profile == "rectangular"
             else d.speed_rad_s / (t_a - d.jerk_time_s))
    return z_max * k1 / (m1 * r * a_max), t_z


@pytest.mark.parametrize(("config", "drive_kwargs"), [
    (0, {"speed": 0.021, "accel": 0.003}),
    (5, {"speed": 0.021, "accel": 0.003, "profile": "jerk_limited", "jerk_time_s": 1.5}),
    (7, {"speed": 0.0105, "accel": 0.0015, "profile": "jerk_limited", "jerk_time_s": 3.0}),
])
def test_guideline_case_agrees_with_integration(edition, example_crane, config,
                                                drive_kwargs):
    """psi_load is the guideline's own case: one acceleration then constant speed."""
    configuration = configurations_of(example_crane)[config]
    d = drive(drive_kwargs.pop("speed"), drive_kwargs.pop("accel"), **drive_kwargs)
    model = fem.TwoMassModel.of(example_crane, configuration)
    (result,) = fem_results(edition, [Case(example_crane, configuration, d)])
    psi, t_psi = guideline_reference(model, d)
    assert result.factors["psi_load"] == pytest.approx(psi, rel=RTOL)
    # after t_a every crest of the free swing is as high: the earliest is reported
    t_found, half = result.quantities["t_load_peak_s"], math.pi / model.omega_a_rad_s
    if t_psi > d.acceleration_time_s:
        assert d.acceleration_time_s <= t_found < d.acceleration_time_s + half
        assert (t_psi - t_found) / half == pytest.approx(round((t_psi - t_found) / half),
                                                         abs=1e-4)
    else:  # during a constant force the crests 1 − cos(ω_r·t) = 2 recur every period
        period = model.period_r_s
        assert t_found <= t_psi + 1e-4
        assert (t_psi - t_found) / period == pytest.approx(round((t_psi - t_found) / period),
                                                           abs=1e-4)
    if d.profile == "rectangular":
        assert psi == pytest.approx(fem.psi_load_speed_held(
            model.mass_ratio, model.omega_r_rad_s * d.acceleration_time_s), rel=RTOL)
    assert result.factors["psi_load"] <= fem.psi_load_envelope(model.mass_ratio) * (1 + 1e-9)


def test_jerk_limited_and_damped_cycles_agree_with_numerical_integration(example_crane):
    configuration = configurations_of(example_crane)[5]
    model = fem.TwoMassModel.of(example_crane, configuration)
    jerky = drive(0.021, 0.003, profile="jerk_limited", jerk_time_s=1.5)
    psi, _ = psi_load_sweep(model, jerky, [6.0])
    assert psi[0] == pytest.approx(reference_psi_load(model, jerky, 6.0), rel=RTOL)
    rect = example_crane.drives[4]
    psi, _ = psi_load_sweep(model, rect, [6.0], damping_ratio=0.05)
    assert psi[0] == pytest.approx(reference_psi_load(model, rect, 6.0, 0.05), rel=RTOL)


# --------------------------------------------------------------------------- the envelope


@pytest.mark.parametrize("mu", [0.02, 0.3, 1.0, 1.7, 4.0, 25.0])
def test_speed_held_closed_form_and_envelope_against_integration(mu):
    m1, rope_length = 2500.0, 5.0
    m2 = m1 / mu
    k1 = m1 * GRAVITY_M_S2 / rope_length
    omega_r = math.sqrt(k1 / m1 + k1 / m2)
    grid = np.linspace(0.05, 2 * math.pi, 41)
    numeric = [reference_speed_held(m1, m2, k1, th / omega_r) for th in grid]
    closed = [fem.psi_load_speed_held(mu, th) for th in grid]
    np.testing.assert_allclose(numeric, closed, rtol=RTOL)
    envelope = fem.psi_load_envelope(mu)
    assert max(numeric) <= envelope * (1 + RTOL)
    theta_star = math.pi if mu <= 1 else math.acos(-1 / mu)  # where the envelope is reached
    assert reference_speed_held(m1, m2, k1, theta_star / omega_r) == pytest.approx(
        envelope, rel=RTOL)


def test_envelope_formula_and_limits():
    assert fem.psi_load_envelope(1e-9) == 2.0
    assert fem.psi_load_envelope(1.0) == 2.0
    assert fem.psi_load_envelope(4.0) == pytest.approx(5 / 2)
    # continuous at μ = 1 and growing like √μ
    assert fem.psi_load_envelope(1 + 1e-9) == pytest.approx(2.0, abs=1e-12)
    assert fem.psi_load_envelope(1e8) / math.sqrt(1e8) == pytest.approx(1.0, rel=1e-7)
    # μ → 0: the speed-held swing is the pendulum's 2·|sin(θ/2)|
    for theta in (0.5, 2.0, 3.0):
        assert fem.psi_load_speed_held(1e-12, theta) == pytest.approx(
            max(1 - math.cos(theta), 2 * abs(math.sin(theta / 2))), rel=1e-9)


def test_small_mass_ratio_reduces_to_the_pendulum_under_imposed_acceleration():
    """μ → 0 (stiff drive): m2 moves as the drive commands; z̈ + ω_a²·z = −r·φ̈."""
    model = model_with(2500.0, 2500.0 / 1e-9, 5.0, radius_m=75.0)
    d = drive(0.021, 0.003)
    coast = 4.0
    psi, _ = psi_load_sweep(model, d, [coast])
    omega_a = model.omega_a_rad_s

    def rhs(t, y):
        phi_ddot = sum(v for s, e, v, _ in rectangular_phi_ddot(d, coast) if s <= t < e)
        return [y[1], -omega_a**2 * y[0] - 75.0 * phi_ddot]

    knots = [0, 7, 11, 18, 60]
    state, segments = [0.0, 0.0], []
    for a, b in itertools.pairwise(knots):
        sol = solve_ivp(rhs, (a, b), state, method="DOP853", rtol=1e-12, atol=1e-15,
                        dense_output=True)
        segments.append((a, b, sol.sol))
        state = sol.y[:, -1]
    z_max, _ = max_abs_swing(segments, omega_a)
    assert psi[0] == pytest.approx(z_max * omega_a**2 / (75.0 * 0.003), rel=RTOL)


def test_force_excited_factor_depends_on_mass_ratio_only_through_omega_r():
    """Same ω_r, different μ: the same psi_load; and it stays ≤ 4 where the envelope grows."""
    omega_r = 1.3
    d = drive(0.021, 0.003)
    models = [model_with(2500.0, 2500.0 / mu, GRAVITY_M_S2 * (1 + mu) / omega_r**2)
              for mu in (0.01, 1.0, 100.0)]
    psi = np.concatenate([psi_load_sweep(m, d, [6.0])[0] for m in models])
    np.testing.assert_allclose(psi, psi[0], rtol=1e-9)
    assert psi.max() <= 4.0
    assert fem.psi_load_envelope(100.0) == pytest.approx(10.1)


# --------------------------------------------------------------------------- the plugin


@pytest.fixture(scope="module")
def example_summary():
    """The whole example (its working range too) at its 11 listed t_B."""
    return run(example_input(coast_time_search="discrete"), load_plugins(),
               [METHOD, "stoelzner2020"])


def test_registered_with_its_data():
    registry = load_plugins()
    method = registry.methods[METHOD]
    assert method.origin.name == "fem1001_1998"
    assert method.descriptor.standard == "FEM 1.001" and method.descriptor.edition == "1998"
    assert method.descriptor.roles == {"structure_inertia": "psi_structure",
                                       "load_inertia": "psi_load",
                                       "centrifugal": "phi5_centrifugal"}
    assert method.descriptor.checked == ("psi_structure", "psi_load")
    assert method.descriptor.options == {}  # takes no method options
    assert method.descriptor.data_file.endswith("fem1001_1998.toml")
    assert len(method.descriptor.data_sha256) == 64
    assert not [e for e in registry.errors if "fem1001" in e]


def test_example_run_gives_every_factor_and_quantity(example_summary, example_crane):
    records = case_records(example_summary, METHOD)
    assert [(r.configuration, r.drive) for r in records] == [
        (c.name, d.name) for c in configurations_of(example_crane) for d in example_crane.drives]
    expected = {"reduced_mass_kg", "rope_stiffness_n_per_m", "mass_ratio", "omega_a_rad_s",
                "omega_b_rad_s", "omega_r_rad_s", "period_r_s", "beta", "coast_time_full_cycle_s",
                "t_max_full_cycle_s", "psi_load_speed_held"}
    results = example_summary.method_results(METHOD)
    tables = {t.case: t.tables for t in results.tables}
    assert tables and results.governing_case in tables
    for i, record in enumerate(records):
        assert record.status == "ok", record.error
        assert record.factors["psi_structure"].value == 2.0
        assert record.factors["psi_structure"].checked_against_licensed_text is False
        assert record.factors["psi_load"].checked_against_licensed_text is None
        assert 0 < record.factors["psi_load"].value <= 4.0
        assert expected <= set(record.quantities)
        q = record.quantities
        assert q["omega_r_rad_s"].value == pytest.approx(
            math.hypot(q["omega_a_rad_s"].value, q["omega_b_rad_s"].value))
        assert q["beta"].value == pytest.approx(
            q["acceleration_time_s"].value / q["period_r_s"].value)
        assert all(x.source_document and x.clause for x in [*q.values(),
                                                           *record.factors.values()])
        assert record.warnings == [fem.CRITICISM]  # and the comparison is there
        assert "prescribed by the guideline" in record.factors["psi_structure"].description
        assert "not checked against the licensed text" in (
            record.factors["psi_structure"].description)
        assert "loadcheck's reading" in record.factors["psi_load"].description
        # the guideline's case: at most 2 for μ ≤ 1, its closed form for a rectangular drive
        mu, theta = q["mass_ratio"].value, q["omega_r_rad_s"].value * q[
            "acceleration_time_s"].value
        assert record.factors["psi_load"].value == pytest.approx(
            fem.psi_load_speed_held(mu, theta), rel=1e-9)
        assert record.factors["psi_load"].value <= fem.psi_load_envelope(mu) * (1 + 1e-9)
        assert q["psi_load_full_cycle"].source_document == "loadcheck"
        assert record.tables == tables.get(i, [])  # the sweep kept for governing cases
        for table in record.tables[:1]:
            assert [row[0] for row in table.rows] == example_crane.analysis.coast_times_s
            assert max(row[1] for row in table.rows) == q["psi_load_full_cycle"].value
        assert record.governing_factors == ["psi_structure", "psi_load"]
        # Φ5 = 1.5 assumed never covers the guideline's 2 on the structure
        verdict = [v for v in record.verdicts
                   if v.check == "phi5_assumed ≥ psi_structure_checked"]
        assert verdict and verdict[0].status == "fail"


def test_forces_and_torque_use_psi_structure_and_psi_load(example_summary, example_crane):
    record = case_records(example_summary, METHOD)[0]
    psi = max(record.factors["psi_load"].value, 1.0)  # never below the rigid-body force
    for force in record.forces:
        if force.kind == "centrifugal":
            assert force.factor == 1.0
        elif force.item == "hoist load":
            assert (force.factor_name, force.factor) == ("psi_load", psi)
        else:
            assert (force.factor_name, force.factor) == ("psi_structure", 2.0)
        assert force.design_n == pytest.approx(force.factor * force.rigid_body_n)
    configuration = configurations_of(example_crane)[0]
    d = example_crane.drives[0]
    j_load = configuration.load_kg * configuration.radius_m**2
    assert record.slewing_torque_design_nm.value == pytest.approx(
        d.acceleration_rad_s2 * (2 * example_crane.structure_inertia_at(configuration.radius_m)
                                 + psi * j_load))


def test_batch_and_single_evaluation_agree(edition, example_crane):
    cases = [Case(example_crane, c, d) for c in configurations_of(example_crane)[:3]
             for d in example_crane.drives[:3]]
    batch = fem_results(edition, cases)
    for case, result in zip(cases, batch, strict=True):
        (single,) = fem_results(edition, [case])
        assert result.case is case and single.case is case
        assert single.factors["psi_load"] == pytest.approx(result.factors["psi_load"],
                                                           rel=1e-12)
        assert single.tables == result.tables


def test_sweep_picks_the_worst_coast_time(edition, example_crane):
    case = Case(example_crane, configurations_of(example_crane)[6], example_crane.drives[4])
    model = fem.TwoMassModel.of(example_crane, case.configuration)
    coast = np.array(example_crane.analysis.coast_times_s)
    psi, _ = psi_load_sweep(model, case.drive, coast)
    (result,) = fem_results(edition, [case])
    assert result.quantities["psi_load_full_cycle"] == pytest.approx(psi.max(), rel=1e-12)
    assert result.quantities["coast_time_full_cycle_s"] == coast[int(np.argmax(psi))]
    assert psi.max() > psi.min() * (1 + 1e-3)  # the sweep has a worst t_B to pick


def test_continuous_coast_time_search_finds_the_maximum_between_grid_points(
        edition, example_data):
    example_data["analysis"]["coast_time_search"] = "continuous"
    example_data["analysis"]["coast_times_s"] = [0.0, 5.0]
    crane = CraneDefinition.model_validate(example_data)
    case = Case(crane, configurations_of(crane)[6], crane.drives[4])
    (result,) = fem_results(edition, [case])
    model = fem.TwoMassModel.of(crane, case.configuration)
    fine = np.linspace(0.0, 5.0, 5001)
    psi, _ = psi_load_sweep(model, case.drive, fine)
    found = result.quantities["psi_load_full_cycle"]
    assert found >= psi.max() - 1e-9
    assert found == pytest.approx(psi.max(), rel=1e-6)
    t_b = result.quantities["coast_time_full_cycle_s"]
    assert found == pytest.approx(reference_psi_load(model, case.drive, t_b), rel=RTOL)
    # the worst t_B joins the listed ones in the table (a finding, not a warning: the
    # factor already is the worst)
    rows = result.tables[0].rows
    assert [row[0] for row in rows] == sorted([0.0, 5.0, t_b])
    assert max(row[1] for row in rows) == found
    assert max(row[1] for row in rows if row[0] != t_b) < found
    assert not any("miss the worst" in w for w in result.warnings)


def test_crane_without_inertia_is_an_error_of_the_case(two_mass_data):
    for item in two_mass_data["masses"]["items"]:
        item["radius_m"] = 0.0
    two_mass_data["masses"]["drive_inertia_kg_m2"] = 0.0
    summary = run(parse_json(json.dumps(two_mass_data).encode(), "crane.json"),
                  load_plugins(), [METHOD])
    (record,) = case_records(summary, METHOD)
    assert record.status == "error"
    assert "reduced mass m2" in record.error


def test_standards_file_marks_what_is_prescribed(edition):
    data = edition.data
    assert data.kind == fem.KIND
    assert data.factors["psi_structure"].value == 2.0
    assert all(f.checked_against_licensed_text is False for f in data.factors.values())
    assert "psi_load" not in data.factors  # computed, not prescribed


def test_report_figure_shows_the_worst_case(example_summary):
    (figure,) = fem.loadcheck_report_figures(METHOD, example_summary)
    worst = max(r.quantities["psi_load_full_cycle"].value
                for r in case_records(example_summary, METHOD))
    (series,) = figure.series
    assert max(series.y) <= worst * (1 + 1e-9)
    assert max(series.y) >= 0.99 * worst  # sampled at 1200 points
    assert [s.label for s in figure.spans] == ["acceleration", "deceleration"]
    assert fem.loadcheck_report_figures("iso8686-3:2018", example_summary) is None


def test_the_comparison_with_the_vibration_model_is_left_to_the_report(example_summary):
    """FEM 1.001 does not recompute the vibration model (the report compares the methods
    case by case): its records carry no vibration-model values, and both methods have a
    record of every case, so the report can pair them."""
    fem_records = case_records(example_summary, METHOD)
    vibration = case_records(example_summary, "stoelzner2020")
    assert [(r.configuration, r.drive) for r in fem_records] == [
        (r.configuration, r.drive) for r in vibration]
    for record in fem_records:
        assert not [name for name in record.quantities if "vibration_model" in name]
        assert len(record.tables) <= 1  # its own coast-time sweep, nothing compared
    assert all(r.status == "ok" for r in vibration)


def test_result_stands_without_the_vibration_model(example_summary):
    """FEM 1.001 alone, with no vibration model registered, gives the same factors."""
    loaded = example_input(working_range=False, coast_time_search="discrete")
    # the example's binding method is the vibration model, which is not registered here
    crane = loaded.crane.model_copy(update={"design": loaded.crane.design.model_copy(
        update={"proof_method": None})})
    alone = run(replace(loaded, crane=crane), load_registry(fem, installed=False), [METHOD])
    assert "stoelzner2020" not in {m.id for m in alone.methods}
    together = {(r.configuration, r.drive): r for r in case_records(example_summary, METHOD)}
    records = case_records(alone, METHOD)
    assert records
    for record in records:
        assert record.status == "ok", record.error
        other = together[(record.configuration, record.drive)]
        assert record.factors == other.factors
        assert record.quantities == other.quantities


def test_edition_file_lacking_a_factor_is_refused_when_the_plugins_load(tmp_path):
    source = Path(__file__).resolve().parents[2] / "standards" / "fem1001_1998.toml"
    text = source.read_text(encoding="utf-8").replace('method_id = "fem1001:1998"',
                                                      'method_id = "fem1001:1998-test"')
    text = text.replace('edition = "1998"', 'edition = "1998-test"')
    start = text.index("[factors.psi_structure]")
    end = text.index("[factors.phi5_centrifugal]")
    (tmp_path / "broken.toml").write_text(text[:start] + text[end:], encoding="utf-8")
    registry = load_plugins(standards_dirs=[tmp_path])
    assert "fem1001:1998-test" not in registry.methods
    assert "fem1001:1998" in registry.methods
    assert any("broken.toml: key 'factors.psi_structure': required" in e
               for e in registry.errors)


def test_fem_does_not_import_another_plugin():
    """The comparison with the vibration model goes through the shared dynamics, not
    through the stoelzner2020 plugin module."""
    tree = ast.parse(inspect.getsource(fem))
    imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    imported |= {a.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                 for a in node.names}
    assert not [m for m in imported if m and ("plugins" in m or "stoelzner" in m)], imported


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_search_window_is_the_duration_or_the_cycle_and_two_damped_periods(
        edition, two_mass_data, zeta):
    """A fixed window per case: analysis.duration_s, or, when that is shorter, the longest
    cycle (2·t_a + largest t_B) and two damped periods 2π/(ω_r·√(1 − ζ²)) after it."""
    two_mass_data["analysis"] = {"duration_s": 5.0, "coast_times_s": [0.0, 4.0],
                                 "damping_ratio": zeta}
    crane = CraneDefinition.model_validate(two_mass_data)
    model = fem.TwoMassModel.of(crane, configurations_of(crane)[0])
    t_a = crane.drives[0].acceleration_time_s
    needed = 2 * t_a + 4.0 + 2 * 2 * math.pi / (model.omega_r_rad_s * math.sqrt(1 - zeta**2))
    (short,) = fem_results(edition, [Case(crane, configurations_of(crane)[0],
                                                 crane.drives[0])])
    assert short.quantities["simulated_duration_s"] == pytest.approx(needed, rel=1e-12)
    two_mass_data["analysis"]["duration_s"] = 2 * needed
    crane = CraneDefinition.model_validate(two_mass_data)
    (long,) = fem_results(edition, [Case(crane, configurations_of(crane)[0],
                                                crane.drives[0])])
    assert long.quantities["simulated_duration_s"] == 2 * needed
    # nothing after the first swings past the motion exceeds them: the same peak
    assert long.quantities["psi_load_full_cycle"] == pytest.approx(
        short.quantities["psi_load_full_cycle"], rel=1e-12)
