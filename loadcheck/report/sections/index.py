"""Index of configurations: where each configuration's details are, in every method section."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph

from loadcheck.report.formatting import xml
from loadcheck.report.pages import PageRef
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import head, note, section_heading
from loadcheck.report.sections.inputs import input_value
from loadcheck.report.styles import CELL
from loadcheck.report.tables import auto_widths, chunks, data_table
from loadcheck.report.view import MethodGroup, ReportView

METHODS_PER_TABLE = 6


def configuration_key(view: ReportView, method_number: int, configuration_number: int) -> str:
    """The bookmark of one configuration's details in one method's section."""
    return view.anchor("m", method_number, "c", configuration_number)


def index_section(view: ReportView, section: SectionRef,
                  groups: Sequence[tuple[int, MethodGroup]] | None = None) -> list[Flowable]:
    """The index over the detailed method groups (numbered as their sections; every
    group that applied to some case unless given)."""
    out = section_heading(section)
    out.append(note(
        "Page of each configuration's details (factors, quantities, forces and torques for "
        "every drive setting) in each method's appendix section; the page numbers are "
        "links."))
    numbered = (list(groups) if groups is not None else
                [(n, g) for n, g in enumerate(view.groups, 1) if g in view.applied_groups])
    for group in chunks(numbered, METHODS_PER_TABLE):
        header: list[list[Any]] = [
            [head("no."), head("configuration"), head("load", True), head("radius", True),
             head("rope", True)] + [head(m.label, True) for _, m in group],
            ["", "", head("kg", True), head("m", True), head("m", True)]
            + [head("page", True) for _ in group],
        ]
        rows = []
        for c_number, configuration in enumerate(view.configurations, 1):
            rows.append(
                [view.config_code[configuration.name], Paragraph(xml(configuration.name), CELL),
                 input_value(configuration.load_kg), input_value(configuration.radius_m),
                 input_value(configuration.rope_length_m)]
                + [PageRef(configuration_key(view, m_number, c_number), 9 * mm)
                   for m_number, _ in group])
        titles = ["no.", "configuration", "load", "radius", "rope"] + [m.label for _, m in group]
        texts = [[view.config_code[c.name], c.name, input_value(c.load_kg),
                  input_value(c.radius_m), input_value(c.rope_length_m)] + ["000"] * len(group)
                 for c in view.configurations]
        widths = auto_widths(titles, texts, [1])
        spans = [("SPAN", (0, 0), (0, 1)), ("SPAN", (1, 0), (1, 1))]
        out += data_table(header, rows, widths, numeric_from=2, extra_style=spans)
    return out
