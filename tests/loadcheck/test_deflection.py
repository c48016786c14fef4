"""The quasi-static boom-tip deflection Φ·x2,m every method reports."""

from __future__ import annotations

import json

import pytest

from loadcheck import GRAVITY_M_S2, engine
from loadcheck.crane import CraneDefinition
from loadcheck.deflection import boom_tip_deflection, static_boom_tip_deflection_m
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.json_reader import parse_json
from loadcheck.rigid_body import AppliedFactor


def test_static_deflection_by_hand(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)
    configuration, drive = crane.configurations[0], crane.drives[0]
    m1, rope, w1, w2 = 2000.0, 10.0, 0.9, 2.0
    k1 = m1 * GRAVITY_M_S2 / rope
    a1, a2 = k1 - m1 * w1**2, k1 - m1 * w2**2
    m2 = -(k1**2) * m1 / (a1 * a2)
    k2 = -k1 * m1**2 * w1**2 * w2**2 / (a1 * a2)
    expected = -(m1 + m2) * 40.0 * 0.004 / k2
    assert static_boom_tip_deflection_m(configuration, drive) == pytest.approx(expected, 1e-12)
    quantities = boom_tip_deflection(configuration, drive, AppliedFactor("phi", 1.5))
    assert quantities["boom_tip_deflection_m"].value == pytest.approx(1.5 * expected, 1e-12)
    assert quantities["boom_tip_deflection_m"].unit == "m"


def test_every_method_reports_it_with_its_own_structure_factor(example_data):
    summary = engine.run(parse_json(json.dumps(example_data).encode(), "x.json"),
                         load_plugins())
    structure_factor = {"iso8686-3:2018": "phi5_inertia", "iso8686-1:2012": "phi5_inertia",
                        "fem1001:1998": "psi_structure", "stoelzner2020": "phi5_structure"}
    for method, factor in structure_factor.items():
        for record in summary.for_method(method):
            x2_static = record.quantities["x2_static_m"].value
            assert x2_static < 0
            assert record.quantities["boom_tip_deflection_m"].value == pytest.approx(
                record.factors[factor].value * x2_static, rel=1e-12)
    # the same x2,m for one case whatever the method
    first = {r.method: r.quantities["x2_static_m"].value for r in summary.results
             if (r.configuration, r.drive) == (summary.results[0].configuration,
                                               summary.results[0].drive)}
    assert max(first.values()) == pytest.approx(min(first.values()), rel=1e-12)
