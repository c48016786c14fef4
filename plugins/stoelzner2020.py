"""Built-in plugin: the vibration model of Stölzner et al. (2020), method id ``stoelzner2020``.

The base-excited two-mass model of the paper's §3 (`loadcheck.dynamics.vibration_model`):
k1 = m1·g/l, m2 and k2 identified from the crane's natural frequencies ω1 < √(g/l) < ω2,
the slewing gear imposing x_A(t) = r·φ(t) with the drive's motion profile (acceleration
for t_a = ω/ω̇, coast for t_B, deceleration for t_a, then rest, simulated for
``analysis.duration_s``). The solver `loadcheck.dynamics` gives x1(t), x2(t) exactly and
t_max, the time of the largest |x2|, to machine precision.

Every factor is relative to the quasi-static response under the largest angular
acceleration of the drive's profile, a_max (ω̇ for ``rectangular``, ω/(t_a − t_j) for
``jerk_limited``): x1,m = −m1·r·a_max/k1, x2,m = −(m1 + m2)·r·a_max/k2 — dynamic
amplification only, as ISO 8686's Φ5. For a rectangular profile a_max = ω̇ and these are
the paper's eqs. 7–10 at a_m = r·ω̇.

- Φ5,s = |x2(t_max)/x2,m| (eq. 9), t_max the time of the largest |x2| over the cycle and
  the worst coast time t_B (the structure governs, as in the paper's Table 2). If t_max
  falls where the boom swings against the acceleration, x2 and x2,m have opposite signs;
  the magnitude is the factor on the inertia forces acting in that direction.
- Φ5,p = sign(x2/x2,m)·x1(t_max)/x1,m (eq. 10) — the load's swing at the structure's
  worst instant, relative to the structure's direction then; signed. It is the hoist
  load's factor of the simultaneous load set (role ``load_inertia_simultaneous``): what a
  combination takes together with Φ5,s.
- Φ5,p,peak = max over time and t_B of |x1(t)|/|x1,m| — the hoist load's own peak, with
  its own t_B and time (role ``load_inertia``): it sets the hoist load's factored force
  and its check. The load's swing peaks at other instants than the boom tip's.

- The slewing-ring torque T_ring = (J_s − m2·r²)·φ̈ − r·k2·x2 − r·f_d (J_s = Σ m_i·r_i²
  without J_drive; the structure the model stands for, signs as eq. 3; f_d = Σ(C·q̇) the
  damping forces of the modal damping ratio ζ on both masses, 0 for ζ = 0: the rate of
  the turned parts' angular momentum, `ModalSystem.damping_force_weights`) and the drive torque
  T_ring + J_drive·φ̈: each its largest magnitude over time and coast time, with its own
  t_B and time (`loadcheck.dynamics.combination`). The core checks the ring torque
  against Φ5 assumed × the rigid-body torque without J_drive on the static basis, and
  the drive torque against the drive's limit (validity).

With ``analysis.coast_time_search = 'continuous'`` both worst t_B (of |x2| and of |x1|)
are also searched between the smallest and largest listed value
(`loadcheck.dynamics.coast_time`). Φ5 = 1 on the centrifugal forces (paper §3, last
paragraphs); the core builds the forces and torques. The coast-time sweep is the one
both dynamic methods share (`loadcheck.dynamics.sweep`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from loadcheck import (
    ANALYSIS_SETTINGS,
    Case,
    Column,
    CraneDefinition,
    Drive,
    Figure,
    LoadSummary,
    Marker,
    MethodDescriptor,
    ResolvedConfiguration,
    ResultBatch,
    Series,
    Span,
    Table,
    case_record,
    configurations_of,
    hookimpl,
)
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, TwoMassParameters, rope_stiffness

if TYPE_CHECKING:
    from loadcheck.dynamics.combination import CombinationSweep
    from loadcheck.dynamics.sweep import CoastTimeSweep, CoastTimeSweeps

METHOD_ID = "stoelzner2020"
SOURCE = "Stölzner et al. (2020)"
TITLE = (
    "Vibration model of Stölzner, Kleeberger, Moll, Fottner: Investigation of the dynamic "
    "loads on tower cranes during slewing operations, SIMULTECH 2020"
)
CLAUSES = {
    "rope": "eq. 1 (k1 = m1·g/l)",
    "model": "§3, eq. 3 (base-excited two-mass model)",
    "identification": "§3, eqs. 4–6 (m2, k2 from ω1, ω2; eq. 6 in the corrected form)",
    "quasi_static": "§3, eqs. 7–8 (x1,m, x2,m; eq. 7 with k1 for the misprinted k2), at the "
                    "profile's largest acceleration a_max",
    "structure": "§3, eq. 9 (Φ5,s)",
    "load": "§3, eq. 10 (Φ5,p)",
    "load_peak": "§3, eq. 3: the hoist load's own peak max|x1(t)|/|x1,m| (loadcheck)",
    "ring": "§3, eq. 3: the slewing-ring torque (J_s − m2·r²)·φ̈ − r·k2·x2 − r·f_d, f_d the "
            "damping forces (loadcheck)",
    "drive": "§3, eq. 3: the drive torque (J_s − m2·r² + J_drive)·φ̈ − r·k2·x2 − r·f_d "
             "(loadcheck)",
    "cycle": "§4.1, Figure 4 (acceleration, coast t_B, deceleration; 60 s simulated)",
    "centrifugal": "§3, last paragraph (Φ5 = 1 on centrifugal forces, as in ISO 8686-3)",
}
DESCRIPTION = (
    "Base-excited two-mass model of Stölzner et al. (2020) §3: k1 = m1·g/l, m2 and k2 from "
    "the crane's natural frequencies ω1 < √(g/l) < ω2, the slewing gear imposing the "
    "drive's motion profile (acceleration, coast t_B, deceleration, rest). The exact "
    "response gives t_max, the time of the largest suspension-point deflection |x2|, and "
    "Φ5,s = |x2(t_max)/x2,m| on the structure's inertia forces; the hoist load's own peak "
    "Φ5,p,peak = max|x1(t)|/|x1,m| over time and coast time on its inertia force; Φ5,p = "
    "x1(t_max)/x1,m (signed) beside Φ5,s in the simultaneous load set; Φ5 = 1 on "
    "centrifugal forces. Every factor is relative to the quasi-static response at the "
    "profile's largest acceleration a_max."
)
FIGURE_POINTS = 600


def case_parameters(configurations: Sequence[ResolvedConfiguration]) -> TwoMassParameters:
    """m1, k1 (eq. 1), m2, k2 of a sequence of configurations: k2, m2 as the configuration
    carries them (given, interpolated, or identified from ω1, ω2 by eqs. 4–6)."""
    m1 = np.array([c.load_kg for c in configurations], dtype=float)
    k1 = rope_stiffness(m1, [c.rope_length_m for c in configurations])
    m2 = np.array([c.structure_mass_kg for c in configurations], dtype=float)
    k2 = np.array([c.structure_stiffness_n_per_m for c in configurations], dtype=float)
    return TwoMassParameters(m1, k1, m2, k2)


def vibration_model_sweeps(cases: Sequence[Case]) -> tuple[TwoMassParameters,
                                                           CoastTimeSweeps]:
    """The coast-time sweep of x2 (the suspension point) for every case, and the model's
    parameters: the vibration model of eq. 3 over each case's slewing cycles."""
    parameters = case_parameters([c.configuration for c in cases])
    return parameters, _sweeps(cases, parameters, STRUCTURE)


def _column(unit: str, description: str, clause_key: str) -> Column:
    return Column(unit=unit, description=description, source_document=SOURCE,
                  clause=CLAUSES[clause_key])


FACTORS = {
    "phi5_structure": _column(
        "1", "Φ5,s = |x2(t_max)/x2,m| on the structure's inertia forces: the largest "
        "suspension-point deflection over its quasi-static value at a_max, at the worst "
        "coast time t_B (coast_time_s)", "structure"),
    "phi5_load_peak": _column(
        "1", "Φ5,p,peak = max|x1(t)|/|x1,m| over time and coast time, the hoist load's own "
        "peak swing over its quasi-static value at a_max, on the hoist load's inertia force "
        "(its t_B and time: coast_time_load_peak_s, t_load_peak_s)", "load_peak"),
    "phi5_load": _column(
        "1", "Φ5,p = sign(x2/x2,m)·x1(t_max)/x1,m, the load's swing at the structure's worst "
        "instant, relative to the structure's direction then (negative: the load pulls "
        "against it); the hoist load's factor of the simultaneous load set, same t_B",
        "load"),
    "phi5_centrifugal": Column(
        unit="1", description="Φ5 = 1 on the centrifugal forces, the ISO 8686-3 value the "
        "paper keeps", source_document=SOURCE, clause=CLAUSES["centrifugal"],
        checked_against_licensed_text=False),
}
QUANTITIES = {
    "coast_time_s": _column("s", "worst coast time t_B, largest Φ5,s (listed values, or the "
                                 "continuous search between them)", "cycle"),
    "t_max_s": _column("s", "time of the largest |x2| at the worst t_B", "structure"),
    "rope_stiffness_n_per_m": _column("N/m", "k1 = m1·g/l", "rope"),
    "pendulum_frequency_rad_s": _column("rad/s", "√(g/l), between ω1 and ω2", "identification"),
    "x1_static_m": _column("m", "x1,m = −m1·r·a_max/k1, quasi-static swing of the load",
                           "quasi_static"),
    "coast_time_load_peak_s": _column("s", "coast time t_B of the hoist load's own peak",
                                      "load_peak"),
    "slewing_ring_torque_nm": _column(
        "N·m", "T_ring = (J_s − m2·r²)·φ̈ − r·k2·x2 − r·f_d (J_s = Σ m_i·r_i², no J_drive; "
        "f_d the damping forces, 0 for ζ = 0; signs as eq. 3), largest over time and t_B, "
        "signed", "ring"),
    "coast_time_ring_torque_s": _column("s", "t_B of the largest T_ring", "ring"),
    "t_ring_torque_s": _column("s", "time of the largest T_ring", "ring"),
    "drive_torque_nm": _column(
        "N·m", "T_ring + J_drive·φ̈, the drive torque the motion needs, largest over time "
        "and t_B, signed; checked against the drive torque limit (validity)", "drive"),
    "coast_time_drive_torque_s": _column("s", "t_B of the largest drive torque", "drive"),
    "t_drive_torque_s": _column("s", "time of the largest drive torque", "drive"),
    "t_load_peak_s": _column("s", "time of the hoist load's own peak |x1|", "load_peak"),
    "x1_at_t_max_m": _column("m", "x1(t_max), the load's swing at the worst instant", "load"),
    "x2_at_t_max_m": _column("m", "x2(t_max), the largest boom-tip deflection", "structure"),
    "simulated_duration_s": _column("s", "window searched for t_max (analysis.duration_s or "
                                         "longer)", "cycle"),
    "coast_time_continuous_s": _column(
        "s", "worst t_B of the continuous search between the smallest and largest listed "
        "value", "cycle"),
    "phi5_structure_continuous": _column("1", "Φ5,s at the continuous search's worst t_B",
                                         "structure"),
    "phi5_structure_listed": _column(
        "1", "Φ5,s at the worst listed t_B alone (the discrete search's; below Φ5,s where "
        "the continuous search found a worse t_B between the listed ones)", "structure"),
}


@hookimpl
def loadcheck_register_methods(register: Callable[[MethodDescriptor], None]) -> None:
    register(
        MethodDescriptor(
            id=METHOD_ID,
            standard="Stölzner et al.",
            edition="2020",
            title=TITLE,
            clauses=tuple(CLAUSES.values()),
            evaluate=evaluate_cases,
            source_document=SOURCE,
            factors=FACTORS,
            roles={"structure_inertia": "phi5_structure", "load_inertia": "phi5_load_peak",
                   "load_inertia_simultaneous": "phi5_load",
                   "centrifugal": "phi5_centrifugal"},
            checked=("phi5_structure", "phi5_load_peak"),
            quantities=QUANTITIES,
            description=DESCRIPTION,
            analysis=frozenset(ANALYSIS_SETTINGS),
        )
    )


def factors_at(
    x1: NDArray[np.float64], x2: NDArray[np.float64], x1_static: float, x2_static: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Φ5,s = |x2/x2,m| and Φ5,p = sign(x2/x2,m)·x1/x1,m at t_max (eqs. 9–10)."""
    ratio_structure = x2 / x2_static
    direction = np.where(ratio_structure < 0, -1.0, 1.0)
    return np.abs(ratio_structure), direction * x1 / x1_static


def factor_pair(x1: float, x2: float, x1_static: float, x2_static: float
                ) -> tuple[float, float]:
    """`factors_at` of one instant."""
    ratio = x2 / x2_static
    return abs(ratio), (-1.0 if ratio < 0 else 1.0) * x1 / x1_static


def evaluate_cases(cases: Sequence[Case]) -> list[ResultBatch]:
    """Factors of every case as columns; all t_B sweeps of the batch run vectorised.

    Cases with the continuous t_B search come in a batch of their own, since only they
    have its two quantities. Cases with a `Case.checked_factor_limit` (``loadcheck tune``)
    get their factors alone (`_checked_factors`).
    """
    limited = [c for c in cases if c.checked_factor_limit is not None]
    if limited:
        full = [c for c in cases if c.checked_factor_limit is None]
        return [*_checked_factors(limited), *(evaluate_cases(full) if full else [])]
    parameters = case_parameters([c.configuration for c in cases])
    sweeps = _sweeps(cases, parameters, STRUCTURE)
    load_sweeps = _sweeps(cases, parameters, LOAD)
    a_peak = np.array([c.configuration.radius_m for c in cases]) * largest_accelerations(cases)
    x1_static, x2_static = parameters.quasi_static(a_peak)
    worst = sweeps.worst()
    phi_s, phi_p = factors_at(worst.q[:, LOAD], worst.q[:, STRUCTURE], x1_static, x2_static)
    load_worst = load_sweeps.worst()
    factors = {"phi5_structure": phi_s,
               "phi5_load_peak": np.abs(load_worst.q[:, LOAD] / x1_static),
               "phi5_load": phi_p,
               "phi5_centrifugal": np.ones(len(cases))}
    quantities = {
        "coast_time_s": worst.coast_time_s,
        "t_max_s": worst.t_max_s,
        "rope_stiffness_n_per_m": parameters.rope_stiffness_n_per_m,
        "pendulum_frequency_rad_s": np.array([c.configuration.pendulum_frequency_rad_s
                                              for c in cases]),
        "x1_static_m": x1_static,
        "x1_at_t_max_m": worst.q[:, LOAD],
        "x2_at_t_max_m": worst.q[:, STRUCTURE],
        "coast_time_load_peak_s": load_worst.coast_time_s,
        "t_load_peak_s": load_worst.t_max_s,
        "simulated_duration_s": sweeps.window_s,
    }
    torques, ring_warnings = ring_torques(cases, parameters, sweeps.window_s)
    quantities.update(torques)
    warnings = _warnings(cases, sweeps, np.abs(1.0 / x2_static))
    for i, message in ring_warnings.items():
        warnings.setdefault(i, []).append(message)

    def tables(i: int) -> list[Table]:
        return [_sweep_table(cases[i], parameters, i, sweeps[i], load_sweeps[i],
                             float(x1_static[i]), float(x2_static[i]))]

    searched = sweeps.has_continuous
    continuous = {"coast_time_continuous_s": np.full(len(cases), np.nan),
                  "phi5_structure_continuous": np.full(len(cases), np.nan),
                  "phi5_structure_listed": np.full(len(cases), np.nan)}
    c = sweeps.continuous_case
    continuous["coast_time_continuous_s"][c] = sweeps.continuous_coast_time_s
    continuous["phi5_structure_continuous"][c] = np.abs(
        sweeps.continuous_q[:, STRUCTURE] / x2_static[c])
    continuous["phi5_structure_listed"][c] = np.abs(
        sweeps.peak[sweeps.listed_worst_row[c]] / x2_static[c])
    batches = []
    for rows, extra in ((np.flatnonzero(~searched), {}),
                        (np.flatnonzero(searched), continuous)):
        if rows.size == 0:
            continue
        batches.append(ResultBatch(
            cases=[cases[i] for i in rows.tolist()],
            factors={n: v[rows] for n, v in factors.items()},
            quantities={n: v[rows] for n, v in (*quantities.items(), *extra.items())},
            warnings={k: warnings[i] for k, i in enumerate(rows.tolist()) if i in warnings},
            tables=lambda k, rows=rows: tables(int(rows[k]))))
    return batches


def _checked_factors(cases: Sequence[Case]) -> list[ResultBatch]:
    """The factors alone (no table or warning; of the quantities only the t_B of Φ5,s and
    Φ5,p,peak, coast_time_s and coast_time_load_peak_s, where the tuner looks first in a
    neighbouring case) of cases with a `Case.checked_factor_limit`. A case is decided
    first on Φ5,s at the listed t_B and the sweep's probes (lower bounds), then, where
    that left it open, on Φ5,p,peak likewise: over the limit there, its factors are those
    values (each a lower bound, one above the limit; Φ5,p,peak 0 where Φ5,s decided, with
    Φ5,s's t_B). Else Φ5,s is searched exactly, and Φ5,p,peak where Φ5,s stayed within
    (else the stage's value, a lower bound); within the limit both checked factors are
    the exact search's."""
    parameters = case_parameters([c.configuration for c in cases])
    limit = np.array([c.checked_factor_limit for c in cases], dtype=float)
    a_peak = np.array([c.configuration.radius_m for c in cases]) * largest_accelerations(cases)
    x1_static, x2_static = parameters.quasi_static(a_peak)
    n = len(cases)
    phi_s, phi_p, load_peak = np.zeros(n), np.zeros(n), np.zeros(n)
    coast, load_coast = np.zeros(n), np.zeros(n)
    first = np.flatnonzero(np.isfinite(limit))
    if first.size:  # both peaks at the listed t_B and the probes only (lower bounds): a
        some = [cases[i] for i in first.tolist()]  # case over the limit needs no search
        part = case_parameters([c.configuration for c in some])
        worst = _sweeps(some, part, STRUCTURE, limit[first] * np.abs(x2_static[first]),
                        False).worst()
        phi_s[first], phi_p[first] = factors_at(worst.q[:, LOAD], worst.q[:, STRUCTURE],
                                                x1_static[first], x2_static[first])
        coast[first] = load_coast[first] = worst.coast_time_s
        # the hoist load's stage only where Φ5,s left the case open (over the limit on
        # Φ5,s, it is decided: Φ5,p,peak stays 0, a lower bound, at Φ5,s's t_B)
        held = first[~(phi_s[first] > limit[first])]
        if held.size:
            some = [cases[i] for i in held.tolist()]
            load_worst = _sweeps(some, case_parameters([c.configuration for c in some]),
                                 LOAD, limit[held] * np.abs(x1_static[held]), False).worst()
            load_peak[held] = np.abs(load_worst.q[:, LOAD] / x1_static[held])
            load_coast[held] = load_worst.coast_time_s
    open_ = np.flatnonzero(~(phi_s > limit) & ~(load_peak > limit))
    # the searches, structure first, the hoist load's where still open; exact (no limit
    # handed on): the listed t_B and the probes of the first stage did not decide these
    # cases, and would not again
    if open_.size:
        some = [cases[i] for i in open_.tolist()]
        part = case_parameters([c.configuration for c in some])
        found = _sweeps(some, part, STRUCTURE).worst()
        phi_s[open_], phi_p[open_] = factors_at(found.q[:, LOAD], found.q[:, STRUCTURE],
                                                x1_static[open_], x2_static[open_])
        coast[open_] = found.coast_time_s
        rest = open_[~(phi_s[open_] > limit[open_])]
        if rest.size:
            some = [cases[i] for i in rest.tolist()]
            load = _sweeps(some, case_parameters([c.configuration for c in some]),
                           LOAD).worst()
            load_peak[rest] = np.abs(load.q[:, LOAD] / x1_static[rest])
            load_coast[rest] = load.coast_time_s
    return [ResultBatch(cases=list(cases), factors={
        "phi5_structure": phi_s, "phi5_load_peak": load_peak, "phi5_load": phi_p,
        "phi5_centrifugal": np.ones(len(cases))}, quantities={
        "coast_time_s": coast, "coast_time_load_peak_s": load_coast})]


def ring_inertia(case: Case) -> float:
    """J_s = Σ m_i·r_i² of the slewing structure, without J_drive (items at the load radius
    at r)."""
    crane = case.crane
    return crane.structure_inertia_at(case.configuration.radius_m) - (
        crane.masses.drive_inertia_kg_m2)


def ring_torques(cases: Sequence[Case], parameters: TwoMassParameters,
                 window_s: NDArray[np.float64]
                 ) -> tuple[dict[str, NDArray[np.float64]], dict[int, str]]:
    """The slewing-ring torque T_ring = (J_s − m2·r²)·φ̈ − r·k2·x2 − r·f_d (with damping
    its damping forces f_d: `combination_sweeps`' ``damping_forces``) and the drive torque
    T_ring + J_drive·φ̈ of every case, each its largest magnitude over time and coast time
    (signed) with its t_B and time (`loadcheck.dynamics.combination`), and the warnings
    where m2·r² > J_s (the identified mass exceeds what the mass table can turn: the
    frequencies and the mass table disagree)."""
    from loadcheck.dynamics.combination import combination_sweeps

    radius = np.array([c.configuration.radius_m for c in cases])
    j_s = np.empty(len(cases))
    known: dict[tuple[int, float], float] = {}  # the cases repeat a crane's radii
    for k, c in enumerate(cases):
        key = (id(c.crane), c.configuration.radius_m)
        if key not in known:
            known[key] = ring_inertia(c)
        j_s[k] = known[key]
    j_drive = np.array([c.crane.masses.drive_inertia_kg_m2 for c in cases])
    m2, k2 = parameters.structure_mass_kg, parameters.structure_stiffness_n_per_m
    weights = np.zeros((len(cases), 2))
    weights[:, STRUCTURE] = -radius * k2
    direct = j_s - m2 * radius**2
    found = combination_sweeps(
        [c.drive for c in cases], [c.crane.analysis for c in cases], parameters.mass_matrix(),
        parameters.stiffness_matrix(), parameters.load_vector(radius), weights,
        {"ring": direct, "drive": direct + j_drive}, window_s, damping_forces=True)
    warnings = {
        i: (f"m2·r² = {m2[i] * radius[i]**2:.4g} kg·m² exceeds J_s = Σ m_i·r_i² = "
            f"{j_s[i]:.4g} kg·m²: the natural frequencies and the mass table disagree, the "
            "slewing-ring torque from the model is doubtful")
        for i in np.flatnonzero(m2 * radius**2 > j_s).tolist()}
    return torque_quantities(found), warnings


def torque_quantities(found: Mapping[str, CombinationSweep]) -> dict[str, NDArray[np.float64]]:
    """The quantities of the ring and drive torque sweeps (`TORQUE_QUANTITIES`)."""
    ring, drive = found["ring"], found["drive"]
    return {"slewing_ring_torque_nm": ring.value, "coast_time_ring_torque_s": ring.coast_time_s,
            "t_ring_torque_s": ring.t_max, "drive_torque_nm": drive.value,
            "coast_time_drive_torque_s": drive.coast_time_s, "t_drive_torque_s": drive.t_max}


def largest_accelerations(cases: Sequence[Case]) -> NDArray[np.float64]:
    """a_max of every case's drive: the largest angular acceleration of its profile (once
    per distinct drive: a batch repeats a few)."""
    known: dict[int, float] = {}
    for c in cases:
        if id(c.drive) not in known:
            known[id(c.drive)] = c.drive.largest_acceleration_rad_s2
    return np.array([known[id(c.drive)] for c in cases])


def _sweeps(cases: Sequence[Case], parameters: TwoMassParameters, dof: int,
            decided_above: NDArray[np.float64] | None = None,
            search_undecided: bool = True) -> CoastTimeSweeps:
    """The coast-time sweep of eq. 3 for every case, searching the largest |q_dof|
    (x2 for the structure's factor, x1 for the hoist load's own peak); ``decided_above``
    and ``search_undecided`` as `coast_time_sweeps`'s."""
    from loadcheck.dynamics.sweep import coast_time_sweeps  # the solver, only when needed

    configurations = [c.configuration for c in cases]
    radius = np.array([c.radius_m for c in configurations])
    omega1 = np.array([c.omega1_rad_s for c in configurations])
    return coast_time_sweeps([c.drive for c in cases], [c.crane.analysis for c in cases],
                             parameters.mass_matrix(), parameters.stiffness_matrix(),
                             parameters.load_vector(radius), omega1, dof, decided_above,
                             search_undecided)


def _peaks_at(case: Case, parameters: TwoMassParameters, i: int, coast_times_s: list[float],
              window_s: float) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                        NDArray[np.float64]]:
    """(q at the largest |x2|, its time, the largest |x1|) of one case at the given t_B,
    evaluated as the continuous search evaluates them (`coast_time_problem`)."""
    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.coast_time import coast_time_problem

    one = TwoMassParameters(*(np.asarray(v)[i:i + 1] for v in (
        parameters.load_mass_kg, parameters.rope_stiffness_n_per_m,
        parameters.structure_mass_kg, parameters.structure_stiffness_n_per_m)))
    system = modal_system(one.mass_matrix(), one.stiffness_matrix(),
                          case.crane.analysis.damping_ratio)
    drive = case.drive
    jerk = drive.jerk_time_s if drive.profile == "jerk_limited" else None
    coast = np.asarray(coast_times_s, dtype=float)
    rows = np.zeros(coast.size, dtype=np.intp)
    peaks = []
    for dof in (STRUCTURE, LOAD):
        *_, evaluate = coast_time_problem(
            system, one.load_vector([case.configuration.radius_m]), drive.profile,
            drive.speed_rad_s, drive.acceleration_rad_s2, jerk, coast.min(), coast.max(), dof,
            window_s, deceleration_rad_s2=drive.braking_rad_s2)
        peaks.append(evaluate(rows, coast)[0])
    structure, swing = peaks
    return structure.q, structure.t_max, np.abs(swing.value)


def _sweep_table(case: Case, parameters: TwoMassParameters, i: int, sweep: CoastTimeSweep,
                 load_sweep: CoastTimeSweep, x1_static: float, x2_static: float) -> Table:
    """Φ5,s, Φ5,p (at t_max), the hoist load's own peak and t_max over the listed t_B of one
    case, and at the continuous searches' worst t_B (the structure's, the load's), if they
    ran."""
    sweep_s, sweep_p = factors_at(sweep.q_m[:, LOAD], sweep.q_m[:, STRUCTURE],
                                  x1_static, x2_static)
    own = np.abs(load_sweep.q_m[:, LOAD] / x1_static)
    rows = np.column_stack([sweep.coast_times_s, sweep_s, sweep_p, own,
                            sweep.t_max_s]).tolist()
    extra = [found[0] for found in (sweep.continuous, load_sweep.continuous)
             if found is not None]
    if extra:
        q, t_max, swing = _peaks_at(case, parameters, i, extra, sweep.window_s)
        for k, t_b in enumerate(extra):
            c_s, c_p = factor_pair(float(q[k, LOAD]), float(q[k, STRUCTURE]), x1_static,
                                   x2_static)
            rows.append([t_b, c_s, c_p, float(swing[k]) / abs(x1_static), float(t_max[k])])
    rows.sort(key=lambda r: r[0])
    searched = sweep.continuous is not None or load_sweep.continuous is not None
    return Table.model_construct(
        title="Vibration model: dynamic factors over the coast time t_B"
        + (" (with the continuous searches' worst t_B)" if searched else ""),
        columns=["coast time t_B", "phi5_structure", "phi5_load", "phi5_load_peak", "t_max"],
        units=["s", "1", "1", "1", "s"],
        rows=rows,
        plot_columns=["phi5_structure", "phi5_load_peak"],
    )


def _warnings(cases: Sequence[Case], sweeps: CoastTimeSweeps, scale: NDArray[np.float64]
              ) -> dict[int, list[str]]:
    """By case: the lengthened window, and the reduction notes of a crane given by its
    structure modes."""
    from loadcheck.dynamics.sweep import PERIODS_AFTER_MOTION

    out: dict[int, list[str]] = {}
    for i in np.flatnonzero(sweeps.window_extended).tolist():
        analysis = cases[i].crane.analysis
        out.setdefault(i, []).append(
            f"analysis.duration_s = {analysis.duration_s:g} s does not hold the longest motion "
            f"and {PERIODS_AFTER_MOTION} periods 2π/ω1 after it; simulated a longer window")
    for i, case in enumerate(cases):  # a crane given by its structure modes (issue 22)
        c = case.configuration
        if c.structure_modes and c.coupled_modes:
            from loadcheck.dynamics.structure_modes import first_mode_share, reduction_notes

            share = float(first_mode_share([[m.gamma for m in c.structure_modes]])[0])
            out.setdefault(i, []).extend(
                reduction_notes(share, *c.coupled_modes, len(c.structure_modes)))
    return out


# --------------------------------------------------------------------------- report figure


@hookimpl
def loadcheck_report_figures(method_id: str, summary: LoadSummary) -> list[Figure] | None:
    """x2(t) for every listed t_B with the quasi-static ±x2,m (paper Fig. 5), and x1(t),
    x2(t) at the worst t_B (paper Fig. 8), both of the governing case of the largest
    suspension-point deflection (`MethodResults.load_effects`)."""
    if method_id != METHOD_ID:
        return None
    results = summary.method_results(method_id)
    governing = next((e.case for e in results.load_effects
                      if e.quantity == "suspension-point deflection"), results.governing_case)
    if governing is None:
        return None
    worst = case_record(summary, method_id, governing)
    crane = summary.crane
    configuration = next(c for c in configurations_of(crane) if c.name == worst.configuration)
    drive = next(d for d in crane.drives if d.name == worst.drive)
    coast = worst.quantities["coast_time_s"].value
    window = worst.quantities["simulated_duration_s"].value
    times, x1, x2 = time_history(crane, configuration, drive, coast, window)
    t_a = drive.acceleration_time_s
    t_max = worst.quantities["t_max_s"].value
    return [
        coast_time_figure(crane, configuration, drive, worst.configuration, worst.drive,
                          coast, window),
        Figure(
            title=f"Vibration model, {worst.configuration}, {worst.drive}, t_B = {coast:g} s",
            x_label="time t", x_unit="s", y_label="lateral displacement", y_unit="m",
            series=[
                Series(label="x2, boom tip (load suspension point)", x=times.tolist(),
                       y=x2.tolist()),
                Series(label="x1, hoist load relative to the boom tip", x=times.tolist(),
                       y=x1.tolist()),
            ],
            markers=[Marker(label="t_max", x=t_max)],
            spans=[
                span
                for span in (
                    Span(label="acceleration", x_start=0.0, x_end=t_a),
                    Span(label="coast", x_start=t_a, x_end=t_a + coast),
                    Span(label="deceleration", x_start=t_a + coast,
                         x_end=t_a + coast + drive.deceleration_time_s),
                )
                if span.x_end > span.x_start
            ],
            caption=(
                f"Φ5,s = {worst.factors['phi5_structure'].value:.3f}, "
                f"Φ5,p = {worst.factors['phi5_load'].value:.3f} at t_max, the hoist load's own "
                f"peak Φ5,p,peak = {worst.factors['phi5_load_peak'].value:.3f}: the case with "
                "the largest suspension-point deflection of the run "
                "(cf. Stölzner et al. 2020, Figure 8)."
            ),
        )
    ]


def time_history(
    crane: CraneDefinition,
    configuration: ResolvedConfiguration,
    drive: Drive,
    coast_time_s: float,
    window_s: float,
    n_times: int = FIGURE_POINTS,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Times, x1(t) and x2(t) of one slewing cycle, exact, over [0, window]."""
    from loadcheck.dynamics import modal_system, response, slewing_acceleration
    p = case_parameters([configuration])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), crane.analysis.damping_ratio)
    jerk = drive.jerk_time_s if drive.profile == "jerk_limited" else None
    excitation = slewing_acceleration(drive.profile, drive.speed_rad_s,
                                      drive.acceleration_rad_s2, coast_time_s, jerk,
                                      deceleration_rad_s2=drive.braking_rad_s2)
    times = np.linspace(0.0, window_s, n_times)
    q, _ = response(system, p.load_vector(configuration.radius_m), excitation, times)
    return times, q[0, LOAD], q[0, STRUCTURE]


# --------------------------------------------------------------------------- figure 5

FIGURE5_MAX_COAST_TIMES = 11
"""At most this many t_B curves in the coast-time figure (evenly chosen, the worst among
them); more would be unreadable."""


def figure5_coast_times(listed: Sequence[float], worst: float,
                        limit: int = FIGURE5_MAX_COAST_TIMES) -> list[float]:
    """The t_B to draw: every listed one, or `limit` of them evenly spread with the worst."""
    times = sorted(dict.fromkeys(float(t) for t in listed))
    if len(times) > limit:
        picks = {times[round(i * (len(times) - 1) / (limit - 2))] for i in range(limit - 1)}
        times = sorted(picks)
    if worst not in times:
        times = sorted([*times, float(worst)])
    return times


def quasi_static_x2_m(configuration: ResolvedConfiguration, drive: Drive) -> float:
    """x2,m = −(m1 + m2)·r·a_max/k2 (eq. 8 at the profile's largest acceleration)."""
    a_m = configuration.radius_m * drive.largest_acceleration_rad_s2
    return (-(configuration.load_kg + configuration.structure_mass_kg) * a_m
            / configuration.structure_stiffness_n_per_m)


def coast_time_figure(crane: CraneDefinition, configuration: ResolvedConfiguration,
                      drive: Drive,
                      configuration_name: str, drive_name: str, worst_coast_s: float,
                      window_s: float) -> Figure:
    """x2(t) for every listed coast time t_B with the quasi-static ±x2,m lines of the
    rigid-body approach (Stölzner et al. 2020, Figure 5)."""
    listed = crane.analysis.coast_times_s
    times_b = figure5_coast_times(listed, worst_coast_s)
    series = []
    for t_b in times_b:
        times, _x1, x2 = time_history(crane, configuration, drive, t_b, window_s)
        label = f"t_B = {t_b:g} s" + (" (worst)" if t_b == worst_coast_s else "")
        series.append(Series(label=label, x=times.tolist(), y=x2.tolist()))
    x2_m = quasi_static_x2_m(configuration, drive)
    for sign, label in ((1.0, "+|x2,m| quasi-static (rigid body)"),
                        (-1.0, "−|x2,m| quasi-static (rigid body)")):
        series.append(Series(label=label, x=[0.0, window_s], y=[sign * abs(x2_m)] * 2))
    caption = (f"Boom-tip deflection x2(t) for {len(times_b)} coast times t_B; the straight "
               f"lines are the quasi-static deflection ±|x2,m| = {abs(x2_m):.4g} m under the "
               "profile's largest acceleration, what the rigid-body approach assumes "
               "(cf. Stölzner et al. 2020, Figure 5).")
    if len(times_b) < len(set(listed)):
        caption += f" {len(set(listed))} t_B are listed; {len(times_b)} are drawn."
    steps = np.diff(sorted(set(float(t) for t in listed)))
    period = 2 * np.pi / configuration.omega2_rad_s  # the fastest period, as the warning
    quarter = 0.25 * period
    if steps.size and crane.analysis.coast_time_search == "discrete" and steps.max() > quarter:
        caption += (f" The listed coast times are up to {steps.max():g} s apart, more than a "
                    f"quarter of the fastest period 2π/ω2 = {period:.3g} s: the worst t_B may "
                    "lie between them (the continuous coast-time search finds it).")
    return Figure(
        title=f"Vibration model, {configuration_name}, {drive_name}: x2(t) for every t_B",
        x_label="time t", x_unit="s", y_label="boom-tip deflection x2", y_unit="m",
        series=series, caption=caption)

