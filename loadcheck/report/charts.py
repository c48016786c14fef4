"""Vector plots of `loadcheck.results.Figure` data with reportlab.graphics.

A figure is drawn as a line plot with nice axis steps, axis titles with their units, a
grid, shaded spans (e.g. the acceleration, coast and deceleration phases), vertical
markers (e.g. t_max), optional horizontal reference lines (e.g. the assumed Φ5) and a
legend under the plot that names every line, span and marker. Every series has its own
`LineStyle` (colour, dash pattern and marker shape), so that a black-and-white print
still separates them; a caller that plots methods passes each method's fixed style, the
same in every figure. Points over unordered categories (configurations) are not joined.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

from reportlab.graphics import renderPDF
from reportlab.graphics.charts.lineplots import LinePlot
from reportlab.graphics.shapes import Drawing, Group, Line, Rect, String
from reportlab.graphics.widgets.markers import makeMarker
from reportlab.lib import colors
from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph

from loadcheck.report import fonts
from loadcheck.report.formatting import axis_title, display_unit, number, to_display, xml
from loadcheck.report.pages import fit_text
from loadcheck.report.styles import (
    CAPTION,
    FRAME_WIDTH,
    GREY,
    H3,
    SPAN_COLOURS,
    LineStyle,
    line_style,
)
from loadcheck.results import Figure

TICK_SIZE = 7.5
LABEL_SIZE = 8
LEGEND_SIZE = 7.5
LEGEND_ROW = 10.5
SYMBOLS_UP_TO = 40
"""Series with at most this many points get a marker at every point."""


@dataclass(frozen=True)
class ReferenceLine:
    """A horizontal line across the plot, e.g. the assumed Φ5."""

    label: str
    y: float


def nice_axis(lo: float, hi: float, target: int = 6) -> tuple[float, float, float]:
    """An axis range that contains lo…hi with a round step, about `target` steps."""
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return 0.0, 1.0, 0.2
    if hi < lo:
        lo, hi = hi, lo
    if hi - lo <= 1e-9 * max(abs(lo), abs(hi)) or hi - lo < 1e-200:
        # (nearly) constant: a band around the value
        pad = max(abs(lo), abs(hi)) * 0.1 or 1.0
        lo, hi = lo - pad, hi + pad
    raw = (hi - lo) / target
    magnitude = 10 ** math.floor(math.log10(raw))
    step = magnitude
    for multiple in (1, 2, 2.5, 5, 10):
        step = multiple * magnitude
        if (hi - lo) / step <= target:
            break
    start = math.floor(lo / step + 1e-9) * step
    stop = math.ceil(hi / step - 1e-9) * step
    return start, stop, step


def tick_format(step: float):
    """A label formatter that shows as many decimals as the step needs."""
    if not 1e-4 <= step < 1e7:
        return lambda value: number(value, 3)
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    if abs(step * 10**decimals - round(step * 10**decimals)) > 1e-6:
        decimals += 1

    def fmt(value: float) -> str:
        text = f"{value:.{decimals}f}"
        if text.lstrip("-").strip("0.") == "":
            text = "0" if decimals == 0 else f"{0:.{decimals}f}"
        return text.replace("-", "\u2212")

    return fmt


def _finite_points(xs: Sequence[float], ys: Sequence[float]) -> list[tuple[float, float]]:
    return [(x, y) for x, y in zip(xs, ys, strict=False) if math.isfinite(x) and math.isfinite(y)]


def figure_drawing(
    figure: Figure,
    width: float = FRAME_WIDTH,
    plot_height: float = 62 * mm,
    reference_lines: Sequence[ReferenceLine] = (),
    integer_x: bool = False,
    styles: Sequence[LineStyle] | None = None,
    points_only: bool = False,
) -> Drawing | None:
    """The figure as a vector drawing, or None when it has no finite point to draw.

    :param styles: one style per series of `figure` (default: `line_style` by position).
    :param points_only: markers without joining lines (for unordered categories).
    """
    fonts.register_fonts()
    all_styles = list(styles) if styles is not None else []
    emphasised = emphasis(figure)
    if emphasised is not None and styles is None:
        kin = _family(figure.series[emphasised].label)
        others = iter(range(len(figure.series)))
        all_styles = [EMPHASIS if i == emphasised else
                      BACKGROUND if _family(s.label) == kin else line_style(next(others))
                      for i, s in enumerate(figure.series)]
    all_styles += [line_style(i) for i in range(len(all_styles), len(figure.series))]
    x_factor = to_display(1.0, figure.x_unit)
    y_factor = to_display(1.0, figure.y_unit)
    series = []
    series_styles: list[LineStyle] = []
    for s, style in zip(figure.series, all_styles, strict=False):
        points = _finite_points([x * x_factor for x in s.x], [y * y_factor for y in s.y])
        if points:
            series.append((s.label, points))
            series_styles.append(style)
    if not series:
        return None
    if EMPHASIS in series_styles:  # the emphasised series drawn last, on top
        order = sorted(range(len(series)), key=lambda i: series_styles[i] is EMPHASIS)
        series = [series[i] for i in order]
        series_styles = [series_styles[i] for i in order]
    xs = [p[0] for _, pts in series for p in pts]
    ys = [p[1] for _, pts in series for p in pts]
    xs += [m.x * x_factor for m in figure.markers]
    xs += [v for s in figure.spans for v in (s.x_start * x_factor, s.x_end * x_factor)]
    ys += [r.y for r in reference_lines]
    x0, x1, x_step = nice_axis(min(xs), max(xs))
    x_ticks: list[float] | None = None
    if not integer_x and max(xs) > min(xs):
        # the axis ends at the data (no empty stretch to the next round number); the
        # ticks stay at round values inside it
        x0, x1 = min(xs), max(xs)
        first = math.ceil(x0 / x_step - 1e-9) * x_step
        x_ticks = [first + k * x_step for k in range(int((x1 - first) / x_step + 1e-9) + 1)]
    if integer_x:
        x0, x1 = math.floor(min(xs)) - 0.5, math.ceil(max(xs)) + 0.5
        x_step = max(1.0, nice_axis(x0, x1, 10)[2])
    y0, y1, y_step = nice_axis(min(ys), max(ys))

    with_markers = [(points_only or len(pts) <= SYMBOLS_UP_TO)
                    and series_styles[i].marker != "" for i, (_, pts) in enumerate(series)]
    legend: list[tuple[str, str, object]] = []
    background = [label for i, (label, _) in enumerate(series)
                  if series_styles[i] is BACKGROUND]
    for i, (label, _) in enumerate(series):
        if series_styles[i] is BACKGROUND:
            if label == background[0]:
                legend.append((f"the other {len(background)} (light grey)", "plain line",
                               BACKGROUND))
            continue
        legend.append((label, "line" if with_markers[i] else "plain line", series_styles[i]))
    legend += [(s.label, "span", SPAN_COLOURS[i % len(SPAN_COLOURS)])
               for i, s in enumerate(figure.spans)]
    legend += [(f"{m.label} = {number(m.x * x_factor)} {display_unit(figure.x_unit)}".strip(),
                "marker", colors.black) for m in figure.markers]
    legend += [(f"{r.label} = {number(r.y)}", "reference", GREY) for r in reference_lines]
    left = 17 * mm
    widest = max((fonts.text_width(label, LEGEND_SIZE) for label, _, _ in legend), default=0)
    columns = 1
    for candidate in (4, 3, 2):
        if widest + 26 <= (width - left) / candidate:
            columns = candidate
            break
    legend_rows = math.ceil(len(legend) / columns)

    right, top = 4 * mm, 3 * mm
    bottom_axis = 11 * mm
    legend_height = legend_rows * LEGEND_ROW + 2
    height = top + plot_height + bottom_axis + legend_height
    drawing = Drawing(width, height)
    plot_x, plot_y = left, legend_height + bottom_axis
    plot_w = width - left - right

    def x_pos(x: float) -> float:
        return plot_x + (x - x0) / (x1 - x0) * plot_w

    def y_pos(y: float) -> float:
        return plot_y + (y - y0) / (y1 - y0) * plot_height

    for i, span in enumerate(figure.spans):
        a = min(max(x_pos(span.x_start * x_factor), plot_x), plot_x + plot_w)
        b = min(max(x_pos(span.x_end * x_factor), plot_x), plot_x + plot_w)
        drawing.add(Rect(a, plot_y, max(b - a, 0.1), plot_height, strokeColor=None,
                         fillColor=SPAN_COLOURS[i % len(SPAN_COLOURS)]))
        # the phase named in the plot itself, not only in the legend (greyscale): in
        # full where it fits, else by its first letters
        for label in (span.label, span.label[:3] + "."):
            if b - a >= fonts.text_width(label, TICK_SIZE) + 3:
                drawing.add(_text((a + b) / 2, plot_y + 3, label, TICK_SIZE, "middle"))
                break

    plot = LinePlot()
    plot.x, plot.y, plot.width, plot.height = plot_x, plot_y, plot_w, plot_height
    plot.data = [pts for _, pts in series]
    plot.joinedLines = 0 if points_only else 1
    for axis, lo, hi, step in ((plot.xValueAxis, x0, x1, x_step),
                               (plot.yValueAxis, y0, y1, y_step)):
        axis.valueMin, axis.valueMax, axis.valueStep = lo, hi, step
        if axis is plot.xValueAxis and integer_x:
            axis.valueSteps = [float(v) for v in range(math.ceil(lo), math.floor(hi) + 1,
                                                        int(step))]
        elif axis is plot.xValueAxis and x_ticks is not None:
            axis.valueSteps = x_ticks
        axis.labels.fontName = fonts.REGULAR
        axis.labels.fontSize = TICK_SIZE
        axis.labelTextFormat = tick_format(step)
        axis.visibleGrid = 1
        axis.gridStrokeColor = colors.HexColor("#D5D9DE")
        axis.gridStrokeWidth = 0.3
        axis.strokeWidth = 0.6
        axis.avoidBoundFrac = 0
        axis.rangeRound = "none"
    plot.xValueAxis.labels.dy = -2
    for i in range(len(series)):
        style = series_styles[i]
        plot.lines[i].strokeColor = style.colour
        plot.lines[i].strokeWidth = (2.0 if style is EMPHASIS else
                                     0.6 if style is BACKGROUND else 1.1)
        if style.dash is not None:
            plot.lines[i].strokeDashArray = list(style.dash)
        if with_markers[i]:
            plot.lines[i].symbol = _marker(style, 4.2 if points_only else 3.4)
    drawing.add(plot)

    for reference in reference_lines:
        y = y_pos(reference.y)
        drawing.add(Line(plot_x, y, plot_x + plot_w, y, strokeColor=GREY, strokeWidth=0.9,
                         strokeDashArray=[4, 2]))
    for marker in figure.markers:
        x = x_pos(marker.x * x_factor)
        drawing.add(Line(x, plot_y, x, plot_y + plot_height, strokeColor=colors.black,
                         strokeWidth=0.8, strokeDashArray=[1.5, 1.5]))
        label = String(x + 2, plot_y + plot_height - 8, marker.label, fontName=fonts.REGULAR,
                       fontSize=TICK_SIZE, fillColor=colors.black)
        if x + 2 + fonts.text_width(marker.label, TICK_SIZE) > plot_x + plot_w:
            label.x, label.textAnchor = x - 2, "end"
        drawing.add(label)

    drawing.add(_text(plot_x + plot_w / 2, legend_height + 1.5 * mm,
                      axis_title(figure.x_label, figure.x_unit), LABEL_SIZE, "middle"))
    y_title = _text(0, 0, axis_title(figure.y_label, figure.y_unit), LABEL_SIZE, "middle")
    y_title.transform = (0, 1, -1, 0, 4 * mm, plot_y + plot_height / 2)
    drawing.add(y_title)

    column_width = (width - left) / columns
    for n, (label, kind, colour) in enumerate(legend):
        row, column = divmod(n, columns)
        lx = left + column * column_width
        ly = legend_height - (row + 1) * LEGEND_ROW + 3
        if kind == "span":
            drawing.add(Rect(lx, ly - 1, 18, 6, fillColor=colour, strokeColor=None))
        elif kind in ("line", "plain line"):
            assert isinstance(colour, LineStyle)
            if not points_only:
                drawing.add(Line(lx, ly + 2, lx + 18, ly + 2, strokeColor=colour.colour,
                                 strokeWidth=1.2,
                                 strokeDashArray=list(colour.dash) if colour.dash else None))
            if kind == "line":
                sample = _marker(colour, 4.2)
                sample.x, sample.y = lx + 9, ly + 2
                drawing.add(sample)
        else:
            dash = [1.5, 1.5] if kind == "marker" else [4, 2]
            drawing.add(Line(lx, ly + 2, lx + 18, ly + 2, strokeColor=colour, strokeWidth=0.9,
                             strokeDashArray=dash))
        drawing.add(_text(lx + 22, ly, fit_text(label, column_width - 26, LEGEND_SIZE),
                          LEGEND_SIZE))
    return drawing


EMPHASIS = LineStyle(colors.black, None, "FilledCircle")
"""The one series a crowded figure is about (its label says '(worst)'): bold, black."""
BACKGROUND = LineStyle(colors.HexColor("#B8B8B8"), None, "")
"""Every other series of a crowded figure: thin, light grey, no marker (after Stölzner et
al. 2020, Figure 5: the worst coast time bold, the others light grey)."""
CROWDED = 5
"""A figure with more series than this cannot tell them apart by dash and marker in
greyscale: one is emphasised, the rest form a grey background."""


def emphasis(figure: Figure) -> int | None:
    """The series a crowded figure emphasises: the one whose label ends '(worst)', among
    more than `CROWDED` of its family (labels alike up to their first digit, 't_B = …');
    series of other families (a quasi-static line) keep their own styles."""
    worst = [i for i, s in enumerate(figure.series) if s.label.rstrip().endswith("(worst)")]
    if len(worst) != 1:
        return None
    kin = _family(figure.series[worst[0]].label)
    return worst[0] if sum(_family(s.label) == kin for s in figure.series) > CROWDED else None


def _family(label: str) -> str:
    """A series label up to its first digit ('t_B = 12 s (worst)' → 't_B = ')."""
    return re.split(r"\d", label, maxsplit=1)[0]


def _marker(style: LineStyle, size: float):
    marker = makeMarker(style.marker)
    marker.size = size
    hollow = not style.marker.startswith("Filled") and style.marker != "Cross"
    marker.fillColor = colors.white if hollow else style.colour
    marker.strokeColor = style.colour
    marker.strokeWidth = 0.8
    return marker


def _text(x: float, y: float, text: str, size: float, anchor: str = "start") -> Group:
    """A label in the report font, the fallback font where it lacks a glyph."""
    width = fonts.text_width(text, size)
    start = x - width if anchor == "end" else x - width / 2 if anchor == "middle" else x
    group = Group()
    for font, piece in fonts.runs(text):
        group.add(String(start, y, piece, fontName=font, fontSize=size))
        start += fonts.text_width(piece, size)
    return group


class Plot(Flowable):
    """A drawing as a flowable that can be kept with the caption after it."""

    def __init__(self, drawing: Drawing, keep_with_next: bool = False):
        super().__init__()
        self.drawing = drawing
        self.width, self.height = drawing.width, drawing.height
        self.keepWithNext = 1 if keep_with_next else 0

    def wrap(self, availWidth: float, availHeight: float) -> tuple[float, float]:
        return self.width, self.height

    def draw(self) -> None:
        renderPDF.draw(self.drawing, self.canv, 0, 0)


def figure_block(
    figure: Figure,
    *,
    note: str = "",
    reference_lines: Sequence[ReferenceLine] = (),
    integer_x: bool = False,
    width: float = FRAME_WIDTH,
    styles: Sequence[LineStyle] | None = None,
    points_only: bool = False,
    plot_height: float = 62 * mm,
    number: int | None = None,
) -> list[Flowable]:
    """Title, plot and caption of a figure, kept on one page (and with a heading before);
    `number`: the figure's number in the document (Figure 1 …), referenced from the text."""
    drawing = figure_drawing(figure, width=width, plot_height=plot_height,
                             reference_lines=reference_lines, integer_x=integer_x,
                             styles=styles, points_only=points_only)
    title = Paragraph(xml(figure_title(figure.title, number)), H3)
    parts: list[Flowable] = [CondPageBreak(30 * mm), title]
    caption = " ".join(t for t in (figure.caption, note) if t)
    if drawing is None:
        parts.append(Paragraph("No finite values to plot.", CAPTION))
        if caption:
            parts.append(Paragraph(xml(caption), CAPTION))
        return parts
    # title, drawing and caption as one block that may shrink the drawing a little to
    # stand on the page it starts (instead of leaving a quarter of it empty)
    parts[1] = FigureBlock(title, drawing, Paragraph(xml(caption), CAPTION) if caption else None)
    return parts


class FigureBlock(Plot):
    """A figure's title, drawing and caption, never split; where the page has a little less
    room than the figure needs, the drawing is scaled down to fit (to `SMALLEST` of its
    size at most: a vector drawing stays legible), else the block goes to the next page."""

    SMALLEST = 0.75

    def __init__(self, title: Paragraph, drawing: Drawing, caption: Paragraph | None):
        super().__init__(drawing)
        self.title, self.caption = title, caption
        self.scale = 1.0
        self._heights = (0.0, 0.0)

    def wrap(self, availWidth: float, availHeight: float) -> tuple[float, float]:
        _, title_h = self.title.wrap(availWidth, availHeight)
        caption_h = self.caption.wrap(availWidth, availHeight)[1] if self.caption else 0.0
        self._heights = (title_h, caption_h)
        room = availHeight - title_h - caption_h
        self.scale = 1.0
        if room < self.drawing.height and room >= self.SMALLEST * self.drawing.height:
            self.scale = room / self.drawing.height
        self.width = availWidth
        self.height = title_h + self.drawing.height * self.scale + caption_h
        return self.width, self.height

    def split(self, availWidth: float, availHeight: float) -> list[Flowable]:
        return []  # never split: the frame moves it whole to the next page

    def getSpaceBefore(self) -> float:  # noqa: N802 (reportlab's name)
        return self.title.getSpaceBefore()

    def draw(self) -> None:
        caption_h = self._heights[1]
        canvas = self.canv
        drawing_h = self.drawing.height * self.scale
        self.title.drawOn(canvas, 0, caption_h + drawing_h)
        canvas.saveState()
        canvas.translate((self.drawing.width * (1 - self.scale)) / 2, caption_h)
        canvas.scale(self.scale, self.scale)
        renderPDF.draw(self.drawing, canvas, 0, 0)
        canvas.restoreState()
        if self.caption is not None:
            self.caption.drawOn(canvas, 0, 0)


def figure_title(title: str, number: int | None) -> str:
    """'Figure 3. title', or the title alone without a number."""
    return f"Figure {number}. {title}" if number is not None else title
