"""The loadcheck plugin for EN 13001-2:2014: rigid-body slewing loads, Φ5 by drive character.

Registered through the entry point ``en13001_2 = "loadcheck_en13001.plugin"`` in the group
``loadcheck`` (this distribution's pyproject.toml). One method, ``en13001-2:2014``:

- forces and torque: the rigid-body kinetics every loadcheck method shares
  (`loadcheck.rigid_body.rigid_body_loads`, hoist load fixed at the jib head);
- ``phi5_inertia`` on the inertia forces of structure and hoist load: from the band of the
  drive's ``character`` (smooth 1.0…1.5, sudden 1.5…2.0, backlash 3.0 — values in the
  shipped data file, from a secondary source), the band's upper value unless the method
  option ``phi5_<character>`` chooses another value inside the band, e.g.
  ``"method_options": {"en13001-2:2014": {"phi5_smooth": 1.3}}``;
- ``phi5_centrifugal`` = 1 on the centrifugal forces.

A drive without a ``character`` is a case error: the band decides the factor, and a
method that guessed it would make the proof depend on an assumption nobody stated.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from loadcheck import hookimpl
from loadcheck.descriptors import Case, MethodDescriptor
from loadcheck.results import CaseResult, Factor, Quantity
from loadcheck.rigid_body import AppliedFactor, rigid_body_loads

from loadcheck_en13001.bands import CHARACTERS, Band, EditionBands, read_bands

OPTION_PREFIX = "phi5_"
"""Method options are ``phi5_<character>``: the Φ5 chosen inside that character's band."""


@hookimpl
def loadcheck_register_methods(register: Callable[[MethodDescriptor], None]) -> None:
    data = read_bands()  # a malformed file fails the registration, with file and key

    def evaluate(case: Case) -> CaseResult:
        return evaluate_en13001(data, case)

    register(
        MethodDescriptor(
            id=data.method_id,
            standard=data.standard,
            edition=data.edition,
            title=data.title,
            clauses=tuple(data.clauses.model_dump().values()),
            evaluate=evaluate,
            description=data.notes,
        )
    )


def choose_phi5(data: EditionBands, case: Case) -> tuple[float, str, Band]:
    """Φ5 on the inertia forces for the case's drive, a sentence saying why, and its band.

    :raises ValueError: the drive states no character, an option is unknown or not a
        number, or the chosen value lies outside the band.
    """
    check_options(case.options)
    drive = case.drive
    character = drive.character
    if character is None:
        index = next(i for i, d in enumerate(case.crane.drives) if d.name == drive.name)
        bands = ", ".join(f"'{c}' ({_band_text(data.phi5_inertia.bands[c])})"
                          for c in CHARACTERS)
        raise ValueError(
            f"drive {drive.name!r} states no character: {data.method_id} takes Φ5 from the "
            f"band of the drive's character; set drives[{index}].character to one of {bands}"
        )
    band = data.phi5_inertia.bands.get(character)
    if band is None:
        raise ValueError(f"{data.method_id} has no Φ5 band for the drive character "
                         f"{character!r} of drive {drive.name!r}")
    key = OPTION_PREFIX + character
    if key not in case.options:
        return band.maximum, f"upper value of the band {_band_text(band)}", band
    value = float(case.options[key])
    if not band.minimum <= value <= band.maximum:
        raise ValueError(
            f"method option method_options['{data.method_id}'].{key} = {value:g} lies outside "
            f"the band {_band_text(band)} of character {character!r}"
        )
    return value, (f"chosen by method option {key} = {value:g} within the band "
                   f"{_band_text(band)}"), band


def check_options(options: Mapping[str, Any]) -> None:
    """Refuse options the method would not use (a misspelt key must not go unnoticed)."""
    known = [OPTION_PREFIX + c for c in CHARACTERS]
    for key, value in options.items():
        if key not in known:
            raise ValueError(f"unknown method option {key!r}; the options are "
                             f"{', '.join(known)} (Φ5 within that character's band)")
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"method option {key} = {value!r} is not a number")


def evaluate_en13001(data: EditionBands, case: Case) -> CaseResult:
    """Rigid-body forces and torque of one case with Φ5 from the drive's band."""
    phi5, origin, band = choose_phi5(data, case)
    character = case.drive.character
    inertia = data.phi5_inertia
    centrifugal = data.phi5_centrifugal
    factors = {
        "phi5_inertia": Factor(
            value=phi5,
            description=(f"{inertia.description}: '{character}', {band.description}; "
                         f"{origin} ({band.source})"),
            source_document=data.source_document,
            clause=inertia.clause,
            checked_against_licensed_text=band.checked_against_licensed_text,
        ),
        "phi5_centrifugal": Factor(
            value=centrifugal.value,
            description=f"{centrifugal.description}; fixed by the edition ({centrifugal.source})",
            source_document=data.source_document,
            clause=centrifugal.clause,
            checked_against_licensed_text=centrifugal.checked_against_licensed_text,
        ),
    }
    applied = AppliedFactor("phi5_inertia", phi5)
    loads = rigid_body_loads(
        case.crane,
        case.configuration,
        case.drive,
        structure_inertia=applied,
        load_inertia=applied,
        centrifugal=AppliedFactor("phi5_centrifugal", centrifugal.value),
        source_document=data.source_document,
        inertia_clause=data.clauses.inertia,
        centrifugal_clause=data.clauses.centrifugal,
    )

    def band_end(value: float, which: str) -> Quantity:
        return Quantity(value=value, unit="1",
                        description=f"{which} of the Φ5 band for '{character}' drives",
                        source_document=data.source_document, clause=data.clauses.character)

    quantities = {
        **loads.quantities,
        "phi5_band_minimum": band_end(band.minimum, "lower end"),
        "phi5_band_maximum": band_end(band.maximum, "upper end"),
    }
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
        clauses=list(data.clauses.model_dump().values()),
    )


def _band_text(band: Band) -> str:
    if band.minimum == band.maximum:
        return f"{band.maximum:g}"
    return f"{band.minimum:g}…{band.maximum:g}"
