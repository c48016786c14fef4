"""The input model: required fields, unknown fields, physical checks with their limits."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from loadcheck import GRAVITY_M_S2
from loadcheck.crane import PAPER_COAST_TIMES_S, CraneDefinition


def test_example_crane_is_valid(example_data):
    crane = CraneDefinition.model_validate(example_data)
    assert len(crane.drives) == 7
    assert crane.crane.type == "top_slewing"
    for configuration in crane.configurations:
        limit = math.sqrt(GRAVITY_M_S2 / configuration.rope_length_m)
        assert configuration.omega1_rad_s < limit < configuration.omega2_rad_s


def test_example_uses_the_papers_drive_settings(example_data):
    table_1 = {(0.0105, 0.0015), (0.0105, 0.0021), (0.0105, 0.0026), (0.021, 0.0021),
               (0.021, 0.003), (0.0315, 0.00263), (0.042, 0.0028)}
    crane = CraneDefinition.model_validate(example_data)
    assert {(d.speed_rad_s, d.acceleration_rad_s2) for d in crane.drives} == table_1
    assert sorted(c.rope_length_m for c in crane.configurations) == [
        0.7, 0.7, 5, 5, 10, 10, 10, 46]


def test_descriptive_fields_are_optional(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)
    assert crane.crane.identifier is None and crane.crane.prepared_by is None


def test_defaults_follow_the_paper(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)
    assert tuple(crane.analysis.coast_times_s) == PAPER_COAST_TIMES_S
    assert len(PAPER_COAST_TIMES_S) == 11
    assert crane.analysis.duration_s == 60
    assert crane.analysis.damping_ratio == 0
    assert crane.drives[0].profile == "rectangular"


def _errors(data) -> dict[tuple, str]:
    with pytest.raises(ValidationError) as info:
        CraneDefinition.model_validate(data)
    return {tuple(e["loc"]): e["msg"] for e in info.value.errors()}


def test_unknown_field_is_an_error(two_mass_data):
    two_mass_data["masses"]["items"][0]["mas_kg"] = 5.0
    errors = _errors(two_mass_data)
    assert ("masses", "items", 0, "mas_kg") in errors


@pytest.mark.parametrize(
    ("block", "field", "value"),
    [
        (("masses", "items", 0), "mass_kg", -1.0),
        (("configurations", 0), "rope_length_m", 0.0),
        (("configurations", 0), "load_kg", 0.0),
        (("drives", 0), "acceleration_rad_s2", 0.0),
        (("drives", 0), "speed_rad_s", -0.1),
        (("analysis",), "duration_s", 0.0),
        (("analysis",), "damping_ratio", 0.6),
        (("design",), "phi5_assumed", 0.9),
    ],
)
def test_physical_limits(two_mass_data, block, field, value):
    target = two_mass_data
    for key in block:
        target = target.setdefault(key, {}) if isinstance(key, str) else target[key]
    target[field] = value
    assert (*block, field) in _errors(two_mass_data)


def test_negative_coast_time_is_an_error(two_mass_data):
    two_mass_data["analysis"] = {"coast_times_s": [0.0, -2.0]}
    assert ("analysis", "coast_times_s", 1) in _errors(two_mass_data)


def test_omega2_below_pendulum_frequency_names_value_and_limit(two_mass_data):
    two_mass_data["configurations"][0]["omega2_rad_s"] = 0.95  # √(9.81/10) = 0.9905
    errors = _errors(two_mass_data)
    message = errors[("configurations", 0, "omega2_rad_s")]
    assert "0.95" in message and "0.990454" in message


def test_omega1_above_pendulum_frequency_is_an_error(two_mass_data):
    two_mass_data["configurations"][0]["omega1_rad_s"] = 1.2
    assert ("configurations", 0, "omega1_rad_s") in _errors(two_mass_data)


def test_all_errors_at_once(two_mass_data):
    two_mass_data["masses"]["items"][1]["mass_kg"] = -3
    two_mass_data["drives"][0]["speeed_rad_s"] = 1
    two_mass_data["configurations"][0]["omega2_rad_s"] = 0.5
    errors = _errors(two_mass_data)
    assert len(errors) == 3


def test_jerk_limited_needs_a_jerk_time_that_fits(two_mass_data):
    drive = two_mass_data["drives"][0]  # t_a = 0.02 / 0.004 = 5 s
    drive["profile"] = "jerk_limited"
    assert ("drives", 0) in _errors(two_mass_data)
    drive["jerk_time_s"] = 3.0
    assert "2.5 s" in _errors(two_mass_data)[("drives", 0)]
    drive["jerk_time_s"] = 1.0
    crane = CraneDefinition.model_validate(two_mass_data)
    assert crane.drives[0].acceleration_time_s == pytest.approx(5.0)


def test_duplicate_names_are_errors_at_their_list(two_mass_data):
    two_mass_data["drives"].append(dict(two_mass_data["drives"][0]))
    two_mass_data["masses"]["items"].append(dict(two_mass_data["masses"]["items"][0]))
    errors = _errors(two_mass_data)
    assert "drive name 'slow' is used twice" in errors[("drives",)]
    assert "mass item name 'jib' is used twice" in errors[("masses", "items")]


def test_structure_inertia(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)
    assert crane.structure_inertia_kg_m2 == pytest.approx(
        10000 * 30**2 + 20000 * 10**2 + 50000)


def test_json_round_trip(example_data):
    crane = CraneDefinition.model_validate(example_data)
    again = CraneDefinition.model_validate_json(crane.model_dump_json())
    assert again == crane


def test_schema_has_units_in_field_names():
    schema = CraneDefinition.model_json_schema()
    fields = schema["$defs"]["Configuration"]["properties"]
    assert {"load_kg", "radius_m", "rope_length_m", "omega1_rad_s", "omega2_rad_s"} <= set(fields)
    assert schema["properties"]["schema_version"]["const"] == "1"


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_nan_and_infinity_are_refused(two_mass_data, value):
    two_mass_data["masses"]["items"][0]["radius_m"] = value
    two_mass_data["configurations"][0]["load_kg"] = value
    errors = _errors(two_mass_data)
    assert ("masses", "items", 0, "radius_m") in errors
    assert ("configurations", 0, "load_kg") in errors


def test_true_is_not_a_number(two_mass_data):
    two_mass_data["masses"]["items"][0]["mass_kg"] = True
    assert ("masses", "items", 0, "mass_kg") in _errors(two_mass_data)


def test_jerk_time_without_jerk_limited_profile_is_an_error(two_mass_data):
    two_mass_data["drives"][0]["jerk_time_s"] = 1.0
    assert "only used with profile 'jerk_limited'" in _errors(two_mass_data)[("drives", 0)]


@pytest.mark.parametrize(
    ("path", "value"),
    [(("analysis", "duration_s"), 1e9), (("analysis", "coast_times_s"), [0.0, 1e12]),
     (("drives", 0, "acceleration_rad_s2"), 1e-300),
     (("configurations", 0, "omega2_rad_s"), 1e4)],
)
def test_time_scales_that_cannot_be_a_slewing_cycle_are_refused(two_mass_data, path, value):
    target = two_mass_data
    for key in path[:-1]:
        target = target.setdefault(key, {}) if isinstance(key, str) else target[key]
    target[path[-1]] = value
    errors = _errors(two_mass_data)
    assert any(loc[: len(path) - 1] == path[:-1] for loc in errors), errors
