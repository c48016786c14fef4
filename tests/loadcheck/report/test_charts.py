"""Vector plots: axis ranges, tick labels, and what ends up in the drawing."""

from __future__ import annotations

import io
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pypdf import PdfReader
from reportlab.graphics import renderPDF
from reportlab.graphics.shapes import Drawing

from loadcheck.report.charts import ReferenceLine, figure_drawing, nice_axis, tick_format
from loadcheck.results import Figure, Marker, Series, Span


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_nice_axis_contains_the_data_with_a_round_step(lo, hi):
    start, stop, step = nice_axis(lo, hi)
    assert start <= min(lo, hi) + 1e-9 * max(1.0, abs(lo), abs(hi))
    assert stop >= max(lo, hi) - 1e-9 * max(1.0, abs(lo), abs(hi))
    assert step > 0
    mantissa = step / 10 ** math.floor(math.log10(step))
    assert any(math.isclose(mantissa, m, rel_tol=1e-9) for m in (1, 2, 2.5, 5, 10))
    assert (stop - start) / step <= 12 + 1e-6


def test_nice_axis_of_a_constant_is_not_empty():
    start, stop, step = nice_axis(1.5, 1.5)
    assert start < 1.5 < stop and step > 0


def test_tick_labels_show_the_decimals_the_step_needs():
    assert tick_format(0.25)(1.5) == "1.50"
    assert tick_format(5)(10) == "10"
    assert tick_format(0.1)(-0.3) == "\u22120.3"


def _all_strings(drawing: Drawing) -> str:
    """Every text the drawing puts on paper, as a PDF text extractor reads it."""
    pdf = renderPDF.drawToString(drawing)
    return PdfReader(io.BytesIO(pdf)).pages[0].extract_text()


FIGURE = Figure(
    title="time history", x_label="time t", x_unit="s", y_label="boom tip x2", y_unit="m",
    series=[Series(label="x2(t)", x=[0, 1, 2, 3], y=[0, 0.2, -0.1, math.nan])],
    markers=[Marker(label="t_max", x=1.0)],
    spans=[Span(label="acceleration", x_start=0, x_end=0.5)],
)


def test_a_figure_has_axis_titles_with_units_and_a_legend_of_everything():
    drawing = figure_drawing(FIGURE, reference_lines=[ReferenceLine("assumed Φ5", 0.15)])
    assert drawing is not None
    texts = _all_strings(drawing)
    assert "time t in s" in texts and "boom tip x2 in m" in texts
    for legend in ("x2(t)", "acceleration", "t_max = 1.000 s", "assumed Φ5 = 0.1500"):
        assert legend in texts, legend
    assert "t_max" in texts  # the marker's own label at the line


def test_forces_are_plotted_in_kilonewtons():
    figure = FIGURE.model_copy(update={"y_unit": "N", "y_label": "force"})
    texts = _all_strings(figure_drawing(figure))
    assert "force in kN" in texts


def test_a_figure_without_finite_points_is_not_drawn():
    empty = FIGURE.model_copy(update={"series": [Series(label="nothing", x=[0.0],
                                                        y=[math.nan])]})
    assert figure_drawing(empty) is None


@pytest.mark.parametrize("n", [1, 2, 200])
def test_integer_axes_for_configuration_numbers(n):
    figure = Figure(title="by configuration", x_label="configuration no.", x_unit="1",
                    y_label="Φ5", y_unit="1",
                    series=[Series(label="m", x=[float(i) for i in range(1, n + 1)],
                                   y=[1.5] * n)])
    assert figure_drawing(figure, integer_x=True) is not None


@pytest.mark.parametrize(("lo", "hi"), [(0.0, 5e-324), (1e6, 1e6 - 1e-10), (0.0, 0.0)])
def test_nice_axis_of_a_vanishing_range_is_a_band(lo, hi):
    start, stop, step = nice_axis(lo, hi)
    assert start < stop and step > 0
    assert start <= min(lo, hi) and stop >= max(lo, hi)


def test_tick_labels_of_extreme_steps_use_exponents():
    assert tick_format(2e-9)(4e-9) == "4.00e\u22129"
    assert tick_format(5e8)(1e9) == "1.00e9"
