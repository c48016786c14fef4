"""The workbook reader: the example workbook, the round trip, provenance, read-only."""

from __future__ import annotations

import io
import json
import math
import os
import zipfile
from pathlib import Path

import openpyxl
import pytest

from loadcheck import engine
from loadcheck.cli import example_input_path, main
from loadcheck.configurations import configurations_of
from loadcheck.crane import CraneDefinition
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.formats import WORKBOOK_READER_ID as READER_ID
from loadcheck.readers.json_reader import read_json
from loadcheck.readers.workbook import read_workbook
from loadcheck.records import case_records

from .conftest import EXAMPLE_XLSX, REPO, TEMPLATE

EXAMPLE_JSON = REPO / "templates" / "example-crane.json"


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def _records(summary):
    """Every method's records (one per configuration × drive), in run order."""
    return [r for m in summary.methods for r in case_records(summary, m.id)]


def _results(summary):
    return [r.model_dump(mode="json") for r in _records(summary)]


def test_the_workbook_reader_is_a_registered_plugin(registry):
    reader = registry.readers[READER_ID]
    assert reader.origin.name == "workbook_reader"
    assert set(reader.descriptor.suffixes) == {".xlsx", ".xlsm"}


def test_example_workbook_gives_the_same_load_summary_as_the_example_json(registry):
    from_xlsx = read_input(EXAMPLE_XLSX, registry)
    from_json = read_input(EXAMPLE_JSON, registry)
    assert from_xlsx.reader.startswith("workbook")
    assert from_xlsx.crane == from_json.crane
    xlsx_summary = engine.run(from_xlsx, registry)
    json_summary = engine.run(from_json, registry)
    assert [m.id for m in xlsx_summary.methods] == [m.id for m in json_summary.methods]
    crane = from_json.crane
    assert crane.working_range is not None  # the working range's sheet is read too
    assert len(_records(xlsx_summary)) == (len(configurations_of(crane)) * len(crane.drives)
                                           * len(json_summary.methods))
    assert _results(xlsx_summary) == _results(json_summary)


def test_demo_runs_on_the_example_workbook(tmp_path, capsys):
    assert example_input_path().name == "example-crane.xlsx"
    assert main(["demo", "--out", str(tmp_path)]) == 0
    assert "example-crane.xlsx" in capsys.readouterr().out
    summary = json.loads((tmp_path / "example-crane.loadcheck.json").read_text("utf-8"))
    assert summary["provenance"]["input"]["file_name"] == "example-crane.xlsx"
    assert summary["provenance"]["input"]["locations"]["masses.items[0].mass_kg"] == \
        "'Masses'!C7"


def test_round_trip_template_filled_by_openpyxl_equals_the_json(
        registry, fill_template, example_data, write_json):
    example_data["method_options"] = {"iso8686-1:2012": {"phi5": 1.6}}
    example_data["drives"][1].update(profile="jerk_limited", jerk_time_s=1.5)
    example_data["analysis"]["coast_times_s"] = [0.0, 5.0, 10.0]
    # the listed t_B alone: inputs equal to rounding (units converted) then give results
    # equal to rounding; a continuous search settles t_B to its tolerance only
    example_data["analysis"]["coast_time_search"] = "discrete"
    workbook = fill_template(example_data)
    from_xlsx = read_input(workbook, registry)
    from_json = read_input(write_json(example_data), registry)
    a, b = from_xlsx.crane.model_dump(), from_json.crane.model_dump()
    assert a.keys() == b.keys()
    assert _approx_equal(a, b)
    xlsx = engine.run(from_xlsx, registry)
    js = engine.run(from_json, registry)
    assert len(_records(xlsx)) == len(_records(js)) > 0
    for left, right in zip(_records(xlsx), _records(js), strict=True):
        assert (left.configuration, left.drive, left.method, left.status) == \
            (right.configuration, right.drive, right.method, right.status)
        assert _approx_equal(_comparable(left), _comparable(right)), (left.method, left.drive)


def _comparable(result) -> dict:
    """A case result without the times at which maxima occur.

    Undamped free vibration repeats peaks of one height, so which of them is "the"
    maximum flips under rounding-level changes of the input (the template's rpm and Hz
    are not exact in binary); the factors, forces and verdicts do not.
    """
    data = result.model_dump(mode="json")
    data["quantities"] = {k: q for k, q in data["quantities"].items() if q["unit"] != "s"}
    for table in data["tables"]:
        keep = [0] + [i for i, unit in enumerate(table["units"]) if i and unit != "s"]
        table["rows"] = [[row[i] for i in keep] for row in table["rows"]]
    data["verdicts"] = [(v["check"], v["status"], v["margin"]) for v in data["verdicts"]]
    data["warnings"] = len(data["warnings"])
    return data


def _approx_equal(a, b, rel: float = 1e-12) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_approx_equal(a[k], b[k], rel) for k in a)
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(_approx_equal(x, y, rel) for x, y in
                                        zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=rel, abs_tol=1e-12)
    return a == b


def test_template_units_are_converted_once(fill_template, example_data):
    loaded = read_workbook(fill_template(example_data))
    c = loaded.crane
    assert c.masses.items[0].mass_kg == pytest.approx(12000.0)
    assert c.masses.drive_inertia_kg_m2 == pytest.approx(450000.0)
    assert c.drives[0].speed_rad_s == pytest.approx(0.0105, rel=1e-13)
    assert c.configurations[0].omega1_rad_s == pytest.approx(
        example_data["configurations"][0]["omega1_rad_s"], rel=1e-13)
    assert c.masses.hook_block_mass_kg == pytest.approx(400.0)
    assert [m.at_load_radius for m in c.masses.items] == [
        bool(m.get("at_load_radius")) for m in example_data["masses"]["items"]]
    assert c.design.drive_torque_limit_nm == pytest.approx(400000.0)


def test_a_unit_changed_in_the_header_is_the_unit_read(fill_template, example_data):
    def to_kg_and_rad_s(wb):
        masses = wb["Masses"]
        masses["C6"] = "Mass [kg]"
        for row in range(7, 7 + len(example_data["masses"]["items"])):
            masses.cell(row=row, column=3).value *= 1000
        configurations = wb["Configurations"]
        configurations["F4"] = "ω1 [Hz]"
        for row in range(5, 13):
            configurations.cell(row=row, column=6).value /= 2 * math.pi
        wb["Drives"]["C4"] = "Speed [°/s]"
        for row in range(5, 12):
            wb["Drives"].cell(row=row, column=3).value *= 180 / math.pi  # rad/s → °/s

    loaded = read_workbook(fill_template(example_data, edit=to_kg_and_rad_s))
    assert loaded.crane.masses.items[2].mass_kg == pytest.approx(6000.0)
    assert loaded.crane.configurations[3].omega1_rad_s == pytest.approx(
        example_data["configurations"][3]["omega1_rad_s"], rel=1e-12)
    assert [i.mass_kg for i in loaded.crane.masses.items] == pytest.approx(
        [i["mass_kg"] for i in example_data["masses"]["items"]], rel=1e-12)
    assert loaded.crane.drives[6].speed_rad_s == pytest.approx(0.042, rel=1e-12)


def test_every_value_keeps_the_cell_it_came_from():
    loaded = read_workbook(EXAMPLE_XLSX)
    where = loaded.locations
    assert where["crane.manufacturer"] == "'Crane'!C4"
    assert where["masses.drive_inertia_kg_m2"] == "'Masses'!C4"
    assert where["masses.items[0].mass_kg"] == "'Masses'!C7"
    assert where["masses.items[7].radius_m"] == "'Masses'!D14"
    assert where["drives[6].acceleration_rad_s2"] == "'Drives'!D11"
    assert where["configurations[0].omega1_rad_s"] == "'Configurations'!F5"
    assert where["analysis.coast_times_s[10]"] == "'Analysis'!B19"
    assert where["design.phi5_assumed"] == "'Design'!C4"
    crane = loaded.crane.model_dump()
    # every location names a value that is in the crane definition
    for path in where:
        assert _lookup(crane, path) is not None, path


def _lookup(data, path: str):
    import re

    for part in re.findall(r"[^.\[\]]+|\[\d+\]", path):
        data = data[int(part[1:-1])] if part.startswith("[") else data[part]
    return data


def test_the_input_workbook_is_never_written(tmp_path):
    path = tmp_path / "crane.xlsx"
    path.write_bytes(EXAMPLE_XLSX.read_bytes())
    os.utime(path, ns=(1_600_000_000_000_000_000, 1_600_000_000_000_000_000))
    before = (path.read_bytes(), path.stat().st_mtime_ns)
    read_workbook(path)
    assert main(["validate", str(path)]) == 0
    assert (path.read_bytes(), path.stat().st_mtime_ns) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["crane.xlsx"]


def test_the_input_workbook_is_read_when_it_is_read_only_on_disk(tmp_path):
    path = tmp_path / "crane.xlsx"
    path.write_bytes(EXAMPLE_XLSX.read_bytes())
    path.chmod(0o444)
    try:
        assert read_workbook(path).crane.crane.model == "TC 12/75 example"
    finally:
        path.chmod(0o644)


def _as_xlsm(xlsx: bytes) -> bytes:
    """A macro-enabled workbook: the macro content type and a VBA project part."""
    source = zipfile.ZipFile(io.BytesIO(xlsx))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as target:
        for info in source.infolist():
            data = source.read(info.filename)
            if info.filename == "[Content_Types].xml":
                data = data.replace(
                    b"application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml",
                    b"application/vnd.ms-excel.sheet.macroEnabled.main+xml",
                ).replace(b"<Default ", b'<Default Extension="bin" ContentType='
                          b'"application/vnd.ms-office.vbaProject"/><Default ', 1)
            if info.filename == "xl/_rels/workbook.xml.rels":
                data = data.replace(b"</Relationships>", b'<Relationship Id="rIdVBA" Type='
                                    b'"http://schemas.microsoft.com/office/2006/relationships/'
                                    b'vbaProject" Target="vbaProject.bin"/></Relationships>')
            target.writestr(info.filename, data)
        # not a real VBA project: a macro that would leave a trace if anything ran it
        target.writestr("xl/vbaProject.bin", b"Sub Auto_Open(): Kill \"crane.xlsx\": End Sub")
    return out.getvalue()


def test_an_xlsm_is_read_for_its_data_and_its_macros_are_not_run(tmp_path, registry):
    path = tmp_path / "crane.xlsm"
    path.write_bytes(_as_xlsm(EXAMPLE_XLSX.read_bytes()))
    assert openpyxl.load_workbook(path, keep_vba=True).vba_archive is not None  # a real xlsm
    loaded = read_input(path, registry)
    assert loaded.crane == read_json(EXAMPLE_JSON).crane
    assert loaded.file_name == "crane.xlsm"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["crane.xlsm"]


def test_validate_reports_a_good_workbook(capsys):
    assert main(["validate", str(EXAMPLE_XLSX)]) == 0
    out = capsys.readouterr().out
    assert "valid" in out and "8 configurations" in out and "7 drives" in out


def test_validate_lists_every_problem_and_exits_2(capsys):
    assert main(["validate", str(TEMPLATE)]) == 2
    err = capsys.readouterr().err
    for where in ["'Crane'!C4", "'Crane'!C5", "'Crane'!C6", "'Masses'!B6:E7",
                  "'Drives'!B4:H5", "'Configurations'!B4:I5", "'Design'!C4"]:
        assert where in err
    assert "Traceback" not in err


def test_run_reads_a_workbook_and_writes_the_summary(tmp_path, capsys):
    out = tmp_path / "summary.json"
    assert main(["run", str(EXAMPLE_XLSX), "--json", str(out)]) in (0, 1)
    summary = json.loads(out.read_text("utf-8"))
    assert summary["provenance"]["input"]["reader"].startswith("workbook")
    assert CraneDefinition.model_validate(summary["crane"]) == read_json(EXAMPLE_JSON).crane


def test_the_example_workbook_shows_the_template_units_where_exact():
    wb = openpyxl.load_workbook(EXAMPLE_XLSX)
    assert wb["Masses"]["C6"].value == "Mass [t]" and wb["Masses"]["C7"].value == 12
    assert wb["Masses"]["B4"].value == "Drive inertia [t·m²]"
    assert wb["Design"]["B5"].value == "Drive torque limit [kN·m]"
    # 0.0105 rad/s is no short number in rpm, so the column is written in rad/s
    assert wb["Drives"]["C4"].value == "Speed [rad/s]"
    assert wb["Configurations"]["F4"].value == "ω1 [rad/s]"


def test_reading_a_path_that_does_not_exist_is_a_located_error(tmp_path, registry):
    from loadcheck.errors import InputError

    with pytest.raises(InputError, match="file not found"):
        read_input(tmp_path / "nothing.xlsx", registry)
    with pytest.raises(InputError, match="cannot be read"):
        read_workbook(tmp_path / "nothing.xlsx")


def test_read_input_with_a_layout_option_as_text(registry, tmp_path):
    layout = REPO / "templates" / "loadcheck-template-v1.layout.toml"
    loaded = read_input(EXAMPLE_XLSX, registry, {"layout": str(layout)})
    assert "loadcheck-template-v1.layout.toml" in loaded.reader
    assert loaded.crane == read_json(EXAMPLE_JSON).crane
    assert Path(layout).exists()


def test_a_workbook_saved_by_libreoffice_before_the_hook_block_and_basis_is_refused_located(
        registry):
    """The example workbook with two cells made formulas, saved by LibreOffice Calc 7.4,
    predates the hook block ('Masses'!C3) and the static acceleration basis
    ('Design'!C6, where it has the method options' title) and who accepted the binding
    method ('Design'!C7, where it has the options' header): refused with every place
    named, nothing read silently. (Re-saving the fixture needs LibreOffice, which this
    machine lacks; its formula results are read as before up to these two cells.)"""
    from loadcheck.errors import InputError

    from .conftest import FIXTURES

    path = FIXTURES / "libreoffice-saved.xlsx"
    import zipfile

    assert b"LibreOffice" in zipfile.ZipFile(path).read("docProps/app.xml")
    with pytest.raises(InputError) as caught:
        read_input(path, registry)
    found = {p.location: p.message for p in caught.value.problems}
    assert set(found) == {"'Masses'!B3", "'Design'!B6", "'Design'!B7"}
    assert "Static acceleration basis" in found["'Design'!B6"]
    assert "Binding method accepted by" in found["'Design'!B7"]
