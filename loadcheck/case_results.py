"""The core's share of every result: what a method does not compute itself.

A method returns factors by role and its own quantities (`loadcheck.descriptors`). From
them, the same way for every method, this module builds its columnar `MethodResults`:

- design forces per mass item and hoist load: rigid-body force × max(|factor|, 1) of the
  factor of the item's role (a factor below 1 never lowers a force below the rigid-body
  force; the factor itself is reported as computed, with a warning);
- the design slewing torque ω̇·(a_s·(Σ m_i·r_i² + J_drive) + a_p·m1·r²), a = max(|Φ|, 1);
- the quasi-static boom-tip deflection Φ_s·x2,m (Stölzner et al. 2020, eq. 8, with k2, m2
  of the configuration), so every method can be compared as in the paper's Figs. 6 and 9;
- the hoist load's swing angle |Φ_load|·a_m/g;
- verdicts (`loadcheck.verdicts`), plausibility warnings (`loadcheck.plausibility`), the
  governing case, and the tables of the governing cases.

The rigid-body kinetics every method shares (ISO 8686-1: the hoist load fixed at the load
radius) is computed once per run (`rigid_body_table`). `case_records` turns a method's
columns back into one `CaseResult` per case.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from loadcheck.answers import Answers
from loadcheck.configurations import ResolvedConfiguration
from loadcheck.constants import GRAVITY_M_S2
from loadcheck.crane import CraneDefinition, Drive
from loadcheck.descriptors import (
    OPTIONAL_ROLES,
    OWN_STATIC_DEFLECTION,
    Column,
    MethodDescriptor,
    NotApplicable,
)
from loadcheck.load_effects import largest_magnitude, root_moments
from loadcheck.maxima import envelope_cases, maximum_by
from loadcheck.plausibility import case_warnings
from loadcheck.results import (
    CaseTables,
    CaseWarning,
    ColumnInfo,
    ColumnTable,
    DesignForces,
    EnvelopePoint,
    LoadEffect,
    MethodResults,
    RigidBody,
    Table,
    VerdictColumn,
)
from loadcheck.verdicts import (
    drive_torque_validity,
    factor_verdict,
    nullable,
    torque_verdict,
)

HOIST_LOAD = "hoist load"
RIGID_SOURCE = "ISO 8686-1:2012 rigid-body model"
RIGID_CLAUSE = "rigid-body kinetics of slewing (hoist load fixed at the load radius)"
DEFLECTION_SOURCE = "Stölzner et al. (2020)"
DEFLECTION_CLAUSE = "§3, eq. 8 (x2,m = −(m1 + m2)·a_m/k2)"

CONFIGURATION_COLUMNS = {
    "load_kg": ("kg", "hoist load m1"),
    "radius_m": ("m", "load radius r"),
    "rope_length_m": ("m", "pendulum length l"),
    "omega1_rad_s": ("rad/s", "ω1, lowest natural frequency (boom tip and load in phase)"),
    "omega2_rad_s": ("rad/s", "ω2, natural frequency with boom tip and load out of phase"),
    "structure_stiffness_n_per_m": ("N/m", "k2, lateral stiffness of the structure at the "
                                           "load radius (eqs. 4–6)"),
    "structure_mass_kg": ("kg", "m2, the structure's mass reduced to the load radius "
                                "(eqs. 4–6)"),
    "load_fraction": ("1", "fraction of the load chart's rated load (working range; empty "
                           "for an explicit configuration)"),
}
"""The inputs of each configuration, as columns of the summary and the exports."""

RIGID_COLUMNS = {
    "slewing_torque_rigid_nm": ("N·m", "a_max·(Σ m_i·r_i² + J_drive + m1·r²), rigid-body "
                                       "slewing torque at the profile's largest acceleration"),
    "tangential_acceleration_m_s2": ("m/s²", "r·a_max at the load radius"),
    "slewing_acceleration_max_rad_s2": ("rad/s²", "a_max, the largest angular acceleration of "
                                                  "the drive's profile: ω̇ (rectangular) or "
                                                  "ω/(t_a − t_j) (jerk-limited)"),
    "slewing_acceleration_basis_rad_s2": (
        "rad/s²", "a_basis, the angular acceleration of the static calculation's rigid-body "
        "loads (design.static_acceleration_basis; ω̇ as stated where none is given)"),
    "acceleration_time_s": ("s", "t_a = ω/ω̇"),
    "structure_inertia_kg_m2": ("kg·m²", "Σ m_i·r_i² + J_drive of the slewing part"),
    "load_inertia_kg_m2": ("kg·m²", "m1·r² of the hoist load at the load radius"),
    "x2_static_m": ("m", "x2,m = −(m1 + m2)·r·a_max/k2, quasi-static suspension-point "
                         "deflection (negative for a positive slewing acceleration)"),
}


def configuration_table(configurations: Sequence[ResolvedConfiguration]) -> ColumnTable:
    """The inputs of every configuration run, a column each."""
    rows = [{name: getattr(c, name) for name in CONFIGURATION_COLUMNS} for c in configurations]
    return ColumnTable.model_construct(
        columns=[ColumnInfo.model_construct(name=n, unit=u, description=d, kind="input",
                                            source_document=None, clause=None, role=None,
                                            checked_against_licensed_text=None)
                 for n, (u, d) in CONFIGURATION_COLUMNS.items()],
        values={n: [row[n] for row in rows] for n in CONFIGURATION_COLUMNS},
    )


@dataclass(frozen=True)
class CaseArrays:
    """Per-case inputs of the run as arrays (n cases, configuration-major)."""

    configuration: NDArray[np.intp]
    drive: NDArray[np.intp]
    load_kg: NDArray[np.float64]
    radius_m: NDArray[np.float64]
    speed_rad_s: NDArray[np.float64]
    acceleration_rad_s2: NDArray[np.float64]
    """ω̇ as stated (the mean over t_a)."""
    acceleration_max_rad_s2: NDArray[np.float64]
    """a_max of the profile: the acceleration of every rigid-body load."""
    acceleration_basis_rad_s2: NDArray[np.float64]
    """a_basis: the static calculation's acceleration (`design.static_acceleration_basis`)."""
    structure_inertia_kg_m2: NDArray[np.float64]
    """Σ m_i·r_i² + J_drive per case (items at the load radius at r)."""
    lever_arm_m: NDArray[np.float64]
    """(n, items + 1): the radius of each item, the hoist load's (the load radius) last."""
    item_names: tuple[str, ...]
    inertia_n: NDArray[np.float64]
    """(n, items + 1): rigid-body inertia forces, the hoist load last."""
    centrifugal_n: NDArray[np.float64]
    x2_static_m: NDArray[np.float64]
    rope_length_m: NDArray[np.float64]
    load_fraction: NDArray[np.object_]
    """None for an explicit configuration."""

    @property
    def size(self) -> int:
        return int(self.configuration.size)

    @property
    def load_inertia_kg_m2(self) -> NDArray[np.float64]:
        return self.load_kg * self.radius_m**2

    @property
    def tangential_acceleration_m_s2(self) -> NDArray[np.float64]:
        return self.radius_m * self.acceleration_max_rad_s2

    @property
    def total_inertia_kg_m2(self) -> NDArray[np.float64]:
        """Σ m_i·r_i² + J_drive + m1·r²."""
        return self.structure_inertia_kg_m2 + self.load_inertia_kg_m2

    @property
    def slewing_torque_rigid_nm(self) -> NDArray[np.float64]:
        """a_max·(Σ m_i·r_i² + J_drive + m1·r²)."""
        return self.acceleration_max_rad_s2 * self.total_inertia_kg_m2

    @property
    def basis_ratio(self) -> NDArray[np.float64]:
        """a_max / a_basis: what turns a method factor into the factor the verdict checks."""
        return self.acceleration_max_rad_s2 / self.acceleration_basis_rad_s2


def case_arrays(crane: CraneDefinition, configurations: Sequence[ResolvedConfiguration],
                drives: Sequence[Drive], table: ColumnTable) -> CaseArrays:
    n_c, n_d = len(configurations), len(drives)
    ci = np.repeat(np.arange(n_c), n_d)
    di = np.tile(np.arange(n_d), n_c)
    col = {k: np.asarray(v, dtype=float) for k, v in table.values.items()
           if k != "load_fraction"}
    m1, r = col["load_kg"][ci], col["radius_m"][ci]
    m2, k2 = col["structure_mass_kg"][ci], col["structure_stiffness_n_per_m"][ci]
    w = np.array([d.speed_rad_s for d in drives])[di]
    wd = np.array([d.acceleration_rad_s2 for d in drives])[di]
    a_max = np.array([d.largest_acceleration_rad_s2 for d in drives])[di]
    items = crane.masses.items
    mass = np.array([i.mass_kg for i in items])
    at_load = np.array([i.at_load_radius for i in items], dtype=bool)
    lever = np.empty((ci.size, mass.size + 1))
    lever[:, :-1] = np.array([0.0 if i.at_load_radius else i.radius_m for i in items])
    lever[:, :-1][:, at_load] = r[:, None]  # the trolley at each configuration's radius
    lever[:, -1] = r
    item_mr = mass * lever[:, :-1]
    structure_inertia = (np.sum(mass * lever[:, :-1]**2, axis=1)
                         + crane.masses.drive_inertia_kg_m2)
    inertia = np.empty_like(lever)
    inertia[:, :-1] = a_max[:, None] * item_mr
    inertia[:, -1] = m1 * r * a_max
    basis = crane.design.static_acceleration_basis or "stated_mean"
    if basis == "profile_max":
        a_basis = a_max
    elif basis == "drive_torque_limit":
        a_basis = crane.design.drive_torque_limit_nm / (structure_inertia + m1 * r**2)
    else:
        a_basis = wd
    centrifugal = np.empty_like(inertia)
    centrifugal[:, :-1] = (w**2)[:, None] * item_mr
    centrifugal[:, -1] = m1 * r * w**2
    return CaseArrays(
        configuration=ci, drive=di, load_kg=m1, radius_m=r, speed_rad_s=w,
        acceleration_rad_s2=wd, acceleration_max_rad_s2=a_max,
        acceleration_basis_rad_s2=np.asarray(a_basis, dtype=float),
        structure_inertia_kg_m2=structure_inertia, lever_arm_m=lever,
        item_names=tuple(i.name for i in crane.masses.items),
        inertia_n=inertia, centrifugal_n=centrifugal,
        x2_static_m=-(m1 + m2) * r * a_max / k2,
        rope_length_m=col["rope_length_m"][ci],
        load_fraction=np.array(table.values["load_fraction"], dtype=object)[ci],
    )


def _info(name: str, column: Column | tuple[str, str], kind: str, source: str | None,
          clause: str | None, role: str | None = None,
          symbol: str | None = None) -> ColumnInfo:
    if isinstance(column, Column):
        return ColumnInfo.model_construct(
            name=name, unit=column.unit, description=column.description,
            source_document=column.source_document, clause=column.clause, kind=kind,
            role=role, checked_against_licensed_text=column.checked_against_licensed_text,
            symbol=column.symbol)
    unit, description = column
    return ColumnInfo.model_construct(name=name, unit=unit, description=description,
                                      source_document=source, clause=clause, kind=kind,
                                      role=role, checked_against_licensed_text=None,
                                      symbol=symbol)


def _checked_symbol(descriptor: MethodDescriptor, name: str) -> str | None:
    """The printed symbol of a checked factor ``<factor>_checked``: the method's own symbol
    of the factor with ',checked', when the method gives one (else derived from the name)."""
    factor = descriptor.factors.get(name.removesuffix(CHECKED)) if name.endswith(CHECKED) \
        else None
    return f"{factor.symbol},checked" if factor is not None and factor.symbol else None


def rigid_body_table(crane: CraneDefinition, arrays: CaseArrays) -> RigidBody:
    """The rigid-body kinetics of every case, once for the run."""
    values = {
        "slewing_torque_rigid_nm": arrays.slewing_torque_rigid_nm,
        "tangential_acceleration_m_s2": arrays.tangential_acceleration_m_s2,
        "slewing_acceleration_max_rad_s2": arrays.acceleration_max_rad_s2,
        "slewing_acceleration_basis_rad_s2": arrays.acceleration_basis_rad_s2,
        "acceleration_time_s": arrays.speed_rad_s / arrays.acceleration_rad_s2,
        "structure_inertia_kg_m2": arrays.structure_inertia_kg_m2,
        "load_inertia_kg_m2": arrays.load_inertia_kg_m2,
        "x2_static_m": arrays.x2_static_m,
    }
    columns = [
        _info(n, spec, "quantity",
              DEFLECTION_SOURCE if n == "x2_static_m" else RIGID_SOURCE,
              DEFLECTION_CLAUSE if n == "x2_static_m" else RIGID_CLAUSE)
        for n, spec in RIGID_COLUMNS.items()
    ]
    return RigidBody.model_construct(
        items=[*(i.name for i in crane.masses.items), HOIST_LOAD],
        inertia_n=arrays.inertia_n.tolist(),
        centrifugal_n=arrays.centrifugal_n.tolist(),
        quantities=ColumnTable.model_construct(
            columns=columns, values={n: v.tolist() for n, v in values.items()}),
    )


# --------------------------------------------------------------------------- one method


class MethodColumns:
    """A method's outcomes gathered chunk by chunk into columns (memory stays bounded:
    only the tables that can still be a governing case's are kept)."""

    def __init__(self, descriptor: MethodDescriptor, arrays: CaseArrays,
                 keep_tables: str = "governing") -> None:
        n = arrays.size
        self.descriptor, self.arrays, self.keep_tables = descriptor, arrays, keep_tables
        self.status = ["ok"] * n
        self.reason: list[str | None] = [None] * n
        self.factors = {name: np.full(n, np.nan) for name in descriptor.factors}
        self.quantities = {name: np.full(n, np.nan) for name in descriptor.quantities}
        self.warnings: dict[str, list[int]] = {}
        self.tables: dict[int, list[Table]] = {}
        self._best: dict[object, tuple[float, int]] = {}

    def add(self, start: int, answers: Answers) -> None:
        """The answers of cases start, start + 1, …"""
        providers: dict[int, Callable[[], Sequence[Table]]] = {}
        for i, outcome in enumerate(answers.each, start):
            if outcome is None:
                continue
            if isinstance(outcome, str):
                self.status[i], self.reason[i] = "error", outcome
                continue
            if isinstance(outcome, NotApplicable):
                self.status[i], self.reason[i] = "not_applicable", outcome.reason
                continue
            for name, value in outcome.factors.items():
                self.factors[name][i] = value
            for name, value in outcome.quantities.items():
                self.quantities[name][i] = value
            for message in outcome.warnings:
                self.warnings.setdefault(message, []).append(i)
            if outcome.tables:
                providers[i] = (lambda t=outcome.tables: t)
        for b in answers.batches:
            cases = b.position + start
            for name, values in b.factors.items():
                self.factors[name][cases] = values
            for name, values in b.quantities.items():
                self.quantities[name][cases] = values
            position_of_row = dict(zip(b.row.tolist(), cases.tolist(), strict=True))
            for row, messages in b.warnings.items():
                i = position_of_row.get(row)
                if i is not None:
                    for message in messages:
                        self.warnings.setdefault(message, []).append(i)
            if b.tables is not None:
                build = b.tables
                for row, i in position_of_row.items():
                    providers[i] = (lambda build=build, row=row: build(row))
        if not providers:
            return
        wanted = sorted(providers)
        if self.keep_tables != "all":
            wanted = self._new_best(wanted)
        for i in wanted:
            self.tables[i] = self._built(i, providers[i])
        if self.keep_tables != "all":
            best = {i for _, i in self._best.values()}
            for i in [i for i in self.tables if i not in best]:
                del self.tables[i]

    def _new_best(self, candidates: list[int]) -> list[int]:
        """Of the cases with tables (ascending), those that become the largest design
        slewing torque overall or of their drive (the first of equal values stays): the
        governing case by load effect (`MethodResults.governing_case`)."""
        index = np.array(candidates, dtype=np.intp)
        roles = self.descriptor.roles
        a = self.arrays
        applied = [np.maximum(np.abs(self.factors[roles[r]][index]), 1.0)
                   for r in ("structure_inertia", "load_inertia")]
        value = a.acceleration_max_rad_s2[index] * (
            applied[0] * a.structure_inertia_kg_m2[index]
            + applied[1] * a.load_inertia_kg_m2[index])
        value = np.where(np.isnan(value), -np.inf, value)
        drive = self.arrays.drive[index]
        chosen = []
        for key, among in (("all", np.arange(index.size)),
                           *((int(d), np.flatnonzero(drive == d)) for d in np.unique(drive))):
            k = among[int(np.argmax(value[among]))]
            best = self._best.get(key)
            if best is None or value[k] > best[0]:
                self._best[key] = (float(value[k]), int(index[k]))
                chosen.append(int(index[k]))
        return sorted(set(chosen))

    def _built(self, i: int, provider: Callable[[], Sequence[Table]]) -> list[Table]:
        try:
            tables = list(provider())
        except (Exception, SystemExit) as exc:  # a table is never worth the run; say so
            problem = f"could not build its tables for this case ({type(exc).__name__}: {exc})"
        else:
            strays = [type(t).__name__ for t in tables if not isinstance(t, Table)]
            if not strays:
                return tables
            problem = (f"gave tables for this case that are not Tables ({', '.join(strays[:3])}); "
                       "they are left out")
        self.warnings.setdefault(f"{self.descriptor.id} {problem}", []).append(i)
        return []

    def finish(self, crane: CraneDefinition) -> MethodResults:
        return method_results(self.descriptor, self, crane, self.arrays)


def _static_deflection(quantities: Mapping[str, NDArray[np.float64]], arrays: CaseArrays
                       ) -> NDArray[np.float64]:
    """x2,m per case: the method's own (`OWN_STATIC_DEFLECTION`) where it gives one, else
    the two-mass x2,m of the configuration's k2, m2."""
    own = quantities.get(OWN_STATIC_DEFLECTION)
    if own is None:
        return arrays.x2_static_m
    return np.where(np.isfinite(own), own, arrays.x2_static_m)


def method_results(
    descriptor: MethodDescriptor,
    gathered: MethodColumns,
    crane: CraneDefinition,
    arrays: CaseArrays,
) -> MethodResults:
    """The columnar results of one method from its gathered outcomes."""
    n = arrays.size
    status, reason = gathered.status, gathered.reason
    factors, quantities = gathered.factors, gathered.quantities
    warnings, tables = gathered.warnings, gathered.tables
    roles = dict(descriptor.roles)
    for optional, default in OPTIONAL_ROLES.items():
        roles.setdefault(optional, roles[default])
    raw_s = factors[roles["structure_inertia"]]
    raw_p = factors[roles["load_inertia"]]
    raw_c = factors[roles["centrifugal"]]
    applied_s, applied_p, applied_c = (np.maximum(np.abs(f), 1.0) for f in (raw_s, raw_p, raw_c))
    design_inertia = arrays.inertia_n.copy()
    design_inertia[:, :-1] *= applied_s[:, None]
    design_inertia[:, -1] *= applied_p
    design_centrifugal = arrays.centrifugal_n * applied_c[:, None]
    a_max = arrays.acceleration_max_rad_s2
    core = {
        "slewing_torque_design_nm": a_max * (applied_s * arrays.structure_inertia_kg_m2
                                             + applied_p * arrays.load_inertia_kg_m2),
        "suspension_point_deflection_m": raw_s * _static_deflection(quantities, arrays),
        "load_swing_angle_rad": np.abs(raw_p) * arrays.tangential_acceleration_m_s2
        / GRAVITY_M_S2,
    }
    s_name, p_name = roles["structure_inertia"], roles["load_inertia"]
    core_columns = {
        "slewing_torque_design_nm": ("N·m", f"a_max·(max(|{s_name}|, 1)·(Σ m_i·r_i² + J_drive) "
                                            f"+ max(|{p_name}|, 1)·m1·r²), design slewing "
                                            "torque"),
        "suspension_point_deflection_m": (
            "m", f"{s_name}·x2,m, quasi-static deflection of the load suspension point with "
            "this method's factor on the structure (signed as x2,m; "
            + ("the method's own x2,m where it gives one; " if OWN_STATIC_DEFLECTION in
               quantities else "")
            + "the boom tip only where r is the jib length)"),
        "load_swing_angle_rad": ("rad", f"|{p_name}|·r·a_max/g, the hoist load's swing angle "
                                        "the factor implies (small-angle pendulum)"),
    }
    governing = list(descriptor.checked)
    ratio = arrays.basis_ratio
    checked = {f"{g}{CHECKED}": np.maximum(np.abs(factors[g]), 1.0) * ratio for g in governing}
    for g in governing:
        core_columns[f"{g}{CHECKED}"] = (
            "1", f"max(|{g}|, 1)·a_max/a_basis: the factor the verdict checks against the "
            "assumed Φ5, relative to the static calculation's rigid-body loads "
            "(design.static_acceleration_basis)")
    core.update(checked)
    ok = np.array([s == "ok" for s in status])
    for values in (*factors.values(), *quantities.values(), *core.values(),
                   design_inertia, design_centrifugal):
        values[~ok] = np.nan

    governing_value = (np.max(np.stack(list(checked.values())), axis=0)
                       if governing else np.full(n, np.nan))
    drive_names = [d.name for d in crane.drives]
    effects = load_effect_records(descriptor, arrays, quantities, design_inertia,
                                  design_centrifugal, core, ok)
    torque_effect = next((e for e in effects if e.quantity == TORQUE_QUANTITY), None)
    governing_case = torque_effect.case if torque_effect is not None else None

    assumed = crane.design.phi5_assumed
    # a checked factor of 1 cannot fail (Φ5 assumed ≥ 1): not a result, no verdict
    verdicts = [factor_verdict(name, assumed, values, counted_above=1.0)
                for name, values in checked.items()]
    verdicts.append(_torque_check(quantities, core, crane, arrays, assumed))
    limit = crane.design.drive_torque_limit_nm
    if limit is not None:
        verdicts.append(drive_torque_validity(limit, quantities.get(
            DRIVE_TORQUE, core["slewing_torque_design_nm"])))

    for message, concerned in case_warnings(
            list(dict.fromkeys([*governing, s_name, p_name])), factors, p_name,
            core["load_swing_angle_rad"]):
        warnings.setdefault(message, []).extend(np.nonzero(concerned)[0].tolist())

    kept = tables
    source = descriptor.source_document
    core_clauses = {
        "slewing_torque_design_nm": f"{RIGID_CLAUSE}, with the factors by role",
        "suspension_point_deflection_m": DEFLECTION_CLAUSE,
        "load_swing_angle_rad": f"{RIGID_CLAUSE}; small-angle pendulum",
    }
    columns = [
        _info(name, column, "factor", None, None,
              role=next((r for r, f in roles.items() if f == name), None))
        for name, column in descriptor.factors.items()
    ]
    columns += [_info(name, column, "quantity", None, None)
                for name, column in descriptor.quantities.items()]
    columns += [_info(name, spec, "quantity",
                      DEFLECTION_SOURCE if name == "suspension_point_deflection_m" else source,
                      core_clauses.get(name, "loadcheck: verdict on the static basis"),
                      symbol=_checked_symbol(descriptor, name))
                for name, spec in core_columns.items()]
    values = {name: nullable(v) for name, v in (*factors.items(), *quantities.items(),
                                                *core.items())}
    return MethodResults.model_construct(
        method=descriptor.id,
        roles=roles,
        governing_factors=governing,
        table=ColumnTable.model_construct(columns=columns, values=values),
        status=status,
        reason=reason,
        governing_value=nullable(governing_value),
        governing_case=governing_case,
        governing_by_drive={drive_names[d]: w.index for d, w in maximum_by(
            arrays.drive.tolist(), np.abs(core["slewing_torque_design_nm"]).tolist()).items()},
        envelope=_envelope(arrays, drive_names, governing_value),
        design_forces=DesignForces.model_construct(
            inertia_n=_nullable_rows(design_inertia, ok),
            centrifugal_n=_nullable_rows(design_centrifugal, ok)),
        load_effects=effects,
        verdicts=verdicts,
        warnings=[CaseWarning.model_construct(message=m, cases=sorted(set(c)))
                  for m, c in warnings.items()],
        tables=[CaseTables.model_construct(case=i, tables=t) for i, t in sorted(kept.items())],
        clauses=list(descriptor.clauses),
    )


RING_TORQUE = "slewing_ring_torque_nm"
"""A method's own slewing-ring torque, if it has one (the vibration model): then the torque
check is on it, against Φ5 assumed × the rigid-body torque without J_drive on the static
basis; the rigid methods keep the design slewing torque against Φ5 assumed × T_rig."""
DRIVE_TORQUE = "drive_torque_nm"
"""A method's own drive torque, if it has one (the vibration model: the largest |T_ring +
J_drive·φ̈| over time and t_B): then the validity check is on it; the rigid methods' drive
torque is their design slewing torque."""
RING_TIMING = ("coast_time_ring_torque_s", "t_ring_torque_s")
"""The t_B and time of a method's own slewing-ring torque peak."""


def _torque_check(quantities: Mapping[str, NDArray[np.float64]],
                  core: Mapping[str, NDArray[np.float64]], crane: CraneDefinition,
                  arrays: CaseArrays, assumed: float) -> VerdictColumn:
    """The torque's strength check: a method's own slewing-ring torque against Φ5 assumed
    × a_basis·(Σ m_i·r_i² + m1·r²) (the ring does not carry J_drive), else the design
    slewing torque against Φ5 assumed × a_basis·(Σ m_i·r_i² + J_drive + m1·r²)."""
    a_basis = arrays.acceleration_basis_rad_s2
    ring = quantities.get(RING_TORQUE)
    if ring is None:
        return torque_verdict(core["slewing_torque_design_nm"],
                              assumed * a_basis * arrays.total_inertia_kg_m2, assumed)
    without_drive = arrays.total_inertia_kg_m2 - crane.masses.drive_inertia_kg_m2
    return torque_verdict(ring, assumed * a_basis * without_drive, assumed,
                          subject=RING_TORQUE)
CHECKED = "_checked"
"""Suffix of the column of a checked factor on the static basis: ``<factor>_checked``."""
TORQUE_QUANTITY = "slewing torque"
STRUCTURE_TIMING = ("coast_time_s", "t_max_s")
"""A method's quantities (if it has them) that give the t_B and time of its structure
factor's peak; the hoist load's own peak: `LOAD_TIMING`."""
LOAD_TIMING = ("coast_time_load_peak_s", "t_load_peak_s")


def load_effect_records(descriptor: MethodDescriptor, arrays: CaseArrays,
                        quantities: Mapping[str, NDArray[np.float64]],
                        design_inertia: NDArray[np.float64],
                        design_centrifugal: NDArray[np.float64],
                        core: Mapping[str, NDArray[np.float64]],
                        ok: NDArray[np.bool_]) -> list[LoadEffect]:
    """The governing case of every load quantity by its largest magnitude
    (`loadcheck.load_effects`), with the t_B and time of the peak where the method gives
    them (`STRUCTURE_TIMING`, `LOAD_TIMING`; the torque and moments take the structure's)."""
    items = [*arrays.item_names, HOIST_LOAD]
    jib, counter = root_moments(design_inertia, arrays.lever_arm_m)
    roles = descriptor.roles
    factors_of = {"structure": [roles["structure_inertia"]], "load": [roles["load_inertia"]],
                  "centrifugal": [roles["centrifugal"]], "own": [],
                  "torque": list(dict.fromkeys([roles["structure_inertia"],
                                                roles["load_inertia"]]))}
    # (quantity, column, unit, values, part for the timing, factors the load is made with)
    columns: list[tuple[str, str, str, NDArray[np.float64], str, str]] = []
    for k, item in enumerate(items):
        part = "load" if k == len(items) - 1 else "structure"
        columns.append((f"{item}, tangential", f"design_forces.inertia_n[{k}]", "N",
                        design_inertia[:, k], part, part))
        columns.append((f"{item}, radial", f"design_forces.centrifugal_n[{k}]", "N",
                        design_centrifugal[:, k], part, "centrifugal"))
    ring = quantities.get(RING_TORQUE)
    columns += [
        (TORQUE_QUANTITY, "slewing_torque_design_nm", "N·m", core["slewing_torque_design_nm"],
         "structure", "torque"),
        *([("slewing-ring torque", RING_TORQUE, "N·m", ring, "structure", "own")]
          if ring is not None else []),
        ("jib-root lateral moment", "design_forces.inertia_n × radius, r > 0", "N·m", jib,
         "structure", "structure"),
        ("counter-jib-root lateral moment", "design_forces.inertia_n × radius, r < 0", "N·m",
         counter, "structure", "structure"),
        ("suspension-point deflection", "suspension_point_deflection_m", "m",
         core["suspension_point_deflection_m"], "structure", "structure"),
    ]
    out = []
    for quantity, column, unit, values, part, made_with in columns:
        effect = largest_magnitude(quantity, unit, np.where(ok, values, np.nan))
        if effect is None:
            continue
        coast_name, time_name = (LOAD_TIMING if part == "load" else
                                 RING_TIMING if column == RING_TORQUE
                                 and RING_TIMING[1] in quantities else STRUCTURE_TIMING)
        if part == "load" and time_name not in quantities:
            coast_name, time_name = STRUCTURE_TIMING
        out.append(LoadEffect.model_construct(
            quantity=quantity, column=column, unit=unit, value=effect.value, case=effect.case,
            tied_cases=list(effect.tied_cases), tie_count=effect.tie_count,
            coast_time_s=_at(quantities, coast_name, effect.case),
            time_s=_at(quantities, time_name, effect.case),
            factors=list(factors_of[made_with])))
    return out


def _at(quantities: Mapping[str, NDArray[np.float64]], name: str, i: int) -> float | None:
    values = quantities.get(name)
    if values is None or not np.isfinite(values[i]):
        return None
    return float(values[i])


def _envelope(arrays: CaseArrays, drive_names: list[str], governing_value: NDArray[np.float64]
              ) -> list[EnvelopePoint]:
    """The envelope over rope length of the governing value (`envelope_over_rope_length`)."""
    drives = [drive_names[d] for d in arrays.drive.tolist()]
    fractions, radii = arrays.load_fraction.tolist(), arrays.radius_m.tolist()
    ropes, values = arrays.rope_length_m.tolist(), governing_value.tolist()
    return [EnvelopePoint.model_construct(
        drive=drives[i], load_fraction=fractions[i], radius_m=radii[i],
        rope_length_m=ropes[i], case=i, value=values[i])
        for i in envelope_cases(drives, fractions, radii, ropes, values)]


def _nullable_rows(values: NDArray[np.float64], ok: NDArray[np.bool_]) -> list:
    rows = values.tolist()
    if not ok.all():
        width = values.shape[1]
        for i in np.nonzero(~ok)[0]:
            rows[i] = [None] * width
    return rows


