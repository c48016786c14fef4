"""Page 1: the verdict of the binding method and the approval block.

The verdict is that of ``design.proof_method`` (the binding method, `LoadSummary.
proof_outcome`); every other method is informative. It leads with the utilisation
η = demand / capacity of each strength check (the largest over the cases, with its case),
states the static calculation's acceleration basis and, for jerk-limited drives, by how
much a_max exceeds the stated ω̇; the drive torque limit is a validity check, counted
apart; informative methods whose factored loads exceed the binding method's are listed as
Findings (`loadcheck.findings`). Without a binding method the document is a comparison:
no verdict and no approval block.
"""

from __future__ import annotations

from typing import Any

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph, Spacer, Table, TableStyle

from loadcheck.findings import finding_lines, utilisations, validity_flags
from loadcheck.plausibility import APPROVAL_ROLES
from loadcheck.report.formatting import symbol, xml
from loadcheck.report.pages import SignatureField
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import bullets, case_list, head, note, section_heading
from loadcheck.report.sections.warnings import governing_warnings
from loadcheck.report.sections.why import admissibility, search_limits, why_paragraph
from loadcheck.report.styles import BODY, CELL, FAIL, FRAME_WIDTH, LIGHT, RULE, TABLE_SIZE
from loadcheck.report.tables import data_table
from loadcheck.report.view import MethodView, ReportView


def verdict_section(view: ReportView, section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    binding = view.binding
    name = view.proof_method_id
    if name is None:
        out.append(Paragraph(
            "<b>Slewing load comparison, no proof</b>: the input names no binding method, "
            "so this document gives no verdict. Every result in it is informative; name "
            "the method the proof rests on (and the static calculation's acceleration "
            "basis) before the loads are used for a proof of strength.", BODY))
    elif binding is None:
        out.append(Paragraph(
            f"<font color='#B00020'><b>No verdict</b></font>: the binding method "
            f"<b>{xml(name)}</b> (named by the input's design data) did not run in this "
            "analysis. Every result in this document is informative.", BODY))
    else:
        out += _binding_verdict(view, binding)
        out += [*why_paragraph(view, binding, search_limits(view)),
                *admissibility(view, binding), *governing_warnings(view)]
    out += _informative(view, binding)
    return out


BASIS_WORDS = {
    "stated_mean": "each drive's stated mean acceleration ω̇",
    "profile_max": "the profile's largest acceleration a_max",
    "drive_torque_limit": "the drive torque limit over the total slewing inertia",
}


def _binding_verdict(view: ReportView, method: MethodView) -> list[Flowable]:
    summary = view.summary
    outcome = summary.proof_outcome
    results = method.columns
    total = method.count
    holds = outcome == "holds"
    colour = "#1B6E20" if holds else "#B00020"
    word = {"holds": "holds", "fails": "does not hold",
            "invalid": "holds in strength, but a governing case is invalid"}[outcome]
    strength = utilisations(results)
    largest = max(strength, key=lambda u: u.value, default=None)
    text = (f"Under the binding method <b>{xml(method.id)}</b> the proof with the assumed "
            f"<b>Φ5 = {view.phi5_assumed:.3f}</b> "
            f"<font color='{colour}'><b>{word}</b></font>")
    if largest is not None:
        text += (f": largest utilisation <b>η = {largest.value:.3f}</b> "
                 f"({xml(_check_words(largest.check))}, at "
                 f"{xml(view.code_of(largest.case))}).")
    else:
        text += ": no check of it can fail (none counted)."
    out: list[Flowable] = [Paragraph(text, BODY)]
    out += _utilisation_table(view, strength)
    flagged = validity_flags(results)
    if flagged:
        out.append(Paragraph(
            f"<b>Validity</b> (not strength): in {len(flagged)} of {total} cases the drive "
            "torque exceeds its limit, the drive cannot impose the assumed motion "
            f"({xml(case_list(view.codes_of(flagged, 2), 2))})."
            + (" A governing case is among them." if outcome == "invalid" else ""), BODY))
    lines = finding_lines(summary)
    if lines:
        out.append(Paragraph("<b>Findings</b>: informative methods whose factored loads "
                             "exceed the binding method's (the largest ratio of governing "
                             "loads of one quantity):", BODY))
        out += bullets([xml(line) for line in lines])
    out.append(Spacer(1, 2 * mm))
    if method.error_indices:
        out.append(Paragraph(
            f"<font color='#B00020'>The method failed on {len(method.error_indices)} "
            "cases</font>: " + xml(case_list(view.codes_of(method.error_indices))), BODY))
    if method.not_applicable_indices:
        out.append(Paragraph(
            f"Did not apply to {len(method.not_applicable_indices)} cases: " + "; ".join(
                f"{xml(reason)} ({xml(case_list(codes, 6))})"
                for reason, codes in _reasons(view, method,
                                              method.not_applicable_indices).items()),
            BODY))
    return out


def _check_words(check: str) -> str:
    """A check's name in words (no JSON keys on the page)."""
    if check.startswith("phi5_assumed ≥ "):
        name = check.removeprefix("phi5_assumed ≥ ").removesuffix("_checked")
        return f"{symbol(name)} on the static basis against the assumed Φ5"
    if check.startswith("design slewing torque"):
        return "design slewing torque against Φ5 × the rigid-body torque on the static basis"
    if check.startswith("slewing-ring torque"):
        # one line, as the design torque's: the static basis is stated under the table
        return "slewing-ring torque against Φ5 × rigid-body torque without J_drive"
    return check


def _basis_text(view: ReportView) -> str:
    design = view.crane.design
    basis = design.static_acceleration_basis or "stated_mean"
    text = (f"Static basis: the static calculation's rigid-body loads at "
            f"{BASIS_WORDS[basis]}; checked factor = factor × a_max / a_basis.")
    jerky = [d for d in view.crane.drives if d.profile == "jerk_limited"]
    if jerky:
        excess = ", ".join(
            f"{xml(d.name)}: a_max = {d.largest_acceleration_rad_s2:.4g} rad/s², "
            f"{d.largest_acceleration_rad_s2 / d.acceleration_rad_s2 - 1:+.1%} over ω̇"
            for d in jerky)
        text += f" Jerk-limited drives: {excess}."
    return text


def _utilisation_table(view: ReportView, strength: list) -> list[Flowable]:
    if not strength:
        return [note(_basis_text(view))]
    header = [[head("check"), head("η max", True), head("at"), head("fail", True),
               head("cases", True)]]
    rows, styles = [], {}
    for n, u in enumerate(strength):
        rows.append([Paragraph(xml(_check_words(u.check)), CELL), f"{u.value:.3f}",
                     view.code_of(u.case), str(u.failing_cases), str(u.counted_cases)])
        if u.failing_cases:
            styles[n] = [("TEXTCOLOR", (1, 0), (1, 0), FAIL), ("TEXTCOLOR", (3, 0), (3, 0), FAIL)]
    out = data_table(header, rows, [100 * mm, 18 * mm, 24 * mm, 14 * mm, 16 * mm],
                     numeric_from=None,
                     extra_style=[("ALIGN", (1, 0), (1, -1), "RIGHT"),
                                  ("ALIGN", (3, 0), (4, -1), "RIGHT")],
                     row_style=lambda i, _r: styles.get(i, []))
    out.append(note("η = demand / capacity (checked factor / Φ5 assumed; torque / Φ5 × "
                    "static rigid-body torque); above 1 fails; checks that cannot fail are "
                    "not counted. " + _basis_text(view)))
    return out


def _reasons(view: ReportView, method: MethodView,
             cases: list[int]) -> dict[str, list[str]]:
    return {reason: view.codes_of(indices)
            for reason, indices in method.reasons(cases).items()}


def _informative(view: ReportView, binding: MethodView | None) -> list[Flowable]:
    lines = []
    for group in view.groups:
        if binding is not None and binding.id in group.ids:
            others = [m for m in group.methods if m.id != binding.id]
            if others:
                lines.append(f"{xml(' = '.join(m.id for m in others))}: the same numbers as "
                             "the binding method.")
            continue
        method = group.first
        if not (method.ok_indices or method.error_indices):
            continue  # applied to no case: listed, with why, in the summary at a glance
        results = method.columns
        prescribed = {c.name for c in results.table.columns
                      if c.kind == "factor" and c.checked_against_licensed_text is not None}
        text = f"<b>{xml(group.label)}</b>: "
        largest = max(utilisations(results), key=lambda u: u.value, default=None)
        if largest is None:
            text += "no check that can fail"
        else:
            name = largest.subject.removesuffix("_checked")
            text += (f"η = {largest.value:.3f} ({xml(symbol(name))}"
                     + (", prescribed by the method" if name in prescribed else "")
                     + f") at {xml(view.code_of(largest.case))}")
        if method.not_applicable_indices:
            text += (f"; did not apply to {len(method.not_applicable_indices)} cases: "
                     + "; ".join(xml(reason) for reason in
                                 method.reasons(method.not_applicable_indices)))
        lines.append(text + ".")
    if not lines:
        return []
    intro = "Informative methods (not binding), largest utilisation:" \
        if binding is not None or view.proof_method_id is not None \
        else "The methods of this run (all informative):"
    return [Paragraph(f"{intro} " + " ".join(lines), BODY)]


def approval_section(view: ReportView, section: SectionRef) -> list[Flowable]:
    """Prepared / checked / approved with the names given, date and signature left blank
    for signing (an empty digital signature field per role; dates in the input are
    ignored, with a warning); document number; the revision history."""
    crane = view.crane.crane
    out = section_heading(section)
    facts = [f"Document number: <b>{xml(crane.document_number or '–')}</b>",
             f"revision <b>{xml(crane.revision or '–')}</b>"]
    out.append(Paragraph("; ".join(facts) + ".", BODY))
    rows: list[list[Any]] = [["", Paragraph("<b>name</b>", CELL), Paragraph("<b>date</b>", CELL),
                              Paragraph("<b>signature</b>", CELL)]]
    signature_width = FRAME_WIDTH - 122 * mm
    for role in APPROVAL_ROLES:
        who = getattr(crane, f"{role}_by")
        rows.append([Paragraph(f"<b>{role}</b>", CELL), Paragraph(xml(who or ""), CELL), "",
                     SignatureField(role, signature_width - 2, 9 * mm - 2)])
    table = Table(rows, colWidths=[24 * mm, 70 * mm, 28 * mm, signature_width],
                  rowHeights=[None, 9 * mm, 9 * mm, 9 * mm], hAlign="LEFT")
    table.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 0.8, RULE),
        ("INNERGRID", (0, 0), (-1, -1), 0.3, RULE),
        ("BACKGROUND", (0, 0), (-1, 0), LIGHT),
        ("BACKGROUND", (0, 1), (0, -1), LIGHT),
        ("VALIGN", (0, 1), (-1, -1), "MIDDLE"),
        ("FONTSIZE", (0, 0), (-1, -1), TABLE_SIZE),
        ("LEFTPADDING", (3, 1), (3, -1), 1), ("RIGHTPADDING", (3, 1), (3, -1), 1),
        ("TOPPADDING", (3, 1), (3, -1), 1), ("BOTTOMPADDING", (3, 1), (3, -1), 1),
    ]))
    out.append(table)
    history = crane.revision_history
    header = [[head("revision"), head("date"), head("description")]]
    body = [[Paragraph(xml(r.revision), CELL), Paragraph(xml(r.date or "–"), CELL),
             Paragraph(xml(r.description or ""), CELL)] for r in history]
    if not body:
        body = [[Paragraph(xml(crane.revision or "–"), CELL), "–",
                 Paragraph("no revision history given (crane.revision_history)", CELL)]]
    title = Paragraph("Revision history", BODY)
    title.keepWithNext = 1
    out.append(title)
    out += data_table(header, body, [24 * mm, 28 * mm, FRAME_WIDTH - 52 * mm])
    return out
