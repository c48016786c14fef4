"""Assembling the report and laying it out with reportlab platypus.

Order: title block and contents; summary at a glance; design basis; inputs; index of
configurations; one section per method; comparison. The output is deterministic:
reportlab's invariant mode, a creation date from ``SOURCE_DATE_EPOCH`` or the summary,
fonts bundled with the package, every list in a fixed order.
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Mapping, Sequence
from datetime import datetime
from typing import BinaryIO

from reportlab.lib.utils import TimeStamp
from reportlab.platypus import BaseDocTemplate, Flowable, Frame, PageBreak, PageTemplate

from loadcheck.report import fonts
from loadcheck.report.formatting import short_hash
from loadcheck.report.options import ReportOptions
from loadcheck.report.pages import PageFurniture, ReportCanvas
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.basis import basis_section
from loadcheck.report.sections.comparison import comparison_section
from loadcheck.report.sections.glance import glance_section
from loadcheck.report.sections.index import index_section
from loadcheck.report.sections.inputs import inputs_section
from loadcheck.report.sections.method import PluginFigure, method_section
from loadcheck.report.sections.title import TITLE_TEXT, title_section
from loadcheck.report.styles import (
    FRAME_WIDTH,
    MARGIN_BOTTOM,
    MARGIN_SIDE,
    MARGIN_TOP,
    PAGE_SIZE,
)
from loadcheck.report.view import ReportView, created_time
from loadcheck.results import LoadSummary


def build_report(
    summary: LoadSummary,
    output: BinaryIO,
    figures: Mapping[str, Sequence[PluginFigure]] | None = None,
    figure_problems: Mapping[str, Sequence[str]] | None = None,
    options: ReportOptions | None = None,
) -> int:
    """Write the PDF report of `summary` to `output`; return the number of pages.

    :param figures: per method id, the figures plugins gave through the
        ``loadcheck_report_figures`` hook (see `loadcheck.report.collect_figures`).
    :param figure_problems: per method id, figures that could not be had, as sentences.
    """
    fonts.register_fonts()
    options = options or ReportOptions()
    figures = figures or {}
    figure_problems = figure_problems or {}
    view = ReportView(summary, created_time(summary, os.environ.get("SOURCE_DATE_EPOCH")))

    sections = [
        SectionRef("1", view.anchor("glance"), "Summary at a glance"),
        SectionRef("2", view.anchor("basis"), "Design basis"),
        SectionRef("3", view.anchor("inputs"), "Inputs"),
        SectionRef("4", view.anchor("index"), "Index of configurations"),
    ]
    method_sections = [
        SectionRef(str(4 + n), view.anchor("m", n), f"Method {m.id}")
        for n, m in enumerate(view.methods, 1)
    ]
    comparison = SectionRef(str(5 + len(view.methods)), view.anchor("comparison"),
                            "Comparison of the methods")
    contents = [*sections, *method_sections, comparison]

    story: list[Flowable] = title_section(view, contents)
    story += [PageBreak(), *glance_section(view, options, sections[0])]
    story += [PageBreak(), *basis_section(view, sections[1])]
    story += [PageBreak(), *inputs_section(view, sections[2])]
    story += [PageBreak(), *index_section(view, sections[3])]
    for n, (method, section) in enumerate(zip(view.methods, method_sections, strict=True), 1):
        story += [PageBreak(), *method_section(
            view, n, method, figures.get(method.id, ()), figure_problems.get(method.id, ()),
            options, section)]
    story += [PageBreak(), *comparison_section(view, options, comparison)]

    crane = summary.crane.crane
    prov = summary.provenance
    header_left = " · ".join(p for p in (crane.manufacturer, crane.model, crane.identifier,
                                         f"rev. {crane.revision}" if crane.revision else None)
                             if p)
    furniture = PageFurniture(
        header_left=header_left,
        header_right="slewing load summary",
        footer_centre=f"input {prov.input.file_name} · SHA-256 {short_hash(prov.input.sha256)}",
        footer_right=f"loadcheck {prov.loadcheck_version}",
    )
    document = _Document(output, view, furniture)
    document.build(story, canvasmaker=functools.partial(ReportCanvas, furniture=furniture))
    return document.page_count


class _Document(BaseDocTemplate):
    def __init__(self, output: BinaryIO, view: ReportView, furniture: PageFurniture):
        crane = view.crane.crane
        super().__init__(
            output,
            pagesize=PAGE_SIZE,
            leftMargin=MARGIN_SIDE,
            rightMargin=MARGIN_SIDE,
            topMargin=MARGIN_TOP,
            bottomMargin=MARGIN_BOTTOM,
            title=f"{TITLE_TEXT}: {crane.manufacturer} {crane.model}",
            author=crane.prepared_by or "",
            subject=f"input {view.summary.provenance.input.file_name}, SHA-256 "
                    f"{view.summary.provenance.input.sha256}",
            creator=f"loadcheck {view.summary.provenance.loadcheck_version}",
            keywords=f"loadcheck run {view.summary.provenance.run_id}",
            producer=f"loadcheck {view.summary.provenance.loadcheck_version} (reportlab)",
            invariant=1,
            pageCompression=1,
        )
        self._created = view.created
        self.page_count = 0
        frame = Frame(MARGIN_SIDE, MARGIN_BOTTOM, FRAME_WIDTH,
                      PAGE_SIZE[1] - MARGIN_TOP - MARGIN_BOTTOM, id="body",
                      leftPadding=0, rightPadding=0, topPadding=0, bottomPadding=0)
        self.addPageTemplates([PageTemplate("page", [frame], onPage=self._on_page)])

    def _on_page(self, canvas: ReportCanvas, _doc: BaseDocTemplate) -> None:
        if self.page_count == 0:
            _set_creation_date(canvas, self._created)
        canvas.draw_page_furniture()
        self.page_count = canvas.getPageNumber()


def _set_creation_date(canvas: ReportCanvas, created: datetime) -> None:
    """Make the PDF's CreationDate/ModDate the report's date (reportlab's invariant mode
    would otherwise write 2000-01-01)."""
    stamp = TimeStamp(invariant=1)
    epoch = int(created.timestamp())
    stamp.t = epoch
    stamp.lt = time.gmtime(epoch)
    stamp.YMDhms = tuple(stamp.lt)[:6]
    stamp.dhh = stamp.dmm = 0
    canvas._doc._timeStamp = stamp
