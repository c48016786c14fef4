"""Design load cases: what the static calculation takes over.

First the governing loads of the binding method (or, without one, of each method): per
quantity — every mass item's factored tangential and radial force, the hoist load's, the
slewing torque, the jib-root and counter-jib-root lateral moments, the suspension-point
deflection — the largest value over all cases and the case producing it (configuration,
drive, t_B, time), ties named (`MethodResults.load_effects`). "Governing case" is the case
of the largest load of a quantity; factors are the means. Then the simultaneous load set
of each governing case: both factors of that one instant, signs kept, no floor at 1 (what
a load combination takes).

Then, under a binding method, each governing case in full (the quantities it governs, then
the table below), and the other configurations listed one line each at their governing
drive setting. Without a binding method (or with more governing cases than the report's
design-case limit): per configuration the governing drive setting (the case of its largest
design slewing torque; without a binding method, the envelope of all methods). The table,
for every mass item and the hoist load: the rigid-body tangential force, the design
tangential force while accelerating (+) and while braking (the opposite sign), the
largest design tangential force over every drive setting (the envelope), and the radial
(centrifugal) force at full speed; then the rigid and design slewing torque beside the
drive's torque limit. Every number is a record's own (`Force.rigid_body_n`,
`Force.design_n`, the torques); the report adds only the sign of braking.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from reportlab.graphics.shapes import Circle, Drawing, Line, Polygon, String
from reportlab.lib import colors
from reportlab.lib.units import mm
from reportlab.platypus import CondPageBreak, Flowable, Paragraph, Spacer

from loadcheck.report import fonts
from loadcheck.report.charts import Plot
from loadcheck.report.formatting import MINUS, factor, number, quantity, symbol, xml
from loadcheck.report.options import ReportOptions
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import cell, head, note, section_heading
from loadcheck.report.sections.inputs import input_value
from loadcheck.report.styles import BODY, FAIL, FRAME_WIDTH, GREY
from loadcheck.report.tables import data_table
from loadcheck.report.view import MethodView, ReportView, failed_checks, governing_value
from loadcheck.results import CaseResult, Force, LoadEffect

INERTIA = "inertia"
CENTRIFUGAL = "centrifugal"


def design_loads_section(view: ReportView, options: ReportOptions,
                         section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    binding = view.binding
    methods = [binding] if binding is not None else [g.first for g in view.applied_groups]
    if binding is not None:
        out.append(Paragraph(
            f"From the binding method <b>{xml(binding.id)}</b>: its governing loads, then "
            "every mass item's forces in each governing case, then the other configurations "
            "at their governing drive setting (largest design slewing torque).", BODY))
    else:
        out.append(Paragraph(
            "<b>No method is binding</b>: each method's governing loads, then per "
            "configuration the case with the largest design slewing torque of all methods "
            "(the envelope), with its method. Informative until a binding method is named.",
            BODY))
    for method in methods:
        out += _governing_loads(view, method)
    out += _sign_sketch()
    limit = view.crane.design.drive_torque_limit_nm
    limit_text = (f"the drive's torque limit is {input_value(limit / 1e3)} kN·m "
                  "(from the design data)" if limit is not None
                  else "the design data give no drive torque limit")
    out.append(note(
        "F_t: tangential force, + in the slewing direction of the jib side while "
        "accelerating, the opposite sign while braking (r < 0: the opposite sign). F_r: "
        "radial (centrifugal) force at full speed, + away from the axis towards the jib head. "
        "rig: rigid body; des: with the dynamic factor (factor × rigid-body force, as the "
        "results give it). "
        "max |F_t,des|: the envelope over every drive setting, and where (D). T_rig, T_des "
        f"[kN·m]: rigid-body slewing torque and with the dynamic factors; {limit_text}. "
        "Characteristic values: no partial safety factors."))
    listed = view.configurations
    if view.has_range:
        governing_range = view.range_governing(with_worst=False)
        listed = [*view.explicit, *governing_range]
        out.append(note(
            f"The working range's {len(view.generated)} generated configurations: listed "
            f"are only the {len(governing_range)} that govern a load or a drive setting under "
            + ("the binding method" if binding is not None else "any method")
            + (f", after the {len(view.explicit)} explicit configurations" if view.explicit
               else "") + "; every generated case is in the JSON summary and in the "
            "appendix (when printed)."))
    governing = [(c, _governing(view, methods, c.name)) for c in listed]
    cases = _governing_cases(binding) if binding is not None else []
    if cases and len(cases) <= options.design_case_limit:
        # the governing cases in full, every other listed configuration in one line
        for i, quantities in cases:
            out += _case_block(view, binding, i, quantities)
        # a configuration's line stays unless its governing drive's case is printed above
        shown = {(view.configuration_of(i).name, view.drives[view.case_drive[i]].name)
                 for i, _ in cases}
        rest = [(c, pick) for c, pick in governing
                if pick is None or (pick[1].configuration, pick[1].drive) not in shown]
        if rest:
            out += _compact(view, rest, show_method=False, lead=(
                "The other configurations listed, one line each, at their governing drive "
                "setting (largest design slewing torque); every mass item's forces are in "
                "the appendix (when printed) and in the JSON summary."))
        return out
    if len(listed) <= options.design_case_limit:
        for configuration, pick in governing:
            out += _configuration_block(view, configuration.name, pick,
                                        show_method=binding is None)
    else:
        out += _compact(view, governing, show_method=binding is None, lead=(
            f"{len(governing)} configurations are more than {options.design_case_limit}: "
            "one line per configuration, with the hoist load's forces; every mass item's "
            "forces are in the appendix (when printed) and in the JSON summary."))
    return out


def _governing_cases(method: MethodView) -> list[tuple[int, list[LoadEffect]]]:
    """The method's governing cases (of its load effects), each with the load effects
    whose largest load it produces, in case order."""
    by_case: dict[int, list[LoadEffect]] = {}
    for effect in method.columns.load_effects:
        by_case.setdefault(effect.case, []).append(effect)
    return sorted(by_case.items())


def _governed(effect: LoadEffect) -> str:
    """'slewing-ring torque −736.2 kN·m (t_B 19.94 s, t 28.92 s; 1 of 6 tied)'."""
    unit = {"N": "kN", "N·m": "kN·m"}.get(effect.unit, effect.unit)
    value = (quantity(effect.value, effect.unit) if effect.unit in ("N", "N·m")
             else number(effect.value))
    when = [f"t_B {number(effect.coast_time_s)} s"] if effect.coast_time_s is not None else []
    when += [f"t {number(effect.time_s)} s"] if effect.time_s is not None else []
    tied = [f"1 of {effect.tie_count} tied"] if effect.tie_count > 1 else []
    details = "; ".join(filter(None, [", ".join(when), *tied]))
    return f"{effect.quantity} {value} {unit}" + (f" ({details})" if details else "")


def _case_block(view: ReportView, method: MethodView, index: int,
                effects: list[LoadEffect]) -> list[Flowable]:
    """One governing case in full: each quantity it governs with its value and when, its
    factors and torques, then every mass item's forces (`_force_table`)."""
    result = method.record(index)
    configuration = view.configuration_of(index)
    out: list[Flowable] = [CondPageBreak(38 * mm), Spacer(1, 1.5 * mm)]
    factors = ", ".join(f"{xml(symbol(k))} = {factor(result.factors[k].value)}"
                        for k in result.governing_factors if k in result.factors)
    text = (f"<b>{view.code_of(index)} {xml(configuration.name)}</b> — governs "
            f"{xml('; '.join(_governed(e) for e in effects))}. {factors}; "
            f"{_torque_text(result)}.")
    strength = [v.check for v in result.verdicts if v.status == "fail" and v.kind == "strength"]
    if strength:
        text += (f" <font color='#B00020'>{len(strength)} strength "
                 f"check{'s' if len(strength) > 1 else ''} fail.</font>")
    if any(v.status == "fail" and v.kind == "validity" for v in result.verdicts):
        text += " The drive cannot impose this motion (drive torque above its limit)."
    out.append(Paragraph(text, BODY))
    out += _force_table(view, method, result)
    return out


def _governing_loads(view: ReportView, method: MethodView) -> list[Flowable]:
    """The method's governing loads by quantity, then the simultaneous set of each
    governing case."""
    effects = method.columns.load_effects
    if not effects:
        return []
    out: list[Flowable] = [Paragraph(
        f"<b>Governing loads of {xml(method.id)}</b>: per quantity the largest factored "
        "load over all cases and the case that produces it; tied cases are named.", BODY)]
    header = [[head("quantity"), head("largest", True), head("case"), head("t_B [s]", True),
               head("t [s]", True), head("tied")]]
    rows = []
    for e in effects:
        unit = e.unit
        shown = quantity(e.value, unit) if unit != "m" else number(e.value)
        label = {"N": "kN", "N·m": "kN·m", "m": "m"}.get(unit, unit)
        tied = ("–" if e.tie_count == 1 else
                f"{e.tie_count} cases: " + ", ".join(view.code_of(i) for i in e.tied_cases[:2])
                + (" …" if e.tie_count > 2 else ""))  # one line; all of them in the JSON
        rows.append([cell(f"{e.quantity} [{label}]", 62 * mm), shown,
                     view.code_of(e.case),
                     number(e.coast_time_s), number(e.time_s), cell(tied, 50 * mm)])
    out += data_table(header, rows, [62 * mm, 20 * mm, 16 * mm, 14 * mm, 14 * mm, 50 * mm],
                      numeric_from=None, extra_style=[("ALIGN", (1, 0), (1, -1), "RIGHT"),
                                                      ("ALIGN", (3, 0), (4, -1), "RIGHT")])
    out += _simultaneous_sets(view, method, sorted({e.case for e in effects}))
    return out


def _simultaneous_sets(view: ReportView, method: MethodView,
                       cases: list[int]) -> list[Flowable]:
    """Per governing case: the structure's and the hoist load's factors of one instant
    (role ``load_inertia_simultaneous``), signs kept, and the tangential forces they give."""
    results = method.columns
    roles = results.roles
    s_name = roles["structure_inertia"]
    p_name = roles.get("load_inertia_simultaneous", roles["load_inertia"])
    values = results.table.values
    rigid = view.summary.rigid_body
    header = [[head("case"), head(symbol(s_name), True), head(symbol(p_name), True),
               head("structure ΣF_t [kN]", True), head("hoist load F_t [kN]", True),
               head("slewing torque [kN·m]", True)]]
    rows = []
    inertia = rigid.quantities.values["structure_inertia_kg_m2"]
    load_inertia = rigid.quantities.values["load_inertia_kg_m2"]
    a_max = rigid.quantities.values["slewing_acceleration_max_rad_s2"]
    for i in cases:
        phi_s, phi_p = values[s_name][i], values[p_name][i]
        if phi_s is None or phi_p is None:
            continue
        forces = rigid.inertia_n[i]
        structure = phi_s * sum(forces[:-1])
        load = phi_p * forces[-1]
        torque = a_max[i] * (phi_s * inertia[i] + phi_p * load_inertia[i])
        rows.append([view.code_of(i), factor(phi_s), factor(phi_p),
                     quantity(structure, "N"), quantity(load, "N"), quantity(torque, "N·m")])
    if not rows:
        return []
    out: list[Flowable] = [Paragraph(
        "<b>Simultaneous load sets</b> of the governing cases: the factors of one instant "
        f"({xml(symbol(s_name))} on the structure, {xml(symbol(p_name))} on the hoist load, "
        "signs kept, no floor at 1), as a load combination takes them. Slewing torque: "
        f"the set's torque about the slewing axis, a_max·({xml(symbol(s_name))}·J_s + "
        f"{xml(symbol(p_name))}·m1·r²), with a_max the drive's largest angular acceleration, "
        "J_s = Σ m_i·r_i² + J_drive the slewing part's inertia without the hoist load, and "
        "m1·r² the hoist load's.", BODY)]
    out += data_table(header, rows, [20 * mm, 22 * mm, 22 * mm, 34 * mm, 34 * mm, 30 * mm],
                      numeric_from=1)
    return out


def _governing(view: ReportView, methods: Sequence[MethodView],
               configuration: str) -> tuple[MethodView, CaseResult] | None:
    best: tuple[MethodView, int] | None = None
    best_value = float("-inf")
    cases = view.cases_of(view.configurations_by_name[configuration].index)
    for method in methods:
        torque = method.columns.table.values["slewing_torque_design_nm"]
        for i in cases:
            value = torque[i]
            if method.columns.status[i] == "ok" and value is not None and \
                    abs(value) > best_value:
                best, best_value = (method, i), abs(value)
    return (best[0], best[0].record(best[1])) if best is not None else None


def _torque_text(result: CaseResult) -> str:
    parts = []
    for label, record in (("T_rig", result.slewing_torque_rigid_nm),
                          ("T_des", result.slewing_torque_design_nm)):
        if record is not None:
            parts.append(f"{label} = {quantity(record.value, record.unit)} kN·m")
    return ", ".join(parts) or "no slewing torque given"


def _configuration_block(view: ReportView, name: str,
                         pick: tuple[MethodView, CaseResult] | None,
                         show_method: bool) -> list[Flowable]:
    code = view.config_code[name]
    out: list[Flowable] = [CondPageBreak(38 * mm), Spacer(1, 1.5 * mm)]
    if pick is None:
        out.append(Paragraph(f"<b>{code} {xml(name)}</b>: no result with a governing "
                             "factor.", BODY))
        return out
    method, result = pick
    drive = view.drive_by_name[result.drive]
    factors = ", ".join(f"{xml(symbol(k))} = {factor(result.factors[k].value)}"
                        for k in result.governing_factors if k in result.factors)
    failed = failed_checks(result)
    text = (f"<b>{code} {xml(name)}</b> — governing drive {view.drive_code[drive.name]}"
            + (f", method {xml(method.id)}" if show_method else "")
            + f"; {factors}; {_torque_text(result)}.")
    if failed:
        text += (f" <font color='#B00020'>{len(failed)} check{'s' if len(failed) > 1 else ''} "
                 "fail.</font>")
    out.append(Paragraph(text, BODY))
    out += _force_table(view, method, result)
    return out


def _force_table(view: ReportView, method: MethodView, result: CaseResult) -> list[Flowable]:
    configuration = view.configurations_by_name[result.configuration]
    radius = {item.name: item.radius_at(configuration.radius_m)
              for item in view.crane.masses.items}
    tangential = [f for f in result.forces if f.kind == INERTIA]
    radial = {f.item: f for f in result.forces if f.kind == CENTRIFUGAL}
    envelope = _envelope(view, method, result.configuration)
    header = [[head("item"), head("r [m]", True), head("factor"), head("", True),
               head("F_t,rig [kN]", True), head("F_t,des accel. [kN]", True),
               head("F_t,des braking [kN]", True), head("max |F_t,des| [kN]", True),
               head("F_r [kN]", True)]]
    rows: list[list[Any]] = []
    for force in tangential:
        r = radius.get(force.item, configuration.radius_m)
        env = envelope.get(force.item)
        rows.append([
            cell(force.item, 44 * mm), input_value(r),
            cell(symbol(force.factor_name), 20 * mm), factor(force.factor),
            quantity(force.rigid_body_n, "N"), quantity(force.design_n, "N"),
            _braking(force), f"{quantity(env[0], 'N')} {env[1]}" if env else "–",
            quantity(radial[force.item].design_n, "N") if force.item in radial else "–"])
    widths = [44 * mm, 11 * mm, 20 * mm, 12 * mm, 17 * mm, 18 * mm, 18 * mm, 22 * mm, 15 * mm]
    spans = [("SPAN", (2, 0), (3, 0))]
    return data_table(header, rows, widths, numeric_from=4,
                      extra_style=[*spans, ("ALIGN", (1, 0), (1, -1), "RIGHT"),
                                   ("ALIGN", (3, 0), (3, -1), "RIGHT")])


def _braking(force: Force) -> str:
    value = -force.design_n
    text = quantity(value, "N")
    return text if text.lstrip(MINUS).strip("0.") else text.lstrip(MINUS)


def _envelope(view: ReportView, method: MethodView,
              configuration: str) -> dict[str, tuple[float, str]]:
    """Per item, the largest |design tangential force| over the drive settings, and where."""
    out: dict[str, tuple[float, str]] = {}
    for drive in view.drives:
        result = method.by_case.get((configuration, drive.name))
        if result is None or result.status != "ok":
            continue
        for force in result.forces:
            if force.kind != INERTIA:
                continue
            value = abs(force.design_n)
            if force.item not in out or value > out[force.item][0]:
                out[force.item] = (value, view.drive_code[drive.name])
    return out


def _compact(view: ReportView, governing: list, show_method: bool,
             lead: str) -> list[Flowable]:
    """One line per configuration at its governing drive setting (``governing``: pairs of
    the configuration and its pick), after the note ``lead``."""
    out: list[Flowable] = [note(lead, keep=True)]
    header = [[head("no."), head("configuration"), head("drive")]
              + ([head("method")] if show_method else [])
              + [head("largest factor", True), head("hoist load F_t,des", True), "",
                 head("hoist load F_r", True), head("T_rig", True), head("T_des", True),
                 head("failed checks", True)],
              ["", "", ""] + ([""] if show_method else [])
              + [head("–", True), head("acc. kN", True), head("braking kN", True),
                 head("kN", True), head("kN·m", True), head("kN·m", True), ""]]
    rows = []
    styles: dict[int, list[tuple[Any, ...]]] = {}
    for n, (configuration, pick) in enumerate(governing):
        code = view.config_code[configuration.name]
        if pick is None:
            rows.append([code, cell(configuration.name, 50 * mm), "–"]
                        + (["–"] if show_method else []) + ["–"] * 7)
            continue
        method, result = pick
        load = next((f for f in result.forces if f.kind == INERTIA
                     and f.item not in {i.name for i in view.crane.masses.items}), None)
        load_r = next((f for f in result.forces if f.kind == CENTRIFUGAL
                       and f.item not in {i.name for i in view.crane.masses.items}), None)
        failed = failed_checks(result)
        if failed:
            styles[n] = [("TEXTCOLOR", (-1, 0), (-1, 0), FAIL)]
        rows.append([code, cell(configuration.name, 50 * mm), view.drive_code[result.drive]]
                    + ([cell(method.id, 24 * mm)] if show_method else [])
                    + [factor(governing_value(result)),
                       quantity(load.design_n, "N") if load else "–",
                       _braking(load) if load else "–",
                       quantity(load_r.design_n, "N") if load_r else "–",
                       quantity(result.slewing_torque_rigid_nm.value, "N·m")
                       if result.slewing_torque_rigid_nm else "–",
                       quantity(result.slewing_torque_design_nm.value, "N·m")
                       if result.slewing_torque_design_nm else "–",
                       str(len(failed)) if failed else ""])
    fixed = [12 * mm, 50 * mm, 12 * mm] + ([24 * mm] if show_method else [])
    rest = (FRAME_WIDTH - sum(fixed)) / 7
    first = len(fixed)
    spans = [("SPAN", (c, 0), (c, 1)) for c in range(first)]
    spans += [("SPAN", (first + 1, 0), (first + 2, 0))]
    spans += [("SPAN", (c, 0), (c, 1)) for c in (first, first + 3, first + 4, first + 5,
                                                 first + 6)]
    out += data_table(header, rows, [*fixed, *([rest] * 7)], numeric_from=len(fixed),
                      extra_style=spans, row_style=lambda i, _r: styles.get(i, []))
    return out


def _sign_sketch() -> list[Flowable]:
    """Plan view: the jib along +x, the slewing direction (+y at the jib side), the signs."""
    fonts.register_fonts()
    width, height = FRAME_WIDTH, 34 * mm
    d = Drawing(width, height)
    axis_x, axis_y = 62 * mm, 15 * mm
    jib_end, counter_end = axis_x + 70 * mm, axis_x - 36 * mm
    size = 7.5

    def text(x: float, y: float, label: str, anchor: str = "start") -> None:
        d.add(String(x, y, label, fontName=fonts.REGULAR, fontSize=size, textAnchor=anchor))

    def arrow(x0: float, y0: float, x1: float, y1: float, dashed: bool = False) -> None:
        d.add(Line(x0, y0, x1, y1, strokeWidth=1.1,
                   strokeDashArray=[3, 2] if dashed else None))
        ux, uy = (x1 - x0), (y1 - y0)
        length = (ux * ux + uy * uy) ** 0.5
        ux, uy = ux / length, uy / length
        head = 2.2 * mm
        d.add(Polygon([x1, y1,
                       x1 - head * ux + head * 0.4 * uy, y1 - head * uy - head * 0.4 * ux,
                       x1 - head * ux - head * 0.4 * uy, y1 - head * uy + head * 0.4 * ux],
                      fillColor=colors.black, strokeColor=colors.black, strokeWidth=0.3))

    d.add(Line(counter_end, axis_y, jib_end, axis_y, strokeWidth=2.4, strokeColor=GREY))
    d.add(Circle(axis_x, axis_y, 2.2 * mm, fillColor=colors.white, strokeColor=colors.black,
                 strokeWidth=0.8))
    d.add(Line(axis_x - 1.2 * mm, axis_y, axis_x + 1.2 * mm, axis_y, strokeWidth=0.6))
    d.add(Line(axis_x, axis_y - 1.2 * mm, axis_x, axis_y + 1.2 * mm, strokeWidth=0.6))
    text(axis_x, axis_y - 7 * mm, "slewing axis", "middle")
    text((axis_x + jib_end) / 2, axis_y - 5 * mm, "jib, r > 0", "middle")
    text((axis_x + counter_end) / 2, axis_y - 5 * mm, "counter-jib, r < 0", "middle")
    arrow(jib_end, axis_y, jib_end, axis_y + 13 * mm)
    text(jib_end + 2 * mm, axis_y + 11 * mm, "+F_t: slewing direction, accelerating")
    arrow(jib_end, axis_y, jib_end, axis_y - 11 * mm, dashed=True)
    text(jib_end + 2 * mm, axis_y - 10 * mm, "braking: the opposite sign")
    arrow(jib_end, axis_y, jib_end + 13 * mm, axis_y)
    text(jib_end + 15 * mm, axis_y - 1 * mm, "+F_r")
    arrow(counter_end, axis_y, counter_end, axis_y + 13 * mm)
    text(counter_end + 2 * mm, axis_y + 11 * mm, "+F_t (a mass here: F_t < 0)")
    arrow(counter_end, axis_y, counter_end - 13 * mm, axis_y)
    text(counter_end - 13 * mm, axis_y + 2 * mm, "F_r < 0")
    text(0, height - size, "Plan view, signs of the forces:")
    return [Plot(d)]
