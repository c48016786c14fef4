"""``stoelzner2020-nmode`` with its high coupled modes by their static response: every
factor and torque within the reported bound of the same cases solved on all modes, the
frozen modes said in the quantities and a warning; the default (torques only) too."""

from __future__ import annotations

import numpy as np
import pytest
from loadcheck.plugins import stoelzner2020_nmode as nm

from loadcheck.configurations import configurations_of
from loadcheck.descriptors import Case
from loadcheck.testing import results_by_case
from loadcheck.validation import validate_crane


def crane_data(profile: str, search: str) -> dict:
    """Two configurations with 5 structure modes up to about 60 rad/s, small high
    participations (frozen where the bound allows), one drive."""
    rng = np.random.default_rng(11)
    configurations = []
    for i in range(2):
        radius = float(rng.uniform(20.0, 60.0))
        omega = np.sort(np.r_[2.5, rng.uniform(8.0, 60.0, 4)])
        phi = rng.choice([-1.0, 1.0], 5) / np.sqrt(rng.uniform(1e4, 4e4, 5))
        gamma = np.r_[0.9, np.full(4, 0.02)] * radius / phi
        configurations.append({
            "name": f"C{i}", "load_kg": float(rng.uniform(2e3, 8e3)), "radius_m": radius,
            "rope_length_m": float(rng.uniform(3.0, 30.0)),
            "structure_modes": [{"omega_rad_s": float(w), "phi_s": float(p), "gamma": float(g)}
                                for w, p, g in zip(omega, phi, gamma, strict=True)]})
    drive = {"name": "D", "speed_rad_s": 0.02, "acceleration_rad_s2": 0.004}
    if profile == "jerk_limited":
        drive.update(profile="jerk_limited", jerk_time_s=1.5)
    return {
        "schema_version": "1",
        "crane": {"manufacturer": "Test", "model": "quasi-static", "type": "top_slewing"},
        "masses": {"items": [{"name": "jib", "mass_kg": 2e4, "radius_m": 30.0}],
                   "drive_inertia_kg_m2": 5e3},
        "drives": [drive],
        "configurations": configurations,
        "analysis": {"coast_times_s": [0.0, 3.0, 6.0], "duration_s": 30.0,
                     "coast_time_search": search},
        "design": {"phi5_assumed": 1.5},
    }


def evaluate(data: dict):
    crane = validate_crane(data, "crane.json")
    cases = [Case(crane, c, d) for c in configurations_of(crane) for d in crane.drives]
    return results_by_case(nm.evaluate_cases(cases), cases)


@pytest.mark.parametrize(("profile", "search"), [("jerk_limited", "discrete"),
                                                 ("jerk_limited", "continuous"),
                                                 ("rectangular", "discrete")])
def test_frozen_modes_within_their_bound(monkeypatch, profile: str, search: str) -> None:
    data = crane_data(profile, search)
    monkeypatch.setattr(nm, "QUASI_STATIC_TOLERANCE", -1.0)  # nothing frozen
    whole = evaluate(data)
    monkeypatch.setattr(nm, "QUASI_STATIC_TOLERANCE", 1e-2)  # freeze more than by default
    monkeypatch.setattr(nm, "QUASI_STATIC_SEARCHES", frozenset(nm.SPLIT_OUTPUTS))
    kept = evaluate(data)
    frozen_any = False
    for a, b in zip(whole, kept, strict=True):
        q = b.quantities
        assert a.quantities["quasi_static_modes_structure"] == 0
        t_rig = ((nm.turned_inertia_kg_m2(b.case.crane, b.case.configuration.radius_m)
                  + b.case.configuration.load_kg * b.case.configuration.radius_m**2)
                 * b.case.drive.largest_acceleration_rad_s2)
        for factor, bound in (("phi5_structure", "quasi_static_bound_phi5_structure"),
                              ("phi5_load_peak", "quasi_static_bound_phi5_load_peak")):
            assert abs(b.factors[factor] - a.factors[factor]) <= q[bound] * (1 + 1e-6) + 1e-9
            assert q[bound] <= 1e-2
        for torque in ("slewing_ring_torque_nm", "drive_torque_nm"):
            change = abs(abs(b.quantities[torque]) - abs(a.quantities[torque])) / t_rig
            assert change <= q["quasi_static_bound_ring_torque"] * (1 + 1e-6) + 1e-9
        counts = [q[f"quasi_static_modes_{s}"] for s in ("structure", "load_peak",
                                                          "ring_torque")]
        if any(counts):
            frozen_any = True
            assert any("entered quasi-statically" in w for w in b.warnings)
        else:
            assert not any("entered quasi-statically" in w for w in b.warnings)
    if profile == "jerk_limited":
        assert frozen_any  # the check is not vacuous


def test_default_freezes_only_the_torque_searches_within_1e_4() -> None:
    for result in evaluate(crane_data("jerk_limited", "discrete")):
        q = result.quantities
        assert q["quasi_static_modes_structure"] == 0
        assert q["quasi_static_modes_load_peak"] == 0
        assert q["quasi_static_bound_ring_torque"] <= nm.QUASI_STATIC_TOLERANCE


def test_window_is_the_coast_time_sweeps() -> None:
    """The searches on kept modes use the window the coast-time sweep would (its rule)."""
    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.structure_modes import STRUCTURE, NModeModel, StructureModes
    from loadcheck.dynamics.sweep import coast_time_sweeps
    from loadcheck.dynamics.vibration_model import rope_stiffness

    data = crane_data("jerk_limited", "discrete")
    data["analysis"]["duration_s"] = 10.0  # too short: lengthened
    data["drives"][0]["deceleration_rad_s2"] = 0.002
    crane = validate_crane(data, "crane.json")
    cases = [Case(crane, c, d) for c in configurations_of(crane) for d in crane.drives]
    given = [c.configuration.structure_modes for c in cases]
    m1 = np.array([c.configuration.load_kg for c in cases])
    length = np.array([c.configuration.rope_length_m for c in cases])
    model = NModeModel(m1, rope_stiffness(m1, length),
                       np.array([c.configuration.radius_m for c in cases]),
                       StructureModes([[m.omega_rad_s for m in g] for g in given],
                                      [[m.phi_s for m in g] for g in given],
                                      [[m.gamma for m in g] for g in given]))
    mass, stiffness, load = model.matrices()
    slowest = modal_system(mass, stiffness).natural_frequencies_rad_s[:, 0]
    window, extended = nm._window(cases, slowest)
    sweeps = coast_time_sweeps([c.drive for c in cases], [c.crane.analysis for c in cases],
                               mass, stiffness, load, slowest, STRUCTURE)
    np.testing.assert_allclose(window, sweeps.window_s, rtol=1e-15)
    assert np.all(extended == sweeps.window_extended) and np.all(extended)
