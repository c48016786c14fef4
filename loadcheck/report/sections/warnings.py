"""Every warning of the run on the page: the Warnings section, and the warnings that
concern the binding method's governing cases (printed again in the verdict).

The sources are every one the console and the JSON summary have: the plausibility
warnings on the input (`LoadSummary.warnings`), the reader's notices, plugins that failed
to load, figures a plugin could not give, and every method's per-case warnings. Warnings
whose texts differ only in their numbers form one group, with the count of cases and at
most `LISTED_CASES` case names; the frequency sensitivity of every configuration given by
ω1, ω2 is tabled with it.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph

from loadcheck.plausibility import SENSITIVITY_LIMIT
from loadcheck.report.formatting import SYMBOLS, plain_words, symbol, xml
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import head, heading, section_heading
from loadcheck.report.styles import BODY, CELL, CELL_SMALL, FRAME_WIDTH
from loadcheck.report.tables import data_table
from loadcheck.report.view import MethodView, ReportView

LISTED_CASES = 10
"""Case names printed with one warning group; the rest are counted."""

PLAIN_NAMES = {"phi5_assumed": "assumed Φ5", "drive_torque_limit_nm": "drive torque limit",
               "structure_modes": "structure modes"}
"""Input names in the core's check texts, as words."""

_NUMBER = re.compile(r"[−-]?\d+(?:\.\d+)?")


@dataclass
class WarningGroup:
    """Warnings of one text (up to their numbers) from one source."""

    source: str
    text: str
    variants: set[str] = field(default_factory=set)
    cases: list[int] = field(default_factory=list)

    @property
    def shown_text(self) -> str:
        if len(self.variants) <= 1:
            return self.text
        return (f"{self.text} (one of {len(self.variants)} texts of this form whose numbers "
                "differ between the cases)")


def readable(text: str, method: MethodView | None) -> str:
    """A warning's text with the method's column names written as their symbols
    (``phi9_sway`` → Φ9,sway), so that the document reads in engineering symbols."""
    key = (text, id(SYMBOLS.get()))  # the symbols in force while the report is written
    if method is not None and key in method.readable_texts:
        return method.readable_texts[key]  # a method's warnings repeat over its cases
    text = plain_words(text)
    for name, words in PLAIN_NAMES.items():
        text = re.sub(rf"(?<![\w.\['])(?:design\.)?{name}(?![\w'])", words, text)
    if method is None:
        return text
    for column in sorted(method.columns.table.columns, key=lambda c: -len(c.name)):
        if "_" not in column.name or column.name not in text:
            continue
        shown = getattr(column, "symbol", None) or symbol(column.name)
        text = re.sub(rf"(?<![\w.\[']){re.escape(column.name)}(?![\w'])", shown, text)
    method.readable_texts[key] = text
    return text


def method_groups(method: MethodView) -> list[WarningGroup]:
    """One method's per-case warnings grouped by text up to their numbers, in the order
    the cases first show them."""
    groups: dict[str, WarningGroup] = {}
    ordered = sorted(enumerate(method.columns.warnings),
                     key=lambda p: (min(p[1].cases, default=0), p[0]))
    for _, warning in ordered:
        text = readable(warning.message, method)
        group = groups.setdefault(_NUMBER.sub("#", text),
                                  WarningGroup(method.id, text))
        group.variants.add(text)
        group.cases.extend(warning.cases)
    for group in groups.values():
        group.cases = sorted(set(group.cases))
    return list(groups.values())


def run_groups(view: ReportView,
               figure_problems: Mapping[str, Sequence[str]] | None = None
               ) -> list[WarningGroup]:
    """The warnings that concern the run rather than single cases: on the input, the
    reader's notices, plugins that failed to load, figures that could not be had."""
    prov = view.summary.provenance
    out = [WarningGroup("input", text, {text}) for text in view.summary.warnings]
    out += [WarningGroup(f"reader {prov.input.reader}", text, {text})
            for text in prov.input.notices]
    out += [WarningGroup("plugins", text, {text}) for text in prov.plugin_errors]
    for method_id, problems in (figure_problems or {}).items():
        out += [WarningGroup(f"figures of {method_id}", text, {text}) for text in problems]
    return out


def governing_cases(method: MethodView) -> list[int]:
    """The binding method's governing cases: the largest case of each governing factor,
    the governing case by load (the largest design slewing torque) and every case that
    governs a load quantity."""
    cases = [method.largest_index(key) for key in method.governing_names()]
    cases.append(method.worst_index())
    cases += [e.case for e in method.columns.load_effects]
    return sorted({c for c in cases if c is not None})


def governing_warnings(view: ReportView) -> list[Flowable]:
    """For the verdict: the binding method's warnings on its governing cases and the
    warnings on the whole run (they bear on every case)."""
    method = view.binding
    if method is None:
        return []
    governing = set(governing_cases(method))
    lines = []
    # each warning's statement in its own words (and numbers, where the statement holds
    # them), with the governing cases it concerns: one statement once, with all of them
    texts: dict[str, list[int]] = {}
    for warning in method.columns.warnings:
        hit = governing.intersection(warning.cases)
        if hit:
            texts.setdefault(_headline(readable(warning.message, method)), []).extend(hit)
    forms: dict[str, list[tuple[str, list[int]]]] = {}
    for text, hit in texts.items():  # statements that differ only in their numbers: once
        forms.setdefault(_NUMBER.sub("#", text), []).append((text, sorted(set(hit))))
    for variants in forms.values():
        lines.append(_statement(view, variants))
    lines += [xml(_headline(g.text)) for g in run_groups(view)]
    if not lines:
        return []
    return [Paragraph("<font color='#8A5A00'><b>Warnings on the governing cases and the "
                      "run</b></font> (in full in the Warnings section): " + "; ".join(lines)
                      + ".", CELL)]


def _statement(view: ReportView, variants: list[tuple[str, list[int]]]) -> str:
    """One statement with its cases; further texts of its form (the same words, other
    numbers) by their cases and the numbers that differ, in the order the text has them:
    'the utilisation 3.709 spreads by 12.8% … (C1/D7; C6/D5 with 4.632, 12.7)'."""
    text, cases = variants[0]
    codes = ", ".join(view.code_of(i) for i in cases)
    first = _NUMBER.findall(text)
    numbers = [_NUMBER.findall(t) for t, _ in variants[1:]]
    differ = [k for k in range(len(first)) if any(n[k] != first[k] for n in numbers)]
    for (_, hit), values in zip(variants[1:], numbers, strict=True):
        codes += (f"; {', '.join(view.code_of(i) for i in hit)} with "
                  f"{', '.join(values[k] for k in differ)}")
    return f"{xml(text)} ({codes})"


def _headline(text: str) -> str:
    """A warning's statement without its explanation (up to its first colon)."""
    head, colon, _ = text.partition(": ")
    return head if colon and len(head) >= 20 else text


def warnings_section(view: ReportView, section: SectionRef,
                     figure_problems: Mapping[str, Sequence[str]] | None = None
                     ) -> list[Flowable]:
    """Every warning of the run, grouped, with its count of cases and the first cases."""
    out = section_heading(section)
    groups = run_groups(view, figure_problems)
    for m in view.methods:
        groups += method_groups(m)
    if not groups:
        out.append(Paragraph("None: the run gave no warning.", BODY))
    else:
        out.append(Paragraph(
            f"Every warning of the run ({len(groups)} groups): those on the input and the "
            "run, then each method's. Warnings whose texts differ only in their numbers form "
            f"one group; at most {LISTED_CASES} of its cases are named (C: configuration, "
            "D: drive setting, as in the index).", BODY))
        header = [[head("warning"), head("from"), head("cases (count)", True),
                   head("cases concerned (C configuration / D drive)")]]
        rows = []
        for g in groups:
            count = str(len(g.cases)) if g.cases else "run"
            codes = [view.code_of(i) for i in g.cases[:LISTED_CASES]]
            more = len(g.cases) - len(codes)
            concerned = ", ".join(codes) + (f" and {more} more" if more > 0 else "")
            rows.append([Paragraph(xml(g.shown_text), CELL_SMALL),
                         Paragraph(xml(g.source), CELL_SMALL), count,
                         Paragraph(xml(concerned or "the whole run"), CELL_SMALL)])
        widths = [96 * mm, 22 * mm, 16 * mm]
        widths.append(FRAME_WIDTH - sum(widths))
        out += data_table(header, rows, widths,
                          extra_style=[("ALIGN", (2, 0), (2, -1), "RIGHT")])
    out += sensitivity_table(view)
    return out


def sensitivity_table(view: ReportView) -> list[Flowable]:
    """The governing utilisation of each configuration given by ω1, ω2 under the
    frequency uncertainty, for the binding method (every method when none binds), for the
    methods whose results the frequencies move."""
    records = view.summary.frequency_sensitivity
    binding = view.binding
    if binding is not None:
        records = [r for r in records if r.method == binding.id]
    moving = {r.method for r in records if r.spread > 0}
    records = [r for r in records if r.method in moving]
    if not records:
        return []
    uncertainty = records[0].uncertainty
    intro = Paragraph(
        f"For each configuration given by its natural frequencies ω1, ω2, the governing "
        f"utilisation (largest governing factor over the drive settings / assumed Φ5) "
        f"recomputed with ω1 and ω2 each moved by ± {uncertainty:.0%} (the frequency "
        f"uncertainty of the analysis), k2 and m2 identified again by eqs. 5–6 of [1]. A "
        f"spread above {SENSITIVITY_LIMIT:.0%} is a warning: the result then rests on the "
        "frequencies more precisely than a modal analysis gives them. Configurations given "
        "by k2, m2 invert nothing and are not listed. Utilisation = demand / capacity (1: "
        "the assumed Φ5 covers it exactly); spread = (largest − smallest) / utilisation.",
        BODY)
    # room for the heading, this paragraph, the header and the first rows: the table
    # then flows on, its header repeated
    out = [*heading("Sensitivity to the natural frequencies", space=60 * mm), intro]
    header = [[head("configuration"), head("method"), head("utilisation", True),
               head("smallest", True), head("largest", True), head("spread", True),
               head("moves left out (would cross √(g/l))")],
              ["", "", head("–", True), head("–", True), head("–", True), head("%", True),
               ""]]
    rows = []
    for r in records:
        code = view.config_code.get(r.configuration, "?")
        rows.append([Paragraph(xml(f"{code} {r.configuration}"), CELL),
                     Paragraph(xml(r.method), CELL_SMALL), f"{r.utilisation:.3f}",
                     f"{r.utilisation_low:.3f}", f"{r.utilisation_high:.3f}",
                     f"{r.spread * 100:.1f}",
                     Paragraph(xml(", ".join(r.left_out) or "–"), CELL_SMALL)])
    widths = [52 * mm, 24 * mm, 18 * mm, 17 * mm, 17 * mm, 15 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    out += data_table(header, rows, widths, numeric_from=2,
                      extra_style=[("ALIGN", (6, 0), (6, -1), "LEFT"),
                                   ("SPAN", (0, 0), (0, 1)), ("SPAN", (1, 0), (1, 1)),
                                   ("SPAN", (6, 0), (6, 1))])
    return out
