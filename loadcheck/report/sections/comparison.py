"""Comparison: the methods side by side (after Stölzner et al. 2020, Figures 6 and 9).

- the governing factor of every method per configuration (its worst drive setting), and
  the ratio to the reference method's (`ReportOptions.reference_method`);
- for configurations given by their structure modes, the two-mass model's reduction error
  (a method's quantity ``two_mass_difference``: the two-mass model's factor on the
  structure over the method's, minus 1);
- the suspension-point deflection by method over the load radius (Figure 6's analogue:
  dynamic against quasi-static), per listed configuration and per drive setting (Figure
  9's): the quantities whose key starts with ``suspension_point_deflection`` (unit m; the
  core's structure factor × x2,m);
- the governing factors against the acceleration time t_a = ω/ω̇ of the drive setting.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph

from loadcheck.report.charts import ReferenceLine, figure_block
from loadcheck.report.formatting import factor, number, quantity, symbol, xml
from loadcheck.report.options import ReportOptions
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import cell, head, heading, note, section_heading
from loadcheck.report.styles import BODY, FRAME_WIDTH, line_style
from loadcheck.report.tables import auto_widths, chunks, data_table, spread
from loadcheck.report.view import MethodView, ReportView, governing_value
from loadcheck.results import CaseResult, Figure, Series

DEFLECTION_PREFIX = "suspension_point_deflection"
METHODS_PER_TABLE = 5


def comparison_section(view: ReportView, options: ReportOptions,
                       section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    reference = options.reference_for([m.id for m in view.methods])
    reference_method = view.method(reference) if reference else None
    if reference_method is not None:
        out.append(Paragraph(
            f"Ratios are taken to the governing factor of <b>{xml(reference)}</b> (the "
            "reference method of this report; another can be chosen when the report is "
            "written).",
            BODY))
    else:
        out.append(Paragraph(
            "No reference method: the run used none of the default reference methods and "
            "none was chosen, so no ratios are given.", BODY))
    out.append(note(
        "Each method is drawn in one line style (colour, dash pattern, marker) in every "
        "figure; methods with identical numbers share one (a = b). Points are markers, "
        "never joined: the configurations have no order, and between radii, drive "
        "settings and acceleration times the values are not linear."))
    worst = {m.id: _worst_by_configuration(view, m) for m in view.applied}
    out.append(note("The governing factor of every method per configuration, with the drive "
                    "where it occurs and the utilisation η, is tabled in the summary at a glance."))
    if not view.has_range:  # with a range: Figure 6's analogue below, by radius
        out += _factor_plot(view, worst)
    out += _reduction_error(view)
    out += _deflections(view)
    if reference_method is not None:
        out += _ratio_statistics(view, reference_method)
    out += _against_acceleration_time(view)
    return out


def _worst_by_configuration(view: ReportView,
                            method: MethodView) -> dict[str, CaseResult | None]:
    """Per configuration the record of its worst drive (built only when asked for)."""
    return _LazyWorst(view, method)


class _LazyWorst(dict):
    def __init__(self, view: ReportView, method: MethodView) -> None:
        super().__init__()
        self.names = [c.name for c in view.configurations]
        self.index = dict(zip(self.names, view.worst_by_configuration(method), strict=True))
        self.method = method

    def __getitem__(self, name: str) -> CaseResult | None:
        i = self.index[name]
        return self.method.record(i) if i is not None else None

    def value(self, name: str) -> float | None:
        i = self.index[name]
        return self.method.columns.governing_value[i] if i is not None else None


def _factor_table(view: ReportView, worst: dict[str, dict[str, CaseResult | None]],
                  reference: MethodView | None) -> list[Flowable]:
    out: list[Flowable] = [*heading("Governing factor by configuration and method"), note(
        "The largest governing factor over the drive settings of each configuration, with "
        "the drive (D) where it occurs" + ("; ratio: to the reference method's value in the "
                                           "same configuration." if reference else "."))]
    for chunk in chunks(view.applied_groups, METHODS_PER_TABLE):
        group = [g.first for g in chunk]
        labels = {g.first.id: g.label for g in chunk}
        with_ratio = [reference is not None and reference.id not in view.group_of[m.id].ids
                      for m in group]
        top: list[Any] = [head("configuration")]
        second: list[Any] = [""]
        spans: list[tuple[Any, ...]] = [("SPAN", (0, 0), (0, 1))]
        column = 1
        for method, ratio in zip(group, with_ratio, strict=True):
            top += [head(labels[method.id], True, centre=ratio)] + ([""] if ratio else [])
            second += [head("largest", True)] + ([head("ratio", True)] if ratio else [])
            if ratio:
                spans.append(("SPAN", (column, 0), (column + 1, 0)))
            column += 2 if ratio else 1
        rows = []
        for configuration in view.listed_configurations:
            label = f"{view.config_code[configuration.name]}  {configuration.name}"
            row: list[Any] = [cell(label, 50 * mm)]
            ref = worst[reference.id][configuration.name] if reference else None
            ref_value = governing_value(ref) if ref else None
            for method, ratio in zip(group, with_ratio, strict=True):
                result = worst[method.id][configuration.name]
                value = governing_value(result) if result else None
                row.append(f"{factor(value)}  {view.drive_code[result.drive]}"
                           if result is not None else "–")
                if ratio:
                    row.append(f"{value / ref_value:.3f}" if value is not None and ref_value
                               else "–")
            rows.append(row)
        titles = ["configuration"] + [str(t) for t in top[1:]]
        texts = [[str(c) for c in row] for row in rows]
        widths = auto_widths(titles, texts, [0], total=min(FRAME_WIDTH, 50 * mm + 20 * mm
                                                             * (column - 1)))
        out += data_table([top, second], rows, widths, numeric_from=1, extra_style=spans)
    return out


def _factor_plot(view: ReportView,
                 worst: dict[str, dict[str, CaseResult | None]]) -> list[Flowable]:
    series = []
    styles = []
    for group in view.applied_groups:
        xs, ys = [], []
        for n, configuration in enumerate(view.configurations, 1):
            value = worst[group.first.id].value(configuration.name)
            if value is not None:
                xs.append(float(n))
                ys.append(value)
        if xs:
            series.append(Series(label=group.label, x=xs, y=ys))
            styles.append(line_style(group.style_index))
    if not series:
        return []
    figure = Figure(
        title="Governing factor by configuration",
        x_label="configuration no. (C)", x_unit="1", y_label="largest governing factor",
        y_unit="1", series=series,
        caption="Each method's largest governing factor over the drive settings of a "
                "configuration; the dashed line is the assumed Φ5.")
    return figure_block(figure, number=view.next_figure(), integer_x=True, styles=styles,
                        points_only=True, plot_height=44 * mm,
                        reference_lines=[ReferenceLine("assumed Φ5", view.phi5_assumed)])


def _ratio_statistics(view: ReportView, reference: MethodView) -> list[Flowable]:
    header = [[head("method"), head("cases compared", True), head("smallest ratio", True),
               head("largest ratio", True), head("cases below the reference", True)]]
    rows = []
    for group in view.applied_groups:
        method = group.first
        if reference.id in group.ids:
            continue
        value, ref_value = method.governing, reference.governing
        usable = ~np.isnan(value) & ~np.isnan(ref_value) & (ref_value != 0)
        ratios = (value[usable] / ref_value[usable]).tolist()
        below = sum(1 for r in ratios if r < 1 - 1e-9)
        rows.append([cell(group.label, 40 * mm), str(len(ratios)),
                     f"{min(ratios):.3f}" if ratios else "–",
                     f"{max(ratios):.3f}" if ratios else "–", str(below)])
    if not rows:
        return []
    widths = spread([40 * mm], 4)
    return [*heading(f"Ratio to {reference.id}, case by case"), note(
        "ratio = governing factor of the method / governing factor of the reference method "
        "for the same configuration and drive setting; below 1 the method gives less than "
        "the reference."), *data_table(header, rows, widths, numeric_from=1)]


def _deflection_keys(method: MethodView) -> list[str]:
    table = method.columns.table
    return [c.name for c in table.columns
            if c.kind != "factor" and c.name.startswith(DEFLECTION_PREFIX) and c.unit == "m"
            and any(table.values[c.name][i] is not None for i in method.ok_indices)]


REDUCTION_KEY = "two_mass_difference"
"""A method's quantity: the paper's two-mass model's factor on the structure over the
method's own, minus 1, on the same input (the N-mode model, for configurations given by
their structure modes)."""


def _reduction_error(view: ReportView) -> list[Flowable]:
    """Per configuration given by its structure modes: the N-mode Φ5,s, the two-mass Φ5,s
    on the same input and their difference, at the drive with the largest difference."""
    out: list[Flowable] = []
    for method in view.applied:
        difference = method.value_column("quantity", REDUCTION_KEY)
        if np.all(np.isnan(difference)):
            continue
        structure = method.value_column("factor", method.columns.roles["structure_inertia"])
        two_mass = structure * (1.0 + difference)
        worst = view.worst_by_configuration(method, np.abs(difference))
        rows = []
        for configuration in view.listed_configurations:
            i = worst[configuration.index]
            if i is None:
                continue
            label = f"{view.config_code[configuration.name]}  {configuration.name}"
            rows.append([cell(label, 50 * mm), f"D{view.case_drive[i] + 1}",
                         factor(float(structure[i])), factor(float(two_mass[i])),
                f"{difference[i]:+.1%}"])
        if not rows:
            continue
        out += heading(f"Reduction error of the two-mass model ({method.id})")
        out.append(note(
            "For the configurations given by their structure modes: Φ5,s of the N-mode model "
            "and of the paper's two-mass model on the same input (ω1, ω2 of the coupled crane "
            "by the paper's rule, m2, k2 by eqs. 5–6), at the drive setting with the largest "
            "difference; beyond ±5 % the reduction to one structure mode is poor."))
        header = [[head("configuration"), head("drive", True), head("Φ5,s N modes", True),
                   head("Φ5,s two-mass", True), head("difference", True)]]
        out += data_table(header, rows, spread([50 * mm], 4, maximum=30 * mm), numeric_from=1)
    return out


def _deflections(view: ReportView) -> list[Flowable]:
    out: list[Flowable] = [*heading("Suspension-point deflection with each method's factor",
                                    space=70 * mm)]
    columns = deflection_columns(view)
    if not columns:
        out.append(Paragraph(
            "No method of this run reports a quasi-static suspension-point deflection (a "
            "quantity "
            f"'{DEFLECTION_PREFIX}…' in m); it needs the structure's stiffness, which the "
            "rigid-body methods do not know.", BODY))
        return out
    out += _deflection_by_radius(view, columns)
    out.append(note(
        "The largest magnitude over the drive settings of each listed configuration, as "
        "each method reports it (its structure factor × x2,m); the description of each "
        "value is in its method's section."))
    table_values: dict[tuple[str, str], list[float | None]] = {}
    for method, key in columns:
        magnitude = np.abs(method.value_column("quantity", key))
        magnitude[np.asarray(method.columns.status, dtype=object) != "ok"] = np.nan
        table_values[(method.id, key)] = [
            float(magnitude[i]) if i is not None else None
            for i in view.worst_by_configuration(method, magnitude)]
    for group in chunks(columns, METHODS_PER_TABLE):
        header = [[head("configuration")]
                  + [head(f"{view.group_of[m.id].label}: {symbol(k)}", True)
                     for m, k in group],
                  [""] + [head("m", True) for _ in group]]
        rows = []
        for configuration in view.listed_configurations:
            n = configuration.index
            label = f"{view.config_code[configuration.name]}  {configuration.name}"
            rows.append([cell(label, 50 * mm)]
                        + [quantity(table_values[(m.id, k)][n], "m") for m, k in group])
        widths = spread([50 * mm], len(group), maximum=26 * mm)
        out += data_table(header, rows, widths, numeric_from=1,
                          extra_style=[("SPAN", (0, 0), (0, 1))])
    series = []
    styles = []
    drives = np.array(view.case_drive)
    for method, key in columns:
        magnitude = np.abs(method.value_column("quantity", key))
        magnitude[np.asarray(method.columns.status, dtype=object) != "ok"] = np.nan
        points = [(float(d + 1), float(np.nanmax(magnitude[drives == d])))
                  for d in range(len(view.drives))
                  if np.any(np.isfinite(magnitude[drives == d]))]
        if points:
            group = view.group_of[method.id]
            series.append(Series(label=f"{group.label}: {symbol(key)}",
                                 x=[p[0] for p in points], y=[p[1] for p in points]))
            styles.append(line_style(group.style_index))
    if series:
        out += figure_block(number=view.next_figure(), figure=Figure(
            title="Largest suspension-point deflection per drive setting (after Stölzner et "
                  "al. "
                  "2020, Figure 9)",
            x_label="drive setting no. (D)", x_unit="1",
            y_label="largest |x2,des|", y_unit="m", series=series,
            caption="Per drive setting, the largest over every configuration of each "
                    "method's structure factor × the quasi-static deflection x2,m: the "
                    "rigid-body methods' Φ5·x2,m (quasi-static with their factor); where the "
                    "factor is the dynamic peak over x2,m, the dynamic peak deflection "
                    "itself. The drive settings are discrete: markers, not joined."),
            integer_x=True, styles=styles, points_only=True, plot_height=44 * mm)
    return out


def _ok_magnitude(method: MethodView, key: str) -> np.ndarray:
    """|value| of a quantity per case, NaN where the case was not computed."""
    magnitude = np.abs(method.value_column("quantity", key))
    magnitude[np.asarray(method.columns.status, dtype=object) != "ok"] = np.nan
    return magnitude


def _deflection_by_radius(view: ReportView,
                          columns: Sequence[tuple[MethodView, str]]) -> list[Flowable]:
    """After Stölzner et al. (2020), Figure 6: per load radius, the largest lateral
    suspension-point deflection of each method over every configuration at that radius
    (loads, rope lengths) and every drive setting: the dynamic peak where the method's
    structure factor comes from the time history, factor × x2,m where it is fixed (ISO
    8686-3's quasi-static Φ5·x2,m)."""
    radii = sorted({c.radius_m for c in view.configurations})
    pairs = deflection_by_radius(view, columns)
    if not pairs:
        return []
    series = [s for s, _ in pairs]
    styles = [line_style(view.group_of[m.id].style_index) for _, m in pairs]
    return figure_block(number=view.next_figure(), figure=Figure(
        title="Largest lateral suspension-point deflection over the load radius, dynamic "
              "against quasi-static (after Stölzner et al. 2020, Figure 6)",
        x_label="load radius r", x_unit="m", y_label="largest |x2,des|", y_unit="m",
        series=series,
        caption=f"At each of the {len(radii)} load radii of the run, the largest magnitude "
                "over every configuration there (loads, rope lengths) and every drive "
                "setting. dynamic: the peak |x2(t_max)| of the time history (the method's "
                "Φ5,s × x2,m); quasi-static: the method's fixed factor × x2,m (ISO 8686-3: "
                "Φ5·x2,m). The suspension point is the boom tip where r is the jib length. "
                "Markers only: the deflection is not linear between the radii."),
        styles=styles, points_only=True, plot_height=44 * mm)


def deflection_by_radius(view: ReportView, columns: Sequence[tuple[MethodView, str]]
                         ) -> list[tuple[Series, MethodView]]:
    """Per method with a deflection column: the largest |value| at each load radius of the
    run over its configurations and drives (computed cases only), as a series labelled
    with the method and whether its deflection is dynamic or quasi-static."""
    out = []
    radius_of = np.array([view.configurations[c].radius_m for c in view.case_configuration])
    radii = sorted(set(radius_of.tolist()))
    for method, key in columns:
        magnitude = _ok_magnitude(method, key)
        points = [(r, float(np.nanmax(magnitude[radius_of == r]))) for r in radii
                  if np.any(np.isfinite(magnitude[radius_of == r]))]
        if points:
            label = f"{view.group_of[method.id].label}{_deflection_kind(method)}"
            out.append((Series(label=label, x=[p[0] for p in points],
                               y=[p[1] for p in points]), method))
    return out


def deflection_columns(view: ReportView) -> list[tuple[MethodView, str]]:
    """(method, key) of every applied method's suspension-point deflection columns."""
    return [(g.first, key) for g in view.applied_groups for key in _deflection_keys(g.first)]


def _deflection_kind(method: MethodView) -> str:
    """' (dynamic)' when the method's structure factor varies over its computed cases
    (it comes from the time history), ' (quasi-static)' when it is one fixed value."""
    key = method.columns.roles.get("structure_inertia")
    if key is None:
        return ""
    values = method.value_column("factor", key)[method.ok_indices]
    values = values[np.isfinite(values)]
    if values.size < 2:
        return ""
    fixed = float(np.ptp(values)) <= 1e-12 * max(1.0, float(np.max(np.abs(values))))
    return " (quasi-static)" if fixed else " (dynamic)"


def _against_acceleration_time(view: ReportView) -> list[Flowable]:
    series = []
    styles = []
    table: dict[float, dict[str, float]] = {}
    labels: list[str] = []
    for group in view.applied_groups:
        method = group.first
        for k, name in enumerate(method.governing_names()):
            by_time: dict[float, float] = {}
            magnitude = np.abs(method.factor_values(name))
            drives = np.asarray(view.case_drive, dtype=int)
            for d, drive in enumerate(view.drives):
                values = magnitude[drives == d]
                values = values[~np.isnan(values)]
                if values.size:
                    t_a = drive.acceleration_time_s
                    largest = float(values.max())
                    by_time[t_a] = max(by_time.get(t_a, largest), largest)
            if by_time:
                label = f"{group.label}: {symbol(name)}"
                labels.append(label)
                times = sorted(by_time)
                series.append(Series(label=label, x=times, y=[by_time[t] for t in times]))
                base = line_style(group.style_index)
                # a method's second factor: its colour, its marker hollow (markers only:
                # the drive settings' t_a are discrete)
                hollow = base.marker.replace("Filled", "") if base.marker.startswith(
                    "Filled") else "Filled" + base.marker if base.marker != "Cross" else "Circle"
                styles.append(base if k == 0 else type(base)(base.colour, base.dash, hollow))
                for t in times:
                    table.setdefault(t, {})[label] = by_time[t]
    out: list[Flowable] = [CondPageBreak(60 * mm)]
    if not series:
        out.append(Paragraph("No governing factor to plot.", BODY))
        return out
    out += figure_block(number=view.next_figure(), figure=Figure(
        title="Largest governing factor of each method against t_a = ω/ω̇",
        x_label="acceleration time t_a", x_unit="s", y_label="largest governing factor",
        y_unit="1", series=series,
        caption="For every drive setting's t_a, the largest value over all configurations "
                "(and over drive settings with the same t_a); the dashed line is the "
                "assumed Φ5. The drive settings are discrete: markers, not joined (a "
                "filled and a hollow marker for a method's two factors)."),
        reference_lines=[ReferenceLine("assumed Φ5", view.phi5_assumed)],
        styles=styles, plot_height=40 * mm, points_only=True)
    return out


def _time_table(table: dict[float, dict[str, float]], labels: Sequence[str]) -> list[Flowable]:
    out: list[Flowable] = []
    for group in chunks(list(labels), 6):
        header = [[head("t_a", True)] + [head(label, True) for label in group],
                  [head("s", True)] + [head("–", True) for _ in group]]
        rows = [[number(t)] + [factor(table[t].get(label)) if label in table[t] else "–"
                               for label in group] for t in sorted(table)]
        widths = spread([16 * mm], len(group), total=FRAME_WIDTH, maximum=27 * mm)
        out += data_table(header, rows, widths, numeric_from=0)
    return out
