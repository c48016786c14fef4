"""The template: byte-for-byte reproducible, drawn from its layout, and complete."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import zipfile

import openpyxl
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from loadcheck.cli import main
from loadcheck.crane import CraneDefinition
from loadcheck.readers.fields import leaf_paths
from loadcheck.readers.layout import builtin_layout
from loadcheck.readers.template_writer import ZIP_DATE, template_bytes
from loadcheck.readers.workbook import read_workbook

from .conftest import EXAMPLE_XLSX, REPO, TEMPLATE

EXAMPLE_JSON = REPO / "templates" / "example-crane.json"


def example_crane() -> CraneDefinition:
    return CraneDefinition.model_validate_json(EXAMPLE_JSON.read_bytes())


def test_the_committed_template_is_what_the_command_writes(tmp_path, capsys):
    out = tmp_path / "crane.xlsx"
    assert main(["template", str(out)]) == 0
    assert out.read_bytes() == TEMPLATE.read_bytes(), (
        "templates/loadcheck-template.xlsx is stale: run `loadcheck template "
        "templates/loadcheck-template.xlsx`")
    assert template_bytes() == TEMPLATE.read_bytes()


def test_the_committed_example_workbook_is_the_example_json_written_as_a_workbook(tmp_path):
    out = tmp_path / "example.xlsx"
    assert main(["template", str(out), "--example"]) == 0
    assert out.read_bytes() == EXAMPLE_XLSX.read_bytes(), (
        "templates/example-crane.xlsx is stale: run `loadcheck template --example "
        "templates/example-crane.xlsx`")
    assert template_bytes(example_crane()) == EXAMPLE_XLSX.read_bytes()


def test_template_from_a_json_definition(tmp_path, two_mass_data, write_json):
    source = write_json(two_mass_data)
    out = tmp_path / "two-mass.xlsx"
    assert main(["template", str(out), "--from", str(source)]) == 0
    assert read_workbook(out).crane == CraneDefinition.model_validate(two_mass_data)


def test_the_output_does_not_depend_on_time_or_hash_seed(tmp_path):
    outputs = []
    for seed in ("1", "2"):
        out = tmp_path / f"t{seed}.xlsx"
        env = dict(os.environ, PYTHONHASHSEED=seed, SOURCE_DATE_EPOCH="")
        subprocess.run([sys.executable, "-m", "loadcheck.cli", "template", str(out)],
                       check=True, env=env, capture_output=True)
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1] == TEMPLATE.read_bytes()


def test_zip_entries_and_document_properties_carry_fixed_dates():
    with zipfile.ZipFile(io.BytesIO(TEMPLATE.read_bytes())) as archive:
        assert {info.date_time for info in archive.infolist()} == {ZIP_DATE}
        core = archive.read("docProps/core.xml").decode("utf-8")
    assert "2024-01-01T00:00:00Z" in core and "<dc:creator>loadcheck</dc:creator>" in core


def test_template_structure():
    wb = openpyxl.load_workbook(TEMPLATE)
    assert wb.sheetnames == ["Instructions", "Crane", "Masses", "Drives", "Configurations",
                             "Modes", "Analysis", "Design", "Working range"]
    assert wb["Instructions"]["C3"].value == "1"
    tables = {name for ws in wb.worksheets for name in ws.tables}
    assert tables == {"MassItems", "Drives", "Configurations", "CoastTimes", "MethodOptions",
                      "LoadChart", "Structure", "Radii", "LoadFractions", "RopeLengths",
                      "RevisionHistory", "Modes", "RangeModes"}
    assert [c.value for c in wb["Modes"][7][1:6]] == [
        "Configuration", "Mode", "Frequency [Hz]", "φs [1/√kg]", "Γ [√kg·m]"]
    assert [c.value for c in wb["Modes"][7][8:13]] == [
        "Radius [m]", "Mode", "Frequency [Hz]", "φs [1/√kg]", "Γ [√kg·m]"]
    assert [c.value for c in wb["Masses"][6][1:5]] == ["Name", "Mass [t]", "Radius [m]",
                                                       "At load radius"]
    assert wb["Masses"]["B3"].value == "Hook block [t]"
    assert wb["Design"]["B6"].value == "Static acceleration basis"
    assert [c.value for c in wb["Drives"][4][1:7]] == [
        "Name", "Speed [rad/s]", "Acceleration [rad/s²]", "Profile", "Jerk time [s]",
        "Character"]
    assert [c.value for c in wb["Configurations"][4][1:7]] == [
        "Name", "Load [t]", "Radius [m]", "Rope length [m]", "ω1 [rad/s]", "ω2 [rad/s]"]
    assert wb["Masses"]["B4"].value == "Drive inertia [t·m²]"
    assert wb["Design"]["B4"].value == "Φ5 assumed [-]"
    # the analysis defaults of the paper are filled in
    assert wb["Analysis"]["C4"].value == 60
    assert [wb["Analysis"].cell(row=r, column=2).value for r in range(9, 20)] == \
        list(range(0, 21, 2))


def test_the_blank_template_and_the_example_show_the_same_units():
    blank, example = openpyxl.load_workbook(TEMPLATE), openpyxl.load_workbook(EXAMPLE_XLSX)
    for sheet, row in [("Masses", 6), ("Drives", 4), ("Configurations", 4), ("Analysis", 8)]:
        assert [c.value for c in blank[sheet][row]] == [c.value for c in example[sheet][row]]


def test_no_prompt_names_a_unit_other_than_its_header():
    """The prompt under 'Mass [t]' once said 'in kg' (the model's description)."""
    wb = openpyxl.load_workbook(TEMPLATE)
    for ws in wb.worksheets:
        for dv in ws.data_validations.dataValidation:
            prompt = dv.prompt or ""
            for unit in (" kg", " rad/s", " N·m", " kg·m²", ", s ", " in s"):
                assert unit not in prompt, (ws.title, str(dv.sqref), prompt)


def _validations(ws) -> dict[str, object]:
    return {str(dv.sqref): dv for dv in ws.data_validations.dataValidation}


def test_drop_downs_for_the_choices_and_checks_for_the_numbers():
    wb = openpyxl.load_workbook(TEMPLATE)
    crane_type = _validations(wb["Crane"])["C6"]
    assert crane_type.type == "list" and crane_type.formula1 == '"top_slewing,bottom_slewing"'
    profile = _validations(wb["Drives"])["E5:E1004"]
    assert profile.type == "list" and profile.formula1 == '"rectangular,jerk_limited"'
    assert _validations(wb["Drives"])["G5:G1004"].formula1 == '"smooth,sudden,backlash"'
    mass = _validations(wb["Masses"])["C7:C1006"]
    assert (mass.type, mass.operator, mass.formula1) == ("decimal", "greaterThan", "0")
    assert _validations(wb["Masses"])["D7:D1006"].type is None  # radius may be negative
    phi5 = _validations(wb["Design"])["C4"]
    assert (phi5.operator, phi5.formula1) == ("greaterThanOrEqual", "1")
    assert "counter-jib" in (_validations(wb["Masses"])["D7:D1006"].prompt or "")


def test_the_layout_maps_every_field_of_the_crane_definition():
    layout = builtin_layout()
    mapped = {tuple(c.field.split(".")) for c in layout.spec.cells}
    for table in layout.spec.tables:
        path = tuple(table.field.split("."))
        if table.shape == "rows":
            mapped |= {(*path, column.field) for column in table.columns}
        elif table.shape == "grouped":  # the key and number columns name the row, no field
            mapped |= {(*path, column.field) for column in table.columns
                       if column.field not in (table.key, "number")}
        else:
            mapped.add(path)
    expected = {p for p in leaf_paths() if p != ("schema_version",)}
    assert expected - mapped == set(), "fields the template has no place for"
    assert mapped - expected == set(), "the layout maps fields the model does not have"


def test_the_layout_maps_the_structure_modes():
    """Issue 22 point 1: the structure modes of configurations and of working-range
    structure rows have a place in the workbook (the sheet Modes)."""
    tables = {t.field: t for t in builtin_layout().spec.tables}
    for field, key in (("configurations.structure_modes", "name"),
                       ("working_range.structure.modes", "radius_m")):
        assert tables[field].shape == "grouped" and tables[field].key == key
        assert {c.field for c in tables[field].columns} == {
            key, "number", "omega_rad_s", "phi_s", "gamma"}


def test_the_blank_template_lists_what_is_still_to_fill_in():
    from loadcheck.errors import InputError

    with pytest.raises(InputError) as caught:
        read_workbook(TEMPLATE)
    assert [p.location for p in caught.value.problems] == [
        "'Crane'!C4", "'Crane'!C5", "'Crane'!C6", "'Masses'!B6:E7", "'Drives'!B4:H5",
        "'Configurations'!B4:I5", "'Design'!C4"]


names = st.text(st.characters(codec="utf-8", categories=["L", "N", "Zs"]), min_size=1,
                max_size=30).map(str.strip).filter(bool)
positive = st.floats(min_value=1.0, max_value=1e6, allow_nan=False, allow_infinity=False)
"""Masses and loads from the plausibility floor of 1 kg (`PLAUSIBLE_FLOORS`)."""


@st.composite
def cranes(draw) -> CraneDefinition:
    length = draw(st.floats(min_value=0.5, max_value=100))
    pendulum = (9.81 / length) ** 0.5
    items = draw(st.lists(st.tuples(positive, st.floats(-80, 80)), min_size=1, max_size=4))
    # within the model's plausibility limits (ω ≤ 1 rad/s, ω̇ ≤ 1 rad/s², r ≤ 300 m) and
    # t_a = ω/ω̇ within its hour
    speed = draw(st.floats(min_value=1e-3, max_value=1.0))
    acceleration = draw(st.floats(speed / 3000, 1.0))
    return CraneDefinition.model_validate({
        "crane": {"manufacturer": draw(names), "model": draw(names), "type": "top_slewing"},
        "masses": {"items": [{"name": f"item {i}", "mass_kg": m, "radius_m": r}
                             for i, (m, r) in enumerate(items)],
                   "drive_inertia_kg_m2": draw(st.floats(0, 1e7))},
        "drives": [{"name": "d", "speed_rad_s": speed, "acceleration_rad_s2": acceleration}],
        "configurations": [{
            "name": "c", "load_kg": draw(positive),
            "radius_m": draw(st.floats(min_value=0.1, max_value=300)),
            "rope_length_m": length,
            "omega1_rad_s": pendulum * draw(st.floats(0.05, 0.95)),
            "omega2_rad_s": pendulum * draw(st.floats(1.05, 5))}],
        "design": {"phi5_assumed": draw(st.floats(1, 3)),
                   "drive_torque_limit_nm": draw(positive)},
        "method_options": {"iso8686-1:2012": {"phi5": draw(st.floats(1, 2))}},
    })


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cranes())
def test_a_workbook_written_from_a_definition_reads_back_identical(tmp_path_factory, crane):
    path = tmp_path_factory.mktemp("rt") / "crane.xlsx"
    path.write_bytes(template_bytes(crane))
    read = read_workbook(path).crane
    # Excel has one number type: a whole-number option value reads back as an int
    options = {m: {k: float(v) for k, v in o.items()} for m, o in read.method_options.items()}
    assert read.model_copy(update={"method_options": options}) == crane


def test_the_example_json_is_unchanged_by_the_round_trip():
    data = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    assert read_workbook(EXAMPLE_XLSX).crane.model_dump(mode="json") == \
        CraneDefinition.model_validate(data).model_dump(mode="json")


def test_a_drives_deceleration_reads_back_from_its_column(tmp_path):
    """The optional Deceleration column of the drive table: given on one drive, it reads
    back as given; left empty on the others, they brake at their acceleration."""
    data = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    data["drives"][0]["deceleration_rad_s2"] = 0.0021
    crane = CraneDefinition.model_validate(data)
    path = tmp_path / "crane.xlsx"
    path.write_bytes(template_bytes(crane))
    drives = read_workbook(path).crane.drives
    assert drives[0].deceleration_rad_s2 == 0.0021
    assert all(d.deceleration_rad_s2 in (None, d.acceleration_rad_s2) for d in drives[1:])


def test_who_accepted_the_binding_method_reads_back_from_its_cell(tmp_path):
    data = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    data["design"]["proof_method_accepted_by"] = "TÜV, letter 2026-11-30, ref. 4711"
    path = tmp_path / "crane.xlsx"
    path.write_bytes(template_bytes(CraneDefinition.model_validate(data)))
    design = read_workbook(path).crane.design
    assert design.proof_method_accepted_by == "TÜV, letter 2026-11-30, ref. 4711"
