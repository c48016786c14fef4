"""Summary at a glance: where the design's assumed Φ5 holds and where it does not.

Per method: the range of its governing factors, its worst case and how many cases fail.
Then one line per configuration (its worst drive) with every method's governing factor
beside the assumed Φ5, the utilisation η = demand / capacity of the method's strength
checks (above 1 = fail), the count of failed checks and of warnings; every configuration ×
drive in the appendix (`by_case_tables`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph

from loadcheck.report import fonts
from loadcheck.report.formatting import factor, symbol, xml
from loadcheck.report.options import ReportOptions
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import (
    bullets,
    case_list,
    head,
    heading,
    note,
    section_heading,
)
from loadcheck.report.sections.warnings import readable
from loadcheck.report.styles import BODY, CELL, FAIL, FRAME_WIDTH, PASS, RULE, WARN
from loadcheck.report.tables import chunks, data_table, spread
from loadcheck.report.view import (
    MethodGroup,
    MethodView,
    ReportView,
)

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
            f"forces (the static calculation's). {len(view.configurations)} configurations × "
            f"{len(view.drives)} drive settings = {view.case_count} cases, computed by "
            f"{len(view.methods)} method{'s' if len(view.methods) != 1 else ''}. ")
    binding = view.proof_method_id
    text += (f"Binding method: <b>{xml(binding)}</b> (the verdict on page 1); the others are "
             "informative. " if binding else "No method is binding (the input's design data name "
             "none). ")
    holds, fails = [], []
    for method in (g.first for g in view.applied_groups):
        failing = int(np.sum(method.strength_failing))
        (fails if failing else holds).append((method, failing))
    comparison = binding is None  # nothing is judged: the words say so
    # a method none of whose checks can fail (factors of 1) covers nothing: it is no result
    unchecked = [m for m, _ in holds if m.largest_utilisation() is None]
    holds = [(m, n) for m, n in holds if m.largest_utilisation() is not None]
    if unchecked:
        text += "No check that can fail (factors of 1, not counted): " + ", ".join(
            f"<b>{xml(view.group_of[m.id].label)}</b>" for m in unchecked) + ". "
    if holds:
        text += ("Within the assumed Φ5 in every case: " if comparison else
                 "The assumed Φ5 covers every case of ") + ", ".join(
            f"<b>{xml(view.group_of[m.id].label)}</b>" for m, _ in holds) + ". "
    if fails:
        parts = []
        for method, failing in fails:
            largest = method.largest_utilisation()
            assert largest is not None
            parts.append(
                f"<b>{xml(view.group_of[method.id].label)}</b> ({failing} of "
                f"{method.count} cases; largest utilisation η = {factor(largest[0])} at "
                f"{xml(view.code_of(largest[1]))})")
        text += ("Above it in some cases (no verdict: no method binds): " if comparison else
                 "<font color='#B00020'><b>It does not cover</b></font> ") + "; ".join(parts) + "."
    return text


def _method_overview(view: ReportView) -> list[Flowable]:
    header = [[head("method"), head("governing factors"), head("smallest", True),
               head("largest", True), head("η max", True), head("at case"),
               head("cases failing", True), head("errors", True), head("n/a", True),
               head("warnings", True)]]
    rows: list[list[Any]] = []
    styles: dict[int, list[tuple[Any, ...]]] = {}
    for i, group in enumerate(view.groups):
        method = group.first
        values = method.governing_values()
        failing = int(method.strength_failing.sum())
        largest = method.largest_utilisation()
        eta = largest[0] if largest else None
        warnings = int(method.warnings_per_case.sum())
        tag = " (binding)" if view.proof_method_id in group.ids else ""
        rows.append([
            Paragraph(xml(group.label + tag), CELL),
            Paragraph(xml(", ".join(symbol(n) for n in method.governing_names()) or "–"),
                      CELL),
            factor(min(values)) if values else "–",
            factor(max(values)) if values else "–",
            factor(eta),
            view.code_of(largest[1]) if largest else "–",
            f"{failing} of {method.count}",
            str(len(method.error_indices)),
            str(len(method.not_applicable_indices)),
            str(warnings),
        ])
        styles[i] = _eta_style(eta, 4) + ([("TEXTCOLOR", (6, 0), (6, 0), FAIL)]
                                               if failing else [])
    widths = [31 * mm, 26 * mm, 14 * mm, 14 * mm, 16 * mm, 17 * mm, 22 * mm, 12 * mm,
              10 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    table = data_table(header, rows, widths, numeric_from=2,
                       row_style=lambda i, _row: styles.get(i, []))
    return [*heading("Methods"), *table, note(
        "governing factors: those the assumed Φ5 is checked against (the largest counts). "
        "η = demand / capacity, the largest over the method's strength checks and its cases "
        "(checked factor / assumed Φ5; design slewing torque / (assumed Φ5 × rigid-body "
        "torque on the static basis)); above 1 the assumption does not hold; – where no "
        "check counts (one that cannot fail). A case fails when any strength check of the "
        "method fails (validity flags are counted on page 1). n/a: cases the method does "
        "not apply to. a = b: methods with identical numbers in every case.")]


def _eta_style(eta: float | None, column: int) -> list[tuple[Any, ...]]:
    if eta is None:
        return []
    if eta > 1 + 1e-9:
        return [("TEXTCOLOR", (column, 0), (column, 0), FAIL),
                ("FONT", (column, 0), (column, 0), fonts.BOLD, 7.5)]
    return [("TEXTCOLOR", (column, 0), (column, 0), PASS)]


def _not_applicable(view: ReportView) -> list[Flowable]:
    """The methods that did not apply to some cases, with the reasons (from the results)."""
    reasons: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for reason, cases in method.reasons(method.not_applicable_indices).items():
            reasons[(method.id, reason)] = (
                [f"every case ({len(cases)})"] if len(cases) == view.case_count
                else view.codes_of(cases))
    if not reasons:
        return []
    return [*heading("Methods that did not apply", space=25 * mm), *bullets(
        f"<b>{xml(m)}</b>: {xml(readable(reason, None))} — {xml(case_list(codes))}"
        for (m, reason), codes in reasons.items())]


def failed_checks_table(view: ReportView) -> list[Flowable]:
    """Every failed check, grouped by method and check, with the cases."""
    groups: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for verdict in method.columns.verdicts:
            cases = [i for i, s in enumerate(verdict.status) if s == "fail"]
            if cases:
                groups.setdefault((method.id, verdict.check), []).extend(
                    view.codes_of(cases, 8))
    errors: dict[str, list[str]] = {}
    for method in view.methods:
        if method.error_indices:
            errors[method.id] = view.codes_of(method.error_indices)
    not_applicable: dict[tuple[str, str], list[str]] = {}
    for method in view.methods:
        for reason, cases in method.reasons(method.not_applicable_indices).items():
            not_applicable[(method.id, reason)] = (
                [f"every case ({len(cases)})"] if len(cases) == view.case_count
                else view.codes_of(cases, 6))
    applicability: list[Flowable] = []
    if not_applicable:
        applicability = [Paragraph("Methods that did not apply:", BODY), *bullets(
            f"<b>{xml(m)}</b>: {xml(readable(reason, None))} — {xml(case_list(codes, 6))}"
            for (m, reason), codes in not_applicable.items())]
    if not groups and not errors:
        return [*heading("Failed checks"),
                Paragraph("No check failed and no method failed on any case.", BODY),
                *applicability]
    header = [[head("method"), head("check"), head("cases", True), head("which")]]
    rows = [[Paragraph(xml(m), CELL), Paragraph(xml(readable(c, view.method(m))), CELL),
             str(len(codes)), Paragraph(xml(case_list(codes, 8)), CELL)]
            for (m, c), codes in groups.items()]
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


def _case_cells(method: MethodView, index: int | None, worst_drive: str | None = None,
                eta: float | None = None) -> tuple[list[str], float | None]:
    """A method's governing factor in a case and the utilisation η (the case's own unless
    `eta` is given, e.g. a configuration's largest over its drives)."""
    if index is None:
        return ["–", "–"], None
    status = method.columns.status[index]
    if status == "error":
        return ["error", "–"], None
    if status != "ok":
        return ["n/a", "–"], None
    value = method.columns.governing_value[index]
    if eta is None:
        own = float(method.utilisation[index])
        eta = None if np.isnan(own) else own
    text = factor(value)
    if worst_drive is not None:
        text += f"  {worst_drive}"
    return [text, factor(eta)], eta


def _method_header(methods: Sequence[MethodGroup], first: str, value_label: str,
                   tail: Sequence[str]) -> tuple[list[list[Any]], list[tuple[Any, ...]]]:
    top: list[Any] = [head(first)]
    second: list[Any] = [""]
    spans: list[tuple[Any, ...]] = []
    for i, method in enumerate(methods):
        column = 1 + 2 * i
        top += [head(method.label, centre=True), ""]
        second += [head(value_label, True), head("η", True)]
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
        f"with the assumed Φ5 = {view.phi5_assumed:.3f}, and the case's utilisation η = "
        "demand / capacity (the largest of the method's strength checks; above 1 fails); "
        "a line separates the configurations, named in the index of configurations above; "
        "drives are listed with their values in the inputs section. failed: checks that "
        "failed, over all methods; warnings: over all methods.")]
    failed_all, warnings_all = view.failed_per_case(), view.warnings_per_case()
    for group in chunks(view.applied_groups, METHODS_PER_TABLE):
        header, spans = _method_header(group, "case", "governing", ["failed", "warnings"])
        rows: list[list[Any]] = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        for configuration in view.configurations:
            first = len(rows)
            for index in view.cases_of(configuration.index):
                row: list[Any] = [view.code_of(index)]
                row_styles: list[tuple[Any, ...]] = (
                    [("LINEABOVE", (0, 0), (-1, 0), 0.8, RULE)] if len(rows) == first else [])
                for i, member in enumerate(group):
                    cells, eta = _case_cells(member.first, index)
                    row += cells
                    row_styles += _eta_style(eta, 2 + 2 * i)
                failed, warnings = int(failed_all[index]), int(warnings_all[index])
                row += [str(failed) if failed else "", str(warnings) if warnings else ""]
                if failed:
                    row_styles.append(("TEXTCOLOR", (-2, 0), (-2, 0), FAIL))
                if warnings:
                    row_styles.append(("TEXTCOLOR", (-1, 0), (-1, 0), WARN))
                styles[len(rows)] = row_styles
                rows.append(row)
        widths = spread([14 * mm], 2 * len(group) + 2, maximum=21 * mm)
        out += data_table(header, rows, widths, numeric_from=1, extra_style=spans,
                          row_style=lambda i, _r, s=styles: s.get(i, []))
    return out


def _by_configuration(view: ReportView, _options: ReportOptions) -> list[Flowable]:
    text = ("One line per configuration, with the largest governing factor over its drive "
            "settings, the drive (D) where it occurs, and η, the largest utilisation over "
            "them. The cases are listed one by one in the appendix (when printed) and in the "
            "JSON summary.")
    if view.has_range:
        text = (f"The working range's {len(view.generated)} generated configurations are "
                "shown as heat maps in the working-range section; listed here are the "
                f"{len(view.explicit)} explicit configurations and the range's governing "
                "ones (those of each load and of each drive under the binding method, and "
                "each method's worst case). "
                + text)
    # the heading, its note and the table's header with its first rows on one page
    out: list[Flowable] = [*heading("Governing factor by configuration", space=60 * mm),
                           note(text)]
    failed_all, warnings_all = view.failed_per_case(), view.warnings_per_case()
    for group in chunks(view.applied_groups, METHODS_PER_TABLE):
        header, spans = _method_header(group, "configuration", "largest", ["failed",
                                                                           "warnings"])
        rows: list[list[Any]] = []
        styles: dict[int, list[tuple[Any, ...]]] = {}
        for n, configuration in enumerate(view.listed_configurations):
            row: list[Any] = [Paragraph(
                xml(f"{view.config_code[configuration.name]}  {configuration.name}"), CELL)]
            row_styles: list[tuple[Any, ...]] = []
            cases = view.cases_of(configuration.index)
            for i, member in enumerate(group):
                method = member.first
                worst = _worst_of(method, cases)
                largest = method.largest_utilisation(cases)
                cells, eta = _case_cells(
                    method, worst,
                    f"D{view.case_drive[worst] + 1}" if worst is not None else None,
                    largest[0] if largest else None)
                row += cells
                row_styles += _eta_style(eta, 2 + 2 * i)
            failed = int(sum(failed_all[i] for i in cases))
            warnings = int(sum(warnings_all[i] for i in cases))
            row += [str(failed) if failed else "", str(warnings) if warnings else ""]
            styles[n] = row_styles
            rows.append(row)
        widths = _pair_widths(40 * mm, len(group))
        out += data_table(header, rows, widths, numeric_from=1, extra_style=spans,
                          row_style=lambda i, _r, s=styles: s.get(i, []))
    return out


def _pair_widths(first: float, methods: int) -> list[float]:
    """The first column, a (value, η) pair per method and the failed and warnings counts,
    each count as wide as its header word (never 'warning/s')."""
    tail = [fonts.text_width("failed", 7.5, True) + 8, fonts.text_width("warnings", 7.5, True)
            + 8]
    pair = max(0.0, FRAME_WIDTH - first - sum(tail)) / max(methods, 1)
    pair = min(pair, 44 * mm)
    return [first, *([pair * 0.6, pair * 0.4] * methods), *tail]


def _worst_of(method: MethodView, cases: Sequence[int]) -> int | None:
    """The case with the largest governing value; an errored one if none computed."""
    values = method.columns.governing_value
    ok = [i for i in cases if method.columns.status[i] == "ok" and values[i] is not None]
    if ok:
        return max(ok, key=lambda i: values[i] or 0.0)
    return cases[0] if cases else None
