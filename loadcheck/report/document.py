"""Assembling the report and laying it out with reportlab platypus.

Order: page 1 the title block, the verdict of the binding method and the approval
block; then contents; summary at a glance; design load cases; design basis; inputs; one
section per group of methods with identical numbers; comparison; limitations; references;
symbols and formulas; with ``ReportOptions.appendix`` the index of configurations and
every configuration's details per method. The output is deterministic:
reportlab's invariant mode, a creation date from ``SOURCE_DATE_EPOCH`` or the summary,
fonts bundled with the package, every list in a fixed order.
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from datetime import datetime
from types import MappingProxyType
from typing import BinaryIO

from reportlab.lib.units import mm
from reportlab.lib.utils import TimeStamp
from reportlab.platypus import (
    BaseDocTemplate,
    CondPageBreak,
    Flowable,
    Frame,
    PageBreak,
    PageTemplate,
    Paragraph,
)

from loadcheck.report import fonts
from loadcheck.report.formatting import SYMBOLS, column_symbols, short_hash
from loadcheck.report.options import ReportOptions
from loadcheck.report.pages import PageFurniture, ReportCanvas
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.basis import basis_section
from loadcheck.report.sections.closing import (
    limitations_section,
    references_section,
    symbols_section,
)
from loadcheck.report.sections.comparison import comparison_section
from loadcheck.report.sections.design_loads import design_loads_section
from loadcheck.report.sections.glance import (
    by_case_tables,
    failed_checks_table,
    glance_section,
)
from loadcheck.report.sections.index import index_section
from loadcheck.report.sections.inputs import inputs_section
from loadcheck.report.sections.method import PluginFigure, details_section, method_section
from loadcheck.report.sections.title import contents_section, title_section, title_text
from loadcheck.report.sections.verdict import approval_section, verdict_section
from loadcheck.report.sections.warnings import warnings_section
from loadcheck.report.sections.working_range import working_range_section
from loadcheck.report.styles import (
    FRAME_WIDTH,
    MARGIN_BOTTOM,
    MARGIN_SIDE,
    MARGIN_TOP,
    NOTE,
    PAGE_SIZE,
)
from loadcheck.report.view import MethodGroup, ReportView, created_time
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
    with document_symbols(summary):
        return _build_report(summary, output, figures, figure_problems, options)


@contextmanager
def document_symbols(summary: LoadSummary) -> Iterator[None]:
    """While it lasts, `symbol` prints every result key as the document does (each
    column's own symbol, the core's, or the one its description opens with)."""
    given = column_symbols([c for m in summary.results for c in m.table.columns
                            if c.kind in ("factor", "quantity")]
                           + list(summary.rigid_body.quantities.columns))
    token = SYMBOLS.set(MappingProxyType(given))
    try:
        yield
    finally:
        SYMBOLS.reset(token)


def _build_report(
    summary: LoadSummary,
    output: BinaryIO,
    figures: Mapping[str, Sequence[PluginFigure]] | None,
    figure_problems: Mapping[str, Sequence[str]] | None,
    options: ReportOptions | None,
) -> int:
    fonts.register_fonts()
    options = options or ReportOptions()
    figures = figures or {}
    figure_problems = figure_problems or {}
    view = ReportView(summary, created_time(summary, os.environ.get("SOURCE_DATE_EPOCH")))

    numbers = iter(range(1, 1000))

    def ref(key: str, title: str) -> SectionRef:
        return SectionRef(str(next(numbers)), view.anchor(key), title)

    proof = view.proof_method_id is not None  # else a comparison: no verdict, no approval
    verdict = ref("verdict", "Verdict" if proof else "No verdict: a comparison")
    approval = ref("approval", "Approval") if proof else None
    glance = ref("glance", "Summary at a glance")
    warnings = ref("warnings", "Warnings")
    loads = ref("loads", "Load cases: characteristic loads with Φ")
    basis = ref("basis", "Design basis")
    inputs = ref("inputs", "Inputs")
    working_range = ref("range", "Working range") if view.has_range else None
    # a method that applied to no case has no section: the summary at a glance says why
    applied = [(n, g) for n, g in enumerate(view.groups, 1) if g in view.applied_groups]
    method_refs = [SectionRef(str(next(numbers)), view.anchor("m", n),
                              f"Method{'s' if len(g.methods) > 1 else ''} {g.label}")
                   for n, g in applied]
    comparison = ref("comparison", "Comparison of the methods")
    limitations = ref("limitations", "Limitations")
    references = ref("references", "References")
    symbols = ref("symbols", "Symbols and formulas")
    contents = [verdict, *([approval] if approval else []), glance, warnings, loads, basis,
                inputs,
                *([working_range] if working_range else []), *method_refs, comparison,
                limitations, references, symbols]
    appendix: list[SectionRef] = []
    detailed = appendix_groups(view, options)
    if options.with_appendix:
        appendix = [SectionRef("A", view.anchor("index"),
                               "Appendix: every case, index of configurations")]
        appendix += [SectionRef(f"A{k}", view.anchor("d", n),
                                f"Appendix: details by configuration, {g.label}")
                     for k, (n, g) in enumerate(detailed, 1)]
        contents += appendix

    def referenced(build: Callable[[], list[Flowable]]) -> list[Flowable]:
        """The section `build` makes, with a sentence after its heading naming the
        figures it holds."""
        first = view.figures + 1
        return with_figure_reference(build(), first, view.figures)

    story: list[Flowable] = title_section(view)
    story += verdict_section(view, verdict)
    if approval is not None:
        story += [CondPageBreak(50 * mm), *approval_section(view, approval)]
    story += [CondPageBreak(70 * mm), *contents_section(contents)]
    story += [CondPageBreak(80 * mm), *referenced(
        lambda: glance_section(view, options, glance))]
    story += [CondPageBreak(60 * mm), *warnings_section(view, warnings, figure_problems)]
    story += [CondPageBreak(120 * mm), *design_loads_section(view, options, loads)]
    story += [CondPageBreak(120 * mm), *basis_section(view, basis)]
    story += [CondPageBreak(50 * mm), *inputs_section(view, inputs)]
    if working_range is not None:
        story += [CondPageBreak(70 * mm), *referenced(
            lambda: working_range_section(view, working_range))]
    for (n, group), section in zip(applied, method_refs, strict=True):
        group_figures = [f for m in group.methods for f in figures.get(m.id, ())]
        group_problems = [p for m in group.methods for p in figure_problems.get(m.id, ())]
        story += [CondPageBreak(75 * mm), *referenced(
            functools.partial(method_section, view, n, group, group_figures,
                              group_problems, options, section))]
    story += [CondPageBreak(100 * mm), *referenced(
        lambda: comparison_section(view, options, comparison))]
    story += [CondPageBreak(50 * mm), *limitations_section(limitations)]
    story += [CondPageBreak(50 * mm), *references_section(references)]
    story += [CondPageBreak(50 * mm), *symbols_section(view, symbols)]
    if appendix:
        story += [PageBreak(), *index_section(view, appendix[0], detailed), *by_case_tables(view),
                  *failed_checks_table(view)]
        for (n, group), section in zip(detailed, appendix[1:], strict=True):
            story += [PageBreak(), *details_section(view, n, group, options, section)]

    crane = summary.crane.crane
    prov = summary.provenance
    header_left = " · ".join((crane.document_number or "no document number",
                              f"rev. {crane.revision or '–'}",
                              f"input SHA-256 {short_hash(prov.input.sha256)}"))
    header_right = " · ".join(p for p in (
        crane.model, crane.identifier,
        "slewing load summary" if proof else "slewing load comparison") if p)
    furniture = PageFurniture(
        header_left=header_left,
        header_right=header_right,
        footer_centre=f"input {prov.input.file_name} · SHA-256 {short_hash(prov.input.sha256)}",
        footer_right=f"loadcheck {prov.loadcheck_version}",
    )
    crane = view.crane.crane
    document = ProofDocument(
        output, title=f"{title_text(view)}: {crane.manufacturer} {crane.model}",
        author=crane.prepared_by or "",
        subject=f"input {prov.input.file_name}, SHA-256 {prov.input.sha256}",
        version=prov.loadcheck_version, created=view.created,
        keywords=f"loadcheck run {prov.run_id}")
    document.build(story, canvasmaker=functools.partial(ReportCanvas, furniture=furniture))
    return document.page_count


def with_figure_reference(section: list[Flowable], first: int, last: int) -> list[Flowable]:
    """`section` with 'Figures a to b below.' after its heading when it holds figures
    first … last."""
    if last < first:
        return section
    text = (f"Figure {first} below." if first == last else
            f"Figures {first} to {last} below.")
    position = next((i + 1 for i, f in enumerate(section) if isinstance(f, Paragraph)), 0)
    return [*section[:position], Paragraph(text, NOTE), *section[position:]]


def appendix_groups(view: ReportView, options: ReportOptions) -> list[tuple[int, MethodGroup]]:
    """The method groups (with their section numbers) whose every configuration the
    appendix details: the binding method's, or every group with ``appendix='all'`` or
    when no method binds."""
    numbered = [(n, g) for n, g in enumerate(view.groups, 1) if g in view.applied_groups]
    binding = view.binding
    if options.appendix_of_every_method or binding is None:
        return numbered
    return [(n, g) for n, g in numbered if binding.id in g.ids]


class ProofDocument(BaseDocTemplate):
    """The A4 document of every loadcheck PDF: one body frame, the page furniture, the
    metadata, and the creation date given (reproducible bytes)."""

    def __init__(self, output: BinaryIO, *, title: str, author: str, subject: str,
                 version: str, created: datetime, keywords: str = ""):
        super().__init__(
            output,
            pagesize=PAGE_SIZE,
            leftMargin=MARGIN_SIDE,
            rightMargin=MARGIN_SIDE,
            topMargin=MARGIN_TOP,
            bottomMargin=MARGIN_BOTTOM,
            title=title,
            author=author,
            subject=subject,
            creator=f"loadcheck {version}",
            keywords=keywords,
            producer=f"loadcheck {version} (reportlab)",
            invariant=1,
            pageCompression=1,
            initialFontName=fonts.REGULAR,
        )
        self._created = created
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
