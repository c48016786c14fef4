"""Method ``stoelzner2020-nmode``: the vibration model on the structure's own modes.

- One mode with participation 1 is the paper's model: stoelzner2020's numbers to 1e-9;
  a configuration without modes is not applicable.
- The independent check: a detailed crane model of the tests (beam jib with consistent
  mass, tower bending and torsion, trolley, pendulum; scipy `eigh`, its own modal
  solution), fed to loadcheck through the input as its structure modes. The N-mode
  method gives the detailed model's Φ5,s and the load's own peak within 0.5 %; the
  paper's two-mass model on the same input misses by more where a tower mode participates,
  and says so.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from loadcheck.plugins import stoelzner2020 as vm
from loadcheck.plugins import stoelzner2020_nmode as nm

from loadcheck.configurations import configurations_of
from loadcheck.descriptors import Case, NotApplicable
from loadcheck.testing import assert_report_ready, method_descriptor, results_by_case, run_summary
from loadcheck.validation import validate_crane

from ..loadcheck.dynamics.detailed_crane import DetailedCrane, FullResponse

COAST_TIMES_S = [0.0, 2.0, 4.0, 6.0]
SPEED, ACCELERATION = 0.021, 0.003


def crane_data(crane: DetailedCrane, modes: list[dict]) -> dict:
    return {
        "schema_version": "1",
        "crane": {"manufacturer": "Test", "model": "detailed", "type": "top_slewing"},
        "masses": {"items": crane.mass_table()},
        "drives": [{"name": "D", "speed_rad_s": SPEED, "acceleration_rad_s2": ACCELERATION}],
        "configurations": [{"name": "C", "load_kg": crane.load_kg, "radius_m": crane.radius_m,
                            "rope_length_m": crane.rope_length_m, "structure_modes": modes}],
        # the detailed model's reference is worst over the listed t_B: search those alone
        "analysis": {"coast_times_s": COAST_TIMES_S, "duration_s": 60.0,
                     "coast_time_search": "discrete"},
        "design": {"phi5_assumed": 1.5},
    }


def cases_of(data: dict) -> list[Case]:
    crane = validate_crane(data, "crane.json")
    return [Case(crane, c, d) for c in configurations_of(crane) for d in crane.drives]


def evaluate(module, data: dict):
    cases = cases_of(data)
    return results_by_case(module.evaluate_cases(cases), cases)


def detailed_factors(crane: DetailedCrane) -> tuple[float, float]:
    """Φ5,s and the load's own peak of the detailed model, worst over the listed t_B."""
    structure, load = 0.0, 0.0
    for t_b in COAST_TIMES_S:
        full = FullResponse(crane, SPEED, ACCELERATION, t_b)
        x2_m, x1_m = full.quasi_static()
        _, x2, _ = full.peak()
        _, _, x1 = full.peak(load=True)
        structure = max(structure, abs(x2 / x2_m))
        load = max(load, abs(x1 / x1_m))
    return structure, load


def test_one_mode_with_participation_one_gives_stoelzner2020(two_mass_data):
    """k2 = m·ω², m2 = m against the mode (ω, φ = 1/√m, Γ = r·√m): every factor and the
    worst instant to 1e-9, over several configurations, drives and a damped analysis."""
    data = copy.deepcopy(two_mass_data)
    rng = np.random.default_rng(22)
    base = data["configurations"][0]
    by_pair, by_mode = [], []
    for n in range(4):
        m, omega = rng.uniform(5e3, 3e4), rng.uniform(1.2, 4.0)
        radius = rng.uniform(15, 60)
        common = {"load_kg": rng.uniform(1e3, 8e3), "radius_m": radius,
                  "rope_length_m": rng.uniform(2, 30)}
        by_pair.append({"name": f"pair {n}", **common, "structure_stiffness_n_per_m": m * omega**2,
                        "structure_mass_kg": m})
        by_mode.append({"name": f"mode {n}", **common, "structure_modes": [
            {"omega_rad_s": omega, "phi_s": 1 / np.sqrt(m), "gamma": radius * np.sqrt(m)}]})
    del base
    data["configurations"] = by_pair + by_mode
    data["drives"].append({"name": "jerk", "speed_rad_s": 0.03, "acceleration_rad_s2": 0.005,
                           "profile": "jerk_limited", "jerk_time_s": 1.0})
    data["analysis"] = {"damping_ratio": 0.02, "coast_time_search": "continuous"}
    paper = evaluate(vm, data)
    extended = evaluate(nm, data)
    half = len(paper) // 2
    for a, b in zip(paper[:half], extended[half:], strict=True):
        for name in ("phi5_structure", "phi5_load"):
            assert b.factors[name] == pytest.approx(a.factors[name], rel=1e-9, abs=1e-12)
        for name in ("coast_time_s", "t_max_s", "x2_at_t_max_m", "x1_at_t_max_m"):
            assert b.quantities[name] == pytest.approx(a.quantities[name], rel=1e-9,
                                                       abs=1e-12)
    # stoelzner2020 on the mode input: the paper's ω1, ω2 of one mode are eq. 4's roots
    for a, b in zip(paper[:half], paper[half:], strict=True):
        assert b.factors["phi5_structure"] == pytest.approx(a.factors["phi5_structure"],
                                                            rel=1e-9)
    # a configuration without modes is stoelzner2020's model: not applicable here
    assert all(isinstance(r, NotApplicable) and "structure_modes" in r.reason
               for r in extended[:half])
    # the mode input carries its participation and no reduction error
    assert extended[half].quantities["participation_sum"] == pytest.approx(1.0, rel=1e-12)
    assert extended[half].quantities["two_mass_difference"] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("crane", [
    DetailedCrane(torsion_stiffness_nm_per_rad=1.0e8),  # a torsion-dominated first mode
    DetailedCrane(tower_stiffness_n_per_m=1.0e5, counterweight_kg=10000.0),  # a tower mode
], ids=["torsion", "tower"])
def test_six_modes_give_the_detailed_crane_within_half_a_percent(crane):
    data = crane_data(crane, crane.structure_modes(6))
    (result,) = evaluate(nm, data)
    structure, load = detailed_factors(crane)
    assert result.factors["phi5_structure"] == pytest.approx(structure, rel=5e-3)
    assert result.factors["phi5_load_peak"] == pytest.approx(load, rel=5e-3)
    assert result.quantities["turned_inertia_captured"] > 0.99
    assert not [w for w in result.warnings if "add modes" in w]


def test_the_two_mass_model_misses_where_a_tower_mode_participates():
    """The lowest structure mode is the tower's (6.8 % of Σ Γ_i²): stoelzner2020 on the same
    input is off by more than 5 % and warns; the N-mode method says it too."""
    crane = DetailedCrane(tower_stiffness_n_per_m=1.0e5, counterweight_kg=10000.0)
    data = crane_data(crane, crane.structure_modes(6))
    structure, _ = detailed_factors(crane)
    (paper,) = evaluate(vm, data)
    (extended,) = evaluate(nm, data)
    assert abs(paper.factors["phi5_structure"] / structure - 1) > 0.05
    assert abs(extended.factors["phi5_structure"] / structure - 1) < 5e-3
    assert extended.quantities["phi5_structure_two_mass"] == pytest.approx(
        paper.factors["phi5_structure"], rel=1e-9)
    assert any("two-mass reduction is poor" in w for w in paper.warnings)
    assert any("coupled modes 1 and" in w for w in paper.warnings)
    assert any("stoelzner2020) on the same input" in w for w in extended.warnings)


def test_one_mode_of_a_detailed_crane_is_warned_as_incomplete():
    crane = DetailedCrane(tower_stiffness_n_per_m=1.0e5, counterweight_kg=10000.0)
    (result,) = evaluate(nm, crane_data(crane, crane.structure_modes(1)))
    assert result.quantities["turned_inertia_captured"] < 0.1
    assert any("add modes" in w for w in result.warnings)


def test_modes_beyond_the_mass_table_are_warned():
    crane = DetailedCrane()
    data = crane_data(crane, crane.structure_modes(6))
    data["masses"]["items"][0]["mass_kg"] *= 0.5  # the mass table lost half the jib
    (result,) = evaluate(nm, data)
    assert result.quantities["turned_inertia_captured"] > 1.0
    assert any("disagree" in w for w in result.warnings)


def test_registered_and_report_ready():
    descriptor = method_descriptor(nm.METHOD_ID)
    assert descriptor.title == nm.TITLE
    crane = DetailedCrane(torsion_stiffness_nm_per_rad=1.0e8)
    data = crane_data(crane, crane.structure_modes(6))
    summary = run_summary(nm.METHOD_ID, crane=validate_crane(data, "crane.json"))
    assert_report_ready(summary)
    # the core's deflection scales this model's own x2,m: |x2(t_max)|, not the two-mass one
    values = summary.method_results(nm.METHOD_ID).table.values
    np.testing.assert_allclose(np.abs(values["suspension_point_deflection_m"]),
                               np.abs(values["x2_at_t_max_m"]), rtol=1e-12)


# ----------------------------------------------------------------- ring and drive torque


def _integrated_torques(modes: list[dict], m1: float, length: float, r: float, j_s: float,
                        j_drive: float, coast_time_s: float, window_s: float,
                        zeta: float = 0.0) -> tuple[float, float, float]:
    """The largest |T_ring| and |T_ring + J_drive·φ̈| of one cycle, and the largest |T_ring|
    of the elastic forces alone, integrated (solve_ivp) in the structure's own modal
    coordinates η_i and the load's swing x1, y = [η, x1]:

        η̈_i + ω_i²·η_i = −Γ_i·φ̈ + φ_i(s)·k1·x1,   m1·(r·φ̈ + Σ φ_i(s)·η̈_i + ẍ1) = −k1·x1,

    i.e. M·ÿ + K·y = b·φ̈, with the classical damping C = M·V·diag(2ζΩ)·V⁻¹ of its coupled
    modes (V, Ω² the eigenvectors and eigenvalues of M⁻¹K: ratio ζ on every coupled mode)
    added, M·ÿ + C·ẏ + K·y = b·φ̈. The torque is the rate of the angular momentum of the
    turned parts and the load, T_ring = J_s·φ̈ + Σ Γ_i·η̈_i + m1·r·(r·φ̈ + Σ φ_i(s)·η̈_i +
    ẍ1), from the integrated accelerations (not from the method's coefficients); the
    elastic part alone is J_s·φ̈ + Σ Γ_i·(−Γ_i·φ̈ + φ_i(s)·k1·x1 − ω_i²·η_i) − r·k1·x1 (equal
    to it for ζ = 0). Sampled densely on each piece of φ̈, both ends of every piece
    included."""
    from scipy.integrate import solve_ivp

    from loadcheck.constants import GRAVITY_M_S2
    from loadcheck.dynamics import slewing_acceleration

    omega = np.array([m["omega_rad_s"] for m in modes])
    phi = np.array([m["phi_s"] for m in modes])
    gamma = np.array([m["gamma"] for m in modes])
    k1 = m1 * GRAVITY_M_S2 / length
    n = omega.size
    mass = np.eye(n + 1)
    mass[n, :n], mass[n, n] = m1 * phi, m1
    stiffness = np.zeros((n + 1, n + 1))
    stiffness[:n, :n] = np.diag(omega**2)
    stiffness[:n, n] = -phi * k1
    stiffness[n, n] = k1
    load = np.concatenate([-gamma, [-m1 * r]])
    values, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    damping = (mass @ vectors @ np.diag(2 * zeta * np.sqrt(values)) @ np.linalg.inv(vectors)
               ).real
    e = slewing_acceleration("rectangular", SPEED, ACCELERATION, coast_time_s)
    knots = [*e.t_knots[0].tolist(), window_s]

    def accelerations(y, a):
        position, rate = y[:n + 1], y[n + 1:]
        return np.linalg.solve(mass, load[:, None] * a - stiffness @ position
                               - damping @ rate)

    state = np.zeros(2 * n + 2)
    ring = drive = elastic = 0.0
    for k in range(len(knots) - 1):
        start, stop, a = knots[k], knots[k + 1], float(e.values[0, k])
        if stop <= start:
            continue

        def rhs(_t, y, a=a):
            return [*y[n + 1:], *accelerations(y[:, None], a)[:, 0]]

        solution = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-10,
                             atol=1e-13, dense_output=True)
        y = solution.sol(np.linspace(start, stop, 20001))
        y_dd = accelerations(y, a)
        eta, x1, eta_dd, x1_dd = y[:n], y[n], y_dd[:n], y_dd[n]
        torque = (j_s * a + gamma @ eta_dd + m1 * r * (r * a + phi @ eta_dd + x1_dd))
        springs = (j_s * a + gamma @ ((-gamma * a)[:, None] + np.outer(phi * k1, x1)
                                      - (omega**2)[:, None] * eta) - r * k1 * x1)
        ring = max(ring, float(np.max(np.abs(torque))))
        drive = max(drive, float(np.max(np.abs(torque + j_drive * a))))
        elastic = max(elastic, float(np.max(np.abs(springs))))
        state = solution.y[:, -1]
    return ring, drive, elastic


def _torques_with_a_mode_off_s(zeta: float):
    """The detailed crane's structure modes plus one with φ(s) = 0, J_drive = 2e6 kg·m²,
    damping ratio ``zeta``: the method's quantities, the modes, and per listed t_B the
    integrated (ring, drive, elastic-only) torques (`_integrated_torques`)."""
    crane = DetailedCrane()
    modes = crane.structure_modes(3)
    modes.insert(2, {"omega_rad_s": 5.0, "phi_s": 0.0, "gamma": 900.0})
    data = crane_data(crane, modes)
    data["masses"]["drive_inertia_kg_m2"] = 2.0e6
    data["analysis"]["damping_ratio"] = zeta
    case, = cases_of(data)
    result, = evaluate(nm, data)
    q = result.quantities
    j_s = nm.turned_inertia_kg_m2(case.crane, crane.radius_m)
    window = q["simulated_duration_s"]
    per_coast = {t_b: _integrated_torques(modes, crane.load_kg, crane.rope_length_m,
                                          crane.radius_m, j_s, 2.0e6, t_b, window, zeta)
                 for t_b in COAST_TIMES_S}
    return q, crane, modes, j_s, window, per_coast


def test_ring_and_drive_torque_against_an_integration_with_a_mode_that_does_not_move_s():
    """Structure modes of the detailed crane plus one with φ(s) = 0 (it still loads the
    ring through Γ): the method's largest |T_ring| and |T_ring + J_drive·φ̈| at their own
    t_B against the integration of the modal equations, and each the largest over the
    listed t_B."""
    q, crane, modes, j_s, window, per_coast = _torques_with_a_mode_off_s(0.0)
    ring, _drive, _ = per_coast[q["coast_time_ring_torque_s"]]
    assert abs(q["slewing_ring_torque_nm"]) == pytest.approx(ring, rel=1e-6)
    assert abs(q["slewing_ring_torque_nm"]) == pytest.approx(
        max(v[0] for v in per_coast.values()), rel=1e-6)
    assert abs(q["drive_torque_nm"]) == pytest.approx(
        per_coast[q["coast_time_drive_torque_s"]][1], rel=1e-6)
    assert abs(q["drive_torque_nm"]) == pytest.approx(
        max(v[1] for v in per_coast.values()), rel=1e-6)
    # the mode with φ(s) = 0 matters: without its Γ the torque differs
    without = _integrated_torques([m for m in modes if m["phi_s"] != 0], crane.load_kg,
                                  crane.rope_length_m, crane.radius_m, j_s, 2.0e6,
                                  q["coast_time_ring_torque_s"], window)
    assert abs(without[0] - ring) > 1e-3 * ring


def test_damped_ring_and_drive_torque_are_the_rate_of_angular_momentum():
    """With ζ = 5 % on every coupled mode (classical damping), the method's largest
    |T_ring| and |T_ring + J_drive·φ̈| equal the rate of the angular momentum of the turned
    parts and the load taken from the accelerations of an integration with the damping
    matrix (`_integrated_torques`), at their own t_B and as the largest over the listed
    t_B; the elastic forces alone (the torque before the damping forces were added) miss
    by more than the integration's resolution. A mode with φ(s) = 0 included."""
    q, *_, per_coast = _torques_with_a_mode_off_s(0.05)
    ring = abs(q["slewing_ring_torque_nm"])
    assert ring == pytest.approx(per_coast[q["coast_time_ring_torque_s"]][0], rel=1e-6)
    assert ring == pytest.approx(max(v[0] for v in per_coast.values()), rel=1e-6)
    assert abs(q["drive_torque_nm"]) == pytest.approx(
        per_coast[q["coast_time_drive_torque_s"]][1], rel=1e-6)
    assert abs(q["drive_torque_nm"]) == pytest.approx(
        max(v[1] for v in per_coast.values()), rel=1e-6)
    elastic = max(v[2] for v in per_coast.values())
    assert abs(elastic - ring) > 1e-4 * ring  # the damping forces count here
