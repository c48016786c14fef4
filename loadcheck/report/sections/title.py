"""Title block (what crane, which run, which input) and the table of contents."""

from __future__ import annotations

from collections.abc import Sequence

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph, Spacer, Table, TableStyle

from loadcheck.report import fonts
from loadcheck.report.formatting import xml
from loadcheck.report.pages import PageRef
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.basis import unverified_values
from loadcheck.report.sections.common import cell
from loadcheck.report.styles import (
    CELL,
    CELL_BOLD,
    FAIL,
    FRAME_WIDTH,
    H2,
    LIGHT,
    NOTE,
    RULE,
    SUBTITLE,
    TABLE_SIZE,
    TITLE,
)
from loadcheck.report.view import ReportView

TITLE_TEXT = "Slewing load summary for the proof of strength"
COMPARISON_TITLE = "Slewing load comparison"
"""The title without a binding method: no proof, no verdict, no approval block."""


def title_text(view: ReportView) -> str:
    """The document's title: a proof needs a binding method, else it is a comparison."""
    return TITLE_TEXT if view.proof_method_id is not None else COMPARISON_TITLE


def title_section(view: ReportView) -> list[Flowable]:
    """The title block: what crane, which run, which input (short, so that the verdict and
    the approval block fit on page 1)."""
    crane = view.crane.crane
    prov = view.summary.provenance
    subtitle = f"{crane.manufacturer} · {crane.model}"
    if crane.identifier:
        subtitle += f" · {crane.identifier}"
    binding = view.proof_method_id
    rows = [
        ("Crane", f"{crane.manufacturer}, {crane.model}, {crane.type.replace('_', '-')}"
                  + (f", {crane.identifier}" if crane.identifier else "")),
        ("Cases", f"{len(view.configurations)} configurations × {len(view.drives)} drive "
                  f"settings = {view.case_count} cases"),
        ("Binding method", f"{binding} (named by the input's design block)" if binding
         else "none named by the input: every method is informative"),
        ("Assumed Φ5", f"{view.phi5_assumed:.3f} (the static calculation's, from the input)"),
        ("Run, input", f"{view.created.strftime('%Y-%m-%d %H:%M UTC')}, loadcheck "
                       f"{prov.loadcheck_version} (Python {prov.python_version}); "
                       f"{prov.input.file_name}, read by {prov.input.reader}; SHA-256 "
                       f"{prov.input.sha256}"),
    ]
    cells = [[Paragraph(xml(k), CELL_BOLD), Paragraph(xml(v), CELL)] for k, v in rows]
    block = Table(cells, colWidths=[30 * mm, FRAME_WIDTH - 30 * mm], hAlign="LEFT")
    block.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 0.8, RULE),
        ("LINEBELOW", (0, 0), (-1, -2), 0.25, RULE),
        ("BACKGROUND", (0, 0), (0, -1), LIGHT),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.6),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2.0),
    ]))
    return [
        Paragraph(title_text(view), TITLE),
        Paragraph(xml(subtitle), SUBTITLE),
        block,
        *_unverified_notice(view),
        Spacer(1, 2 * mm),
        Paragraph(
            "Characteristic slewing loads by every method of the run, dynamic factor applied, "
            "partial safety factors γp not (load combinations A1, B1 of ISO 8686-1, "
            "EN 13001-2); " + ("the verdict on the assumed Φ5." if view.binding is not None
                               else "compared with the assumed Φ5, no verdict (no method "
                               "binds)."), NOTE),
    ]


def contents_section(contents: Sequence[SectionRef]) -> list[Flowable]:
    """The table of contents, page numbers linked."""
    out: list[Flowable] = [Paragraph("Contents", H2)]
    toc = [[cell(s.heading, FRAME_WIDTH - 14 * mm), PageRef(s.key)] for s in contents]
    table = Table(toc, colWidths=[FRAME_WIDTH - 14 * mm, 14 * mm], hAlign="LEFT")
    table.setStyle(TableStyle([
        ("LINEBELOW", (0, 0), (-1, -1), 0.2, RULE),
        ("FONT", (0, 0), (-1, -1), fonts.REGULAR, TABLE_SIZE),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.2),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 1.6),
    ]))
    out.append(table)
    return out


def _unverified_notice(view: ReportView) -> list[Flowable]:
    """While any normative value of the binding method is not verified against the
    licensed text, page 1 says the document is not valid as a proof."""
    binding = view.binding
    if binding is None:
        return []
    values = unverified_values(binding)
    if not values:
        return []
    box = Table([[Paragraph(
        "<font color='#B00020'><b>Normative values not verified against the licensed "
        "text — not valid as a proof until verified.</b></font> The binding method's "
        f"values from a standard ({', '.join(xml(v) for v in values)}) carry no record of a "
        "check (see the design basis).", CELL)]], colWidths=[FRAME_WIDTH],
        hAlign="LEFT")
    box.setStyle(TableStyle([("BOX", (0, 0), (-1, -1), 1.2, FAIL),
                             ("TOPPADDING", (0, 0), (-1, -1), 2.5),
                             ("BOTTOMPADDING", (0, 0), (-1, -1), 3)]))
    return [Spacer(1, 2 * mm), box]
