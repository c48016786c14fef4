"""Why these factors: a paragraph for the verdict, written from the run.

What made the binding method's governing factor what it is — the drive's acceleration
profile and its jumps, the damping, the coast times searched and the worst one, whether
the peak came in the free vibration after the stop, the governing configuration's rope
length — and what would lower it. Also the search limits (t_B range, time window) and,
for a binding method that is not a standard, the basis on which it is admissible.

The coast time and the time of the peak are read from the governing record's quantities
``coast_time_s`` and ``t_max_s`` when the method reports them (the paper's t_B and
t_max); a method without them simply gets a shorter paragraph.
"""

from __future__ import annotations

from typing import Any

from reportlab.platypus import Flowable, Paragraph

from loadcheck.report.formatting import factor, number, symbol, xml
from loadcheck.report.sections.inputs import input_value
from loadcheck.report.styles import BODY
from loadcheck.report.view import MethodView, ReportView, governing_factor

JUMPS = {"rectangular": 4}
"""Steps of the angular acceleration in one cycle of a profile (start and end of the
acceleration and of the deceleration); a jerk-limited profile has ramps instead."""


def search_limits(view: ReportView) -> str:
    """The t_B range searched and the time window, as a sentence."""
    analysis = view.crane.analysis
    times = sorted(analysis.coast_times_s)
    how = ("every t_B between them" if analysis.coast_time_search == "continuous"
           else f"the {len(times)} listed values only")
    return (f"Searched: t_B from {times[0]:g} to {times[-1]:g} s ({how}), time window "
            f"{number(analysis.duration_s)} s (longer where the cycle needs it).")


def why_paragraph(view: ReportView, method: MethodView, then: str = "") -> list[Flowable]:
    """Why the binding method's governing factor is as large as it is, from the run
    (`then`: a sentence to close the paragraph with, e.g. the search limits)."""
    index = method.largest_factor_index()
    if index is None:
        return []
    record = method.record(index)
    pair = governing_factor(record)
    if pair is None:
        return []
    key, value = pair
    column = next((c for c in method.columns.table.columns if c.name == key), None)
    if column is not None and column.checked_against_licensed_text is not None:
        # a value the standard prescribes: nothing in the crane's dynamics made it
        return [Paragraph(
            f"<b>Why these factors.</b> The binding method's governing factor "
            f"{xml(symbol(key))} = {factor(value.value)} is a value its standard prescribes "
            "(see the values not checked against the licensed text), not computed from "
            "this crane's dynamics: no drive profile, damping or rope length moves it."
            + (" " + xml(then) if then else ""), BODY)]
    drive = view.drive_by_name[record.drive]
    configuration = view.configurations_by_name[record.configuration]
    analysis = view.crane.analysis
    t_a = drive.acceleration_time_s
    parts = [f"<b>Why these factors.</b> The largest governing factor, {xml(symbol(key))} = "
             f"{factor(value.value)} at {xml(view.case_code(record))}, comes from"]
    if drive.profile in JUMPS:
        parts.append(f" a {drive.profile} acceleration profile: {JUMPS[drive.profile]} "
                     f"jumps of the angular acceleration per cycle (t_a = {number(t_a)} s), "
                     "each a fresh excitation;")
    else:
        parts.append(f" a {xml(drive.profile.replace('_', '-'))} acceleration profile "
                     f"(t_a = {number(t_a)} s);")
    parts.append(" no damping (ζ = 0)," if analysis.damping_ratio == 0 else
                 f" a damping ratio ζ = {number(analysis.damping_ratio)},")
    coast, peak = _coast_and_peak(method, record, key)
    times = sorted(analysis.coast_times_s)
    if coast is not None:
        parts.append(f" the case's worst coast time t_B = {number(coast.value)} s of those "
                     f"searched ({times[0]:g}–{times[-1]:g} s)")
        if peak is not None:
            end = 2 * t_a + coast.value
            where = (f"in the free vibration after the stop (the motion ends at "
                     f"{number(end)} s)" if peak.value > end + 1e-9 else "during the motion")
            parts.append(f", its peak at t_max = {number(peak.value)} s {where}")
        parts.append(",")
    parts.append(f" and the governing configuration's rope length l = "
                 f"{input_value(configuration.rope_length_m)} m (r = "
                 f"{input_value(configuration.radius_m)} m, m1 = "
                 f"{input_value(configuration.load_kg)} kg).")
    parts.append(" A measured damping ratio (the swing after the stop decays) and a "
                 "jerk-limited ramp instead of the jumps (drive tuning: loadcheck tune) "
                 "would lower them.")
    if then:
        parts.append(" " + xml(then))
    return [Paragraph("".join(parts), BODY)]


def _coast_and_peak(method: MethodView, record: Any, key: str) -> tuple[Any, Any]:
    """The coast time and the time of the peak of the factor `key`: the hoist load's own
    (``coast_time_load_peak_s``, ``t_load_peak_s``) when `key` is the factor of the role
    ``load_inertia`` and the method reports them, else the structure's (``coast_time_s``,
    ``t_max_s``)."""
    roles = method.columns.roles
    quantities = record.quantities
    if key == roles.get("load_inertia") and key != roles.get("structure_inertia") \
            and "coast_time_load_peak_s" in quantities:
        return quantities["coast_time_load_peak_s"], quantities.get("t_load_peak_s")
    return quantities.get("coast_time_s"), quantities.get("t_max_s")


def admissibility(view: ReportView, method: MethodView) -> list[Flowable]:
    """For a binding method whose values come from no standard's data file: the basis on
    which it is admissible for the proof."""
    if method.info.data_file is not None:
        return []
    accepted = view.crane.design.proof_method_accepted_by
    text = (f"<b>Basis of the binding method.</b> {xml(method.id)} is no standard's method; "
            "admissible as a recognised theoretical analysis (ISO 8686-3 [3]) once the "
            "certification body accepts it for this crane: ")
    text += (f"<b>accepted by {xml(accepted)}</b> (as the input states it)." if accepted
             else "the input names no acceptance.")
    return [Paragraph(text, BODY)]
