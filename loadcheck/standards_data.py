"""Standards data: one TOML file per standard edition, each value with its source.

The built-in files live in ``standards/`` (installed as ``loadcheck.standards``). More
folders can be added without touching the installed package: the environment variable
``LOADCHECK_STANDARDS_PATH`` (folders separated by ``os.pathsep``) or the command-line
option ``--standards-dir``. A file in such a folder that is malformed or incomplete is
reported with its path and the offending key, and its method is not registered; no
value is ever taken from another edition instead.

What a file may hold is the model `EditionData`; the ``kind`` key says which plugin
computes the method (``rigid_body`` for ISO 8686-style rigid-body methods). A plugin asks
for its kinds with `EditionSet.of_kind`; a file whose kind no loaded plugin asks for is
reported by the plugin manager, so a file is never silently ignored.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

STANDARDS_PATH_ENV = "LOADCHECK_STANDARDS_PATH"
METHOD_ID_PATTERN = r"^[a-z0-9][a-z0-9.\-]*:[A-Za-z0-9.\-]+$"


class _Data(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class FactorData(_Data):
    """A dynamic factor of an edition: a fixed value, or a range the user chooses in."""

    value: float | None = Field(None, description="The fixed value, if the edition fixes one.")
    minimum: float | None = Field(None, description="Lowest value the user may choose.")
    maximum: float | None = Field(None, description="Highest value the user may choose.")
    from_input: bool = Field(
        False,
        description=(
            "Taken from the input: the method option 'phi5', else design.phi5_assumed; "
            "checked against minimum and maximum."
        ),
    )
    clause: str = Field(description="Clause label (our paraphrase, not the standard's words).")
    description: str
    source: str = Field(description="Where the value was taken from.")
    checked_against_licensed_text: bool

    @model_validator(mode="after")
    def _value_or_range(self) -> FactorData:
        if self.from_input:
            if self.minimum is None or self.maximum is None:
                raise ValueError("a factor taken from the input needs 'minimum' and 'maximum'")
            if self.minimum > self.maximum:
                raise ValueError("'minimum' is larger than 'maximum'")
        elif self.value is None:
            raise ValueError("needs 'value', or 'from_input = true' with 'minimum' and 'maximum'")
        return self


class EditionData(_Data):
    """One standard edition as data."""

    method_id: str = Field(pattern=METHOD_ID_PATTERN, description="'standard:edition'")
    kind: str = Field(
        pattern=r"^[a-z0-9_]+$",
        description="Which computation the edition uses, e.g. 'rigid_body'.",
    )
    standard: str
    edition: str
    year: int
    title: str
    source_document: str = Field(description="How results cite the edition.")
    clauses: dict[str, str] = Field(description="The clauses the method applies, by key.")
    factors: dict[str, FactorData]
    notes: str = ""

    @model_validator(mode="after")
    def _rigid_body_factors(self) -> EditionData:
        if self.kind == "rigid_body":
            missing = {"phi5_inertia", "phi5_centrifugal"} - set(self.factors)
            if missing:
                raise ValueError(
                    "a rigid_body edition needs the factors "
                    + ", ".join(sorted(missing))
                )
        return self


@dataclass(frozen=True)
class Edition:
    """A validated edition and the file it came from."""

    data: EditionData
    path: str


@dataclass
class EditionSet:
    """Every edition found on the search path, and the files that could not be used."""

    editions: list[Edition] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    claimed_kinds: set[str] = field(default_factory=set)

    def of_kind(self, kind: str) -> list[Edition]:
        """The editions a plugin computes; marks the kind as claimed."""
        self.claimed_kinds.add(kind)
        return [e for e in self.editions if e.data.kind == kind]

    def unclaimed(self) -> list[Edition]:
        """Editions whose kind no plugin has asked for."""
        return [e for e in self.editions if e.data.kind not in self.claimed_kinds]


_extra_dirs: list[Path] = []
_cache: dict[tuple[str, ...], EditionSet] = {}


def add_search_dir(folder: str | os.PathLike[str]) -> None:
    """Add a folder of edition files (the ``--standards-dir`` option)."""
    _extra_dirs.append(Path(folder))
    _cache.clear()


def reset_search_dirs() -> None:
    """Forget folders added with `add_search_dir` (for tests)."""
    _extra_dirs.clear()
    _cache.clear()


def search_dirs() -> list[Path]:
    """The built-in folder first, then ``LOADCHECK_STANDARDS_PATH``, then added folders."""
    builtin = Path(str(resources.files("loadcheck.standards")))
    env = [Path(p) for p in os.environ.get(STANDARDS_PATH_ENV, "").split(os.pathsep) if p]
    return [builtin, *env, *_extra_dirs]


def load_editions() -> EditionSet:
    """Read and validate every ``*.toml`` edition file on the search path (cached)."""
    dirs = search_dirs()
    key = tuple(str(d) for d in dirs)
    if key not in _cache:
        _cache[key] = _load(dirs)
    return _cache[key]


def _load(dirs: list[Path]) -> EditionSet:
    found = EditionSet()
    seen: dict[str, str] = {}
    for folder in dirs:
        if not folder.is_dir():
            found.errors.append(f"standards folder {folder} does not exist or is not a folder")
            continue
        for path in sorted(folder.glob("*.toml")):
            try:
                edition = read_edition(path)
            except EditionFileError as exc:
                found.errors.append(str(exc))
                continue
            previous = seen.get(edition.data.method_id)
            if previous is not None:
                found.errors.append(
                    f"{path}: method_id {edition.data.method_id!r} is already defined by "
                    f"{previous}; this file is ignored"
                )
                continue
            seen[edition.data.method_id] = str(path)
            found.editions.append(edition)
    return found


class EditionFileError(Exception):
    """An edition file that cannot be used; the message names the file and the key."""


def read_edition(path: Path) -> Edition:
    """Read one edition file. Raises `EditionFileError` naming the file and the keys."""
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise EditionFileError(f"{path}: cannot be read as TOML: {exc}") from None
    try:
        data = EditionData.model_validate(raw)
    except ValidationError as exc:
        lines = []
        for err in exc.errors():
            key = ".".join(str(p) for p in err["loc"]) or "(top level)"
            message = err["msg"]
            if err["type"] == "missing":
                message = "required key is missing"
            elif err["type"] == "extra_forbidden":
                message = "unknown key"
            lines.append(f"{path}: key '{key}': {message}")
        raise EditionFileError("\n".join(lines)) from None
    return Edition(data=data, path=str(path))
