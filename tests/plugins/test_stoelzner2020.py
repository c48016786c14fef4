"""The vibration model of Stölzner et al. (2020): an independent integration, the plugin.

The reference integrates the paper's eq. 3 as printed (two scalar equations, base
acceleration ẍ_A = r·φ̈) with m2 and k2 from eqs. 5–6 written out here again, with
scipy's DOP853 restarted at every corner of φ̈, and finds t_max as the events ẋ2 = 0 on
the integrator's dense output. It uses neither the plugin nor the shared solver.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from loadcheck.plugins import stoelzner2020 as vm
from scipy.integrate import solve_ivp

from loadcheck import GRAVITY_M_S2
from loadcheck.configurations import configurations_of, resolve
from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.descriptors import Case, MethodResult
from loadcheck.records import case_records
from loadcheck.testing import (
    assert_report_ready,
    example_crane,
    example_input,
    method_descriptor,
    report_problems,
    results_by_case,
    run_summary,
)

RTOL = 1e-6
TABLE1_T_A = [7.0, 5.0, 4.0, 10.0, 7.0, 12.0, 15.0]  # t_a = ω/ω̇ of the paper's Table 1


def evaluate(case: Case) -> MethodResult:
    """The method's result for one case, evaluated on its own."""
    (result,) = evaluate_all([case])
    assert result.case is case
    return result


def evaluate_all(cases: list[Case]) -> list[MethodResult]:
    """The method's results for a batch of cases, one per case in their order."""
    return results_by_case(vm.evaluate_cases(cases), cases)


# ----------------------------------------------------------------- reference integration


def phi_ddot_pieces(drive: Drive, coast_s: float) -> list[tuple[float, float, float, float]]:
    """φ̈ as (start, end, value at start, slope): +ω̇ for t_a, 0 for t_B, −ω̇ for t_a."""
    t_a, a = drive.acceleration_time_s, drive.acceleration_rad_s2
    if drive.profile == "rectangular":
        return [(0.0, t_a, a, 0.0), (t_a, t_a + coast_s, 0.0, 0.0),
                (t_a + coast_s, 2 * t_a + coast_s, -a, 0.0)]
    t_j = drive.jerk_time_s
    plateau = drive.speed_rad_s / (t_a - t_j)
    pieces = []
    for start, sign in ((0.0, 1.0), (t_a + coast_s, -1.0)):
        pieces += [(start, start + t_j, 0.0, sign * plateau / t_j),
                   (start + t_j, start + t_a - t_j, sign * plateau, 0.0),
                   (start + t_a - t_j, start + t_a, sign * plateau, -sign * plateau / t_j)]
    pieces.insert(3, (t_a, t_a + coast_s, 0.0, 0.0))
    return pieces


def reference_factors(
    configuration: Configuration, drive: Drive, coast_s: float, zeta: float, t_end: float
) -> tuple[float, float, float]:
    """Φ5,s, Φ5,p and t_max by integrating eq. 3."""
    phi_s, phi_p, t_max, _, _ = reference_response(configuration, drive, coast_s, zeta, t_end)
    return phi_s, phi_p, t_max


def largest_acceleration(drive: Drive) -> float:
    """a_max of the profile, by hand: ω̇, or the plateau ω/(t_a − t_j)."""
    if drive.profile == "rectangular":
        return drive.acceleration_rad_s2
    return drive.speed_rad_s / (drive.acceleration_time_s - drive.jerk_time_s)


def identified(configuration: Configuration) -> tuple[float, float, float, float, float]:
    """m1, r, k1, m2, k2 of a configuration by the paper's eqs. 1, 5, 6 (eq. 6 corrected),
    written out here independently of the plugin."""
    m1, length, r = configuration.load_kg, configuration.rope_length_m, configuration.radius_m
    w1, w2 = configuration.omega1_rad_s, configuration.omega2_rad_s
    k1 = m1 * GRAVITY_M_S2 / length                                           # eq. 1
    denominator = (k1 - m1 * w1**2) * (k1 - m1 * w2**2)
    m2 = -(k1**2) * m1 / denominator                                          # eq. 5
    k2 = -k1 * m1**2 * w1**2 * w2**2 / denominator                            # eq. 6, corrected
    return m1, r, k1, m2, k2


def reference_response(
    configuration: Configuration, drive: Drive, coast_s: float, zeta: float, t_end: float
) -> tuple[float, float, float, float, float]:
    """Φ5,s, Φ5,p, t_max, and the hoist load's own peak max|x1|/|x1,m| with its time, by
    integrating eq. 3 (events ẋ2 = 0 and ẋ1 = 0); quasi-static values at a_max."""
    m1, r, k1, m2, k2 = identified(configuration)
    mass = np.array([[m1, m1], [0.0, m2]])
    stiffness = np.array([[k1, 0.0], [-k1, k2]])
    values, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    damping = mass @ vectors @ np.diag(2 * zeta * np.sqrt(values.real)) @ np.linalg.inv(vectors)
    damping = damping.real

    state = np.zeros(4)
    candidates = [(0.0, 0.0, 0.0)]
    pieces = phi_ddot_pieces(drive, coast_s)
    pieces.append((pieces[-1][1], t_end, 0.0, 0.0))
    for start, stop, value, slope in pieces:
        if stop <= start:
            continue

        def rhs(t, y, start=start, value=value, slope=slope):
            x1, x2, v1, v2 = y
            base = r * (value + slope * (t - start))                          # ẍ_A = r·φ̈
            c1, c2 = damping @ np.array([v1, v2])
            a2 = (k1 * x1 - k2 * x2 - m2 * base - c2) / m2                    # eq. 3, line 2
            a1 = (-k1 * x1 - m1 * base - c1) / m1 - a2                        # eq. 3, line 1
            return [v1, v2, a1, a2]

        def turning(t, y):
            return y[3]

        def swinging(t, y):
            return y[2]

        solution = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-11,
                             atol=1e-15, events=[turning, swinging], dense_output=True)
        assert solution.success
        for events_t, events_y in zip(solution.t_events, solution.y_events, strict=True):
            candidates += [(t, y[0], y[1]) for t, y in zip(events_t, events_y, strict=True)]
        candidates.append((stop, *solution.y[:2, -1]))
        state = solution.y[:, -1]
    t_max, x1, x2 = max(candidates, key=lambda c: abs(c[2]))
    t_load, x1_peak, _ = max(candidates, key=lambda c: abs(c[1]))
    a_m = r * largest_acceleration(drive)
    x1_m, x2_m = -m1 * a_m / k1, -(m1 + m2) * a_m / k2                        # eqs. 7–8
    direction = math.copysign(1.0, x2 / x2_m)
    return abs(x2 / x2_m), direction * x1 / x1_m, t_max, abs(x1_peak / x1_m), t_load


def random_crane(two_mass_data, rng, profile: str, zeta: float) -> CraneDefinition:
    data = copy.deepcopy(two_mass_data)
    rope = float(rng.uniform(0.7, 46.0))
    pendulum = math.sqrt(GRAVITY_M_S2 / rope)
    speed, acceleration = float(rng.uniform(0.01, 0.045)), float(rng.uniform(0.0012, 0.004))
    data["configurations"] = [{
        "name": "drawn", "load_kg": float(rng.uniform(1000, 12000)), "radius_m": float(
            rng.uniform(10, 75)), "rope_length_m": rope,
        "omega1_rad_s": pendulum * float(rng.uniform(0.3, 0.95)),
        "omega2_rad_s": max(pendulum * float(rng.uniform(1.05, 3.0)), float(rng.uniform(1, 4.5))),
    }]
    drive = {"name": "drawn", "speed_rad_s": speed, "acceleration_rad_s2": acceleration,
             "profile": profile}
    if profile == "jerk_limited":
        drive["jerk_time_s"] = float(rng.uniform(0.05, 0.45)) * speed / acceleration
    data["drives"] = [drive]
    data["analysis"] = {"coast_times_s": [float(rng.uniform(0, 20))], "duration_s": 60.0,
                        "damping_ratio": zeta}
    return CraneDefinition.model_validate(data)


@pytest.mark.parametrize(
    ("profile", "zeta"),
    [("rectangular", 0.0), ("rectangular", 0.05), ("jerk_limited", 0.0), ("jerk_limited", 0.03)],
)
def test_factors_agree_with_integrating_equation_3(profile, zeta, two_mass_data):
    rng = np.random.default_rng(2020 + len(profile) + int(1000 * zeta))
    for _ in range(3):
        crane = random_crane(two_mass_data, rng, profile, zeta)
        configuration, drive = configurations_of(crane)[0], crane.drives[0]
        result = evaluate(Case(crane, configuration, drive))
        window = result.quantities["simulated_duration_s"]
        phi_s, phi_p, t_max, load_peak, t_load = reference_response(
            configuration, drive, crane.analysis.coast_times_s[0], zeta, window)
        assert result.factors["phi5_structure"] == pytest.approx(phi_s, rel=RTOL)
        assert result.factors["phi5_load"] == pytest.approx(phi_p, rel=RTOL, abs=RTOL)
        assert result.quantities["t_max_s"] == pytest.approx(t_max, abs=1e-5)
        assert result.factors["phi5_load_peak"] == pytest.approx(load_peak, rel=RTOL)
        assert result.quantities["t_load_peak_s"] == pytest.approx(t_load, abs=1e-5)


def test_load_peak_is_the_largest_over_time_and_coast_time():
    """Φ5,p,peak against the integration at every listed t_B: the largest, at its own t_B
    and time, and never below |Φ5,p| at the structure's instant."""
    crane = example_crane(working_range=False).model_copy(deep=True)
    analysis = crane.analysis.model_copy(update={"coast_times_s": [0.0, 3.0, 7.0, 12.0],
                                                 "coast_time_search": "discrete"})
    crane = crane.model_copy(update={"analysis": analysis})
    for c, d in [(0, 4), (7, 6)]:
        configuration, drive = configurations_of(crane)[c], crane.drives[d]
        result = evaluate(Case(crane, configuration, drive))
        window = result.quantities["simulated_duration_s"]
        reference = [(reference_response(configuration, drive, t_b, 0.0, window), t_b)
                     for t_b in analysis.coast_times_s]
        (peak, t_load), t_b = max(((r[3], r[4]), t) for r, t in reference)
        assert result.factors["phi5_load_peak"] == pytest.approx(peak, rel=RTOL)
        assert result.quantities["coast_time_load_peak_s"] == t_b
        assert result.quantities["t_load_peak_s"] == pytest.approx(t_load, abs=1e-5)
        assert result.factors["phi5_load_peak"] >= abs(result.factors["phi5_load"]) - 1e-12


def test_example_cases_agree_with_integration():
    """Three cases of the bundled example, the whole t_B sweep of each."""
    crane = example_crane(working_range=False)
    for c, d in [(0, 4), (4, 3), (7, 6)]:
        configuration, drive = configurations_of(crane)[c], crane.drives[d]
        result = evaluate(Case(crane, configuration, drive))
        window = result.quantities["simulated_duration_s"]
        (table,) = result.tables
        for coast, phi_s, phi_p, own, t_max in table.rows[::3]:
            ref_s, ref_p, ref_t, ref_own, _ = reference_response(configuration, drive, coast,
                                                                 0.0, window)
            assert phi_s == pytest.approx(ref_s, rel=RTOL)
            assert phi_p == pytest.approx(ref_p, rel=RTOL, abs=RTOL)
            assert own == pytest.approx(ref_own, rel=RTOL)
            assert t_max == pytest.approx(ref_t, abs=1e-5)


# ----------------------------------------------------------------------------- the plugin


@pytest.fixture(scope="module")
def example_summary():
    """The example's explicit configurations (8 × 7 cases) at the paper's 11 listed t_B
    (the paper's findings)."""
    return run_summary(vm.METHOD_ID, crane=example_input(working_range=False,
                                                         coast_time_search="discrete"))


@pytest.fixture(scope="module")
def full_summary():
    """The whole example: its explicit configurations, then its working range's."""
    return run_summary(vm.METHOD_ID)


@pytest.fixture(scope="module")
def example_records(example_summary):
    return case_records(example_summary, vm.METHOD_ID)


def _grid(records, name: str) -> np.ndarray:
    """factor[configuration, drive] of the example's 8 × 7 records (run order)."""
    return np.array([r.factors[name].value for r in records]).reshape(8, 7)


def test_every_example_case_is_report_ready(full_summary):
    crane = example_crane()
    records = case_records(full_summary, vm.METHOD_ID)
    assert [(r.configuration, r.drive) for r in records] == [
        (c.name, d.name) for c in configurations_of(crane) for d in crane.drives]
    assert len(records) > len(crane.configurations) * len(crane.drives)  # generated too
    assert all(r.status == "ok" for r in records)
    assert report_problems(records, crane=crane) == []
    assert_report_ready(full_summary, descriptor=method_descriptor(vm.METHOD_ID))


def test_record_contents(example_summary, example_records):
    r = example_records[0]
    assert r.governing_factors == ["phi5_structure", "phi5_load_peak"]
    assert set(r.factors) == {"phi5_structure", "phi5_load_peak", "phi5_load",
                              "phi5_centrifugal"}
    assert r.factors["phi5_centrifugal"].value == 1.0
    for name in ("coast_time_s", "t_max_s", "x1_static_m", "x2_static_m",
                 "suspension_point_deflection_m", "t_load_peak_s", "acceleration_time_s",
                 "rope_stiffness_n_per_m", "simulated_duration_s"):
        q = r.quantities[name]
        assert q.source_document and q.clause and math.isfinite(q.value), name
    # m2 and k2 of eqs. 5–6 are the configuration's, in the summary's configuration table
    configuration = configurations_of(example_crane())[0]
    m1, w1, w2 = configuration.load_kg, configuration.omega1_rad_s, configuration.omega2_rad_s
    k1 = m1 * GRAVITY_M_S2 / configuration.rope_length_m
    denominator = (k1 - m1 * w1**2) * (k1 - m1 * w2**2)
    inputs = example_summary.configurations.values
    assert inputs["structure_mass_kg"][0] == pytest.approx(-(k1**2) * m1 / denominator,
                                                           rel=1e-12)
    assert inputs["structure_stiffness_n_per_m"][0] == pytest.approx(
        -k1 * m1**2 * w1**2 * w2**2 / denominator, rel=1e-12)
    assert r.quantities["rope_stiffness_n_per_m"].value == pytest.approx(k1, rel=1e-15)
    # the t_B sweep is kept for the governing case of each drive (not for every case):
    # the case of the drive's largest design slewing torque
    results = example_summary.method_results(vm.METHOD_ID)
    r = example_records[results.governing_case]
    drives = [d.name for d in example_crane().drives]
    kept = {example_records[t.case].drive for t in results.tables}
    assert kept == set(drives) and len(results.tables) == len(drives)
    for t in results.tables:
        same_drive = [x for x in example_records if x.drive == example_records[t.case].drive]
        assert example_records[t.case].slewing_torque_design_nm.value == max(
            x.slewing_torque_design_nm.value for x in same_drive)
    (table,) = r.tables
    assert table.columns == ["coast time t_B", "phi5_structure", "phi5_load",
                             "phi5_load_peak", "t_max"]
    assert table.plot_columns == ["phi5_structure", "phi5_load_peak"]
    assert [row[0] for row in table.rows] == [float(t) for t in range(0, 21, 2)]
    worst = max(table.rows, key=lambda row: row[1])
    assert r.quantities["coast_time_s"].value == worst[0]
    assert r.factors["phi5_structure"].value == worst[1]
    assert r.factors["phi5_load"].value == worst[2]  # Φ5,p at the structure's worst t_B
    own = max(table.rows, key=lambda row: row[3])  # the hoist load's own peak, its own t_B
    assert r.factors["phi5_load_peak"].value == own[3]
    assert r.quantities["coast_time_load_peak_s"].value == own[0]
    boom = r.quantities["suspension_point_deflection_m"].value
    assert boom == pytest.approx(worst[1] * r.quantities["x2_static_m"].value)
    drive = next(d for d in example_crane().drives if d.name == r.drive)
    assert r.quantities["acceleration_time_s"].value == pytest.approx(drive.acceleration_time_s)
    # one verdict per governing factor: the assumed Φ5 against its magnitude
    assumed = example_crane().design.phi5_assumed
    factor_verdicts = [v for v in r.verdicts if v.check.startswith("phi5_assumed")]
    # (rectangular drives on the stated mean: the checked factor is the factor itself)
    assert [v.check for v in factor_verdicts] == ["phi5_assumed ≥ phi5_structure_checked",
                                                  "phi5_assumed ≥ phi5_load_peak_checked"]
    for verdict, name in zip(factor_verdicts, r.governing_factors, strict=True):
        checked = r.quantities[f"{name}_checked"].value
        assert checked == max(abs(r.factors[name].value), 1.0)
        covered = assumed >= checked
        assert verdict.status == ("pass" if covered else "fail")
        assert verdict.utilisation == pytest.approx(checked / assumed)
    assert any(v.status == "fail" for v in factor_verdicts)  # Φ5,s > 1.5 everywhere


def test_forces_carry_the_two_factors(example_records):
    """The core applies the hoist load's own peak Φ5,p,peak to the hoist load and Φ5,s to
    the structure, never below 1."""
    for r in example_records:
        by_name = {(f.item, f.kind): f for f in r.forces}
        load = by_name[("hoist load", "inertia")]
        applied = max(abs(r.factors["phi5_load_peak"].value), 1.0)
        assert load.factor_name == "phi5_load_peak"
        assert load.design_n == pytest.approx(applied * load.rigid_body_n)
        jib = by_name[("jib section 50-75 m", "inertia")]
        assert jib.design_n == pytest.approx(r.factors["phi5_structure"].value
                                             * jib.rigid_body_n)
        assert all(f.factor == 1.0 for f in r.forces if f.kind == "centrifugal")


def test_batch_equals_one_case_at_a_time():
    crane = example_crane(working_range=False)
    cases = [Case(crane, c, d) for c in configurations_of(crane)[:3] for d in crane.drives]
    together = evaluate_all(cases)
    assert [r.case for r in together] == cases
    for case, batched in zip(cases[::5], together[::5], strict=True):
        alone = evaluate(case)
        assert alone.factors == batched.factors
        assert alone.quantities == batched.quantities
        assert alone.tables == batched.tables


def test_sign_convention_of_the_factors():
    """Φ5,s is a magnitude; Φ5,p is relative to the structure's direction at t_max."""
    phi_s, phi_p = vm.factors_at(np.array([-2.0, 3.0, 3.0]), np.array([-4.0, 6.0, 6.0]),
                                 -1.0, -2.0)
    np.testing.assert_allclose(phi_s, [2.0, 3.0, 3.0])
    np.testing.assert_allclose(phi_p, [2.0, 3.0, 3.0])  # in phase: positive both ways
    _, against = vm.factors_at(np.array([1.0]), np.array([-4.0]), -1.0, -2.0)
    assert against[0] == -1.0  # load swings against the structure's deflection


def test_deceleration_peaks_give_positive_factors(example_records):
    """Some worst instants fall where x2 has the sign opposite to x2,m (while braking)."""
    flipped = [r for r in example_records if r.quantities["x2_at_t_max_m"].value
               * r.quantities["x2_static_m"].value < 0]
    assert flipped, "expected some t_max in the deceleration or after it"
    for r in flipped:
        assert r.factors["phi5_structure"].value > 0
        assert r.quantities["t_max_s"].value > r.quantities["acceleration_time_s"].value


# ------------------------------------------------- the paper's findings on the example crane


def test_phi5_exceeds_iso_8686_3_in_most_cases(example_records):
    """Paper §4.2.2: the recommended Φ5 = 1.5 'cannot lead to satisfactory results in most
    cases'. Holds on the example: Φ5,s > 1.5 in every one of the 56 cases (2.01 … 3.99)."""
    phi_s = _grid(example_records, "phi5_structure")
    assert np.mean(phi_s > 1.5) > 0.5
    assert np.all(phi_s > 1.5)


def test_factors_depend_on_speed_and_acceleration_only_through_t_a(example_records):
    """Paper §4.2.2: the factors depend on ω̇, 'considerably' less on ω.

    In the linear model the response is ω̇ times a function of t_a = ω/ω̇ (and t_B), and
    so is x_m: Φ5 depends on ω and ω̇ only through t_a. Drives 1 and 5 of Table 1 (t_a = 7
    s) give identical factors in every configuration — as they do in the paper's Table 2
    (1.999 / 2.017 at t_B = 0 for both).
    """
    for name in ("phi5_structure", "phi5_load"):
        grid = _grid(example_records, name)
        np.testing.assert_allclose(grid[:, 0], grid[:, 4], rtol=1e-12)
    # changing ω̇ at fixed ω (drives 1–3: t_a 7, 5, 4 s) changes them
    phi_s = _grid(example_records, "phi5_structure")
    assert np.all(np.ptp(phi_s[:, 0:3], axis=1) > 0.05)


def test_little_dependence_on_speed_does_not_hold_on_the_example(example_records):
    """Where the paper's 'little dependence on ω' fails on the example crane.

    At fixed ω̇ = 0.0021 rad/s² (drives 2 and 4, t_a = 5 s and 10 s), doubling ω changes
    Φ5,s by 0.30 … 1.27 — as much as changing ω̇ at fixed ω (drives 1–3: 0.34 … 1.27).
    ω matters exactly as much as it changes t_a; the paper's observation reflects its
    drive table, not the model.
    """
    phi_s = _grid(example_records, "phi5_structure")
    with_speed = np.abs(phi_s[:, 1] - phi_s[:, 3])
    with_acceleration = np.ptp(phi_s[:, 0:3], axis=1)
    assert np.mean(with_speed) > 0.5 * np.mean(with_acceleration)
    assert np.all(with_speed > 0.2)


def test_load_factor_above_structure_factor_holds_only_in_part(example_records):
    """Paper §4.2.2: 'in all cases' Φ5,p > Φ5,s. On the example it holds for every drive
    only with the stiffest pendulum (12 t / 20 m / rope 0.7 m, the largest k1 = m1·g/l);
    elsewhere the load is often swinging back at the structure's worst instant, down to
    Φ5,p < 1 < Φ5,s. The counter-example is confirmed by integrating eq. 3."""
    crane = example_crane(working_range=False)
    phi_s = _grid(example_records, "phi5_structure")
    phi_p = _grid(example_records, "phi5_load")
    above = phi_p > phi_s
    stiffest = int(np.argmax([c.load_kg / c.rope_length_m for c in crane.configurations]))
    assert np.flatnonzero(above.all(axis=1)).tolist() == [stiffest]
    # the paper's claim fails, and not by a rounding-level margin: the load swings back
    c, d = np.unravel_index(np.argmin(phi_p / phi_s), phi_s.shape)
    assert phi_p[c, d] < 1 < phi_s[c, d]
    record = example_records[c * len(crane.drives) + d]
    ref_s, ref_p, _ = reference_factors(
        configurations_of(crane)[c], crane.drives[d], record.quantities["coast_time_s"].value,
        0.0, record.quantities["simulated_duration_s"].value)
    assert ref_p < 1 < ref_s


# ---------------------------------------------------------------- analysis options, errors


def test_continuous_search_finds_at_least_the_listed_worst():
    crane = example_crane(working_range=False, coast_time_search="discrete")
    continuous = example_crane(working_range=False, coast_time_search="continuous")
    cases = [Case(continuous, c, d) for c in configurations_of(continuous)[:2]
             for d in continuous.drives[:3]]
    listed = evaluate_all([Case(crane, c.configuration, c.drive) for c in cases])
    searched = evaluate_all(cases)
    gained = 0
    for a, b in zip(listed, searched, strict=True):
        assert b.factors["phi5_structure"] >= a.factors["phi5_structure"] * (1 - 1e-12)
        assert "phi5_structure_continuous" in b.quantities
        # the listed t_B's own worst stays in the results: the discrete search's Φ5,s
        assert b.quantities["phi5_structure_listed"] == pytest.approx(
            a.factors["phi5_structure"], rel=1e-12)
        assert b.factors["phi5_load_peak"] >= a.factors["phi5_load_peak"] * (1 - 1e-12)
        # the two searches' t_B added (the structure's and the hoist load's)
        assert len(b.tables[0].rows) == len(a.tables[0].rows) + 2
        assert max(row[3] for row in b.tables[0].rows) == b.factors["phi5_load_peak"]
        if b.factors["phi5_structure"] > a.factors["phi5_structure"] * (1 + 1e-6):
            gained += 1
            # the governing t_B is the search's, between the listed ones (a finding, not
            # a warning: the factors use it)
            assert b.quantities["coast_time_s"] == b.quantities["coast_time_continuous_s"]
            assert b.quantities["coast_time_s"] not in crane.analysis.coast_times_s
            assert b.factors["phi5_structure"] == b.quantities["phi5_structure_continuous"]
        assert not any("miss the worst" in w for w in b.warnings)
    assert "continuous search" in vm.QUANTITIES["coast_time_s"].description
    assert gained > 0


def test_short_duration_is_extended_with_a_warning(two_mass_data):
    data = copy.deepcopy(two_mass_data)
    data["analysis"] = {"duration_s": 10.0, "coast_times_s": [0.0, 4.0]}
    crane = CraneDefinition.model_validate(data)
    result = evaluate(Case(crane, configurations_of(crane)[0], crane.drives[0]))
    t_a = crane.drives[0].acceleration_time_s
    needed = 2 * t_a + 4.0 + 2 * 2 * math.pi / configurations_of(crane)[0].omega1_rad_s
    assert result.quantities["simulated_duration_s"] == pytest.approx(needed)
    assert any("duration_s = 10 s" in w for w in result.warnings)


def test_damping_lowers_the_factors_in_most_cases(example_records):
    """ζ = 5 % lowers Φ5,s, by a fifth on average, except where t_a is close to a whole
    number of periods 2π/ω1: there the undamped residual vibration of the first mode after
    the acceleration (∝ |sin(ω1·t_a/2)|) nearly cancels (below a fifth of its largest),
    and damping spoils that cancellation (on the example 2.5 t at 75 m, rope 0.7 m, at
    t_a = 2.947 periods: Φ5,s 2.236 → 2.400, confirmed by integrating eq. 3); at the
    paper's 11 listed t_B, as `example_records`."""
    crane = example_crane(working_range=False, coast_time_search="discrete")
    data = crane.model_dump(mode="json", exclude_none=True)
    data["analysis"]["damping_ratio"] = 0.05
    damped = CraneDefinition.model_validate(data)
    records = case_records(run_summary(vm.METHOD_ID, crane=damped), vm.METHOD_ID)
    undamped = _grid(example_records, "phi5_structure")
    lowered = np.array([r.factors["phi5_structure"].value for r in records]).reshape(8, 7)
    periods = np.array([[d.acceleration_time_s * c.omega1_rad_s / (2 * math.pi)
                         for d in crane.drives] for c in crane.configurations])
    cancels = (np.abs(np.sin(np.pi * periods)) < 0.2) & (np.round(periods) >= 1)
    assert np.all((lowered < undamped) | cancels)
    assert np.mean(lowered) < 0.85 * np.mean(undamped)
    # where the residual cancels damping can raise Φ5,s: the integration says so too
    raised = np.argwhere(lowered >= undamped)
    assert raised.size
    c, d = max(raised, key=lambda cd: lowered[tuple(cd)] / undamped[tuple(cd)])
    record = records[c * len(crane.drives) + d]
    ref_s, _, _ = reference_factors(
        configurations_of(crane)[c], crane.drives[d], record.quantities["coast_time_s"].value,
        0.05, record.quantities["simulated_duration_s"].value)
    assert ref_s == pytest.approx(lowered[c, d], rel=RTOL)
    assert ref_s > undamped[c, d] * 1.05


def test_wrong_frequency_order_is_a_clear_error_per_configuration():
    """ω1 above √(g/l) gives no positive m2, k2 (eqs. 5–6): refused when the configuration
    is resolved, before any case of the method runs."""
    good = example_crane(working_range=False).configurations[0]
    bad = Configuration.model_construct(**{**good.model_dump(), "omega1_rad_s": 5.0})
    with pytest.raises(ValueError, match=r"ω1 < √\(g/l\) < ω2"):
        resolve(bad, 0)


# --------------------------------------------------------------------------- report figure


def test_report_figure_is_the_worst_case_time_history(full_summary):
    summary = full_summary
    assert vm.loadcheck_report_figures("iso8686-3:2018", summary) is None
    _figure5, figure = vm.loadcheck_report_figures(vm.METHOD_ID, summary)
    records = case_records(summary, vm.METHOD_ID)
    # the case of the largest suspension-point deflection (a load), found by brute force
    worst = max(records, key=lambda r: abs(r.quantities["suspension_point_deflection_m"].value))
    assert worst.configuration in figure.title and worst.drive in figure.title
    x2, x1 = figure.series
    assert len(x2.x) == vm.FIGURE_POINTS and x1.x == x2.x
    assert [m.x for m in figure.markers] == [worst.quantities["t_max_s"].value]
    coast = worst.quantities["coast_time_s"].value
    labels = ["acceleration", "coast", "deceleration"] if coast > 0 else [
        "acceleration", "deceleration"]
    assert [s.label for s in figure.spans] == labels  # an empty coast (t_B = 0) is left out
    # the sampled curve comes close to, and never exceeds, the exact peak
    peak = abs(worst.quantities["x2_at_t_max_m"].value)
    assert max(abs(v) for v in x2.y) <= peak * (1 + 1e-12)
    assert max(abs(v) for v in x2.y) > 0.98 * peak
    t_a = worst.quantities["acceleration_time_s"].value
    assert figure.spans[-1].x_end == pytest.approx(2 * t_a + coast)


def test_report_figure_5_is_x2_for_every_coast_time_with_the_quasi_static_lines():
    """After Stölzner et al. (2020), Figure 5: x2(t) of the case of the largest
    suspension-point deflection for every listed
    t_B, and ±x2,m; the worst t_B is the one whose curve reaches furthest."""
    summary = run_summary(vm.METHOD_ID, crane=example_input(working_range=False,
                                                            coast_time_search="discrete"))
    figure, _figure8 = vm.loadcheck_report_figures(vm.METHOD_ID, summary)
    worst = max(case_records(summary, vm.METHOD_ID),
                key=lambda r: abs(r.quantities["suspension_point_deflection_m"].value))
    listed = summary.crane.analysis.coast_times_s
    curves, (upper, lower) = figure.series[:-2], figure.series[-2:]
    assert [c.label.split(" (")[0] for c in curves] == [f"t_B = {t:g} s" for t in listed]
    x2_m = abs(worst.quantities["x2_static_m"].value)
    assert upper.y == [pytest.approx(x2_m)] * 2 and lower.y == [pytest.approx(-x2_m)] * 2
    peak = abs(worst.quantities["x2_at_t_max_m"].value)
    for curve in curves:  # no listed t_B reaches beyond the worst one's exact peak
        assert max(abs(v) for v in curve.y) <= peak * (1 + 1e-12)
    (marked,) = [c for c in curves if c.label.endswith("(worst)")]
    assert marked.label == f"t_B = {worst.quantities['coast_time_s'].value:g} s (worst)"
    assert max(abs(v) for v in marked.y) > 0.98 * peak
    assert figure.caption.count("Figure 5") == 1


def test_figure_5_draws_at_most_eleven_coast_times_the_worst_among_them():
    times = vm.figure5_coast_times([0.5 * i for i in range(700)], worst=123.5)
    assert len(times) <= vm.FIGURE5_MAX_COAST_TIMES and 123.5 in times
    assert times == sorted(times) and times[0] == 0.0 and times[-1] == 349.5



def test_registered_through_the_entry_point(full_summary):
    summary = full_summary
    (info,) = [m for m in summary.methods if m.id == vm.METHOD_ID]
    assert info.plugin == "stoelzner2020"
    assert info.edition == "2020"


def test_table1_acceleration_times_in_the_example():
    crane = example_crane()
    assert [d.acceleration_time_s for d in crane.drives] == pytest.approx(TABLE1_T_A, rel=1e-2)
    assert crane.analysis.coast_times_s == [float(t) for t in range(0, 21, 2)]


# ----------------------------------------------------------------------- slewing-ring torque


def test_ring_torque_quasi_static_limit_is_the_rigid_torque_without_the_drive():
    """Under a constant φ̈ = a the static x2 = −(m1 + m2)·r·a/k2, so T_ring = (J_s − m2·r²)·a
    + r·(m1 + m2)·r·a = (J_s + m1·r²)·a = T_rig − J_drive·a, for m2, k2 identified from ω1,
    ω2 (eqs. 5–6), to 1e-12."""
    from loadcheck.dynamics.vibration_model import identify

    crane = example_crane(working_range=False)
    for configuration in configurations_of(crane):
        p = identify(configuration.load_kg, configuration.rope_length_m,
                     configuration.omega1_rad_s, configuration.omega2_rad_s)
        m1, r, a = configuration.load_kg, configuration.radius_m, 0.0021
        m2, k2 = float(p.structure_mass_kg[0]), float(p.structure_stiffness_n_per_m[0])
        j_s = vm.ring_inertia(Case(crane, configuration, crane.drives[0]))
        x2 = -(m1 + m2) * r * a / k2
        ring = (j_s - m2 * r**2) * a - r * k2 * x2
        t_rig = a * (crane.structure_inertia_at(r) + m1 * r**2)
        assert ring == pytest.approx(t_rig - crane.masses.drive_inertia_kg_m2 * a, rel=1e-12)


@pytest.mark.parametrize(("name", "coast_name", "with_drive"), [
    ("slewing_ring_torque_nm", "coast_time_ring_torque_s", False),
    ("drive_torque_nm", "coast_time_drive_torque_s", True),
])
def test_ring_and_drive_torque_against_integration(name, coast_name, with_drive):
    """The largest |T_ring| and |T_ring + J_drive·φ̈| of the plugin, at their own t_B,
    against the integration of eq. 3: between the knots of a rectangular φ̈ the torque
    peaks where ẋ2 = 0 or at a knot (from either side); and each is the largest over the
    listed t_B (the example searches them alone)."""
    crane = example_crane(working_range=False, coast_time_search="discrete")  # as integrated
    for c, d in [(0, 4), (5, 1), (7, 6)]:
        configuration, drive = configurations_of(crane)[c], crane.drives[d]
        case = Case(crane, configuration, drive)
        result = evaluate(case)
        window = result.quantities["simulated_duration_s"]
        m1, r, k1, m2, k2 = identified(configuration)
        direct = vm.ring_inertia(case) - m2 * r**2
        if with_drive:
            direct += crane.masses.drive_inertia_kg_m2
        by_coast = {}
        for coast in crane.analysis.coast_times_s:
            state = np.zeros(4)
            best = 0.0
            pieces = phi_ddot_pieces(drive, coast)
            pieces.append((pieces[-1][1], window, 0.0, 0.0))
            for start, stop, value, _slope in pieces:
                if stop <= start:
                    continue

                def rhs(t, y, value=value, r=r, k1=k1, k2=k2, m1=m1, m2=m2):
                    x1, x2, v1, v2 = y
                    base = r * value
                    a2 = (k1 * x1 - k2 * x2 - m2 * base) / m2
                    a1 = (-k1 * x1 - m1 * base) / m1 - a2
                    return [v1, v2, a1, a2]

                sol = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-11,
                                atol=1e-15, events=lambda t, y: y[3])
                x2s = [*sol.y_events[0][:, 1].tolist(), sol.y[1, 0], sol.y[1, -1]]
                best = max(best, *(abs(direct * value - r * k2 * x2) for x2 in x2s))
                state = sol.y[:, -1]
            by_coast[coast] = best
        found = abs(result.quantities[name])
        assert found == pytest.approx(by_coast[result.quantities[coast_name]], rel=1e-8)
        assert found == pytest.approx(max(by_coast.values()), rel=1e-8)


def test_damped_ring_torque_against_integration():
    """With ζ = 5 % the plugin's largest |T_ring| equals the rate of the turned parts'
    angular momentum, (J_s − m2·r²)·φ̈ + r·(m1·(r·φ̈ + ẍ1 + ẍ2) + m2·(r·φ̈ + ẍ2)), taken from
    the accelerations of an integration of eq. 3 with the classical damping matrix (the
    damping forces included, not −r·k2·x2 alone), sampled densely over each listed t_B."""
    crane = example_crane(working_range=False, coast_time_search="discrete")
    data = crane.model_dump(mode="json", exclude_none=True)
    data["analysis"]["damping_ratio"] = zeta = 0.05
    crane = CraneDefinition.model_validate(data)
    for c, d in [(0, 4), (5, 1)]:
        configuration, drive = configurations_of(crane)[c], crane.drives[d]
        case = Case(crane, configuration, drive)
        result = evaluate(case)
        window = result.quantities["simulated_duration_s"]
        m1, r, k1, m2, k2 = identified(configuration)
        mass = np.array([[m1, m1], [0.0, m2]])
        values, vectors = np.linalg.eig(np.linalg.solve(mass, np.array([[k1, 0.0],
                                                                        [-k1, k2]])))
        damping = (mass @ vectors @ np.diag(2 * zeta * np.sqrt(values.real))
                   @ np.linalg.inv(vectors)).real
        direct = vm.ring_inertia(case) - m2 * r**2
        best, elastic_best = 0.0, 0.0
        for coast in crane.analysis.coast_times_s:
            state = np.zeros(4)
            pieces = phi_ddot_pieces(drive, coast)
            pieces.append((pieces[-1][1], window, 0.0, 0.0))
            for start, stop, value, slope in pieces:
                if stop <= start:
                    continue

                def accelerations(t, y, start=start, value=value, slope=slope, r=r, k1=k1,
                                  k2=k2, m1=m1, m2=m2, damping=damping):
                    x1, x2, v1, v2 = y
                    base = r * (value + slope * (t - start))
                    c1, c2 = damping @ np.array([v1, v2])
                    a2 = (k1 * x1 - k2 * x2 - m2 * base - c2) / m2
                    return (-k1 * x1 - m1 * base - c1) / m1 - a2, a2, base

                def rhs(t, y, accelerations=accelerations):
                    a1, a2, _ = accelerations(t, y)
                    return [y[2], y[3], a1, a2]

                sol = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-11,
                                atol=1e-15, dense_output=True)
                t = np.linspace(start, stop, max(3, int(4000 * (stop - start))))
                y = sol.sol(t)
                a1, a2, base = accelerations(t, y)
                torque = direct * base / r + r * (m1 * (base + a1 + a2) + m2 * (base + a2))
                best = max(best, float(np.max(np.abs(torque))))
                elastic = direct * base / r - r * k2 * y[1]
                elastic_best = max(elastic_best, float(np.max(np.abs(elastic))))
                state = sol.y[:, -1]
        found = abs(result.quantities["slewing_ring_torque_nm"])
        assert found >= best * (1 - 1e-9)
        assert found == pytest.approx(best, rel=2e-6)  # the sampling's resolution
        assert abs(elastic_best - best) > 1e-5 * best  # the damping forces count here
