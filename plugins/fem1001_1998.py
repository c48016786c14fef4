"""Built-in plugin: FEM 1.001 (1998), the two-degree-of-freedom model of horizontal movements.

The model (Stölzner et al. 2020 §2.2, Fig. 1, eqs. 1–2, with the sign of eq. 2 corrected):

- m1 = hoist load; m2 = the slewing part reduced to the load suspension point,
  m2 = (Σ m_i·r_i² + J_drive)/r²; rope stiffness k1 = m1·g/l (eq. 1); μ = m1/m2;
- x = displacement of m2, y = displacement of the load, z = y − x (the swing). The rope
  pulls the load back with −k1·z, so (eq. 2 with the printed sign of the first line
  corrected; as printed the pendulum would be unstable)

      m1·(ẍ + z̈) = −k1·z
      m2·ẍ        =  k1·z + F(t)

  with the driving force F = (m1 + m2)·r·φ̈(t): (m1 + m2)·a_m while accelerating, zero
  while coasting for t_B, −(m1 + m2)·a_m while decelerating (a_m = r·ω̇).
- Eliminating ẍ: z̈ + ω_r²·z = −F/m2 with ω_a² = g/l, ω_b² = k1/m2,
  ω_r² = ω_a² + ω_b²; the static swing under F = (m1+m2)·a_m is z = −m1·a_m/k1, so the
  rope force ratio −k1·z/(m1·a_m) is 1 − cos(ω_r·t) while accelerating from rest and
  oscillates with amplitude 2·|sin(ω_r·t_a/2)| once the force stops.

loadcheck's reading of FEM 1.001 (not verified against the licensed text): the
guideline's hoist-load factor is its own case, one acceleration of the drive followed by
constant speed. psi_load = the largest rope-force ratio |k1·z(t)|/(m1·r·a_max) over
t ≥ 0 for the driving force F = (m1 + m2)·r·φ̈(t) during 0 ≤ t ≤ t_a (φ̈ following the
drive's profile; a_max its largest value), after which m2 moves at constant speed (ẍ = 0)
and the load swings freely at ω_a from its state at t_a (amplitude √(z² + (ż/ω_a)²),
undamped, an upper bound for ζ > 0). For a rectangular profile this is
`psi_load_speed_held`(μ, ω_r·t_a), at most 2 for μ ≤ 1. The paper's full cycle
(acceleration, coast t_B, braking, the free swing after, worst t_B), solved exactly by
the shared solver, is loadcheck's own evaluation, informative: psi_load_full_cycle. The
structure factor psi_structure = 2 is the guideline's prescribed value
(`standards/fem1001_1998.toml`), shown as prescribed, never as a finding.

`psi_load_envelope` is the upper envelope of the guideline's chart, for a drive that
holds its speed after accelerating (ẍ = 0 from t_a on, so the load swings at ω_a):
with θ = ω_r·t_a and ω_r²/ω_a² = 1 + μ the swing amplitude ratio after t_a is
√((1 − cos θ)² + (1 + μ)·sin²θ) = √(2 + μ − 2·cos θ − μ·cos²θ), whose maximum over θ is
2 for μ ≤ 1 (at cos θ = −1) and (1 + μ)/√μ for μ > 1 (at cos θ = −1/μ).

Roles: psi_structure on the structure's inertia forces, psi_load on the hoist load's, 1 on
the centrifugal forces; the core builds the forces and torques. The coast-time sweep is
the one both dynamic methods share (`loadcheck.dynamics.sweep`). Every result carries the
paper's criticism of the model as a warning. The comparison with the vibration model's
factors is the report's (it compares every method, case by case), not this method's.
"""

from __future__ import annotations

import math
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
    Drive,
    Edition,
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
from loadcheck.dynamics.vibration_model import rope_stiffness

if TYPE_CHECKING:
    from loadcheck.dynamics.sweep import CoastTimeSweep

KIND = "fem1001_two_mass"
PLUGIN_NAME = "fem1001_1998"
"""This plugin's entry-point name (reserved for loadcheck): its methods in a summary."""
SWING = 0
"""Index of the swing z = y − x in the coordinates q = [z, x]."""

CRITICISM = (
    "Stölzner et al. (2020) §2.2: this model ignores the elasticity of the supporting "
    "structure, and a controlled slewing drive imposes the motion of m2, which reduces "
    "the model to the load's pendulum, so it cannot represent the dynamic loads on a "
    "modern tower crane accurately."
)
PROVENANCE_NOTE = (
    "psi_structure = 2 is the guideline's prescription; psi_load and psi_load_envelope are "
    "solved by loadcheck from the guideline's two-mass model (eq. 2, sign corrected); "
    "nothing of FEM 1.001 here was checked against its licensed text."
)
"""Where the factors come from; appended to the method's description."""

TITLE_NOTE = "loadcheck's reading of FEM 1.001, not verified against the licensed text"
"""Appended to the edition's title: what this method is."""

GOVERNING_FACTORS = ["psi_structure", "psi_load"]
"""The assumed Φ5 is checked against both factors this method puts on inertia forces.

A static design applies its one Φ5 to all slewing inertia forces, the structure's and the
hoist load's alike. FEM 1.001 asks for 2 on the structure's and psi_load on the load's, so
the design covers the guideline only if Φ5 is at least each of them. psi_load_envelope is
not checked: it bounds a different drive model (speed held after accelerating) and is
shown for comparison with the guideline's chart; phi5_centrifugal is 1 for every method.
"""



@hookimpl
def loadcheck_register_edition_kinds(
    register: Callable[[str, Callable[[Edition], list[str]]], None],
) -> None:
    register(KIND, edition_problems)


@hookimpl
def loadcheck_register_methods(
    register: Callable[[MethodDescriptor], None], editions: Sequence[Edition]
) -> None:
    for edition in editions:
        data = edition.data
        register(
            MethodDescriptor.from_edition(
                edition,
                title=f"{data.title} ({TITLE_NOTE})",
                evaluate=_evaluator(edition),
                factors=factor_columns(edition),
                roles={"structure_inertia": "psi_structure", "load_inertia": "psi_load",
                       "centrifugal": "phi5_centrifugal"},
                checked=tuple(GOVERNING_FACTORS),
                quantities=quantity_columns(edition),
                description=f"{data.notes} {PROVENANCE_NOTE}".strip(),
                analysis=frozenset(ANALYSIS_SETTINGS),
            )
        )


def _evaluator(edition: Edition) -> Callable[[Sequence[Case]], list[ResultBatch]]:
    def evaluate(cases: Sequence[Case]) -> list[ResultBatch]:
        return evaluate_cases(edition, cases)

    return evaluate


# --------------------------------------------------------------------------- the model


def reduced_mass_kg(crane: CraneDefinition, radius_m: float) -> float:
    """m2 = (Σ m_i·r_i² + J_drive)/r²: the slewing part reduced to the load radius r (the
    trolley at r)."""
    return crane.structure_inertia_at(radius_m) / radius_m**2


@dataclass(frozen=True)
class TwoMassModel:
    """The FEM 1.001 two-mass model of one configuration (Stölzner et al. 2020, Fig. 1)."""

    load_mass_kg: float
    """m1, the hoist load."""
    reduced_mass_kg: float
    """m2, drive and structure reduced to the load suspension point."""
    rope_stiffness_n_m: float
    """k1 = m1·g/l (eq. 1)."""
    radius_m: float
    """r, where m2 is reduced to and where a_m = r·ω̇ acts."""

    @classmethod
    def of(cls, crane: CraneDefinition, configuration: ResolvedConfiguration) -> TwoMassModel:
        m2 = reduced_mass_kg(crane, configuration.radius_m)
        if not m2 > 0:
            raise ValueError(
                "the slewing part has no moment of inertia (Σ m_i·r_i² + J_drive = 0), "
                "so the reduced mass m2 of FEM 1.001 is zero"
            )
        m1 = configuration.load_kg
        return cls(
            load_mass_kg=m1,
            reduced_mass_kg=m2,
            rope_stiffness_n_m=float(rope_stiffness(m1, configuration.rope_length_m)),
            radius_m=configuration.radius_m,
        )

    @property
    def mass_ratio(self) -> float:
        """μ = m1/m2."""
        return self.load_mass_kg / self.reduced_mass_kg

    @property
    def omega_a_rad_s(self) -> float:
        """ω_a = √(k1/m1) = √(g/l), the pendulum on a fixed suspension point."""
        return math.sqrt(self.rope_stiffness_n_m / self.load_mass_kg)

    @property
    def omega_b_rad_s(self) -> float:
        """ω_b = √(k1/m2)."""
        return math.sqrt(self.rope_stiffness_n_m / self.reduced_mass_kg)

    @property
    def omega_r_rad_s(self) -> float:
        """ω_r = √(ω_a² + ω_b²), the model's elastic natural frequency."""
        return math.hypot(self.omega_a_rad_s, self.omega_b_rad_s)

    @property
    def period_r_s(self) -> float:
        """T_r = 2π/ω_r."""
        return 2 * math.pi / self.omega_r_rad_s

    def mass_matrix(self) -> NDArray[np.float64]:
        """M of q = [z, x]: rows are the load's and m2's equations of motion."""
        m1, m2 = self.load_mass_kg, self.reduced_mass_kg
        return np.array([[m1, m1], [0.0, m2]])

    def stiffness_matrix(self) -> NDArray[np.float64]:
        """K of q = [z, x]; singular (the slewing part has no spring: rigid-body mode)."""
        k1 = self.rope_stiffness_n_m
        return np.array([[k1, 0.0], [-k1, 0.0]])

    def load_vector(self) -> NDArray[np.float64]:
        """b with F = b·φ̈: the driving force (m1 + m2)·r·φ̈ acts on m2 only."""
        return np.array([0.0, (self.load_mass_kg + self.reduced_mass_kg) * self.radius_m])


def psi_load_speed_held(mass_ratio: float, omega_r_t_a: float) -> float:
    """Hoist-load factor when the drive holds its speed after accelerating for t_a.

    Step force until t_a: ratio 1 − cos(ω_r·t), largest 1 − cos(min(θ, π)), θ = ω_r·t_a.
    After t_a (ẍ = 0) the load swings at ω_a with amplitude ratio
    √(2 + μ − 2·cos θ − μ·cos²θ) (module docstring). The larger of the two.
    """
    theta = omega_r_t_a
    during = 1.0 - math.cos(min(theta, math.pi))
    c = math.cos(theta)
    after = math.sqrt(max(0.0, 2.0 + mass_ratio - 2.0 * c - mass_ratio * c * c))
    return max(during, after)


def psi_load_envelope(mass_ratio: float) -> float:
    """Upper envelope over t_a of `psi_load_speed_held`: 2 for μ ≤ 1, (1 + μ)/√μ above."""
    if mass_ratio <= 1.0:
        return 2.0
    return (1.0 + mass_ratio) / math.sqrt(mass_ratio)


# --------------------------------------------------------------------------- results


REQUIRED_FACTORS = ("psi_structure", "phi5_centrifugal")
"""Fixed factors an edition of this kind gives (psi_load is computed, never data)."""
REQUIRED_CLAUSES = ("model", "hoist_load", "structure", "frequency_check", "envelope",
                    "centrifugal")


def edition_problems(edition: Edition) -> list[str]:
    """What an edition file of kind fem1001_two_mass lacks for this computation."""
    data = edition.data
    problems = [f"{edition.path}: key 'factors.{name}': required by kind {KIND!r}"
                for name in REQUIRED_FACTORS if name not in data.factors]
    problems += [f"{edition.path}: key 'factors.{name}': not used by kind {KIND!r} "
                 "(psi_load is solved from the model, not read from data)"
                 for name in data.factors if name not in REQUIRED_FACTORS]
    problems += [f"{edition.path}: key 'factors.{name}.value': kind {KIND!r} needs a fixed value"
                 for name in REQUIRED_FACTORS
                 if name in data.factors and data.factors[name].value is None]
    problems += [f"{edition.path}: key 'clauses.{key}': required by kind {KIND!r}"
                 for key in REQUIRED_CLAUSES if key not in data.clauses]
    return problems


def factor_columns(edition: Edition) -> dict[str, Column]:
    """The factors of the method, described once."""
    data = edition.data
    source, clauses = data.source_document, data.clauses

    def fixed(name: str) -> Column:
        f = data.factors[name]
        checked = "checked" if f.checked_against_licensed_text else "not checked"
        return Column(unit="1", description=f"{f.description} ({f.source}; {checked} against "
                                            "the licensed text)",
                      source_document=source, clause=f.clause,
                      checked_against_licensed_text=f.checked_against_licensed_text)

    return {
        "psi_structure": fixed("psi_structure"),
        "psi_load": Column(
            unit="1", description=(
                "ψ on the hoist load's inertia force: the largest rope-force ratio "
                "|k1·z(t)|/(m1·r·a_max) for the guideline's case, one acceleration over t_a "
                "then constant speed, at the case's μ and ω_r·t_a; loadcheck's reading of "
                "the guideline, solved from its model, not a prescribed value"),
            source_document=source, clause=clauses["hoist_load"]),
        "psi_load_envelope": Column(
            unit="1", description=(
                "upper envelope of the guideline's chart for a drive that holds its speed "
                "after accelerating: 2 for μ ≤ 1, (1+μ)/√μ for μ > 1; derived by loadcheck "
                "from the model, not read from the chart; informative"),
            source_document=source, clause=clauses["envelope"]),
        "phi5_centrifugal": fixed("phi5_centrifugal"),
    }


def quantity_columns(edition: Edition) -> dict[str, Column]:
    """The method's own quantities, described once."""
    data = edition.data
    source, clauses = data.source_document, data.clauses
    freq, load, model = clauses["frequency_check"], clauses["hoist_load"], clauses["model"]

    def q(unit: str, description: str, clause: str = model,
          source_document: str = source) -> Column:
        return Column(unit=unit, description=description, source_document=source_document,
                      clause=clause)

    return {
        "reduced_mass_kg": q("kg", "m2 of FEM 1.001 = (Σ m_i·r_i² + J_drive)/r², the slewing "
                                   "part reduced to the load radius"),
        "rope_stiffness_n_per_m": q("N/m", "k1 = m1·g/l (eq. 1)"),
        "mass_ratio": q("1", "μ = m1/m2"),
        "omega_a_rad_s": q("rad/s", "ω_a = √(g/l)", freq),
        "omega_b_rad_s": q("rad/s", "ω_b = √(k1/m2)", freq),
        "omega_r_rad_s": q("rad/s", "ω_r = √(ω_a² + ω_b²)", freq),
        "period_r_s": q("s", "T_r = 2π/ω_r", freq),
        "beta": q("1", "β = t_a/T_r, acceleration (and deceleration) time over the period",
                  freq),
        "driving_force_n": q("N", "F = (m1 + m2)·a_m on m2 while accelerating"),
        "t_load_peak_s": q("s", "time of the largest rope force of the guideline's case "
                               "(acceleration, then constant speed)", load),
        "rope_force_max_n": q("N", "max |k1·z| = psi_load·m1·r·a_max", load),
        "psi_load_full_cycle": q(
            "1", "loadcheck's evaluation, informative: max |k1·z(t)|/(m1·r·a_max) over the "
            "paper's full cycle (acceleration, coast t_B, braking, the free swing after) at "
            "the worst coast time t_B", load, source_document="loadcheck"),
        "coast_time_full_cycle_s": q("s", "coast time t_B that gives psi_load_full_cycle",
                                     load, source_document="loadcheck"),
        "t_max_full_cycle_s": q("s", "time of the largest rope force of the full cycle at "
                                     "the worst t_B", load, source_document="loadcheck"),
        "psi_load_speed_held": q(
            "1", "ψ of the load for this t_a if the drive held its speed after accelerating "
            "(the chart's variant), max(1 − cos min(θ, π), √(2 + μ − 2cos θ − μcos²θ)), "
            "θ = ω_r·t_a", clauses["envelope"]),
        "simulated_duration_s": q(
            "s", "window searched for the largest rope force: analysis.duration_s, or the "
            "longest cycle and two damped periods 2π/(ω_r·√(1 − ζ²)) after it if longer "
            "(nothing later can exceed the first swing after the motion)", load),
    }


def evaluate_cases(edition: Edition, cases: Sequence[Case]) -> list[ResultBatch]:
    """FEM 1.001 factors of every case as columns; the sweeps run as few solver batches."""
    from loadcheck.dynamics.sweep import coast_time_sweeps  # the solver, only when needed

    # the cases of a batch repeat a few configurations (one per drive) and drives: each
    # model and drive value once per distinct one, then spread to the cases
    model_of, models_once = _distinct_models(cases)
    models = [models_once[k] for k in model_of.tolist()]
    drive_of, drives = _distinct([c.drive for c in cases])
    matrices = ModelMatrices(np.stack([m.mass_matrix() for m in models_once])[model_of],
                             np.stack([m.stiffness_matrix() for m in models_once])[model_of],
                             np.stack([m.load_vector() for m in models_once])[model_of])
    sweeps = coast_time_sweeps(
        [c.drive for c in cases], [c.crane.analysis for c in cases], matrices.mass,
        matrices.stiffness, matrices.load,
        np.array([m.omega_r_rad_s for m in models_once])[model_of], SWING)
    data = edition.data
    n = len(cases)

    def each(value: Callable[[TwoMassModel], float]) -> NDArray[np.float64]:
        return np.array([value(m) for m in models_once], dtype=float)[model_of]

    m1 = each(lambda m: m.load_mass_kg)
    m2 = each(lambda m: m.reduced_mass_kg)
    k1 = each(lambda m: m.rope_stiffness_n_m)
    mu = each(lambda m: m.mass_ratio)
    omega_r = each(lambda m: m.omega_r_rad_s)
    period = each(lambda m: m.period_r_s)
    t_a = np.array([d.acceleration_time_s for d in drives], dtype=float)[drive_of]
    a_m = each(lambda m: m.radius_m) * np.array([d.largest_acceleration_rad_s2
                                                  for d in drives])[drive_of]
    scale = k1 / (m1 * a_m)
    worst = sweeps.worst()
    full_cycle = np.abs(worst.q[:, SWING]) * scale
    swing, t_swing = guideline_swing(cases, models, matrices)
    psi = swing * scale
    quantities = {
        "reduced_mass_kg": m2,
        "rope_stiffness_n_per_m": k1,
        "mass_ratio": mu,
        "omega_a_rad_s": each(lambda m: m.omega_a_rad_s),
        "omega_b_rad_s": each(lambda m: m.omega_b_rad_s),
        "omega_r_rad_s": omega_r,
        "period_r_s": period,
        "beta": t_a / period,
        "driving_force_n": (m1 + m2) * a_m,
        "t_load_peak_s": t_swing,
        "rope_force_max_n": psi * m1 * a_m,
        "psi_load_full_cycle": full_cycle,
        "coast_time_full_cycle_s": worst.coast_time_s,
        "t_max_full_cycle_s": worst.t_max_s,
        "psi_load_speed_held": np.array([psi_load_speed_held(u, w * t) for u, w, t in
                                         zip(mu.tolist(), omega_r.tolist(), t_a.tolist(),
                                             strict=True)]),
        "simulated_duration_s": sweeps.window_s,
    }
    factors = {
        "psi_structure": np.full(n, float(data.factors["psi_structure"].value or 0.0)),
        "psi_load": psi,
        "psi_load_envelope": np.array([psi_load_envelope(u) for u in mu.tolist()]),
        "phi5_centrifugal": np.full(n, float(data.factors["phi5_centrifugal"].value or 0.0)),
    }
    warnings = {i: [CRITICISM] for i in range(n)}

    def tables(i: int) -> list[Table]:
        return [_sweep_table(sweeps[i], float(scale[i]), float(full_cycle[i]),
                             float(worst.coast_time_s[i]), float(worst.t_max_s[i]))]

    return [ResultBatch(cases=cases, factors=factors, quantities=quantities,
                        warnings=warnings, tables=tables)]


def _distinct(objects: Sequence[object]) -> tuple[NDArray[np.intp], list]:
    """(index of each object among the distinct ones, the distinct ones by identity)."""
    seen: dict[int, int] = {}
    distinct: list = []
    index = []
    for o in objects:
        k = seen.get(id(o))
        if k is None:
            k = seen[id(o)] = len(distinct)
            distinct.append(o)
        index.append(k)
    return np.array(index, dtype=np.intp), distinct


def _distinct_models(cases: Sequence[Case]) -> tuple[NDArray[np.intp], list[TwoMassModel]]:
    """The model of each distinct (crane, configuration) of the cases, by identity, and
    which one each case has."""
    seen: dict[tuple[int, int], int] = {}
    models: list[TwoMassModel] = []
    index = []
    for c in cases:
        key = (id(c.crane), id(c.configuration))
        k = seen.get(key)
        if k is None:
            k = seen[key] = len(models)
            models.append(TwoMassModel.of(c.crane, c.configuration))
        index.append(k)
    return np.array(index, dtype=np.intp), models


def largest_accelerations(cases: Sequence[Case]) -> NDArray[np.float64]:
    """a_max of every case's drive: the largest angular acceleration of its profile."""
    return np.array([c.drive.largest_acceleration_rad_s2 for c in cases])


@dataclass(frozen=True)
class ModelMatrices:
    """M, K (cases, 2, 2) and b (cases, 2) of the cases' `TwoMassModel`s."""

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    load: NDArray[np.float64]


def guideline_swing(cases: Sequence[Case], models: Sequence[TwoMassModel],
                    matrices: ModelMatrices | None = None
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The guideline's case per case: (max |z(t)| over t ≥ 0, its time).

    The drive accelerates m2 with F = (m1 + m2)·r·φ̈(t) for 0 ≤ t ≤ t_a (the profile's
    acceleration phase), then holds m2 at constant speed: from t_a on the load swings at
    ω_a = √(g/l) about the suspension point with amplitude √(z(t_a)² + (ż(t_a)/ω_a)²)
    (undamped: an upper bound where ζ > 0). The largest |z| during t_a is an exact peak
    search; the free swing's crest time is t_a plus the phase to its first crest.
    """
    from loadcheck.dynamics import acceleration_phase, modal_system, peak_abs, response

    if matrices is None:
        matrices = ModelMatrices(np.stack([m.mass_matrix() for m in models]),
                                 np.stack([m.stiffness_matrix() for m in models]),
                                 np.stack([m.load_vector() for m in models]))
    n = len(cases)
    out, when = np.empty(n), np.empty(n)
    groups: dict[tuple[str, float], list[int]] = {}
    for i, c in enumerate(cases):
        groups.setdefault((c.drive.profile, c.crane.analysis.damping_ratio), []).append(i)
    for (profile, zeta), rows in groups.items():
        idx = np.array(rows, dtype=np.intp)
        chosen = [cases[i] for i in rows]
        system = modal_system(matrices.mass[idx], matrices.stiffness[idx], zeta)
        load = matrices.load[idx]
        speed = np.array([c.drive.speed_rad_s for c in chosen])
        accel = np.array([c.drive.acceleration_rad_s2 for c in chosen])
        jerk = (np.array([c.drive.jerk_time_s for c in chosen])
                if profile == "jerk_limited" else None)
        phase = acceleration_phase(profile, speed, accel, jerk)
        t_a = speed / accel
        during = peak_abs(system, load, phase, SWING, t_a)
        q, q_dot = response(system, load, phase, t_a[:, None])
        z, z_dot = q[:, SWING, 0], q_dot[:, SWING, 0]
        omega_a = np.array([models[i].omega_a_rad_s for i in rows])
        amplitude = np.hypot(z, z_dot / omega_a)
        # z = A·cos(ω_a·τ + δ) after t_a: first crest where ω_a·τ + δ ≡ 0 (mod π)
        delta = np.arctan2(-z_dot / omega_a, z)
        crest = t_a + np.mod(-delta, np.pi) / omega_a
        after = amplitude > np.abs(during.value)
        out[idx] = np.where(after, amplitude, np.abs(during.value))
        when[idx] = np.where(after, crest, during.t_max)
    return out, when


def _sweep_table(sweep: CoastTimeSweep, scale: float, psi: float, coast_time_s: float,
                 t_max_s: float) -> Table:
    """psi_load_full_cycle and t_max over the listed t_B of one case (and the continuous
    search's worst t_B, where it beats them): loadcheck's evaluation, informative."""
    psi_by_coast = sweep.peak * scale
    rows = np.column_stack([sweep.coast_times_s, psi_by_coast, sweep.t_max_s]).tolist()
    if sweep.continuous is not None and psi > float(np.max(psi_by_coast)):
        rows.append([coast_time_s, psi, t_max_s])
        rows.sort(key=lambda r: r[0])
    return Table.model_construct(
        title="FEM 1.001 model, loadcheck's full-cycle evaluation over the coast time t_B "
              "(informative)",
        columns=["coast time t_B", "psi_load_full_cycle", "t_max"],
        units=["s", "1", "s"],
        rows=rows,
        plot_columns=["psi_load_full_cycle"],
    )


# --------------------------------------------------------------------------- report figure


@hookimpl
def loadcheck_report_figures(method_id: str, summary: LoadSummary) -> list[Figure] | None:
    """The full-cycle rope-force history (loadcheck's evaluation) of the case with the
    largest psi_load_full_cycle, at its worst t_B."""
    info = next((m for m in summary.methods if m.id == method_id), None)
    if info is None or info.plugin != PLUGIN_NAME:
        return None
    psi = np.array([np.nan if v is None else v for v in
                    summary.method_results(method_id).table.values["psi_load_full_cycle"]])
    if np.all(np.isnan(psi)):
        return None
    worst = case_record(summary, method_id, int(np.nanargmax(psi)))
    crane = summary.crane
    configuration = next(c for c in configurations_of(crane) if c.name == worst.configuration)
    drive = next(d for d in crane.drives if d.name == worst.drive)
    coast = worst.quantities["coast_time_full_cycle_s"].value
    times, ratio = rope_force_history(crane, configuration, drive, coast)
    t_a = drive.acceleration_time_s
    return [Figure(
        title=f"FEM 1.001 rope force, {worst.configuration}, {worst.drive}",
        x_label="time t", x_unit="s", y_label="rope force ratio k1·|z|/(m1·a_m)", y_unit="1",
        series=[Series(label=f"t_B = {coast:g} s", x=times.tolist(), y=ratio.tolist())],
        markers=[Marker(label="t_max", x=worst.quantities["t_max_full_cycle_s"].value)],
        spans=[Span(label="acceleration", x_start=0.0, x_end=t_a),
               Span(label="deceleration", x_start=t_a + coast,
                    x_end=t_a + coast + drive.deceleration_time_s)],
        caption=(f"Full-cycle ratio {worst.quantities['psi_load_full_cycle'].value:.3f} "
                 "(loadcheck's evaluation, informative): the largest rope force of the FEM "
                 "1.001 two-mass model over the paper's cycle and the coast-time sweep, "
                 "relative to m1·r·a_max. The guideline's own case (one acceleration, then "
                 f"constant speed) gives psi_load = {worst.factors['psi_load'].value:.3f}."),
    )]


@dataclass(frozen=True)
class _DriveOnly:
    """A stand-in with a drive, for `largest_accelerations` of one drive."""

    drive: Drive


def rope_force_history(
    crane: CraneDefinition, configuration: ResolvedConfiguration, drive: Drive, coast_time_s: float,
    n_times: int = 1200,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Times and k1·|z(t)|/(m1·a_m) of one cycle, exact, up to the end of the window."""
    from loadcheck.dynamics import modal_system, response, slewing_acceleration
    from loadcheck.dynamics.sweep import PERIODS_AFTER_MOTION, damped_period_s

    model = TwoMassModel.of(crane, configuration)
    zeta = crane.analysis.damping_ratio
    system = modal_system(model.mass_matrix()[None], model.stiffness_matrix()[None], zeta)
    jerk = None if drive.jerk_time_s is None else np.array([drive.jerk_time_s])
    excitation = slewing_acceleration(drive.profile, np.array([drive.speed_rad_s]),
                                      np.array([drive.acceleration_rad_s2]),
                                      np.array([coast_time_s]), jerk,
                                      deceleration_rad_s2=np.array([drive.braking_rad_s2]))
    t_end = max(crane.analysis.duration_s, float(excitation.end_time_s[0])
                + PERIODS_AFTER_MOTION * damped_period_s(model.omega_r_rad_s, zeta))
    times = np.linspace(0.0, t_end, n_times)
    q, _ = response(system, model.load_vector()[None], excitation, times)
    a_m = model.radius_m * float(largest_accelerations([_DriveOnly(drive)])[0])
    return times, np.abs(q[0, SWING]) * model.rope_stiffness_n_m / (model.load_mass_kg * a_m)
