"""Turning pydantic's validation errors into located, plain-language problems."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel, ValidationError

from loadcheck.crane import CraneDefinition
from loadcheck.errors import Problem

Loc = tuple[str | int, ...]


def json_path(loc: Sequence[str | int]) -> str:
    """``('masses', 'items', 1, 'mass_kg')`` → ``masses.items[1].mass_kg``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _model_at(loc: Loc, model: type[BaseModel] = CraneDefinition) -> type[BaseModel] | None:
    """The pydantic model class that sits at `loc` inside the crane definition."""
    current: Any = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return None
        field = current.model_fields.get(part)
        if field is None:
            return None
        current = _inner_model(field.annotation)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _inner_model(annotation: Any) -> Any:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


def describe_error(error: dict[str, Any], model: type[BaseModel] = CraneDefinition) -> str:
    """One pydantic error as a sentence: what was found and what is expected.

    `model` is the model that was validated, for the fields an unknown one may be a
    misspelling of.
    """
    kind = error["type"]
    loc: Loc = tuple(error["loc"])
    found = error.get("input")
    if kind == "missing":
        return "required value is missing"
    if kind == "extra_forbidden":
        name = str(loc[-1]) if loc else "?"
        parent = _model_at(loc[:-1], model)
        message = f"unknown field {name!r}"
        if parent is not None:
            import difflib  # only for a misspelt field: not loaded by a run on good input

            close = difflib.get_close_matches(name, list(parent.model_fields), n=1)
            if close:
                message += f" (did you mean {close[0]!r}?)"
            else:
                message += "; allowed: " + ", ".join(parent.model_fields)
        return message
    message = str(error["msg"])
    if message.startswith("Value error, "):
        return message[len("Value error, "):]
    if message.startswith("Input should be"):
        message = "must be" + message[len("Input should be"):]
    if not isinstance(found, dict | list):
        message += f" (found {found!r})"
    return message


def problems_from(
    exc: ValidationError, model: type[BaseModel] = CraneDefinition
) -> list[tuple[Loc, str]]:
    """Every error of a validation of `model`, as (location tuple, sentence), in order."""
    return [(tuple(err["loc"]), describe_error(err, model)) for err in exc.errors()]


def validate_crane(data: Any, file: str) -> CraneDefinition:
    """Validate a JSON-like object; raise `InputError` with every problem and its path."""
    from loadcheck.errors import InputError

    try:
        return CraneDefinition.model_validate(data)
    except ValidationError as exc:
        problems = [
            Problem(json_path(loc) or "(top level)", message)
            for loc, message in problems_from(exc)
        ]
        raise InputError(file, problems) from None
