"""The closing sections: limitations, references, symbols and the formulas as used.

The formulas are those of the models the built-in methods implement (Stölzner et al.
2020, eqs. 1 and 3–10; the two-mass model of FEM 1.001, eq. 2), written in this report's
notation, with the corrections of the printed eqs. 2, 6 and 7 stated.
"""

from __future__ import annotations

from reportlab.lib.units import mm
from reportlab.platypus import Flowable, Paragraph

from loadcheck.constants import GRAVITY_M_S2
from loadcheck.report.sections import SectionRef
from loadcheck.report.sections.common import head, heading, note, section_heading
from loadcheck.report.styles import BODY, CELL, FRAME_WIDTH
from loadcheck.report.tables import data_table
from loadcheck.report.view import ReportView

DOI = "10.5220/0009816300590067"

LIMITATIONS = (
    "What the loads are: characteristic loads from slewing with the dynamic factor applied; "
    "the partial safety factors γp are not applied. They enter the load combinations A1 "
    "and B1 of ISO 8686-1 [2] and EN 13001-2 [5], which the proof of strength forms.",
    "What the factors are relative to: every factor is the dynamic peak over the "
    "quasi-static response at the largest angular acceleration of the drive's profile "
    "(ω̇ for a rectangular profile); the verdict compares the factored loads with the "
    "assumed Φ5 × the rigid-body loads on the static calculation's stated basis. Loads are "
    "compared between methods, not factors.",
    "Linear pendulum, small swing angles: the rope stiffness k1 = m1·g/l holds while the "
    "swing angle x1/l stays small (some 10°); larger swings are outside the models.",
    "Imposed drive motion: the slewing gear imposes the slewing angle φ(t) of the chosen "
    "acceleration profile (the drive control follows it closely); drive elasticity, "
    "backlash and controller dynamics are not modelled.",
    "No damping unless given (ζ = 0, as in [1]): conservative, since the free vibration "
    "after the stop then never decays inside the time window; a measured damping ratio "
    "lowers the peaks that occur after the stop.",
    "Two modes: the vibration model keeps the two lowest natural frequencies ω1, ω2 of "
    "the crane out of the jib plane; higher modes are neglected (the paper finds them "
    "negligible for slewing).",
    "Rigid-rotation shape: Φ5,s, found at the suspension point, is applied to every mass "
    "item's inertia force, the counter-jib's and the counterweight's included, as though "
    "the slewing part deflected in proportion to its radius; their own vibration is not "
    "modelled.",
    "Slewing alone: no wind, no hoisting, no trolley travel and no other motion is "
    "combined with slewing; the load combinations of the standard are formed downstream.",
    "Not for the proof of fatigue: ISO 8686-3 [3] requires one and [1] leaves it out; "
    "these are the extreme loads of the slewing cycle only.",
    "Braking from full speed in an emergency stop is not covered: the deceleration is the "
    "drive's stated rate of the normal cycle.",
    "The natural frequencies (or k2, m2) come from the manufacturer's FE modal analysis "
    "and are taken as constant over the slewing motion.",
    "Values from standards were not checked against their licensed text unless a "
    "verification record says so; see the design basis.",
)

REFERENCES = (
    ("[1]", "Stölzner, M., Kleeberger, M., Moll, M., Fottner, J.: Investigation of the "
            "Dynamic Loads on Tower Cranes During Slewing Operations. SIMULTECH 2020, "
            f"pp. 59–67. DOI {DOI}"),
    ("[2]", "ISO 8686-1:2012, Cranes — Design principles for loads and load combinations "
            "— Part 1: General."),
    ("[3]", "ISO 8686-3:2018, Cranes — Design principles for loads and load combinations "
            "— Part 3: Tower cranes."),
    ("[4]", "FEM 1.001 (1998), Rules for the design of hoisting appliances, 3rd edition "
            "revised."),
    ("[5]", "EN 13001-2:2014, Crane safety — General design — Part 2: Load actions "
            "(load combinations A1, B1)."),
)

SYMBOLS = (
    ("m1", "kg", "hoist load"),
    ("r", "m", "load radius (horizontal distance of the load from the slewing axis)"),
    ("l", "m", "pendulum (rope) length"),
    ("g", "m/s²", f"acceleration of gravity, {GRAVITY_M_S2:g}"),
    ("k1", "N/m", "lateral stiffness of the load pendulum, m1·g/l"),
    ("m2, k2", "kg, N/m", "structure's mass and lateral stiffness reduced to the load "
                          "suspension point"),
    ("ω1, ω2", "rad/s", "lowest natural frequencies: load and boom tip in phase (ω1), out of "
                        "phase (ω2); ω1 < √(g/l) < ω2"),
    ("ω, ω̇", "rad/s, rad/s²", "slewing speed; mean angular acceleration"),
    ("t_a", "s", "acceleration time ω/ω̇ (the same for deceleration)"),
    ("t_B", "s", "coast time at constant speed between acceleration and deceleration"),
    ("a_m", "m/s²", "mean tangential acceleration at the load radius, r·ω̇"),
    ("x1, x2", "m", "hoist load's swing relative to the boom tip; boom tip's lateral "
                    "deflection"),
    ("x1,m, x2,m", "m", "quasi-static values of x1, x2 under a_m"),
    ("t_max", "s", "time of the largest |x2(t)| over the motion"),
    ("Φ5", "–", "dynamic factor on the slewing inertia forces (ISO 8686); Φ5,s on the "
                "structure's, Φ5,p on the hoist load's at the structure's worst instant, "
                "Φ5,p,peak the hoist load's own peak (vibration model); …,checked: relative "
                "to the static basis"),
    ("a_max, a_basis", "rad/s²", "largest angular acceleration of the drive's profile; that "
                                 "of the static calculation's rigid-body loads"),
    ("x2,des", "m", "suspension-point deflection with the method's structure factor, "
                    "factor × x2,m (for the vibration model the dynamic peak)"),
    ("θ_load", "rad", "the hoist load's swing angle the factor implies"),
    ("η", "–", "utilisation, demand / capacity of a check; above 1 it fails"),
    ("ψ", "–", "dynamic factor of the FEM 1.001 two-mass model"),
    ("μ", "–", "mass ratio m1/m2 of the FEM 1.001 model"),
    ("F_t, F_r", "N (kN)", "tangential (inertia) and radial (centrifugal) force of a mass "
                           "item or the hoist load; rig: rigid body, des: with the "
                           "dynamic factor (characteristic load, γp not applied)"),
    ("T_rig, T_des", "N·m (kN·m)", "rigid-body slewing torque; slewing torque with the "
                                   "dynamic factors (characteristic, γp not applied)"),
    ("T_ring", "N·m (kN·m)", "slewing-ring torque from the model"),
    ("J_drive", "kg·m²", "rotating drive parts reduced to the slewing axis"),
)

FORMULAS = (
    ("eq. 1", "k1 = m1·g/l"),
    ("rigid body (ISO 8686)", "F_t,i = m_i·r_i·ω̇; F_r,i = m_i·r_i·ω²; "
                              "T = ω̇·(Σ m_i·r_i² + J_drive + m1·r²); factored force = Φ·F"),
    ("eq. 2 (FEM 1.001), corrected", "m1·(ẍ + z̈) = −k1·z; m2·ẍ = k1·z + F with z = y − x. "
                                     "The printed eq. 2 has the opposite sign of k1·z in "
                                     "the first line (an unstable pendulum)."),
    ("eq. 3", "m1·(ẍ1 + ẍ2) + k1·x1 = −m1·ẍ_A(t); m2·ẍ2 − k1·x1 + k2·x2 = −m2·ẍ_A(t); "
              "x_A(t) = r·φ(t)"),
    ("eq. 4", "det(M·λ² + K) = 0, M = [[m1, m1], [0, m2]], K = [[k1, 0], [−k1, k2]], "
              "λ1² = −ω1², λ2² = −ω2²"),
    ("eqs. 5 and 6, eq. 6 corrected",
     "m2 = −k1²·m1 / ((k1 − m1·ω1²)·(k1 − m1·ω2²)); k2 = −k1·m1²·ω1²·ω2² / ((k1 − m1·ω1²)·"
     "(k1 − m1·ω2²)). The paper prints m1 for m1² in eq. 6, dimensionally wrong; this form "
     "gives back ω1 and ω2 through eq. 4."),
    ("eqs. 7 and 8, eq. 7 corrected",
     "x1,m = −m1·a_m/k1; x2,m = −(m1 + m2)·a_m/k2. The paper prints k2 for k1 in eq. 7; x1,m "
     "is the static equilibrium of the first line of eq. 3."),
    ("eqs. 9 and 10", "Φ5,s = x2(t_max)/x2,m (used by its magnitude); Φ5,p = x1(t_max)/x1,m "
                      "(signed relative to the structure's direction)"),
)


def limitations_section(section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    out.append(Paragraph("The loads of this summary hold within these limits: "
                         + " ".join(f"({n}) {text}" for n, text in enumerate(LIMITATIONS, 1)),
                         BODY))
    return out


def references_section(section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    header = [[head("ref."), head("document")]]
    rows = [[key, Paragraph(text, CELL)] for key, text in REFERENCES]
    out += data_table(header, rows, [12 * mm, FRAME_WIDTH - 12 * mm])
    out.append(note("Standards are cited by number only; nothing of their wording is "
                    "reproduced."))
    return out


def symbols_section(view: ReportView, section: SectionRef) -> list[Flowable]:
    out = section_heading(section)
    out.append(Paragraph("; ".join(f"<b>{s}</b> [{u}] {m}" for s, u, m in SYMBOLS) + ".",
                         BODY))
    out += heading("Formulas as used")
    out.append(Paragraph(
        "The models of the built-in methods in this report's notation (equation numbers "
        "of [1]; a method's own values and clauses are in its section). The solution of "
        "eq. 3 is exact (modal superposition), not a numerical integration.", BODY))
    rows = [[Paragraph(k, CELL), Paragraph(f, CELL)] for k, f in FORMULAS]
    out += data_table([[head("equation"), head("as used")]], rows,
                      [40 * mm, FRAME_WIDTH - 40 * mm])
    return out
