"""Page geometry, paragraph styles, colours and table styles of the report."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from reportlab.lib import colors
from reportlab.lib.enums import TA_LEFT, TA_RIGHT
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm

from loadcheck.report import fonts

PAGE_SIZE = A4
MARGIN_SIDE = 16 * mm
MARGIN_TOP = 20 * mm
MARGIN_BOTTOM = 20 * mm
FRAME_WIDTH = PAGE_SIZE[0] - 2 * MARGIN_SIDE

HEADER_SIZE = 7.5
FOOTER_SIZE = 7.5
BODY_SIZE = 9
TABLE_SIZE = 8.0
SMALL_SIZE = 8.0
"""Tables never print below 8 pt."""

GREY = colors.HexColor("#555555")
LIGHT = colors.HexColor("#E8ECF2")
RULE = colors.HexColor("#9AA3AE")
FAIL = colors.HexColor("#B00020")
PASS = colors.HexColor("#1B6E20")
WARN = colors.HexColor("#8A5A00")

SERIES_COLOURS = [
    colors.HexColor(c)
    for c in ("#1F5AA6", "#C8102E", "#2E8B57", "#E08A00", "#6A3D9A", "#17A2B8",
              "#8C564B", "#D62FA0", "#7F7F7F", "#6B8E23")
]
SPAN_COLOURS = [colors.HexColor(c) for c in ("#DCE9F7", "#FBE3C8", "#E2F2DF", "#EFE0F5")]


@dataclass(frozen=True)
class LineStyle:
    """How one series is drawn: colour, dash pattern and marker shape. Two styles of
    `LINE_STYLES` always differ in dash pattern and in marker shape, so a greyscale print
    still tells them apart."""

    colour: Any
    dash: tuple[float, ...] | None
    marker: str


_DASHES: tuple[tuple[float, ...] | None, ...] = (
    None, (6, 2), (1.5, 1.5), (6, 2, 1.5, 2), (3, 3), (9, 2, 2, 2, 2, 2), (12, 3),
    (1, 3), (5, 1.5, 1, 1.5, 1, 1.5))
_MARKERS = ("FilledCircle", "FilledSquare", "FilledDiamond", "FilledTriangle", "Cross",
            "FilledStarFive", "Circle", "Square", "Diamond")
LINE_STYLES: tuple[LineStyle, ...] = tuple(
    LineStyle(SERIES_COLOURS[i], _DASHES[i], _MARKERS[i]) for i in range(len(_DASHES)))
"""The n-th method of a report (or series of a figure) is drawn in LINE_STYLES[n] in every
figure; beyond nine, the styles repeat."""


def line_style(n: int) -> LineStyle:
    """The style of the n-th method or series (0-based)."""
    return LINE_STYLES[n % len(LINE_STYLES)]


def _style(name: str, size: float, bold: bool = False, **extra: Any) -> ParagraphStyle:
    extra.setdefault("leading", size * 1.25)
    return ParagraphStyle(name, fontName=fonts.BOLD if bold else fonts.REGULAR, fontSize=size,
                          **extra)


TITLE = _style("title", 18, bold=True, spaceAfter=4 * mm, leading=22)
SUBTITLE = _style("subtitle", 11, textColor=GREY, spaceAfter=6 * mm)
H1 = _style("h1", 14, bold=True, spaceBefore=2 * mm, spaceAfter=3 * mm)
H2 = _style("h2", 11, bold=True, spaceBefore=4 * mm, spaceAfter=2 * mm)
H3 = _style("h3", 9.5, bold=True, spaceBefore=3 * mm, spaceAfter=1.5 * mm)
BODY = _style("body", BODY_SIZE, spaceAfter=2 * mm)
NOTE = _style("note", SMALL_SIZE + 0.5, textColor=GREY, spaceAfter=2 * mm)
BULLET = _style("bullet", BODY_SIZE, leftIndent=4 * mm, bulletIndent=0, spaceAfter=1 * mm,
                bulletFontName=fonts.REGULAR)
CELL = _style("cell", TABLE_SIZE, alignment=TA_LEFT)
CELL_BOLD = _style("cell-bold", TABLE_SIZE, bold=True)
CELL_SMALL = _style("cell-small", SMALL_SIZE, leading=SMALL_SIZE * 1.2)
HEAD = _style("head", SMALL_SIZE, bold=True, leading=SMALL_SIZE * 1.2)
HEAD_RIGHT = _style("head-right", SMALL_SIZE, bold=True, leading=SMALL_SIZE * 1.2,
                    alignment=TA_RIGHT)
CAPTION = _style("caption", SMALL_SIZE + 0.5, textColor=GREY, spaceBefore=1 * mm,
                 spaceAfter=4 * mm)


def grid_style(
    header_rows: int = 1,
    numeric_from: int | None = None,
    group_rows: Sequence[int] = (),
    extra: Sequence[tuple[Any, ...]] = (),
) -> list[tuple[Any, ...]]:
    """The commands of a data table: light header, thin rules, numbers right-aligned.

    :param header_rows: rows at the top printed as header (repeated on every page).
    :param numeric_from: first column that holds numbers (right-aligned).
    :param group_rows: rows that head a group (spanned, shaded).
    """
    commands: list[tuple[Any, ...]] = [
        ("FONT", (0, 0), (-1, -1), fonts.REGULAR, TABLE_SIZE),
        ("FONT", (0, 0), (-1, header_rows - 1), fonts.BOLD, SMALL_SIZE),
        ("LEADING", (0, 0), (-1, -1), TABLE_SIZE * 1.2),
        ("TEXTCOLOR", (0, 0), (-1, header_rows - 1), colors.black),
        ("BACKGROUND", (0, 0), (-1, header_rows - 1), LIGHT),
        ("LINEBELOW", (0, header_rows - 1), (-1, header_rows - 1), 0.6, RULE),
        ("LINEBELOW", (0, header_rows), (-1, -1), 0.2, RULE),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("VALIGN", (0, 0), (-1, header_rows - 1), "BOTTOM"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.2),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 1.6),
        ("LEFTPADDING", (0, 0), (-1, -1), 2.5),
        ("RIGHTPADDING", (0, 0), (-1, -1), 2.5),
    ]
    if numeric_from is not None:
        commands.append(("ALIGN", (numeric_from, 0), (-1, -1), "RIGHT"))
    for row in group_rows:
        commands += [
            ("SPAN", (0, row), (-1, row)),
            ("BACKGROUND", (0, row), (-1, row), colors.HexColor("#F4F6F9")),
            ("FONT", (0, row), (-1, row), fonts.BOLD, TABLE_SIZE),
            ("ALIGN", (0, row), (-1, row), "LEFT"),
        ]
    commands += list(extra)
    return commands
