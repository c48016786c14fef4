"""Validation errors as sentences with their JSON paths."""

from __future__ import annotations

import pytest

from loadcheck.errors import InputError
from loadcheck.validation import json_path, validate_crane


def test_json_path():
    assert json_path(("masses", "items", 1, "mass_kg")) == "masses.items[1].mass_kg"
    assert json_path(()) == ""


def test_unknown_field_without_a_close_match_lists_the_allowed(two_mass_data):
    two_mass_data["design"]["zzz"] = 1
    with pytest.raises(InputError) as info:
        validate_crane(two_mass_data, "f.json")
    (problem,) = info.value.problems
    assert problem.location == "design.zzz"
    assert "allowed: phi5_assumed, drive_torque_limit_nm" in problem.message


def test_wrong_type_says_what_was_found(two_mass_data):
    two_mass_data["configurations"][0]["load_kg"] = "twelve"
    with pytest.raises(InputError) as info:
        validate_crane(two_mass_data, "f.json")
    (problem,) = info.value.problems
    assert problem.location == "configurations[0].load_kg"
    assert "must be a valid number" in problem.message and "'twelve'" in problem.message
