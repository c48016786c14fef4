"""Built-in plugin: FEM 1.001 (1998), the two-degree-of-freedom model of horizontal movements.

The model (Stölzner et al. 2020 §2.2, Fig. 1, eqs. 1–2; DESIGN.md "FEM 1.001"):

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

The hoist-load factor psi_load = max |k1·z(t)| / (m1·a_m) over the whole cycle and the
free swing after it, worst over the coast-time sweep, is solved exactly by the shared
solver `loadcheck.dynamics` (modal closed form, rigid-body mode included). The structure
factor psi_structure = 2 is the guideline's fixed value (`standards/fem1001_1998.toml`).

`psi_load_envelope` is the upper envelope of the guideline's chart, for a drive that
holds its speed after accelerating (ẍ = 0 from t_a on, so the load swings at ω_a):
with θ = ω_r·t_a and ω_r²/ω_a² = 1 + μ the swing amplitude ratio after t_a is
√((1 − cos θ)² + (1 + μ)·sin²θ) = √(2 + μ − 2·cos θ − μ·cos²θ), whose maximum over θ is
2 for μ ≤ 1 (at cos θ = −1) and (1 + μ)/√μ for μ > 1 (at cos θ = −1/μ).

Forces and torque: psi_structure on the structure's inertia forces, psi_load on the hoist
load's, 1 on the centrifugal forces (`loadcheck.rigid_body`). Every result carries the
paper's criticism of the model as a warning, and, for comparison, the vibration model's
Φ5,p of the same case (through `loadcheck.plugins.stoelzner2020.sweeps`) with the ratio
psi_load/|Φ5,p| and both factors over the coast times.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from loadcheck import hookimpl
from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.deflection import boom_tip_deflection
from loadcheck.descriptors import Case, MethodDescriptor
from loadcheck.dynamics import modal_system, peak_abs, response, slewing_acceleration
from loadcheck.dynamics.coast_time import worst_coast_time
from loadcheck.dynamics.vibration_model import rope_stiffness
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
)
from loadcheck.rigid_body import AppliedFactor, rigid_body_loads
from loadcheck.standards_data import Edition, load_editions

KIND = "fem1001_two_mass"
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
            MethodDescriptor(
                id=data.method_id,
                standard=data.standard,
                edition=data.edition,
                title=data.title,
                clauses=tuple(data.clauses.values()),
                evaluate=_single(edition),
                evaluate_batch=_batch(edition),
                description=f"{data.notes} {PROVENANCE_NOTE}".strip(),
                options={},
                data_file=edition.path,
                data_sha256=edition.sha256,
            )
        )


def _single(edition: Edition) -> Callable[[Case], CaseResult]:
    def evaluate(case: Case) -> CaseResult:
        return evaluate_cases(edition, [case])[0]

    return evaluate


def _batch(edition: Edition) -> Callable[[Sequence[Case]], list[CaseResult]]:
    def evaluate_batch(cases: Sequence[Case]) -> list[CaseResult]:
        return evaluate_cases(edition, cases)

    return evaluate_batch


# --------------------------------------------------------------------------- the model


def reduced_mass_kg(crane: CraneDefinition, radius_m: float) -> float:
    """m2 = (Σ m_i·r_i² + J_drive)/r²: the slewing part reduced to the load radius r."""
    return crane.structure_inertia_kg_m2 / radius_m**2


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
    def of(cls, crane: CraneDefinition, configuration: Configuration) -> TwoMassModel:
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


# --------------------------------------------------------------------------- the sweep


@dataclass(frozen=True)
class Sweep:
    """psi_load over the coast times of one case, and the worst of them."""

    coast_times_s: NDArray[np.float64]
    psi_load: NDArray[np.float64]
    t_max_s: NDArray[np.float64]
    worst_coast_time_s: float
    worst_psi_load: float
    worst_t_max_s: float
    searched_continuously: bool


def psi_load_of(
    models: Sequence[TwoMassModel],
    drives: Sequence[Drive],
    coast_times_s: NDArray[np.float64],
    damping_ratio: float,
    duration_s: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """psi_load and t_max of each (model, drive, t_B), all of one profile, in one batch.

    The window runs to max(duration_s, end of motion + 2·T_r): the swing after the motion
    is a free (decaying) oscillation of one mode, so nothing beyond it can be larger and
    the maximum is that of the whole time axis.
    """
    profiles = {d.profile for d in drives}
    if len(profiles) != 1:
        raise ValueError("one batch must share one drive profile")
    mass = np.stack([m.mass_matrix() for m in models])
    stiffness = np.stack([m.stiffness_matrix() for m in models])
    load = np.stack([m.load_vector() for m in models])
    speed = np.array([d.speed_rad_s for d in drives])
    accel = np.array([d.acceleration_rad_s2 for d in drives])
    coast = np.asarray(coast_times_s, dtype=float)
    jerk = None
    if profiles == {"jerk_limited"}:
        jerk = np.array([float(d.jerk_time_s or 0.0) for d in drives])
    excitation = slewing_acceleration(profiles.pop(), speed, accel, coast, jerk)
    system = modal_system(mass, stiffness, damping_ratio)
    t_end = search_window_s(duration_s, excitation.end_time_s,
                            np.array([m.period_r_s for m in models]), damping_ratio)
    peak = peak_abs(system, load, excitation, SWING, t_end)
    k1 = np.array([m.rope_stiffness_n_m for m in models])
    m1 = np.array([m.load_mass_kg for m in models])
    a_m = np.array([m.radius_m for m in models]) * accel
    psi = np.abs(np.asarray(peak.value)) * k1 / (m1 * a_m)
    return psi, np.asarray(peak.t_max, dtype=float)


def search_window_s(duration_s: float, motion_end_s, period_r_s, damping_ratio: float):
    """The window searched: analysis.duration_s, or the motion and two (damped) periods
    2·T_r/√(1 − ζ²) after it if longer. Nothing later can exceed the first swing after the
    motion, so the maximum is that of the whole time axis. Works on arrays too."""
    return np.maximum(duration_s,
                      motion_end_s + 2 * period_r_s / math.sqrt(1.0 - damping_ratio**2))


def sweeps(cases: Sequence[Case], models: Sequence[TwoMassModel]) -> list[Sweep]:
    """The coast-time sweep of every case, batched by (profile, damping ratio)."""
    groups: dict[tuple[str, float], list[int]] = {}
    for i, case in enumerate(cases):
        key = (case.drive.profile, case.crane.analysis.damping_ratio)
        groups.setdefault(key, []).append(i)
    result: dict[int, Sweep] = {}
    for (_, damping), members in groups.items():
        duration = max(cases[i].crane.analysis.duration_s for i in members)
        rows = [(i, t) for i in members for t in cases[i].crane.analysis.coast_times_s]
        psi, t_max = psi_load_of(
            [models[i] for i, _ in rows], [cases[i].drive for i, _ in rows],
            np.array([t for _, t in rows]), damping, duration,
        )
        best: dict[int, tuple[float, float, float]] = {}
        listed: dict[int, tuple[NDArray[np.float64], ...]] = {}
        start = 0
        for i in members:
            coast = np.array(cases[i].crane.analysis.coast_times_s, dtype=float)
            n = len(coast)
            listed[i] = (coast, psi[start:start + n], t_max[start:start + n])
            start += n
            worst = int(np.argmax(listed[i][1]))
            best[i] = (float(coast[worst]), float(listed[i][1][worst]),
                       float(listed[i][2][worst]))
        continuous = [i for i in members
                      if cases[i].crane.analysis.coast_time_search == "continuous"
                      and listed[i][0].max() > listed[i][0].min()]
        if continuous:
            found = _continuous_search(
                [models[i] for i in continuous], [cases[i].drive for i in continuous],
                np.array([listed[i][0].min() for i in continuous]),
                np.array([listed[i][0].max() for i in continuous]), damping, duration,
            )
            for i, refined in zip(continuous, found, strict=True):
                if refined[1] > best[i][1]:
                    best[i] = refined
        for i in members:
            searched = cases[i].crane.analysis.coast_time_search == "continuous"
            result[i] = Sweep(*listed[i], *best[i], searched_continuously=searched)
    return [result[i] for i in range(len(cases))]


def _continuous_search(
    models: Sequence[TwoMassModel], drives: Sequence[Drive], low_s: NDArray[np.float64],
    high_s: NDArray[np.float64], damping_ratio: float, duration_s: float,
) -> list[tuple[float, float, float]]:
    """Worst t_B in [low, high] per case by the shared search `worst_coast_time`.

    Its window is fixed per case: long enough for the longest cycle plus 2·T_r, which
    changes no peak (nothing after the motion exceeds the first swing after it).
    """
    profile = drives[0].profile
    system = modal_system(np.stack([m.mass_matrix() for m in models]),
                          np.stack([m.stiffness_matrix() for m in models]), damping_ratio)
    speed = np.array([d.speed_rad_s for d in drives])
    accel = np.array([d.acceleration_rad_s2 for d in drives])
    jerk = (np.array([float(d.jerk_time_s or 0.0) for d in drives])
            if profile == "jerk_limited" else None)
    t_end = search_window_s(duration_s, 2 * speed / accel + high_s,
                            np.array([m.period_r_s for m in models]), damping_ratio)
    search = worst_coast_time(system, np.stack([m.load_vector() for m in models]), profile,
                              speed, accel, jerk, low_s, high_s, SWING, t_end)
    k1 = np.array([m.rope_stiffness_n_m for m in models])
    m1 = np.array([m.load_mass_kg for m in models])
    a_m = np.array([m.radius_m for m in models]) * accel
    psi = np.abs(search.peak.value) * k1 / (m1 * a_m)
    return [(float(t), float(p), float(m))
            for t, p, m in zip(search.coast_time_s, psi, search.peak.t_max, strict=True)]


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


def evaluate_cases(edition: Edition, cases: Sequence[Case]) -> list[CaseResult]:
    """FEM 1.001 results of every case; the sweeps run as few solver batches."""
    problems = edition_problems(edition)
    if problems:
        raise ValueError("; ".join(problems))
    models = [TwoMassModel.of(c.crane, c.configuration) for c in cases]
    compared = vibration_model_comparison(cases)
    return [
        _result(edition, case, model, sweep, comparison)
        for case, model, sweep, comparison in zip(
            cases, models, sweeps(cases, models), compared, strict=True)
    ]


VIBRATION_MODEL_SOURCE = "Stölzner et al. (2020)"
VIBRATION_MODEL_CLAUSE = (
    "§3, eq. 10 (Φ5,p at the t_B and t_max of the largest boom-tip deflection), "
    "computed by the method stoelzner2020 for the same case"
)


@dataclass(frozen=True)
class VibrationModelComparison:
    """The vibration model's hoist-load factor Φ5,p for the same case (paper §3)."""

    coast_time_s: float
    """The vibration model's worst t_B (largest Φ5,s)."""
    phi5_load: float
    """Φ5,p at that t_B, as the stoelzner2020 method reports it (signed)."""
    phi5_load_by_coast_time: NDArray[np.float64]
    """Φ5,p at each listed coast time."""


def vibration_model_comparison(
    cases: Sequence[Case],
) -> list[VibrationModelComparison | str]:
    """Φ5,p of the vibration model per case, or why it is not available.

    Computed through the public `sweeps` of ``loadcheck.plugins.stoelzner2020`` (the
    identification of m2 and k2 lives there only); a case it cannot compute gets the
    reason instead, and the FEM 1.001 result stands without the comparison.
    """
    try:
        from loadcheck.plugins import stoelzner2020
    except ImportError as exc:
        return [f"the vibration model is not installed ({exc})"] * len(cases)
    try:
        found = stoelzner2020.sweeps(cases)
    except Exception:  # isolate the cases it cannot compute
        found = []
        for case in cases:
            try:
                found.extend(stoelzner2020.sweeps([case]))
            except Exception as exc:  # the comparison is informative only
                found.append(f"{type(exc).__name__}: {exc}")
    out: list[VibrationModelComparison | str] = []
    for sweep in found:
        if isinstance(sweep, str):
            out.append(sweep)
            continue
        worst = sweep.worst()
        coast, phi5_load = worst.coast_time_s, worst.phi5_load
        out.append(VibrationModelComparison(
            coast_time_s=float(coast), phi5_load=float(phi5_load),
            phi5_load_by_coast_time=np.asarray(sweep.phi5_load, dtype=float)))
    return out


def _result(edition: Edition, case: Case, model: TwoMassModel, sweep: Sweep,
            comparison: VibrationModelComparison | str) -> CaseResult:
    data = edition.data
    source = data.source_document
    clauses = data.clauses
    drive = case.drive
    t_a = drive.acceleration_time_s
    a_m = model.radius_m * drive.acceleration_rad_s2
    mu = model.mass_ratio

    def fixed(name: str) -> Factor:
        f = data.factors[name]
        assert f.value is not None
        checked = "checked" if f.checked_against_licensed_text else "not checked"
        return Factor(value=f.value,
                      description=f"{f.description} ({f.source}; {checked} against the "
                                  "licensed text)",
                      source_document=source, clause=f.clause,
                      checked_against_licensed_text=f.checked_against_licensed_text)

    search = "continuous search between the listed values" if sweep.searched_continuously \
        else "listed values"
    factors = {
        "psi_structure": fixed("psi_structure"),
        "psi_load": Factor(
            value=sweep.worst_psi_load,
            description=(
                "ψ on the hoist load's inertia force, max |k1·z(t)|/(m1·a_m) over "
                "acceleration, coast, deceleration and the swing after, worst coast time "
                f"t_B = {sweep.worst_coast_time_s:g} s ({search}); solved by loadcheck "
                "from the guideline's model, not a prescribed value"
            ),
            source_document=source, clause=clauses["hoist_load"],
        ),
        "psi_load_envelope": Factor(
            value=psi_load_envelope(mu),
            description=(
                "upper envelope of the guideline's chart for a drive that holds its speed "
                "after accelerating: 2 for μ ≤ 1, (1+μ)/√μ for μ > 1; derived by loadcheck "
                "from the model, not read from the chart; informative"
            ),
            source_document=source, clause=clauses["envelope"],
        ),
        "phi5_centrifugal": fixed("phi5_centrifugal"),
    }
    loads = rigid_body_loads(
        case.crane, case.configuration, drive,
        structure_inertia=AppliedFactor("psi_structure", factors["psi_structure"].value),
        load_inertia=AppliedFactor("psi_load", factors["psi_load"].value),
        centrifugal=AppliedFactor("phi5_centrifugal", factors["phi5_centrifugal"].value),
        source_document=source,
        inertia_clause=clauses["structure"],
        centrifugal_clause=clauses["centrifugal"],
    )
    forces = [
        f.model_copy(update={"clause": clauses["hoist_load"]})
        if f.kind == "inertia" and f.factor_name == "psi_load" else f
        for f in loads.forces
    ]

    def q(value: float, unit: str, description: str, clause: str | None = None) -> Quantity:
        return Quantity(value=value, unit=unit, description=description,
                        source_document=source, clause=clause or clauses["model"])

    freq = clauses["frequency_check"]
    quantities = dict(loads.quantities)
    quantities.update(boom_tip_deflection(
        case.configuration, drive,
        AppliedFactor("psi_structure", factors["psi_structure"].value)))
    quantities.update({
        "load_mass_kg": q(model.load_mass_kg, "kg", "m1, the hoist load"),
        "reduced_mass_kg": q(model.reduced_mass_kg, "kg",
                             "m2 = (Σ m_i·r_i² + J_drive)/r², reduced to the load radius"),
        "rope_stiffness_n_m": q(model.rope_stiffness_n_m, "N/m", "k1 = m1·g/l (eq. 1)"),
        "mass_ratio": q(mu, "1", "μ = m1/m2"),
        "omega_a_rad_s": q(model.omega_a_rad_s, "rad/s", "ω_a = √(g/l)", freq),
        "omega_b_rad_s": q(model.omega_b_rad_s, "rad/s", "ω_b = √(k1/m2)", freq),
        "omega_r_rad_s": q(model.omega_r_rad_s, "rad/s", "ω_r = √(ω_a² + ω_b²)", freq),
        "period_r_s": q(model.period_r_s, "s", "T_r = 2π/ω_r", freq),
        "beta": q(t_a / model.period_r_s, "1",
                  "β = t_a/T_r, acceleration (and deceleration) time over the period", freq),
        "driving_force_n": q((model.load_mass_kg + model.reduced_mass_kg) * a_m, "N",
                             "F = (m1 + m2)·a_m on m2 while accelerating"),
        "worst_coast_time_s": q(sweep.worst_coast_time_s, "s",
                                "coast time t_B that gives psi_load", clauses["hoist_load"]),
        "t_max_s": q(sweep.worst_t_max_s, "s",
                     "time of the largest rope force at the worst t_B", clauses["hoist_load"]),
        "rope_force_max_n": q(sweep.worst_psi_load * model.load_mass_kg * a_m, "N",
                              "max |k1·z| = psi_load·m1·a_m", clauses["hoist_load"]),
        "psi_load_speed_held": q(
            psi_load_speed_held(mu, model.omega_r_rad_s * t_a), "1",
            "ψ of the load for this t_a if the drive held its speed after accelerating "
            "(the chart's variant), max(1 − cos min(θ, π), √(2 + μ − 2cos θ − μcos²θ)), "
            "θ = ω_r·t_a", clauses["envelope"]),
    })
    quantities["simulated_duration_s"] = q(
        float(search_window_s(case.crane.analysis.duration_s,
                              2 * t_a + sweep.worst_coast_time_s, model.period_r_s,
                              case.crane.analysis.damping_ratio)), "s",
        "window searched for the largest rope force: analysis.duration_s, or the motion and "
        "2·T_r/√(1 − ζ²) after it if longer (nothing later can exceed the first swing after "
        "the motion)",
        clauses["hoist_load"])
    warnings = [CRITICISM]
    rows = [[float(t), float(p), float(m)]
            for t, p, m in zip(sweep.coast_times_s, sweep.psi_load, sweep.t_max_s, strict=True)]
    listed_worst = float(np.max(sweep.psi_load))
    if sweep.worst_psi_load > listed_worst:
        rows.append([sweep.worst_coast_time_s, sweep.worst_psi_load, sweep.worst_t_max_s])
        rows.sort(key=lambda r: r[0])
        if sweep.worst_psi_load > listed_worst * (1 + 1e-6):
            warnings.append(
                f"the listed coast times miss the worst case: t_B = "
                f"{sweep.worst_coast_time_s:.4g} s gives psi_load = {sweep.worst_psi_load:.4f}, "
                f"{sweep.worst_psi_load / listed_worst - 1:+.2%} above the listed values' "
                f"{listed_worst:.4f} (continuous coast-time search)")
    tables = [Table(
        title="FEM 1.001 hoist-load factor over the coast time t_B",
        columns=["coast time t_B", "psi_load", "t_max"],
        units=["s", "1", "s"],
        rows=rows,
        plot_columns=["psi_load"],
    )]
    if isinstance(comparison, VibrationModelComparison):
        vibration = comparison.phi5_load
        quantities["vibration_model_phi5_load"] = Quantity(
            value=vibration, unit="1",
            description=(f"Φ5,p of the vibration model for the same case, at its worst "
                         f"t_B = {comparison.coast_time_s:g} s"),
            source_document=VIBRATION_MODEL_SOURCE, clause=VIBRATION_MODEL_CLAUSE)
        if abs(vibration) > 1e-12:
            quantities["psi_load_to_vibration_model_phi5_load"] = q(
                sweep.worst_psi_load / abs(vibration), "1",
                "psi_load / |Φ5,p|: the FEM 1.001 hoist-load factor over the vibration "
                "model's (Stölzner et al. 2020 §3, eq. 10), each at its own worst t_B",
                clauses["hoist_load"])
        tables.append(Table(
            title="Hoist-load factors over t_B: FEM 1.001 psi_load and the vibration "
                  "model's Φ5,p (Stölzner et al. 2020 §3, eq. 10)",
            columns=["coast time t_B", "psi_load", "phi5_load vibration model"],
            units=["s", "1", "1"],
            rows=[[float(t), float(p), float(v)] for t, p, v in zip(
                sweep.coast_times_s, sweep.psi_load, comparison.phi5_load_by_coast_time,
                strict=True)],
            plot_columns=["psi_load", "phi5_load vibration model"],
        ))
    else:
        warnings.append(f"no comparison with the vibration model: {comparison}")
    return CaseResult(
        configuration=case.configuration.name,
        drive=drive.name,
        method=data.method_id,
        factors=factors,
        governing_factors=GOVERNING_FACTORS,
        forces=forces,
        slewing_torque_rigid_nm=loads.torque_rigid,
        slewing_torque_design_nm=loads.torque_design,
        quantities=quantities,
        tables=tables,
        clauses=list(clauses.values()),
        warnings=warnings,
    )


# --------------------------------------------------------------------------- report figure


@hookimpl
def loadcheck_report_figures(method_id: str, summary: LoadSummary) -> list[Figure] | None:
    """The rope-force history of the case with the largest psi_load, at its worst t_B."""
    method_ids = {e.data.method_id for e in load_editions().of_kind(KIND)}
    if method_id not in method_ids:
        return None
    records = [r for r in summary.for_method(method_id) if r.status == "ok"]
    if not records:
        return None
    worst = max(records, key=lambda r: r.factors["psi_load"].value)
    crane = summary.crane
    configuration = next(c for c in crane.configurations if c.name == worst.configuration)
    drive = next(d for d in crane.drives if d.name == worst.drive)
    coast = worst.quantities["worst_coast_time_s"].value
    times, ratio = rope_force_history(crane, configuration, drive, coast)
    t_a = drive.acceleration_time_s
    return [Figure(
        title=f"FEM 1.001 rope force, {worst.configuration}, {worst.drive}",
        x_label="time t", x_unit="s", y_label="rope force ratio k1·|z|/(m1·a_m)", y_unit="1",
        series=[Series(label=f"t_B = {coast:g} s", x=times.tolist(), y=ratio.tolist())],
        markers=[Marker(label="t_max", x=worst.quantities["t_max_s"].value)],
        spans=[Span(label="acceleration", x_start=0.0, x_end=t_a),
               Span(label="deceleration", x_start=t_a + coast, x_end=2 * t_a + coast)],
        caption=(f"psi_load = {worst.factors['psi_load'].value:.3f}: the largest rope force "
                 "of the FEM 1.001 two-mass model over the sweep, relative to m1·a_m."),
    )]


def rope_force_history(
    crane: CraneDefinition, configuration: Configuration, drive: Drive, coast_time_s: float,
    n_times: int = 1200,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Times and k1·|z(t)|/(m1·a_m) of one cycle, exact, up to the end of the window."""
    model = TwoMassModel.of(crane, configuration)
    zeta = crane.analysis.damping_ratio
    system = modal_system(model.mass_matrix()[None], model.stiffness_matrix()[None], zeta)
    jerk = None if drive.jerk_time_s is None else np.array([drive.jerk_time_s])
    excitation = slewing_acceleration(drive.profile, np.array([drive.speed_rad_s]),
                                      np.array([drive.acceleration_rad_s2]),
                                      np.array([coast_time_s]), jerk)
    t_end = float(search_window_s(crane.analysis.duration_s, float(excitation.end_time_s[0]),
                                  model.period_r_s, zeta))
    times = np.linspace(0.0, t_end, n_times)
    q, _ = response(system, model.load_vector()[None], excitation, times)
    a_m = model.radius_m * drive.acceleration_rad_s2
    return times, np.abs(q[0, SWING]) * model.rope_stiffness_n_m / (model.load_mass_kg * a_m)
