"""Inputs with their provenance: flattening the crane, compact sources per row."""

from __future__ import annotations

from loadcheck.report.sections.inputs import DEFAULT, flatten, input_value, row_source


def test_flatten_walks_the_crane_in_model_order():
    data = {"crane": {"model": "X"}, "masses": {"items": [{"name": "jib", "mass_kg": 1.0}],
                                                "drive_inertia_kg_m2": 2.0},
            "analysis": {"coast_times_s": [0.0, 2.0]}}
    assert flatten(data) == [
        ("crane.model", "X"),
        ("masses.items[0].name", "jib"),
        ("masses.items[0].mass_kg", 1.0),
        ("masses.drive_inertia_kg_m2", 2.0),
        ("analysis.coast_times_s", [0.0, 2.0]),
    ]


def test_input_values_keep_their_precision():
    assert input_value(0.0105) == "0.0105"
    assert input_value(12000.0) == "12000"
    assert input_value(-18.0) == "\u221218"
    assert input_value([0.0, 2.5]) == "0, 2.5"
    assert input_value(None) == "–"
    assert input_value(True) == "yes"


def test_a_workbook_row_becomes_a_cell_range():
    locations = {f"drives[0].{f}": f"'Drives'!{c}5"
                 for f, c in (("name", "B"), ("speed_rad_s", "C"), ("profile", "E"))}
    paths = list(locations)
    assert row_source(locations, paths) == "'Drives'!B5:E5"


def test_a_json_row_becomes_its_path():
    locations = {f"drives[3].{f}": f"JSON drives[3].{f}" for f in ("name", "speed_rad_s")}
    assert row_source(locations, list(locations)) == "JSON drives[3].*"


def test_defaults_and_mixed_sources_are_said():
    assert row_source({}, ["drives[0].name"]) == DEFAULT
    locations = {"drives[0].name": "'Drives'!B5"}
    assert row_source(locations, ["drives[0].name", "drives[0].profile"]) == \
        "'Drives'!B5 (rest default)"
    mixed = {"a[0].x": "'One'!B5", "a[0].y": "'Two'!C9"}
    assert row_source(mixed, ["a[0].x", "a[0].y"]) == "'One'!B5; 'Two'!C9"
