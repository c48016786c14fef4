"""Exact time histories: closed-form special cases and an independent integration."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import (
    acceleration_phase,
    modal_system,
    peak_abs,
    response,
    slewing_acceleration,
)
from loadcheck.dynamics.vibration_model import STRUCTURE, identify


def _single_mass(omega: float, zeta: float = 0.0):
    """m·q̈ + c·q̇ + k·q = m·s(t) with m = 1: q_static = s/ω²."""
    return modal_system([[1.0]], [[omega**2]], zeta)


@pytest.mark.parametrize("t_a_over_period", [0.1, 0.25, 0.4, 0.5, 0.75, 1.0, 1.3, 3.2])
def test_rectangular_pulse_peak_factor_of_one_mass(t_a_over_period):
    """Peak factor 2 when t_a ≥ T/2, else 2·sin(π·t_a/T) (the free vibration after)."""
    omega = 2.0
    period = 2 * np.pi / omega
    t_a = t_a_over_period * period
    acceleration = 0.003
    pulse = acceleration_phase("rectangular", acceleration * t_a, acceleration)
    peak = peak_abs(_single_mass(omega), [1.0], pulse, 0, t_a + 5 * period)
    static = acceleration / omega**2
    expected = 2.0 if t_a >= period / 2 else 2 * np.sin(np.pi * t_a / period)
    assert abs(peak.value[0]) / static == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(("t_a", "t_b"), [(7.0, 0.0), (5.0, 2.0), (4.0, 18.0), (12.0, 12.0)])
def test_residual_amplitude_after_a_trapezoidal_motion(t_a, t_b):
    """After accelerating, coasting and braking: amplitude q_s·4·|sin(ωt_a/2)·sin(ω(t_a+t_B)/2)|."""
    omega, acceleration = 1.3, 0.002
    cycle = slewing_acceleration("rectangular", acceleration * t_a, acceleration, t_b)
    end = float(cycle.end_time_s[0])
    times = end + np.linspace(0.0, 30.0, 7)
    q, q_dot = response(_single_mass(omega), [1.0], cycle, times)
    amplitude = np.hypot(q[0, 0], q_dot[0, 0] / omega)
    static = acceleration / omega**2
    expected = 4 * abs(np.sin(omega * t_a / 2) * np.sin(omega * (t_a + t_b) / 2)) * static
    np.testing.assert_allclose(amplitude, expected, rtol=1e-10, atol=1e-14 * static)


@pytest.mark.parametrize("zeta", [0.02, 0.3, 0.9])
def test_damped_step_response_of_one_mass(zeta):
    omega = 1.7
    omega_d = omega * np.sqrt(1 - zeta**2)
    step = acceleration_phase("rectangular", 1.0e6, 1.0)  # s = 1 for 10⁶ s
    t = np.linspace(0.0, 20.0, 41)
    q, q_dot = response(_single_mass(omega, zeta), [1.0], step, t)
    decay = np.exp(-zeta * omega * t)
    expected = (1 - decay * (np.cos(omega_d * t) + zeta * omega / omega_d * np.sin(omega_d * t)))
    np.testing.assert_allclose(q[0, 0] * omega**2, expected, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(q_dot[0, 0], decay * np.sin(omega_d * t) / omega_d, atol=1e-13)


@pytest.mark.parametrize(
    ("profile", "zeta"),
    [("rectangular", 0.0), ("rectangular", 0.05), ("jerk_limited", 0.0), ("jerk_limited", 0.04)],
)
def test_time_history_agrees_with_integration(profile, zeta, random_model, reference_peak):
    rng = np.random.default_rng(11 + int(zeta * 100) + len(profile))
    for _ in range(3):
        c = random_model(rng)
        p = identify(c["load_kg"], c["rope_length_m"], c["omega1_rad_s"], c["omega2_rad_s"])
        system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
        load = p.load_vector(c["radius_m"])
        jerk = c["jerk_time_s"] if profile == "jerk_limited" else None
        s = slewing_acceleration(profile, c["speed_rad_s"], c["acceleration_rad_s2"],
                                 c["coast_time_s"], jerk)
        times = np.linspace(0.0, 60.0, 241)
        q, _ = response(system, load, s, times)
        _, reference = reference_peak(p.mass_matrix()[0], p.stiffness_matrix()[0], zeta, load[0],
                                      s.t_knots[0], s.values[0], s.slopes[0], STRUCTURE, 60.0,
                                      times)
        scale = np.abs(reference).max()
        assert np.abs(q[0] - reference).max() < 1e-8 * scale


def test_rigid_body_mode_response_is_the_polynomial():
    """FEM 1.001 model: the drive's displacement x(t) grows as the slewing angle does."""
    m1, m2, radius = 2500.0, 30000.0, 40.0
    k1 = m1 * 9.81 / 10.0
    system = modal_system([[m1, m1], [0.0, m2]], [[k1, 0.0], [-k1, 0.0]])
    load = [0.0, (m1 + m2) * radius]
    s = slewing_acceleration("rectangular", 0.02, 0.004, 3.0)
    t = np.linspace(0.0, 40.0, 81)
    q, _q_dot = response(system, load, s, t)
    # the centre of mass of load and drive moves with the slewing angle: (m1·y + m2·x)/(m1+m2)
    y = q[0, 0] + q[0, 1]
    centre = (m1 * y + m2 * q[0, 1]) / (m1 + m2)
    angle = np.where(t < 5, 0.002 * t**2, np.where(t < 8, 0.05 + 0.02 * (t - 5), 0.0))
    braking = (t >= 8) & (t < 13)
    angle[braking] = 0.11 + 0.02 * (t[braking] - 8) - 0.002 * (t[braking] - 8) ** 2
    angle[t >= 13] = 0.16
    np.testing.assert_allclose(centre, radius * angle, rtol=1e-9, atol=1e-9)
