"""Rigid-body slewing kinetics against a hand calculation of a two-mass crane."""

from __future__ import annotations

import pytest

from loadcheck.crane import CraneDefinition
from loadcheck.rigid_body import HOIST_LOAD, AppliedFactor, rigid_body_loads


def _loads(data, structure=1.5, load=1.8, centrifugal=1.0):
    crane = CraneDefinition.model_validate(data)
    return rigid_body_loads(
        crane, crane.configurations[0], crane.drives[0],
        structure_inertia=AppliedFactor("phi_s", structure),
        load_inertia=AppliedFactor("phi_p", load),
        centrifugal=AppliedFactor("phi_c", centrifugal),
        source_document="test", inertia_clause="inertia", centrifugal_clause="centrifugal",
    )


def _force(loads, item, kind):
    (force,) = [f for f in loads.forces if f.item == item and f.kind == kind]
    return force


def test_hand_calculation(two_mass_data):
    # ω = 0.02 rad/s, ω̇ = 0.004 rad/s²; jib 10 t at 30 m, counterweight 20 t at −10 m,
    # J_drive = 50 000 kg·m², load 2 t at 40 m.
    loads = _loads(two_mass_data)
    jib = _force(loads, "jib", "inertia")
    assert jib.rigid_body_n == pytest.approx(10000 * 30 * 0.004)  # 1200 N
    assert jib.design_n == pytest.approx(1.5 * 1200)
    cw = _force(loads, "counterweight", "inertia")
    assert cw.rigid_body_n == pytest.approx(-800.0)  # opposite sense on the counter-jib
    load = _force(loads, HOIST_LOAD, "inertia")
    assert load.rigid_body_n == pytest.approx(2000 * 40 * 0.004)  # 320 N
    assert load.design_n == pytest.approx(1.8 * 320)
    assert load.factor_name == "phi_p"
    assert _force(loads, "jib", "centrifugal").rigid_body_n == pytest.approx(10000 * 30 * 4e-4)
    assert _force(loads, "counterweight", "centrifugal").rigid_body_n == pytest.approx(-80.0)
    assert _force(loads, HOIST_LOAD, "centrifugal").rigid_body_n == pytest.approx(32.0)
    # Torque: ω̇·(9e6 + 2e6 + 5e4 + 3.2e6) = 0.004 · 14.25e6 = 57 000 N·m
    assert loads.torque_rigid.value == pytest.approx(57000.0)
    assert loads.torque_design.value == pytest.approx(0.004 * (1.5 * 11.05e6 + 1.8 * 3.2e6))
    assert loads.torque_rigid.unit == "N·m"


def test_centrifugal_factor_applies_only_to_centrifugal_forces(two_mass_data):
    loads = _loads(two_mass_data, centrifugal=1.0)
    for force in loads.forces:
        if force.kind == "centrifugal":
            assert force.factor == 1.0 and force.design_n == force.rigid_body_n


def test_every_item_and_the_load_get_both_forces(two_mass_data):
    loads = _loads(two_mass_data)
    assert len(loads.forces) == 2 * (len(two_mass_data["masses"]["items"]) + 1)
    assert loads.quantities["acceleration_time_s"].value == pytest.approx(5.0)
    assert loads.quantities["tangential_acceleration_m_s2"].value == pytest.approx(0.16)
