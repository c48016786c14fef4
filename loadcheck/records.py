"""Per-case records read from a `LoadSummary`: one `CaseResult` per case of a method, every
value with its unit, description, source and clause, built on demand from the columns.

For readers that print a few cases of a large run: the report, `loadcheck.testing`, a
method's figure hook, a notebook.
"""

from __future__ import annotations

from collections.abc import Callable

from loadcheck.results import (
    CaseResult,
    ColumnInfo,
    Factor,
    Force,
    LoadSummary,
    MethodResults,
    Quantity,
    RigidBody,
    Verdict,
    VerdictColumn,
)
from loadcheck.verdicts import verdict_message


def case_record(summary: LoadSummary, method_id: str, case: int) -> CaseResult:
    """The record of one case (row index) of a method."""
    return case_record_builder(summary, method_id)(case)


def case_records(summary: LoadSummary, method_id: str) -> list[CaseResult]:
    """One `CaseResult` per case of a method, from the columns (every value with its unit,
    description, source and clause)."""
    record = case_record_builder(summary, method_id)
    return [record(i) for i in range(summary.case_count)]


def case_record_builder(summary: LoadSummary, method_id: str) -> Callable[[int], CaseResult]:
    """A function that builds the `CaseResult` of one case (by row index) of a method,
    for readers that print a few cases of a large run (the lookups are prepared once)."""
    results = summary.method_results(method_id)
    crane = summary.crane
    rigid = summary.rigid_body
    names = summary.configuration_names
    drives = [d.name for d in crane.drives]
    table = results.table
    infos = {c.name: c for c in table.columns}
    rigid_infos = {c.name: c for c in rigid.quantities.columns}
    tables = {t.case: t.tables for t in results.tables}
    warnings_of: dict[int, list[str]] = {}
    for warning in results.warnings:
        for i in warning.cases:
            warnings_of.setdefault(i, []).append(warning.message)
    roles = results.roles
    item_factor = [roles["structure_inertia"]] * (len(rigid.items) - 1) + [roles["load_inertia"]]

    def record(i: int) -> CaseResult:
        ci, di = summary.cases.configuration[i], summary.cases.drive[i]
        base = {"configuration": names[ci], "drive": drives[di], "method": method_id,
                "status": results.status[i], "reason": results.reason[i],
                "clauses": list(results.clauses),
                "warnings": warnings_of.get(i, [])}
        if results.status[i] != "ok":
            return CaseResult.model_construct(
                **base, factors={}, governing_factors=list(results.governing_factors),
                forces=[], slewing_torque_rigid_nm=None, slewing_torque_design_nm=None,
                quantities={}, tables=[], verdicts=[])
        factors = {}
        quantities = {}
        for column in table.columns:
            value = table.values[column.name][i]
            if value is None:
                continue
            if column.kind == "factor":
                factors[column.name] = _factor(column, value)
            else:
                quantities[column.name] = _quantity(column, value)
        for name, column in rigid_infos.items():
            if name != "slewing_torque_rigid_nm":
                quantities[name] = _quantity(column, rigid.quantities.values[name][i])
        torque_design = quantities.pop("slewing_torque_design_nm")
        forces = _forces(rigid, results, i, item_factor, factors, infos)
        verdicts = [
            Verdict.model_construct(
                check=v.check, status=v.status[i], margin=v.margin[i],
                utilisation=_utilisation(v, i), kind=v.kind,
                message=verdict_message(v, _subject_value(v.subject, factors, quantities,
                                                          torque_design, rigid, i),
                                        v.status[i], v.margin[i], _utilisation(v, i)))
            for v in results.verdicts if v.status[i] is not None
        ]
        return CaseResult.model_construct(
            **base, factors=factors, governing_factors=list(results.governing_factors),
            forces=forces,
            slewing_torque_rigid_nm=_quantity(rigid_infos["slewing_torque_rigid_nm"],
                                              rigid.quantities.values[
                                                  "slewing_torque_rigid_nm"][i]),
            slewing_torque_design_nm=torque_design,
            quantities=quantities, tables=tables.get(i, []), verdicts=verdicts)

    return record


def _utilisation(verdict: VerdictColumn, i: int) -> float | None:
    return verdict.utilisation[i] if verdict.utilisation else None


def _subject_value(subject: str, factors: dict[str, Factor], quantities: dict[str, Quantity],
                   torque_design: Quantity, rigid: RigidBody, i: int) -> float:
    if subject in quantities:  # a method's own (e.g. its drive torque from the history)
        return quantities[subject].value
    if subject in ("slewing_torque_design_nm", "drive_torque_nm"):
        return torque_design.value
    if subject == "slewing_torque_rigid_nm":
        return float(rigid.quantities.values[subject][i])
    return factors[subject].value


def _factor(column: ColumnInfo, value: float) -> Factor:
    return Factor.model_construct(
        value=value, unit=column.unit, description=column.description,
        source_document=column.source_document or "", clause=column.clause,
        checked_against_licensed_text=column.checked_against_licensed_text)


def _quantity(column: ColumnInfo, value: float) -> Quantity:
    return Quantity.model_construct(
        value=value, unit=column.unit, description=column.description,
        source_document=column.source_document or "", clause=column.clause)


def _forces(rigid: RigidBody, results: MethodResults, i: int, item_factor: list[str],
            factors: dict[str, Factor], infos: dict[str, ColumnInfo]) -> list[Force]:
    centrifugal = results.roles["centrifugal"]
    forces = []
    for kind, rigid_rows, design_rows in (
            ("inertia", rigid.inertia_n, results.design_forces.inertia_n),
            ("centrifugal", rigid.centrifugal_n, results.design_forces.centrifugal_n)):
        for k, item in enumerate(rigid.items):
            name = item_factor[k] if kind == "inertia" else centrifugal
            applied = max(abs(factors[name].value), 1.0)
            forces.append(Force.model_construct(
                item=item, kind=kind, rigid_body_n=rigid_rows[i][k], factor_name=name,
                factor=applied, design_n=design_rows[i][k], clause=infos[name].clause))
    return forces
