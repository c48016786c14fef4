"""Manufacturer workbooks read through a layout file, and layout files that are wrong."""

from __future__ import annotations

import math

import openpyxl
import pytest

from loadcheck.cli import main
from loadcheck.errors import InputError
from loadcheck.readers.layout import builtin_layout, load_layout, parse_layout
from loadcheck.readers.workbook import read_workbook

from .conftest import FIXTURES, REPO

ACME_LAYOUT = FIXTURES / "acme-layout.toml"


def acme_workbook(path, *, torque_knm=400, extra=None):
    """A crane data sheet as a manufacturer might keep it (no template, no Tables)."""
    wb = openpyxl.Workbook()
    kran = wb.active
    kran.title = "Kran"
    for row, (label, value) in enumerate([
        ("Hersteller", "ACME Krane"), ("Typ", "TC 8/60"), ("Bauart", "Obendreher"),
        ("Trägheit Antrieb (t m²)", 120), ("Phi5 Statik", 1.6), ("Drehmoment max.", torque_knm),
    ], start=2):
        kran.cell(row=row, column=2, value=label)
        kran.cell(row=row, column=3, value=value)
    massen = wb.create_sheet("Massen")
    massen["A1"] = "Massenliste Oberwagen"
    rows = [("Bezeichnung", "Gewicht (t)", "Hebelarm (m)", "Bemerkung"),
            ("Ausleger", 8.5, 22.0, "inkl. Laufkatze"), ("Gegenausleger", 5, -9.5, None),
            ("Ballast", 24, -12.0, "4 Blöcke"), (None, None, None, None),
            ("Summe", 37.5, None, "nur Information")]
    for r, values in enumerate(rows, start=3):
        for c, value in enumerate(values, start=1):
            massen.cell(row=r, column=c, value=value)
    antrieb = wb.create_sheet("Antrieb")
    for r, values in enumerate([("Stufe", "Drehzahl (U/min)", "Hinweis", "ω̇ [rad/s²]"),
                                ("langsam", 0.3, "FU", 0.002), ("schnell", 0.8, "FU", 0.004)],
                               start=1):
        for c, value in enumerate(values, start=1):
            antrieb.cell(row=r, column=c, value=value)
    lastfaelle = wb.create_sheet("Lastfälle")
    for r, values in enumerate([
            ("Lastfall", "Last [t]", "Ausladung [m]", "Seillänge [m]", "f1 [Hz]", "f2 [Hz]"),
            ("8 t / 15 m", 8, 15, 12.0, 0.13, 0.42),
            ("2 t / 60 m", 2, 60, 40000 / 1000, 0.06, 0.31)], start=2):
        for c, value in enumerate(values, start=2):
            lastfaelle.cell(row=r, column=c, value=value)
    if extra is not None:
        extra(wb)
    wb.save(path)
    return path


def test_a_manufacturer_workbook_is_read_through_its_layout(tmp_path):
    path = acme_workbook(tmp_path / "acme.xlsx")
    loaded = read_workbook(path, {"layout": ACME_LAYOUT})
    crane = loaded.crane
    assert (crane.crane.manufacturer, crane.crane.model, crane.crane.type) == \
        ("ACME Krane", "TC 8/60", "top_slewing")
    assert crane.masses.drive_inertia_kg_m2 == pytest.approx(120_000)
    assert [(m.name, m.mass_kg, m.radius_m) for m in crane.masses.items] == [
        ("Ausleger", 8500.0, 22.0), ("Gegenausleger", 5000.0, -9.5), ("Ballast", 24000.0, -12.0)]
    assert [d.speed_rad_s for d in crane.drives] == pytest.approx(
        [0.3 * 2 * math.pi / 60, 0.8 * 2 * math.pi / 60])
    assert [d.acceleration_rad_s2 for d in crane.drives] == [0.002, 0.004]
    assert crane.configurations[1].omega2_rad_s == pytest.approx(0.31 * 2 * math.pi)
    assert crane.configurations[1].rope_length_m == 40.0
    assert crane.design.phi5_assumed == 1.6
    assert crane.design.drive_torque_limit_nm == pytest.approx(400_000)
    assert crane.analysis.coast_times_s == [float(t) for t in range(0, 21, 2)]  # default
    assert loaded.locations["masses.items[2].mass_kg"] == "'Massen'!B6"
    assert loaded.locations["configurations[0].omega1_rad_s"] == "'Lastfälle'!F3"
    assert "acme-tc-datasheet-3" in loaded.reader and "acme-layout.toml" in loaded.reader


def test_run_with_layout_on_the_command_line(tmp_path, capsys):
    path = acme_workbook(tmp_path / "acme.xlsx")
    out = tmp_path / "summary.json"
    code = main(["run", str(path), "--layout", str(ACME_LAYOUT), "--json", str(out)])
    assert code in (0, 1)
    assert out.exists()
    assert main(["validate", str(path), "--layout", str(ACME_LAYOUT)]) == 0
    # without the layout the same workbook is no loadcheck template
    assert main(["validate", str(path)]) == 2
    assert "not a loadcheck template" in capsys.readouterr().err


def test_problems_in_a_manufacturer_workbook_name_its_own_cells(tmp_path):
    def spoil(wb):
        wb["Massen"]["B5"] = "5,5"
        wb["Antrieb"]["A3"] = None
        wb["Lastfälle"]["F2"] = "f1 [m/s]"
        wb["Kran"]["C4"] = "Turmdrehkran"

    path = acme_workbook(tmp_path / "acme.xlsx", extra=spoil)
    with pytest.raises(InputError) as caught:
        read_workbook(path, {"layout": ACME_LAYOUT})
    found = {p.location: p.message for p in caught.value.problems}
    assert set(found) == {"'Kran'!C4", "'Massen'!B5", "'Antrieb'!A3", "'Lastfälle'!F2"}
    assert "5.5" in found["'Massen'!B5"]
    assert "required value is missing" in found["'Antrieb'!A3"]
    assert "'Turmdrehkran'" in found["'Kran'!C4"]


def test_the_totals_row_ends_the_plain_table_and_is_not_an_item(tmp_path):
    loaded = read_workbook(acme_workbook(tmp_path / "acme.xlsx"), {"layout": ACME_LAYOUT})
    assert "Summe" not in [m.name for m in loaded.crane.masses.items]


# -- layout files that are wrong -----------------------------------------------------


def _layout_problems(text: str) -> list[tuple[str, str]]:
    with pytest.raises(InputError) as caught:
        parse_layout(text.encode("utf-8"), "my.layout.toml")
    assert caught.value.file == "my.layout.toml"
    return [(p.location, p.message) for p in caught.value.problems]


ACME = ACME_LAYOUT.read_text(encoding="utf-8")


def test_a_layout_naming_a_field_that_does_not_exist():
    found = _layout_problems(ACME.replace('field = "crane.model"', 'field = "crane.modell"'))
    assert ("cells[1].field", "'crane.modell': crane has no field 'modell' (fields there: "
            "manufacturer, model, type, identifier, revision, prepared_by, checked_by, "
            "description, approved_by, prepared_date, checked_date, approved_date, "
            "document_number, "
            "revision_history)") in found
    assert any("'crane.model' is mapped to no cell" in m for _, m in found)


def test_a_layout_with_a_unit_that_does_not_fit_the_field():
    ((location, message),) = _layout_problems(ACME.replace('unit = "kN*m"', 'unit = "kN"'))
    assert location == "cells[5].unit"
    assert message.startswith("unit 'kN' is not a unit of torque (it measures force)")
    assert message.endswith("write one of: N·m, Nm, kN·m, kNm, MN·m, MNm")


def test_a_layout_with_a_misspelt_key_and_a_bad_cell():
    found = _layout_problems(ACME.replace('cell = "C3"', 'cel = "C3"').replace(
        'cell = "C2"', 'cell = "2C"'))
    locations = [location for location, _ in found]
    assert "cells[0].cell" in locations
    assert "cells[1].cel" in locations and "cells[1].cell" in locations


def test_a_layout_without_a_required_column():
    text = ACME.replace('[[tables.columns]]\nfield = "name"\nheader = "Stufe"\n', "")
    assert ("tables[1].columns", "no column for the required field 'name'") in \
        _layout_problems(text)


def test_a_layout_value_alias_must_name_a_choice():
    text = ACME.replace('Untendreher = "bottom_slewing"', 'Untendreher = "bottom"')
    assert _layout_problems(text) == [
        ("cells[2].values.Untendreher", "'bottom' is not one of 'top_slewing', "
         "'bottom_slewing'")]


def test_a_layout_that_is_not_toml(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("format = \n", encoding="utf-8")
    with pytest.raises(InputError, match="not valid TOML"):
        load_layout(bad)
    with pytest.raises(InputError, match="layout file cannot be read"):
        load_layout(tmp_path / "none.toml")


def test_a_bad_layout_on_the_command_line_names_the_layout_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(ACME.replace('format_version = 1', 'format_version = 2'), encoding="utf-8")
    workbook = acme_workbook(tmp_path / "acme.xlsx")
    assert main(["validate", str(workbook), "--layout", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: 1 problem found" in err and "format_version" in err


def test_the_built_in_layout_is_a_layout_file_like_any_other():
    path = REPO / "templates" / "loadcheck-template-v1.layout.toml"
    assert load_layout(path).spec == builtin_layout().spec


def test_unknown_layout_keys_are_compared_with_the_layout_format():
    with pytest.raises(InputError) as info:
        parse_layout(b'method_id = "x"\n', "bad.toml")
    (unknown,) = [p for p in info.value.problems if p.location == "method_id"]
    assert "allowed: format, format_version" in unknown.message
    assert "method_options" not in unknown.message


# -- the structure's modes in a manufacturer's workbook (shape 'grouped') ------------

ACME_MODES = '''
[[tables]]
field = "configurations.structure_modes"
shape = "grouped"
key = "name"
sheet = "Eigenformen"
header_cell = "A1"

[[tables.columns]]
field = "name"
header = "Lastfall"

[[tables.columns]]
field = "number"
header = "Nr."

[[tables.columns]]
field = "omega_rad_s"
header = "f"

[[tables.columns]]
field = "phi_s"
header = "phi"

[[tables.columns]]
field = "gamma"
header = "Gamma"
'''


def _acme_with_modes(wb):
    """The FE program's modes of '2 t / 60 m' (model in t, mm), f1 and f2 cleared."""
    wb["Lastfälle"]["F4"] = wb["Lastfälle"]["G4"] = None
    ws = wb.create_sheet("Eigenformen")
    for r, values in enumerate([("Lastfall", "Nr.", "f [Hz]", "phi [1/√t]", "Gamma [√t·mm]"),
                                ("2 t / 60 m", 2, 0.9, -0.12, -60000.0),
                                ("2 t / 60 m", 1, 0.2, 0.25, 110000.0)], start=1):
        for c, value in enumerate(values, start=1):
            ws.cell(row=r, column=c, value=value)


def test_a_manufacturer_mode_table_is_read_through_its_layout(tmp_path):
    layout = tmp_path / "acme-modes.toml"
    layout.write_text(ACME + ACME_MODES, encoding="utf-8")
    path = acme_workbook(tmp_path / "acme.xlsx", extra=_acme_with_modes)
    loaded = read_workbook(path, {"layout": layout})
    first, second = loaded.crane.configurations
    assert first.structure_modes is None and first.omega1_rad_s is not None
    modes = second.structure_modes
    # by hand: f·2π; 1/√t = 1/√1000 per √kg; √t·mm = √1000/1000 √kg·m
    assert [m.omega_rad_s for m in modes] == pytest.approx([0.2 * 2 * math.pi,
                                                            0.9 * 2 * math.pi], rel=1e-15)
    assert [m.phi_s for m in modes] == pytest.approx([0.25 / math.sqrt(1000),
                                                      -0.12 / math.sqrt(1000)], rel=1e-15)
    assert [m.gamma for m in modes] == pytest.approx(
        [110000 * math.sqrt(1000) / 1000, -60000 * math.sqrt(1000) / 1000], rel=1e-15)
    assert loaded.locations["configurations[1].structure_modes[0].gamma"] == "'Eigenformen'!E3"


@pytest.mark.parametrize(("change", "location", "words"), [
    (lambda t: t.replace('key = "name"\n', ""), "tables[3].key", "give 'key'"),
    (lambda t: t.replace('key = "name"', 'key = "nom"'), "tables[3].key", "give 'key'"),
    (lambda t: t.replace('field = "number"\nheader = "Nr."', 'field = "gamma"\nheader = "Nr."'),
     "tables[3].columns", "no column with field 'number'"),
    (lambda t: t.replace('field = "configurations.structure_modes"', 'field = "drives"'),
     "tables[3].field", "not a list inside the rows"),
    (lambda t: t.replace('shape = "grouped"\nkey = "name"', 'key = "name"'),
     "tables[3].key", "'key' is for shape 'grouped'"),
])
def test_a_wrong_grouped_table_in_a_layout(change, location, words):
    found = _layout_problems(change(ACME + ACME_MODES))
    assert any(loc == location and words in message for loc, message in found), found


def test_a_grouped_table_must_follow_the_table_it_groups_into():
    first_table = ACME.index("[[tables]]")
    text = ACME[:first_table] + ACME_MODES + "\n" + ACME[first_table:]
    found = _layout_problems(text)
    assert ("tables[0].field", "the rows of 'configurations' must be mapped as a table "
            "(shape 'rows') before this one") in found
