"""Built-in plugin: the rigid-body methods of ISO 8686 (and any edition given as data).

Every edition file of kind ``rigid_body`` on the standards search path
(`loadcheck.standards_data`) becomes one method: ``iso8686-3:2018`` (Φ5 = 1.5 fixed),
``iso8686-1:2012`` (Φ5 chosen by the user in 1…2), and any further edition a user adds
as a data file. The computation is `loadcheck.rigid_body.rigid_body_loads`; Φ5 applies
to the inertia forces of structure and hoist load alike, 1.0 to the centrifugal forces.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from loadcheck import hookimpl
from loadcheck.deflection import boom_tip_deflection
from loadcheck.descriptors import Case, MethodDescriptor
from loadcheck.results import CaseResult, Factor, Quantity
from loadcheck.rigid_body import AppliedFactor, rigid_body_loads
from loadcheck.standards_data import Edition, EditionData, FactorData


@hookimpl
def loadcheck_register_edition_kinds(
    register: Callable[[str, Callable[[Edition], list[str]]], None],
) -> None:
    register("rigid_body", edition_problems)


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
                evaluate=_evaluator(edition),
                description=data.notes,
                options=(
                    {"phi5": "Φ5 on the inertia forces, within the edition's range"}
                    if any(f.from_input for f in data.factors.values())
                    else {}
                ),
                check_options=_option_checker(edition),
                data_file=edition.path,
                data_sha256=edition.sha256,
            )
        )


FACTORS = ("phi5_inertia", "phi5_centrifugal")
"""The factors a ``rigid_body`` edition gives, no more and no fewer."""
CLAUSES = ("inertia", "centrifugal")
"""The clause keys a ``rigid_body`` edition must label its forces with."""


def edition_problems(edition: Edition) -> list[str]:
    """What a ``rigid_body`` edition lacks or holds that this computation would not use.

    The computation applies exactly `FACTORS` and labels its forces with the `CLAUSES`;
    anything else would be silently ignored, so it is refused. ``phi5_centrifugal``
    cannot be taken from the input (the input option ``phi5`` is the inertia factor's).
    """
    data = edition.data
    problems: list[tuple[str, str]] = []
    for name in FACTORS:
        if name not in data.factors:
            problems.append((f"factors.{name}", "required key is missing: a rigid_body "
                                                "edition needs the factors "
                                                + " and ".join(FACTORS)))
    for name in data.factors:
        if name not in FACTORS:
            problems.append((f"factors.{name}", "unknown factor: the rigid_body computation "
                                                "applies only " + " and ".join(FACTORS)
                                                + "; a plugin is needed for other factors"))
    centrifugal = data.factors.get("phi5_centrifugal")
    if centrifugal is not None and centrifugal.from_input:
        problems.append(("factors.phi5_centrifugal.from_input",
                         "the centrifugal factor must be a fixed 'value' in a rigid_body edition"))
    for key in CLAUSES:
        if key not in data.clauses:
            problems.append((f"clauses.{key}", "required key is missing: a rigid_body edition "
                                               "labels its forces with the clauses "
                                               + " and ".join(CLAUSES)))
    return [f"{edition.path}: key '{key}': {message}" for key, message in problems]


def _evaluator(edition: Edition) -> Callable[[Case], CaseResult]:
    def evaluate(case: Case) -> CaseResult:
        return evaluate_rigid_body(edition, case)

    return evaluate


def _option_checker(edition: Edition) -> Callable[[Mapping[str, Any]], list[tuple[str, str]]]:
    """The check of the ``phi5`` option's value against the edition's range."""
    data = edition.data

    def check(options: Mapping[str, Any]) -> list[tuple[str, str]]:
        if "phi5" not in options:
            return []
        value = options["phi5"]
        if isinstance(value, bool) or not isinstance(value, int | float):
            return [("phi5", f"must be a number, found {value!r}")]
        ranges = [f for f in data.factors.values() if f.from_input]
        for factor in ranges:
            assert factor.minimum is not None and factor.maximum is not None
            if not factor.minimum <= value <= factor.maximum:
                return [("phi5", f"Φ5 = {value:g} lies outside the range {factor.minimum:g}…"
                                 f"{factor.maximum:g} that {data.method_id} allows")]
        return []

    return check


def choose_factor(
    name: str, factor: FactorData, case: Case, method_id: str
) -> tuple[float, str]:
    """The factor's value for this case and a sentence saying where it came from."""
    if not factor.from_input:
        assert factor.value is not None
        return factor.value, f"fixed by the edition ({factor.source})"
    option = case.options.get("phi5")
    if option is not None:
        value, origin = float(option), f"method option method_options['{method_id}'].phi5"
    else:
        value, origin = case.crane.design.phi5_assumed, "design.phi5_assumed"
    assert factor.minimum is not None and factor.maximum is not None
    if not factor.minimum <= value <= factor.maximum:
        raise ValueError(
            f"{name} = {value:g} from {origin} lies outside the range "
            f"{factor.minimum:g}…{factor.maximum:g} that {method_id} allows"
        )
    return value, f"chosen by the user: {origin} = {value:g} (allowed {factor.minimum:g}…" \
        f"{factor.maximum:g})"


def evaluate_rigid_body(edition: Edition, case: Case) -> CaseResult:
    """Rigid-body forces and torque of one case with the edition's factors."""
    data = edition.data
    chosen = {
        name: choose_factor(name, factor, case, data.method_id)
        for name, factor in data.factors.items()
    }
    factors = {
        name: Factor(
            value=value,
            description=f"{data.factors[name].description}; {origin}",
            source_document=data.source_document,
            clause=data.factors[name].clause,
            checked_against_licensed_text=data.factors[name].checked_against_licensed_text,
        )
        for name, (value, origin) in chosen.items()
    }
    inertia = AppliedFactor("phi5_inertia", chosen["phi5_inertia"][0])
    loads = rigid_body_loads(
        case.crane,
        case.configuration,
        case.drive,
        structure_inertia=inertia,
        load_inertia=inertia,
        centrifugal=AppliedFactor("phi5_centrifugal", chosen["phi5_centrifugal"][0]),
        source_document=data.source_document,
        inertia_clause=data.clauses.get("inertia"),
        centrifugal_clause=data.clauses.get("centrifugal"),
    )
    quantities: dict[str, Quantity] = dict(loads.quantities)
    quantities.update(boom_tip_deflection(case.configuration, case.drive, inertia))
    return CaseResult(
        configuration=case.configuration.name,
        drive=case.drive.name,
        method=data.method_id,
        factors=factors,
        governing_factors=["phi5_inertia"],
        forces=loads.forces,
        slewing_torque_rigid_nm=loads.torque_rigid,
        slewing_torque_design_nm=loads.torque_design,
        quantities=quantities,
        clauses=list(data.clauses.values()),
        warnings=_warnings(data, case),
    )


def _warnings(data: EditionData, case: Case) -> list[str]:
    """Say so when Φ5 is the design's own assumption: its verdict then checks nothing."""
    from_design = data.factors["phi5_inertia"].from_input and "phi5" not in case.options
    if not from_design:
        return []
    return [f"phi5_inertia is design.phi5_assumed itself, so the check phi5_assumed ≥ "
            f"phi5_inertia passes by construction; give method_options['{data.method_id}']"
            ".phi5 to check another choice within the range"]
