"""Exports engineers use: one CSV per method, or one workbook with a sheet per method.

The columns are `LoadSummary.columns` and the rows `LoadSummary.rows` (the same as
`LoadSummary.table` gives as arrays). One row per configuration × drive: ``configuration``,
``drive``, ``status``, the
configuration's own inputs (load_kg, radius_m, rope_length_m, omega1_rad_s,
omega2_rad_s, structure_stiffness_n_per_m, structure_mass_kg), every factor under its
name, then the quantities under their names (the method's, the core's design torque,
boom-tip deflection and swing angle, and the rigid-body kinematics), and ``reason``
(why a case errored or does not apply). Plain numbers in SI units, as in the names,
with full precision in the CSV (the shortest text that reads back to the same float).
The workbook has the same columns with the unit of each in a second header row; its
numbers carry 16 significant digits (openpyxl's number format: within 1e-15 relative).
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import re
import stat
from collections.abc import Sequence
from pathlib import Path

from loadcheck.errors import OutputError
from loadcheck.results import LoadSummary
from loadcheck.spreadsheet_text import csv_text


def file_stem(method_id: str) -> str:
    """``iso8686-3:2018`` → ``iso8686-3_2018`` (no ':' in file or sheet names)."""
    return method_id.replace(":", "_")


def csv_bytes(summary: LoadSummary, method_id: str) -> bytes:
    """One method's results as CSV (UTF-8, comma-separated, a header row)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([csv_text(name) for name in summary.columns(method_id)[0]])
    writer.writerows(zip(*(_csv_cells(column) for column in summary.column_values(method_id)),
                         strict=True))
    return buffer.getvalue().encode("utf-8")


def _csv_cells(values: list[object]) -> list[object]:
    """One column's CSV fields: a float as the shortest text that reads back to it, text
    kept as text (`csv_text`), empty for None."""
    return ["" if v is None else repr(v) if isinstance(v, float)
            else csv_text(v) if isinstance(v, str) else v for v in values]


def unique_names(stems: Sequence[str], limit: int, suffix: str = "") -> list[str]:
    """`stems` cut to `limit` characters (with `suffix`), unique without regard to case.

    A name that would repeat another (in any case: Windows, macOS and Excel see ``A`` and
    ``a`` as one) gets ``~2``, ``~3`` … at its end, inside the limit.
    """
    taken: set[str] = set()
    names = []
    for stem in stems:
        name, number = stem[:limit] + suffix, 1
        while name.casefold() in taken:
            number += 1
            mark = f"~{number}"
            name = stem[:limit - len(mark)] + mark + suffix
        taken.add(name.casefold())
        names.append(name)
    return names


def csv_names(method_ids: Sequence[str]) -> dict[str, str]:
    """Method id → its CSV file name, unique without regard to case."""
    return dict(zip(method_ids, unique_names([file_stem(m) for m in method_ids], 200, ".csv"),
                    strict=True))


def csv_files(summary: LoadSummary) -> dict[str, bytes]:
    """File name → content, one CSV per method."""
    names = csv_names([m.id for m in summary.methods])
    return {names[m.id]: csv_bytes(summary, m.id) for m in summary.methods}


MAX_SHEET_DATA_ROWS = 1_048_576 - 2
"""Excel's 1,048,576 rows a sheet, less the two header rows: a method with more cases
continues on further sheets (``…~2``), so no row is lost."""
MAX_SHEET_COLUMNS = 16_384
MAX_CELL_TEXT = 32_767
"""Excel's limits: columns a sheet, characters a cell."""
SHEET_NAME_CHARACTERS = 31
_SHEET_FORBIDDEN = re.compile(r"[\\/?*\[\]:]")


def sheet_plan(summary: LoadSummary, max_rows: int = MAX_SHEET_DATA_ROWS
               ) -> list[tuple[str, str, int, int]]:
    """(sheet name, method id, first row, end row) for every sheet of the workbook."""
    parts: list[tuple[str, int, int]] = []
    cases = len(summary.cases.configuration)
    for method in summary.methods:
        starts = range(0, max(cases, 1), max_rows)
        parts.extend((method.id, start, min(start + max_rows, cases)) for start in starts)
    stems = []
    for method_id, start, _end in parts:
        stem = _SHEET_FORBIDDEN.sub("_", file_stem(method_id))
        stems.append(stem if start == 0 else f"{stem[:SHEET_NAME_CHARACTERS - 8]}"
                     f"~p{start // max_rows + 1}")
    names = unique_names(stems, SHEET_NAME_CHARACTERS)
    return [(name, m, a, b) for name, (m, a, b) in zip(names, parts, strict=True)]


def _xlsx_text(text: str, where: str) -> str:
    """Text as a cell can hold it: characters XML forbids escaped visibly (``\\x1b``)."""
    from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE

    text = ILLEGAL_CHARACTERS_RE.sub(lambda m: f"\\x{ord(m.group()):02x}", text)
    if len(text) > MAX_CELL_TEXT:
        raise OutputError(f"XLSX: {where} holds {len(text):,} characters, more than the "
                          f"{MAX_CELL_TEXT:,} an Excel cell can; nothing was written. Leave "
                          "out --xlsx and use the JSON or CSV")
    return text


def xlsx_bytes(summary: LoadSummary, max_rows: int = MAX_SHEET_DATA_ROWS) -> bytes:
    """Every method's results as one workbook: a sheet per method (more when it has more
    cases than a sheet holds), every text an explicit string (never a formula).

    Row 1 holds the column names, row 2 the units; cell A2, under ``configuration``
    (which has no unit), names the full method id and the part of its rows.
    """
    from openpyxl import Workbook  # only when a workbook is asked for
    from openpyxl.cell import WriteOnlyCell

    workbook = Workbook(write_only=True)
    workbook.properties.created = summary.provenance.created.replace(tzinfo=None)
    workbook.properties.modified = workbook.properties.created
    workbook.properties.creator = f"loadcheck {summary.provenance.loadcheck_version}"
    workbook.properties.identifier = summary.provenance.run_id or None
    workbook.properties.keywords = f"input sha256 {summary.provenance.input.sha256}"
    plan = sheet_plan(summary, max_rows)
    parts_of: dict[str, int] = {}
    for _name, method_id, _a, _b in plan:
        parts_of[method_id] = parts_of.get(method_id, 0) + 1
    part_number: dict[str, int] = {}
    for name, method_id, first, end in plan:
        sheet = workbook.create_sheet(name)
        names, units = summary.columns(method_id)
        if len(names) > MAX_SHEET_COLUMNS:
            raise OutputError(f"XLSX: the method {method_id} has {len(names):,} columns, more "
                              f"than the {MAX_SHEET_COLUMNS:,} of an Excel sheet; nothing was "
                              "written. Leave out --xlsx and use the JSON or CSV")
        part_number[method_id] = part_number.get(method_id, 0) + 1
        label = f"method {method_id}"
        if parts_of[method_id] > 1:
            label += (f", part {part_number[method_id]} of {parts_of[method_id]} "
                      f"(cases {first + 1}–{end})")
        unit_row = [f"[{u}]" if u else "" for u in units]
        unit_row[0] = label

        def text_cell(value: str, where: str, sheet: object = sheet) -> WriteOnlyCell:
            cell = WriteOnlyCell(sheet, value=_xlsx_text(value, where))
            cell.data_type = "s"
            return cell

        sheet.append([text_cell(n, f"sheet {name!r} header") for n in names])
        sheet.append([text_cell(u, f"sheet {name!r} header") if u else None
                      for u in unit_row])
        if part_number[method_id] == 1:
            source = summary.rows(method_id)
        for index, row in zip(range(first, end), source, strict=False):
            sheet.append([text_cell(v, f"sheet {name!r} row {index - first + 3}")
                          if isinstance(v, str) else v for v in row])
    buffer = io.BytesIO()
    workbook.save(buffer)
    return buffer.getvalue()


MANIFEST_NAME = "manifest.json"
"""Beside the CSV files in a ``--csv`` folder; ``<workbook>.manifest.json`` beside a
``--xlsx`` workbook."""
MANIFEST_KIND = "loadcheck export manifest"
MAX_MANIFEST_BYTES = 1_000_000


def manifest_bytes(summary: LoadSummary, files: dict[str, bytes]) -> bytes:
    """The manifest of one run's exports: run id, input SHA-256, each file's SHA-256.

    The files themselves keep their one header row; the manifest ties them to the run
    (and to the JSON and PDF of the same run, which carry the same run id).
    """
    prov = summary.provenance
    manifest = {
        "kind": MANIFEST_KIND,
        "manifest_version": 1,
        "run_id": prov.run_id,
        "created": prov.created.isoformat(),
        "loadcheck_version": prov.loadcheck_version,
        "input": {"file_name": prov.input.file_name, "sha256": prov.input.sha256},
        "methods": [m.id for m in summary.methods],
        "files": {name: hashlib.sha256(data).hexdigest() for name, data in files.items()},
    }
    return (json.dumps(manifest, indent=2, ensure_ascii=False) + "\n").encode("utf-8")


def previous_export_files(folder: Path) -> list[str]:
    """The files an earlier run listed in `folder`'s manifest (none when there is no
    readable loadcheck manifest): the set a new run replaces or removes as a whole.

    Only plain names of regular files or links in the folder itself are returned;
    a manifest that is not loadcheck's, too large or not JSON names nothing.
    """
    path = folder / MANIFEST_NAME
    try:
        info = os.lstat(path)
        if not stat.S_ISREG(info.st_mode) or info.st_size > MAX_MANIFEST_BYTES:
            return []
        data = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, ValueError):
        return []
    if not isinstance(data, dict) or data.get("kind") != MANIFEST_KIND:
        return []
    files = data.get("files")
    if not isinstance(files, dict):
        return []
    return [name for name in files if isinstance(name, str) and name.endswith(".csv")
            and name == Path(name).name and not name.startswith(".")
            and name != MANIFEST_NAME]
