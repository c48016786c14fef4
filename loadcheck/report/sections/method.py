"""One section per method, rendered from the generic result fields alone.

- the method: standard, edition, title, plugin, clauses;
- every value it reports (factors, slewing torques, intermediate quantities) with unit,
  description, source document and clause, and its value where it is the same in every
  case;
- the governing case in full: values, forces rigid-body and factored, the method's own
  tables (plotted where the method names `plot_columns`), and the figures plugins give
  through the ``loadcheck_report_figures`` hook;
- warnings, errors and failed checks;
- the details by configuration: per drive setting the values that vary, and the design
  forces on every mass item.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph, Spacer, TableStyle
from reportlab.platypus import Table as LayoutTable

from loadcheck.report import fonts
from loadcheck.report.charts import Plot, figure_block, figure_drawing, figure_title
from loadcheck.report.formatting import (
    column_texts,
    factor,
    quantity,
    symbol,
    unit_label,
    xml,
)
from loadcheck.report.options import ReportOptions
from loadcheck.report.pages import Anchor
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import (
    bullets,
    case_list,
    cell,
    head,
    heading,
    note,
    section_heading,
    sub_heading,
)
from loadcheck.report.sections.index import configuration_key
from loadcheck.report.sections.inputs import input_value
from loadcheck.report.sections.warnings import readable
from loadcheck.report.styles import (
    BODY,
    CAPTION,
    CELL,
    CELL_SMALL,
    FAIL,
    FRAME_WIDTH,
    H3,
    NOTE,
    SMALL_SIZE,
    TABLE_SIZE,
)
from loadcheck.report.tables import chunks, data_table, spread
from loadcheck.report.view import (
    MethodGroup,
    MethodView,
    ReportView,
    governing_factor,
    value_of,
)
from loadcheck.results import CaseResult, Figure, Force, Series, Table

LEGEND_NOTE = (
    "* governing factor: the assumed Φ5 is checked against it. varies by: – the same in "
    "every case; else what the value depends on: the configuration, the drive setting "
    "(table below) or both (the case; every case in the appendix, on request). Below each "
    "symbol in grey: the value's name in the JSON summary. †: a value from a standard not "
    "checked against its licensed text (listed once in the design basis).")
_NUMBER = re.compile(r"\d+(?:\.\d+)?")
VALUES_PER_TABLE = 8
APPENDIX_VALUES_PER_TABLE = 11
"""The appendix prints a configuration's values in two tables, not three: two thirds of a
page per configuration, so that the demo's appendix keeps its page budget."""
DRIVES_PER_TABLE = 7


@dataclass(frozen=True)
class PluginFigure:
    """A figure a plugin returned for a method's section, and which plugin it was."""

    plugin: str
    figure: Figure


@dataclass(frozen=True)
class ValueColumn:
    """A value the method reports, and how it varies over the cases."""

    kind: str
    key: str
    unit: str
    varies: str  # 'nothing' | 'configuration' | 'drive' | 'case'
    governing: bool

    def label(self) -> str:
        """The value's symbol (* governing factor)."""
        return value_symbol(self.kind, self.key) + ("*" if self.governing else "")


def value_symbol(kind: str, key: str) -> str:
    """The printed symbol of a factor, quantity or slewing torque."""
    if kind == "torque":
        return "T_rig" if "rigid" in key else "T_des"
    return symbol(key)


def method_section(
    view: ReportView,
    method_number: int,
    group: MethodGroup,
    figures: Sequence[PluginFigure],
    problems: Sequence[str],
    options: ReportOptions,
    section: SectionRef,
) -> list[Flowable]:
    """One section for a group of methods that gave identical numbers (usually one)."""
    method = group.first
    columns = value_columns(view, method)
    out = section_heading(section)
    if len(group.methods) > 1:
        out.append(Paragraph(
            f"These {len(group.methods)} methods gave identical numbers (factors, forces and "
            "torques) in every case; they share this section. Their warnings and checks are "
            "listed for each.", BODY))
    for member in group.methods:
        out += _about(view, member)
    if not (method.ok_indices or method.error_indices):  # applied to no case: why, only
        for member in group.methods:
            out += _notes(view, member)
        return out
    out += sub_heading(view.anchor("m", method_number, "values"),
                       f"{section.number}.1 Values, clauses and the governing case")
    full = view.binding is None or view.binding.id in group.ids or options.with_appendix
    out += _governing_case(view, method, columns, figures, problems,
                           full=full)
    out += sub_heading(view.anchor("m", method_number, "notes"),
                       f"{section.number}.2 Warnings, errors and failed checks")
    for member in group.methods:
        if len(group.methods) > 1:
            out.append(Paragraph(f"<b>{xml(member.id)}</b>", BODY))
        out += _notes(view, member)
    return out


def details_section(
    view: ReportView,
    method_number: int,
    group: MethodGroup,
    options: ReportOptions,
    section: SectionRef,
) -> list[Flowable]:
    """Appendix: one group's values and design forces per configuration and drive."""
    method = group.first
    columns = value_columns(view, method)
    out = section_heading(section)
    out.append(note(
        "Per configuration: the values that vary with the drive setting (* governing "
        "factor), then the factored (design) forces on every mass item and the hoist load in "
        "kN for every drive setting (factored force = factor × rigid-body force). Values the "
        "same in every case are in the method's table of values and clauses."))
    constant = constant_forces(view, method)
    if constant:
        out += _constant_force_table(view, method, constant)
    for c_number, configuration in enumerate(view.configurations, 1):
        out += _configuration(view, method, method_number, c_number, configuration.name,
                              columns, options, skip=set(constant))
    return out


def constant_forces(view: ReportView, method: MethodView) -> dict[tuple[str, str], int]:
    """The design forces (item, kind) → column that are the same in every configuration
    for each drive setting (e.g. a mass item's centrifugal force with Φ = 1): printed
    once for the appendix, not again with every configuration."""
    names = [item.name for item in view.crane.masses.items] + ["hoist load"]
    forces = method.columns.design_forces
    out: dict[tuple[str, str], int] = {}
    if len(view.configurations) < 2 or not method.ok_indices:
        return out
    drives = np.array(view.case_drive)
    for kind, rows in (("inertia", forces.inertia_n), ("centrifugal", forces.centrifugal_n)):
        values = np.array([[np.nan if v is None else v for v in row] if row else
                           [np.nan] * len(names) for row in rows], dtype=float)
        if values.ndim != 2 or values.shape[1] != len(names) or np.isnan(values).any():
            continue
        for j, name in enumerate(names):
            same = all(np.allclose(values[drives == d, j], values[drives == d, j][0],
                                   rtol=1e-12, atol=0.0) for d in range(len(view.drives)))
            if same:
                out[(name, kind)] = j
    return out


def _constant_force_table(view: ReportView, method: MethodView,
                          constant: dict[tuple[str, str], int]) -> list[Flowable]:
    forces = method.columns.design_forces
    first_case = {d: view.case_drive.index(d) for d in range(len(view.drives))}
    header = [[head("factored force on"), head("kind")]
              + [head(view.drive_code[d.name], True) for d in view.drives],
              ["", ""] + [head("kN", True) for _ in view.drives]]
    rows = []
    for (item, kind), j in constant.items():
        table = forces.inertia_n if kind == "inertia" else forces.centrifugal_n
        rows.append([cell(item, 50 * mm, small=True), kind,
                     *(quantity(table[first_case[d]][j], "N") for d in range(len(view.drives)))])
    widths = spread([50 * mm, 20 * mm], len(view.drives), maximum=17 * mm)
    spans = [("SPAN", (c, 0), (c, 1)) for c in (0, 1)]
    return [*heading("Factored forces the same in every configuration", keep=False),
            note("These forces depend on the drive setting only (kN, per drive): they are "
                 "given here once and left out of each configuration's table below."),
            *data_table(header, rows, widths, numeric_from=2, extra_style=spans)]


def value_columns(view: ReportView, method: MethodView) -> list[ValueColumn]:
    """Every value the method reports, with its unit and whether it varies."""
    governing = set(method.governing_names())
    columns = []
    for kind, key in method.value_keys():
        first = method.first_value(kind, key)
        if first is None:
            continue
        columns.append(ValueColumn(kind, key, first.unit, _variation(view, method, kind, key),
                                   kind == "factor" and key in governing))
    return columns


def _same(a: float | None, b: float | None) -> bool:
    if a is None or b is None:
        return a is b
    return a == b or math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)


def _variation(view: ReportView, method: MethodView, kind: str, key: str) -> str:
    """'nothing', 'configuration' or 'drive' when the value depends on that alone, else
    'case'."""
    ok = np.asarray(method.ok_indices, dtype=int)
    if ok.size == 0:
        return "nothing"
    values = method.value_column(kind, key)[ok]
    if _all_same(values, np.zeros(ok.size, dtype=int)):
        return "nothing"
    for name, keys in (("configuration", view.case_configuration),
                       ("drive", view.case_drive)):
        if _all_same(values, np.asarray(keys, dtype=int)[ok]):
            return name
    return "case"


def _all_same(values: NDArray[np.float64], groups: NDArray[np.int_]) -> bool:
    """Whether every value equals the first of its group (to 1e-12; NaN, no value,
    only with NaN), in run order."""
    _, first = np.unique(groups, return_index=True)
    reference = np.empty(int(groups.max()) + 1)
    reference[groups[first]] = values[first]
    expected = reference[groups]
    both_none = np.isnan(values) & np.isnan(expected)
    close = np.isclose(values, expected, rtol=1e-12, atol=0.0) | (values == expected)
    return bool(np.all(both_none | close))


def _about(view: ReportView, method: MethodView) -> list[Flowable]:
    info = method.info
    values = method.governing_values()
    text = (f"<b>{xml(info.title)}</b> — {xml(info.standard)}, edition {xml(info.edition)}; "
            f"plugin {xml(view.plugin_label(info))}. Method id <b>{xml(info.id)}</b>"
            f"{' (binding)' if info.id == view.proof_method_id else ' (informative)'}. "
            f"{method.count} cases: {len(method.ok_indices)} computed, "
            f"{len(method.error_indices)} could not be computed, "
            f"{len(method.not_applicable_indices)} not applicable. ")
    if values:
        text += (f"Governing factors "
                 f"({xml(', '.join(symbol(n) for n in method.governing_names()))}) from "
                 f"{factor(min(values))} to {factor(max(values))} against the assumed "
                 f"Φ5 = {view.phi5_assumed:.3f}.")
    return [Paragraph(text, BODY)]


KEY_WIDTH = 38 * mm - 8
"""Room for the grey JSON key under a value's symbol in the table of values."""


def _wrapped_key(key: str, width: float) -> str:
    """A JSON key as table text, broken only after an underscore where it is wider than
    `width` (never inside a word: 'tangential_acceleration_m_s2', not '…_m_s / 2')."""
    size = CELL_SMALL.fontSize
    lines: list[str] = []
    line = ""
    for token in (t + "_" for t in key.split("_")):
        if line and fonts.text_width(line + token.rstrip("_"), size) > width:
            lines.append(line)
            line = ""
        line += token
    lines.append(line[:-1])
    return "<br/>".join(xml(text) for text in lines)


def _legend(view: ReportView, method: MethodView, columns: Sequence[ValueColumn],
            worst: CaseResult | None) -> list[Flowable]:
    """Every value: symbol, unit, its value in the governing case, whether it varies,
    description and JSON key, source and clause."""
    header = [[head("value"), head("unit"),
               head(f"governing case {view.case_code(worst)}" if worst else "governing case",
                    True),
               head("varies by", False), head("description"),
               head("source", True)]]
    rows = []
    sources: dict[str, int] = {}

    def source_ref(text: str) -> str:
        return f"[{sources.setdefault(text, len(sources) + 1)}]"

    for column in columns:
        first = method.first_value(column.kind, column.key)
        assert first is not None
        record = value_of(worst, column.kind, column.key) if worst is not None else None
        value = quantity(record.value, record.unit) if record is not None else "–"
        shown = "–" if column.varies == "nothing" else column.varies
        checked = getattr(first, "checked_against_licensed_text", None)
        source = _source_text(first.source_document, first.clause)
        rows.append([Paragraph(xml(column.label()) + "<br/><font color='#555555'>"
                               + _wrapped_key(column.key, KEY_WIDTH) + "</font>", CELL_SMALL),
                     unit_label(first.unit),
                     value, shown,
                     Paragraph(xml(readable(first.description, method)), CELL_SMALL),
                     source_ref(source) + (" †" if checked is False else "")])
    force_clauses = dict.fromkeys(
        (f.kind, f.factor_name, f.clause) for i in method.ok_indices[:1]
        for f in method.record(i).forces)
    for kind, factor_name, clause in force_clauses:
        record = method.first_value("factor", factor_name)
        source = (_source_text(record.source_document, clause) if record is not None
                  and clause else clause or "–")
        rows.append([Paragraph(xml(f"{kind} forces"), CELL), "kN", "below", "case",
                     Paragraph(xml(f"rigid-body {kind} force × {symbol(factor_name)}"),
                               CELL_SMALL), source_ref(source)])
    widths = [38 * mm, 13 * mm, 21 * mm, 19 * mm]
    widths.append(FRAME_WIDTH - sum(widths) - 14 * mm)
    widths.append(14 * mm)
    out = [*data_table(header, rows, widths, extra_style=[("ALIGN", (2, 0), (2, -1), "RIGHT"),
                                                          ("ALIGN", (5, 0), (5, -1), "RIGHT")]),
           note("Sources and clauses: " + "; ".join(
               f"<b>[{n}]</b> {xml(text)}" for text, n in sources.items()) + "."),
           note(LEGEND_NOTE if method.id == view.applied_groups[0].first.id else
                "* governing factor; varies by, grey names and † as in the first method's "
                "section.")]
    out += _by_drive(view, method, [c for c in columns if c.varies == "drive"])
    return out


def _source_text(source: str, clause: str | None) -> str:
    """'source; clause', without the source twice when the clause begins with it."""
    if not clause:
        return source
    return clause if clause.startswith(source) else f"{source}; {clause}"


def _by_drive(view: ReportView, method: MethodView,
              columns: Sequence[ValueColumn]) -> list[Flowable]:
    """Values that depend on the drive setting alone, once per drive."""
    if not columns:
        return []
    first_ok: dict[int, int] = {}
    for i in method.ok_indices:
        first_ok.setdefault(view.case_drive[i], i)
    results = {view.drives[d].name: method.record(i) for d, i in first_ok.items()}
    if len(columns) <= 2:
        lines = []
        for column in columns:
            texts = column_texts([_value(results.get(d.name), column) for d in view.drives],
                                 column.unit)
            unit = unit_label(column.unit)
            lines.append(f"<b>{xml(column.label())}</b> [{xml(unit)}]: " + ", ".join(
                f"{view.drive_code[d.name]} {t}" for d, t in zip(view.drives, texts,
                                                                  strict=True)))
        return [Paragraph("Depending on the drive setting only: " + "; ".join(lines) + ".",
                          BODY)]
    out: list[Flowable] = [*heading("Values that depend on the drive setting only", H3)]
    for group in chunks(list(columns), VALUES_PER_TABLE):
        header = [[head("drive")] + [head(c.label(), True) for c in group],
                  [""] + [head(unit_label(c.unit), True) for c in group]]
        texts = [column_texts([_value(results.get(d.name), c) for d in view.drives], c.unit)
                 for c in group]
        rows = [[view.drive_code[d.name]] + [t[i] for t in texts]
                for i, d in enumerate(view.drives)]
        widths = spread([12 * mm], len(group), maximum=24 * mm)
        out += data_table(header, rows, widths, numeric_from=1,
                          extra_style=[("SPAN", (0, 0), (0, 1))])
    return out


def _governing_case(
    view: ReportView,
    method: MethodView,
    columns: Sequence[ValueColumn],
    figures: Sequence[PluginFigure],
    problems: Sequence[str],
    full: bool = True,
) -> list[Flowable]:
    out: list[Flowable] = []
    worst = method.worst()
    if worst is None:
        out.append(Paragraph("The method gave no result with a governing factor.", BODY))
    else:
        pair = governing_factor(worst)
        assert pair is not None
        name, record = pair
        out.append(Paragraph(
            f"<b>{xml(view.case_code(worst))}</b>: configuration {xml(worst.configuration)}, "
            f"drive {xml(worst.drive)}. Largest governing factor <b>{xml(symbol(name))} = "
            f"{factor(record.value)}</b>{_utilisation_text(method, method.worst_index())}.",
            BODY))
    out += _legend(view, method, columns, worst)
    if not full:
        if worst is not None and (worst.tables or figures):
            out.append(note(
                "An informative method: its governing case's forces, tables and figures are "
                "in the appendix (printed on request); the proof's loads rest on the binding "
                "method."))
        return out
    out += governing_extras(view, method, figures, problems)
    return out


def _utilisation_text(method: MethodView, index: int | None) -> str:
    """', utilisation η = … in this case' (demand / capacity of its strength checks)."""
    if index is None or np.isnan(method.utilisation[index]):
        return ""
    return (f"; <b>η = {factor(float(method.utilisation[index]))}</b> in this case "
            "(utilisation, as in the verdict)")


def governing_extras(view: ReportView, method: MethodView, figures: Sequence[PluginFigure],
                     problems: Sequence[str]) -> list[Flowable]:
    """The governing case's inertia forces, the method's tables with their plots, and the
    figures plugins gave for the method."""
    out: list[Flowable] = []
    worst = method.worst()
    if worst is not None:
        out += _force_detail(worst.forces)
        for table in worst.tables:
            out += _table_with_plot(view, worst, table)
    for entry in figures:
        out += figure_block(entry.figure, note=f"Figure data from plugin {entry.plugin}.",
                            plot_height=40 * mm, number=view.next_figure())
    if problems:
        out.append(Paragraph("Figures that could not be drawn:", BODY))
        out += bullets(xml(p) for p in problems)
    return out


def _force_detail(forces: Sequence[Force]) -> list[Flowable]:
    """The governing case's inertia forces (the centrifugal ones are in the design load
    cases; their factor is in the table above)."""
    forces = [f for f in forces if f.kind == "inertia"]
    if not forces:
        return []
    header = [[head("item"), head("kind"), head("F_rig", True), head("factor"),
               head("", True), head("F_des", True)],
              ["", "", head("kN", True), "", "", head("kN", True)]]
    rows = [[cell(f.item, 52 * mm), f.kind, quantity(f.rigid_body_n, "N"),
             cell(symbol(f.factor_name), 30 * mm), factor(f.factor),
             quantity(f.design_n, "N")] for f in forces]
    widths = [52 * mm, 22 * mm, 20 * mm, 30 * mm, 16 * mm, 20 * mm]
    spans = [("SPAN", (c, 0), (c, 1)) for c in (0, 1)] + [("SPAN", (3, 0), (4, 0))]
    return [*heading("Inertia forces of the governing case (accelerating; braking with the "
                     "opposite sign)", H3),
            *data_table(header, rows, widths,
                        extra_style=[*spans, ("ALIGN", (2, 0), (2, -1), "RIGHT"),
                                     ("ALIGN", (4, 0), (5, -1), "RIGHT")])]


SIDE_BY_SIDE_ROWS = 24
"""A method's table of up to this many rows and four columns stands beside its plot."""


def _table_with_plot(view: ReportView, worst: CaseResult, table: Table) -> list[Flowable]:
    """A method's table and the plot of its `plot_columns`: side by side when the table
    is small, else one below the other."""
    figure = table_figure(table)
    if figure is None:
        return table_flowables(table)
    caption = f"From the results of {view.case_code(worst)}."
    if len(table.rows) > SIDE_BY_SIDE_ROWS or len(table.columns) > 4:
        return [*table_flowables(table),
                *figure_block(figure, note=caption, plot_height=48 * mm, points_only=True,
                              number=view.next_figure())]
    widths = _column_widths(table)
    left = sum(widths) + 4 * mm
    right = FRAME_WIDTH - left
    number = view.next_figure()
    plot = figure_drawing(figure, width=right, plot_height=40 * mm, points_only=True)
    table_part = table_flowables(table, widths=widths, with_title=False)
    block = LayoutTable([[table_part, Plot(plot) if plot is not None else ""]],
                        colWidths=[left, right], hAlign="LEFT")
    block.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"),
                               ("LEFTPADDING", (0, 0), (-1, -1), 0),
                               ("RIGHTPADDING", (0, 0), (-1, -1), 0)]))
    return [*heading(table.title, H3, space=70 * mm, keep=True), block,
            Paragraph(xml(f"{figure_title(figure.title, number)} (right of the table). "
                          f"{caption}"), CAPTION)]


def _column_widths(table: Table) -> list[float]:
    """Each column as wide as its widest value or its widest header word (never a header
    broken inside a word), at least 14 mm."""
    out = []
    for i, name in enumerate(table.columns):
        unit = table.units[i] if i < len(table.units) else ""
        texts = column_texts([row[i] if i < len(row) else None for row in table.rows], unit)
        words = symbol(name).split() or [""]
        wide = max([fonts.text_width(w, SMALL_SIZE, True) for w in words]
                   + [fonts.text_width(t, TABLE_SIZE) for t in texts])
        out.append(max(14 * mm, wide + 8))
    return out


def table_flowables(table: Table, width: float = FRAME_WIDTH, with_title: bool = True,
                    widths: Sequence[float] | None = None) -> list[Flowable]:
    """A method's own table with its title and units."""
    header = [[head(symbol(c), True) for c in table.columns],
              [head(unit_label(u), True) for u in table.units]]
    columns = [column_texts([row[i] if i < len(row) else None for row in table.rows],
                      table.units[i] if i < len(table.units) else "")
               for i in range(len(table.columns))]
    rows = [[texts[r] for texts in columns] for r in range(len(table.rows))]
    if widths is None:
        widths = spread([], len(table.columns), total=width, maximum=24 * mm)
    body = data_table(header, rows, widths, numeric_from=0)
    return [*heading(table.title, H3), *body] if with_title else body


def table_figure(table: Table) -> Figure | None:
    """A plot of a table's `plot_columns` against its first column, or None."""
    if not table.plot_columns or not table.columns:
        return None
    x = [row[0] for row in table.rows]
    series = []
    units = []
    for name in table.plot_columns:
        if name not in table.columns:
            continue
        i = table.columns.index(name)
        series.append(Series(label=symbol(name), x=x, y=[row[i] for row in table.rows]))
        units.append(table.units[i] if i < len(table.units) else "")
    if not series:
        return None
    same_unit = len(set(units)) == 1
    return Figure(
        title=f"{table.title}: {', '.join(s.label for s in series)} against "
              f"{symbol(table.columns[0])}",
        x_label=symbol(table.columns[0]), x_unit=table.units[0] if table.units else "",
        y_label=", ".join(s.label for s in series), y_unit=units[0] if same_unit else "",
        series=series,
    )


def _notes(view: ReportView, method: MethodView) -> list[Flowable]:
    cases_of: dict[str, list[int]] = {}
    similar: dict[str, str] = {}
    variants: dict[str, set[str]] = {}
    # in the order the cases first show them; those that differ only in their numbers once
    ordered = sorted(enumerate(method.columns.warnings),
                     key=lambda p: (min(p[1].cases, default=0), p[0]))
    for _, warning in ordered:
        pattern = _NUMBER.sub("#", warning.message)
        first = similar.setdefault(pattern, warning.message)
        variants.setdefault(first, set()).add(warning.message)
        cases_of.setdefault(first, []).extend(warning.cases)
    warnings = {text: view.codes_of(sorted(cases), 8) for text, cases in cases_of.items()}
    warnings = {(text if len(variants[text]) == 1 else
                 f"{text} (the numbers differ between the cases: {len(variants[text])} "
                 "variants; each case's text in the JSON summary)"): codes
                for text, codes in warnings.items()}
    errors = {("unknown error" if reason == "no reason given" else reason):
              view.codes_of(cases, 8)
              for reason, cases in method.reasons(method.error_indices).items()}
    checks: dict[str, list[str]] = {}
    for verdict in method.columns.verdicts:
        failing = [i for i, status in enumerate(verdict.status) if status == "fail"]
        if failing:
            checks.setdefault(readable(verdict.check, method), []).extend(
                view.codes_of(failing, 8))
    not_applicable = {reason: view.codes_of(cases, 8) for reason, cases in
                      method.reasons(method.not_applicable_indices).items()}
    out: list[Flowable] = []
    if not (warnings or errors or checks or not_applicable):
        return [Paragraph("None: no warning, no error, every check passed.", BODY)]
    for title, groups, colour in (("Errors", errors, "#B00020"),
                                  ("Failed checks", checks, "#B00020"),
                                  ("Did not apply", not_applicable, "#555555"),
                                  ("Warnings", warnings, "#8A5A00")):
        if groups:
            out.append(Paragraph(f"<font color='{colour}'><b>{title}</b></font>", BODY))
            out += bullets(f"{xml(readable(text, method))} — {xml(case_list(codes, 8))}"
                           for text, codes in groups.items())
    return out


def _configuration(
    view: ReportView,
    method: MethodView,
    method_number: int,
    c_number: int,
    name: str,
    columns: Sequence[ValueColumn],
    options: ReportOptions,
    skip: set[tuple[str, str]] | None = None,
) -> list[Flowable]:
    configuration = view.configurations_by_name[name]
    code = view.config_code[name]
    results = [method.by_case.get((name, d.name)) for d in view.drives]
    out: list[Flowable] = [
        CondPageBreak(45 * mm),
        Anchor(configuration_key(view, method_number, c_number), f"{code} {name}", level=1),
        Paragraph(f"{code}  {xml(name)}", H3),
    ]
    facts = [f"m1 = {input_value(configuration.load_kg)} kg",
             f"r = {input_value(configuration.radius_m)} m",
             f"l = {input_value(configuration.rope_length_m)} m",
             f"ω1 = {input_value(configuration.omega1_rad_s)} rad/s",
             f"ω2 = {input_value(configuration.omega2_rad_s)} rad/s"]
    first_ok = next((r for r in results if r is not None and r.status == "ok"), None)
    if first_ok is not None:
        for column in columns:
            if column.varies == "configuration":
                record = value_of(first_ok, column.kind, column.key)
                if record is not None:
                    facts.append(f"{column.label()} = {quantity(record.value, record.unit)} "
                                 f"{unit_label(record.unit) if record.unit != '1' else ''}"
                                 .rstrip())
    per_case, constant, twins = _varying_here(
        [c for c in columns if c.varies == "case"], results)
    for column, value in constant:
        facts.append(f"{column.label()} = {quantity(value, column.unit)} "
                     f"{unit_label(column.unit) if column.unit != '1' else ''}".rstrip())
    if twins:
        facts.append("equal in every drive setting here: " + ", ".join(
            f"{column.label()} = {twin.label()}" for column, twin in twins))
    out.append(Paragraph(xml("; ".join(facts)), NOTE))
    for group in chunks(per_case, APPENDIX_VALUES_PER_TABLE):
        if not group:
            break
        header = [[head("drive")] + [head(c.label(), True) for c in group],
                  [""] + [head(unit_label(c.unit), True) for c in group]]
        rows = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        texts = [column_texts([_value(r, c) for r in results], c.unit) for c in group]
        for i, (drive, result) in enumerate(zip(view.drives, results, strict=True)):
            row: list[Any] = [view.drive_code[drive.name]]
            if result is None or result.status != "ok":
                shown = "–" if result is None else (
                    "error" if result.status == "error" else "n/a")
                row += [shown] + [""] * (len(group) - 1)
                styles[i] = [("TEXTCOLOR", (1, 0), (1, 0), FAIL)]
            else:
                for n, value_column in enumerate(group, 1):
                    value = _value(result, value_column)
                    row.append(texts[n - 1][i])
                    if value_column.governing and value is not None and \
                            value > view.phi5_assumed + 1e-9:
                        styles.setdefault(i, []).append(("TEXTCOLOR", (n, 0), (n, 0), FAIL))
            rows.append(row)
        widths = spread([12 * mm], len(group), maximum=21 * mm)
        out += data_table(header, rows, widths, numeric_from=1,
                          extra_style=[("SPAN", (0, 0), (0, 1))],
                          row_style=lambda i, _r, s=styles: s.get(i, []))
    out += [Spacer(1, 1.5 * mm), CondPageBreak(30 * mm)]
    out += _force_matrix(view, results, skip or set())
    for result in results:
        if result is not None and result.status == "error":
            out.append(Paragraph(
                f"<font color='#B00020'>{xml(view.case_code(result))}: method failed: "
                f"{xml(result.reason or '')}</font>", NOTE))
        elif result is not None and result.status == "not_applicable":
            out.append(Paragraph(
                f"{xml(view.case_code(result))}: not applicable: {xml(result.reason or '')}",
                NOTE))
    if options.case_tables == "all":
        for result in results:
            if result is not None:
                for table in result.tables:
                    out += table_flowables(table.model_copy(update={
                        "title": f"{view.case_code(result)}: {table.title}"}))
    return out


def _varying_here(columns: list[ValueColumn], results: list[CaseResult | None]
                  ) -> tuple[list[ValueColumn], list[tuple[ValueColumn, float]],
                             list[tuple[ValueColumn, ValueColumn]]]:
    """Of one configuration's per-case columns: those that vary over its drive settings
    and are no copy of an earlier one (the table's columns), those with one value in every
    drive setting here (printed with the configuration's facts), and those equal to an
    earlier column in every drive setting (named beside it, e.g. the ring torque's coast
    time where it is the structure's): nothing is left out, only not repeated."""
    shown: list[ValueColumn] = []
    constant: list[tuple[ValueColumn, float]] = []
    twins: list[tuple[ValueColumn, ValueColumn]] = []
    values = {id(c): [_value(r, c) for r in results] for c in columns}
    complete = all(r is not None and r.status == "ok" for r in results)
    for column in columns:
        own = values[id(column)]
        if complete and own and own[0] is not None and all(_same(v, own[0]) for v in own):
            constant.append((column, own[0]))
            continue
        twin = next((c for c in shown if c.unit == column.unit and all(
            _same(a, b) for a, b in zip(own, values[id(c)], strict=True))), None)
        if twin is not None and not column.governing:
            twins.append((column, twin))
            continue
        shown.append(column)
    return shown, constant, twins


def _value(result: CaseResult | None, column: ValueColumn) -> float | None:
    """A result's value of a column, None when the result or the value is missing."""
    if result is None or result.status != "ok":
        return None
    record = value_of(result, column.kind, column.key)
    return record.value if record is not None else None


def _force_matrix(view: ReportView, results: Sequence[CaseResult | None],
                  skip: set[tuple[str, str]]) -> list[Flowable]:
    """Design forces in kN: one row per force (those in `skip` left out), one column per
    drive setting."""
    keys: dict[tuple[str, str], str] = {}
    for result in results:
        if result is not None:
            for force in result.forces:
                if (force.item, force.kind) not in skip:
                    keys.setdefault((force.item, force.kind), force.factor_name)
    if not keys:
        return []
    lookup = [{(f.item, f.kind): f for f in r.forces} if r is not None else {} for r in results]
    out: list[Flowable] = []
    drive_numbers = list(range(len(view.drives)))
    for group in chunks(drive_numbers, DRIVES_PER_TABLE):
        header = [[head("factored force on"), head("kind"), head("factor")]
                  + [head(view.drive_code[view.drives[d].name], True) for d in group],
                  ["", "", ""] + [head("kN", True) for _ in group]]
        rows = []
        for (item, kind), factor_name in keys.items():
            row: list[Any] = [cell(item, 40 * mm, small=True), kind,
                              cell(symbol(factor_name), 24 * mm, small=True)]
            for d in group:
                force = lookup[d].get((item, kind))
                row.append(quantity(force.design_n, "N") if force else "–")
            rows.append(row)
        widths = spread([40 * mm, 17 * mm, 24 * mm], len(group), maximum=17 * mm)
        spans = [("SPAN", (c, 0), (c, 1)) for c in (0, 1, 2)]
        out += data_table(header, rows, widths, numeric_from=3, extra_style=spans)
    return out
