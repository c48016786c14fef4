"""Design basis: the methods (standard, edition, clauses, plugin), the assumptions, and the
factor values that nobody checked against the licensed text of their standard."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph, Spacer

from loadcheck.constants import GRAVITY_M_S2
from loadcheck.report.formatting import factor, number, symbol, xml
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import bullets, head, heading, note, section_heading
from loadcheck.report.styles import BODY, CELL, CELL_SMALL, FRAME_WIDTH
from loadcheck.report.tables import data_table
from loadcheck.report.view import MethodView, ReportView, distinct


def basis_section(view: ReportView, section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    description = view.crane.crane.description
    if description:
        out += [Paragraph("<b>The crane</b> (its description in the input)", BODY),
                Paragraph(xml(description), BODY)]
    out += _methods(view)
    out += _data_files(view)
    out += _plugins(view)
    out += _assumptions(view)
    out += _unchecked(view)
    return out


def _methods(view: ReportView) -> list[Flowable]:
    header = [[head("method id"), head("role"), head("standard, edition"), head("title"),
               head("plugin")]]
    rows = []
    for method in view.methods:
        role = "binding" if method.id == view.proof_method_id else "informative"
        rows.append([
            Paragraph(xml(method.id), CELL),
            role,
            Paragraph(xml(f"{method.info.standard}, {method.info.edition}"), CELL),
            Paragraph(xml(method.info.title), CELL_SMALL),
            Paragraph(xml(view.plugin_label(method.info)), CELL_SMALL),
        ])
    widths = [28 * mm, 18 * mm, 26 * mm, 70 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    return [*heading("Methods"), *data_table(header, rows, widths), note(
        "The clauses and equations each method applied are listed with every value in the "
        "method's section; the standards' values not checked against their licensed text "
        "are listed once below.")]


def _data_files(view: ReportView) -> list[Flowable]:
    """Every standards data file the methods' values came from, with its SHA-256 and its
    verification record (who checked it against the licensed text, when, against what)."""
    methods = [m for m in view.methods if m.info.data_file]
    if not methods:
        return [Paragraph("No method read its values from a standards data file.", BODY)]
    header = [[head("method id"), head("data file, SHA-256"),
               head("checked against the licensed text")]]
    rows = []
    for method in methods:
        info = method.info
        record = info.data_verification
        checked = (f"by {record.by} on {record.on}, against {record.against}"
                   if record is not None else "not verified: no verification record")
        rows.append([Paragraph(xml(info.id), CELL),
                     Paragraph(f"{xml(Path(info.data_file or '').name)}<br/>"
                               f"<font size='7'>{xml(info.data_sha256 or '–')}</font>",
                               CELL_SMALL),
                     Paragraph(xml(checked), CELL_SMALL)])
    widths = [28 * mm, 98 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    return [*heading("Standards data files"), *data_table(header, rows, widths)]


def unverified_values(method: MethodView) -> list[str]:
    """The symbols of a method's factor values from a standard that are not verified
    against its licensed text (none for values a model computes)."""
    table = method.columns.table
    return [getattr(c, "symbol", None) or symbol(c.name) for c in table.columns
            if c.kind == "factor" and c.checked_against_licensed_text is False
            and any(v is not None for v in table.values[c.name])]


def _plugins(view: ReportView) -> list[Flowable]:
    """The loaded plugins with their versions, in one paragraph (the methods' plugins are
    in the table above)."""
    prov = view.summary.provenance
    parts = []
    files = {f.name for f in prov.code.plugin_files} if prov.code is not None else set()
    for p in prov.plugins:
        what = ", ".join([*p.methods, *(f"reader {r}" for r in p.readers)]) or "nothing"
        origin = (f"{p.distribution} {p.version or '?'}" if p.distribution
                  else "plugin file" if p.name in files else "no distribution")
        parts.append(f"<b>{xml(p.name)}</b> ({xml(origin)}): {xml(what)}")
    out: list[Flowable] = [Spacer(1, 2 * mm),
                           Paragraph("Plugins loaded: " + "; ".join(parts) + ".", BODY)]
    if prov.plugin_errors:
        out.append(Paragraph("Plugins that failed to load and were skipped:", BODY))
        out += bullets(xml(e) for e in prov.plugin_errors)
    if prov.plugin_warnings:
        out.append(Paragraph("Plugins loaded with a warning:", BODY))
        out += bullets(xml(e) for e in prov.plugin_warnings)
    if prov.code is not None:
        out += _code(prov.code)
    return out


def _code(code: Any) -> list[Flowable]:
    """Whether code besides loadcheck's own was loaded, with what identifies it."""
    asked = {"installed": "every installed plugin",
             "builtin": "loadcheck's built-in plugins only"}.get(
        code.selection, f"the plugins {code.selection} (a selection by name)")
    verdict = ("<b>Third-party code was loaded</b>" if code.third_party
               else "No third-party plugin code was loaded")
    out: list[Flowable] = [Paragraph(f"{verdict}; plugins asked for: {xml(asked)}.", BODY)]
    items = [f"distribution {xml(d.name)} {xml(d.version or '?')}"
             + (f": SHA-256 of its {d.files} files {xml(d.files_sha256)}" if d.files_sha256
                else ": files not hashed (loadcheck's own; hashed when the run loads the built-in "
                  "plugins only)")
             for d in code.distributions]
    items += [f"plugin file {xml(f.path)}: SHA-256 {xml(f.sha256)}" for f in code.plugin_files]
    items += [f"start-up hook {xml(h)}" for h in code.startup_hooks]
    out += bullets(items)
    return out


def _honoured(view: ReportView) -> str:
    """Which method honours which analysis settings (`MethodDescriptor.analysis`)."""
    parts = []
    for method in view.applied:
        used = [SETTING_WORDS.get(name, name.replace("_", " ")) for name in method.info.analysis]
        parts.append(f"{method.id} uses " + (", ".join(used) if used else
                                             "none of them (no coast time)"))
    return "; ".join(parts)


SETTING_WORDS = {"coast_time_search": "the coast-time search", "coast_times": "the coast times",
                 "damping_ratio": "the damping ratio", "duration": "the time window"}
"""The analysis settings a method honours (`MethodInfo.analysis`), as words."""


def _coast_times(listed: Sequence[float], search: str) -> str:
    """The coast times searched, in words: the listed ones alone, or the worst t_B anywhere
    between the smallest and the largest listed one (the continuous search)."""
    values = ", ".join(f"{t:g}" for t in listed)
    if search == "continuous" and len(listed) > 1:
        return (f"Coast times t_B: the worst anywhere from {min(listed):g} to "
                f"{max(listed):g} s (continuous search from the listed {values} s)")
    return f"Coast times t_B: the listed {values} s only ({search} search)"


def _assumptions(view: ReportView) -> list[Flowable]:
    analysis = view.crane.analysis
    design = view.crane.design
    damping = analysis.damping_ratio
    lines = [
        f"Gravity g = {GRAVITY_M_S2:g} m/s² throughout.",
        ("No damping (modal damping ratio ζ = 0), as in Stölzner et al. (2020) §4.1."
         if damping == 0 else
         f"Modal damping ratio ζ = {number(damping)} on every elastic mode "
         "(from the input's analysis block); the paper computes without damping."),
        "No partial safety factors: every force and torque here is a characteristic load "
        "(Stölzner et al. 2020 §2). The partial safety factors of the proof of strength are "
        "applied downstream, as the standard prescribes.",
        "Slewing motion: acceleration for t_a = ω/ω̇, coasting at constant speed for t_B, "
        "deceleration for t_a, the same mean rate (paper Figure 4). Mean tangential "
        "acceleration at the load radius a_m = r·ω̇.",
        _coast_times(analysis.coast_times_s, analysis.coast_time_search) + "; simulated duration "
        f"{number(analysis.duration_s)} s; " + _honoured(view) + ".",
        f"Design assumption checked: Φ5 = {design.phi5_assumed:.3f} on the slewing inertia "
        "forces" + (f"; drive torque limit {design.drive_torque_limit_nm / 1e3:g} "
                    "kN·m."
                    if design.drive_torque_limit_nm is not None
                    else "; no drive torque limit given."),
    ]
    profiles: dict[str, list[str]] = {}
    for drive in view.drives:
        text = drive.profile.replace("_", "-")
        if drive.profile == "jerk_limited" and drive.jerk_time_s is not None:
            text += f" (jerk time {number(drive.jerk_time_s)} s)"
        profiles.setdefault(text, []).append(view.drive_code[drive.name])
    lines.append("Drive acceleration profile: " + "; ".join(
        f"{profile} for {', '.join(codes)}" for profile, codes in profiles.items()) + ".")
    characters = {view.drive_code[d.name]: d.character for d in view.drives if d.character}
    if characters:
        lines.append("Drive character (for methods that choose Φ5 from bands): " + ", ".join(
            f"{code} {character}" for code, character in characters.items()) + ".")
    options = view.crane.method_options
    if options:
        lines.append("Method options: " + "; ".join(
            f"{method}: " + ", ".join(f"{k} = {v}" for k, v in values.items())
            for method, values in options.items()) + ".")
    return [*heading("Assumptions"), *bullets(xml(line) for line in lines)]


def _unchecked(view: ReportView) -> list[Flowable]:
    """Factor values from standards marked as not checked against the licensed text,
    each value once, with the methods that use it."""
    found: dict[tuple[str, str | None, str], dict[str, Any]] = {}
    for method in view.methods:
        if not method.ok_indices:
            continue
        for column in method.columns.table.columns:
            if column.kind != "factor" or column.checked_against_licensed_text is not False:
                continue
            values = [v for v in dict.fromkeys(method.columns.table.values[column.name])
                      if v is not None]
            if not values:
                continue
            entry = found.setdefault((column.source_document or "", column.clause,
                                      column.name), {"values": [], "methods": []})
            entry["values"].extend(values)
            if method.id not in entry["methods"]:
                entry["methods"].append(method.id)
    out: list[Flowable] = [*heading("Values not checked against the licensed standard text",
                                    keep=True)]
    if not found:
        out.append(Paragraph("Every factor value taken from a standard is marked as checked "
                             "against its licensed text, or comes from a model.", BODY))
        return out
    out.append(note(
        "These factor values (marked † in the methods' sections) come from a standard whose "
        "licensed text nobody on this project has checked them against; nor were the clause "
        "numbers verified. Check them against the licensed text before the summary is "
        "relied upon. Each is listed once.", keep=True))
    header = [[head("factor"), head("value(s)", True), head("source, clause"),
               head("used by")]]
    rows = []
    for (source, clause, key), entry in found.items():
        values = distinct(entry["values"])
        shown = ", ".join(factor(v) for v in values[:6]) + (" …" if len(values) > 6 else "")
        rows.append([Paragraph(xml(symbol(key)), CELL), shown,
                     Paragraph(xml(source + (f"; {clause}" if clause else "")), CELL_SMALL),
                     Paragraph(xml(", ".join(entry["methods"])), CELL_SMALL)])
    widths = [22 * mm, 18 * mm, 100 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    out += data_table(header, rows, widths, extra_style=[("ALIGN", (1, 0), (1, -1), "RIGHT")])
    return out
