"""The plugin's data: EN 13001-2:2014's Φ5 bands, read from the TOML file shipped with it.

The file (``en13001-2_2014.toml`` beside this module, package data) holds the method's
titles, clause labels and factor values, each value with its source and
``checked_against_licensed_text``. It is read once, when the plugin registers its
method; a malformed or incomplete file raises `BandDataError` naming the file and the
key, so the plugin manager reports the plugin as failed instead of running it on values
from anywhere else.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

DATA_FILE = "en13001-2_2014.toml"

CHARACTERS = ("smooth", "sudden", "backlash")
"""The drive characters EN 13001-2:2014 gives a Φ5 band for (loadcheck's `Drive.character`)."""

Text = Annotated[str, Field(min_length=1)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class BandDataError(Exception):
    """The data file cannot be used; the message names the file and every bad key."""


class _Data(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Band(_Data):
    """The Φ5 band of one drive character: the user may choose within minimum…maximum."""

    minimum: Positive
    maximum: Positive
    description: Text = Field(description="Which drives the band is for (our paraphrase).")
    source: Text
    checked_against_licensed_text: bool

    @model_validator(mode="after")
    def _ordered(self) -> Band:
        if self.minimum > self.maximum:
            raise ValueError(f"minimum {self.minimum:g} is larger than maximum {self.maximum:g}")
        return self


class InertiaFactor(_Data):
    """Φ5 on the inertia forces, one band per drive character."""

    clause: Text
    description: Text
    bands: dict[str, Band]

    @model_validator(mode="after")
    def _every_character(self) -> InertiaFactor:
        missing = [c for c in CHARACTERS if c not in self.bands]
        unknown = [c for c in self.bands if c not in CHARACTERS]
        if missing or unknown:
            raise ValueError(
                (f"no band for {', '.join(missing)}; " if missing else "")
                + (f"unknown character {', '.join(unknown)}; " if unknown else "")
                + f"the bands are {', '.join(CHARACTERS)}"
            )
        return self


class FixedFactor(_Data):
    """A factor the edition fixes."""

    value: Positive
    clause: Text
    description: Text
    source: Text
    checked_against_licensed_text: bool


class Clauses(_Data):
    """The clause labels the method applies (our paraphrase, no clause numbers verified)."""

    inertia: Text
    centrifugal: Text
    character: Text
    load_position: Text


class EditionBands(_Data):
    """The whole data file."""

    method_id: str = Field(pattern=r"^[a-z0-9][a-z0-9.\-]*:[A-Za-z0-9.\-]+$")
    standard: Text
    edition: Text
    year: int
    title: Text
    source_document: Text
    notes: Text
    clauses: Clauses
    phi5_inertia: InertiaFactor
    phi5_centrifugal: FixedFactor


def data_path() -> Path:
    """Where the shipped data file is installed."""
    return Path(str(resources.files(__package__).joinpath(DATA_FILE)))


def read_bands(path: Path | None = None) -> EditionBands:
    """Read and validate the data file. Raises `BandDataError` naming the file and the keys."""
    path = path or data_path()
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise BandDataError(f"{path}: cannot be read as TOML: {exc}") from None
    try:
        return EditionBands.model_validate(raw)
    except ValidationError as exc:
        lines = []
        for err in exc.errors():
            key = ".".join(str(p) for p in err["loc"]) or "(top level)"
            message = {"missing": "required key is missing", "extra_forbidden": "unknown key"}
            lines.append(f"{path}: key '{key}': "
                         f"{message.get(err['type'], err['msg'].removeprefix('Value error, '))}")
        raise BandDataError("\n".join(lines)) from None
