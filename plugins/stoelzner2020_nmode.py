"""Built-in plugin: the vibration model of Stölzner et al. (2020) with N structure modes,
method id ``stoelzner2020-nmode`` — loadcheck's extension of the paper's eq. 3.

The paper reduces the structure to one mode at the load suspension point (m2, k2
identified from two coupled frequencies ω1, ω2). Here the pendulum hangs on the
structure's own modes, as an FE modal analysis gives them: the structure alone, without
the hoist load (the hook block belongs to the load), the slewing drive locked, the
trolley at the load radius r, mass-normalised (φᵀ·M·φ = 1). Per mode i: ω_i, φ_i(s) the
tangential displacement at the suspension point s, Γ_i = φ_iᵀ·M·e the participation in
the rigid rotation of the parts the drive turns (e: their distance from the slewing axis,
zero on a top-slewing crane's tower). The structure relative to the rigidly slewing
crane, u = Σ φ_i·η_i, obeys M·ü + K·u = −M·e·φ̈ + k1·x1·δ_s (the rope pulls at s), so
η̈_i + ω_i²·η_i = −Γ_i·φ̈ + φ_i(s)·k1·x1; multiplied by m_i·φ_i(s), with m_i = 1/φ_i(s)²,
p_i = Γ_i·φ_i(s)/r, x2,i = φ_i(s)·η_i and k1 = m1·g/l (eq. 1), and with the load's
m1·(r·φ̈ + ẍ2 + ẍ1) = −k1·x1:

    m_i·(ẍ2,i + ω_i²·x2,i) − k1·x1 = −m_i·p_i·r·φ̈          i = 1 … N
    m1·(ẍ1 + ẍ2) + k1·x1          = −m1·r·φ̈               x2 = Σ x2,i

N + 1 degrees of freedom, solved exactly by `loadcheck.dynamics` (every profile, damping
ratio ζ on every coupled mode, the coast-time sweep and the continuous t_B search, the
exact peak search), the derivation in `loadcheck.dynamics.structure_modes`. One mode with
p = 1 is eq. 3 with m2 = m_i, k2 = m_i·ω_i² and gives ``stoelzner2020``'s numbers. A
configuration given by ω1, ω2 or k2, m2 has no modes: not applicable (that is
``stoelzner2020``'s model).

Factors as ``stoelzner2020`` defines them, so that the two compare column by column:
Φ5,s = |x2(t_max)/x2,m| at the worst t_B (t_max the largest |x2|), Φ5,p =
sign(x2/x2,m)·x1(t_max)/x1,m at the same instant, the load's own peak
max|x1(t)|/|x1,m| over time and t_B, Φ5 = 1 on centrifugal forces; the quasi-static
values from the coupled statics under r·a_max, a_max the largest angular acceleration of
the drive's profile (ω̇ for a rectangular one): x1,m = −m1·r·a_max/k1 (eq. 7 corrected),
x2,m = −r·a_max·Σ (m1·φ_i(s)² + p_i)/ω_i² (eq. 8 for one mode with p = 1) — dynamic
amplification only, as stoelzner2020's.

Slewing-ring torque (J_s = Σ m_i·r_i² of the mass table, without J_drive):
T_ring = (J_s − r²·Σ p_i²·m_i)·φ̈ − r·Σ p_i·m_i·ω_i²·x2,i − r·(1 − Σ p_i)·k1·x1 − f_d (written
with Γ_i, so that a mode with φ_i(s) = 0 still loads the ring; f_d the damping forces of
the damping ratio ζ, 0 for ζ = 0: T_ring is the rate of the angular momentum of the
turned parts and the load, J_s·φ̈ + Σ Γ_i·η̈_i + m1·r·(r·φ̈ + ẍ1 + ẍ2), and with damping
the accelerations carry the damping forces, `NModeModel.ring_torque`): its largest magnitude over
time and coast time with its own t_B and time (checked by the core against Φ5 assumed ×
the rigid-body torque without J_drive), and at t_max; its quasi-static limit is T_rig −
J_drive·φ̈. The drive torque T_ring + J_drive·φ̈, its largest magnitude over time and t_B,
is the core's validity check against the drive's limit.

Completeness by the seismic rule on the turned inertia: Σ Γ_i² below 90 % of J_s is
warned ("add modes"), above 100 % too (modes and mass table disagree); Σ p_i is reported
(it is not monotone in the number of modes: no check on it).

The paper's model on the same input: the configuration carries ω1, ω2 by the paper's §3
rule (the lowest coupled frequency, and the lowest above √(g/l)) and m2, k2 by eqs. 5–6;
this method also runs eq. 3 on them and reports its Φ5,s (`phi5_structure_two_mass`),
warning where it differs by more than 5 %. Roles as ``stoelzner2020``'s (with the
proof-logic contract: the own peak on the hoist load, Φ5,p as the simultaneous factor).
The core's ``suspension_point_deflection_m`` is Φ5,s times this model's x2,m
(``x2_static_method_m``), i.e. |x2(t_max)|, not the configuration's two-mass x2,m. How
to take the modes from an FE program: docs/modal-input.md.

High coupled modes by their static response (`loadcheck.dynamics.structure_modes.
quasi_static_split`, mode-acceleration method): in the searches of `QUASI_STATIC_SEARCHES`
(the ring and drive torque) the highest coupled modes enter by their static share only
while a rigorous bound on what their dynamics could add stays below
`QUASI_STATIC_TOLERANCE` (1e-4) of T_rig; the two lowest never. The results say how many
each search froze and the bound (``quasi_static_*``), and warn where any is frozen. On a
rectangular profile a step excites every mode and nothing passes; on a jerk-limited one
a few modes do (docs/modal-input.md, with the figures).

The continuous t_B searches (x2, x1, the ring and the drive torque) run behind a
rigorous screen (`loadcheck.dynamics.structure_modes.screened_search`): f(t_B) =
max_t |…| moves by at most L per second of t_B (L from the modes' velocities under one
phase of the cycle, `coast_time_lipschitz`) and bends by at most M (its chord plus
M·(t_B − a)·(b − t_B)/2 on [a, b], from the free vibration after each phase,
`FreeVibrationBound`; for x2 and x1 also from the braking phase's variation,
`coast_time_curvature`), so the parts of [min, max] where f provably stays below (1 −
`TIE_TOLERANCE`) of a value found (neither the worst t_B nor a tie of it) are left out,
and the search runs on the rest. Its grid follows the fastest coupled mode (4 t_B per
period), so this is where 8 modes cost most; nothing left out can hold the worst t_B,
and the answers agree with the search over the whole range to that search's resolution
(tested).
Without J_drive the drive torque is the ring torque and is searched once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from loadcheck import (
    ANALYSIS_SETTINGS,
    Case,
    Column,
    CraneDefinition,
    MethodDescriptor,
    NotApplicable,
    ResultBatch,
    Table,
    hookimpl,
)
from loadcheck.dynamics.structure_modes import (
    LOAD,
    QUASI_STATIC_TOLERANCE,
    REDUCTION_DIFFERENCE,
    STRUCTURE,
    NModeModel,
    QuasiStaticSplit,
    ScreenedSearch,
    StructureModes,
    coast_time_curvature,
    coast_time_curvature_free,
    coast_time_lipschitz,
    completeness,
    completeness_warning,
    cycle_phase_variation,
    cycle_variation,
    first_mode_share,
    free_curvature_width,
    phase_end_moduli,
    phase_lengths,
    phase_variation,
    quasi_static_split,
    require_settled_window,
    screened_search,
)

if TYPE_CHECKING:
    from loadcheck.dynamics.sweep import CoastTimeSweeps, Worst
from loadcheck.dynamics.vibration_model import TwoMassParameters, rope_stiffness

METHOD_ID = "stoelzner2020-nmode"
SOURCE = "loadcheck's extension of Stölzner et al. (2020)"
TITLE = "Vibration model of Stölzner et al. (2020) with N structure modes"
MAX_MODES = 12
"""Structure modes at most per configuration (the input refuses more): 6 reproduce a
detailed crane's suspension-point history to about 1e-4, 12 to about 1e-6."""

CLAUSES = {
    "rope": "Stölzner et al. (2020) eq. 1 (k1 = m1·g/l)",
    "model": "eq. 3 extended to N structure modes (m_i = 1/φ_i(s)², p_i = Γ_i·φ_i(s)/r)",
    "quasi_static": "coupled statics at a_max: x1,m = −m1·r·a_max/k1, "
                    "x2,m = −r·a_max·Σ(m1·φ_i(s)² + p_i)/ω_i²",
    "structure": "Stölzner et al. (2020) eq. 9 on the N-mode model (Φ5,s)",
    "load": "Stölzner et al. (2020) eq. 10 on the N-mode model (Φ5,p)",
    "load_peak": "the hoist load's own peak max|x1(t)|/|x1,m| over time and t_B",
    "cycle": "Stölzner et al. (2020) §4.1, Figure 4 (acceleration, coast t_B, deceleration)",
    "centrifugal": "Stölzner et al. (2020) §3, last paragraph (Φ5 = 1 on centrifugal forces)",
    "ring": "T_ring = (J_s − r²Σp_i²m_i)·φ̈ − r·Σp_i·m_i·ω_i²·x2,i − r·(1 − Σp_i)·k1·x1 − "
            "f_d, f_d the damping forces (loadcheck)",
    "reduction": "Stölzner et al. (2020) §3 (ω1, ω2 of the coupled crane; eqs. 3–6) on the "
                 "same input",
    "quasi_static_modes": "coupled modes far above the excitation by their static response "
                          "(mode-acceleration method) while a bound on their dynamics stays "
                          "below 1e-4 of every reported quantity",
    "completeness": "Σ Γ_i² against J_s = Σ m_i·r_i² (the 90 % rule of EN 1998, on the "
                    "turned inertia)",
}
DESCRIPTION = (
    "loadcheck's extension of the vibration model of Stölzner et al. (2020): the hoist "
    "load's pendulum (k1 = m1·g/l) on the structure's own mass-normalised modes (ω_i, "
    "φ_i(s), Γ_i from an FE modal analysis without the hoist load, drive locked), N + 1 "
    "degrees of freedom solved exactly over the drive's slewing cycle; Φ5,s, Φ5,p and the "
    "load's own peak as in the paper's eqs. 9–10, from the coupled statics. One mode with "
    "participation 1 is the paper's two-mass model."
)


def _column(unit: str, description: str, clause_key: str) -> Column:
    return Column(unit=unit, description=description, source_document=SOURCE,
                  clause=CLAUSES[clause_key])


FACTORS = {
    "phi5_structure": _column(
        "1", "Φ5,s = |x2(t_max)/x2,m| on the structure's inertia forces: the largest "
        "suspension-point deflection of the N-mode model over its quasi-static value, at "
        "the worst coast time t_B (coast_time_s)", "structure"),
    "phi5_load": _column(
        "1", "Φ5,p = sign(x2/x2,m)·x1(t_max)/x1,m: the load's swing at the structure's worst "
        "instant over its quasi-static value, relative to the structure's direction then; "
        "same t_B", "load"),
    "phi5_load_peak": _column(
        "1", "the hoist load's own peak max|x1(t)|/|x1,m| over time and the coast times "
        "(its own t_B: coast_time_load_peak_s)", "load_peak"),
    "phi5_centrifugal": Column(
        unit="1", description="Φ5 = 1 on the centrifugal forces, the ISO 8686-3 value the "
        "paper keeps", source_document=SOURCE, clause=CLAUSES["centrifugal"],
        checked_against_licensed_text=False),
}

ROLE_MAP = {"structure_inertia": "phi5_structure", "load_inertia": "phi5_load_peak",
            "load_inertia_simultaneous": "phi5_load", "centrifugal": "phi5_centrifugal"}
"""As stoelzner2020's: the load's own peak on the hoist load, the signed Φ5,p in the
simultaneous load set."""

QUANTITIES: dict[str, Column] = {
    "coast_time_s": _column("s", "worst coast time t_B, largest Φ5,s (listed values, or the "
                                 "continuous search between them)", "cycle"),
    "t_max_s": _column("s", "time of the largest |x2| at the worst t_B", "structure"),
    "coast_time_load_peak_s": _column("s", "coast time t_B of the load's own peak",
                                      "load_peak"),
    "t_load_peak_s": _column("s", "time of the load's own peak", "load_peak"),
    "rope_stiffness_n_per_m": _column("N/m", "k1 = m1·g/l", "rope"),
    "pendulum_frequency_rad_s": _column("rad/s", "√(g/l)", "rope"),
    "x1_static_m": _column("m", "x1,m = −m1·r·a_max/k1, quasi-static swing of the load at "
                                "the profile's largest acceleration", "quasi_static"),
    "x2_static_method_m": _column("m", "x2,m of the N-mode model at a_max, −r·a_max·Σ(m1·φ_i(s)² "
                                       "+ p_i)/ω_i² (the core's suspension_point_deflection_m "
                                       "scales it; x2_static_m is the two-mass model's)",
                                  "quasi_static"),
    "x1_at_t_max_m": _column("m", "x1(t_max), the load's swing at the worst instant", "load"),
    "x2_at_t_max_m": _column("m", "x2(t_max), the largest suspension-point deflection",
                             "structure"),
    "ring_torque_at_t_max_nm": _column("N·m", "slewing-ring torque on the turned parts at "
                                              "t_max (without J_drive·φ̈)", "ring"),
    "slewing_ring_torque_nm": _column(
        "N·m", "T_ring, the slewing-ring torque on the turned parts (no J_drive·φ̈; with "
        "its damping forces where ζ > 0), largest over time and t_B, signed", "ring"),
    "coast_time_ring_torque_s": _column("s", "coast time t_B of the largest slewing-ring "
                                             "torque", "ring"),
    "t_ring_torque_s": _column("s", "time of the largest slewing-ring torque", "ring"),
    "drive_torque_nm": _column(
        "N·m", "T_ring + J_drive·φ̈, the drive torque the motion needs, largest over time "
        "and t_B, signed; checked against the drive torque limit (validity)", "ring"),
    "coast_time_drive_torque_s": _column("s", "coast time t_B of the largest drive torque",
                                         "ring"),
    "t_drive_torque_s": _column("s", "time of the largest drive torque", "ring"),
    "simulated_duration_s": _column("s", "window searched for t_max (analysis.duration_s or "
                                         "longer)", "cycle"),
    "structure_modes_count": _column("1", "N, the structure modes given", "model"),
    "participation_sum": _column("1", "Σ p_i, the modes' share of the suspension point's "
                                      "rigid-rotation displacement r (1 when complete; not "
                                      "monotone in N)", "model"),
    "turned_inertia_captured": _column("1", "Σ Γ_i²/J_s, the share of the turned inertia the "
                                            "modes carry (≥ 0.9 wanted)", "completeness"),
    "coast_time_continuous_s": _column(
        "s", "worst t_B of the continuous search between the smallest and largest listed "
        "value", "cycle"),
    "phi5_structure_continuous": _column("1", "Φ5,s at the continuous search's worst t_B",
                                         "structure"),
    "phi5_structure_listed": _column(
        "1", "Φ5,s at the worst listed t_B alone (the discrete search's; below Φ5,s where "
        "the continuous search found a worse t_B between the listed ones)", "structure"),
}
REDUCTION_QUANTITIES = {
    "phi5_structure_two_mass": _column(
        "1", "Φ5,s of the paper's two-mass model (stoelzner2020) on the same input: m2, k2 "
        "from the coupled crane's ω1, ω2 by the paper's rule", "reduction"),
    "two_mass_difference": _column(
        "1", "phi5_structure_two_mass / phi5_structure − 1: the error of the reduction to "
        "one structure mode (warned beyond ±5 %)", "reduction"),
    "first_mode_share": _column("1", "Γ_1²/Σ Γ_i², the first structure mode's share of the "
                                     "inertia the modes carry", "reduction"),
    "paper_omega1_coupled_mode": _column("1", "the coupled mode the paper's rule takes as ω1 "
                                              "(1-based)", "reduction"),
    "paper_omega2_coupled_mode": _column("1", "the coupled mode the paper's rule takes as ω2 "
                                              "(the lowest above √(g/l))", "reduction"),
}
QUANTITIES.update(REDUCTION_QUANTITIES)
QUASI_STATIC_QUANTITIES = {
    "quasi_static_modes_structure": _column(
        "1", "coupled modes (the highest) the search of x2 took by their static response "
        "only (mode-acceleration method; 0: none)", "quasi_static_modes"),
    "quasi_static_modes_load_peak": _column(
        "1", "coupled modes the search of the load's own peak took by their static "
        "response only", "quasi_static_modes"),
    "quasi_static_modes_ring_torque": _column(
        "1", "coupled modes the search of the ring and drive torque took by their static "
        "response only", "quasi_static_modes"),
    "quasi_static_bound_phi5_structure": _column(
        "1", "the most the dynamics of those modes could add to Φ5,s (a bound; ≤ 1e-4 where "
        "any is frozen)", "quasi_static_modes"),
    "quasi_static_bound_phi5_load": _column(
        "1", "the same bound on x1/x1,m at the instant of Φ5,s (Φ5,p at that instant)",
        "quasi_static_modes"),
    "quasi_static_bound_phi5_load_peak": _column(
        "1", "the same bound on the load's own peak factor", "quasi_static_modes"),
    "quasi_static_bound_ring_torque": _column(
        "1", "the same bound on the ring and drive torque, as a fraction of T_rig = "
        "(J_s + m1·r²)·a_max", "quasi_static_modes"),
}
QUANTITIES.update(QUASI_STATIC_QUANTITIES)
for _k in range(1, MAX_MODES + 2):
    QUANTITIES[f"coupled_frequency_{_k}_rad_s"] = _column(
        "rad/s", f"natural frequency {_k} of the coupled crane (structure modes and pendulum), "
        "ascending", "model")
for _k in range(1, MAX_MODES + 1):
    QUANTITIES[f"x2_share_mode_{_k}"] = _column(
        "1", f"structure mode {_k}'s share x2,{_k}(t_max)/x2(t_max) of the suspension "
        "point's deflection at t_max", "model")


@hookimpl
def loadcheck_register_methods(register: Callable[[MethodDescriptor], None]) -> None:
    register(MethodDescriptor(
        id=METHOD_ID,
        standard="Stölzner et al.",
        edition="2020, N structure modes",
        title=TITLE,
        clauses=tuple(CLAUSES.values()),
        evaluate=evaluate_cases,
        source_document=SOURCE,
        factors=FACTORS,
        roles=ROLE_MAP,
        checked=("phi5_structure", "phi5_load_peak"),
        quantities=QUANTITIES,
        description=DESCRIPTION,
        analysis=frozenset(ANALYSIS_SETTINGS),
    ))


# --------------------------------------------------------------------------- the model


def turned_inertia_kg_m2(crane: CraneDefinition, radius_m: float) -> float:
    """J_s = Σ m_i·r_i² of the mass table (without J_drive); an item at the load radius
    (the trolley, where the input model has them) at r."""
    total = 0.0
    for item in crane.masses.items:
        at_load = getattr(item, "at_load_radius", False)
        r = radius_m if at_load else item.radius_m
        total += item.mass_kg * r * r
    return total


def modes_of(case: Case) -> tuple[list[float], list[float], list[float]] | None:
    """ω_i, φ_i(s), Γ_i of a case's configuration, None if it gives no structure modes."""
    given = case.configuration.structure_modes
    if not given:
        return None
    return ([m.omega_rad_s for m in given], [m.phi_s for m in given],
            [m.gamma for m in given])


NOT_APPLICABLE = "no structure_modes given (on ω1, ω2 or k2, m2: stoelzner2020)"


def factors_at(x1: NDArray[np.float64], x2: NDArray[np.float64], x1_static: NDArray[np.float64],
               x2_static: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                        NDArray[np.float64]]:
    """Φ5,s = |x2/x2,m| and Φ5,p = sign(x2/x2,m)·x1/x1,m (eqs. 9–10, signed as
    ``stoelzner2020``)."""
    ratio = x2 / x2_static
    return np.abs(ratio), np.where(ratio < 0, -1.0, 1.0) * x1 / x1_static


def evaluate_cases(cases: Sequence[Case]) -> list[ResultBatch | NotApplicable]:
    """Every case given by structure modes, in batches of equal N (one modal decomposition
    and sweep each); the others are not applicable."""
    by_count: dict[int, list[int]] = {}
    modes = [modes_of(c) for c in cases]
    out: list[ResultBatch | NotApplicable] = []
    for i, m in enumerate(modes):
        if m is None:
            out.append(NotApplicable(cases[i], NOT_APPLICABLE))
        else:
            by_count.setdefault(len(m[0]), []).append(i)
    for rows in by_count.values():
        chosen = [cases[i] for i in rows]
        with _solver_for(chosen, [modes[i] for i in rows]):
            out += _evaluate_group(chosen, [modes[i] for i in rows])
    return out


SEARCHES = 4
"""Continuous t_B searches per case: x2, x1, the ring and the drive torque."""


def _solver_for(cases: Sequence[Case], modes: Sequence[tuple]):
    """The compiled peak search for the whole group where its searches together reach
    `loadcheck.dynamics.solver.COMPILED_FROM_EVALUATIONS` (estimated by each search's
    coarse t_B grid, 4 per period of the fastest structure mode, and the listed t_B): the
    screen splits a search into many smaller `peak_abs` calls, each of which alone would
    stay on the numpy path. By the input alone, so the same input takes the same path."""
    import contextlib

    from loadcheck.dynamics.solver import COMPILED_FROM_EVALUATIONS, compiled_preferred

    work = 0.0
    for case, (omega, _phi, _gamma) in zip(cases, modes, strict=True):
        listed = case.crane.analysis.coast_times_s
        span = max(listed) - min(listed) if case.crane.analysis.coast_time_search == \
            "continuous" else 0.0
        work += SEARCHES * (len(listed) + 4 * span * max(omega) / (2 * np.pi))
    return compiled_preferred() if work >= COMPILED_FROM_EVALUATIONS else (
        contextlib.nullcontext())


def _evaluate_group(cases: Sequence[Case], modes: Sequence[tuple]) -> list[ResultBatch]:
    from loadcheck.dynamics import modal_system

    n = len(cases)
    configurations = [c.configuration for c in cases]
    m1 = np.array([c.load_kg for c in configurations])
    r = np.array([c.radius_m for c in configurations])
    length = np.array([c.rope_length_m for c in configurations])
    structure = StructureModes(np.array([m[0] for m in modes]), np.array([m[1] for m in modes]),
                               np.array([m[2] for m in modes]))
    model = NModeModel(m1, rope_stiffness(m1, length), r, structure)
    mass, stiffness, load = model.matrices()
    coupled = modal_system(mass, stiffness).natural_frequencies_rad_s
    slowest = coupled[:, 0]

    a_max = np.array([c.drive.largest_acceleration_rad_s2 for c in cases])
    x1_static, x2_static, _ = model.quasi_static(r * a_max)
    j_s = np.array([turned_inertia_kg_m2(c.crane, c.configuration.radius_m) for c in cases])
    splits = _quasi_static_splits(cases, model, mass, stiffness, load, j_s, x1_static,
                                  x2_static, a_max)
    window, extended = _window(cases, slowest)
    sweeps = _sweep(cases, mass, stiffness, load, slowest, STRUCTURE, splits["structure"],
                    window, extended)
    load_sweeps = _sweep(cases, mass, stiffness, load, slowest, LOAD, splits["load"], window,
                         extended)

    worst = sweeps.worst
    phi_s, phi_p = factors_at(worst.q[:, LOAD], worst.q[:, STRUCTURE], x1_static, x2_static)
    load_worst = load_sweeps.worst
    phi_load_peak = np.abs(load_worst.q[:, LOAD] / x1_static)

    accel_at_t_max = _angular_acceleration(cases, worst.coast_time_s, worst.t_max_s)
    ring = model.ring_torque(worst.q, accel_at_t_max, j_s,
                             *_damping_at(cases, model, mass, stiffness, load, j_s,
                                          worst.coast_time_s, worst.t_max_s))
    torques = _ring_and_drive_torques(cases, model, mass, stiffness, load, j_s, window,
                                      splits["ring"])
    x2 = worst.q[:, STRUCTURE:STRUCTURE + 1]
    shares = model.mode_displacements(worst.q) / np.where(x2 != 0, x2, np.inf)
    captured = completeness(structure.captured_inertia_kg_m2(), j_s)
    p_sum = np.sum(structure.participation(r), axis=1)

    factors = {"phi5_structure": phi_s, "phi5_load": phi_p, "phi5_load_peak": phi_load_peak,
               "phi5_centrifugal": np.ones(n)}
    quantities = {
        "coast_time_s": worst.coast_time_s, "t_max_s": worst.t_max_s,
        "coast_time_load_peak_s": load_worst.coast_time_s,
        "t_load_peak_s": load_worst.t_max_s,
        "rope_stiffness_n_per_m": model.rope_stiffness_n_per_m,
        "pendulum_frequency_rad_s": np.array([c.pendulum_frequency_rad_s
                                              for c in configurations]),
        "x1_static_m": x1_static, "x2_static_method_m": x2_static,
        "x1_at_t_max_m": worst.q[:, LOAD], "x2_at_t_max_m": worst.q[:, STRUCTURE],
        "ring_torque_at_t_max_nm": ring, "simulated_duration_s": window,
        "structure_modes_count": np.full(n, float(structure.n_modes)),
        "participation_sum": p_sum,
        **torques,
        **_quasi_static_quantities(splits),
    }
    for k in range(coupled.shape[1]):
        quantities[f"coupled_frequency_{k + 1}_rad_s"] = coupled[:, k]
    for k in range(structure.n_modes):
        quantities[f"x2_share_mode_{k + 1}"] = shares[:, k]

    warnings: dict[int, list[str]] = {}
    for i in range(n):
        text = completeness_warning(float(captured[i]), structure.n_modes)
        if text is not None:
            warnings.setdefault(i, []).append(text)
    for i in np.flatnonzero(extended).tolist():
        warnings.setdefault(i, []).append(
            f"analysis.duration_s = {cases[i].crane.analysis.duration_s:g} s does not hold "
            "the longest motion and two periods of the slowest coupled mode after it; "
            "simulated a longer window")
    for i, message in _quasi_static_warnings(splits).items():
        warnings.setdefault(i, []).append(message)

    def tables(i: int) -> list[Table]:
        return [_mode_table(structure, shares, r, i)]

    extra = {"coast_time_continuous_s": np.full(n, np.nan),
             "phi5_structure_continuous": np.full(n, np.nan),
             "phi5_structure_listed": np.full(n, np.nan)}
    c = np.flatnonzero(sweeps.searched)
    extra["coast_time_continuous_s"][c] = sweeps.continuous_coast_time_s[c]
    extra["phi5_structure_continuous"][c] = np.abs(
        sweeps.continuous_q[c, STRUCTURE] / x2_static[c])
    extra["phi5_structure_listed"][c] = np.abs(sweeps.listed_q[c, STRUCTURE] / x2_static[c])
    quantities["turned_inertia_captured"] = captured
    reduction = _two_mass_reduction(cases, phi_s, structure)
    quantities.update(reduction)
    for i, difference in enumerate(reduction["two_mass_difference"].tolist()):
        if abs(difference) > REDUCTION_DIFFERENCE:
            warnings.setdefault(i, []).append(
                f"the paper's two-mass model (stoelzner2020) on the same input gives Φ5,s = "
                f"{reduction['phi5_structure_two_mass'][i]:.4f}, {difference:+.1%} from this "
                f"model's {phi_s[i]:.4f}: the reduction to one structure mode is poor here "
                f"(the structure's first mode carries "
                f"{reduction['first_mode_share'][i]:.0%} of Σ Γ_i²)")
    batches = []
    searched = sweeps.searched
    for rows_searched in (False, True):
        rows = np.flatnonzero(searched == rows_searched)
        if rows.size == 0:
            continue
        columns = {name: v[rows] for name, v in quantities.items()}
        if rows_searched:
            columns.update({name: v[rows] for name, v in extra.items()})
        batches.append(ResultBatch(
            cases=[cases[i] for i in rows.tolist()],
            factors={name: v[rows] for name, v in factors.items()},
            quantities=columns,
            warnings={k: warnings[i] for k, i in enumerate(rows.tolist()) if i in warnings},
            tables=lambda k, rows=rows: tables(int(rows[k]))))
    return batches


def _two_mass_reduction(cases: Sequence[Case], phi_s: NDArray[np.float64],
                        structure: StructureModes) -> dict[str, NDArray[np.float64]]:
    """The paper's model on the same input: Φ5,s of eq. 3 on
    the k2, m2 of the configuration (eqs. 5–6 on the coupled crane's ω1, ω2 by the paper's
    rule), its difference from the N-mode Φ5,s, and the coupled modes it took."""
    from loadcheck.dynamics.sweep import coast_time_sweeps

    n = len(cases)
    out = {name: np.full(n, np.nan) for name in REDUCTION_QUANTITIES}
    rows = np.arange(n)
    chosen = list(cases)
    configurations = [c.configuration for c in chosen]
    m1 = np.array([c.load_kg for c in configurations])
    two = TwoMassParameters(m1, rope_stiffness(m1, [c.rope_length_m for c in configurations]),
                            np.array([c.structure_mass_kg for c in configurations]),
                            np.array([c.structure_stiffness_n_per_m for c in configurations]))
    r = np.array([c.radius_m for c in configurations])
    sweeps = coast_time_sweeps([c.drive for c in chosen], [c.crane.analysis for c in chosen],
                               two.mass_matrix(), two.stiffness_matrix(), two.load_vector(r),
                               np.array([c.omega1_rad_s for c in configurations]), STRUCTURE)
    a_m = r * np.array([c.drive.largest_acceleration_rad_s2 for c in chosen])
    _, x2_static = two.quasi_static(a_m)
    phi_two = np.abs(sweeps.worst().q[:, STRUCTURE] / x2_static)
    out["phi5_structure_two_mass"][rows] = phi_two
    out["two_mass_difference"][rows] = phi_two / phi_s[rows] - 1.0
    out["first_mode_share"][rows] = first_mode_share(structure.gamma[rows])
    out["paper_omega1_coupled_mode"][rows] = [c.coupled_modes[0] for c in configurations]
    out["paper_omega2_coupled_mode"][rows] = [c.coupled_modes[1] for c in configurations]
    return out


# ------------------------------------------------- high coupled modes, quasi-statically

SPLIT_OUTPUTS = ("structure", "load", "ring")
"""The searches that may each enter their own high coupled modes quasi-statically: x2
(Φ5,s, and Φ5,p at its t_max), x1 (the load's own peak), the ring and drive torque."""
QUASI_STATIC_SEARCHES = frozenset({"ring"})
"""The searches that do. Only the torques': they are searched by the combination search
(`loadcheck.dynamics.combination`) in any case, and fewer, slower modes coarsen its grid.
x2 and x1 with frozen modes have a direct term in φ̈ and would need that search too,
which costs more than the coast-time sweep's search on all N + 1 modes (measured:
tests/benchmarks/bench_nmode.py --frozen-x)."""


def _quasi_static_splits(cases: Sequence[Case], model: NModeModel, mass: NDArray[np.float64],
                         stiffness: NDArray[np.float64], load: NDArray[np.float64],
                         j_s: NDArray[np.float64], x1_static: NDArray[np.float64],
                         x2_static: NDArray[np.float64], a_max: NDArray[np.float64]
                         ) -> dict[str, QuasiStaticSplit]:
    """Per search, the coupled modes that enter quasi-statically (`quasi_static_split`):
    outputs x2, x1 and T_ring, with references |x2,m|, |x1,m| and T_rig = (J_s + m1·r²)·
    a_max (the ring torque's quasi-static limit without J_drive); each search chosen by
    its own output's tolerance, with every output's bound."""
    n, d = load.shape
    outputs = np.zeros((n, 3, d))
    outputs[:, 0, STRUCTURE] = 1.0
    outputs[:, 1, LOAD] = 1.0
    outputs[:, 2] = model.torque_coefficients(j_s)[0]
    rigid = (j_s + model.load_mass_kg * model.radius_m**2) * a_max
    references = np.stack([np.abs(x2_static), np.abs(x1_static), rigid], axis=1)
    zeta = np.array([c.crane.analysis.damping_ratio for c in cases])
    variation = _cycle_variations(cases)
    forces = np.array([name == "ring" for name in SPLIT_OUTPUTS])  # T_ring: with damping
    return {name: quasi_static_split(mass, stiffness, load, outputs, references, zeta,
                                     variation,
                                     QUASI_STATIC_TOLERANCE if name in QUASI_STATIC_SEARCHES
                                     else -1.0, deciding=np.arange(3) == k,
                                     damping_forces=forces)
            for k, name in enumerate(SPLIT_OUTPUTS)}


def _quasi_static_quantities(splits: dict[str, QuasiStaticSplit]
                             ) -> dict[str, NDArray[np.float64]]:
    """The coupled modes each search entered quasi-statically and the bound on what their
    dynamics could add, relative to the quasi-static value (`QUASI_STATIC_QUANTITIES`)."""
    structure, load, ring = splits["structure"], splits["load"], splits["ring"]

    def relative(split: QuasiStaticSplit, output: int) -> NDArray[np.float64]:
        return split.bound[:, output] / split.references[:, output]

    return {
        "quasi_static_modes_structure": (structure.n_dof - structure.kept).astype(float),
        "quasi_static_modes_load_peak": (load.n_dof - load.kept).astype(float),
        "quasi_static_modes_ring_torque": (ring.n_dof - ring.kept).astype(float),
        "quasi_static_bound_phi5_structure": relative(structure, 0),
        "quasi_static_bound_phi5_load": relative(structure, 1),
        "quasi_static_bound_phi5_load_peak": relative(load, 1),
        "quasi_static_bound_ring_torque": relative(ring, 2),
    }


def _quasi_static_warnings(splits: dict[str, QuasiStaticSplit]) -> dict[int, str]:
    """Per case that entered any coupled mode quasi-statically: which, where, and the
    bound (never silent)."""
    quantity = {"structure": ("Φ5,s", 0, "of x2,m"), "load": ("the load's own peak", 1,
                                                              "of x1,m"),
                "ring": ("the ring and drive torque", 2, "of T_rig")}
    out: dict[int, list[str]] = {}
    for name, split in splits.items():
        label, output, unit = quantity[name]
        for i in np.flatnonzero(split.frozen()).tolist():
            k = int(split.kept[i])
            bound = float(split.bound[i, output] / split.references[i, output])
            out.setdefault(i, []).append(
                f"{label}: coupled modes {k + 1}–{split.n_dof} (from "
                f"{split.frequency_rad_s[i, k]:.3g} rad/s) by their static response only, "
                f"their dynamics adding at most {bound:.1e} {unit}")
    return {i: ("high coupled modes entered quasi-statically (mode-acceleration method, "
                f"tolerance {QUASI_STATIC_TOLERANCE:.0e}): " + "; ".join(parts))
            for i, parts in out.items()}


def _cycle_variations(cases: Sequence[Case]
                      ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(V, J, V') of each case's slewing cycle, every t_B (`cycle_variation`)."""
    n = len(cases)
    out = [np.zeros(n), np.zeros(n), np.zeros(n)]
    profiles = [c.drive.profile for c in cases]
    for profile in dict.fromkeys(profiles):
        rows = np.array([i for i, p in enumerate(profiles) if p == profile])
        drives = [cases[i].drive for i in rows.tolist()]
        jerk = (np.array([d.jerk_time_s for d in drives]) if profile == "jerk_limited"
                else None)
        found = cycle_variation(profile, np.array([d.speed_rad_s for d in drives]),
                                np.array([d.acceleration_rad_s2 for d in drives]), jerk,
                                np.array([d.braking_rad_s2 for d in drives]))
        for target, part in zip(out, found, strict=True):
            target[rows] = part
    return out[0], out[1], out[2]


def _window(cases: Sequence[Case], slowest_rad_s: NDArray[np.float64]
            ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """The window searched (`loadcheck.dynamics.sweep.window_s`, the slowest coupled mode)
    and where it was lengthened beyond analysis.duration_s."""
    from loadcheck.dynamics.sweep import window_s

    analyses = [c.crane.analysis for c in cases]
    duration = np.array([a.duration_s for a in analyses])
    window = window_s(np.array([c.drive.speed_rad_s for c in cases]),
                      np.array([c.drive.acceleration_rad_s2 for c in cases]),
                      np.array([c.drive.braking_rad_s2 for c in cases]),
                      np.array([max(a.coast_times_s) for a in analyses]),
                      np.array([a.damping_ratio for a in analyses]), duration, slowest_rad_s)
    return window, window > duration


@dataclass(frozen=True)
class _Sweep:
    """One search's result per case over time and t_B: the worst (`Worst`: t_B, q at
    t_max, t_max), where the continuous search ran and what it found."""

    worst: Worst
    searched: NDArray[np.bool_]
    continuous_coast_time_s: NDArray[np.float64]
    continuous_q: NDArray[np.float64]
    listed_q: NDArray[np.float64]
    """(cases, N + 1): q at t_max of the worst listed t_B alone."""


def _sweep(cases: Sequence[Case], mass: NDArray[np.float64], stiffness: NDArray[np.float64],
           load: NDArray[np.float64], slowest: NDArray[np.float64], dof: int,
           split: QuasiStaticSplit, window: NDArray[np.float64],
           extended: NDArray[np.bool_]) -> _Sweep:
    """The largest |q_dof| over time and t_B: the coast-time sweep on the whole N + 1
    system where no mode is frozen, else on the kept modes with the frozen ones' static
    share (`_frozen_sweeps`), so that q_dof has a direct term in φ̈."""
    from loadcheck.dynamics.sweep import Worst

    n, d = load.shape
    coast, q, t_max = np.zeros(n), np.zeros((n, d)), np.zeros(n)
    continuous_found = np.zeros(n, dtype=bool)
    searched = np.zeros(n, dtype=bool)
    c_coast, c_q = np.full(n, np.nan), np.full((n, d), np.nan)
    listed_q = np.zeros((n, d))
    for rows, kept in split.groups():
        chosen = [cases[i] for i in rows.tolist()]
        if kept is None:
            found = _screened_sweeps(chosen, mass[rows], stiffness[rows], load[rows],
                                     slowest[rows], dof)
        else:
            found = _frozen_sweeps(chosen, split, rows, dof, window[rows], extended[rows])
        w = found.worst()
        coast[rows], q[rows], t_max[rows] = w.coast_time_s, w.q, w.t_max_s
        listed_q[rows] = found.q_m[found.listed_worst_row]
        continuous_found[rows] = w.continuous
        searched[rows] = found.has_continuous
        c = found.continuous_case
        c_coast[rows[c]] = found.continuous_coast_time_s
        c_q[rows[c]] = found.continuous_q
    return _Sweep(Worst(coast, q, t_max, continuous_found), searched, c_coast, c_q, listed_q)


SCREENED = True
"""The continuous t_B search of x2 and x1 runs only where the Lipschitz screen leaves it
anything to find (`screened_worst_coast_time`; False: on the whole range, the reference)."""


def _screened_sweeps(cases: Sequence[Case], mass: NDArray[np.float64],
                     stiffness: NDArray[np.float64], load: NDArray[np.float64],
                     slowest: NDArray[np.float64], dof: int) -> CoastTimeSweeps:
    """The coast-time sweep of q_dof on all coupled modes: the listed t_B by
    `coast_time_sweeps`, the continuous search by `screened_worst_coast_time` (the same
    search on the parts of the range a rigorous bound leaves open)."""
    from dataclasses import replace

    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.sweep import coast_time_sweeps

    drives = [c.drive for c in cases]
    analyses = [c.crane.analysis for c in cases]
    if not SCREENED:
        return coast_time_sweeps(drives, analyses, mass, stiffness, load, slowest, dof)
    listed = coast_time_sweeps(drives, _discrete(analyses), mass, stiffness, load, slowest,
                               dof)
    low = np.array([min(a.coast_times_s) for a in analyses])
    high = np.array([max(a.coast_times_s) for a in analyses])
    wanted = np.array([a.coast_time_search == "continuous" for a in analyses]) & (high > low)
    n, d = load.shape
    coast, q, t_max = np.full(n, np.nan), np.full((n, d), np.nan), np.full(n, np.nan)
    profiles = np.array([c.drive.profile for c in cases])
    zeta = np.array([a.damping_ratio for a in analyses])
    owner = np.repeat(np.arange(n), np.diff(listed.starts))
    for profile in dict.fromkeys(profiles[wanted].tolist()):
        for z in np.unique(zeta[wanted & (profiles == profile)]).tolist():
            group = np.flatnonzero(wanted & (profiles == profile) & (zeta == z))
            position = np.full(n, -1, dtype=np.intp)
            position[group] = np.arange(group.size)
            rows = np.flatnonzero(position[owner] >= 0)
            chosen = [drives[i] for i in group.tolist()]
            jerk = (np.array([x.jerk_time_s for x in chosen]) if profile == "jerk_limited"
                    else None)
            found = _screened_coordinate(
                modal_system(mass[group], stiffness[group], z), load[group], profile,
                np.array([x.speed_rad_s for x in chosen]),
                np.array([x.acceleration_rad_s2 for x in chosen]), jerk, low[group],
                high[group], dof, listed.window_s[group],
                np.array([x.braking_rad_s2 for x in chosen]), position[owner[rows]],
                listed.coast_times_s[rows], np.abs(listed.q_m[rows, dof]))
            coast[group], (q[group], t_max[group]) = found.coast_time_s, found.kept
    searched = np.flatnonzero(wanted)
    return replace(listed, continuous_case=searched.astype(np.intp),
                   continuous_coast_time_s=coast[searched], continuous_q=q[searched],
                   continuous_t_max_s=t_max[searched])


def _screened_coordinate(system, load: NDArray[np.float64], profile: str,
                         speed: NDArray[np.float64], accel: NDArray[np.float64],
                         jerk: NDArray[np.float64] | None, low: NDArray[np.float64],
                         high: NDArray[np.float64], dof: int, window: NDArray[np.float64],
                         braking: NDArray[np.float64], listed_case: NDArray[np.intp],
                         listed_coast: NDArray[np.float64], listed_value: NDArray[np.float64]
                         ) -> ScreenedSearch:
    """`worst_coast_time` of q_dof behind the Lipschitz screen (`screened_search`); kept:
    (q at t_max, t_max)."""
    from loadcheck.dynamics.coast_time import coast_time_problem, worst_coast_time

    _n, low, high, periods, problem = coast_time_problem(
        system, load, profile, speed, accel, jerk, low, high, dof, window, braking)
    weights = np.zeros(load.shape)
    weights[:, dof] = 1.0
    require_settled_window(window, speed, accel, braking, high)
    moduli = phase_end_moduli(system, load, profile, speed, accel, jerk, braking)
    lipschitz = coast_time_lipschitz(
        system, load, weights, cycle_phase_variation(profile, speed, accel, jerk, braking),
        phase_rates=np.maximum(*moduli))
    curvature = coast_time_curvature(system, load, weights,
                                     phase_variation(profile, speed, braking, jerk))
    free = coast_time_curvature_free(
        system, weights, moduli,
        free_curvature_width(window, phase_lengths(profile, speed, accel, jerk, braking)))

    def evaluate(case: NDArray[np.intp], coast: NDArray[np.float64]):
        peak, value, _slope = problem(case, coast)
        return value, (peak.q, peak.t_max)

    def search_runs(owner: NDArray[np.intp], a: NDArray[np.float64], b: NDArray[np.float64]):
        found = worst_coast_time(system.take(owner), load[owner], profile, speed[owner],
                                 accel[owner], None if jerk is None else jerk[owner], a, b,
                                 dof, window[owner], deceleration_rad_s2=braking[owner])
        return (found.coast_time_s, np.abs(found.peak.value),
                (found.peak.q, found.peak.t_max))

    return screened_search(evaluate, search_runs, low, high, periods, lipschitz, listed_case,
                           listed_coast, listed_value, curvature, free)


def _frozen_sweeps(cases: Sequence[Case], split: QuasiStaticSplit, rows: NDArray[np.intp],
                   dof: int, window: NDArray[np.float64], extended: NDArray[np.bool_]
                   ) -> CoastTimeSweeps:
    """The sweep of q_dof for cases (rows of the split, equally many kept modes) whose
    high coupled modes enter quasi-statically: q_dof = w·ξ + c·φ̈ on the kept modes ξ
    (`QuasiStaticSplit.output`), its largest magnitude over time and t_B by
    `combination_sweeps` (both one-sided limits at φ̈'s jumps count), once over the
    listed t_B only and once with the continuous search, q at each t_max rebuilt
    (`_state_at`). As a `CoastTimeSweeps` of one listed row per case (the listed worst)."""
    from loadcheck.dynamics.combination import combination_sweeps
    from loadcheck.dynamics.sweep import CoastTimeSweeps

    mass, stiffness, load = split.reduced(rows)
    weights = np.zeros((rows.size, split.n_dof))
    weights[:, dof] = 1.0
    on_modes, direct = split.output(rows, weights)
    drives = [c.drive for c in cases]
    analyses = [c.crane.analysis for c in cases]
    listed_only = _discrete(analyses)
    found = combination_sweeps(drives, analyses, mass, stiffness, load, on_modes,
                               {"q": direct}, window)["q"]
    listed = combination_sweeps(drives, listed_only, mass, stiffness, load, on_modes,
                                {"q": direct}, window)["q"]
    q_found = _state_at(cases, split, rows, found.coast_time_s, found.t_max, found.value,
                        on_modes, direct)
    q_listed = _state_at(cases, split, rows, listed.coast_time_s, listed.t_max,
                         listed.value, on_modes, direct)
    spread = np.array([max(a.coast_times_s) > min(a.coast_times_s) for a in analyses])
    searched = np.flatnonzero(np.array([a.coast_time_search == "continuous"
                                        for a in analyses]) & spread)
    return CoastTimeSweeps(
        dof=dof, coast_times_s=listed.coast_time_s, q_m=q_listed, t_max_s=listed.t_max,
        starts=np.arange(rows.size + 1, dtype=np.intp), window_s=window,
        window_extended=extended, continuous_case=searched.astype(np.intp),
        continuous_coast_time_s=found.coast_time_s[searched],
        continuous_q=q_found[searched], continuous_t_max_s=found.t_max[searched])


def _discrete(analyses: Sequence) -> list:
    """The analysis settings with the listed coast times only (one copy per distinct)."""
    copies: dict[int, object] = {}
    out = []
    for a in analyses:
        if id(a) not in copies:
            copies[id(a)] = a.model_copy(update={"coast_time_search": "discrete"})
        out.append(copies[id(a)])
    return out


def _state_at(cases: Sequence[Case], split: QuasiStaticSplit, rows: NDArray[np.intp],
              coast_time_s: NDArray[np.float64], times_s: NDArray[np.float64],
              value: NDArray[np.float64], on_modes: NDArray[np.float64],
              direct: NDArray[np.float64]) -> NDArray[np.float64]:
    """q (rows, N + 1) at each case's (t_B, t) of a search on the kept modes, the frozen
    modes at their static response (`QuasiStaticSplit.state`). At a jump of φ̈ the
    one-sided limit is the one whose output w·ξ + c·φ̈ is the search's ``value``."""
    from loadcheck.dynamics import modal_system, response

    mass, stiffness, load = split.reduced(rows)
    out = np.zeros((rows.size, split.n_dof))
    zeta = np.array([c.crane.analysis.damping_ratio for c in cases])
    for part, excitation in _cycles(cases, coast_time_s):
        for z in np.unique(zeta[part]).tolist():
            g = part[zeta[part] == z]
            where = np.flatnonzero(np.isin(part, g))
            system = modal_system(mass[g], stiffness[g], z)
            e = excitation.take(where)
            xi = response(system, load[g], e, times_s[g][:, None])[0][:, :, 0]
            right, left = _one_sided(e, times_s[g])
            y = np.einsum("nk,nk->n", on_modes[g], xi)
            use_left = np.abs(y + direct[g] * left - value[g]) < np.abs(
                y + direct[g] * right - value[g])
            out[g] = split.state(rows[g], xi, np.where(use_left, left, right))
    return out


def _cycles(cases: Sequence[Case], coast_time_s: NDArray[np.float64]):
    """(rows, φ̈ excitation of those rows at their t_B), one per drive profile."""
    from loadcheck.dynamics import slewing_acceleration

    profiles = [c.drive.profile for c in cases]
    for profile in dict.fromkeys(profiles):
        rows = np.array([i for i, p in enumerate(profiles) if p == profile], dtype=np.intp)
        drives = [cases[i].drive for i in rows.tolist()]
        jerk = (np.array([d.jerk_time_s for d in drives]) if profile == "jerk_limited"
                else None)
        yield rows, slewing_acceleration(
            profile, np.array([d.speed_rad_s for d in drives]),
            np.array([d.acceleration_rad_s2 for d in drives]), coast_time_s[rows], jerk,
            deceleration_rad_s2=np.array([d.braking_rad_s2 for d in drives]))


def _one_sided(excitation, times_s: NDArray[np.float64]
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(φ̈(t+), φ̈(t−)) of each case at its time (0 before the first knot)."""
    t = times_s[:, None]
    pick = np.arange(times_s.size)
    out = []
    for k in (np.sum(excitation.t_knots <= t, axis=1) - 1,
              np.sum(excitation.t_knots < t, axis=1) - 1):
        kk = np.maximum(k, 0)
        value = (excitation.values[pick, kk] + excitation.slopes[pick, kk]
                 * (times_s - excitation.t_knots[pick, kk]))
        out.append(np.where(k >= 0, value, 0.0))
    return out[0], out[1]


def _damping_at(cases: Sequence[Case], model: NModeModel, mass: NDArray[np.float64],
                stiffness: NDArray[np.float64], load: NDArray[np.float64],
                j_s: NDArray[np.float64], coast_time_s: NDArray[np.float64],
                times_s: NDArray[np.float64]
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(q̇ at the given time of each case's cycle at its t_B, the ring torque's damping-force
    weights v on q̇ under its damping ratio: `ModalSystem.damping_force_weights`), both 0
    where ζ = 0."""
    from loadcheck.dynamics import modal_system, response

    n, d = load.shape
    q_dot, rates = np.zeros((n, d)), np.zeros((n, d))
    zeta = np.array([c.crane.analysis.damping_ratio for c in cases])
    elastic = model.torque_coefficients(j_s)[0]
    for rows, excitation in _cycles(cases, coast_time_s):
        for z in np.unique(zeta[rows]).tolist():
            if z == 0:
                continue
            pick = np.flatnonzero(zeta[rows] == z)
            at = rows[pick]
            system = modal_system(mass[at], stiffness[at], z)
            rates[at] = system.damping_force_weights(elastic[at])
            _q, rate = response(system, load[at], excitation.take(pick), times_s[at, None])
            q_dot[at] = rate[:, :, 0]
    return q_dot, rates


def _angular_acceleration(cases: Sequence[Case], coast_time_s: NDArray[np.float64],
                          times_s: NDArray[np.float64]) -> NDArray[np.float64]:
    """φ̈ at the given time of each case's slewing cycle (its worst t_B), right-continuous."""
    out = np.zeros(len(cases))
    for rows, excitation in _cycles(cases, coast_time_s):
        out[rows] = _one_sided(excitation, times_s[rows])[0]
    return out


def _ring_and_drive_torques(cases: Sequence[Case], model: NModeModel,
                            mass: NDArray[np.float64], stiffness: NDArray[np.float64],
                            load: NDArray[np.float64], j_s: NDArray[np.float64],
                            window_s: NDArray[np.float64], split: QuasiStaticSplit
                            ) -> dict[str, NDArray[np.float64]]:
    """The slewing-ring torque T_ring = (J_s − Σ Γ_i²)·φ̈ − Σ Γ_i·ω_i²·η_i − r·(1 − Σ p_i)·
    k1·x1 − f_d (every mode, those with φ_i(s) = 0 too; f_d the damping forces, where
    ζ > 0: `NModeModel.ring_torque`) and the drive torque T_ring + J_drive·φ̈,
    each its largest magnitude over time and coast time with its t_B and time
    (`loadcheck.dynamics.combination`); on the kept coupled modes with the frozen ones'
    static share where the split froze any."""
    n = len(cases)
    on_state, direct = model.torque_coefficients(j_s)
    j_drive = np.array([c.crane.masses.drive_inertia_kg_m2 for c in cases])
    names = ("value", "coast_time_s", "t_max")
    out = {name: {part: np.zeros(n) for part in names} for name in ("ring", "drive")}
    for rows, kept in split.groups():
        chosen = [cases[i] for i in rows.tolist()]
        if kept is None:
            m, k, b, w, c = mass[rows], stiffness[rows], load[rows], on_state[rows], direct[rows]
        else:
            m, k, b = split.reduced(rows)
            w, c = split.output(rows, on_state[rows], direct[rows])
        # without J_drive the drive torque is the ring torque: searched once
        weights = ({"ring": c} if not np.any(j_drive[rows]) else
                   {"ring": c, "drive": c + j_drive[rows]})
        found = _screened_combinations([x.drive for x in chosen],
                                       [x.crane.analysis for x in chosen], m, k, b, w,
                                       weights, window_s[rows])
        found.setdefault("drive", found["ring"])
        for name in ("ring", "drive"):
            for part in names:
                out[name][part][rows] = getattr(found[name], part)
    ring, drive = out["ring"], out["drive"]
    return {"slewing_ring_torque_nm": ring["value"],
            "coast_time_ring_torque_s": ring["coast_time_s"],
            "t_ring_torque_s": ring["t_max"], "drive_torque_nm": drive["value"],
            "coast_time_drive_torque_s": drive["coast_time_s"],
            "t_drive_torque_s": drive["t_max"]}


def _screened_combinations(drives: Sequence, analyses: Sequence, mass: NDArray[np.float64],
                           stiffness: NDArray[np.float64], load: NDArray[np.float64],
                           weights: NDArray[np.float64],
                           excitation_weights: dict[str, NDArray[np.float64]],
                           window: NDArray[np.float64]) -> dict:
    """`combination_sweeps` (the largest |w·q + v·q̇ + c·φ̈| over time and t_B, per named
    c; ``weights`` w elastic forces, v their damping forces under each group's damping
    ratio, `ModalSystem.damping_force_weights`) with the continuous t_B search behind the
    Lipschitz screen (`screened_search`): the listed t_B evaluated exactly, the search on
    the runs of t_B the screen leaves open."""
    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.coast_time import earliest_top_rows
    from loadcheck.dynamics.combination import (
        CombinationSweep,
        combination_problem,
        combination_sweep,
        combination_sweeps,
        cycle_groups,
    )

    if not SCREENED:
        return combination_sweeps(drives, analyses, mass, stiffness, load, weights,
                                  excitation_weights, window, damping_forces=True)
    n = len(drives)
    out = {name: CombinationSweep(np.zeros(n), np.zeros(n), np.zeros(n))
           for name in excitation_weights}
    for zeta, idx, cycles in cycle_groups(drives, analyses):
        members = idx.tolist()
        profile, speed, accel = cycles.profile, cycles.speed_rad_s, cycles.acceleration_rad_s2
        jerk, braking = cycles.jerk_time_s, cycles.deceleration_rad_s2
        system = modal_system(mass[idx], stiffness[idx], zeta)
        b, w, t_end = load[idx], weights[idx], window[idx]
        rates = system.damping_force_weights(w) if zeta > 0 else None
        listed = [np.asarray(analyses[i].coast_times_s, dtype=float) for i in members]
        low = np.array([t.min() for t in listed])
        high = np.array([t.max() for t in listed])
        wanted = np.array([analyses[i].coast_time_search == "continuous"
                           for i in members]) & (high > low)
        listed_case = np.repeat(np.arange(idx.size), [t.size for t in listed])
        listed_coast = np.concatenate(listed)
        omega = np.max(system.natural_frequencies_rad_s, axis=1)
        periods = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
        require_settled_window(t_end[wanted], speed[wanted], accel[wanted], braking[wanted],
                               high[wanted])
        moduli = phase_end_moduli(system, b, profile, speed, accel, jerk, braking)
        lipschitz = coast_time_lipschitz(
            system, b, w, cycle_phase_variation(profile, speed, accel, jerk, braking), rates,
            np.maximum(*moduli))
        free = coast_time_curvature_free(
            system, w, moduli,
            free_curvature_width(t_end, phase_lengths(profile, speed, accel, jerk, braking)),
            rates)
        for name, weight in excitation_weights.items():
            c = np.asarray(weight, dtype=float)[idx]
            problem = combination_problem(system, b, cycles, w, c, t_end, rates)
            at_listed, magnitude, _slope = problem(listed_case, listed_coast)
            row = earliest_top_rows(listed_case, listed_coast, magnitude, idx.size)
            value = at_listed.value[row].copy()
            coast = listed_coast[row].copy()
            t_max = at_listed.t_max[row].copy()
            if np.any(wanted):
                sub = np.flatnonzero(wanted)
                position = np.full(idx.size, -1, dtype=np.intp)
                position[sub] = np.arange(sub.size)
                on = position[listed_case] >= 0

                def evaluate(case, t_b, sub=sub, problem=problem):
                    found, size, _ = problem(sub[case], t_b)
                    return size, (found.value, found.t_max)

                def search_runs(owner, a, b_, sub=sub, c=c, system=system, b=b,
                                cycles=cycles, w=w, t_end=t_end, rates=rates):
                    k = sub[owner]
                    found = combination_sweep(system.take(k), b[k], cycles.take(k), w[k],
                                              c[k], t_end[k],
                                              [np.array([x, y]) for x, y in zip(a, b_,
                                                                                 strict=True)],
                                              True, None if rates is None else rates[k])
                    return found.coast_time_s, np.abs(found.value), (found.value, found.t_max)

                top = screened_search(evaluate, search_runs, low[sub], high[sub],
                                      periods[sub], lipschitz[sub],
                                      position[listed_case[on]], listed_coast[on],
                                      magnitude[on], None, free.take(sub))
                coast[sub] = top.coast_time_s
                value[sub], t_max[sub] = top.kept
            out[name].value[idx], out[name].coast_time_s[idx] = value, coast
            out[name].t_max[idx] = t_max
    return out


def _mode_table(structure: StructureModes, shares: NDArray[np.float64],
                radius_m: NDArray[np.float64], i: int) -> Table:
    """Per structure mode of case i: ω, φ(s), Γ, p_i and its share of x2 at t_max (the
    report plots p_i over the mode number)."""
    omega, phi, gamma = structure.omega_rad_s[i], structure.phi_s[i], structure.gamma[i]
    p = structure.participation(radius_m[i:i + 1])[0]
    rows = [[k + 1, float(omega[k]), float(phi[k]), float(gamma[k]), float(p[k]),
             float(shares[i, k])] for k in range(structure.n_modes)]
    return Table.model_construct(
        title="N-mode vibration model: the structure modes, their participation p_i and "
              "their share of the suspension point's deflection at t_max",
        columns=["mode", "ω", "φ(s)", "Γ", "participation p_i", "share of x2(t_max)"],
        units=["1", "rad/s", "1/√kg", "√kg·m", "1", "1"],
        rows=rows,
        plot_columns=["participation p_i"],
    )
