"""Heat maps as reportlab vector graphics: a grid of coloured cells, the value printed in
each cell where it fits, and a legend (colour bar with its range).

The colour scale runs from a light yellow to a dark violet with the lightness falling
monotonically with the value, so that a greyscale print still orders the cells.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from reportlab.graphics.shapes import Drawing, Line, Rect, String
from reportlab.lib import colors

from loadcheck.report import fonts

SCALE_STOPS: tuple[tuple[float, float, float], ...] = (
    (1.00, 0.96, 0.75),
    (0.99, 0.72, 0.38),
    (0.88, 0.36, 0.27),
    (0.52, 0.13, 0.38),
    (0.17, 0.05, 0.27),
)
"""The colour scale from the smallest to the largest value (RGB, 0…1), each stop darker
than the one before (luma 0.95, 0.76, 0.50, 0.26, 0.11)."""

NO_VALUE = colors.HexColor("#D9D9D9")


def luma(rgb: tuple[float, float, float]) -> float:
    """Rec. 601 luma of an RGB colour: the grey a black-and-white print gives it."""
    r, g, b = rgb
    return 0.299 * r + 0.587 * g + 0.114 * b


def scale_colour(fraction: float) -> tuple[float, float, float]:
    """The colour at `fraction` (0 the smallest value, 1 the largest) of the scale,
    linear between the stops (so the luma is linear, hence monotone, between them)."""
    t = min(max(fraction, 0.0), 1.0) * (len(SCALE_STOPS) - 1)
    k = min(int(t), len(SCALE_STOPS) - 2)
    u = t - k
    a, b = SCALE_STOPS[k], SCALE_STOPS[k + 1]
    return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]))


@dataclass(frozen=True)
class HeatMap:
    """Values on a grid: `values[row][column]`, None where there is no value."""

    title: str
    x_label: str
    x_ticks: Sequence[str]
    y_label: str
    y_ticks: Sequence[str]
    values: Sequence[Sequence[float | None]]
    low: float
    high: float
    value_label: str
    decimals: int = 2


CELL_FONT = 6.0
LABEL_FONT = 7.0


def heatmap_drawing(heat: HeatMap, width: float, row_height: float = 5.2 * 2.835,
                    legend: bool = True) -> Drawing:
    """The heat map as a drawing `width` wide: rows from the top (first y tick at the
    top), columns left to right, value text in each cell when it fits."""
    fonts.register_fonts()
    left, bottom = 30.0, 22.0
    legend_width = 58.0 if legend else 0.0
    n_rows, n_cols = len(heat.y_ticks), len(heat.x_ticks)
    grid_width = width - left - legend_width - 4.0
    cell_w = grid_width / max(n_cols, 1)
    height = bottom + n_rows * row_height + 14.0
    d = Drawing(width, height)
    top = bottom + n_rows * row_height
    d.add(String(left, top + 4.0, heat.title, fontName=fonts.BOLD, fontSize=LABEL_FONT + 0.5))
    span = heat.high - heat.low
    sample = f"{-abs(heat.high) if heat.low < 0 else heat.high:.{heat.decimals}f}"
    show_values = fonts.text_width(sample, CELL_FONT) + 2.0 <= cell_w
    for r, row in enumerate(heat.values):
        y = top - (r + 1) * row_height
        for c, value in enumerate(row):
            x = left + c * cell_w
            if value is None or not math.isfinite(value):
                d.add(Rect(x, y, cell_w, row_height, fillColor=NO_VALUE, strokeColor=colors.white,
                           strokeWidth=0.3))
                if show_values:
                    d.add(String(x + cell_w / 2, y + row_height / 2 - 2.0, "–",
                                 fontName=fonts.REGULAR, fontSize=CELL_FONT,
                                 textAnchor="middle"))
                continue
            fraction = (value - heat.low) / span if span > 0 else 0.5
            rgb = scale_colour(fraction)
            d.add(Rect(x, y, cell_w, row_height, fillColor=colors.Color(*rgb),
                       strokeColor=colors.white, strokeWidth=0.3))
            if show_values:
                ink = colors.white if luma(rgb) < 0.5 else colors.black
                d.add(String(x + cell_w / 2, y + row_height / 2 - 2.0,
                             f"{value:.{heat.decimals}f}".replace("-", "\u2212"),
                             fontName=fonts.REGULAR, fontSize=CELL_FONT, fillColor=ink,
                             textAnchor="middle"))
    for r, tick in enumerate(heat.y_ticks):
        y = top - (r + 0.5) * row_height - 2.3
        d.add(String(left - 2.0, y, tick, fontName=fonts.REGULAR, fontSize=LABEL_FONT,
                     textAnchor="end"))
    widest = max((fonts.text_width(t, LABEL_FONT) for t in heat.x_ticks), default=0.0)
    step = max(1, math.ceil((widest + 4.0) / max(cell_w, 1e-9)))
    for c, tick in enumerate(heat.x_ticks):
        if c % step:
            continue
        x = left + (c + 0.5) * cell_w
        d.add(String(x, bottom - 9.0, tick, fontName=fonts.REGULAR, fontSize=LABEL_FONT,
                     textAnchor="middle"))
    d.add(String(left + grid_width / 2, bottom - 19.0, heat.x_label, fontName=fonts.REGULAR,
                 fontSize=LABEL_FONT, textAnchor="middle"))
    d.add(String(left - 2.0, bottom - 9.0, heat.y_label, fontName=fonts.REGULAR,
                 fontSize=LABEL_FONT, textAnchor="end"))
    if legend:
        _legend(d, heat, width - legend_width + 6.0, bottom, top)
    return d


def _legend(d: Drawing, heat: HeatMap, x: float, bottom: float, top: float) -> None:
    """A vertical colour bar from the smallest (bottom) to the largest value (top)."""
    steps = 24
    bar_w = 9.0
    height = max(top - bottom, 30.0)
    for k in range(steps):
        rgb = scale_colour((k + 0.5) / steps)
        d.add(Rect(x, bottom + k * height / steps, bar_w, height / steps + 0.2,
                   fillColor=colors.Color(*rgb), strokeColor=None, strokeWidth=0))
    d.add(Rect(x, bottom, bar_w, height, fillColor=None, strokeColor=colors.black,
               strokeWidth=0.4))
    for value, y in ((heat.high, bottom + height), (heat.low, bottom)):
        d.add(Line(x + bar_w, y, x + bar_w + 2.0, y, strokeWidth=0.4))
        d.add(String(x + bar_w + 3.0, y - 2.3,
                     f"{value:.{heat.decimals}f}".replace("-", "\u2212"),
                     fontName=fonts.REGULAR, fontSize=LABEL_FONT))
    d.add(String(x, bottom - 9.0, heat.value_label, fontName=fonts.REGULAR,
                 fontSize=LABEL_FONT))
