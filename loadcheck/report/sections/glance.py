"""Summary at a glance: where the design's assumed Φ5 holds and where it does not.

Per method: the range of its governing factors, its worst case and how many cases fail.
Then one line per configuration (its worst drive) with every method's governing factor
beside the assumed Φ5, the margin (assumed / governing − 1, negative = fail), the count
of failed checks and of warnings; every configuration × drive in the appendix
(`by_case_tables`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph

from loadcheck.report import fonts
from loadcheck.report.formatting import factor, percent, symbol, xml
from loadcheck.report.options import ReportOptions
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import (
    bullets,
    case_list,
    cell,
    head,
    heading,
    note,
    section_heading,
)
from loadcheck.report.styles import BODY, CELL, FAIL, FRAME_WIDTH, PASS, WARN
from loadcheck.report.tables import chunks, data_table, spread
from loadcheck.report.view import (
    MethodGroup,
    MethodView,
    ReportView,
    failed_checks,
    governing_value,
)
from loadcheck.results import CaseResult

METHODS_PER_TABLE = 4


def glance_section(view: ReportView, options: ReportOptions,
                   section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    out.append(Paragraph(_statement(view), BODY))
    out += _method_overview(view)
    out += _not_applicable(view)
    out += _by_configuration(view, options)
    return out


def by_case_tables(view: ReportView) -> list[Flowable]:
    """Every configuration × drive with each method's governing factor (the appendix)."""
    return _by_case(view)


def _statement(view: ReportView) -> str:
    """The verdict in two sentences."""
    text = (f"The design assumes <b>Φ5 = {view.phi5_assumed:.3f}</b> on the slewing inertia "
            f"forces (design.phi5_assumed). {len(view.configurations)} configurations × "
            f"{len(view.drives)} drive settings = {view.case_count} cases, computed by "
            f"{len(view.methods)} method{'s' if len(view.methods) != 1 else ''}. ")
    binding = view.proof_method_id
    text += (f"Binding method: <b>{xml(binding)}</b> (the verdict on page 1); the others are "
             "informative. " if binding else "No method is binding (design.proof_method). ")
    holds, fails = [], []
    for method in (g.first for g in view.groups):
        failing = [r for r in method.ok_results if (_margin(view, r) or 0.0) < -1e-9]
        (fails if failing else holds).append((method, failing))
    if holds:
        text += "The assumed Φ5 covers every case of " + ", ".join(
            f"<b>{xml(view.group_of[m.id].label)}</b>" for m, _ in holds) + ". "
    if fails:
        parts = []
        for method, failing in fails:
            worst = method.worst()
            assert worst is not None
            parts.append(
                f"<b>{xml(view.group_of[method.id].label)}</b> ({len(failing)} of "
                f"{len(method.results)} cases; "
                f"worst {xml(view.case_code(worst))} with {factor(governing_value(worst))}, "
                f"margin {percent(_margin(view, worst))})")
        text += "<font color='#B00020'><b>It does not cover</b></font> " + "; ".join(parts) + "."
    return text


def _margin(view: ReportView, result: CaseResult) -> float | None:
    return view.margin(governing_value(result))


def _method_overview(view: ReportView) -> list[Flowable]:
    header = [[head("method"), head("governing factors"), head("smallest", True),
               head("largest", True), head("worst case"), head("margin at worst", True),
               head("cases failing", True), head("errors", True), head("n/a", True),
               head("warnings", True)]]
    rows: list[list[Any]] = []
    styles: dict[int, list[tuple[Any, ...]]] = {}
    for i, group in enumerate(view.groups):
        method = group.first
        values = [v for r in method.ok_results if (v := governing_value(r)) is not None]
        worst = method.worst()
        failing = sum(1 for r in method.ok_results if failed_checks(r))
        margin = _margin(view, worst) if worst else None
        warnings = sum(len(r.warnings) for r in method.results)
        tag = " (binding)" if view.proof_method_id in group.ids else ""
        rows.append([
            Paragraph(xml(group.label + tag), CELL),
            Paragraph(xml(", ".join(symbol(n) for n in method.governing_names()) or "–"),
                      CELL),
            factor(min(values)) if values else "–",
            factor(max(values)) if values else "–",
            view.case_code(worst) if worst else "–",
            percent(margin),
            f"{failing} of {len(method.results)}",
            str(len(method.errored)),
            str(len(method.not_applicable)),
            str(warnings),
        ])
        styles[i] = _margin_style(margin, 5) + ([("TEXTCOLOR", (6, 0), (6, 0), FAIL)]
                                               if failing else [])
    widths = [34 * mm, 28 * mm, 15 * mm, 15 * mm, 15 * mm, 17 * mm, 17 * mm, 12 * mm,
              10 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    table = data_table(header, rows, widths, numeric_from=2,
                       row_style=lambda i, _row: styles.get(i, []))
    return [*heading("Methods"), *table, note(
        "governing factors: those the assumed Φ5 is checked against (the largest counts). "
        "margin = assumed Φ5 / governing factor − 1, negative: the assumption does not "
        "hold. A case fails when any check of the method fails. n/a: cases the method does "
        "not apply to. a = b: methods with identical numbers in every case.")]


def _margin_style(margin: float | None, column: int) -> list[tuple[Any, ...]]:
    if margin is None:
        return []
    if margin < -1e-9:
        return [("TEXTCOLOR", (column, 0), (column, 0), FAIL),
                ("FONT", (column, 0), (column, 0), fonts.BOLD, 7.5)]
    return [("TEXTCOLOR", (column, 0), (column, 0), PASS)]


def _not_applicable(view: ReportView) -> list[Flowable]:
    """The methods that did not apply to some cases, with the reasons (from the results)."""
    reasons: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for result in method.not_applicable:
            reasons.setdefault((method.id, result.error or "no reason given"), []).append(
                view.case_code(result))
    if not reasons:
        return []
    return [*heading("Methods that did not apply", space=25 * mm), *bullets(
        f"<b>{xml(m)}</b>: {xml(reason)} — {xml(case_list(codes))}"
        for (m, reason), codes in reasons.items())]


def failed_checks_table(view: ReportView) -> list[Flowable]:
    """Every failed check, grouped by method and check, with the cases."""
    groups: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for result in method.ok_results:
            for check in failed_checks(result):
                groups.setdefault((method.id, check), []).append(view.case_code(result))
    errors: dict[str, list[str]] = {}
    for method in view.methods:
        for result in method.errored:
            errors.setdefault(method.id, []).append(view.case_code(result))
    not_applicable: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for result in method.not_applicable:
            not_applicable.setdefault((method.id, result.error or "no reason given"),
                                      []).append(view.case_code(result))
    applicability: list[Flowable] = []
    if not_applicable:
        applicability = [Paragraph("Methods that did not apply:", BODY), *bullets(
            f"<b>{xml(m)}</b>: {xml(reason)} — {xml(case_list(codes))}"
            for (m, reason), codes in not_applicable.items())]
    if not groups and not errors:
        return [*heading("Failed checks"),
                Paragraph("No check failed and no method failed on any case.", BODY),
                *applicability]
    header = [[head("method"), head("check"), head("cases", True), head("which")]]
    rows = [[Paragraph(xml(m), CELL), Paragraph(xml(c), CELL), str(len(codes)),
             Paragraph(xml(case_list(codes, 8)), CELL)] for (m, c), codes in groups.items()]
    rows += [[Paragraph(xml(m), CELL), Paragraph("<b>method failed (error)</b>", CELL),
              str(len(codes)), Paragraph(xml(case_list(codes)), CELL)]
             for m, codes in errors.items()]
    widths = [30 * mm, 55 * mm, 12 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    return [*heading("Failed checks"),
            *data_table(header, rows, widths,
                        extra_style=[("ALIGN", (2, 1), (2, -1), "RIGHT"),
                                     ("TEXTCOLOR", (1, 1), (1, -1), FAIL)]),
            *applicability]


def _case_cells(view: ReportView, method: MethodView, result: CaseResult | None,
                worst_drive: str | None = None) -> tuple[list[str], float | None]:
    if result is None:
        return ["–", "–"], None
    if result.status == "error":
        return ["error", "–"], None
    if result.status != "ok":
        return ["n/a", "–"], None
    value = governing_value(result)
    margin = view.margin(value)
    text = factor(value)
    if worst_drive is not None:
        text += f"  {worst_drive}"
    return [text, percent(margin)], margin


def _method_header(methods: Sequence[MethodGroup], first: str, value_label: str,
                   tail: Sequence[str]) -> tuple[list[list[Any]], list[tuple[Any, ...]]]:
    top: list[Any] = [head(first)]
    second: list[Any] = [""]
    spans: list[tuple[Any, ...]] = []
    for i, method in enumerate(methods):
        column = 1 + 2 * i
        top += [head(method.label, centre=True), ""]
        second += [head(value_label, True), head("margin", True)]
        spans.append(("SPAN", (column, 0), (column + 1, 0)))
    top += [head(t, True) for t in tail]
    second += [""] * len(tail)
    spans.append(("SPAN", (0, 0), (0, 1)))
    for column in range(1 + 2 * len(methods), 1 + 2 * len(methods) + len(tail)):
        spans.append(("SPAN", (column, 0), (column, 1)))
    return [top, second], spans


def _by_case(view: ReportView) -> list[Flowable]:
    out: list[Flowable] = [*heading("Governing factor by case", space=50 * mm), note(
        f"Each method's governing factor for every configuration (C) × drive setting (D) "
        f"beside the assumed Φ5 = {view.phi5_assumed:.3f}; configurations and drives are "
        "listed with their values in the inputs section. failed: checks that failed, over "
        "all methods; warnings: over all methods.")]
    for group in chunks(view.groups, METHODS_PER_TABLE):
        header, spans = _method_header(group, "case", "governing", ["failed", "warnings"])
        rows: list[list[Any]] = []
        group_rows: list[int] = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        for configuration in view.configurations:
            group_rows.append(len(rows))
            rows.append([cell(f"{view.config_code[configuration.name]}  {configuration.name}",
                              FRAME_WIDTH)] + [""] * (2 * len(group) + 2))
            for drive in view.drives:
                key = (configuration.name, drive.name)
                row: list[Any] = [view.drive_code[drive.name]]
                row_styles: list[tuple[Any, ...]] = []
                for i, member in enumerate(group):
                    method = member.first
                    cells, margin = _case_cells(view, method, method.by_case.get(key))
                    row += cells
                    row_styles += _margin_style(margin, 2 + 2 * i)
                failed, warnings = _case_counts(view, key)
                row += [str(failed) if failed else "", str(warnings) if warnings else ""]
                if failed:
                    row_styles.append(("TEXTCOLOR", (-2, 0), (-2, 0), FAIL))
                if warnings:
                    row_styles.append(("TEXTCOLOR", (-1, 0), (-1, 0), WARN))
                styles[len(rows)] = row_styles
                rows.append(row)
        widths = spread([14 * mm], 2 * len(group) + 2, maximum=21 * mm)
        out += data_table(header, rows, widths, numeric_from=1, group_rows=group_rows,
                          extra_style=spans, row_style=lambda i, _r, s=styles: s.get(i, []))
    return out


def _case_counts(view: ReportView, key: tuple[str, str]) -> tuple[int, int]:
    failed = warnings = 0
    for method in view.methods:
        result = method.by_case.get(key)
        if result is not None:
            failed += len(failed_checks(result)) + (1 if result.status == "error" else 0)
            warnings += len(result.warnings)
    return failed, warnings


def _by_configuration(view: ReportView, _options: ReportOptions) -> list[Flowable]:
    out: list[Flowable] = [*heading("Governing factor by configuration"), note(
        "One line per configuration, with the largest governing factor over its drive "
        "settings and the drive (D) where it occurs. The cases are listed one by one in the "
        "appendix (--appendix) and in the JSON summary.")]
    for group in chunks(view.groups, METHODS_PER_TABLE):
        header, spans = _method_header(group, "configuration", "largest", ["failed",
                                                                           "warnings"])
        rows: list[list[Any]] = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        for n, configuration in enumerate(view.configurations):
            row: list[Any] = [Paragraph(
                xml(f"{view.config_code[configuration.name]}  {configuration.name}"), CELL)]
            row_styles: list[tuple[Any, ...]] = []
            failed = warnings = 0
            for i, member in enumerate(group):
                method = member.first
                results = [method.by_case[(configuration.name, d.name)] for d in view.drives
                           if (configuration.name, d.name) in method.by_case]
                worst = _worst_of(results)
                cells, margin = _case_cells(
                    view, method, worst,
                    view.drive_code.get(worst.drive) if worst is not None else None)
                row += cells
                row_styles += _margin_style(margin, 2 + 2 * i)
            for drive in view.drives:
                f, w = _case_counts(view, (configuration.name, drive.name))
                failed, warnings = failed + f, warnings + w
            row += [str(failed) if failed else "", str(warnings) if warnings else ""]
            styles[n] = row_styles
            rows.append(row)
        widths = spread([40 * mm], 2 * len(group) + 2, maximum=24 * mm)
        out += data_table(header, rows, widths, numeric_from=1, extra_style=spans,
                          row_style=lambda i, _r, s=styles: s.get(i, []))
    return out


def _worst_of(results: Sequence[CaseResult]) -> CaseResult | None:
    """The result with the largest governing value; an errored one if all errored."""
    ok = [r for r in results if r.status == "ok" and governing_value(r) is not None]
    if ok:
        return max(ok, key=lambda r: governing_value(r) or 0.0)
    return results[0] if results else None
