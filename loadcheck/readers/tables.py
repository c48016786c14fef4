"""Reading a table a layout points at: its bounds, header and units, the end and skip
rules, the rows, the checks that nothing is read short or doubled (totals rows, values
below an Excel Table), and a drive's acceleration from its run-up time.

`TableReader` is a part of `loadcheck.readers.extract.WorkbookExtractor`; it uses the
extractor's bookkeeping (`problem`, `_read_into`, `_set` …).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from openpyxl.utils.cell import (
    column_index_from_string,
    coordinate_from_string,
    range_boundaries,
)
from openpyxl.worksheet.worksheet import Worksheet

from loadcheck.readers.cells import CellValueError, is_empty, read_option_value, read_text
from loadcheck.readers.columns import Column
from loadcheck.readers.fields import DERIVED_FIELDS, Loc, field_spec, optional_block
from loadcheck.readers.grid import (
    Grid,
    cell_location,
    lines_text,
    maybe_unsaved,
    quote_sheet,
    range_location,
)
from loadcheck.readers.grouped import GroupedTableReader
from loadcheck.readers.layout import (
    TableSpec,
    column_field,
    describe_headers,
    normalise_header,
    split_path,
    value_aliases,
)
from loadcheck.units import split_unit
from loadcheck.validation import json_path

TOTALS_REL_TOL = 5e-3
"""A totals row's mass may differ from the sum of the items read by its rounding (0.5 %)."""
TOTALS_ABS_TOL_M = 0.05
"""… and its centre of gravity by 5 cm (or 0.5 % of the largest radius)."""

_Line = tuple[int, dict[int, tuple[Any, str]]]


@dataclass(frozen=True)
class _Bounds:
    """Where a table is, in lines (rows when read down) and positions (columns)."""

    header: int
    first_pos: int
    last_pos: int
    first_data: int
    last_data: int
    table: str | None
    below_from: int
    """Last line of the Excel Table's range (values after it are outside)."""


def normalise_marker(text: str) -> str:
    """End-marker text for matching: case, spaces and a trailing colon do not count."""
    return normalise_header(text).rstrip(":").strip()


class TableReader(GroupedTableReader):
    """The table half of the workbook extractor (see the module docstring)."""

    def read_table(self, spec: TableSpec) -> None:
        path = split_path(spec.field)
        if spec.shape == "grouped":
            if spec.optional and not any(ws.title.casefold() == spec.sheet.casefold()
                                         for ws in self.workbook.worksheets):
                return  # a workbook from before the sheet was added: nothing to read
        else:
            self._ensure_parent(path)
        ws = self._sheet_for(path, spec.sheet)
        if ws is None:
            return
        if spec.optional and spec.table is not None and not field_spec(path).required \
                and not any(t.casefold() == spec.table.casefold() for t in ws.tables):
            return  # a workbook from before the table was added: the model's default
        grid = Grid(ws, spec.direction == "across")
        bounds = self._table_bounds(ws, grid, spec)
        if bounds is None:
            self._fail(path)
            return
        self._place(path, grid.span(bounds.header, bounds.first_pos,
                                    max(bounds.last_data, bounds.header), bounds.last_pos))
        columns = self._columns(grid, spec, path, bounds)
        if columns is None:
            self._fail(path)
            return
        lines, marker = self._data_lines(grid, spec, columns, bounds)
        if spec.shape == "rows":
            self._rows(grid, path, columns, lines)
            if marker is not None and path == ("masses", "items") and spec.check_totals:
                self._check_totals(grid, path, columns, marker, len(lines))
        elif spec.shape == "values":
            self._values(grid, path, columns[0], lines, bounds)
        elif spec.shape == "grouped":
            self._grouped(grid, spec, path, columns, lines)
        else:
            self._options(grid, path, columns, lines)
        if bounds.table is not None:
            self._check_below(grid, spec, bounds)

    def _table_bounds(self, ws: Worksheet, grid: Grid, spec: TableSpec) -> _Bounds | None:
        """Where the header and the data of a table are, as the layout says."""
        if spec.table is not None:
            table = next((t for t in ws.tables.values()
                          if t.name.casefold() == spec.table.casefold()), None)
            if table is None:
                names = ", ".join(repr(t.name) for t in ws.tables.values()) or "none"
                self.problem(ws.title, 0, 0, quote_sheet(ws.title),
                             f"missing Excel table {spec.table!r} on sheet {ws.title!r} "
                             f"(tables there: {names}); keep the template's tables and their "
                             "names, and add rows inside them")
                return None
            min_col, min_row, max_col, max_row = range_boundaries(table.ref)
            if table.headerRowCount == 0:
                self.problem(ws.title, min_row, min_col, range_location(
                    ws.title, min_row, min_col, max_row, max_col),
                    f"table {table.name!r} has no header row; switch it on "
                    "(Table Design › Header Row)")
                return None
            totals = int(table.totalsRowCount or 0)
            return _Bounds(min_row, min_col, max_col, min_row + spec.header_rows,
                           max_row - totals, table.name, max_row)
        letter, header_row = coordinate_from_string(spec.header_cell)
        first_col = column_index_from_string(letter)
        header, first_pos = grid.line_pos(header_row, first_col)
        last_pos = first_pos
        for pos in range(first_pos, grid.max_pos() + 1):
            if not is_empty(grid.value(header, pos)[0]):
                last_pos = pos
        if spec.end_row is not None:
            last = spec.end_row
        elif spec.end_column is not None:
            last = column_index_from_string(spec.end_column)
        else:
            last = grid.max_line()
        return _Bounds(header, first_pos, last_pos, header + spec.header_rows, last, None,
                       last)

    def _columns(self, grid: Grid, spec: TableSpec, path: tuple[str, ...],
                 bounds: _Bounds) -> list[Column] | None:
        ws = grid.ws
        header_line = bounds.header
        headers: dict[int, str] = {}
        for pos in range(bounds.first_pos, bounds.last_pos + 1):
            value = grid.value(header_line, pos)[0]
            if not is_empty(value):
                headers[pos] = read_text(value)
        by_name: dict[str, list[int]] = {}
        for pos, text in headers.items():
            by_name.setdefault(normalise_header(split_unit(text)[0]), []).append(pos)
        what = f"table {bounds.table!r}" if bounds.table else \
            f"the table at {spec.header_cell}"
        header_place = grid.span(header_line, bounds.first_pos, header_line, bounds.last_pos)
        header_row, header_col = grid.rc(header_line, bounds.first_pos)
        found: list[Column] = []
        ok = True
        for column_spec in spec.columns:
            fs = column_field(spec, column_spec)
            if column_spec.column is not None:
                index: int | None = column_index_from_string(column_spec.column)
            else:
                matches = sorted({c for h in column_spec.headers
                                  for c in by_name.get(normalise_header(h), [])})
                if len(matches) > 1:
                    row, col = grid.rc(header_line, matches[1])
                    self.problem(ws.title, row, col, cell_location(ws.title, row, col),
                                 f"two columns of {what} are headed "
                                 f"{describe_headers(column_spec.headers)}; keep one")
                    ok = False
                    continue
                index = matches[0] if matches else None
            if index is None:
                if not column_spec.optional:
                    present = ", ".join(repr(h) for h in headers.values()) or "none"
                    self.problem(ws.title, header_row, header_col, header_place,
                                 f"{what} has no {grid.column_word} "
                                 f"{describe_headers(column_spec.headers)}"
                                 f" (headers found: {present})")
                    ok = False
                continue
            unit = None
            if fs is not None and fs.quantity is not None:
                unit_line = header_line
                text = headers.get(index)
                if spec.header_rows == 2:
                    unit_line = header_line + 1
                    below = grid.value(unit_line, index)[0]
                    below_text = None if is_empty(below) else read_text(below)
                    if below_text is not None and split_unit(below_text)[1] is None:
                        below_text = f"[{below_text}]"
                    text = below_text
                row, col = grid.rc(unit_line, index)
                unit, unit_ok = self._unit_for(
                    text, column_spec.unit, fs, ws.title, row, col,
                    "the unit cell" if spec.header_rows == 2 else "the header",
                    column_spec.unit_in_header)
                ok = ok and unit_ok
            found.append(Column(column_spec, index, unit, fs))
        return found if ok else None

    def _data_lines(self, grid: Grid, spec: TableSpec, columns: list[Column],
                    bounds: _Bounds) -> tuple[list[_Line], _Line | None]:
        """The entries of a table: its end and skip rules applied, guesses refused.

        Returns the lines to read and the end-marker line (None if the table ended
        otherwise). A plain range (no Excel Table) with a blank line and values after it
        is an error unless the layout skips blank rows or ends the table before.
        """
        ws = grid.ws
        indices = [c.index for c in columns]
        span = sorted(set(range(bounds.first_pos, bounds.last_pos + 1)) | set(indices))
        markers = {normalise_marker(m) for m in spec.end_marker}
        headings = [re.compile(p, re.IGNORECASE) for p in spec.skip_headings]
        skips = [re.compile(p, re.IGNORECASE) for p in spec.skip_rows]
        lines: list[_Line] = []
        blanks: list[int] = []
        gap_reported = False
        for line in range(bounds.first_data, bounds.last_data + 1):
            values = {pos: grid.value(line, pos) for pos in span}
            cells = {index: values[index] for index in indices}
            filled = [pos for pos in span if not is_empty(values[pos][0])]
            texts = [(pos, text) for pos in filled if isinstance(text := values[pos][0], str)]
            if markers and any(normalise_marker(t) in markers for _, t in texts):
                if bounds.table is not None:
                    self._check_after_marker(grid, bounds, line)
                return lines, (line, cells)
            first_text = texts[0][1] if texts and texts[0][0] == filled[0] else None
            if first_text is not None and any(p.search(first_text) for p in skips):
                continue
            heading = next(((pos, t) for pos, t in texts
                            if any(p.search(t) for p in headings)), None)
            if heading is not None:
                if len(filled) == 1:
                    continue
                row, col = grid.rc(line, heading[0])
                self.problem(ws.title, row, col, cell_location(ws.title, row, col),
                             f"{heading[1]!r} matches a block heading of the layout "
                             f"(skip_headings), but this {grid.line_word} holds other values "
                             f"too; a heading {grid.line_word} holds only its text: move the "
                             "values or change the pattern")
                continue
            if all(is_empty(value) for value, _ in cells.values()):
                for index in indices:
                    if maybe_unsaved(*cells[index]):
                        row, col = grid.rc(line, index)
                        self.result.empty_cells[(ws.title, row, col)] = None
                blanks.append(line)
                continue
            if blanks and bounds.table is None and not spec.skip_blank_rows \
                    and not gap_reported:
                gap_reported = True
                row, col = grid.rc(blanks[0], bounds.first_pos)
                self.problem(
                    ws.title, row, col, grid.span(blanks[0], bounds.first_pos, blanks[-1],
                                                  bounds.last_pos),
                    f"the table at {spec.header_cell} has {lines_text(grid, blanks)} "
                    f"empty, with values below in {grid.line_name(line)}: does the table end "
                    "there or go on? The layout must say: skip_blank_rows = true to read "
                    "on, or end_row / end_column / end_marker to end it (nothing below an end "
                    "is read)")
            blanks = []
            lines.append((line, cells))
        return lines, None

    def _check_after_marker(self, grid: Grid, bounds: _Bounds, marker: int) -> None:
        """Rows of an Excel Table after its end-marker row would not be read: refuse."""
        after = [line for line in range(marker + 1, bounds.last_data + 1)
                 if any(not is_empty(grid.value(line, pos)[0])
                        for pos in range(bounds.first_pos, bounds.last_pos + 1))]
        if not after:
            return
        row, col = grid.rc(after[0], bounds.first_pos)
        self.problem(grid.ws.title, row, col, cell_location(grid.ws.title, row, col),
                     f"{lines_text(grid, after)} of table {bounds.table!r} are below its end "
                     f"marker ({grid.line_name(marker)}), so they would not be read: move "
                     "the end-marker row to the end of the table, or these rows above it")

    def _rows(self, grid: Grid, path: tuple[str, ...], columns: list[Column],
              lines: list[_Line]) -> None:
        ws = grid.ws
        first_col = min(c.index for c in columns)
        last_col = max(c.index for c in columns)
        names: dict[str, int] = {}
        for i, (line, cells) in enumerate(lines):
            self._place((*path, i), grid.span(line, first_col, line, last_col))
            self._set((*path, i), {}, None)
            derived: list[Column] = []
            for column in columns:
                assert column.fs is not None
                if (*path, column.spec.field) in DERIVED_FIELDS:
                    derived.append(column)
                    continue
                value, data_type = cells[column.index]
                loc = (*path, i, column.spec.field)
                row, col = grid.rc(line, column.index)
                self._read_into(loc, ws, row, col, column.fs, column.unit, value,
                                data_type, have_value=True,
                                aliases=value_aliases(column.spec.values))
                if column.spec.field == "name":
                    self._check_unique_name(ws, loc, row, col, names)
                    if path == ("masses", "items"):
                        self._check_not_a_total(ws, loc, row, col)
            for column in derived:
                self._acceleration_from_time(grid, path, i, line, column, cells)
        if not lines and field_spec(path).required:
            self._set_list(path)  # the model then says the list is empty, at the table

    def _acceleration_from_time(self, grid: Grid, path: tuple[str, ...], i: int, line: int,
                                column: Column, cells: dict[int, tuple[Any, str]]) -> None:
        """ω̇ = ω/t_a from a run-up time column (the model's definition of t_a)."""
        assert column.fs is not None
        target = DERIVED_FIELDS[(*path, column.spec.field)]
        loc = (*path, i, target)
        row, col = grid.rc(line, column.index)
        location = cell_location(grid.ws.title, row, col)
        self._place(loc, location)
        value, data_type = cells[column.index]
        if is_empty(value):
            return
        try:
            t_a = self._convert(value, data_type, column.fs, column.unit, {})
        except CellValueError as exc:
            self.problem(grid.ws.title, row, col, location, str(exc))
            self._fail(loc)
            return
        if not t_a > 0:
            self.problem(grid.ws.title, row, col, location,
                         f"the run-up time t_a must be greater than 0 (found {value!r})")
            self._fail(loc)
            return
        speed = self._get((*path, i, "speed_rad_s"))
        if not isinstance(speed, float):
            self._fail(loc)  # the speed's own problem is reported
            return
        acceleration = speed / t_a
        self._set(loc, acceleration, location)
        unit = column.unit.unit if column.unit is not None else "s"
        self.result.cell_texts[json_path(loc)] = (
            f"the cell holds t_a = {value:g} {unit}, so ω̇ = ω/t_a = {acceleration:.6g} rad/s²")

    _TOTALS = re.compile(r"(?:^|\b|(?<=\W))(?:Σ|summe|gesamt|gesamtsumme|gesamtmasse|"
                         r"gesamtgewicht|total|sum|subtotal|zwischensumme)\b", re.IGNORECASE)

    def _check_not_a_total(self, ws: Worksheet, loc: Loc, row: int, column: int) -> None:
        """A mass item named like a totals row would count every mass twice."""
        name = self._get(loc)
        if not isinstance(name, str) or not self._TOTALS.search(name):
            return
        self.problem(ws.title, row, column, cell_location(ws.title, row, column),
                     f"{name!r} looks like a totals row: read as a mass item it would count "
                     "the masses above it twice. If it is a total, end the table before it "
                     "(in a layout: end_marker = [...] or skip_rows; in the template: delete "
                     "the row, loadcheck adds the masses itself); if it is a mass item, "
                     "give it a name that does not say total")
        self._fail(loc[:-1])

    def _check_totals(self, grid: Grid, path: tuple[str, ...], columns: list[Column],
                      marker: _Line, count: int) -> None:
        """The end-marker row's mass and centre of gravity against the items read."""
        line, cells = marker
        by_field = {c.spec.field: c for c in columns}
        items = self._get(path) or []
        masses = [item.get("mass_kg") for item in items if isinstance(item, dict)]
        radii = [item.get("radius_m") for item in items if isinstance(item, dict)]
        prefix = json_path(path)
        if not masses or not all(isinstance(m, float) for m in masses) or any(
                gone.startswith(prefix) for gone in self.result.failed):
            return  # a row's own problem is reported
        total = sum(masses)
        mass_column = by_field.get("mass_kg")
        stated = self._marker_number(cells, mass_column)
        ws = grid.ws
        if stated is not None and mass_column is not None and mass_column.unit is not None:
            stated_kg = mass_column.unit.to_si(stated)
            if not math.isclose(stated_kg, total, rel_tol=TOTALS_REL_TOL):
                row, col = grid.rc(line, mass_column.index)
                unit = mass_column.unit
                self.problem(ws.title, row, col, cell_location(ws.title, row, col),
                             f"the totals row gives {stated:g} {unit.unit}, but the {count} "
                             f"mass items read add up to {unit.from_si(total):.6g} {unit.unit}: "
                             "rows were missed or read twice; check the table's end and skip "
                             "rules, or the totals row")
                self._fail(path)
                return
        radius_column = by_field.get("radius_m")
        stated_r = self._marker_number(cells, radius_column)
        if stated_r is None or radius_column is None or radius_column.unit is None or \
                not all(isinstance(r, float) for r in radii) or total <= 0:
            return
        centre = sum(m * r for m, r in zip(masses, radii, strict=True)) / total
        stated_m = radius_column.unit.to_si(stated_r)
        tolerance = max(TOTALS_ABS_TOL_M, TOTALS_REL_TOL * max(abs(r) for r in radii))
        if abs(stated_m - centre) > tolerance:
            row, col = grid.rc(line, radius_column.index)
            self.problem(ws.title, row, col, cell_location(ws.title, row, col),
                         f"the totals row gives the centre of gravity at {stated_r:g} "
                         f"{radius_column.unit.unit}, but the mass items read have it at "
                         f"{radius_column.unit.from_si(centre):.4g} {radius_column.unit.unit} "
                         "(Σ m·r / Σ m): rows were missed, or read twice or with another "
                         "radius")
            self._fail(path)

    def _marker_number(self, cells: dict[int, tuple[Any, str]],
                       column: Column | None) -> float | None:
        if column is None:
            return None
        value = cells[column.index][0]
        if isinstance(value, bool) or not isinstance(value, int | float):
            return None
        return float(value)

    def _values(self, grid: Grid, path: tuple[str, ...], column: Column,
                lines: list[_Line], bounds: _Bounds) -> None:
        fs = column.fs
        assert fs is not None
        if not lines and optional_block(path) is not None:
            # in a block the definition may leave out (the working range): an empty sheet
            # is no block (`extract` drops it); in a filled one, an empty list takes the
            # model's default (load fractions: the rated load), a required one is reported
            # by the model as a table without rows
            if fs.required:
                self._set_list(path)
            return
        if not lines:
            row, col = grid.rc(bounds.header, column.index)
            self.problem(grid.ws.title, row, col, cell_location(grid.ws.title, row, col),
                         f"the list {'.'.join(path)} has its header here but no values: "
                         "fill them in (they are not taken from the defaults), or remove "
                         "the header and the layout's entry to use the defaults")
            self._fail(path)
            return
        for i, (line, cells) in enumerate(lines):
            value, data_type = cells[column.index]
            row, col = grid.rc(line, column.index)
            self._read_into((*path, i), grid.ws, row, col, fs, column.unit, value,
                            data_type, have_value=True)

    def _options(self, grid: Grid, path: tuple[str, ...], columns: list[Column],
                 lines: list[_Line]) -> None:
        ws = grid.ws
        index = {c.spec.field: c.index for c in columns}
        seen: dict[tuple[str, str], int] = {}
        for line, cells in lines:
            texts: dict[str, str] = {}
            ok = True
            for part in ("method", "option"):
                value, data_type = cells[index[part]]
                row, col = grid.rc(line, index[part])
                location = cell_location(ws.title, row, col)
                if is_empty(value):
                    self.problem(ws.title, row, col, location,
                                 f"the {part} is missing in this row of method options")
                    ok = False
                    continue
                try:
                    texts[part] = read_text(value, data_type)
                except CellValueError as exc:
                    self.problem(ws.title, row, col, location, str(exc))
                    ok = False
            value, data_type = cells[index["value"]]
            row, col = grid.rc(line, index["value"])
            value_location = cell_location(ws.title, row, col)
            if is_empty(value):
                self.problem(ws.title, row, col, value_location,
                             "the value of this method option is missing")
                continue
            if not ok:
                continue
            key = (texts["method"], texts["option"])
            if key in seen:
                option_row, option_col = grid.rc(line, index["option"])
                self.problem(ws.title, option_row, option_col,
                             cell_location(ws.title, option_row, option_col),
                             f"option {key[1]!r} of method {key[0]!r} is given twice (also "
                             f"in row {seen[key]}); keep one")
                continue
            seen[key] = row
            try:
                option_value = read_option_value(value, data_type)
            except CellValueError as exc:
                self.problem(ws.title, row, col, value_location, str(exc))
                continue
            loc = (*path, key[0], key[1])
            self._place(loc, value_location)
            self._set(loc, option_value, value_location)

    def _check_below(self, grid: Grid, spec: TableSpec, bounds: _Bounds) -> None:
        """Values below an Excel Table, next to it or after a gap, are outside it: say
        so, with the rows, rather than drop them (an end-marker row there is allowed)."""
        ws = grid.ws
        markers = {normalise_marker(m) for m in spec.end_marker}
        rows: list[int] = []
        first_cell: tuple[int, int] | None = None
        for line in range(bounds.below_from + 1, grid.max_line() + 1):
            filled = [pos for pos in range(bounds.first_pos, bounds.last_pos + 1)
                      if not is_empty(grid.value(line, pos)[0])]
            if not filled:
                continue
            if not rows and markers and any(
                    isinstance(v := grid.value(line, pos)[0], str)
                    and normalise_marker(v) in markers for pos in filled):
                return
            rows.append(line)
            if first_cell is None:
                first_cell = grid.rc(line, filled[0])
        if first_cell is None:
            return
        row, col = first_cell
        self.problem(ws.title, row, col, cell_location(ws.title, row, col),
                     f"{lines_text(grid, rows)} below table {bounds.table!r} "
                     f"(which ends at row {bounds.below_from}) hold values but are not part "
                     "of it, so they would be ignored: extend the table over them (Table "
                     "Design › Resize Table) or clear them")
