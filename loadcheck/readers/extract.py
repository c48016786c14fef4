"""Reading the values a layout points at out of an opened workbook.

The result is the crane definition as a JSON-like object in SI units, where each value
came from (``masses.items[0].mass_kg`` → ``'Masses'!C7``), and every problem found on
the way — a missing sheet, table or column, a unit that does not fit, a cell that holds
text where a number belongs —, each at its sheet and cell. Nothing stops at the first
problem. The model's own checks come after, in `loadcheck.readers.workbook`.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field
from typing import Any

from openpyxl.utils.cell import (
    column_index_from_string,
    coordinate_from_string,
    get_column_letter,
    range_boundaries,
)
from openpyxl.workbook.workbook import Workbook
from openpyxl.worksheet.worksheet import Worksheet

from loadcheck.crane import PLAUSIBLE_LIMITS
from loadcheck.errors import Problem
from loadcheck.readers.cells import (
    CellValueError,
    is_empty,
    read_choice,
    read_number,
    read_option_value,
    read_text,
)
from loadcheck.readers.fields import DERIVED_FIELDS, FieldSpec, field_spec
from loadcheck.readers.layout import (
    CellSpec,
    ColumnSpec,
    Layout,
    TableSpec,
    describe_headers,
    normalise_header,
    split_path,
)
from loadcheck.units import (
    RATIO,
    UnitConversion,
    UnitError,
    accepted_units,
    conversion,
    split_unit,
)
from loadcheck.validation import json_path

Loc = tuple[str | int, ...]


def cell_location(sheet: str, row: int, column: int) -> str:
    """``'Masses'!C7``: the sheet name always in quotes, as Excel writes it in formulas."""
    return f"{quote_sheet(sheet)}!{get_column_letter(column)}{row}"


def range_location(sheet: str, min_row: int, min_col: int, max_row: int, max_col: int) -> str:
    start = f"{get_column_letter(min_col)}{min_row}"
    end = f"{get_column_letter(max_col)}{max_row}"
    return f"{quote_sheet(sheet)}!{start}" + (f":{end}" if end != start else "")


def quote_sheet(sheet: str) -> str:
    return "'" + sheet.replace("'", "''") + "'"


@dataclass
class Extraction:
    """What the layout found in the workbook."""

    data: dict[str, Any] = field(default_factory=dict)
    locations: dict[str, str] = field(default_factory=dict)
    """JSON path → cell, for every value that was read."""
    places: dict[str, str] = field(default_factory=dict)
    """JSON path → cell, row, table or sheet, also where nothing was read (for errors)."""
    cell_texts: dict[str, str] = field(default_factory=dict)
    """JSON path → what the cell held with its unit, where a unit was converted."""
    failed: set[str] = field(default_factory=set)
    """JSON paths of values that could not be read (their problem is reported)."""
    problems: list[tuple[tuple[int, int, int, int], Problem]] = field(default_factory=list)
    empty_cells: dict[tuple[str, int, int], str | None] = field(default_factory=dict)
    """Cells that read empty (sheet, row, column) → JSON path, to look for formulas."""
    sheet_order: dict[str, int] = field(default_factory=dict)
    """Sheet name (case-folded) → position in the layout, to sort the problems."""
    notices: list[str] = field(default_factory=list)
    """What the user should know about how the workbook was read (hidden sheets)."""

    def add_problem(self, sheet: str | None, row: int, column: int, problem: Problem) -> None:
        order = self.sheet_order.get((sheet or "").casefold(), len(self.sheet_order))
        self.problems.append(((order, row, column, len(self.problems)), problem))

    def sorted_problems(self) -> list[Problem]:
        return [p for _, p in sorted(self.problems, key=lambda item: item[0])]


@dataclass(frozen=True)
class _Column:
    spec: ColumnSpec
    index: int
    unit: UnitConversion | None
    fs: FieldSpec | None


class WorkbookExtractor:
    """Walks a layout over an opened workbook (values as Excel last calculated them)."""

    def __init__(self, workbook: Workbook, layout: Layout):
        self.workbook = workbook
        self.layout = layout
        self.result = Extraction(
            sheet_order={name.casefold(): i for i, name in enumerate(layout.sheet_names())}
        )
        self._sheets: dict[str, Worksheet | None] = {}
        self._missing_reported: set[str] = set()
        self._label_problems: list[_LabelProblem] = []

    # -- bookkeeping -------------------------------------------------------------------

    def problem(self, sheet: str | None, row: int, column: int, location: str,
                message: str) -> None:
        self.result.add_problem(sheet, row, column, Problem(location, message))

    def _fail(self, loc: Loc) -> None:
        self.result.failed.add(json_path(loc))

    def _place(self, loc: Loc, location: str) -> None:
        self.result.places[json_path(loc)] = location

    def _set(self, loc: Loc, value: Any, location: str | None) -> None:
        target: Any = self.result.data
        for part, following in itertools.pairwise(loc):
            if isinstance(part, int):
                while len(target) <= part:
                    target.append({})
                target = target[part]
            else:
                target = target.setdefault(part, [] if isinstance(following, int) else {})
        last = loc[-1]
        if isinstance(last, int):
            while len(target) <= last:
                target.append(None)
            target[last] = value
        else:
            target[last] = value
        if location is not None:
            self.result.locations[json_path(loc)] = location

    def _ensure_parent(self, path: tuple[str, ...]) -> None:
        """Create the block a field sits in, so the model names each missing field."""
        target = self.result.data
        for part in path[:-1]:
            target = target.setdefault(part, {})

    def _sheet_for(self, path: Loc, name: str) -> Worksheet | None:
        """The sheet a field is read from; if it is missing, the field fails there."""
        ws = self.sheet(name)
        if ws is None:
            self._fail(path)
            self._place(path, quote_sheet(name))
        return ws

    def sheet(self, name: str) -> Worksheet | None:
        """The worksheet of that name (Excel's sheet names ignore case), or None."""
        key = name.casefold()
        if key not in self._sheets:
            found = next((ws for ws in self.workbook.worksheets if ws.title.casefold() == key),
                         None)
            self._sheets[key] = found
            if found is not None and found.sheet_state != "visible":
                how = "very hidden in the workbook (only the VBA editor shows it)" \
                    if found.sheet_state == "veryHidden" else "hidden in the workbook"
                self.result.notices.append(
                    f"sheet {found.title!r} is {how}; its values were read")
            if found is None and key not in self._missing_reported:
                self._missing_reported.add(key)
                self.problem(name, 0, 0, quote_sheet(name),
                             f"missing sheet {name!r} (the workbook has: "
                             f"{', '.join(self.workbook.sheetnames) or 'no sheets'})")
        return self._sheets[key]

    # -- reading one cell --------------------------------------------------------------

    def _convert(self, value: Any, data_type: str | None, fs: FieldSpec,
                 unit: UnitConversion | None, aliases: dict[str, str]) -> Any:
        if fs.value == "number":
            spec = self.layout.spec
            number = read_number(value, data_type, stored_as_text=spec.numbers_stored_as_text,
                                 decimal_comma=spec.decimal_comma)
            return unit.to_si(number) if unit is not None else number
        if fs.value == "choice":
            text = read_text(value, data_type)
            alias = aliases.get(normalise_header(text))
            return alias if alias is not None else read_choice(text, fs.choices)
        return read_text(value, data_type)

    def _read_into(self, loc: Loc, ws: Worksheet, row: int, column: int, fs: FieldSpec,
                   unit: UnitConversion | None, value: Any = None,
                   data_type: str | None = None, have_value: bool = False,
                   aliases: dict[str, str] | None = None) -> None:
        location = cell_location(ws.title, row, column)
        self._place(loc, location)
        if not have_value:
            value, data_type = cell_value(ws, row, column)
        if is_empty(value):
            if _maybe_unsaved(value, data_type):
                self.result.empty_cells[(ws.title, row, column)] = json_path(loc)
            return
        try:
            converted = self._convert(value, data_type, fs, unit, aliases or {})
        except CellValueError as exc:
            self.problem(ws.title, row, column, location, str(exc))
            self._fail(loc)
            return
        self._set(loc, converted, location)
        if unit is not None and fs.quantity is not None:
            shown = value if isinstance(value, int | float) else converted / unit.factor
            if unit.factor != 1.0:
                self.result.cell_texts[json_path(loc)] = (
                    f"the cell holds {shown:g} {unit.unit} = {converted:.6g} "
                    f"{fs.quantity.si_label}")
            self._check_plausible(loc, ws.title, row, column, fs, unit, shown, converted)

    def _check_plausible(self, loc: Loc, sheet: str, row: int, column: int, fs: FieldSpec,
                         unit: UnitConversion, typed: float, si_value: float) -> None:
        """A value beyond `PLAUSIBLE_LIMITS` is a unit error: say the unit it probably was."""
        name = next((part for part in reversed(loc) if isinstance(part, str)), "")
        limit = PLAUSIBLE_LIMITS.get(name)
        if limit is None or fs.quantity is None or not abs(si_value) > limit[0]:
            return
        probable = _probable_unit(typed, unit, fs.quantity, limit[0])
        hint = (f"it was probably typed in {probable}, not {unit.unit}: correct the value, or "
                "the unit in its label or header (or the layout's unit)" if probable
                else "check the value and its unit")
        self.problem(sheet, row, column, cell_location(sheet, row, column),
                     f"{typed:g} {unit.unit} = {si_value:.6g} {fs.quantity.si_label} is "
                     f"{limit[2]}, not plausible for a tower crane; {hint}")
        self._fail(loc)

    def _unit_for(self, text: str | None, fallback: str | None, fs: FieldSpec, sheet: str,
                  row: int, column: int, what: str, from_header: bool = True
                  ) -> tuple[UnitConversion | None, bool]:
        """The unit of a label or header (``Mass [t]``), else the layout's; ok flag."""
        if fs.quantity is None:
            return None, True
        location = cell_location(sheet, row, column)
        unit_text = split_unit(text)[1] if text and from_header else None
        if not from_header:
            text = None
        if unit_text is None and self.layout.spec.units_in_headers == "optional":
            unit_text = fallback
        if unit_text is None:
            if fs.quantity is RATIO:
                return conversion("-", RATIO), True
            self.problem(sheet, row, column, location,
                         f"{what} states no unit: write the unit in brackets at its end, "
                         f"e.g. '{split_unit(text or 'Value')[0]} [{fs.quantity.examples[-1]}]'")
            return None, False
        try:
            return conversion(unit_text, fs.quantity), True
        except UnitError as exc:
            self.problem(sheet, row, column, location, f"in {what} {text!r}: {exc}"
                         if text else str(exc))
            return None, False

    # -- the layout's parts ------------------------------------------------------------

    def read_cell_field(self, spec: CellSpec) -> None:
        path = split_path(spec.field)
        fs = field_spec(path)
        self._ensure_parent(path)
        ws = self._sheet_for(path, spec.sheet)
        if ws is None:
            return
        column_letter, row = coordinate_from_string(spec.cell)
        column = column_index_from_string(column_letter)
        label_text = None
        label_row, label_column = row, column
        if spec.label_cell is not None:
            label_letter, label_row = coordinate_from_string(spec.label_cell)
            label_column = column_index_from_string(label_letter)
            raw_label = cell_value(ws, label_row, label_column)[0]
            label_text = None if is_empty(raw_label) else read_text(raw_label)
            if spec.labels and not self._label_matches(spec, ws, label_text, label_row,
                                                       label_column):
                self._fail(path)
                self._place(path, cell_location(ws.title, row, column))
                return
        unit: UnitConversion | None = None
        if fs.quantity is not None:
            unit, ok = self._unit_for(label_text, spec.unit, fs, ws.title, label_row,
                                      label_column, "the label", spec.unit_in_header)
            if not ok:
                self._fail(path)
                self._place(path, cell_location(ws.title, row, column))
                return
        self._read_into(path, ws, row, column, fs, unit, aliases=_aliases(spec.values))

    def _label_matches(self, spec: CellSpec, ws: Worksheet, text: str | None, row: int,
                       column: int) -> bool:
        """The label cell holds the layout's label; else note where the label went."""
        wanted = {normalise_header(label) for label in spec.labels}
        if text is not None and normalise_header(split_unit(text)[0]) in wanted:
            return True
        moved_to = None
        for distance in range(1, LABEL_SEARCH_ROWS + 1):
            for candidate in (row + distance, row - distance):
                if candidate < 1:
                    continue
                value = cell_value(ws, candidate, column)[0]
                if not is_empty(value) and isinstance(value, str) and \
                        normalise_header(split_unit(value)[0]) in wanted:
                    moved_to = candidate
                    break
            if moved_to is not None:
                break
        self._label_problems.append(_LabelProblem(spec, ws.title, row, column, text, moved_to))
        return False

    def report_labels(self) -> None:
        """One problem per sheet where labels moved together, else one per label."""
        by_shift: dict[tuple[str, int], list[_LabelProblem]] = {}
        for item in self._label_problems:
            if item.moved_to is not None:
                by_shift.setdefault((item.sheet, item.moved_to - item.row), []).append(item)
        reported: set[int] = set()
        for (sheet, shift), items in by_shift.items():
            if len(items) < 2:
                continue
            first = min(items, key=lambda i: i.row)
            names = ", ".join(repr(i.spec.labels[0]) for i in items)
            way = ("inserted above" if shift > 0 else "deleted above")
            self.problem(sheet, first.row, first.column,
                         cell_location(sheet, first.row, first.column),
                         f"the labels {names} are {abs(shift)} row{'s' * (abs(shift) != 1)} "
                         f"{'lower' if shift > 0 else 'higher'} than the layout expects "
                         f"(here it expects {first.spec.labels[0]!r}, found "
                         f"{_shown(first.found)}): a row was probably {way} row "
                         f"{first.row if shift > 0 else first.row + shift}; undo that, or "
                         "correct the cells in the layout. Nothing of these fields was read")
            reported.update(id(i) for i in items)
        for item in self._label_problems:
            if id(item) in reported:
                continue
            where = cell_location(item.sheet, item.row, item.column)
            message = (f"expected the label {item.spec.labels[0]!r} here (the layout reads "
                       f"{item.spec.field} from {quote_sheet(item.sheet)}!{item.spec.cell}), "
                       f"found {_shown(item.found)}")
            if item.moved_to is not None:
                moved = cell_location(item.sheet, item.moved_to, item.column)
                message += (f"; the label is in {moved}: the row probably moved (a row "
                            "inserted or deleted above)")
            self.problem(item.sheet, item.row, item.column, where,
                         message + "; the value was not read")

    def read_table(self, spec: TableSpec) -> None:
        path = split_path(spec.field)
        self._ensure_parent(path)
        ws = self._sheet_for(path, spec.sheet)
        if ws is None:
            return
        grid = _Grid(ws, spec.direction == "across")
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
        else:
            self._options(grid, path, columns, lines)
        if bounds.table is not None:
            self._check_below(grid, spec, bounds)

    def _table_bounds(self, ws: Worksheet, grid: _Grid, spec: TableSpec) -> _Bounds | None:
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

    def _columns(self, grid: _Grid, spec: TableSpec, path: tuple[str, ...],
                 bounds: _Bounds) -> list[_Column] | None:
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
        found: list[_Column] = []
        ok = True
        for column_spec in spec.columns:
            fs = self._column_field(path, spec, column_spec)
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
            found.append(_Column(column_spec, index, unit, fs))
        return found if ok else None

    @staticmethod
    def _column_field(path: tuple[str, ...], spec: TableSpec,
                      column: ColumnSpec) -> FieldSpec | None:
        if spec.shape == "rows":
            return field_spec((*path, column.field))
        if spec.shape == "values":
            return field_spec(path)
        return None

    def _data_lines(self, grid: _Grid, spec: TableSpec, columns: list[_Column],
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
            cells = {index: grid.value(line, index) for index in indices}
            texts = [(pos, value) for pos in span
                     if isinstance(value := grid.value(line, pos)[0], str) and value.strip()]
            filled = [pos for pos in span if not is_empty(grid.value(line, pos)[0])]
            if markers and any(normalise_marker(t) in markers for _, t in texts):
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
                    if _maybe_unsaved(*cells[index]):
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
                    f"the table at {spec.header_cell} has {_lines_text(grid, blanks)} "
                    f"empty, with values below in {grid.line_name(line)}: does the table end "
                    "there or go on? The layout must say: skip_blank_rows = true to read "
                    "on, or end_row / end_column / end_marker to end it (nothing below an end "
                    "is read)")
            blanks = []
            lines.append((line, cells))
        return lines, None

    def _rows(self, grid: _Grid, path: tuple[str, ...], columns: list[_Column],
              lines: list[_Line]) -> None:
        ws = grid.ws
        first_col = min(c.index for c in columns)
        last_col = max(c.index for c in columns)
        names: dict[str, int] = {}
        for i, (line, cells) in enumerate(lines):
            self._place((*path, i), grid.span(line, first_col, line, last_col))
            self._set((*path, i), {}, None)
            derived: list[_Column] = []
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
                                aliases=_aliases(column.spec.values))
                if column.spec.field == "name":
                    self._check_unique_name(ws, loc, row, col, names)
                    if path == ("masses", "items"):
                        self._check_not_a_total(ws, loc, row, col)
            for column in derived:
                self._acceleration_from_time(grid, path, i, line, column, cells)
        if not lines and field_spec(path).required:
            self._set_list(path)  # the model then says the list is empty, at the table

    def _acceleration_from_time(self, grid: _Grid, path: tuple[str, ...], i: int, line: int,
                                column: _Column, cells: dict[int, tuple[Any, str]]) -> None:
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

    def _check_totals(self, grid: _Grid, path: tuple[str, ...], columns: list[_Column],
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
                       column: _Column | None) -> float | None:
        if column is None:
            return None
        value = cells[column.index][0]
        if isinstance(value, bool) or not isinstance(value, int | float):
            return None
        return float(value)

    def _check_unique_name(self, ws: Worksheet, loc: Loc, row: int, column: int,
                           names: dict[str, int]) -> None:
        """Names in a table must be unique (the model checks it too, without a cell)."""
        name = self._get(loc)
        if not isinstance(name, str):
            return
        if name in names:
            self.problem(ws.title, row, column, cell_location(ws.title, row, column),
                         f"the name {name!r} is already used in row {names[name]}; names "
                         "in a table must be unique")
            self._unset(loc)
            self._fail(loc)
        else:
            names[name] = row

    def _get(self, loc: Loc) -> Any:
        target: Any = self.result.data
        for part in loc:
            try:
                target = target[part]
            except (KeyError, IndexError, TypeError):
                return None
        return target

    def _unset(self, loc: Loc) -> None:
        parent = self._get(loc[:-1])
        if isinstance(parent, dict):
            parent.pop(loc[-1], None)
        self.result.locations.pop(json_path(loc), None)

    def _set_list(self, path: tuple[str, ...]) -> None:
        target = self.result.data
        for part in path[:-1]:
            target = target.setdefault(part, {})
        target.setdefault(path[-1], [])

    def _values(self, grid: _Grid, path: tuple[str, ...], column: _Column,
                lines: list[_Line], bounds: _Bounds) -> None:
        fs = column.fs
        assert fs is not None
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

    def _options(self, grid: _Grid, path: tuple[str, ...], columns: list[_Column],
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

    def _check_below(self, grid: _Grid, spec: TableSpec, bounds: _Bounds) -> None:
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
                     f"{_lines_text(grid, rows)} below table {bounds.table!r} "
                     f"(which ends at row {bounds.below_from}) hold values but are not part "
                     "of it, so they would be ignored: extend the table over them (Table "
                     "Design › Resize Table) or clear them")


LABEL_SEARCH_ROWS = 20
"""How far above and below its expected cell a moved label is looked for."""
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


@dataclass(frozen=True)
class _LabelProblem:
    spec: CellSpec
    sheet: str
    row: int
    column: int
    found: str | None
    moved_to: int | None


class _Grid:
    """A sheet seen along a table: lines are rows (read down) or columns (read across)."""

    def __init__(self, ws: Worksheet, across: bool):
        self.ws = ws
        self.across = across
        self._max_row = ws.max_row
        self._max_column = ws.max_column
        self.line_word = "column" if across else "row"
        self.column_word = "row" if across else "column"

    def rc(self, line: int, pos: int) -> tuple[int, int]:
        return (pos, line) if self.across else (line, pos)

    def line_pos(self, row: int, column: int) -> tuple[int, int]:
        return (column, row) if self.across else (row, column)

    def value(self, line: int, pos: int) -> tuple[Any, str | None]:
        return cell_value(self.ws, *self.rc(line, pos))

    def max_line(self) -> int:
        return self._max_column if self.across else self._max_row

    def max_pos(self) -> int:
        return self._max_row if self.across else self._max_column

    def span(self, line0: int, pos0: int, line1: int, pos1: int) -> str:
        r0, c0 = self.rc(line0, pos0)
        r1, c1 = self.rc(line1, pos1)
        return range_location(self.ws.title, r0, c0, r1, c1)

    def line_name(self, line: int) -> str:
        return f"column {get_column_letter(line)}" if self.across else f"row {line}"


def _shown(text: str | None) -> str:
    return "an empty cell" if text is None else repr(text)


def _lines_text(grid: _Grid, lines: list[int]) -> str:
    """``rows 15, 17–18`` / ``row 7`` / ``columns H–J``."""
    runs: list[list[int]] = []
    for line in lines:
        if runs and line == runs[-1][-1] + 1:
            runs[-1].append(line)
        else:
            runs.append([line])
    name = get_column_letter if grid.across else str
    parts = [name(r[0]) if len(r) == 1 else f"{name(r[0])}–{name(r[-1])}" for r in runs]
    word = grid.line_word + ("s" if len(lines) > 1 else "")
    return f"{word} {', '.join(parts)}"


def normalise_marker(text: str) -> str:
    """End-marker text for matching: case, spaces and a trailing colon do not count."""
    return normalise_header(text).rstrip(":").strip()


def cell_value(ws: Worksheet, row: int, column: int) -> tuple[Any, str | None]:
    """A cell's value and type, without creating the cell (which would grow the sheet)."""
    cell = ws._cells.get((row, column))
    if cell is None:
        return None, None
    return cell.value, cell.data_type


def _probable_unit(typed: float, unit: UnitConversion, kind: Any, limit: float) -> str | None:
    """The unit of the quantity in which the typed number would be plausible."""
    candidates = [u for u in (*kind.examples, *accepted_units(kind)) if u != unit.unit]
    for candidate in dict.fromkeys(candidates):
        factor = conversion(candidate, kind).factor
        if factor < unit.factor and abs(typed) * factor <= limit:
            return candidate
    return None


def _maybe_unsaved(value: Any, data_type: str | None) -> bool:
    """An empty cell that may be a formula without a saved result.

    A formula whose saved result is an empty text is stored as type "str" with an empty
    value (openpyxl then reads None, type "str"): that is a result, not a gap.
    """
    return value is None and data_type != "str"


def _aliases(values: dict[str, str]) -> dict[str, str]:
    return {normalise_header(text): value for text, value in values.items()}


def extract(workbook: Workbook, layout: Layout) -> Extraction:
    """Read every cell and table of `layout` from `workbook`."""
    extractor = WorkbookExtractor(workbook, layout)
    for cell_spec in layout.spec.cells:
        extractor.read_cell_field(cell_spec)
    extractor.report_labels()
    for table_spec in layout.spec.tables:
        extractor.read_table(table_spec)
    return extractor.result
