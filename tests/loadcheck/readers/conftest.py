"""Fixtures of the workbook reader tests: the committed template, filled by openpyxl."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import openpyxl
import pytest

REPO = Path(__file__).resolve().parents[3]
TEMPLATE = REPO / "templates" / "loadcheck-template.xlsx"
EXAMPLE_XLSX = REPO / "templates" / "example-crane.xlsx"
FIXTURES = Path(__file__).resolve().parent / "fixtures"

# The template's units, converted by hand here (not by loadcheck.units) so that the
# round trip checks the reader's conversions independently.
KG_PER_T = 1000.0
RAD_S_PER_RPM = 2 * math.pi / 60
RAD_S_PER_HZ = 2 * math.pi
NM_PER_KNM = 1000.0
N_PER_M_PER_KN_PER_M = 1000.0


def _write_table(ws: Any, table: str, header_row: int, first_col: int,
                 rows: list[list[Any]]) -> None:
    for i, values in enumerate(rows):
        for j, value in enumerate(values):
            ws.cell(row=header_row + 1 + i, column=first_col + j).value = value
    tab = ws.tables[table]
    min_col, _, max_col, _ = openpyxl.utils.cell.range_boundaries(tab.ref)
    last = header_row + max(1, len(rows))
    tab.ref = (f"{openpyxl.utils.get_column_letter(min_col)}{header_row}:"
               f"{openpyxl.utils.get_column_letter(max_col)}{last}")


def fill_workbook(wb: Any, data: dict[str, Any]) -> None:
    """Type a crane definition (SI, as JSON) into the template, in the template's units."""
    crane = data["crane"]
    ws = wb["Crane"]
    for row, key in enumerate(["manufacturer", "model", "type", "identifier", "revision",
                               "prepared_by", "checked_by", "description"], start=4):
        ws.cell(row=row, column=3).value = crane.get(key)
    for row, key in enumerate(["prepared_date", "checked_date", "approved_by", "approved_date",
                               "document_number"], start=12):
        ws.cell(row=row, column=3).value = crane.get(key)
    _write_table(ws, "RevisionHistory", 19, 2, [
        [r["revision"], r.get("date"), r.get("description")]
        for r in crane.get("revision_history", [])])
    ws = wb["Masses"]
    ws["C4"] = data["masses"].get("drive_inertia_kg_m2", 0.0) / KG_PER_T
    ws["C3"] = data["masses"].get("hook_block_mass_kg", 0.0) / KG_PER_T
    _write_table(ws, "MassItems", 6, 2, [
        [m["name"], m["mass_kg"] / KG_PER_T, m.get("radius_m"),
         "yes" if m.get("at_load_radius") else None] for m in data["masses"]["items"]
    ])
    _write_table(wb["Drives"], "Drives", 4, 2, [
        [d["name"], d["speed_rad_s"], d["acceleration_rad_s2"],
         d.get("profile"), d.get("jerk_time_s"), d.get("character")]
        for d in data["drives"]
    ])
    def per(value: float | None, factor: float) -> float | None:
        return None if value is None else value / factor

    _write_table(wb["Configurations"], "Configurations", 4, 2, [
        [c["name"], c["load_kg"] / KG_PER_T, c["radius_m"], c["rope_length_m"],
         c.get("omega1_rad_s"), c.get("omega2_rad_s"),
         per(c.get("structure_stiffness_n_per_m"), N_PER_M_PER_KN_PER_M),
         per(c.get("structure_mass_kg"), KG_PER_T)]
        for c in data.get("configurations", [])
    ])
    _write_table(wb["Modes"], "Modes", 7, 2, [
        [c["name"], k + 1, m["omega_rad_s"] / RAD_S_PER_HZ, m["phi_s"], m["gamma"]]
        for c in data.get("configurations", [])
        for k, m in enumerate(c.get("structure_modes", []))])
    working_range = data.get("working_range")
    if working_range is not None:
        ws = wb["Working range"]
        _write_table(ws, "LoadChart", 6, 2, [[p["radius_m"], p["load_kg"] / KG_PER_T]
                                             for p in working_range["load_chart"]])
        _write_table(ws, "Structure", 6, 5, [
            [p["radius_m"], per(p.get("stiffness_n_per_m"), N_PER_M_PER_KN_PER_M),
             per(p.get("mass_kg"), KG_PER_T)] for p in working_range["structure"]])
        _write_table(wb["Modes"], "RangeModes", 7, 9, [
            [p["radius_m"], k + 1, m["omega_rad_s"] / RAD_S_PER_HZ, m["phi_s"], m["gamma"]]
            for p in working_range["structure"] for k, m in enumerate(p.get("modes", []))])
        _write_table(ws, "Radii", 6, 9, [[r] for r in working_range["radii_m"]])
        _write_table(ws, "LoadFractions", 6, 11,
                     [[f] for f in working_range.get("load_fractions", [])])
        _write_table(ws, "RopeLengths", 6, 13, [[r] for r in working_range["rope_lengths_m"]])
    analysis = data.get("analysis", {})
    ws = wb["Analysis"]
    if "duration_s" in analysis:
        ws["C4"] = analysis["duration_s"]
    if "damping_ratio" in analysis:
        ws["C5"] = analysis["damping_ratio"]
    if "coast_time_search" in analysis:
        ws["C6"] = analysis["coast_time_search"]
    if "coast_times_s" in analysis:
        for row in range(9, 9 + 30):
            ws.cell(row=row, column=2).value = None
        _write_table(ws, "CoastTimes", 8, 2, [[t] for t in analysis["coast_times_s"]])
    ws = wb["Design"]
    ws["C3"] = data["design"].get("proof_method")
    ws["C4"] = data["design"]["phi5_assumed"]
    limit = data["design"].get("drive_torque_limit_nm")
    ws["C5"] = None if limit is None else limit / NM_PER_KNM
    ws["C6"] = data["design"].get("static_acceleration_basis")
    options = [[method, option, value]
               for method, values in data.get("method_options", {}).items()
               for option, value in values.items()]
    _write_table(ws, "MethodOptions", 9, 2, options)


@pytest.fixture
def fill_template(tmp_path: Path) -> Callable[..., Path]:
    """Fill the committed template with a crane definition and save it; return the path."""

    def fill(data: dict[str, Any], name: str = "crane.xlsx",
             edit: Callable[[Any], None] | None = None) -> Path:
        wb = openpyxl.load_workbook(TEMPLATE)
        fill_workbook(wb, data)
        if edit is not None:
            edit(wb)
        path = tmp_path / name
        wb.save(path)
        return path

    return fill


@pytest.fixture
def edit_workbook(tmp_path: Path) -> Callable[..., Path]:
    """Copy a workbook with changes made by openpyxl: edit(source, change) → new path."""

    def edit(source: Path, change: Callable[[Any], None], name: str = "edited.xlsx") -> Path:
        wb = openpyxl.load_workbook(source)
        change(wb)
        path = tmp_path / name
        wb.save(path)
        return path

    return edit


def replace_cell_xml(path: Path, sheet: str, coordinate: str, cell_xml: str) -> Path:
    """Rewrite one cell of a saved workbook as raw XML (what openpyxl cannot write:
    a formula with its cached result, or a cached Excel error value)."""
    import io
    import re
    import zipfile

    wb = openpyxl.load_workbook(path, read_only=True)
    part = f"xl/worksheets/sheet{wb.sheetnames.index(sheet) + 1}.xml"
    wb.close()
    source = zipfile.ZipFile(io.BytesIO(path.read_bytes()))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as target:
        for info in source.infolist():
            data = source.read(info.filename)
            if info.filename == part:
                text = data.decode("utf-8")
                pattern = rf'<c r="{coordinate}"(?:\s[^>]*)?(?:/>|>.*?</c>)'
                text, count = re.subn(pattern, cell_xml, text, count=1, flags=re.S)
                assert count == 1, f"no cell {coordinate} in {part}"
                data = text.encode("utf-8")
            target.writestr(info.filename, data)
    path.write_bytes(out.getvalue())
    return path
