"""The proof judges loads: governing cases by load effect, the static basis, the verdict.

Hand checks on the two-mass crane of tests/conftest.py (jib 10 t at 30 m, counterweight
20 t at −10 m, J_drive = 50 000 kg·m², hoist load 2 t at 40 m, ω = 0.02 rad/s,
ω̇ = 0.004 rad/s²) and brute force over a summary of the example crane.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from loadcheck import engine, hookimpl
from loadcheck.cli import main
from loadcheck.descriptors import Column, MethodDescriptor, MethodResult
from loadcheck.load_effects import TIE_TOLERANCE, largest_magnitude, root_moments
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.json_reader import parse_json
from loadcheck.testing import example_input, run_summary

COLUMN = Column("1", "a test factor", source_document="test source", clause="§1")
J_STRUCTURE = 10000 * 30**2 + 20000 * 10**2 + 50000.0  # 11.05e6 kg·m²
J_LOAD = 2000 * 40**2  # 3.2e6 kg·m²


def _method(structure: float, load: float) -> MethodDescriptor:
    def evaluate(cases):
        return [MethodResult(c, factors={"phi_s": structure, "phi_p": load, "phi_c": 1.0})
                for c in cases]

    return MethodDescriptor(
        id="hand:1", standard="H", edition="1", title="hand check", clauses=("§1",),
        evaluate=evaluate, source_document="test source",
        factors={"phi_s": COLUMN, "phi_p": COLUMN, "phi_c": COLUMN},
        roles={"structure_inertia": "phi_s", "load_inertia": "phi_p", "centrifugal": "phi_c"},
        checked=("phi_s", "phi_p"))


class _Plugin:
    def __init__(self, descriptor):
        self.descriptor = descriptor

    @hookimpl
    def loadcheck_register_methods(self, register):
        register(self.descriptor)


def _summary(data, structure=1.5, load=1.8):
    registry = load_plugins(extra_plugins=[("hand", _Plugin(_method(structure, load)))])
    return engine.run(parse_json(json.dumps(data).encode(), "x.json"), registry, ["hand:1"])


def _verdict(results, check_start: str):
    (verdict,) = [v for v in results.verdicts if v.check.startswith(check_start)]
    return verdict


# ------------------------------------------------------------------- acceleration basis


def test_jerk_limited_rigid_torque_uses_the_plateau(two_mass_data):
    """t_a = 5 s, t_j = 2 s: a_max = 0.02/(5 − 2) = 0.006667 rad/s², not ω̇ = 0.004."""
    two_mass_data["drives"][0].update(profile="jerk_limited", jerk_time_s=2.0)
    summary = _summary(two_mass_data)
    rigid = summary.rigid_body.quantities.values
    a_max = 0.02 / (5.0 - 2.0)
    assert rigid["slewing_acceleration_max_rad_s2"][0] == pytest.approx(a_max, rel=1e-12)
    assert rigid["slewing_torque_rigid_nm"][0] == pytest.approx(
        a_max * (J_STRUCTURE + J_LOAD), rel=1e-12)  # 95.0 kN·m against 57.0 at ω̇
    assert summary.rigid_body.inertia_n[0][0] == pytest.approx(10000 * 30 * a_max, rel=1e-12)
    results = summary.method_results("hand:1")
    design = results.table.values["slewing_torque_design_nm"][0]
    assert design == pytest.approx(a_max * (1.5 * J_STRUCTURE + 1.8 * J_LOAD), rel=1e-12)


def test_the_drives_a_max_is_the_profiles_largest_acceleration():
    from loadcheck.crane import Drive
    from loadcheck.dynamics.profiles import largest_acceleration

    for profile, jerk in (("rectangular", None), ("jerk_limited", 0.5), ("jerk_limited", 2.5)):
        d = Drive(name="d", speed_rad_s=0.02, acceleration_rad_s2=0.004, profile=profile,
                  jerk_time_s=jerk)
        assert d.largest_acceleration_rad_s2 == pytest.approx(
            float(largest_acceleration(profile, 0.02, 0.004, jerk)[0]), rel=1e-15)


@pytest.mark.parametrize(("basis", "a_basis"), [
    ("stated_mean", 0.004),
    ("profile_max", 0.02 / 3.0),
    ("drive_torque_limit", 60000.0 / (J_STRUCTURE + J_LOAD)),
])
def test_checked_factor_is_relative_to_the_static_basis(two_mass_data, basis, a_basis):
    """checked = max(|Φ|, 1)·a_max/a_basis; utilisation η = checked / Φ5 assumed."""
    two_mass_data["drives"][0].update(profile="jerk_limited", jerk_time_s=2.0)
    two_mass_data["design"].update(proof_method="hand:1", static_acceleration_basis=basis,
                                   drive_torque_limit_nm=60000.0)
    results = _summary(two_mass_data).method_results("hand:1")
    a_max = 0.02 / 3.0
    checked_s = 1.5 * a_max / a_basis
    checked_p = 1.8 * a_max / a_basis
    values = results.table.values
    assert values["phi_s_checked"][0] == pytest.approx(checked_s, rel=1e-12)
    assert values["phi_p_checked"][0] == pytest.approx(checked_p, rel=1e-12)
    verdict = _verdict(results, "phi5_assumed ≥ phi_p_checked")
    assert verdict.utilisation[0] == pytest.approx(checked_p / 1.5, rel=1e-12)
    assert verdict.status[0] == ("pass" if checked_p <= 1.5 else "fail")
    # the torque check: design torque against Φ5 × the rigid torque on the basis
    torque = _verdict(results, "design slewing torque")
    design = a_max * (1.5 * J_STRUCTURE + 1.8 * J_LOAD)
    assert torque.utilisation[0] == pytest.approx(
        design / (1.5 * a_basis * (J_STRUCTURE + J_LOAD)), rel=1e-12)


def test_rectangular_on_stated_mean_is_the_papers_case(two_mass_data):
    two_mass_data["design"].update(proof_method="hand:1",
                                   static_acceleration_basis="stated_mean")
    values = _summary(two_mass_data).method_results("hand:1").table.values
    assert values["phi_s_checked"][0] == 1.5 and values["phi_p_checked"][0] == 1.8


def test_basis_is_required_with_a_proof_method(two_mass_data, write_json, capsys):
    two_mass_data["design"]["proof_method"] = "iso8686-3:2018"
    assert main(["validate", str(write_json(two_mass_data))]) == 2
    err = capsys.readouterr().err
    assert "design" in err and "static_acceleration_basis is required" in err


def test_drive_torque_limit_basis_needs_the_limit(two_mass_data, write_json, capsys):
    two_mass_data["design"].update(proof_method="iso8686-3:2018",
                                   static_acceleration_basis="drive_torque_limit")
    assert main(["validate", str(write_json(two_mass_data))]) == 2
    assert "needs design.drive_torque_limit_nm" in capsys.readouterr().err


# ------------------------------------------------------------------- validity


def test_drive_torque_limit_is_a_validity_flag_not_strength(two_mass_data):
    """Design torque 0.004·(1.5·11.05e6 + 1.8·3.2e6) = 89.34 kN·m above a 60 kN·m drive."""
    two_mass_data["design"]["drive_torque_limit_nm"] = 60000.0
    results = _summary(two_mass_data).method_results("hand:1")
    validity = [v for v in results.verdicts if v.kind == "validity"]
    (flag,) = validity
    design = 0.004 * (1.5 * J_STRUCTURE + 1.8 * J_LOAD)
    assert flag.status == ["fail"] and flag.utilisation[0] == pytest.approx(design / 60000.0)
    assert all(v.kind == "strength" for v in results.verdicts if v is not flag)


def _torque_method(ring_nm: float, drive_nm: float) -> MethodDescriptor:
    """A hand method that gives its own slewing-ring torque and drive torque."""
    base = _method(1.5, 1.8)

    def evaluate(cases):
        return [MethodResult(c, factors={"phi_s": 1.5, "phi_p": 1.8, "phi_c": 1.0},
                             quantities={"slewing_ring_torque_nm": ring_nm,
                                         "drive_torque_nm": drive_nm})
                for c in cases]

    torque = Column("N·m", "a test torque", source_document="test source", clause="§1")
    return MethodDescriptor(
        id="hand:1", standard="H", edition="1", title="hand check", clauses=("§1",),
        evaluate=evaluate, source_document="test source", factors=base.factors,
        roles=base.roles, checked=base.checked,
        quantities={"slewing_ring_torque_nm": torque, "drive_torque_nm": torque})


def test_own_ring_torque_is_checked_without_the_drive_and_own_drive_torque_is_validity(
        two_mass_data):
    """A method's own T_ring against Φ5 assumed × a_basis·(J_s + m1·r²), J_s without
    J_drive: 0.004·(11.05e6 − 50 000 + 3.2e6) = 56.8 kN·m × 1.5; its own drive torque
    (not the design slewing torque of 89.34 kN·m) against the drive's limit."""
    two_mass_data["design"].update(phi5_assumed=1.5, drive_torque_limit_nm=60000.0)
    registry = load_plugins(extra_plugins=[("hand", _Plugin(_torque_method(-70000.0,
                                                                           59000.0)))])
    summary = engine.run(parse_json(json.dumps(two_mass_data).encode(), "x.json"), registry,
                         ["hand:1"])
    results = summary.method_results("hand:1")
    (ring,) = [v for v in results.verdicts if v.subject == "slewing_ring_torque_nm"]
    capacity = 1.5 * 0.004 * (J_STRUCTURE - 50000.0 + J_LOAD)
    assert ring.utilisation[0] == pytest.approx(70000.0 / capacity, rel=1e-12)
    assert ring.status == ["pass"] and ring.kind == "strength"
    assert not [v for v in results.verdicts if v.subject == "slewing_torque_design_nm"]
    (flag,) = [v for v in results.verdicts if v.kind == "validity"]
    assert flag.utilisation[0] == pytest.approx(59000.0 / 60000.0) and flag.status == ["pass"]
    from loadcheck import case_record

    messages = [v.message for v in case_record(summary, "hand:1", 0).verdicts]
    assert any("drive torque is 59.0 kN·m" in m for m in messages)
    assert any("slewing-ring torque is 70.0 kN·m" in m for m in messages)


# ------------------------------------------------------------------- load effects


def test_largest_magnitude_names_ties():
    values = np.array([3.0, -5.0, 5.0 * (1 - TIE_TOLERANCE / 2), 4.0, np.nan])
    effect = largest_magnitude("q", "N", values)
    assert effect.case == 1 and effect.value == -5.0
    assert effect.tied_cases == (1, 2) and effect.tie_count == 2
    assert largest_magnitude("q", "N", np.array([np.nan])) is None


def test_root_moments_by_hand():
    """Jib 1800 N at 30 m and the load 576 N at 40 m; counterweight −1200 N at −10 m."""
    forces = np.array([[1800.0, -1200.0, 576.0]])
    radii = np.array([[30.0, -10.0, 40.0]])
    jib, counter = root_moments(forces, radii)
    assert jib[0] == pytest.approx(1800 * 30 + 576 * 40) and counter[0] == pytest.approx(12000)


@pytest.fixture(scope="module")
def example_summary():
    return run_summary("stoelzner2020", crane=example_input(working_range=False))


def test_load_effects_against_brute_force(example_summary):
    """Every governing case is the case of the largest magnitude of its quantity, found
    here by a plain loop over the summary's rows."""
    results = example_summary.method_results("stoelzner2020")
    rigid = example_summary.rigid_body
    crane = example_summary.crane
    n = example_summary.case_count
    by_name = {e.quantity: e for e in results.load_effects}
    items = rigid.items
    for k, item in enumerate(items):
        for kind, rows in (("tangential", results.design_forces.inertia_n),
                           ("radial", results.design_forces.centrifugal_n)):
            effect = by_name[f"{item}, {kind}"]
            column = [rows[i][k] for i in range(n)]
            best = max(range(n), key=lambda i: (abs(column[i]), -i))
            assert abs(effect.value) == abs(column[best])
            tied = [i for i in range(n) if abs(column[i]) >= abs(column[best]) * (1 - 1e-9)]
            assert effect.case == tied[0] and effect.tie_count == len(tied)
    torque = results.table.values["slewing_torque_design_nm"]
    best = max(range(n), key=lambda i: abs(torque[i]))
    assert by_name["slewing torque"].case == best == results.governing_case
    config_radius = example_summary.configurations.values["radius_m"]
    moments = []
    for i in range(n):
        r = config_radius[example_summary.cases.configuration[i]]
        radius = {m.name: r if m.at_load_radius else m.radius_m for m in crane.masses.items}
        arms = [radius[name] for name in items[:-1]] + [r]
        forces = results.design_forces.inertia_n[i]
        moments.append(sum(f * a for f, a in zip(forces, arms, strict=True) if a > 0))
    best = max(range(n), key=lambda i: moments[i])
    assert by_name["jib-root lateral moment"].case == best
    assert by_name["jib-root lateral moment"].value == pytest.approx(moments[best], rel=1e-12)
    # the hoist load's governing case carries its own t_B and time (the own peak)
    load = by_name["hoist load, tangential"]
    assert load.coast_time_s == results.table.values["coast_time_load_peak_s"][load.case]
    assert load.time_s == results.table.values["t_load_peak_s"][load.case]


def test_constant_factor_ties_are_named_not_resolved(example_data):
    """ISO 8686-3's Φ5 = 1.5 everywhere: the governing case is the largest load, not the
    first case; radial forces of one speed tie over every configuration and say so."""
    summary = run_summary("iso8686-3:2018", crane=example_input(working_range=False))
    results = summary.method_results("iso8686-3:2018")
    torque = results.table.values["slewing_torque_design_nm"]
    by_name = {e.quantity: e for e in results.load_effects}
    assert by_name["slewing torque"].value == max(torque)
    assert by_name["slewing torque"].case != 0
    radial = by_name["counterweight, radial"]
    assert radial.tie_count == len(summary.configuration_names) * sum(
        1 for d in summary.crane.drives
        if math.isclose(d.speed_rad_s, max(x.speed_rad_s for x in summary.crane.drives)))


# ------------------------------------------------------------------- exit codes


@pytest.mark.parametrize(("design", "code"), [
    ({"phi5_assumed": 2.0, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean"}, 0),
    ({"phi5_assumed": 1.6, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean"}, 1),
    ({"phi5_assumed": 2.0, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean", "drive_torque_limit_nm": 60000.0}, 1),
    ({"phi5_assumed": 1.2}, 0),
])
def test_proof_outcome_and_exit_codes(two_mass_data, design, code):
    """holds / fails (1.8 > 1.6) / invalid (holds, but the governing case's drive torque
    exceeds the drive) / comparison (no binding method, even with failing checks)."""
    from loadcheck.cli import exit_code_for

    two_mass_data["design"] = design
    summary = _summary(two_mass_data)
    expected = {0: ("holds", "comparison"), 1: ("fails", "invalid")}[code]
    assert summary.proof_outcome in expected
    if "drive_torque_limit_nm" in design:
        assert summary.proof_outcome == "invalid"
    if "proof_method" not in design:
        assert summary.proof_outcome == "comparison"
    assert exit_code_for(summary) == code


# ------------------------------------------------------------------- trolley, hook block


def test_trolley_at_the_load_radius_and_hook_block_in_m1_by_hand(two_mass_data):
    """A 3 t trolley at the load radius (40 m) and a 0.5 t hook block: the trolley's
    inertia force 3000·40·0.004 = 480 N, J_s = 11.05e6 + 3000·40² = 15.85e6 kg·m²; m1 =
    2500 kg in the rigid-body force, k1 = m1·g/l and FEM's μ = m1/m2 = 2500·40²/15.85e6."""
    from loadcheck.constants import GRAVITY_M_S2

    two_mass_data["masses"]["items"].append(
        {"name": "trolley", "mass_kg": 3000.0, "at_load_radius": True})
    two_mass_data["masses"]["hook_block_mass_kg"] = 500.0
    registry = load_plugins()
    summary = engine.run(parse_json(json.dumps(two_mass_data).encode(), "x.json"), registry,
                         ["iso8686-3:2018", "fem1001:1998", "stoelzner2020"])
    rigid = summary.rigid_body
    trolley = rigid.items.index("trolley")
    assert rigid.inertia_n[0][trolley] == pytest.approx(3000 * 40 * 0.004)
    assert rigid.inertia_n[0][-1] == pytest.approx(2500 * 40 * 0.004)  # payload + hook
    j_s = J_STRUCTURE + 3000 * 40**2
    assert rigid.quantities.values["structure_inertia_kg_m2"][0] == pytest.approx(j_s)
    assert rigid.quantities.values["slewing_torque_rigid_nm"][0] == pytest.approx(
        0.004 * (j_s + 2500 * 40**2))
    assert summary.configurations.values["load_kg"][0] == 2500.0
    fem = summary.method_results("fem1001:1998").table.values
    assert fem["mass_ratio"][0] == pytest.approx(2500 / (j_s / 40**2))
    vm = summary.method_results("stoelzner2020").table.values
    assert vm["rope_stiffness_n_per_m"][0] == pytest.approx(2500 * GRAVITY_M_S2 / 10.0)


def test_an_item_needs_a_radius_or_the_load_radius(two_mass_data, write_json, capsys):
    two_mass_data["masses"]["items"].append({"name": "trolley", "mass_kg": 3000.0})
    two_mass_data["masses"]["items"].append(
        {"name": "both", "mass_kg": 1.0, "radius_m": 3.0, "at_load_radius": True})
    assert main(["validate", str(write_json(two_mass_data))]) == 2
    err = capsys.readouterr().err
    assert "masses.items[2].radius_m" in err and "masses.items[3].radius_m" in err


# ------------------------------------------------------------------- valid as proof


@pytest.mark.parametrize(("design", "unverified", "expected"), [
    ({"phi5_assumed": 2.0, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean"}, False, True),
    ({"phi5_assumed": 2.0, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean"}, True, False),
    ({"phi5_assumed": 2.0, "proof_method": "hand:1",
      "static_acceleration_basis": "stated_mean", "drive_torque_limit_nm": 60000.0},
     False, False),
    ({"phi5_assumed": 2.0}, False, False),
])
def test_valid_as_proof(two_mass_data, design, unverified, expected):
    """True only with a binding method whose normative values are all verified and whose
    governing cases are valid; in the JSON, derived (dropped when a summary is read)."""
    from loadcheck.cli import summary_json
    from loadcheck.results import LoadSummary

    two_mass_data["design"] = design
    method = _method(1.5, 1.8)
    if unverified:
        value = Column("1", "a value from a standard", source_document="test standard",
                       clause="§2", checked_against_licensed_text=False)
        method = MethodDescriptor(
            id=method.id, standard=method.standard, edition=method.edition,
            title=method.title, clauses=method.clauses, evaluate=method.evaluate,
            source_document=method.source_document,
            factors={**method.factors, "phi_c": value}, roles=method.roles,
            checked=method.checked)
    registry = load_plugins(extra_plugins=[("hand", _Plugin(method))])
    summary = engine.run(parse_json(json.dumps(two_mass_data).encode(), "x.json"), registry,
                         ["hand:1"])
    assert summary.valid_as_proof is expected
    text = summary_json(summary)
    assert json.loads(text)["valid_as_proof"] is expected
    assert LoadSummary.model_validate_json(text).valid_as_proof is expected
