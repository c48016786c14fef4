"""The ISO 8686 rigid-body methods as the built-in plugin registers them."""

from __future__ import annotations

import pytest

from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import Case
from loadcheck.plugin_manager import load_plugins


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def _case(data, options=None):
    crane = CraneDefinition.model_validate(data)
    return Case(crane, crane.configurations[0], crane.drives[0], options or {})


def test_both_editions_registered_with_their_data(registry):
    iso3 = registry.methods["iso8686-3:2018"]
    assert iso3.descriptor.standard == "ISO 8686-3" and iso3.origin.name == "rigid_body"
    assert registry.methods["iso8686-1:2012"].descriptor.edition == "2012"


def test_iso8686_3_uses_phi5_1_5_on_inertia_and_1_on_centrifugal(registry, two_mass_data):
    result = registry.methods["iso8686-3:2018"].descriptor.evaluate(_case(two_mass_data))
    assert result.factors["phi5_inertia"].value == 1.5
    assert result.factors["phi5_centrifugal"].value == 1.0
    assert result.factors["phi5_inertia"].checked_against_licensed_text is False
    assert result.factors["phi5_inertia"].source_document == "ISO 8686-3:2018"
    load = [f for f in result.forces if f.item == "hoist load" and f.kind == "inertia"][0]
    assert load.design_n == pytest.approx(1.5 * 2000 * 40 * 0.004)
    jib_c = [f for f in result.forces if f.item == "jib" and f.kind == "centrifugal"][0]
    assert jib_c.design_n == pytest.approx(10000 * 30 * 0.02**2)
    assert result.slewing_torque_design_nm.value == pytest.approx(1.5 * 57000.0)
    assert result.clauses and result.governing_factors == ["phi5_inertia"]


def test_iso8686_1_takes_phi5_from_the_design(registry, two_mass_data):
    two_mass_data["design"]["phi5_assumed"] = 1.7
    result = registry.methods["iso8686-1:2012"].descriptor.evaluate(_case(two_mass_data))
    assert result.factors["phi5_inertia"].value == 1.7
    assert "design.phi5_assumed" in result.factors["phi5_inertia"].description


def test_iso8686_1_method_option_wins(registry, two_mass_data):
    case = _case(two_mass_data, {"phi5": 1.2})
    result = registry.methods["iso8686-1:2012"].descriptor.evaluate(case)
    assert result.factors["phi5_inertia"].value == 1.2
    assert "method option" in result.factors["phi5_inertia"].description


def test_iso8686_1_refuses_phi5_outside_1_to_2(registry, two_mass_data):
    two_mass_data["design"]["phi5_assumed"] = 2.5
    with pytest.raises(ValueError, match=r"outside the range 1…2"):
        registry.methods["iso8686-1:2012"].descriptor.evaluate(_case(two_mass_data))


@pytest.mark.parametrize(("value", "message"), [
    ("abc", "must be a number, found 'abc'"), (True, "must be a number, found True"),
    (2.5, "Φ5 = 2.5 lies outside the range 1…2")])
def test_iso8686_1_option_values_are_input_errors(two_mass_data, value, message):
    import json

    from loadcheck import engine
    from loadcheck.errors import InputError
    from loadcheck.readers.json_reader import parse_json

    two_mass_data["method_options"] = {"iso8686-1:2012": {"phi5": value}}
    loaded = parse_json(json.dumps(two_mass_data).encode(), "c.json")
    with pytest.raises(InputError) as info:
        engine.run(loaded, load_plugins())
    (problem,) = info.value.problems
    assert problem.location == "JSON method_options.iso8686-1:2012.phi5"
    assert message in problem.message


def test_iso8686_1_says_when_its_verdict_passes_by_construction(registry, two_mass_data):
    method = registry.methods["iso8686-1:2012"].descriptor
    (warning,) = method.evaluate(_case(two_mass_data)).warnings
    assert "passes by construction" in warning
    assert method.evaluate(_case(two_mass_data, {"phi5": 1.2})).warnings == []
    assert registry.methods["iso8686-3:2018"].descriptor.evaluate(
        _case(two_mass_data)).warnings == []
