"""A worksheet as the readers see it: cell addresses as Excel writes them, cell values
read without creating cells, and a table's lines along or across the sheet."""

from __future__ import annotations

from typing import Any

from openpyxl.utils.cell import get_column_letter
from openpyxl.worksheet.worksheet import Worksheet


def cell_location(sheet: str, row: int, column: int) -> str:
    """``'Masses'!C7``: the sheet name always in quotes, as Excel writes it in formulas."""
    return f"{quote_sheet(sheet)}!{get_column_letter(column)}{row}"


def range_location(sheet: str, min_row: int, min_col: int, max_row: int, max_col: int) -> str:
    start = f"{get_column_letter(min_col)}{min_row}"
    end = f"{get_column_letter(max_col)}{max_row}"
    return f"{quote_sheet(sheet)}!{start}" + (f":{end}" if end != start else "")


def quote_sheet(sheet: str) -> str:
    return "'" + sheet.replace("'", "''") + "'"


def cell_value(ws: Worksheet, row: int, column: int) -> tuple[Any, str | None]:
    """A cell's value and type, without creating the cell (which would grow the sheet)."""
    cell = ws._cells.get((row, column))
    if cell is None:
        return None, None
    return cell.value, cell.data_type


def maybe_unsaved(value: Any, data_type: str | None) -> bool:
    """An empty cell that may be a formula without a saved result.

    A formula whose saved result is an empty text is stored as type "str" with an empty
    value (openpyxl then reads None, type "str"): that is a result, not a gap.
    """
    return value is None and data_type != "str"


class Grid:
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


def lines_text(grid: Grid, lines: list[int]) -> str:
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
