"""Built-in plugin: the vibration model of Stölzner et al. (2020), method id ``stoelzner2020``.

The base-excited two-mass model of the paper's §3 (`loadcheck.dynamics.vibration_model`):
k1 = m1·g/l, m2 and k2 identified from the crane's natural frequencies ω1 < √(g/l) < ω2,
the slewing gear imposing x_A(t) = r·φ(t) with the drive's motion profile (acceleration
for t_a = ω/ω̇, coast for t_B, deceleration for t_a, then rest, simulated for
``analysis.duration_s``). The solver `loadcheck.dynamics` gives x1(t), x2(t) exactly and
t_max, the time of the largest |x2|, to machine precision.

Dynamic factors at t_max (eqs. 9–10), signed so that they read as factors on the rigid
inertia forces of the phase in which t_max falls:

- Φ5,s = |x2(t_max)/x2,m| — the structure's deflection over its quasi-static value. If
  t_max falls where the boom swings against the acceleration (e.g. while decelerating),
  x2 and x2,m have opposite signs and the printed ratio is negative; its magnitude is
  the factor on the inertia forces acting in that direction.
- Φ5,p = sign(x2(t_max)/x2,m)·x1(t_max)/x1,m — the load's swing at the same instant,
  relative to the structure's direction then: positive when load and structure are
  loaded the same way (the paper's case), negative when the load pulls against the
  structure's deflection.

Over the coast-time sweep the worst case is the t_B with the largest Φ5,s (the structure
governs, as in the paper's Table 2); the method's factors are both factors at that t_B.
With ``analysis.coast_time_search = 'continuous'`` the worst t_B is also searched
between the smallest and largest listed value (`loadcheck.dynamics.coast_time`).
Forces: Φ5,s on the structure's inertia forces, Φ5,p on the hoist load's, 1 on the
centrifugal forces (paper §3, last paragraphs).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from loadcheck import hookimpl
from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.descriptors import Case, MethodDescriptor
from loadcheck.dynamics import modal_system, peak_abs, response, slewing_acceleration
from loadcheck.dynamics.coast_time import worst_coast_time
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, TwoMassParameters, identify
from loadcheck.results import (
    CaseResult,
    Factor,
    Figure,
    LoadSummary,
    Marker,
    Quantity,
    Series,
    Span,
    Table,
    Verdict,
)
from loadcheck.rigid_body import AppliedFactor, rigid_body_loads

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
    "quasi_static": "§3, eqs. 7–8 (x1,m, x2,m; eq. 7 with k1 for the misprinted k2)",
    "structure": "§3, eq. 9 (Φ5,s)",
    "load": "§3, eq. 10 (Φ5,p)",
    "cycle": "§4.1, Figure 4 (acceleration, coast t_B, deceleration; 60 s simulated)",
    "centrifugal": "§3, last paragraph (Φ5 = 1 on centrifugal forces, as in ISO 8686-3)",
}
DESCRIPTION = (
    "Base-excited two-mass model of Stölzner et al. (2020) §3: k1 = m1·g/l, m2 and k2 from "
    "the crane's natural frequencies ω1 < √(g/l) < ω2, the slewing gear imposing the "
    "drive's motion profile (acceleration, coast t_B, deceleration, rest). The exact "
    "response gives t_max, the time of the largest boom-tip deflection |x2|, and the "
    "factors Φ5,s = |x2(t_max)/x2,m| on the structure's inertia forces and Φ5,p = "
    "x1(t_max)/x1,m (relative to the structure's direction) on the hoist load's, at the "
    "coast time with the largest Φ5,s; Φ5 = 1 on centrifugal forces."
)
GOVERNING_FACTORS = ["phi5_structure", "phi5_load"]
PERIODS_AFTER_MOTION = 2
"""The window must hold the motion and this many periods of the slowest mode (2π/ω1)."""
FIGURE_POINTS = 600


@hookimpl
def loadcheck_register_methods(register: Callable[[MethodDescriptor], None]) -> None:
    register(
        MethodDescriptor(
            id=METHOD_ID,
            standard="Stölzner et al.",
            edition="2020",
            title=TITLE,
            clauses=tuple(CLAUSES.values()),
            evaluate=evaluate,
            evaluate_batch=evaluate_cases,
            description=DESCRIPTION,
            options={},
        )
    )


def evaluate(case: Case) -> CaseResult:
    """The vibration model for one configuration × drive (its whole t_B sweep)."""
    return evaluate_cases([case])[0]


# --------------------------------------------------------------------------- the sweep


class WorstCoastTime(NamedTuple):
    """The worst point of a t_B sweep."""

    coast_time_s: float
    phi5_structure: float
    phi5_load: float
    t_max_s: float
    x1_m: float
    x2_m: float
    from_continuous: bool
    """True when the continuous search found it between the listed coast times."""


@dataclass(frozen=True)
class Sweep:
    """The t_B sweep of one case and its worst point."""

    coast_times_s: NDArray[np.float64]
    phi5_structure: NDArray[np.float64]
    phi5_load: NDArray[np.float64]
    t_max_s: NDArray[np.float64]
    x1_m: NDArray[np.float64]
    x2_m: NDArray[np.float64]
    window_s: float
    window_extended: bool
    continuous: tuple[float, float, float, float, float, float] | None
    """(t_B, Φ5,s, Φ5,p, t_max, x1, x2) of the continuous search, if it ran."""

    def worst(self) -> WorstCoastTime:
        """The point of the sweep with the largest Φ5,s (the structure governs)."""
        i = int(np.argmax(self.phi5_structure))
        listed = (
            float(self.coast_times_s[i]), float(self.phi5_structure[i]),
            float(self.phi5_load[i]), float(self.t_max_s[i]),
            float(self.x1_m[i]), float(self.x2_m[i]),
        )
        if self.continuous is not None and self.continuous[1] > listed[1]:
            return WorstCoastTime(*self.continuous, True)
        return WorstCoastTime(*listed, False)


@dataclass(frozen=True)
class _Batch:
    """Per-case arrays of a batch of cases."""

    parameters: TwoMassParameters
    radius_m: NDArray[np.float64]
    speed_rad_s: NDArray[np.float64]
    acceleration_rad_s2: NDArray[np.float64]
    jerk_time_s: NDArray[np.float64]
    x1_static_m: NDArray[np.float64]
    x2_static_m: NDArray[np.float64]
    window_s: NDArray[np.float64]
    window_extended: NDArray[np.bool_]
    profile: list[str]
    damping_ratio: list[float]


def _batch(cases: Sequence[Case]) -> _Batch:
    configurations = [c.configuration for c in cases]
    drives = [c.drive for c in cases]
    parameters = identify(
        [c.load_kg for c in configurations],
        [c.rope_length_m for c in configurations],
        [c.omega1_rad_s for c in configurations],
        [c.omega2_rad_s for c in configurations],
    )
    radius = np.array([c.radius_m for c in configurations])
    speed = np.array([d.speed_rad_s for d in drives])
    acceleration = np.array([d.acceleration_rad_s2 for d in drives])
    x1_static, x2_static = parameters.quasi_static(radius * acceleration)
    longest_coast = np.array([max(c.crane.analysis.coast_times_s) for c in cases])
    slowest_period = 2 * np.pi / np.array([c.omega1_rad_s for c in configurations])
    needed = 2 * speed / acceleration + longest_coast + PERIODS_AFTER_MOTION * slowest_period
    duration = np.array([c.crane.analysis.duration_s for c in cases])
    return _Batch(
        parameters=parameters,
        radius_m=radius,
        speed_rad_s=speed,
        acceleration_rad_s2=acceleration,
        jerk_time_s=np.array([d.jerk_time_s or 0.0 for d in drives]),
        x1_static_m=x1_static,
        x2_static_m=x2_static,
        window_s=np.maximum(duration, needed),
        window_extended=needed > duration,
        profile=[d.profile for d in drives],
        damping_ratio=[c.crane.analysis.damping_ratio for c in cases],
    )


def _groups(batch: _Batch, case_of_row: NDArray[np.intp]) -> dict[tuple[float, str], NDArray]:
    """Rows by (damping ratio, profile): each group is one solver call."""
    keys = [(batch.damping_ratio[i], batch.profile[i]) for i in case_of_row]
    groups: dict[tuple[float, str], list[int]] = {}
    for row, key in enumerate(keys):
        groups.setdefault(key, []).append(row)
    return {key: np.array(rows, dtype=np.intp) for key, rows in groups.items()}


def _system_rows(batch: _Batch, cases: NDArray[np.intp], damping_ratio: float):
    """One modal system per distinct case of ``cases``, repeated to the rows."""
    unique, index = np.unique(cases, return_inverse=True)
    p = batch.parameters
    mass = p.mass_matrix()[unique]
    stiffness = p.stiffness_matrix()[unique]
    return modal_system(mass, stiffness, damping_ratio).take(index)


def sweeps(cases: Sequence[Case], batch: _Batch | None = None) -> list[Sweep]:
    """The t_B sweeps of all cases, one solver call per (damping ratio, profile)."""
    batch = batch or _batch(cases)
    coast_lists = [np.asarray(c.crane.analysis.coast_times_s, dtype=float) for c in cases]
    case_of_row = np.repeat(np.arange(len(cases)), [c.size for c in coast_lists])
    coast_of_row = np.concatenate(coast_lists)
    n_rows = case_of_row.size
    x1, x2, t_max = np.empty(n_rows), np.empty(n_rows), np.empty(n_rows)
    loads = batch.parameters.load_vector(batch.radius_m)
    for (zeta, profile), rows in _groups(batch, case_of_row).items():
        c = case_of_row[rows]
        jerk = batch.jerk_time_s[c] if profile == "jerk_limited" else None
        excitation = slewing_acceleration(
            profile, batch.speed_rad_s[c], batch.acceleration_rad_s2[c], coast_of_row[rows], jerk
        )
        peak = peak_abs(_system_rows(batch, c, zeta), loads[c], excitation, STRUCTURE,
                        batch.window_s[c])
        x1[rows], x2[rows], t_max[rows] = peak.q[:, LOAD], peak.q[:, STRUCTURE], peak.t_max

    continuous = _continuous(cases, batch, coast_lists, loads)
    out = []
    for i, coast in enumerate(coast_lists):
        rows = np.nonzero(case_of_row == i)[0]
        phi_s, phi_p = factors_at(x1[rows], x2[rows], batch.x1_static_m[i], batch.x2_static_m[i])
        out.append(
            Sweep(
                coast_times_s=coast,
                phi5_structure=phi_s,
                phi5_load=phi_p,
                t_max_s=t_max[rows],
                x1_m=x1[rows],
                x2_m=x2[rows],
                window_s=float(batch.window_s[i]),
                window_extended=bool(batch.window_extended[i]),
                continuous=continuous.get(i),
            )
        )
    return out


def factors_at(
    x1: NDArray[np.float64], x2: NDArray[np.float64], x1_static: float, x2_static: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Φ5,s = |x2/x2,m| and Φ5,p = sign(x2/x2,m)·x1/x1,m at t_max (eqs. 9–10)."""
    ratio_structure = x2 / x2_static
    direction = np.where(ratio_structure < 0, -1.0, 1.0)
    return np.abs(ratio_structure), direction * x1 / x1_static


def _continuous(
    cases: Sequence[Case],
    batch: _Batch,
    coast_lists: list[NDArray[np.float64]],
    loads: NDArray[np.float64],
) -> dict[int, tuple[float, float, float, float, float, float]]:
    """Continuous worst t_B of the cases that ask for it, by (damping, profile) group."""
    wanted = np.array(
        [i for i, c in enumerate(cases) if c.crane.analysis.coast_time_search == "continuous"],
        dtype=np.intp,
    )
    out: dict[int, tuple[float, float, float, float, float, float]] = {}
    if wanted.size == 0:
        return out
    for (zeta, profile), rows in _groups(batch, wanted).items():
        c = wanted[rows]
        jerk = batch.jerk_time_s[c] if profile == "jerk_limited" else None
        search = worst_coast_time(
            _system_rows(batch, c, zeta), loads[c], profile, batch.speed_rad_s[c],
            batch.acceleration_rad_s2[c], jerk,
            np.array([coast_lists[i].min() for i in c]),
            np.array([coast_lists[i].max() for i in c]),
            STRUCTURE, batch.window_s[c],
        )
        for k, i in enumerate(c):
            x1, x2 = search.peak.q[k, LOAD], search.peak.q[k, STRUCTURE]
            phi_s, phi_p = factors_at(
                np.array([x1]), np.array([x2]), batch.x1_static_m[i], batch.x2_static_m[i]
            )
            out[int(i)] = (
                float(search.coast_time_s[k]), float(phi_s[0]), float(phi_p[0]),
                float(search.peak.t_max[k]), float(x1), float(x2),
            )
    return out


# --------------------------------------------------------------------------- results


def evaluate_cases(cases: Sequence[Case]) -> list[CaseResult]:
    """Results of every case; all t_B sweeps of the batch run vectorised."""
    batch = _batch(cases)
    return [
        _result(case, batch, i, sweep)
        for i, (case, sweep) in enumerate(zip(cases, sweeps(cases, batch), strict=True))
    ]


def _quantity(value: float, unit: str, description: str, clause: str) -> Quantity:
    return Quantity(value=value, unit=unit, description=description, source_document=SOURCE,
                    clause=clause)


def _result(case: Case, batch: _Batch, i: int, sweep: Sweep) -> CaseResult:
    configuration, drive = case.configuration, case.drive
    analysis = case.crane.analysis
    p = batch.parameters
    coast, phi_s, phi_p, t_max, x1, x2, from_continuous = sweep.worst()
    where = (
        "continuous search between the listed values" if from_continuous else "listed values"
    )
    factors = {
        "phi5_structure": Factor(
            value=phi_s,
            description=(
                "Φ5,s = |x2(t_max)/x2,m| on the structure's inertia forces: the largest boom-"
                f"tip deflection over its quasi-static value; worst coast time t_B = {coast:g} s "
                f"({where}), t_max = {t_max:.3f} s"
            ),
            source_document=SOURCE,
            clause=CLAUSES["structure"],
        ),
        "phi5_load": Factor(
            value=phi_p,
            description=(
                "Φ5,p = sign(x2/x2,m)·x1(t_max)/x1,m on the hoist load's inertia force: the "
                "load's swing at the structure's worst instant over its quasi-static value, "
                "relative to the structure's direction then (negative: the load pulls "
                f"against it); same t_B = {coast:g} s"
            ),
            source_document=SOURCE,
            clause=CLAUSES["load"],
        ),
        "phi5_centrifugal": Factor(
            value=1.0,
            description="Φ5 = 1 on the centrifugal forces, the ISO 8686-3 value the paper keeps",
            source_document=SOURCE,
            clause=CLAUSES["centrifugal"],
            checked_against_licensed_text=False,
        ),
    }
    loads = rigid_body_loads(
        case.crane, configuration, drive,
        structure_inertia=AppliedFactor("phi5_structure", phi_s),
        load_inertia=AppliedFactor("phi5_load", phi_p),
        centrifugal=AppliedFactor("phi5_centrifugal", 1.0),
        source_document=SOURCE,
        inertia_clause=CLAUSES["structure"],
        centrifugal_clause=CLAUSES["centrifugal"],
    )
    forces = [
        f.model_copy(update={"clause": CLAUSES["load"]}) if f.factor_name == "phi5_load" else f
        for f in loads.forces
    ]
    best_load = int(np.argmax(sweep.phi5_load))
    x1_static, x2_static = float(batch.x1_static_m[i]), float(batch.x2_static_m[i])
    q = _quantity
    quantities = dict(loads.quantities)
    quantities.update({
        "coast_time_s": q(coast, "s", f"worst coast time t_B, largest Φ5,s ({where})",
                          CLAUSES["cycle"]),
        "t_max_s": q(t_max, "s", "time of the largest |x2| at the worst t_B", CLAUSES["structure"]),
        "rope_stiffness_n_per_m": q(float(p.rope_stiffness_n_per_m[i]), "N/m", "k1 = m1·g/l",
                                    CLAUSES["rope"]),
        "m2_kg": q(float(p.structure_mass_kg[i]), "kg",
                   "m2, structure reduced to the load suspension point, from ω1 and ω2",
                   CLAUSES["identification"]),
        "k2_n_per_m": q(float(p.structure_stiffness_n_per_m[i]), "N/m",
                        "k2, lateral stiffness of the structure at the load suspension point",
                        CLAUSES["identification"]),
        "pendulum_frequency_rad_s": q(configuration.pendulum_frequency_rad_s, "rad/s",
                                      "√(g/l), between ω1 and ω2", CLAUSES["identification"]),
        "x1_static_m": q(x1_static, "m", "x1,m = −m1·a_m/k1, quasi-static swing of the load",
                         CLAUSES["quasi_static"]),
        "x2_static_m": q(x2_static, "m",
                         "x2,m = −(m1 + m2)·a_m/k2, quasi-static boom-tip deflection",
                         CLAUSES["quasi_static"]),
        "x1_at_t_max_m": q(x1, "m", "x1(t_max), the load's swing at the worst instant",
                           CLAUSES["load"]),
        "x2_at_t_max_m": q(x2, "m", "x2(t_max), the largest boom-tip deflection",
                           CLAUSES["structure"]),
        "boom_tip_deflection_m": q(
            phi_s * x2_static, "m",
            "Φ5,s·x2,m, quasi-static boom-tip deflection with the dynamic factor (signed as "
            "x2,m: negative for a positive slewing acceleration)", CLAUSES["structure"]),
        "phi5_load_max_over_sweep": q(
            float(sweep.phi5_load[best_load]), "1",
            f"largest Φ5,p over the listed coast times, at t_B = "
            f"{sweep.coast_times_s[best_load]:g} s (not the governing t_B)", CLAUSES["load"]),
        "simulated_duration_s": q(sweep.window_s, "s",
                                  "window searched for t_max (analysis.duration_s or longer)",
                                  CLAUSES["cycle"]),
        "damping_ratio": q(analysis.damping_ratio, "1", "modal damping ratio ζ (paper: 0)",
                           CLAUSES["model"]),
    })
    if sweep.continuous is not None:
        quantities["coast_time_continuous_s"] = q(
            sweep.continuous[0], "s",
            "worst t_B of the continuous search between the smallest and largest listed value",
            CLAUSES["cycle"])
        quantities["phi5_structure_continuous"] = q(
            sweep.continuous[1], "1", "Φ5,s at the continuous search's worst t_B",
            CLAUSES["structure"])

    rows = [[float(t), float(s), float(pl), float(m)] for t, s, pl, m in zip(
        sweep.coast_times_s, sweep.phi5_structure, sweep.phi5_load, sweep.t_max_s, strict=True)]
    if sweep.continuous is not None:
        rows.append([sweep.continuous[0], sweep.continuous[1], sweep.continuous[2],
                     sweep.continuous[3]])
        rows.sort(key=lambda r: r[0])
    table = Table(
        title="Vibration model: dynamic factors over the coast time t_B"
        + (" (with the continuous search's worst t_B)" if sweep.continuous is not None else ""),
        columns=["coast time t_B", "phi5_structure", "phi5_load", "t_max"],
        units=["s", "1", "1", "s"],
        rows=rows,
        plot_columns=["phi5_structure", "phi5_load"],
    )
    return CaseResult(
        configuration=configuration.name,
        drive=drive.name,
        method=METHOD_ID,
        factors=factors,
        governing_factors=list(GOVERNING_FACTORS),
        forces=forces,
        slewing_torque_rigid_nm=loads.torque_rigid,
        slewing_torque_design_nm=loads.torque_design,
        quantities=quantities,
        tables=[table],
        clauses=list(CLAUSES.values()),
        verdicts=[_frequency_verdict(configuration)],
        warnings=_warnings(case, sweep),
    )


def _frequency_verdict(configuration: Configuration) -> Verdict:
    pendulum = configuration.pendulum_frequency_rad_s
    w1, w2 = configuration.omega1_rad_s, configuration.omega2_rad_s
    return Verdict(
        check="ω1 < √(g/l) < ω2",
        status="pass",
        margin=min(pendulum / w1, w2 / pendulum) - 1,
        message=(
            f"ω1 = {w1:.4g} rad/s < √(g/l) = {pendulum:.4g} rad/s < ω2 = {w2:.4g} rad/s: "
            "m2 and k2 are positive, the vibration model applies (Stölzner et al. 2020 §3)"
        ),
    )


def _warnings(case: Case, sweep: Sweep) -> list[str]:
    analysis = case.crane.analysis
    out = []
    if sweep.window_extended:
        out.append(
            f"analysis.duration_s = {analysis.duration_s:g} s does not hold the longest motion "
            f"and {PERIODS_AFTER_MOTION} periods 2π/ω1 after it; simulated "
            f"{sweep.window_s:.4g} s instead"
        )
    if sweep.continuous is not None:
        listed = float(np.max(sweep.phi5_structure))
        t_b, phi_s = sweep.continuous[0], sweep.continuous[1]
        if phi_s > listed * (1 + 1e-6):
            out.append(
                f"the listed coast times miss the worst case: t_B = {t_b:.4g} s gives Φ5,s = "
                f"{phi_s:.4f}, {phi_s / listed - 1:+.2%} above the listed values' "
                f"{listed:.4f} (continuous coast-time search); the factors use t_B = {t_b:.4g} s"
            )
    return out


# --------------------------------------------------------------------------- report figure


@hookimpl
def loadcheck_report_figures(method_id: str, summary: LoadSummary) -> list[Figure] | None:
    """x2(t) for every listed t_B with the quasi-static ±x2,m (paper Fig. 5), and x1(t),
    x2(t) at the worst t_B (paper Fig. 8), both of the run's governing case.

    The governing case is the one with the largest governing factor (max of Φ5,s and
    Φ5,p, `CaseResult.governing_value`), the same case the report names for this method.
    """
    if method_id != METHOD_ID:
        return None
    records = [r for r in summary.for_method(method_id) if r.status == "ok"]
    if not records:
        return None
    worst = max(records, key=lambda r: r.governing_value or float("-inf"))
    crane = summary.crane
    configuration = next(c for c in crane.configurations if c.name == worst.configuration)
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
                    Span(label="deceleration", x_start=t_a + coast, x_end=2 * t_a + coast),
                )
                if span.x_end > span.x_start
            ],
            caption=(
                f"Φ5,s = {worst.factors['phi5_structure'].value:.3f}, "
                f"Φ5,p = {worst.factors['phi5_load'].value:.3f}: the case with the largest "
                "governing factor of the run (cf. Stölzner et al. 2020, Figure 8)."
            ),
        )
    ]


def time_history(
    crane: CraneDefinition,
    configuration: Configuration,
    drive: Drive,
    coast_time_s: float,
    window_s: float,
    n_times: int = FIGURE_POINTS,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Times, x1(t) and x2(t) of one slewing cycle, exact, over [0, window]."""
    p = identify(configuration.load_kg, configuration.rope_length_m,
                 configuration.omega1_rad_s, configuration.omega2_rad_s)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), crane.analysis.damping_ratio)
    jerk = drive.jerk_time_s if drive.profile == "jerk_limited" else None
    excitation = slewing_acceleration(drive.profile, drive.speed_rad_s,
                                      drive.acceleration_rad_s2, coast_time_s, jerk)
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


def quasi_static_x2_m(configuration: Configuration, drive: Drive) -> float:
    """x2,m = −(m1 + m2)·a_m/k2 with a_m = r·ω̇ (eq. 8)."""
    p = identify(configuration.load_kg, configuration.rope_length_m,
                 configuration.omega1_rad_s, configuration.omega2_rad_s)
    m2 = float(np.ravel(p.structure_mass_kg)[0])
    k2 = float(np.ravel(p.structure_stiffness_n_per_m)[0])
    a_m = configuration.radius_m * drive.acceleration_rad_s2
    return -(configuration.load_kg + m2) * a_m / k2


def coast_time_figure(crane: CraneDefinition, configuration: Configuration, drive: Drive,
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
               "mean acceleration, what the rigid-body approach assumes "
               "(cf. Stölzner et al. 2020, Figure 5).")
    if len(times_b) < len(set(listed)):
        caption += f" {len(set(listed))} t_B are listed; {len(times_b)} are drawn."
    steps = np.diff(sorted(set(float(t) for t in listed)))
    quarter = 0.25 * 2 * np.pi / configuration.omega1_rad_s
    if steps.size and crane.analysis.coast_time_search == "discrete" and steps.max() > quarter:
        caption += (f" The listed t_B are up to {steps.max():.3g} s apart, more than a quarter "
                    f"of the lower mode's period 2π/ω1 ({quarter:.3g} s): the worst t_B may "
                    "lie between them; set analysis.coast_time_search = \"continuous\".")
    return Figure(
        title=f"Vibration model, {configuration_name}, {drive_name}: x2(t) for every t_B",
        x_label="time t", x_unit="s", y_label="boom-tip deflection x2", y_unit="m",
        series=series, caption=caption)

