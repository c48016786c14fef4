"""Reading the values a layout points at out of an opened workbook.

The result is the crane definition as a JSON-like object in SI units, where each value
came from (``masses.items[0].mass_kg`` → ``'Masses'!C7``), and every problem found on
the way — a missing sheet, table or column, a unit that does not fit, a cell that holds
text where a number belongs —, each at its sheet and cell. Nothing stops at the first
problem. The model's own checks come after, in `loadcheck.readers.workbook`.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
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

from loadcheck.errors import Problem
from loadcheck.readers.cells import (
    CellValueError,
    is_empty,
    read_choice,
    read_number,
    read_option_value,
    read_text,
)
from loadcheck.readers.fields import FieldSpec, field_spec
from loadcheck.readers.layout import (
    CellSpec,
    ColumnSpec,
    Layout,
    TableSpec,
    describe_headers,
    normalise_header,
    split_path,
)
from loadcheck.units import RATIO, UnitConversion, UnitError, conversion, split_unit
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
            if found is None and key not in self._missing_reported:
                self._missing_reported.add(key)
                self.problem(name, 0, 0, quote_sheet(name),
                             f"missing sheet {name!r} (the workbook has: "
                             f"{', '.join(self.workbook.sheetnames) or 'no sheets'})")
        return self._sheets[key]

    # -- reading one cell --------------------------------------------------------------

    @staticmethod
    def _convert(value: Any, data_type: str | None, fs: FieldSpec,
                 unit: UnitConversion | None, aliases: dict[str, str]) -> Any:
        if fs.value == "number":
            number = read_number(value, data_type)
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
            cell = ws.cell(row=row, column=column)
            value, data_type = cell.value, cell.data_type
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
        if unit is not None and unit.factor != 1.0 and fs.quantity is not None:
            self.result.cell_texts[json_path(loc)] = (
                f"the cell holds {value:g} {unit.unit} = {converted:.6g} {fs.quantity.si_label}"
            )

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
        unit: UnitConversion | None = None
        if fs.quantity is not None:
            label_text = None
            label_row, label_column = row, column
            if spec.label_cell is not None:
                label_letter, label_row = coordinate_from_string(spec.label_cell)
                label_column = column_index_from_string(label_letter)
                raw_label = ws.cell(row=label_row, column=label_column).value
                label_text = None if is_empty(raw_label) else read_text(raw_label)
            unit, ok = self._unit_for(label_text, spec.unit, fs, ws.title, label_row,
                                      label_column, "the label", spec.unit_in_header)
            if not ok:
                self._fail(path)
                self._place(path, cell_location(ws.title, row, column))
                return
        self._read_into(path, ws, row, column, fs, unit, aliases=_aliases(spec.values))

    def read_table(self, spec: TableSpec) -> None:
        path = split_path(spec.field)
        self._ensure_parent(path)
        ws = self._sheet_for(path, spec.sheet)
        if ws is None:
            return
        if spec.optional and spec.table is not None and not field_spec(path).required \
                and not any(t.casefold() == spec.table.casefold() for t in ws.tables):
            return  # a workbook from before the table was added: the model's default
        bounds = self._table_bounds(ws, spec)
        if bounds is None:
            self._fail(path)
            return
        header_row, first_col, last_col, first_data, last_data, name = bounds
        self._place(path, range_location(ws.title, header_row, first_col,
                                         max(last_data, header_row), last_col))
        columns = self._columns(ws, spec, path, header_row, first_col, last_col, name)
        if columns is None:
            self._fail(path)
            return
        rows = self._data_rows(ws, spec, columns, first_data, last_data)
        if spec.shape == "rows":
            self._rows(ws, path, columns, rows)
        elif spec.shape == "values":
            self._values(ws, path, columns[0], rows)
        else:
            self._options(ws, path, columns, rows)
        if name is not None:
            self._check_below(ws, name, columns, last_data + 1)

    def _table_bounds(self, ws: Worksheet, spec: TableSpec
                      ) -> tuple[int, int, int, int, int, str | None] | None:
        """(header row, first column, last column, first and last data row, table name)."""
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
            header_rows = 0 if table.headerRowCount == 0 else 1
            if header_rows == 0:
                self.problem(ws.title, min_row, min_col, range_location(
                    ws.title, min_row, min_col, max_row, max_col),
                    f"table {table.name!r} has no header row; switch it on "
                    "(Table Design › Header Row)")
                return None
            totals = int(table.totalsRowCount or 0)
            return min_row, min_col, max_col, min_row + 1, max_row - totals, table.name
        letter, header_row = coordinate_from_string(spec.header_cell)
        first_col = column_index_from_string(letter)
        last_col = max(ws.max_column, first_col)
        last_row = ws.max_row
        return header_row, first_col, last_col, header_row + 1, last_row, None

    def _columns(self, ws: Worksheet, spec: TableSpec, path: tuple[str, ...], header_row: int,
                 first_col: int, last_col: int, table_name: str | None) -> list[_Column] | None:
        headers: dict[int, str] = {}
        for column in range(first_col, last_col + 1):
            value = ws.cell(row=header_row, column=column).value
            if not is_empty(value):
                headers[column] = read_text(value)
        by_name: dict[str, list[int]] = {}
        for column, text in headers.items():
            by_name.setdefault(normalise_header(split_unit(text)[0]), []).append(column)
        what = f"table {table_name!r}" if table_name else f"the table at {spec.header_cell}"
        header_place = range_location(ws.title, header_row, first_col, header_row, last_col)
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
                    self.problem(ws.title, header_row, matches[1],
                                 cell_location(ws.title, header_row, matches[1]),
                                 f"two columns of {what} are headed "
                                 f"{describe_headers(column_spec.headers)}; keep one")
                    ok = False
                    continue
                index = matches[0] if matches else None
            if index is None:
                if not column_spec.optional:
                    present = ", ".join(repr(h) for h in headers.values()) or "none"
                    self.problem(ws.title, header_row, first_col, header_place,
                                 f"{what} has no column {describe_headers(column_spec.headers)}"
                                 f" (headers found: {present})")
                    ok = False
                continue
            unit = None
            if fs is not None and fs.quantity is not None:
                unit, unit_ok = self._unit_for(headers.get(index), column_spec.unit, fs,
                                               ws.title, header_row, index, "the header",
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

    def _data_rows(self, ws: Worksheet, spec: TableSpec, columns: list[_Column],
                   first: int, last: int) -> Iterator[tuple[int, dict[int, tuple[Any, str]]]]:
        """(row number, {column: (value, data type)}) of every row that is not empty."""
        indices = [c.index for c in columns]
        for row in range(first, last + 1):
            cells = {}
            for index in indices:
                cell = ws.cell(row=row, column=index)
                cells[index] = (cell.value, cell.data_type)
            if all(is_empty(value) for value, _ in cells.values()):
                for index in indices:
                    if _maybe_unsaved(*cells[index]):
                        self.result.empty_cells[(ws.title, row, index)] = None
                if spec.table is None:  # a plain header-row table ends at an empty row
                    return
                continue
            yield row, cells

    def _rows(self, ws: Worksheet, path: tuple[str, ...], columns: list[_Column],
              rows: Iterator[tuple[int, dict[int, tuple[Any, str]]]]) -> None:
        count = 0
        first_col = min(c.index for c in columns)
        last_col = max(c.index for c in columns)
        names: dict[str, int] = {}
        for i, (row, cells) in enumerate(rows):
            count += 1
            self._place((*path, i), range_location(ws.title, row, first_col, row, last_col))
            self._set((*path, i), {}, None)
            for column in columns:
                value, data_type = cells[column.index]
                assert column.fs is not None
                loc = (*path, i, column.spec.field)
                self._read_into(loc, ws, row, column.index, column.fs, column.unit, value,
                                data_type, have_value=True,
                                aliases=_aliases(column.spec.values))
                if column.spec.field == "name":
                    self._check_unique_name(ws, loc, row, column.index, names)
        if count == 0 and field_spec(path).required:
            self._set_list(path)  # the model then says the list is empty, at the table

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

    def _values(self, ws: Worksheet, path: tuple[str, ...], column: _Column,
                rows: Iterator[tuple[int, dict[int, tuple[Any, str]]]]) -> None:
        fs = column.fs
        assert fs is not None
        for i, (row, cells) in enumerate(rows):
            value, data_type = cells[column.index]
            self._read_into((*path, i), ws, row, column.index, fs, column.unit, value,
                            data_type, have_value=True)

    def _options(self, ws: Worksheet, path: tuple[str, ...], columns: list[_Column],
                 rows: Iterator[tuple[int, dict[int, tuple[Any, str]]]]) -> None:
        index = {c.spec.field: c.index for c in columns}
        seen: dict[tuple[str, str], int] = {}
        for row, cells in rows:
            texts: dict[str, str] = {}
            ok = True
            for part in ("method", "option"):
                value, data_type = cells[index[part]]
                location = cell_location(ws.title, row, index[part])
                if is_empty(value):
                    self.problem(ws.title, row, index[part], location,
                                 f"the {part} is missing in this row of method options")
                    ok = False
                    continue
                try:
                    texts[part] = read_text(value, data_type)
                except CellValueError as exc:
                    self.problem(ws.title, row, index[part], location, str(exc))
                    ok = False
            value, data_type = cells[index["value"]]
            value_location = cell_location(ws.title, row, index["value"])
            if is_empty(value):
                self.problem(ws.title, row, index["value"], value_location,
                             "the value of this method option is missing")
                continue
            if not ok:
                continue
            key = (texts["method"], texts["option"])
            if key in seen:
                self.problem(ws.title, row, index["option"],
                             cell_location(ws.title, row, index["option"]),
                             f"option {key[1]!r} of method {key[0]!r} is given twice (also "
                             f"in row {seen[key]}); keep one")
                continue
            seen[key] = row
            try:
                option_value = read_option_value(value, data_type)
            except CellValueError as exc:
                self.problem(ws.title, row, index["value"], value_location, str(exc))
                continue
            loc = (*path, key[0], key[1])
            self._place(loc, value_location)
            self._set(loc, option_value, value_location)

    def _check_below(self, ws: Worksheet, table: str, columns: list[_Column], row: int) -> None:
        """Values just below an Excel Table are outside it: say so rather than drop them."""
        if row > ws.max_row:
            return
        for column in columns:
            if not is_empty(ws.cell(row=row, column=column.index).value):
                self.problem(ws.title, row, column.index,
                             cell_location(ws.title, row, column.index),
                             f"this row is just below table {table!r} but not part of it, so "
                             "it would be ignored: extend the table over it (Table Design › "
                             "Resize Table) or clear it")
                return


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
    for table_spec in layout.spec.tables:
        extractor.read_table(table_spec)
    return extractor.result
