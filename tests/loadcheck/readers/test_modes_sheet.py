"""The sheet Modes (issue 22, point 1): the structure's own modes of configurations and of
working-range structure rows, read from the workbook at their cells, in the unit of each
header; every problem located, all in one pass; the same modes as JSON give the same
results, bit for bit."""

from __future__ import annotations

import copy
import io
import math
from typing import Any

import openpyxl
import pytest

from loadcheck import api
from loadcheck.errors import InputError
from loadcheck.readers.layout import builtin_layout
from loadcheck.readers.template_writer import template_bytes
from loadcheck.readers.workbook import parse_workbook, read_workbook
from loadcheck.validation import validate_crane

MODES = [{"omega_rad_s": 2.0, "phi_s": 0.008, "gamma": 3500.0},
         {"omega_rad_s": 3.5, "phi_s": 0.004, "gamma": 2000.0},
         {"omega_rad_s": 9.0, "phi_s": -0.002, "gamma": -300.0}]

RANGE = {
    "load_chart": [{"radius_m": 20.0, "load_kg": 6000.0}, {"radius_m": 50.0, "load_kg": 2000.0}],
    "radii_m": [20.0, 50.0],
    "rope_lengths_m": [3.0, 20.0],
    "structure": [
        {"radius_m": 20.0, "modes": copy.deepcopy(MODES)},
        {"radius_m": 50.0, "modes": [{"omega_rad_s": 1.5, "phi_s": 0.006, "gamma": 4000.0}]},
    ],
}


@pytest.fixture
def modes_data(two_mass_data) -> dict[str, Any]:
    data = copy.deepcopy(two_mass_data)
    configuration = data["configurations"][0]
    del configuration["omega1_rad_s"], configuration["omega2_rad_s"]
    configuration["structure_modes"] = copy.deepcopy(MODES)
    data["working_range"] = copy.deepcopy(RANGE)
    return data


def _problems(path) -> dict[str, str]:
    with pytest.raises(InputError) as caught:
        read_workbook(path)
    out: dict[str, str] = {}
    for p in caught.value.problems:
        out[p.location] = f"{out[p.location]} | {p.message}" if p.location in out else p.message
    return out


def test_modes_typed_in_hz_are_read_at_their_cells(modes_data, fill_template):
    """Frequencies typed in Hz (the template's unit), converted by hand here: ω = 2π·f."""
    loaded = read_workbook(fill_template(modes_data))
    (configuration,) = loaded.crane.configurations
    got = [m.model_dump() for m in configuration.structure_modes]
    for mine, want in zip(got, MODES, strict=True):
        assert mine["omega_rad_s"] == pytest.approx(want["omega_rad_s"], rel=1e-15)
        assert (mine["phi_s"], mine["gamma"]) == (want["phi_s"], want["gamma"])
    structure = loaded.crane.working_range.structure
    assert [len(p.modes) for p in structure] == [3, 1]
    assert structure[0].stiffness_n_per_m is None and structure[0].mass_kg is None
    assert structure[1].modes[0].omega_rad_s == pytest.approx(1.5, rel=1e-15)
    assert loaded.locations["configurations[0].structure_modes[1].phi_s"] == "'Modes'!E9"
    assert loaded.locations["configurations[0].structure_modes[2].gamma"] == "'Modes'!F10"
    assert loaded.locations["working_range.structure[1].modes[0].omega_rad_s"] == "'Modes'!K11"


def test_rows_in_any_order_are_taken_by_their_mode_number(modes_data, fill_template):
    def shuffle(wb):
        ws = wb["Modes"]
        rows = [[ws.cell(row=r, column=c).value for c in range(2, 7)] for r in (8, 9, 10)]
        for r, values in zip((8, 9, 10), (rows[2], rows[0], rows[1]), strict=True):
            for c, value in enumerate(values, start=2):
                ws.cell(row=r, column=c).value = value

    loaded = read_workbook(fill_template(modes_data, edit=shuffle))
    modes = loaded.crane.configurations[0].structure_modes
    assert [m.gamma for m in modes] == [m["gamma"] for m in MODES]
    assert loaded.locations["configurations[0].structure_modes[2].gamma"] == "'Modes'!F8"


@pytest.mark.parametrize(("unit", "phi_factor", "gamma_unit", "gamma_factor"), [
    ("1/√t", 1 / math.sqrt(1000.0), "√t·mm", math.sqrt(1000.0) / 1000.0),
    ("1/√kg", 1.0, "√t·m", math.sqrt(1000.0)),
])
def test_the_units_of_phi_and_gamma_are_those_of_the_headers(modes_data, fill_template, unit,
                                                             phi_factor, gamma_unit,
                                                             gamma_factor):
    """An FE model in t and mm gives φ in 1/√t and Γ in √t·mm (factors by hand)."""
    def relabel(wb):
        ws = wb["Modes"]
        ws["E7"], ws["F7"] = f"φs [{unit}]", f"Γ [{gamma_unit}]"
        ws["D7"] = "ω [rad/s]"
        for r, mode in zip((8, 9, 10), MODES, strict=True):
            ws.cell(row=r, column=4).value = mode["omega_rad_s"]
            ws.cell(row=r, column=5).value = mode["phi_s"] / phi_factor
            ws.cell(row=r, column=6).value = mode["gamma"] / gamma_factor

    modes = read_workbook(fill_template(modes_data, edit=relabel)).crane.configurations[0] \
        .structure_modes
    for mine, want in zip(modes, MODES, strict=True):
        assert mine.omega_rad_s == want["omega_rad_s"]
        assert mine.phi_s == pytest.approx(want["phi_s"], rel=1e-14)
        assert mine.gamma == pytest.approx(want["gamma"], rel=1e-14)


def test_every_problem_of_the_sheet_is_located_in_one_pass(modes_data, fill_template):
    def spoil(wb):
        ws = wb["Modes"]
        ws["D9"] = "fast"                          # not a number
        ws["B10"] = "2 t at 41 m"                  # no such configuration
        ws["J9"] = 1                               # mode 1 of radius 20 m twice
        wb["Configurations"]["F5"] = 0.4           # ω1 beside the modes
        wb["Working range"]["F8"] = 80             # k2 beside the modes of 50 m

    found = _problems(fill_template(modes_data, edit=spoil))
    assert "'fast'" in found["'Modes'!D9"] and "number" in found["'Modes'!D9"]
    assert "'2 t at 41 m'" in found["'Modes'!B10"] and "'2 t at 40 m'" in found["'Modes'!B10"]
    assert "not on sheet 'Configurations'" in found["'Modes'!B10"]
    repeated = found["'Modes'!I9:M9"]
    assert "mode 1 of the structure row at 20 m" in repeated and "rows 8, 9" in repeated
    assert "ω1" in found["'Configurations'!F5"] and "'Modes'" in found["'Configurations'!F5"]
    assert "k2" in found["'Working range'!F8"] and "'Modes'" in found["'Working range'!F8"]
    assert len(found) == 5, found  # nothing reported twice by the model's own checks


def test_a_unit_not_understood_is_refused_at_its_header(modes_data, fill_template):
    def relabel(wb):
        wb["Modes"]["E7"] = "φs [1/kg]"

    found = _problems(fill_template(modes_data, edit=relabel))
    assert "'1/kg'" in found["'Modes'!E7"] and "1/√kg" in found["'Modes'!E7"]


def test_a_gap_in_the_mode_numbers_is_refused(modes_data, fill_template):
    def gap(wb):
        wb["Modes"]["C10"] = 4

    found = _problems(fill_template(modes_data, edit=gap))
    assert "modes 1, 2, 4" in found["'Modes'!B8:F8"]
    assert "mode 3 is missing" in found["'Modes'!B8:F8"]
    assert len(found) == 1, found  # no second report of the same gap by the model


@pytest.mark.parametrize(("cell", "value", "words"), [
    ("C9", 1.5, "a mode number is a whole number"),
    ("C9", 0, "a mode number is a whole number"),
    ("C9", "two", "'two'"),
    ("C9", None, "no 'Mode'"),
    ("B9", None, "no 'Configuration'"),
    ("E9", None, "no 'φs'"),
    ("F9", "=1/0", "no saved result"),
])
def test_a_bad_or_missing_cell_of_a_mode_is_refused_at_it_alone(modes_data, fill_template,
                                                                cell, value, words):
    """… and not again as a gap in the mode numbers, or by the model."""
    def change(wb):
        wb["Modes"][cell] = value

    found = _problems(fill_template(modes_data, edit=change))
    assert list(found) == [f"'Modes'!{cell}"], found
    assert words in found[f"'Modes'!{cell}"]


def test_a_configuration_with_no_dynamics_at_all_is_named(modes_data, fill_template):
    def drop(wb):
        for r in (8, 9, 10):
            for c in range(2, 7):
                wb["Modes"].cell(row=r, column=c).value = None

    found = _problems(fill_template(modes_data, edit=drop))
    assert list(found) == ["'Configurations'!B5:I5"]
    assert "structure_modes" in found["'Configurations'!B5:I5"]


def test_the_models_checks_on_a_mode_name_its_cell(modes_data, fill_template):
    """ω not ascending: reported by the model, at the workbook cell of the mode."""
    def swap(wb):
        wb["Modes"]["D9"] = 0.1  # 0.1 Hz, below mode 1's 2 rad/s

    found = _problems(fill_template(modes_data, edit=swap))
    assert "ascending" in found["'Modes'!D9"]
    assert "0.1 Hz" in found["'Modes'!D9"]  # what the cell holds, in its unit


def test_a_workbook_without_the_sheet_reads_as_before(two_mass_data, fill_template):
    """Workbooks made from the template before the sheet Modes existed."""
    def remove(wb):
        del wb["Modes"]

    loaded = read_workbook(fill_template(two_mass_data, edit=remove))
    assert loaded.crane.configurations[0].structure_modes is None


def test_a_workbook_and_a_json_with_the_same_modes_give_identical_results(modes_data):
    """The workbook written from the JSON (in SI where the template's unit would round)
    reads back to the same crane, and both give the same numbers, bit for bit."""
    crane = validate_crane(modes_data, "crane.json")
    raw = template_bytes(crane)
    from_workbook = parse_workbook(raw, "crane.xlsx", builtin_layout())
    assert from_workbook.crane.model_dump() == crane.model_dump()
    methods = ["stoelzner2020", "stoelzner2020-nmode"]
    a = api.run(crane, methods)
    b = api.run(from_workbook, methods)
    assert [r.model_dump() for r in a.results] == [r.model_dump() for r in b.results]
    nmode = next(r for r in b.results if r.method == "stoelzner2020-nmode")
    assert any(s == "ok" for s in nmode.status)
    # and the modes really reached the methods: reading them back from the sheet
    wb = openpyxl.load_workbook(io.BytesIO(raw))
    assert wb["Modes"]["C10"].value == 3 and wb["Modes"]["J11"].value == 1


def test_a_structure_row_is_named_by_its_radius_in_the_unit_of_the_header(modes_data,
                                                                          fill_template):
    def in_mm(wb):
        ws = wb["Modes"]
        ws["I7"] = "Radius [mm]"
        for r in range(8, 12):
            ws.cell(row=r, column=9).value = ws.cell(row=r, column=9).value * 1000

    structure = read_workbook(fill_template(modes_data, edit=in_mm)).crane.working_range \
        .structure
    assert [len(p.modes) for p in structure] == [3, 1]


def test_a_radius_of_no_structure_row_is_refused(modes_data, fill_template):
    def elsewhere(wb):
        wb["Modes"]["I11"] = 45

    found = _problems(fill_template(modes_data, edit=elsewhere))
    assert "the structure row at 45 m" in found["'Modes'!I11"]
    assert "20 m, 50 m" in found["'Modes'!I11"]


def test_structure_rows_with_and_without_modes_are_refused_at_the_row(modes_data,
                                                                      fill_template):
    modes_data["working_range"]["structure"][1] = {"radius_m": 50.0,
                                                   "stiffness_n_per_m": 8e4, "mass_kg": 2e4}
    found = _problems(fill_template(modes_data))
    (where,) = [k for k in found if k.startswith("'Working range'!")]
    assert "mixes" in found[where] and "8" in where
