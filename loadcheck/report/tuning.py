"""The drive-tuning PDF (``loadcheck tune --pdf``): the settings to enter per drive, the
check of the answer, and per drive the tuning curve as a figure and a table.

Built from the report's building blocks (styles, fonts, charts, tables, page furniture);
A4, fonts embedded, "page x of y" and the input's short SHA-256 on every page, the same
bytes for the same input and version (the date from ``SOURCE_DATE_EPOCH`` or the run).
"""

from __future__ import annotations

import io
from functools import partial

from reportlab.lib import colors
from reportlab.lib.units import mm
from reportlab.platypus import (
    CondPageBreak,
    Flowable,
    Paragraph,
    Spacer,
    Table,
    TableStyle,
)

from loadcheck.report import fonts
from loadcheck.report.charts import ReferenceLine, figure_block
from loadcheck.report.document import ProofDocument
from loadcheck.report.formatting import factor, number, short_hash, xml
from loadcheck.report.pages import PageFurniture, ReportCanvas
from loadcheck.report.styles import (
    BODY,
    BULLET,
    CELL,
    CELL_BOLD,
    FAIL,
    FRAME_WIDTH,
    GREY,
    H1,
    LIGHT,
    NOTE,
    PASS,
    RULE,
    SUBTITLE,
    TITLE,
    LineStyle,
    line_style,
)
from loadcheck.report.tables import HeaderText, data_table
from loadcheck.results import Figure, Series, Span
from loadcheck.tuning import (
    JERK_STEP_S,
    PROBLEMS_SHOWN,
    DriveTuning,
    Tuning,
    settings_text,
)

TITLE_TEXT = "Slewing drive tuning: the jerk time of the acceleration ramp"
CURVE_GROUPS = 3
"""Column groups (t_j, factor, configuration) side by side in the curve table."""


def tuning_pdf_bytes(tuning: Tuning) -> tuple[bytes, int]:
    """The PDF of `tuning` and its number of pages."""
    fonts.register_fonts()
    story = _title(tuning) + _settings(tuning) + _check(tuning) + _notes(tuning)
    story += _configurations(tuning)
    for n, drive in enumerate(tuning.drives, 1):
        story += _drive_section(tuning, n, drive)
    crane = tuning.crane.crane
    furniture = PageFurniture(
        header_left=" · ".join(p for p in (crane.manufacturer, crane.model, crane.identifier)
                               if p),
        header_right="slewing drive tuning",
        footer_centre=f"input {tuning.file_name} · SHA-256 {short_hash(tuning.sha256)}",
        footer_right=f"loadcheck {_version()}",
    )
    buffer = io.BytesIO()
    crane = tuning.crane.crane
    document = ProofDocument(
        buffer, title=f"{TITLE_TEXT}: {crane.manufacturer} {crane.model}",
        author=crane.prepared_by or "",
        subject=f"input {tuning.file_name}, SHA-256 {tuning.sha256}",
        version=_version(), created=tuning.created)
    document.build(story, canvasmaker=partial(ReportCanvas, furniture=furniture))
    return buffer.getvalue(), document.page_count


def _version() -> str:
    from loadcheck.constants import __version__

    return __version__


# --------------------------------------------------------------------------- sections


def _key_value_block(rows: list[tuple[str, str]]) -> Table:
    cells = [[Paragraph(xml(k), CELL_BOLD), Paragraph(xml(v), CELL)] for k, v in rows]
    block = Table(cells, colWidths=[36 * mm, FRAME_WIDTH - 36 * mm], hAlign="LEFT")
    block.setStyle(TableStyle([
        ("BOX", (0, 0), (-1, -1), 0.8, RULE),
        ("LINEBELOW", (0, 0), (-1, -2), 0.25, RULE),
        ("BACKGROUND", (0, 0), (0, -1), LIGHT),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("TOPPADDING", (0, 0), (-1, -1), 2.2),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2.6),
    ]))
    return block


def _title(tuning: Tuning) -> list[Flowable]:
    crane = tuning.crane.crane
    low, high = tuning.coast_time_range_s
    rows = [
        ("Crane", f"{crane.manufacturer} {crane.model}"
                  + (f" ({crane.identifier})" if crane.identifier else "")),
        ("Revision", crane.revision or "–"),
        ("Method", f"{tuning.method}: {tuning.method_title} ({_source(tuning.method_source)})"),
        ("Target", f"every governing factor at most {tuning.target:.3f} "
                   f"({_source(tuning.target_source)})"),
        ("Range", f"{len(tuning.configuration_names)} configurations × "
                  + (tuning.coast_times_searched or f"every coast time t_B from {low:g} s "
                     f"to {high:g} s (continuous search)")),
        ("Jerk times", f"every multiple of {JERK_STEP_S:g} s from 0 (rectangular profile) "
                       "up to t_a/2, per drive at its speed ω and mean acceleration ω̇"),
        ("Tuning curves", "exact at every t_j (--exact-curve)" if tuning.curve == "exact"
         else "exact at the feasible t_j and at the smallest largest factor; elsewhere a "
              "lower bound (≥) that proves the t_j neither (the same answer; "
              "--exact-curve computes every point)"),
        ("Date", tuning.created.strftime("%Y-%m-%d %H:%M UTC")),
        ("Software", f"loadcheck {_version()}"),
        ("Input file", tuning.file_name),
        ("Input SHA-256", tuning.sha256),
    ]
    return [Paragraph(TITLE_TEXT, TITLE),
            Paragraph(xml(f"{crane.manufacturer} · {crane.model}"), SUBTITLE),
            _key_value_block(rows), Spacer(1, 4 * mm)]


def _source(source: str) -> str:
    return {"--target": "given with --target", "--method": "chosen with --method",
            "design.phi5_assumed": "design.phi5_assumed",
            "design.proof_method": "design.proof_method", "default": "default"}.get(source,
                                                                                    source)


def _settings(tuning: Tuning) -> list[Flowable]:
    """Per drive: the answer and the settings to enter."""
    header = [["Drive", HeaderText("t_a [s]", right=True), "Recommended jerk time",
               HeaderText("Largest factor", right=True), "Governing configuration",
               "Settings to enter"]]
    rows = []
    styles: dict[int, list[tuple]] = {}
    for i, d in enumerate(tuning.drives):
        if d.feasible:
            answer = (f"t_j = {d.jerk_time_s:g} s (feasible: "
                      f"{_intervals(d.feasible_jerk_times_s)})")
            settings = settings_text(d.jerk_time_s)  # type: ignore[arg-type]
            value = factor(d.governing_factor)
        else:
            answer = "no t_j reaches the target" + (
                f"; the smallest largest factor is at t_j = {d.governing_jerk_time_s:g} s"
                if d.governing_jerk_time_s is not None else "")
            value = factor(d.governing_factor)
            if d.needed is not None:
                n = d.needed
                settings = (f"at t_a = {n.acceleration_time_s:g} s: acceleration_rad_s2 = "
                            f"{n.acceleration_rad_s2:.6g}, {settings_text(n.jerk_time_s)} "
                            f"(largest factor {factor(n.governing_factor)}*, "
                            f"{n.governing_configuration})")
                if d.acceleration_search is not None \
                        and d.acceleration_search.minimality == "assumed":
                    settings += ("; shortest only on the ASSUMPTION that feasibility is "
                                 "monotone in t_a (notes)")
            elif d.searched_up_to_s is not None:
                settings = f"none: no t_a up to {d.searched_up_to_s:g} s reaches the target"
            else:
                settings = "none"
            styles[i] = [("TEXTCOLOR", (3, 0), (3, 0), FAIL)]
        rows.append([Paragraph(xml(d.drive.name), CELL), number(d.acceleration_time_s),
                     Paragraph(xml(answer), CELL), value,
                     Paragraph(xml(d.governing_configuration or "–"), CELL),
                     Paragraph(xml(settings), CELL)])
    widths = [30 * mm, 12 * mm, 38 * mm, 15 * mm, 30 * mm]
    widths.append(FRAME_WIDTH - sum(widths))
    out: list[Flowable] = [Paragraph("1 Settings to enter", H1)]
    out += data_table(header, rows, widths, numeric_from=None,
                      extra_style=[("ALIGN", (1, 0), (1, -1), "RIGHT"),
                                   ("ALIGN", (3, 0), (3, -1), "RIGHT")],
                      row_style=lambda i, _row: styles.get(i, ()))
    out.append(Paragraph(
        "Largest factor: the largest governing factor over every configuration and coast "
        "time at the recommended t_j, or, where no t_j is feasible, the smallest such "
        "value over the jerk times. Enter the settings in the drive's row of the crane "
        "definition (JSON drives[…] or the Drives sheet) and in the frequency converter.",
        NOTE))
    if any(d.needed is not None for d in tuning.drives):
        out.append(Paragraph(
            "* Where no t_j is feasible at the drive's own acceleration time, the shortest "
            "acceleration time t_a on a 0.1 s grid at the drive's speed for which some t_j "
            "is: there the factors are measured against the static calculation's "
            f"rigid-body loads of the drive as stated (basis {tuning.static_basis}), so that "
            "the gentler ramp counts as the real reduction it is.", NOTE))
    return out


def _intervals(intervals: tuple[tuple[float, float], ...]) -> str:
    return ", ".join(f"{a:g} s" if a == b else f"{a:g}…{b:g} s" for a, b in intervals) \
        or "none"


def _searched(tuning: Tuning) -> str:
    return {"continuous": "coast times searched continuously",
            "discrete": "the listed coast times"}.get(
        tuning.coast_time_search, "no coast time: the method honours none")


def _check(tuning: Tuning) -> list[Flowable]:
    out: list[Flowable] = [Paragraph("2 Check of the answer", H1)]
    check = tuning.check
    if check is None:
        out.append(Paragraph("No drive has settings to check.", BODY))
        return out
    verdict = "passed" if check.passed else "FAILED"
    out.append(Paragraph(xml(
        f"The method {tuning.method} was run again with the recommended settings through "
        f"the path of loadcheck run (profile, jerk_time_s and, where needed, the longer "
        f"acceleration time entered in the drives; {_searched(tuning)}). "
        f"Check {verdict}: every governing factor of every case is "
        f"{'at most' if check.passed else 'NOT always at most'} the target "
        f"{tuning.target:.3f}."), BODY))
    header = [["Drive", HeaderText("t_a [s]", right=True), HeaderText("t_j [s]", right=True),
               HeaderText("Largest factor", right=True), "Governing configuration",
               "Result"]]
    rows = []
    for c in check.drives:
        rows.append([Paragraph(xml(c.drive), CELL), number(c.acceleration_time_s),
                     f"{c.jerk_time_s:g}", factor(c.governing_factor),
                     Paragraph(xml(c.governing_configuration or "–"), CELL),
                     "≤ target" if c.passed else "above the target"])
    widths = [40 * mm, 14 * mm, 14 * mm, 18 * mm]
    widths += [FRAME_WIDTH - sum(widths) - 26 * mm, 26 * mm]

    def style(i: int, _row: object) -> list[tuple]:
        colour = PASS if check.drives[i].passed else FAIL
        return [("TEXTCOLOR", (5, 0), (5, 0), colour)]

    out += data_table(header, rows, widths, extra_style=[
        ("ALIGN", (1, 0), (3, -1), "RIGHT")], row_style=style)
    return out


def _notes(tuning: Tuning) -> list[Flowable]:
    out: list[Flowable] = [Paragraph("3 Basis", H1)]
    for note in tuning.notes:
        out.append(Paragraph(xml(note), BULLET, bulletText="•"))
    out.append(Paragraph(xml(
        "The dynamic factor is not monotone in t_j: a longer ramp smooths each change of "
        "acceleration (one-mass peak factor 1 + |sin(ω t_j/2)|/(ω t_j/2)) but raises the "
        "plateau of the acceleration to ω/(t_a − t_j), twice the mean at t_j = t_a/2. "
        "Hence the feasible jerk times form intervals."), BULLET, bulletText="•"))
    problems = tuning.problems
    for problem in problems[:PROBLEMS_SHOWN]:
        out.append(Paragraph(xml(f"Problem: {problem}"), BULLET, bulletText="•"))
    if len(problems) > PROBLEMS_SHOWN:
        out.append(Paragraph(xml(f"… and {len(problems) - PROBLEMS_SHOWN} more problems "
                                 "(all of them in the JSON)."), BULLET, bulletText="•"))
    return out


def _configurations(tuning: Tuning) -> list[Flowable]:
    """C1 … Cn: the configurations the curve tables name by number."""
    out: list[Flowable] = [CondPageBreak(40 * mm), Paragraph("4 Configurations", H1)]
    rows = [[f"C{k}", Paragraph(xml(name), CELL)]
            for k, name in enumerate(tuning.configuration_names, 1)]
    out += data_table([["No.", "Configuration"]], rows, [14 * mm, FRAME_WIDTH - 14 * mm])
    return out


def _drive_section(tuning: Tuning, n: int, d: DriveTuning) -> list[Flowable]:
    drive = d.drive
    out: list[Flowable] = [CondPageBreak(120 * mm), Paragraph(xml(
        f"{4 + n} Drive {drive.name}"), H1)]
    out.append(Paragraph(xml(
        f"ω = {drive.speed_rad_s:.6g} rad/s, ω̇ = {drive.acceleration_rad_s2:.6g} rad/s², "
        f"t_a = ω/ω̇ = {d.acceleration_time_s:.4g} s; {len(d.curve)} jerk times"
        + ("" if all(p.exact for p in d.curve) else
           f", {sum(p.exact for p in d.curve)} of them computed exactly, the others lower "
           "bounds (≥)") + "."), BODY))
    if d.feasible:
        summary = (f"Feasible t_j: {_intervals(d.feasible_jerk_times_s)}. Recommended: t_j = "
                   f"{d.jerk_time_s:g} s, largest factor {factor(d.governing_factor)} "
                   f"({d.governing_configuration}). Enter: "
                   f"{settings_text(d.jerk_time_s)}.")  # type: ignore[arg-type]
    else:
        summary = "No t_j keeps every governing factor within the target."
        if d.governing_factor is not None:
            summary += (f" The smallest largest factor is {factor(d.governing_factor)} at t_j "
                        f"= {d.governing_jerk_time_s:g} s ({d.governing_configuration}).")
        if d.needed is not None:
            k = d.needed
            summary += (f" The shortest acceleration time that reaches it is t_a = "
                        f"{k.acceleration_time_s:g} s (ω̇ = {k.acceleration_rad_s2:.6g} "
                        f"rad/s²), feasible t_j there {_intervals(k.feasible_jerk_times_s)}, "
                        f"recommended t_j = {k.jerk_time_s:g} s with largest factor "
                        f"{factor(k.governing_factor)} against the static calculation's "
                        f"rigid-body loads of the drive as stated (basis "
                        f"{tuning.static_basis}). Enter: acceleration_rad_s2 = "
                        f"{k.acceleration_rad_s2:.6g}, {settings_text(k.jerk_time_s)}.")
        elif d.searched_up_to_s is not None:
            summary += (f" No acceleration time up to {d.searched_up_to_s:g} s reaches it "
                        "either.")
    out.append(Paragraph(xml(summary), BODY))
    out += _curve_figure(tuning, d)
    out += _curve_table(tuning, d)
    return out


EXACT_STYLE = LineStyle(line_style(0).colour, None, "FilledCircle")
"""The points of a bounded curve computed exactly: filled."""
BOUND_STYLE = LineStyle(GREY, None, "Circle")
"""… and its lower bounds: hollow, grey (told apart in greyscale by the fill)."""


def _curve_figure(tuning: Tuning, d: DriveTuning) -> list[Flowable]:
    """The tuning curve: a line where every point is exact; where some are lower bounds
    (`loadcheck.tuning.CurvePoint.exact`), the exact points filled and the bounds hollow,
    none joined."""
    points = [p for p in d.curve if p.governing_factor is not None]
    half = JERK_STEP_S / 2
    bounded = any(not p.exact for p in points)
    groups = [("exact: the largest governing factor over the range", EXACT_STYLE,
               [p for p in points if p.exact]),
              ("lower bound (≥): the exact value is at least this", BOUND_STYLE,
               [p for p in points if not p.exact])] if bounded else [
        ("largest governing factor over the range", line_style(0), points)]
    groups = [g for g in groups if g[2]]
    caption = (f"The largest governing factor ({', '.join(_factor_names(d))}) over every "
               "configuration and coast time against the jerk time; dashed: the target; "
               f"shaded: the feasible intervals (± {half:g} s around their grid values).")
    if bounded:
        caption += (" Filled: computed exactly (every configuration); hollow: a lower bound "
                    "(the largest factor of the configurations computed at that t_j), enough "
                    "to prove it infeasible and, where no t_j is feasible, not the smallest "
                    "largest factor; loadcheck tune --exact-curve computes every point.")
    figure = Figure(
        title=f"Tuning curve, {d.drive.name}",
        x_label="jerk time t_j", x_unit="s", y_label="largest governing factor", y_unit="1",
        series=[Series(label=label, x=[p.jerk_time_s for p in group],
                       y=[p.governing_factor for p in group])  # type: ignore[misc]
                for label, _, group in groups],
        spans=[Span(label=f"feasible t_j {a:g}…{b:g} s" if a != b else f"feasible t_j {a:g} s",
                    x_start=max(a - half, 0.0), x_end=b + half)
               for a, b in d.feasible_jerk_times_s],
        caption=caption,
    )
    return figure_block(figure, reference_lines=[ReferenceLine("target", tuning.target)],
                        styles=[style for _, style, _ in groups], points_only=bounded)


def _factor_names(d: DriveTuning) -> list[str]:
    return list(dict.fromkeys(p.governing_factor_name for p in d.curve
                              if p.governing_factor_name is not None)) or ["–"]


def _curve_table(tuning: Tuning, d: DriveTuning) -> list[Flowable]:
    number_of = {name: k for k, name in enumerate(tuning.configuration_names, 1)}
    cells = []
    for p in d.curve:
        config = "–" if p.governing_configuration is None \
            else f"C{number_of[p.governing_configuration]}"
        value = factor(p.governing_factor) if p.exact or p.governing_factor is None \
            else f"≥ {factor(p.governing_factor)}"
        cells.append((f"{p.jerk_time_s:.2f}", value, config, p.feasible))
    per_group = -(-len(cells) // CURVE_GROUPS)
    header: list = []
    for _ in range(CURVE_GROUPS):
        header += [HeaderText("t_j [s]", right=True), HeaderText("factor", right=True),
                   "config."]
    rows = []
    feasible_cells: list[tuple[int, int]] = []
    for r in range(per_group):
        row: list = []
        for g in range(CURVE_GROUPS):
            k = g * per_group + r
            if k < len(cells):
                t_j, value, config, ok = cells[k]
                row += [t_j, value, config]
                if ok:
                    feasible_cells.append((r, g))
            else:
                row += ["", "", ""]
        rows.append(row)
    width = FRAME_WIDTH / CURVE_GROUPS
    widths = [width * 0.3, width * 0.3, width * 0.4] * CURVE_GROUPS
    extra = []
    for g in range(CURVE_GROUPS):
        extra += [("ALIGN", (3 * g, 0), (3 * g + 1, -1), "RIGHT"),
                  ("LINEBEFORE", (3 * g, 0), (3 * g, -1), 0.6 if g else 0, RULE)]
    by_row: dict[int, list[int]] = {}
    for r, g in feasible_cells:
        by_row.setdefault(r, []).append(g)

    def style(i: int, _row: object) -> list[tuple]:
        return [command for g in by_row.get(i, ())
                for command in (("BACKGROUND", (3 * g, 0), (3 * g + 2, 0),
                                 colors.HexColor("#E2F2DF")),
                                ("TEXTCOLOR", (3 * g + 1, 0), (3 * g + 1, 0), PASS))]

    out: list[Flowable] = data_table([header], rows, widths, extra_style=extra,
                                     row_style=style)
    bounds = ("; ≥: a lower bound, the largest factor of the configurations computed at "
              "that t_j, and config. the one that gives it (not every configuration was "
              "computed there: the bound is already above the target and, for a drive with "
              "no feasible t_j, above the smallest largest factor or equal to it at a "
              "longer t_j)"
              if any(not p.exact for p in d.curve) else "")
    out.append(Paragraph(xml(
        "factor: the largest governing factor over the range at that t_j; config.: the "
        "configuration where it occurs (numbers as in section 4); shaded: feasible "
        f"(at most {tuning.target:.3f}){bounds}."), NOTE))
    return out


# --------------------------------------------------------------------------- document


