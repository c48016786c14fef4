"""What a reader needs to know about a field of `CraneDefinition` to fill it from a cell.

The kind of value (number, text, one of a list), the physical quantity of a number (so
that the unit in a header can be checked and converted), the bounds the model enforces
(so that a template can carry the same checks as Excel data validation), and whether
the field is required. Everything except the quantity is read from the pydantic model
itself; the quantity of each number field is the table `FIELD_QUANTITIES`.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import annotated_types
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from loadcheck.crane import CraneDefinition
from loadcheck.units import (
    ANGULAR_ACCELERATION,
    ANGULAR_SPEED,
    LENGTH,
    MASS,
    MODAL_PARTICIPATION,
    MODE_SHAPE,
    MOMENT_OF_INERTIA,
    NATURAL_FREQUENCY,
    RATIO,
    STIFFNESS,
    TIME,
    TORQUE,
    QuantityKind,
)

FIELD_QUANTITIES: dict[str, QuantityKind] = {
    "mass_kg": MASS,
    "load_kg": MASS,
    "hook_block_mass_kg": MASS,
    "radius_m": LENGTH,
    "rope_length_m": LENGTH,
    "drive_inertia_kg_m2": MOMENT_OF_INERTIA,
    "speed_rad_s": ANGULAR_SPEED,
    "acceleration_rad_s2": ANGULAR_ACCELERATION,
    "deceleration_rad_s2": ANGULAR_ACCELERATION,
    "jerk_time_s": TIME,
    "omega1_rad_s": NATURAL_FREQUENCY,
    "omega2_rad_s": NATURAL_FREQUENCY,
    "coast_times_s": TIME,
    "duration_s": TIME,
    "damping_ratio": RATIO,
    "frequency_uncertainty": RATIO,
    "phi5_assumed": RATIO,
    "drive_torque_limit_nm": TORQUE,
    "structure_stiffness_n_per_m": STIFFNESS,
    "structure_mass_kg": MASS,
    "stiffness_n_per_m": STIFFNESS,
    "radii_m": LENGTH,
    "rope_lengths_m": LENGTH,
    "load_fractions": RATIO,
    "omega_rad_s": NATURAL_FREQUENCY,
    "phi_s": MODE_SHAPE,
    "gamma": MODAL_PARTICIPATION,
}
"""The physical quantity of every number field, by field name (ω1, ω2 and a structure
mode's ω are natural frequencies, so a value in Hz is a cycle frequency: ω = 2π·f)."""

Loc = tuple[str | int, ...]
"""A location in the input model: a JSON path as a tuple of keys and indices."""

ValueKind = Literal["number", "text", "choice", "flag", "any"]

ACCELERATION_TIME = "acceleration_time_s"
"""A column a layout may give instead of ``acceleration_rad_s2``: the run-up time t_a of a
drive, from which the reader takes ω̇ = ω/t_a (the model's definition of t_a)."""
DERIVED_FIELDS: dict[tuple[str, ...], str] = {("drives", ACCELERATION_TIME): "acceleration_rad_s2"}
"""Layout fields that are not model fields: path → the model field they fill."""


@dataclass(frozen=True)
class Bound:
    """A limit the model puts on a number: ``value > limit`` or ``value ≥ limit`` …"""

    limit: float
    inclusive: bool


@dataclass(frozen=True)
class FieldSpec:
    """One field of the crane definition as a cell or a table column fills it."""

    path: tuple[str, ...]
    """Field names from the top, list levels left out: ``('drives', 'speed_rad_s')``."""
    value: ValueKind
    quantity: QuantityKind | None
    choices: tuple[str, ...]
    required: bool
    lower: Bound | None
    upper: Bound | None
    description: str


class UnknownFieldError(KeyError):
    """A path that names no field of `CraneDefinition`."""

    def __str__(self) -> str:
        return str(self.args[0])


def _unwrap_optional(annotation: Any) -> Any:
    """``X | None`` → ``X``; ``Annotated[X, …]`` → ``X`` (an optional list with bounds)."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1:
            annotation = args[0]
    if typing.get_origin(annotation) is typing.Annotated:
        return typing.get_args(annotation)[0]
    return annotation


def _model_of(annotation: Any) -> type[BaseModel] | None:
    annotation = _unwrap_optional(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if typing.get_origin(annotation) is list:
        return _model_of(typing.get_args(annotation)[0])
    return None


def _field(path: Sequence[str]) -> tuple[FieldInfo, str]:
    model: type[BaseModel] | None = CraneDefinition
    info: FieldInfo | None = None
    for i, name in enumerate(path):
        if model is None or name not in model.model_fields:
            where = ".".join(path[:i]) or "the crane definition"
            known = ", ".join(model.model_fields) if model is not None else "none"
            raise UnknownFieldError(f"{'.'.join(path)!r}: {where} has no field {name!r} "
                               f"(fields there: {known})")
        info = model.model_fields[name]
        model = _model_of(info.annotation)
    if info is None:
        raise UnknownFieldError("empty field path")
    return info, path[-1]


def row_model(path: Sequence[str]) -> type[BaseModel] | None:
    """The model of one row of a list field (``('drives',)`` → `Drive`), else None."""
    info, _ = _field(path)
    annotation = _unwrap_optional(info.annotation)
    if typing.get_origin(annotation) is not list:
        return None
    return _model_of(annotation)


def is_number_list(path: Sequence[str]) -> bool:
    """True for a list of numbers such as ``analysis.coast_times_s``."""
    info, _ = _field(path)
    annotation = _unwrap_optional(info.annotation)
    if typing.get_origin(annotation) is not list:
        return False
    element = typing.get_args(annotation)[0]
    if typing.get_origin(element) is typing.Annotated:
        element = typing.get_args(element)[0]
    return element is float


def _bounds(metadata: Sequence[Any]) -> tuple[Bound | None, Bound | None]:
    lower = upper = None
    for item in metadata:
        if isinstance(item, FieldInfo):  # Annotated[float, Field(ge=0)] inside a list
            inner_lower, inner_upper = _bounds(item.metadata)
            lower, upper = inner_lower or lower, inner_upper or upper
        elif isinstance(item, annotated_types.Gt):
            lower = Bound(float(item.gt), inclusive=False)
        elif isinstance(item, annotated_types.Ge):
            lower = Bound(float(item.ge), inclusive=True)
        elif isinstance(item, annotated_types.Lt):
            upper = Bound(float(item.lt), inclusive=False)
        elif isinstance(item, annotated_types.Le):
            upper = Bound(float(item.le), inclusive=True)
    return lower, upper


def field_spec(path: Sequence[str]) -> FieldSpec:
    """What the field at `path` holds (for a list of numbers: what each element holds).

    :raises UnknownFieldError: no such field in `CraneDefinition`.
    """
    path = tuple(path)
    if path in DERIVED_FIELDS:
        return FieldSpec(path=path, value="number", quantity=TIME, choices=(), required=False,
                         lower=Bound(0.0, inclusive=False), upper=None,
                         description="run-up time t_a of the drive; ω̇ = ω/t_a")
    info, name = _field(path)
    annotation = _unwrap_optional(info.annotation)
    metadata: list[Any] = list(info.metadata)
    if typing.get_origin(annotation) is list:
        element = typing.get_args(annotation)[0]
        if typing.get_origin(element) is typing.Annotated:
            element, *extra = typing.get_args(element)
            metadata.extend(extra)
        annotation = element
        metadata = [m for m in metadata if not isinstance(m, annotated_types.MinLen)]
    choices: tuple[str, ...] = ()
    if typing.get_origin(annotation) is Literal:
        value: ValueKind = "choice"
        choices = tuple(str(a) for a in typing.get_args(annotation))
    elif annotation is bool:
        value = "flag"
    elif annotation is float or annotation is int:
        value = "number"
    elif annotation is str:
        value = "text"
    else:
        value = "any"
    quantity = FIELD_QUANTITIES.get(name) if value == "number" else None
    if value == "number" and quantity is None:
        raise UnknownFieldError(f"{'.'.join(path)!r} is a number field with no quantity in "
                           "loadcheck.readers.fields.FIELD_QUANTITIES")
    lower, upper = _bounds(metadata)
    return FieldSpec(
        path=path,
        value=value,
        quantity=quantity,
        choices=choices,
        required=info.is_required(),
        lower=lower,
        upper=upper,
        description=info.description or "",
    )


def leaf_paths(model: type[BaseModel] = CraneDefinition,
               prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    """Every field that holds a value, list levels left out (for completeness checks)."""
    out: list[tuple[str, ...]] = []
    for name, info in model.model_fields.items():
        inner = _model_of(info.annotation)
        if inner is not None:
            out.extend(leaf_paths(inner, (*prefix, name)))
        else:
            out.append((*prefix, name))
    return out


def optional_block(path: Sequence[str]) -> str | None:
    """The top-level block a field sits in, if the crane definition may leave it out
    (``working_range``): a workbook without it, or with it left empty, has none."""
    top = path[0]
    info = CraneDefinition.model_fields.get(top)
    if info is None or info.is_required() or info.default is not None:
        return None
    return top
