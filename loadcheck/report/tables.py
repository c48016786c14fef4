"""Building data tables that paginate cleanly, however many rows they have.

A reportlab `Table` that spans many pages is split again and again, which costs time
growing with the square of its rows. Long tables are therefore built as blocks of at
most `BLOCK_ROWS` rows, each with the header rows repeated; a block that does not fit
a page splits once, with its header repeated too.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph, Table, TableStyle

from loadcheck.report import fonts
from loadcheck.report.formatting import xml
from loadcheck.report.styles import (
    FRAME_WIDTH,
    HEAD,
    HEAD_RIGHT,
    SMALL_SIZE,
    TABLE_SIZE,
    grid_style,
)

BLOCK_ROWS = 45
CELL_PADDING = 5.0

T = TypeVar("T")

_PIECES = re.compile(r"\S*?[_,]|\S+|\s+")


class HeaderText(str):
    """Header cell text; `right` aligns it right (over a column of numbers), `centre`
    centres it (over a group of columns)."""

    right: bool = False
    centre: bool = False

    def __new__(cls, text: str, right: bool = False, centre: bool = False) -> HeaderText:
        obj = super().__new__(cls, text)
        obj.right = right
        obj.centre = centre
        return obj


def wrap_lines(text: str, width: float, size: float = SMALL_SIZE, bold: bool = True) -> list[str]:
    """`text` broken into lines that fit `width`, at spaces or after underscores and commas
    (so that ``acceleration_rad_s2`` breaks as ``acceleration_`` / ``rad_s2`` and Φ5,s,checked
    as Φ5,s, / checked, never mid-word)."""
    lines: list[str] = []
    current = ""
    for piece in _PIECES.findall(text):
        if piece.isspace():
            current += " " if current else ""
            continue
        candidate = current + piece
        if not current.strip() or fonts.text_width(candidate.rstrip(), size, bold) <= width:
            current = candidate
        else:
            lines.append(current.rstrip())
            current = piece
    lines.append(current.rstrip())
    return lines


def header_cell(text: str, width: float, right: bool) -> str | Paragraph:
    """A bold header cell broken at spaces and underscores: plain lines (fast), or a
    paragraph that may also break inside a word when one piece is wider than the column."""
    avail = max(width - CELL_PADDING, 10.0)
    lines = wrap_lines(text, avail)
    if all(fonts.text_width(line, SMALL_SIZE, True) <= avail for line in lines):
        return "\n".join(lines)
    return Paragraph("<br/>".join(xml(line) for line in lines), HEAD_RIGHT if right else HEAD)


def data_table(
    header: Sequence[Sequence[Any]],
    rows: Sequence[Sequence[Any]],
    col_widths: Sequence[float] | None = None,
    *,
    numeric_from: int | None = None,
    group_rows: Sequence[int] = (),
    extra_style: Sequence[tuple[Any, ...]] = (),
    row_style: Any = None,
) -> list[Flowable]:
    """A header and its rows as one or more tables, header repeated on every page.

    :param group_rows: indices into `rows` of rows that head a group (spanned, shaded).
    :param row_style: callable (row index in `rows`, row) → style commands for that row,
        with row coordinates relative to the row itself (0).
    """
    n_header = len(header)
    widths = list(col_widths) if col_widths is not None else None
    header, header_align = _header_cells(header, widths, numeric_from, extra_style)
    if not rows:
        rows = [["–"] + [""] * (len(header[0]) - 1)]
    groups = set(group_rows)
    body = [list(r) for r in rows]

    def commands_for(lo: int, hi: int) -> list[tuple[Any, ...]]:
        """The style of a table of the header and body rows lo … hi − 1."""
        local_groups = [n_header + i - lo for i in range(lo, hi) if i in groups]
        commands = grid_style(n_header, numeric_from, local_groups)
        if row_style is not None:
            for i in range(lo, hi):
                for command in row_style(i, body[i]) or ():
                    name, (c0, r0), (c1, r1), *args = command
                    row = n_header + i - lo
                    commands.append((name, (c0, row + r0), (c1, row + r1), *args))
        # no widows and orphans: the header with the first rows, the last rows together,
        # a group's heading row with its first row
        count = hi - lo
        if lo == 0:
            commands.append(("NOSPLIT", (0, 0), (-1, n_header + min(1, count - 1))))
        if hi == len(body):
            commands.append(("NOSPLIT", (0, n_header + max(count - 3, 0)), (-1, -1)))
        for row in local_groups:
            if row + 1 < n_header + count:
                commands.append(("NOSPLIT", (0, row), (-1, row + 1)))
        return commands + list(extra_style) + header_align

    flowables: list[Flowable] = []
    for lo in range(0, len(body), BLOCK_ROWS):
        hi = min(lo + BLOCK_ROWS, len(body))
        if lo == 0:
            flowables.append(_table(header, body[lo:hi], widths, commands_for(lo, hi)))
        else:
            flowables.append(_ContinuedBlock(header, body, lo, hi, widths, commands_for))
    return flowables


def _table(header: list[list[Any]], block: list[list[Any]], widths: list[float] | None,
           commands: list[tuple[Any, ...]]) -> Table:
    table = Table(header + block, colWidths=widths, repeatRows=len(header), hAlign="LEFT",
                  splitByRow=1)
    table.setStyle(TableStyle(commands))
    return table


def _without_header(commands: Sequence[tuple[Any, ...]], n_header: int) -> list[tuple[Any, ...]]:
    """Style commands of a table with its `n_header` header rows taken away."""
    out: list[tuple[Any, ...]] = []
    for name, (c0, r0), (c1, r1), *args in commands:
        if 0 <= r0 < n_header and 0 <= r1 < n_header:
            continue
        r0 = r0 - n_header if r0 >= n_header else (0 if r0 >= 0 else r0)
        r1 = r1 - n_header if r1 >= n_header else r1
        out.append((name, (c0, r0), (c1, r1), *args))
    return out


class _ContinuedBlock(Flowable):
    """A further block (rows lo … hi − 1) of a long table: with the header where it starts
    a page, without it where it goes on below the block before (no header in mid-page);
    split there, its rest starts the next page with the header."""

    def __init__(self, header: list[list[Any]], body: list[list[Any]], lo: int, hi: int,
                 widths: list[float] | None,
                 commands_for: Callable[[int, int], list[tuple[Any, ...]]]):
        super().__init__()
        self.hAlign = "LEFT"
        self._header, self._body, self._lo, self._hi = header, body, lo, hi
        self._widths, self._commands_for = widths, commands_for
        self._tables: dict[bool, Table] = {}
        self._headed = True

    def _table(self) -> Table:
        frame = getattr(self, "_frame", None)
        self._headed = frame is None or bool(getattr(frame, "_atTop", 1))
        if self._headed not in self._tables:
            commands = self._commands_for(self._lo, self._hi)
            rows = self._body[self._lo:self._hi]
            if self._headed:
                table = _table(self._header, rows, self._widths, commands)
            else:
                table = Table(rows, colWidths=self._widths, hAlign="LEFT", splitByRow=1)
                table.setStyle(TableStyle(_without_header(commands, len(self._header))))
            self._tables[self._headed] = table
        return self._tables[self._headed]

    def wrap(self, availWidth: float, availHeight: float) -> tuple[float, float]:
        self.width, self.height = self._table().wrapOn(self.canv, availWidth, availHeight)
        return self.width, self.height

    def split(self, availWidth: float, availHeight: float) -> list[Flowable]:
        table = self._table()
        pieces = table.splitOn(self.canv, availWidth, availHeight)
        if self._headed or len(pieces) != 2:
            return pieces
        done = len(pieces[0]._cellvalues)
        return [pieces[0], _ContinuedBlock(self._header, self._body, self._lo + done,
                                           self._hi, self._widths, self._commands_for)]

    def drawOn(self, canvas: Any, x: float, y: float, _sW: float = 0) -> None:  # noqa: N802
        self._tables[self._headed].drawOn(canvas, x, y, _sW)


def _header_cells(
    header: Sequence[Sequence[Any]],
    widths: Sequence[float] | None,
    numeric_from: int | None,
    extra_style: Sequence[tuple[Any, ...]],
) -> tuple[list[list[Any]], list[tuple[Any, ...]]]:
    """Header rows with their text broken to the column widths, and their alignment."""
    spans: dict[tuple[int, int], int] = {}
    for command in extra_style:
        if command[0] == "SPAN":
            (c0, r0), (c1, _r1) = command[1], command[2]
            spans[(r0, c0)] = c1
    out: list[list[Any]] = []
    align: list[tuple[Any, ...]] = []
    for r, row in enumerate(header):
        cells: list[Any] = []
        for c, value in enumerate(row):
            if isinstance(value, str) and value and widths is not None:
                last = spans.get((r, c), c)
                width = sum(widths[c:last + 1])
                right = value.right if isinstance(value, HeaderText) else (
                    numeric_from is not None and c >= numeric_from)
                centre = isinstance(value, HeaderText) and value.centre
                cells.append(header_cell(value, width, right))
                align.append(("ALIGN", (c, r), (c, r),
                              "CENTRE" if centre else "RIGHT" if right else "LEFT"))
            else:
                cells.append(value)
        out.append(cells)
    return out, align


def chunks(items: Sequence[T], size: int) -> list[list[T]]:
    """`items` in consecutive pieces of at most `size`."""
    return [list(items[i:i + size]) for i in range(0, len(items), size)] or [[]]


def spread(fixed: Sequence[float], count: int, total: float = FRAME_WIDTH,
           maximum: float | None = None) -> list[float]:
    """Column widths: the `fixed` ones, then `count` equal ones filling `total`."""
    rest = max(total - sum(fixed), 0.0)
    each = rest / count if count else 0.0
    if maximum is not None:
        each = min(each, maximum)
    return [*fixed, *([each] * count)]


def auto_widths(
    header: Sequence[str],
    rows: Sequence[Sequence[str]],
    flexible: Sequence[int],
    total: float = FRAME_WIDTH,
    minimum_flexible: float = 18 * mm,
) -> list[float]:
    """Column widths from the content.

    Every fixed column gets at least its widest cell and its header's longest unbreakable
    piece; spare width first lets headers stand on one line, then goes to the `flexible`
    columns (wrapping text), which otherwise share what is left in proportion to their
    content (at least `minimum_flexible` each).
    """
    pad = CELL_PADDING + 1
    low: list[float] = []
    high: list[float] = []
    for c, title in enumerate(header):
        pieces = [p for p in _PIECES.findall(title) if not p.isspace()] or [""]
        piece = max(fonts.text_width(p, SMALL_SIZE, True) for p in pieces)
        full = fonts.text_width(title, SMALL_SIZE, True)
        body = max((fonts.text_width(r[c], TABLE_SIZE) for r in rows if c < len(r)), default=0)
        low.append(max(piece, body) + pad)
        high.append(max(full, body) + pad)
    fixed = [c for c in range(len(header)) if c not in flexible]
    widths = list(low)
    wanted = sum(high[c] for c in flexible)
    spare = total - sum(low[c] for c in fixed) - wanted
    growth = sum(high[c] - low[c] for c in fixed)
    if spare > 0 and growth > 0:
        used = min(spare, growth)
        for c in fixed:
            widths[c] = low[c] + (high[c] - low[c]) * used / growth
        spare -= used
    rest = total - sum(widths[c] for c in fixed)
    if flexible:
        if spare >= 0:
            for c in flexible:
                widths[c] = high[c] + spare / len(flexible)
        else:
            for c in flexible:
                widths[c] = max(minimum_flexible, rest * high[c] / wanted)
    scale = total / sum(widths) if sum(widths) > total else 1.0
    return [w * scale for w in widths]
