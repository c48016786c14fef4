"""The working range: the binding method's governing factors over radius × rope length.

Per load fraction one heat map per governing factor (structure's first, then the hoist
load's, by the method's roles), for the governing drive setting (the drive of the
range's worst case); then the envelope over radius (the worst rope length at each
radius, `MethodResults.envelope`). Everything is read from the columns; no per-case
record is built.
"""

from __future__ import annotations

import math

from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph

from loadcheck.report.charts import Plot, ReferenceLine, figure_block
from loadcheck.report.formatting import factor, symbol, xml
from loadcheck.report.heatmap import HeatMap, heatmap_drawing
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import heading, note, section_heading
from loadcheck.report.styles import BODY, CAPTION, FRAME_WIDTH, line_style
from loadcheck.report.view import MethodView, ReportView
from loadcheck.results import Figure, Series


def range_method(view: ReportView) -> MethodView | None:
    """The binding method, else (none binding) the first method of the run."""
    if view.binding is not None:
        return view.binding
    return view.applied_groups[0].first if view.applied_groups else None


def heat_factors(method: MethodView) -> list[str]:
    """The method's governing factors, ordered by role (structure, hoist load, others)."""
    roles = method.columns.roles
    order = [roles.get("structure_inertia"), roles.get("load_inertia")]
    governing = method.columns.governing_factors
    ordered = [f for f in order if f in governing]
    return list(dict.fromkeys([*ordered, *governing]))


def governing_drive(view: ReportView, method: MethodView) -> int | None:
    """The drive of the largest governing value over the generated cases."""
    best, best_value = None, -math.inf
    values = method.columns.governing_value
    for i, c in enumerate(view.case_configuration):
        v = values[i]
        if v is not None and v > best_value and view.configurations[c].generated:
            best, best_value = i, v
    return view.case_drive[best] if best is not None else None


def working_range_section(view: ReportView, section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    method = range_method(view)
    generated = view.generated
    radii = sorted({c.radius_m for c in generated})
    ropes = sorted({c.rope_length_m for c in generated})
    fractions = sorted({c.load_fraction for c in generated if c.load_fraction is not None})
    fraction_text = ", ".join(f"{f:g}" for f in fractions)
    rope_text = ", ".join(f"{r:g}" for r in ropes)
    text = (f"The working range generates {len(generated)} configurations: "
            f"{len(radii)} radii from {radii[0]:g} to {radii[-1]:g} m × "
            f"{len(fractions)} load fraction{'s' if len(fractions) != 1 else ''} of the load "
            f"chart ({fraction_text}) × {len(ropes)} rope lengths ({rope_text} m), each with "
            "every drive setting. ")
    if method is None:
        out.append(Paragraph(text + "No method ran.", BODY))
        return out
    drive = governing_drive(view, method)
    if drive is None:
        out.append(Paragraph(text + f"{xml(method.id)} gave no governing factor in the "
                                    "range.", BODY))
        return out
    binding = "the binding method" if method is view.binding else \
        "the first method (none is binding)"
    drive_name = view.drives[drive].name
    factors = ", ".join(xml(symbol(f)) for f in heat_factors(method))
    text += (f"Heat maps of {binding} <b>{xml(method.id)}</b> for the governing drive "
             f"setting <b>D{drive + 1} {xml(drive_name)}</b> (the drive of the range's "
             f"largest governing factor): {factors} "
             "over radius and rope length, one map per load fraction and factor.")
    out.append(Paragraph(text, BODY))
    out.append(note(
        "The colour scale runs from light (smallest value) to dark (largest), the same "
        f"range for every load fraction of a factor; grey: no value. The assumed Φ5 = "
        f"{view.phi5_assumed:.3f}. Every case of the range is in the JSON summary and, with "
        "on request, in the appendix."))
    cells = _cells(view, method, drive)
    for key in heat_factors(method):
        values = method.factor_values(key)
        chosen = [values[i] for i in cells.values() if not math.isnan(values[i])]
        if not chosen:
            continue
        low, high = min(chosen), max(chosen)
        for fraction in fractions:
            grid = [[_value(values, cells.get((fraction, radius, rope)))
                     for radius in radii] for rope in ropes]
            heat = HeatMap(
                title=f"Figure {view.next_figure()}. {symbol(key)}, load fraction "
                      f"{fraction:g}, D{drive + 1} {drive_name}",
                x_label="load radius r [m]", x_ticks=[f"{r:g}" for r in radii],
                y_label="l [m]", y_ticks=[f"{r:g}" for r in ropes], values=grid,
                low=low, high=high, value_label=symbol(key))
            out += [CondPageBreak(len(ropes) * 15 + 50), Plot(heatmap_drawing(
                heat, FRAME_WIDTH))]
        out.append(Paragraph(xml(
            f"{symbol(key)} of {method.id} over radius × rope length: smallest "
            f"{factor(low)}, largest {factor(high)} (D{drive + 1})."), CAPTION))
    out += _envelope(view, method, drive)
    return out


def _cells(view: ReportView, method: MethodView,
           drive: int) -> dict[tuple[float, float, float], int]:
    """(load fraction, radius, rope length) → case row, for the generated cases of one
    drive."""
    out = {}
    for i, (c, d) in enumerate(zip(view.case_configuration, view.case_drive, strict=True)):
        if d != drive:
            continue
        configuration = view.configurations[c]
        if configuration.generated and configuration.load_fraction is not None:
            out[(configuration.load_fraction, configuration.radius_m,
                 configuration.rope_length_m)] = i
    return out


def _value(values, index: int | None) -> float | None:
    if index is None or math.isnan(values[index]):
        return None
    return float(values[index])


def _envelope(view: ReportView, method: MethodView, drive: int) -> list[Flowable]:
    """The worst rope length at each radius, per load fraction, for the governing drive."""
    drive_name = view.drives[drive].name
    by_fraction: dict[float, list[tuple[float, float, float]]] = {}
    for point in method.columns.envelope:
        if point.drive == drive_name and point.load_fraction is not None:
            by_fraction.setdefault(point.load_fraction, []).append(
                (point.radius_m, point.value, point.rope_length_m))
    if not by_fraction:
        return []
    series, styles = [], []
    for k, fraction in enumerate(sorted(by_fraction)):
        points = sorted(by_fraction[fraction])
        series.append(Series(label=f"load fraction {fraction:g}",
                             x=[p[0] for p in points], y=[p[1] for p in points]))
        styles.append(line_style(k))
    figure = Figure(
        title=f"Envelope over rope length: largest governing factor of {method.id} "
              f"at each radius, D{drive + 1} {drive_name}",
        x_label="load radius r", x_unit="m", y_label="largest governing factor", y_unit="1",
        series=series,
        caption="At each radius of the range the largest governing factor over the rope "
                "lengths (markers: the factor is not linear between the radii); the dashed "
                "line is the assumed Φ5.")
    return [*heading("Envelope over radius", space=70 * mm),
            *figure_block(figure, number=view.next_figure(), styles=styles,
                          plot_height=44 * mm, points_only=True,
                          reference_lines=[ReferenceLine("assumed Φ5", view.phi5_assumed)])]
