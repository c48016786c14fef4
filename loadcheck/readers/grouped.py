"""Reading a 'grouped' table: a list inside the rows of another table, one row per entry.

The structure modes of the configurations are such a list: the sheet Modes has a row
per mode, naming its configuration (the key column), its mode number (1, 2, …) and the
mode's values; the working range's structure rows get theirs the same way, by radius.
Every row must name a row of the other table, each list must be numbered 1 … N without
gaps or repeats, and a row of the other table that gets a list may not also give what
the list replaces (ω1, ω2 or k2, m2). Every problem is reported at its cell, all in one
pass; nothing is dropped and nothing guessed.

`GroupedTableReader` is a part of `loadcheck.readers.extract.WorkbookExtractor` (through
`loadcheck.readers.tables.TableReader`); it uses the extractor's bookkeeping.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from loadcheck.readers.cells import CellValueError, is_empty, read_number
from loadcheck.readers.columns import Column
from loadcheck.readers.grid import (
    Grid,
    cell_location,
    maybe_unsaved,
    quote_sheet,
    range_location,
)
from loadcheck.readers.layout import NUMBER_COLUMN, TableSpec
from loadcheck.validation import json_path

REPLACED_BY_THE_LIST: dict[tuple[str, ...], dict[str, str]] = {
    ("configurations", "structure_modes"): {
        "omega1_rad_s": "ω1", "omega2_rad_s": "ω2",
        "structure_stiffness_n_per_m": "k2", "structure_mass_kg": "m2"},
    ("working_range", "structure", "modes"): {"stiffness_n_per_m": "k2", "mass_kg": "m2"},
}
"""Per grouped list: the fields of its row it replaces (field → name in messages)."""

KEY_REL_TOL = 1e-9
"""A number key (a radius) names a row whose value equals it to rounding."""

_Line = tuple[int, dict[int, tuple[Any, str]]]


@dataclass
class _Entry:
    number: int
    """The mode number, 0 where it could not be read (its problem reported)."""
    row: int
    cells: dict[int, tuple[Any, str]]


@dataclass
class _Group:
    parent: int
    entries: list[_Entry] = field(default_factory=list)
    failed: bool = False


class GroupedTableReader:
    """The 'grouped' table shape of the workbook extractor (see the module docstring)."""

    def _grouped(self: Any, grid: Grid, spec: TableSpec, path: tuple[str, ...],
                 columns: list[Column], lines: list[_Line]) -> None:
        ws = grid.ws
        parent_path, child = path[:-1], path[-1]
        parents = self._get(parent_path)
        parents = parents if isinstance(parents, list) else []
        parent_spec = next(t for t in self.layout.spec.tables
                           if t.field == ".".join(parent_path) and t.shape == "rows")
        what = "configuration" if spec.key == "name" else "structure row"
        by_field = {c.spec.field: c for c in columns}
        key_column, number_column = by_field[spec.key], by_field[NUMBER_COLUMN]
        value_columns = [c for c in columns if c.spec.field not in (spec.key, NUMBER_COLUMN)]
        first_col = min(c.index for c in columns)
        last_col = max(c.index for c in columns)

        def span(row: int) -> str:
            return range_location(ws.title, row, first_col, row, last_col)

        groups: dict[int, _Group] = {}
        incomplete = False
        """A row without its key or number: a gap in a list may be its consequence."""
        unknown: dict[Any, list[int]] = {}
        unknown_cell: dict[Any, tuple[int, int]] = {}
        for line, cells in lines:
            row, _ = grid.rc(line, key_column.index)
            key = self._grouped_key(grid, line, key_column, cells)
            number = self._mode_number(grid, line, number_column, cells)
            if key is None:
                incomplete = True
                continue
            parent = _find_parent(parents, spec.key or "", key)
            if parent is None:
                unknown.setdefault(key, []).append(row)
                unknown_cell.setdefault(key, grid.rc(line, key_column.index))
                incomplete = True
                continue
            group = groups.setdefault(parent, _Group(parent))
            group.entries.append(_Entry(number or 0, row, cells))
            incomplete = incomplete or number is None
        for key, rows in unknown.items():
            r, c = unknown_cell[key]
            known = [p.get(spec.key) for p in parents if isinstance(p, dict)]
            shown = ", ".join(_shown_key(k) for k in known if k is not None) or "none"
            self.problem(ws.title, r, c, cell_location(ws.title, r, c), (
                f"{_rows_text(rows)} of table {spec.table or spec.header_cell} "
                f"{'names' if len(rows) == 1 else 'name'} the {what} "
                f"{'at ' if isinstance(key, float) else ''}{_shown_key(key)}, "
                f"which is not on sheet {parent_spec.sheet!r} ({what}s there: {shown}): "
                f"correct the {key_column.spec.headers[0]}, or add the {what}; nothing of "
                f"{'this row' if len(rows) == 1 else 'these rows'} was read"))
            self._fail(path)
        for group in groups.values():
            self._set_group(grid, spec, parent_path, child, group, what, parent_spec.sheet,
                            span, value_columns, incomplete)

    def _grouped_key(self: Any, grid: Grid, line: int, column: Column,
                     cells: dict[int, tuple[Any, str]]) -> Any:
        """The key of a grouped row in SI (a name, a radius), or None (problem reported)."""
        value, data_type = cells[column.index]
        row, col = grid.rc(line, column.index)
        location = cell_location(grid.ws.title, row, col)
        if is_empty(value):
            header = column.spec.headers[0]
            self.problem(grid.ws.title, row, col, location,
                         f"this row has no {header!r}: fill it in (the row it belongs to), or "
                         "delete the row")
            return None
        assert column.fs is not None
        try:
            return self._convert(value, data_type, column.fs, column.unit, {})
        except CellValueError as exc:
            self.problem(grid.ws.title, row, col, location, str(exc))
            return None

    def _mode_number(self: Any, grid: Grid, line: int, column: Column,
                     cells: dict[int, tuple[Any, str]]) -> int | None:
        value, data_type = cells[column.index]
        row, col = grid.rc(line, column.index)
        location = cell_location(grid.ws.title, row, col)
        header = column.spec.headers[0]
        if is_empty(value):
            self.problem(grid.ws.title, row, col, location, f"this row has no {header!r} "
                         "(1 for the lowest mode, 2, …): fill it in, or delete the row")
            return None
        try:
            number = read_number(value, data_type,
                                 stored_as_text=self.layout.spec.numbers_stored_as_text,
                                 decimal_comma=self.layout.spec.decimal_comma)
        except CellValueError as exc:
            self.problem(grid.ws.title, row, col, location, str(exc))
            return None
        if not (number >= 1 and float(number).is_integer()):
            self.problem(grid.ws.title, row, col, location,
                         f"{header!r} is {number:g}: a mode number is a whole number 1, 2, …")
            return None
        return int(number)

    def _set_group(self: Any, grid: Grid, spec: TableSpec, parent_path: tuple[str, ...],
                   child: str, group: _Group, what: str, parent_sheet: str,
                   span: Callable[[int], str], value_columns: list[Column],
                   incomplete: bool) -> None:
        """One row's list: numbered 1 … N, in that order; not beside what it replaces."""
        sheet = grid.ws.title
        parent_loc = (*parent_path, group.parent)
        loc = (*parent_loc, child)
        entries = sorted(group.entries, key=lambda e: e.number)
        rows = sorted(e.row for e in entries)
        first = rows[0]
        parent = self._get(parent_loc) or {}
        key = parent.get(spec.key) if isinstance(parent, dict) else None
        name = f"the {what} at {_shown_key(key)}" if isinstance(key, float) else \
            f"{what} {_shown_key(key)}"
        numbers = [e.number for e in entries if e.number > 0]
        group.failed = len(numbers) < len(entries)
        repeated = sorted({n for n in numbers if numbers.count(n) > 1})
        for number in repeated:
            twice = [e.row for e in entries if e.number == number]
            self.problem(sheet, twice[1], 0, span(twice[1]),
                         f"mode {number} of {name} is given in rows "
                         f"{', '.join(map(str, twice))}: keep one")
            group.failed = True
        missing = sorted(set(range(1, max(numbers, default=0) + 1)) - set(numbers))
        if missing and not repeated:
            group.failed = True
            if not incomplete:  # else the gap may be a row whose key or number is bad
                self.problem(sheet, first, 0, span(first),
                             f"{name} has modes {', '.join(map(str, sorted(numbers)))}: "
                             f"mode {', '.join(map(str, missing))} is missing (number the "
                             "modes 1, 2, … by ascending frequency, without gaps)")
        given = [(f, label) for f, label in REPLACED_BY_THE_LIST.get((*parent_path, child),
                                                                     {}).items()
                 if isinstance(parent, dict) and parent.get(f) is not None]
        for f, label in given:
            place = self.result.locations.get(json_path((*parent_loc, f)), "")
            self.problem(parent_sheet, 0, 0, place or quote_sheet(parent_sheet),
                         f"{name} gives {label} here and structure modes in "
                         f"{_rows_text(rows)} of sheet {sheet!r}: give one or the other "
                         "(the modes replace ω1, ω2 and k2, m2: stoelzner2020 takes ω1, ω2 from "
                         "them by the paper's rule)")
            self._fail((*parent_loc, f))
        self._place(loc, span(first))
        self._set(loc, [], None)
        for k, entry in enumerate(entries):
            self._place((*loc, k), span(entry.row))
            self._set((*loc, k), {}, None)
            for column in value_columns:
                assert column.fs is not None
                value, data_type = entry.cells[column.index]
                row, col = entry.row, column.index
                if (is_empty(value) and not maybe_unsaved(value, data_type)) or \
                        (value is None and data_type is None):
                    self.problem(sheet, row, col, cell_location(sheet, row, col),
                                 f"this row has no {column.spec.headers[0]!r}: fill it in, "
                                 "or delete the row")
                    self._fail((*loc, k, column.spec.field))
                self._read_into((*loc, k, column.spec.field), grid.ws, row, col, column.fs,
                                column.unit, value, data_type, have_value=True)
        if group.failed:
            self._fail(loc)


def _find_parent(parents: list[Any], key: str, value: Any) -> int | None:
    for i, parent in enumerate(parents):
        if not isinstance(parent, dict) or key not in parent:
            continue
        there = parent[key]
        if isinstance(value, float) and isinstance(there, float):
            if math.isclose(there, value, rel_tol=KEY_REL_TOL):
                return i
        elif there == value:
            return i
    return None


def _shown_key(value: Any) -> str:
    return f"{value:g} m" if isinstance(value, float) else repr(value)


def _rows_text(rows: list[int]) -> str:
    return f"row {rows[0]}" if len(rows) == 1 else f"rows {', '.join(map(str, rows))}"
