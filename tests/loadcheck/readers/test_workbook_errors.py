"""Every kind of bad workbook: one located message each (sheet and cell), all in one pass."""

from __future__ import annotations

import datetime as dt
import math
import struct

import pytest

from loadcheck.cli import main
from loadcheck.errors import InputError
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.workbook import read_workbook

from .conftest import EXAMPLE_XLSX, FIXTURES, TEMPLATE, replace_cell_xml


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def problems(path, **options) -> list[tuple[str, str]]:
    with pytest.raises(InputError) as caught:
        read_workbook(path, options)
    assert caught.value.file == str(path)
    return [(p.location, p.message) for p in caught.value.problems]


def only(path) -> tuple[str, str]:
    found = problems(path)
    assert len(found) == 1, found
    return found[0]


@pytest.fixture
def bad(fill_template, example_data):
    """The example crane typed into the template, with one change made by openpyxl."""

    def make(change, data=None):
        return fill_template(data or example_data, edit=change)

    return make


# -- missing structure ---------------------------------------------------------------


def test_missing_sheet(bad):
    location, message = only(bad(lambda wb: wb.remove(wb["Drives"])))
    assert location == "'Drives'"
    assert "missing sheet 'Drives'" in message and "Configurations" in message


def test_missing_table(bad):
    def drop_table(wb):
        del wb["Drives"].tables["Drives"]

    location, message = only(bad(drop_table))
    assert location == "'Drives'"
    assert "missing Excel table 'Drives'" in message


def test_missing_column(bad):
    def rename(wb):
        wb["Drives"]["D4"] = "Accel [rad/s²]"

    location, message = only(bad(rename))
    assert location == "'Drives'!B4:H4"
    assert "no column 'Acceleration'" in message and "'Accel [rad/s²]'" in message


def test_an_optional_column_may_be_left_out(bad, example_data):
    def drop_character(wb):
        ws = wb["Drives"]
        for row in range(4, 12):
            ws.cell(row=row, column=7).value = None
        ws.tables["Drives"].ref = "B4:F11"

    for drive in example_data["drives"]:
        drive.pop("character")
    loaded = read_workbook(bad(drop_character, example_data))
    assert all(d.character is None for d in loaded.crane.drives)


def test_missing_required_cell(bad):
    def clear(wb):
        wb["Crane"]["C5"] = None

    assert only(bad(clear)) == ("'Crane'!C5", "required value is missing")


def test_empty_required_value_in_a_table_row(bad):
    def clear(wb):
        wb["Masses"]["C9"] = None

    assert only(bad(clear)) == ("'Masses'!C9", "required value is missing")


def test_a_table_without_rows(bad, example_data):
    del example_data["working_range"]  # beside a working range, no configurations is fine

    def empty(wb):
        ws = wb["Configurations"]
        for row in range(5, 13):
            for column in range(2, 8):
                ws.cell(row=row, column=column).value = None
        ws.tables["Configurations"].ref = "B4:I5"

    location, message = only(bad(empty, example_data))
    assert location == "'Configurations'!B4:I5"
    assert "no rows" in message


def test_empty_rows_inside_a_table_are_skipped(bad):
    def gap(wb):
        ws = wb["Masses"]
        for column in range(2, 5):
            ws.cell(row=9, column=column).value = None

    loaded = read_workbook(bad(gap))
    assert len(loaded.crane.masses.items) == 8  # the example's 9 items, one row emptied
    assert loaded.locations["masses.items[2].mass_kg"] == "'Masses'!C10"


def test_values_below_a_table_are_not_dropped_silently(bad):
    def below(wb):
        wb["Masses"]["B16"] = "ballast"
        wb["Masses"]["C16"] = 3

    location, message = only(bad(below))
    assert location == "'Masses'!B16"
    assert "not part of it" in message and "Resize Table" in message


# -- wrong values --------------------------------------------------------------------


def test_text_where_a_number_belongs(bad):
    def text(wb):
        wb["Configurations"]["D6"] = "twenty"

    location, message = only(bad(text))
    assert location == "'Configurations'!D6"
    assert "found the text 'twenty' where a number is expected" in message


def test_decimal_comma_stored_as_text_says_what_to_type(bad):
    def comma(wb):
        wb["Masses"]["C7"] = "12,5"

    location, message = only(bad(comma))
    assert location == "'Masses'!C7"
    assert "decimal comma" in message and "12.5" in message


def test_a_number_stored_as_text(bad):
    def text(wb):
        wb["Masses"]["C7"] = "12.5"
        wb["Masses"]["C7"].data_type = "s"

    location, message = only(bad(text))
    assert location == "'Masses'!C7"
    assert "stored as text" in message


def test_true_and_dates_are_not_numbers(bad):
    def odd(wb):
        wb["Masses"]["D7"] = True
        wb["Masses"]["D8"] = dt.datetime(2024, 3, 1)

    found = problems(bad(odd))
    assert found[0][0] == "'Masses'!D7" and "TRUE" in found[0][1]
    assert found[1][0] == "'Masses'!D8" and "date" in found[1][1]


def test_value_out_of_physical_range_names_the_cell_and_what_it_holds(bad):
    def negative(wb):
        wb["Masses"]["C8"] = -9

    location, message = only(bad(negative))
    assert location == "'Masses'!C8"
    assert "greater than 0" in message
    assert "-9 t = -9000 kg" in message


def test_frequency_ordering_is_checked_at_the_cell(bad):
    def too_high(wb):
        wb["Configurations"]["F4"] = "ω1 [Hz]"
        for row in range(5, 13):  # the example's ω1 as cycle frequencies, except F5
            ws = wb["Configurations"]
            ws.cell(row=row, column=6).value /= 2 * math.pi
        wb["Configurations"]["F5"] = 1.0  # 1 Hz = 6.28 rad/s > √(9.81/0.7) = 3.74 rad/s

    location, message = only(bad(too_high))
    assert location == "'Configurations'!F5"
    assert "must be below the pendulum frequency" in message
    assert "1 Hz = 6.28319 rad/s" in message


def test_a_row_level_check_names_the_row(bad):
    def jerk(wb):
        wb["Drives"]["E5"] = "jerk_limited"
        wb["Drives"]["F5"] = 5.0  # t_a = 7 s, two ramps of 5 s do not fit

    location, message = only(bad(jerk))
    assert location == "'Drives'!B5:H5"
    assert "jerk_time_s = 5 s is too long" in message


def test_a_duplicate_name_names_the_table(bad):
    def twice(wb):
        wb["Drives"]["B6"] = wb["Drives"]["B5"].value

    location, message = only(bad(twice))
    assert location == "'Drives'!B6"
    assert "already used in row 5" in message


def test_a_choice_not_in_the_list(bad):
    def tower(wb):
        wb["Crane"]["C6"] = "tower"

    location, message = only(bad(tower))
    assert location == "'Crane'!C6"
    assert "'top_slewing' or 'bottom_slewing'" in message and "'tower'" in message


def test_a_choice_is_forgiven_case_and_spaces(bad):
    def spelled(wb):
        wb["Crane"]["C6"] = "Top slewing"
        wb["Drives"]["E5"] = "Rectangular"

    loaded = read_workbook(bad(spelled))
    assert loaded.crane.crane.type == "top_slewing"
    assert loaded.crane.drives[0].profile == "rectangular"


# -- units ---------------------------------------------------------------------------


def test_unknown_unit_names_the_header_cell(bad):
    def unit(wb):
        wb["Masses"]["C6"] = "Mass [tonns]"

    location, message = only(bad(unit))
    assert location == "'Masses'!C6"
    assert "unknown unit 'tonns'" in message and "kg, t, to, tonne" in message


def test_dimensionally_wrong_unit_names_the_header_cell(bad):
    def unit(wb):
        wb["Configurations"]["F4"] = "ω1 [m]"

    location, message = only(bad(unit))
    assert location == "'Configurations'!F4"
    assert "not a unit of natural frequency" in message


def test_ambiguous_frequency_unit_names_the_header_cell(bad):
    def unit(wb):
        wb["Drives"]["C4"] = "Speed [1/s]"

    location, message = only(bad(unit))
    assert location == "'Drives'!C4"
    assert "no angle" in message


def test_a_header_without_its_unit(bad):
    def unit(wb):
        wb["Masses"]["C6"] = "Mass"

    location, message = only(bad(unit))
    assert location == "'Masses'!C6"
    assert "states no unit" in message and "Mass [t]" in message


def test_a_label_with_a_wrong_unit(bad):
    def unit(wb):
        wb["Design"]["B5"] = "Drive torque limit [kN]"

    location, message = only(bad(unit))
    assert location == "'Design'!B5"
    assert "not a unit of torque" in message


# -- formulas and Excel errors -------------------------------------------------------


def test_a_formula_without_a_saved_result(bad):
    def formula(wb):
        wb["Masses"]["C7"] = "=6*2"  # openpyxl writes the formula, no result

    location, message = only(bad(formula))
    assert location == "'Masses'!C7"
    assert "=6*2" in message and "does not calculate" in message
    assert "open it in excel" in message.lower() and "save it" in message


def test_a_formula_with_its_saved_result_is_read(bad):
    path = replace_cell_xml(bad(lambda wb: None), "Masses", "C7",
                            '<c r="C7"><f>6*2</f><v>12</v></c>')
    assert read_workbook(path).crane.masses.items[0].mass_kg == 12000.0


@pytest.mark.parametrize(("code", "meaning"), [("#DIV/0!", "division by zero"),
                                               ("#REF!", "deleted")])
def test_excel_error_values(bad, code, meaning):
    path = replace_cell_xml(bad(lambda wb: None), "Configurations", "E6",
                            f'<c r="E6" t="e"><f>A1/0</f><v>{code}</v></c>')
    location, message = only(path)
    assert location == "'Configurations'!E6"
    assert code in message and meaning in message


# -- wrong files ---------------------------------------------------------------------


def test_unknown_template_version(edit_workbook):
    def version(wb):
        wb["Instructions"]["C3"] = "7"

    location, message = only(edit_workbook(EXAMPLE_XLSX, version))
    assert location == "'Instructions'!C3"
    assert "template version '7' is not known" in message


def test_a_workbook_that_is_not_a_template(tmp_path):
    import openpyxl

    wb = openpyxl.Workbook()
    wb.active["A1"] = "Masse"
    path = tmp_path / "mine.xlsx"
    wb.save(path)
    location, message = only(path)
    assert location == "'Instructions'!C3"
    assert "not a loadcheck template" in message and "--layout" in message


def test_an_xls_file(tmp_path, registry):
    message = only(FIXTURES / "legacy.xls")[1]
    assert "Excel 97–2003" in message and "save it as" in message
    # the same file with an .xls ending never reaches a reader
    with pytest.raises(InputError, match=r"no reader takes \.xls files.*Excel 97–2003"):
        read_input(FIXTURES / "legacy.xls", registry)


def test_a_csv_file(tmp_path, registry):
    csv = tmp_path / "crane.csv"
    csv.write_text("Name;Mass [t];Radius [m]\njib;12;12.5\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"\.csv.*loadcheck template"):
        read_input(csv, registry)
    renamed = tmp_path / "crane.xlsx"
    renamed.write_bytes(csv.read_bytes())
    location, message = only(renamed)
    assert location == "" and "CSV" in message and "not an Excel workbook" in message


def test_a_file_that_is_no_workbook(tmp_path):
    png = tmp_path / "photo.xlsx"
    png.write_bytes(b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + bytes(range(256)) * 4)
    assert "not an Excel workbook" in only(png)[1]
    empty = tmp_path / "empty.xlsx"
    empty.write_bytes(b"")
    assert "empty" in only(empty)[1]


def test_a_password_protected_workbook():
    message = only(FIXTURES / "encrypted.xlsx")[1]
    assert "password-protected" in message and "remove the password" in message


def test_a_truncated_workbook(tmp_path):
    path = tmp_path / "cut.xlsx"
    path.write_bytes(EXAMPLE_XLSX.read_bytes()[:20_000])
    message = only(path)[1]
    assert "damaged" in message


def test_a_workbook_with_a_corrupted_part(tmp_path):
    raw = bytearray(EXAMPLE_XLSX.read_bytes())  # stored parts: flip bytes inside one
    start = raw.index(b"<sheetData")
    raw[start + 20:start + 30] = b"##########"
    path = tmp_path / "bitrot.xlsx"
    path.write_bytes(bytes(raw))
    message = only(path)[1]
    assert "damaged" in message and "xl/worksheets/" in message


# -- all in one pass, and never a traceback ------------------------------------------


def test_every_problem_of_a_workbook_in_one_pass_in_sheet_order(bad):
    def many(wb):
        wb["Crane"]["C5"] = None
        wb["Masses"]["C8"] = "12,5"
        wb["Masses"]["D9"] = "far"
        wb["Drives"]["C4"] = "Speed [furlong]"
        wb["Configurations"]["G7"] = -1
        wb["Design"]["C4"] = 0.5

    found = problems(bad(many))
    assert [location for location, _ in found] == [
        "'Crane'!C5", "'Masses'!C8", "'Masses'!D9", "'Drives'!C4",
        "'Configurations'!G7", "'Design'!C4",
    ]


def test_the_command_line_prints_located_problems_without_a_traceback(bad, capsys):
    def broken(wb):
        wb["Masses"]["C7"] = "12,5"
        wb["Configurations"]["F4"] = "ω1 [kg]"

    path = bad(broken)
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert "'Masses'!C7" in err and "'Configurations'!F4" in err
    assert "Traceback" not in err
    assert main(["validate", str(TEMPLATE.parent / "loadcheck-template.xlsx")]) == 2


def test_method_option_rows(bad):
    def options(wb):
        ws = wb["Design"]
        rows = [("iso8686-1:2012", "phi5", 1.6), ("iso8686-1:2012", "phi5", 1.7),
                (None, "phi5", 1.2), ("x:1", "flag", None)]
        for i, row in enumerate(rows):
            for j, value in enumerate(row):
                ws.cell(row=10 + i, column=2 + j).value = value
        ws.tables["MethodOptions"].ref = "B9:D13"

    found = problems(bad(options))
    assert found == [
        ("'Design'!C11", "option 'phi5' of method 'iso8686-1:2012' is given twice (also in "
                         "row 10); keep one"),
        ("'Design'!B12", "the method is missing in this row of method options"),
        ("'Design'!D13", "the value of this method option is missing"),
    ]


def test_a_formula_whose_saved_result_is_empty_text_is_an_empty_cell(bad):
    path = replace_cell_xml(bad(lambda wb: None), "Drives", "F5",
                            '<c r="F5" t="str"><f>IF(TRUE,"","")</f><v></v></c>')
    assert read_workbook(path).crane.drives[0].jerk_time_s is None
