"""Writing the loadcheck workbook template — blank, or filled with a crane definition.

The template is drawn from the same layout file the reader reads
(``templates/loadcheck-template-v1.layout.toml``), so the two cannot disagree. Lists
are Excel Tables, every label and header carries its unit, choices have drop-downs,
numbers the model bounds at zero have Excel data validation, and each input shows its
note when selected.

The output is deterministic — the same input gives the same bytes: fixed document
properties, and the zip archive rewritten with fixed timestamps, a fixed part order and
no compression (compressed bytes would depend on the zlib build). That is what lets the
committed ``templates/loadcheck-template.xlsx`` be checked against ``loadcheck template``.

Filled workbooks keep a column in the template's unit when every value is a short
decimal there that converts back to exactly the same SI value (12000 kg → 12 t);
otherwise the column is written in the SI unit of the model (``Mass [kg]``), so a
workbook written from a crane definition reads back to identical numbers.
"""

from __future__ import annotations

import datetime as dt
import io
import math
import re
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from openpyxl import Workbook
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils.cell import (
    column_index_from_string,
    coordinate_from_string,
    get_column_letter,
)
from openpyxl.worksheet.datavalidation import DataValidation
from openpyxl.worksheet.table import Table, TableStyleInfo
from openpyxl.worksheet.worksheet import Worksheet
from openpyxl.writer.excel import ExcelWriter

from loadcheck.crane import Analysis, CraneDefinition
from loadcheck.errors import InputError, Problem
from loadcheck.output import write_bytes_atomic
from loadcheck.readers.fields import FieldSpec, field_spec
from loadcheck.readers.layout import (
    NUMBER_COLUMN,
    CellSpec,
    Layout,
    TableSpec,
    builtin_layout,
    column_field,
)
from loadcheck.spreadsheet_text import keep_text
from loadcheck.units import RATIO, conversion

DOCUMENT_DATE = dt.datetime(2024, 1, 1)
"""The created/modified date written into every template (keeps the bytes fixed)."""
ZIP_DATE = (1980, 1, 1, 0, 0, 0)
VALIDATION_ROWS = 1000
"""Rows below a table header that carry its drop-downs and checks."""
INPUT_FILL = PatternFill("solid", fgColor="FFF2CC")
TITLE_FONT = Font(bold=True, size=14)
BOLD = Font(bold=True)
NOTE_FONT = Font(italic=True, color="595959")
INSTRUCTION_WIDTH = 110
SIGNIFICANT_DIGITS = 10


def _index(ref: str) -> tuple[int, int]:
    letter, row = coordinate_from_string(ref)
    return row, column_index_from_string(letter)


def _header_text(name: str, unit: str | None) -> str:
    return f"{name} [{unit}]" if unit is not None else name


def _short(value: float) -> bool:
    """True when the value needs at most `SIGNIFICANT_DIGITS` digits (12, 0.7, 1.9729)."""
    return float(f"{value:.{SIGNIFICANT_DIGITS}g}") == value


def _unit_for_values(fs: FieldSpec, preferred: str | None, values: Sequence[float]) -> str | None:
    """The template's unit if all values read back exactly in it, else the SI unit."""
    if fs.quantity is None:
        return None
    unit = preferred if preferred is not None else (
        "-" if fs.quantity is RATIO else fs.quantity.si_label)
    convert = conversion(unit, fs.quantity)
    for value in values:
        shown = convert.from_si(value)
        if not math.isfinite(shown) or convert.to_si(shown) != value or not _short(shown):
            return fs.quantity.si_label
    return unit


def _cell_value(fs: FieldSpec, unit: str | None, value: Any) -> Any:
    if value is None:
        return None
    if fs.value == "number" and fs.quantity is not None and unit is not None:
        number = conversion(unit, fs.quantity).from_si(float(value))
        return int(number) if number.is_integer() and abs(number) < 2**53 else number
    return value


def _nested(data: Any, path: Sequence[str]) -> Any:
    for part in path:
        if not isinstance(data, dict) or part not in data:
            return None
        data = data[part]
    return data


def _validation(fs: FieldSpec | None, unit: str | None, note: str, title: str
                ) -> DataValidation:
    """Excel's data validation for a field: a drop-down, a bound, or only its note."""
    prompt = note[:255] if note else None
    common: dict[str, Any] = {
        "allow_blank": True,
        "showInputMessage": bool(prompt),
        "promptTitle": title[:32] if prompt else None,
        "prompt": prompt,
    }
    if fs is not None and fs.value == "choice":
        return DataValidation(type="list", formula1='"' + ",".join(fs.choices) + '"',
                              showErrorMessage=True, errorTitle="Not in the list",
                              error="Choose one of: " + ", ".join(fs.choices), **common)
    if fs is not None and fs.value == "number" and fs.lower is not None:
        factor = conversion(unit, fs.quantity).factor if (unit and fs.quantity) else 1.0
        if fs.lower.limit == 0 or factor == 1.0:
            operator = "greaterThanOrEqual" if fs.lower.inclusive else "greaterThan"
            sign = "≥" if fs.lower.inclusive else ">"
            limit = fs.lower.limit / factor
            return DataValidation(type="decimal", operator=operator, formula1=f"{limit:g}",
                                  showErrorMessage=True, errorTitle="Out of range",
                                  error=f"Enter a number {sign} {limit:g}", **common)
    return DataValidation(**common)


class _Sheets:
    """The template's worksheets with their column widths, created in layout order."""

    def __init__(self, workbook: Workbook, layout: Layout):
        self.workbook = workbook
        self.widths: dict[str, dict[int, float]] = {}
        titles = {s.name: s for s in layout.spec.sheets}
        for name in layout.sheet_names_for_writer():
            ws = workbook.create_sheet(name)
            ws.page_setup.orientation = "landscape"  # print each sheet one page wide
            ws.page_setup.fitToWidth = 1
            ws.page_setup.fitToHeight = 0
            ws.sheet_properties.pageSetUpPr.fitToPage = True
            self.widths[name] = {}
            spec = titles.get(name)
            if spec is not None:
                ws["B1"] = spec.title
                ws["B1"].font = TITLE_FONT
                for i, note in enumerate(spec.notes):
                    ws.cell(row=2 + i, column=2, value=note).font = NOTE_FONT

    def __getitem__(self, name: str) -> Worksheet:
        return self.workbook[name]

    def widen(self, sheet: str, column: int, width: float) -> None:
        current = self.widths[sheet].get(column, 0.0)
        self.widths[sheet][column] = max(current, min(width, 80.0))

    def apply_widths(self) -> None:
        for name, widths in self.widths.items():
            ws = self.workbook[name]
            for column, width in sorted(widths.items()):
                ws.column_dimensions[get_column_letter(column)].width = width


def _write_instructions(ws: Worksheet, layout: Layout, sheets: _Sheets) -> None:
    version = layout.spec.template_version
    ws["B1"] = layout.spec.title
    ws["B1"].font = TITLE_FONT
    if version is not None:
        row, column = _index(version.cell)
        if version.label_cell is not None:
            label_row, label_column = _index(version.label_cell)
            ws.cell(row=label_row, column=label_column, value=version.label).font = BOLD
            sheets.widen(ws.title, label_column, len(version.label) + 2)
        ws.cell(row=row, column=column, value=version.value).font = BOLD
    start = 5
    for i, line in enumerate(layout.spec.instructions):
        row = start + i
        cell = ws.cell(row=row, column=2, value=line)
        cell.alignment = Alignment(wrap_text=True, vertical="top")
        ws.merge_cells(start_row=row, start_column=2, end_row=row, end_column=12)
        ws.row_dimensions[row].height = 15 * max(1, math.ceil(len(line) / INSTRUCTION_WIDTH))


def _write_cell(sheets: _Sheets, spec: CellSpec, crane_data: dict[str, Any] | None) -> None:
    ws = sheets[spec.sheet]
    path = tuple(spec.field.split("."))
    fs = field_spec(path)
    value = _nested(crane_data, path) if crane_data is not None else None
    unit = spec.unit if fs.quantity is not None else None
    if fs.quantity is not None and value is not None:
        unit = _unit_for_values(fs, spec.unit, [float(value)])
    elif fs.quantity is RATIO and unit is None:
        unit = "-"
    row, column = _index(spec.cell)
    label = spec.labels[0] if spec.labels else path[-1]
    if spec.label_cell is not None:
        label_row, label_column = _index(spec.label_cell)
        text = _header_text(label, unit)
        ws.cell(row=label_row, column=label_column, value=text).font = BOLD
        sheets.widen(spec.sheet, label_column, len(text) + 2)
    cell = ws.cell(row=row, column=column, value=_cell_value(fs, unit, value))
    cell.fill = INPUT_FILL
    sheets.widen(spec.sheet, column, 40 if fs.value == "text" else 16)
    if spec.note:
        ws.cell(row=row, column=column + 1, value=spec.note).font = NOTE_FONT
    validation = _validation(fs, unit, spec.note or fs.description, label)
    ws.add_data_validation(validation)
    validation.add(spec.cell)


def _table_rows(spec: TableSpec, crane_data: dict[str, Any] | None) -> list[dict[str, Any]]:
    path = tuple(spec.field.split("."))
    value = _nested(crane_data, path) if crane_data is not None else None
    if spec.shape == "rows":
        return list(value or [])
    if spec.shape == "values":
        return [{"value": v} for v in (value or [])]
    if spec.shape == "grouped":
        parents = _nested(crane_data, path[:-1]) if crane_data is not None else None
        return [{**entry, spec.key or "": parent.get(spec.key), NUMBER_COLUMN: k + 1}
                for parent in (parents or []) for k, entry in
                enumerate(parent.get(path[-1]) or [])]
    return [{"method": method, "option": option, "value": option_value}
            for method, options in (value or {}).items()
            for option, option_value in options.items()]


def _write_table(sheets: _Sheets, spec: TableSpec, crane_data: dict[str, Any] | None) -> None:
    ws = sheets[spec.sheet]
    header_row, first_column = _index(spec.header_cell)
    rows = _table_rows(spec, crane_data)
    if spec.title:
        ws.cell(row=header_row - 1, column=first_column, value=spec.title).font = BOLD
    for offset, column in enumerate(spec.columns):
        index = first_column + offset
        fs = column_field(spec, column)
        values = [row.get(column.field) for row in rows]
        unit = column.unit
        if fs is not None and fs.quantity is not None:
            numbers = [float(v) for v in values if v is not None]
            unit = _unit_for_values(fs, column.unit, numbers)
        header = _header_text(column.headers[0], unit)
        ws.cell(row=header_row, column=index, value=header).font = BOLD
        sheets.widen(spec.sheet, index, max(column.width or 0, len(header) + 4))
        for i, value in enumerate(values):
            shown = _cell_value(fs, unit, value) if fs is not None else value
            ws.cell(row=header_row + 1 + i, column=index, value=shown)
        for i in range(max(1, len(rows))):
            ws.cell(row=header_row + 1 + i, column=index).fill = INPUT_FILL
        note = column.note or (fs.description if fs is not None else "")
        validation = _validation(fs, unit, note, column.headers[0])
        if spec.shape == "grouped" and column.field == NUMBER_COLUMN:
            validation = DataValidation(
                type="whole", operator="greaterThanOrEqual", formula1="1", allow_blank=True,
                showErrorMessage=True, errorTitle="Not a mode number",
                error="Enter a whole number 1, 2, …", showInputMessage=bool(note),
                promptTitle=column.headers[0][:32], prompt=note[:255] or None)
        ws.add_data_validation(validation)
        letter = get_column_letter(index)
        validation.add(f"{letter}{header_row + 1}:{letter}{header_row + VALIDATION_ROWS}")
    last_column = get_column_letter(first_column + len(spec.columns) - 1)
    last_row = header_row + max(1, len(rows))
    if spec.table is not None:
        table = Table(displayName=spec.table,
                      ref=f"{get_column_letter(first_column)}{header_row}:{last_column}{last_row}")
        table.tableStyleInfo = TableStyleInfo(name="TableStyleLight9", showRowStripes=True)
        ws.add_table(table)


def _text_stays_text(workbook: Workbook) -> None:
    """Every text cell an explicit string: a name such as ``=1+2`` is never a formula
    (`loadcheck.spreadsheet_text`); the template itself writes no formulas."""
    for ws in workbook.worksheets:
        # ws._cells holds only the cells that exist; iter_rows() would create the rest
        for cell in ws._cells.values():
            keep_text(cell)


def template_workbook(crane: CraneDefinition | None = None,
                      layout: Layout | None = None) -> Workbook:
    """The template as an openpyxl workbook; blank (with the analysis defaults) or filled."""
    layout = layout or builtin_layout()
    if crane is not None:
        crane_data: dict[str, Any] = crane.model_dump(mode="json", exclude_none=True)
    else:
        crane_data = {"analysis": Analysis().model_dump(mode="json")}
    workbook = Workbook()
    workbook.remove(workbook.active)
    sheets = _Sheets(workbook, layout)
    if layout.spec.template_version is not None:
        _write_instructions(sheets[layout.spec.template_version.sheet], layout, sheets)
    for cell_spec in layout.spec.cells:
        _write_cell(sheets, cell_spec, crane_data)
    for table_spec in layout.spec.tables:
        _write_table(sheets, table_spec, crane_data)
    sheets.apply_widths()
    for table_spec in layout.spec.tables:
        ws = sheets[table_spec.sheet]
        if ws.freeze_panes is None and len(
                [t for t in layout.spec.tables if t.sheet == table_spec.sheet]) == 1:
            row, _ = _index(table_spec.header_cell)
            ws.freeze_panes = f"A{row + 1}"
    _text_stays_text(workbook)
    properties = workbook.properties
    properties.creator = "loadcheck"
    properties.lastModifiedBy = None
    properties.title = layout.spec.title if crane is None else \
        f"{crane.crane.manufacturer} {crane.crane.model}"
    properties.created = DOCUMENT_DATE
    properties.modified = DOCUMENT_DATE
    return workbook


def _inexact_numbers(workbook: Workbook) -> dict[str, dict[str, str]]:
    """Numbers openpyxl would round: worksheet part → {cell: shortest exact text}.

    openpyxl writes numbers with 16 significant digits, which loses the last bit of some
    doubles (1.5660459763365826 → 1.566045976336583); Excel itself keeps 17.
    """
    out: dict[str, dict[str, str]] = {}
    for index, ws in enumerate(workbook.worksheets, start=1):
        # ws._cells holds only the cells that exist; iter_rows() would create the rest
        for cell in ws._cells.values():
            value = cell.value
            if isinstance(value, float) and float(f"{value:.16g}") != value:
                out.setdefault(f"xl/worksheets/sheet{index}.xml", {})[
                    cell.coordinate] = repr(value)
    return out


def _exact(xml: bytes, numbers: dict[str, str]) -> bytes:
    text = xml.decode("utf-8")
    for coordinate, number in numbers.items():
        text, count = re.subn(rf'(<c r="{coordinate}"[^>]*>)<v>[^<]*</v>',
                              lambda m, n=number: f"{m.group(1)}<v>{n}</v>", text, count=1)
        if count != 1:
            raise RuntimeError(f"openpyxl wrote no number for cell {coordinate}")
    return text.encode("utf-8")


def deterministic_bytes(workbook: Workbook) -> bytes:
    """The workbook as .xlsx bytes that depend only on its content, numbers exact."""
    inexact = _inexact_numbers(workbook)
    first = io.BytesIO()
    archive = zipfile.ZipFile(first, "w", zipfile.ZIP_STORED)
    ExcelWriter(workbook, archive).save()  # closes the archive; sets no time stamp
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(first.getvalue())) as source, \
            zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as target:
        for info in source.infolist():
            fixed = zipfile.ZipInfo(info.filename, date_time=ZIP_DATE)
            fixed.compress_type = zipfile.ZIP_STORED
            fixed.create_system = 0
            fixed.external_attr = 0
            data = source.read(info.filename)
            if info.filename in inexact:
                data = _exact(data, inexact[info.filename])
            target.writestr(fixed, data)
    return out.getvalue()


def template_bytes(crane: CraneDefinition | None = None, layout: Layout | None = None) -> bytes:
    """The bytes ``loadcheck template`` writes (filled when `crane` is given)."""
    return deterministic_bytes(template_workbook(crane, layout))


def write_template(path: Path, crane: CraneDefinition | None = None,
                   layout: Layout | None = None) -> None:
    """Write the template to `path` atomically; a filled one only when it reads back.

    A filled template is read again, in memory, before it is written: when the crane
    it reads back to is not `crane` (a value or name the workbook reader takes
    otherwise), nothing is written and every difference is named.
    """
    data = template_bytes(crane, layout)
    if crane is not None:
        check_round_trip(data, crane, str(path), layout)
    write_bytes_atomic(Path(path), data)


def check_round_trip(data: bytes, crane: CraneDefinition, file: str,
                     layout: Layout | None = None) -> None:
    """Refuse a filled template that would not read back to `crane` (`InputError`)."""
    from loadcheck.readers.workbook import parse_workbook

    try:
        back = parse_workbook(data, file, layout or builtin_layout()).crane
    except InputError as exc:
        raise InputError(file, [Problem(
            "", "the crane definition cannot be written as a template that reads back "
            "to the same crane; nothing was written. The workbook reader would say:"),
            *exc.problems]) from None
    differences = _differences(crane.model_dump(mode="json"), back.model_dump(mode="json"))
    if differences:
        raise InputError(file, [Problem(path, f"{want!r} would read back as {got!r}; "
                                        "nothing was written (keep the JSON as the input)")
                                for path, want, got in differences[:20]])


def _differences(want: Any, got: Any, path: str = "") -> list[tuple[str, Any, Any]]:
    if isinstance(want, dict) and isinstance(got, dict):
        return [d for key in sorted(set(want) | set(got))
                for d in _differences(want.get(key), got.get(key),
                                      f"{path}.{key}" if path else key)]
    if isinstance(want, list) and isinstance(got, list) and len(want) == len(got):
        return [d for i, (a, b) in enumerate(zip(want, got, strict=True))
                for d in _differences(a, b, f"{path}[{i}]")]
    return [] if want == got else [(path, want, got)]
