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
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph, Spacer

from loadcheck.report.charts import figure_block
from loadcheck.report.formatting import (
    column_texts,
    factor,
    number,
    percent,
    quantity,
    to_display,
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
from loadcheck.report.styles import BODY, CELL, CELL_SMALL, FAIL, FRAME_WIDTH, H3, NOTE
from loadcheck.report.tables import chunks, data_table, spread
from loadcheck.report.view import (
    MethodView,
    ReportView,
    governing_factor,
    governing_value,
    value_of,
)
from loadcheck.results import CaseResult, Figure, Force, Series, Table

VALUES_PER_TABLE = 8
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
        return self.key + ("*" if self.governing else "")


def method_section(
    view: ReportView,
    method_number: int,
    method: MethodView,
    figures: Sequence[PluginFigure],
    problems: Sequence[str],
    options: ReportOptions,
    section: SectionRef,
) -> list[Flowable]:
    columns = value_columns(view, method)
    out = section_heading(section)
    out += _about(view, method)
    out += sub_heading(view.anchor("m", method_number, "values"),
                       f"{section.number}.1 Values and clauses")
    out += _legend(view, method, columns)
    out += sub_heading(view.anchor("m", method_number, "governing"),
                       f"{section.number}.2 Governing case")
    out += _governing_case(view, method, columns, figures, problems)
    out += sub_heading(view.anchor("m", method_number, "notes"),
                       f"{section.number}.3 Warnings, errors and failed checks")
    out += _notes(view, method)
    out += sub_heading(view.anchor("m", method_number, "details"),
                       f"{section.number}.4 Details by configuration", closed=True)
    out.append(note(
        "Per configuration: the values that vary with the drive setting (* governing "
        "factor), then the factored (design) forces on every mass item and the hoist load in "
        "kN for every drive setting (design force = factor × rigid-body force; the rigid-body "
        "forces of the governing case are listed in full above). Values the same in every "
        "case are in the table of values and clauses."))
    for c_number, configuration in enumerate(view.configurations, 1):
        out += _configuration(view, method, method_number, c_number, configuration.name,
                              columns, options)
    return out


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
    by_configuration: dict[str, list[float | None]] = {}
    by_drive: dict[str, list[float | None]] = {}
    for result in method.ok_results:
        record = value_of(result, kind, key)
        value = record.value if record is not None else None
        by_configuration.setdefault(result.configuration, []).append(value)
        by_drive.setdefault(result.drive, []).append(value)
    flat = [v for group in by_configuration.values() for v in group]
    if flat and all(_same(v, flat[0]) for v in flat):
        return "nothing"
    for name, groups in (("configuration", by_configuration), ("drive", by_drive)):
        if all(all(_same(v, group[0]) for v in group) for group in groups.values()):
            return name
    return "case"


def _about(view: ReportView, method: MethodView) -> list[Flowable]:
    info = method.info
    values = [v for r in method.ok_results if (v := governing_value(r)) is not None]
    text = (f"<b>{xml(info.title)}</b> — {xml(info.standard)}, edition {xml(info.edition)}; "
            f"plugin {xml(view.plugin_label(info))}. {len(method.results)} cases, "
            f"{len(method.errored)} failed. ")
    if values:
        text += (f"Governing factors ({xml(', '.join(method.governing_names()))}) from "
                 f"{factor(min(values))} to {factor(max(values))} against the assumed "
                 f"Φ5 = {view.phi5_assumed:.3f}.")
    out: list[Flowable] = [Paragraph(text, BODY)]
    if info.clauses:
        out.append(Paragraph("Clauses: " + "; ".join(xml(c) for c in info.clauses), NOTE))
    return out


def _legend(view: ReportView, method: MethodView, columns: Sequence[ValueColumn]) -> list[Flowable]:
    header = [[head("value"), head("unit"), head("in every case", True),
               head("description"), head("source, clause")]]
    rows = []
    for column in columns:
        first = method.first_value(column.kind, column.key)
        assert first is not None
        if column.varies == "nothing":
            shown = quantity(first.value, first.unit)
        else:
            shown = f"by {column.varies}"
        checked = getattr(first, "checked_against_licensed_text", None)
        source = first.source_document + (f"; {first.clause}" if first.clause else "")
        if checked is False:
            source += " (not checked against the licensed text)"
        rows.append([Paragraph(xml(column.label()), CELL), unit_label(first.unit),
                     shown, Paragraph(xml(first.description), CELL_SMALL),
                     Paragraph(xml(source), CELL_SMALL)])
    force_clauses = dict.fromkeys(
        (f.kind, f.factor_name, f.clause) for r in method.ok_results[:1] for f in r.forces)
    for kind, factor_name, clause in force_clauses:
        rows.append([Paragraph(xml(f"{kind} forces"), CELL), "kN", "by case",
                     Paragraph(xml(f"rigid-body {kind} force × {factor_name}"), CELL_SMALL),
                     Paragraph(xml(clause or "–"), CELL_SMALL)])
    widths = [36 * mm, 12 * mm, 20 * mm, 50 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    out = [*data_table(header, rows, widths, extra_style=[("ALIGN", (2, 0), (2, -1), "RIGHT")]),
           note("* governing factor: the assumed Φ5 is checked against it. in every case: the "
                "value where it is the same in every case; else what it depends on: the "
                "configuration (then given in each configuration's details), the drive "
                "setting (table below) or both (the case).")]
    out += _by_drive(view, method, [c for c in columns if c.varies == "drive"])
    return out


def _by_drive(view: ReportView, method: MethodView,
              columns: Sequence[ValueColumn]) -> list[Flowable]:
    """Values that depend on the drive setting alone, once per drive."""
    if not columns:
        return []
    out: list[Flowable] = [*heading("Values that depend on the drive setting only", H3)]
    results = {r.drive: r for r in reversed(method.ok_results)}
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
            f"drive {xml(worst.drive)}. Largest governing factor <b>{xml(name)} = "
            f"{factor(record.value)}</b> ({xml(record.clause or record.source_document)}), "
            f"margin of the assumed Φ5 {percent(view.margin(record.value))}.", BODY))
        out += _case_values(worst, columns)
        out += _force_detail(worst.forces)
        for table in worst.tables:
            out += table_flowables(table)
            figure = table_figure(table)
            if figure is not None:
                out += figure_block(figure, note=f"From the results of {view.case_code(worst)}.")
    for entry in figures:
        out += figure_block(entry.figure, note=f"Figure data from plugin {entry.plugin}.")
    if problems:
        out.append(Paragraph("Figures that could not be drawn:", BODY))
        out += bullets(xml(p) for p in problems)
    return out


def _case_values(result: CaseResult, columns: Sequence[ValueColumn]) -> list[Flowable]:
    header = [[head("value"), head("value", True), head("unit"), head("source, clause")]]
    rows = []
    for column in columns:
        record = value_of(result, column.kind, column.key)
        if record is None:
            continue
        rows.append([Paragraph(xml(column.label()), CELL), quantity(record.value, record.unit),
                     unit_label(record.unit),
                     Paragraph(xml(record.source_document
                                   + (f"; {record.clause}" if record.clause else "")),
                               CELL_SMALL)])
    widths = [42 * mm, 22 * mm, 14 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    return data_table(header, rows, widths, extra_style=[("ALIGN", (1, 0), (1, -1), "RIGHT")])


def _force_detail(forces: Sequence[Force]) -> list[Flowable]:
    if not forces:
        return []
    header = [[head("item"), head("kind"), head("rigid-body", True), head("factor"),
               head("value", True), head("design", True), head("clause")],
              ["", "", head("kN", True), "", head("–", True), head("kN", True), ""]]
    rows = [[Paragraph(xml(f.item), CELL), f.kind, number(to_display(f.rigid_body_n, "N")),
             Paragraph(xml(f.factor_name), CELL_SMALL), factor(f.factor),
             number(to_display(f.design_n, "N")), Paragraph(xml(f.clause or "–"), CELL_SMALL)]
            for f in forces]
    widths = [38 * mm, 17 * mm, 17 * mm, 24 * mm, 12 * mm, 17 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    spans = [("SPAN", (c, 0), (c, 1)) for c in (0, 1, 3, 6)]
    return [*heading("Forces", H3), *data_table(
        header, rows, widths, extra_style=[*spans, ("ALIGN", (2, 0), (2, -1), "RIGHT"),
                                           ("ALIGN", (4, 0), (5, -1), "RIGHT")])]


def table_flowables(table: Table) -> list[Flowable]:
    """A method's own table with its title and units."""
    header = [[head(c, True) for c in table.columns],
              [head(unit_label(u), True) for u in table.units]]
    columns = [column_texts([row[i] if i < len(row) else None for row in table.rows],
                      table.units[i] if i < len(table.units) else "")
               for i in range(len(table.columns))]
    rows = [[texts[r] for texts in columns] for r in range(len(table.rows))]
    widths = spread([], len(table.columns), maximum=24 * mm)
    return [*heading(table.title, H3), *data_table(header, rows, widths, numeric_from=0)]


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
        series.append(Series(label=name, x=x, y=[row[i] for row in table.rows]))
        units.append(table.units[i] if i < len(table.units) else "")
    if not series:
        return None
    same_unit = len(set(units)) == 1
    return Figure(
        title=f"{table.title}: {', '.join(s.label for s in series)} against {table.columns[0]}",
        x_label=table.columns[0], x_unit=table.units[0] if table.units else "",
        y_label=", ".join(s.label for s in series), y_unit=units[0] if same_unit else "",
        series=series,
    )


def _notes(view: ReportView, method: MethodView) -> list[Flowable]:
    warnings: dict[str, list[str]] = {}
    for result in method.results:
        for warning in result.warnings:
            warnings.setdefault(warning, []).append(view.case_code(result))
    errors: dict[str, list[str]] = {}
    for result in method.errored:
        errors.setdefault(result.error or "unknown error", []).append(view.case_code(result))
    checks: dict[str, list[str]] = {}
    for result in method.ok_results:
        for verdict in result.verdicts:
            if verdict.status == "fail":
                checks.setdefault(verdict.check, []).append(view.case_code(result))
    out: list[Flowable] = []
    if not (warnings or errors or checks):
        return [Paragraph("None: no warning, no error, every check passed.", BODY)]
    for title, groups, colour in (("Errors", errors, "#B00020"),
                                  ("Failed checks", checks, "#B00020"),
                                  ("Warnings", warnings, "#8A5A00")):
        if groups:
            out.append(Paragraph(f"<font color='{colour}'><b>{title}</b></font>", BODY))
            out += bullets(f"{xml(text)} — {xml(case_list(codes))}"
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
) -> list[Flowable]:
    configuration = view.configurations_by_name[name]
    code = view.config_code[name]
    results = [method.by_case.get((name, d.name)) for d in view.drives]
    out: list[Flowable] = [
        CondPageBreak(45 * mm),
        Anchor(configuration_key(view, method_number, c_number), f"{code} {name}", level=2),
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
    out.append(Paragraph(xml("; ".join(facts)), NOTE))
    per_case = [c for c in columns if c.varies == "case"]
    for group in chunks(per_case, VALUES_PER_TABLE):
        if not group:
            break
        header = [[head("drive")] + [head(c.label(), True) for c in group],
                  [""] + [head(unit_label(c.unit), True) for c in group]]
        rows = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        texts = [column_texts([_value(r, c) for r in results], c.unit) for c in group]
        for i, (drive, result) in enumerate(zip(view.drives, results, strict=True)):
            row: list[Any] = [view.drive_code[drive.name]]
            if result is None or result.status == "error":
                row += ["error" if result is not None else "–"] + [""] * (len(group) - 1)
                styles[i] = [("TEXTCOLOR", (1, 0), (1, 0), FAIL)]
            else:
                for n, value_column in enumerate(group, 1):
                    value = _value(result, value_column)
                    row.append(texts[n - 1][i])
                    if value_column.governing and value is not None and \
                            (view.margin(value) or 0) < -1e-9:
                        styles.setdefault(i, []).append(("TEXTCOLOR", (n, 0), (n, 0), FAIL))
            rows.append(row)
        widths = spread([12 * mm], len(group), maximum=21 * mm)
        out += data_table(header, rows, widths, numeric_from=1,
                          extra_style=[("SPAN", (0, 0), (0, 1))],
                          row_style=lambda i, _r, s=styles: s.get(i, []))
    out += [Spacer(1, 1.5 * mm), CondPageBreak(30 * mm)]
    out += _force_matrix(view, results)
    for result in results:
        if result is not None and result.status == "error":
            out.append(Paragraph(
                f"<font color='#B00020'>{xml(view.case_code(result))}: method failed: "
                f"{xml(result.error or '')}</font>", NOTE))
    if options.case_tables == "all":
        for result in results:
            if result is not None:
                for table in result.tables:
                    out += table_flowables(table.model_copy(update={
                        "title": f"{view.case_code(result)}: {table.title}"}))
    return out


def _value(result: CaseResult | None, column: ValueColumn) -> float | None:
    """A result's value of a column, None when the result or the value is missing."""
    if result is None or result.status != "ok":
        return None
    record = value_of(result, column.kind, column.key)
    return record.value if record is not None else None


def _force_matrix(view: ReportView, results: Sequence[CaseResult | None]) -> list[Flowable]:
    """Design forces in kN: one row per force, one column per drive setting."""
    keys: dict[tuple[str, str], str] = {}
    for result in results:
        if result is not None:
            for force in result.forces:
                keys.setdefault((force.item, force.kind), force.factor_name)
    if not keys:
        return []
    lookup = [{(f.item, f.kind): f for f in r.forces} if r is not None else {} for r in results]
    out: list[Flowable] = []
    drive_numbers = list(range(len(view.drives)))
    for group in chunks(drive_numbers, DRIVES_PER_TABLE):
        header = [[head("design force on"), head("kind"), head("factor")]
                  + [head(view.drive_code[view.drives[d].name], True) for d in group],
                  ["", "", ""] + [head("kN", True) for _ in group]]
        rows = []
        for (item, kind), factor_name in keys.items():
            row: list[Any] = [cell(item, 40 * mm, small=True), kind,
                              cell(factor_name, 24 * mm, small=True)]
            for d in group:
                force = lookup[d].get((item, kind))
                row.append(number(to_display(force.design_n, "N")) if force else "–")
            rows.append(row)
        widths = spread([40 * mm, 17 * mm, 24 * mm], len(group), maximum=17 * mm)
        spans = [("SPAN", (c, 0), (c, 1)) for c in (0, 1, 2)]
        out += data_table(header, rows, widths, numeric_from=3, extra_style=spans)
    return out
