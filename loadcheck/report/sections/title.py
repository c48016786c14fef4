"""Title page: the title block (what crane, who, when, which software and input) and contents."""

from __future__ import annotations

from collections.abc import Sequence

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph, Spacer, Table, TableStyle

from loadcheck.report import fonts
from loadcheck.report.formatting import xml
from loadcheck.report.pages import PageRef
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import cell
from loadcheck.report.styles import (
    BODY,
    CELL,
    CELL_BOLD,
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


def title_section(view: ReportView, contents: Sequence[SectionRef]) -> list[Flowable]:
    """The title block and the table of contents."""
    crane = view.crane.crane
    prov = view.summary.provenance
    subtitle = f"{crane.manufacturer} · {crane.model}"
    if crane.identifier:
        subtitle += f" · {crane.identifier}"
    rows = [
        ("Manufacturer", crane.manufacturer),
        ("Model", crane.model),
        ("Identifier", crane.identifier or "–"),
        ("Crane type", crane.type.replace("_", " ")),
        ("Revision", crane.revision or "–"),
        ("Configurations", f"{len(view.configurations)} configurations × {len(view.drives)} "
                           f"drive settings = {view.case_count} cases (see the index of "
                           "configurations)"),
        ("Methods", ", ".join(m.id for m in view.methods) or "none"),
        ("Assumed Φ5", f"{view.phi5_assumed:.3f} (design.phi5_assumed)"),
        ("Prepared by", crane.prepared_by or "–"),
        ("Checked by", crane.checked_by or "–"),
        ("Date", view.created.strftime("%Y-%m-%d %H:%M UTC")),
        ("Software", f"loadcheck {prov.loadcheck_version} (Python {prov.python_version})"),
        ("Input file", prov.input.file_name),
        ("Input SHA-256", prov.input.sha256),
        ("Read by", f"reader {prov.input.reader}"),
    ]
    cells = [[Paragraph(xml(k), CELL_BOLD), Paragraph(xml(v), CELL)] for k, v in rows]
    block = Table(cells, colWidths=[32 * mm, FRAME_WIDTH - 32 * mm], hAlign="LEFT")
    block.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 0.8, RULE),
        ("LINEBELOW", (0, 0), (-1, -2), 0.25, RULE),
        ("BACKGROUND", (0, 0), (0, -1), LIGHT),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 2.2),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2.6),
    ]))
    out: list[Flowable] = [
        Paragraph(TITLE_TEXT, TITLE),
        Paragraph(xml(subtitle), SUBTITLE),
        block,
        Spacer(1, 3 * mm),
    ]
    if crane.description:
        out.append(Paragraph(xml(crane.description), NOTE))
    out.append(Paragraph(
        "Characteristic loads from slewing (acceleration and deceleration of the slewing "
        "drive), by every method the run used, side by side, with the verdict on the "
        "dynamic factor Φ5 the design assumed. No partial safety factors are applied.",
        BODY))
    out.append(Paragraph("Contents", H2))
    toc = [[cell(s.heading, FRAME_WIDTH - 14 * mm), PageRef(s.key)] for s in contents]
    table = Table(toc, colWidths=[FRAME_WIDTH - 14 * mm, 14 * mm], hAlign="LEFT")
    table.setStyle(TableStyle([
        ("LINEBELOW", (0, 0), (-1, -1), 0.2, RULE),
        ("FONT", (0, 0), (-1, -1), fonts.REGULAR, TABLE_SIZE),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
    ]))
    out.append(table)
    return out
