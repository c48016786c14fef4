"""Drives that brake at another rate than they accelerate (`drives[].deceleration_rad_s2`).

By hand on the two-mass crane of tests/conftest.py (ω = 0.02 rad/s, ω̇ = 0.004 rad/s²,
J_s + J_drive = 11.05e6 kg·m², m1·r² = 3.2e6 kg·m²): the cycle's knots and values, a_max
of the rigid-body loads, FEM 1.001's guideline case on the acceleration alone; and the
vibration model against an independent integration of eq. 3 (scipy solve_ivp) over an
asymmetric cycle, with the continuous coast-time search against a dense t_B grid.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loadcheck import engine
from loadcheck.constants import GRAVITY_M_S2
from loadcheck.crane import Drive
from loadcheck.dynamics.profiles import largest_acceleration, slewing_acceleration
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.json_reader import parse_json

J_STRUCTURE = 10000 * 30**2 + 20000 * 10**2 + 50000.0
J_LOAD = 2000 * 40**2


def _run(data: dict, methods: list[str]):
    return engine.run(parse_json(json.dumps(data).encode(), "x.json"), load_plugins(), methods)


def test_the_cycle_brakes_at_the_deceleration_by_hand():
    """ω̇ = 0.004 (t_a = 5 s), t_B = 3 s, deceleration 0.01 (t_d = 2 s): +0.004 on [0, 5),
    0 on [5, 8), −0.01 on [8, 10), then rest; the speed returns to zero."""
    e = slewing_acceleration("rectangular", 0.02, 0.004, 3.0, deceleration_rad_s2=0.01)
    np.testing.assert_allclose(e.t_knots[0], [0.0, 5.0, 8.0, 10.0], rtol=1e-15)
    np.testing.assert_allclose(e.values[0], [0.004, 0.0, -0.01, 0.0], rtol=1e-15)
    speed = np.sum(e.values[0, :-1] * np.diff(e.t_knots[0]))
    assert speed == pytest.approx(0.0, abs=1e-17)
    # jerk-limited: the braking plateau ω/(t_d − t_j) = 0.02/(2 − 0.5)
    j = slewing_acceleration("jerk_limited", 0.02, 0.004, 3.0, 0.5, deceleration_rad_s2=0.01)
    assert np.min(j.values[0]) == pytest.approx(-0.02 / 1.5, rel=1e-14)
    assert np.max(j.values[0]) == pytest.approx(0.02 / 4.5, rel=1e-14)
    assert j.t_knots[0, -1] == pytest.approx(10.0, rel=1e-15)
    # absent: the paper's symmetric cycle, bit for bit
    same = slewing_acceleration("rectangular", 0.02, 0.004, 3.0, deceleration_rad_s2=0.004)
    plain = slewing_acceleration("rectangular", 0.02, 0.004, 3.0)
    assert np.array_equal(same.t_knots, plain.t_knots)
    assert np.array_equal(same.values, plain.values)


@pytest.mark.parametrize(("profile", "jerk", "deceleration", "a_max"), [
    ("rectangular", None, None, 0.004),
    ("rectangular", None, 0.01, 0.01),
    ("rectangular", None, 0.002, 0.004),  # braking gentler: the acceleration governs
    ("jerk_limited", 0.5, 0.01, 0.02 / 1.5),
    ("jerk_limited", 2.0, 0.002, 0.02 / (10.0 - 2.0)),  # 0.0025 braking vs 0.02/3 accel
])
def test_a_max_is_the_larger_of_both_phases(profile, jerk, deceleration, a_max):
    d = Drive(name="d", speed_rad_s=0.02, acceleration_rad_s2=0.004, profile=profile,
              jerk_time_s=jerk, deceleration_rad_s2=deceleration)
    expected = max(a_max, (0.02 / (5.0 - jerk)) if jerk else 0.004)
    assert d.largest_acceleration_rad_s2 == pytest.approx(expected, rel=1e-14)
    assert d.largest_acceleration_rad_s2 == pytest.approx(float(largest_acceleration(
        profile, 0.02, 0.004, jerk, deceleration)[0]), rel=1e-15)
    assert d.braking_rad_s2 == (deceleration or 0.004)


def test_a_jerk_ramp_must_fit_in_braking_too():
    with pytest.raises(ValueError, match="braking time t_d"):
        Drive(name="d", speed_rad_s=0.02, acceleration_rad_s2=0.004, profile="jerk_limited",
              jerk_time_s=1.5, deceleration_rad_s2=0.01)  # t_d = 2 s < 2·1.5 s
    with pytest.raises(ValueError, match="rad/s²"):
        Drive(name="d", speed_rad_s=0.02, acceleration_rad_s2=0.004,
              deceleration_rad_s2=5.0)  # °/s² typed as rad/s²


def test_rigid_body_loads_use_the_larger_phase_by_hand(two_mass_data):
    """Braking at 0.01 rad/s²: T_rig = 0.01·(11.05e6 + 3.2e6) = 142.5 kN·m (ISO 8686-3's
    Φ5 = 1.5 then gives 213.75 kN·m), the jib's inertia force 10 t·30 m·0.01 = 3 kN; the
    static basis 'stated_mean' stays ω̇ = 0.004."""
    two_mass_data["drives"][0]["deceleration_rad_s2"] = 0.01
    summary = _run(two_mass_data, ["iso8686-3:2018"])
    rigid = summary.rigid_body.quantities.values
    assert rigid["slewing_acceleration_max_rad_s2"][0] == pytest.approx(0.01, rel=1e-15)
    assert rigid["slewing_torque_rigid_nm"][0] == pytest.approx(0.01 * (J_STRUCTURE + J_LOAD),
                                                                rel=1e-12)
    assert summary.rigid_body.inertia_n[0][0] == pytest.approx(3000.0, rel=1e-12)
    design = summary.method_results("iso8686-3:2018").table.values["slewing_torque_design_nm"]
    assert design[0] == pytest.approx(1.5 * 0.01 * (J_STRUCTURE + J_LOAD), rel=1e-12)
    assert rigid["slewing_acceleration_basis_rad_s2"][0] == pytest.approx(0.004, rel=1e-15)


def test_fem_guideline_case_uses_the_acceleration(two_mass_data):
    """FEM 1.001's own case is one acceleration then constant speed: its largest rope
    force does not change with the deceleration (its factor is relative to the larger
    a_max, so it drops by 0.004/0.01); the full cycle does change."""
    plain = _run(two_mass_data, ["fem1001:1998"]).method_results("fem1001:1998")
    two_mass_data["drives"][0]["deceleration_rad_s2"] = 0.01
    braking = _run(two_mass_data, ["fem1001:1998"]).method_results("fem1001:1998")
    force = "rope_force_max_n"
    assert braking.table.values[force][0] == pytest.approx(plain.table.values[force][0],
                                                           rel=1e-12)
    assert braking.table.values["psi_load"][0] == pytest.approx(
        plain.table.values["psi_load"][0] * 0.004 / 0.01, rel=1e-12)
    assert braking.table.values["psi_load_full_cycle"][0] != pytest.approx(
        plain.table.values["psi_load_full_cycle"][0] * 0.004 / 0.01, rel=1e-3)


def _integrated_peak(m1, k1, m2, k2, r, speed, accel, decel, coast, window):
    """max |x2| and max |x1| of eq. 3 over an asymmetric rectangular cycle, integrated
    piece by piece (events at ẋ2 = 0 and ẋ1 = 0)."""
    t_a, t_d = speed / accel, speed / decel
    pieces = [(0.0, t_a, accel), (t_a, t_a + coast, 0.0),
              (t_a + coast, t_a + coast + t_d, -decel), (t_a + coast + t_d, window, 0.0)]
    state = np.zeros(4)
    x1_best = x2_best = 0.0
    for start, stop, value in pieces:
        if stop <= start:
            continue

        def rhs(_t, y, value=value):
            x1, x2, v1, v2 = y
            a2 = (k1 * x1 - k2 * x2 - m2 * r * value) / m2
            a1 = (-k1 * x1 - m1 * r * value) / m1 - a2
            return [v1, v2, a1, a2]

        sol = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-11, atol=1e-15,
                        events=[lambda t, y: y[3], lambda t, y: y[2]])
        at_x2, at_x1 = (np.reshape(events, (-1, 4)) for events in sol.y_events)
        x2_best = max(x2_best, *np.abs(at_x2[:, 1]).tolist(), abs(sol.y[1, -1]))
        x1_best = max(x1_best, *np.abs(at_x1[:, 0]).tolist(), abs(sol.y[0, -1]))
        state = sol.y[:, -1]
    return x2_best, x1_best


def test_vibration_model_with_braking_against_integration(two_mass_data):
    """Braking at 0.01 rad/s² (t_d = 2 s against t_a = 5 s): Φ5,s and the hoist load's own
    peak of stoelzner2020 at the listed t_B against the integration of eq. 3, relative to
    the quasi-static response at a_max = 0.01."""
    two_mass_data["drives"][0]["deceleration_rad_s2"] = 0.01
    two_mass_data["analysis"] = {"coast_times_s": [0.0, 1.5, 3.0], "duration_s": 60.0,
                                 "coast_time_search": "discrete"}
    summary = _run(two_mass_data, ["stoelzner2020"])
    table = summary.method_results("stoelzner2020").table.values
    m1, r, length = 2000.0, 40.0, 10.0
    k1 = m1 * GRAVITY_M_S2 / length
    m2, k2 = (summary.configurations.values["structure_mass_kg"][0],
              summary.configurations.values["structure_stiffness_n_per_m"][0])
    window = table["simulated_duration_s"][0]
    peaks = [_integrated_peak(m1, k1, m2, k2, r, 0.02, 0.004, 0.01, t_b, window)
             for t_b in (0.0, 1.5, 3.0)]
    x2_m = (m1 + m2) * r * 0.01 / k2
    x1_m = m1 * r * 0.01 / k1
    assert table["phi5_structure"][0] == pytest.approx(max(p[0] for p in peaks) / x2_m,
                                                       rel=1e-7)
    assert table["phi5_load_peak"][0] == pytest.approx(max(p[1] for p in peaks) / x1_m,
                                                       rel=1e-7)


def test_continuous_coast_time_search_with_braking_against_a_dense_grid(two_mass_data):
    """The worst t_B of the continuous search for an asymmetric cycle (its slope uses the
    braking phase's response) is at least the best of a dense t_B grid."""
    from loadcheck.dynamics import modal_system, peak_abs
    from loadcheck.dynamics.vibration_model import STRUCTURE

    two_mass_data["drives"][0]["deceleration_rad_s2"] = 0.01
    two_mass_data["analysis"] = {"coast_times_s": [0.0, 6.0], "duration_s": 60.0,
                                 "coast_time_search": "continuous"}
    summary = _run(two_mass_data, ["stoelzner2020"])
    table = summary.method_results("stoelzner2020").table.values
    m2, k2 = (summary.configurations.values["structure_mass_kg"][0],
              summary.configurations.values["structure_stiffness_n_per_m"][0])
    m1, r = 2000.0, 40.0
    k1 = m1 * GRAVITY_M_S2 / 10.0
    mass = np.array([[[m1, m1], [0.0, m2]]])
    stiffness = np.array([[[k1, 0.0], [-k1, k2]]])
    coast = np.linspace(0.0, 6.0, 2401)
    system = modal_system(mass, stiffness, 0.0).take(np.zeros(coast.size, dtype=np.intp))
    load = np.repeat(-np.array([[m1, m2]]) * r, coast.size, axis=0)
    peak = peak_abs(system, load, slewing_acceleration("rectangular", 0.02, 0.004, coast,
                                                       deceleration_rad_s2=0.01),
                    STRUCTURE, table["simulated_duration_s"][0])
    best = float(np.max(np.abs(peak.value)))
    x2_m = (m1 + m2) * r * 0.01 / k2
    assert table["phi5_structure"][0] >= best / x2_m * (1 - 1e-9)
    assert table["phi5_structure"][0] == pytest.approx(best / x2_m, rel=1e-5)
    assert table["coast_time_s"][0] == pytest.approx(
        coast[int(np.argmax(np.abs(peak.value)))], abs=0.01)
