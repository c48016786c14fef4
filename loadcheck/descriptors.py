"""What plugins register and what a method returns: the whole method contract.

A method plugin needs these concepts and no others:

1. `hookimpl` and the ``register`` callback of `loadcheck_register_methods`;
2. `MethodDescriptor`: id, standard, edition, title, clauses, `evaluate`;
3. `Case`: one configuration × drive of the crane, with the method's options;
4. `MethodResult`: the method's factors and quantities for one case (plain floats);
5. `NotApplicable`: the method does not apply to a case, and why;
6. `Column`: unit, description, source and clause of one factor or quantity, given once;
7. the factor `roles` (which factor acts on the structure's inertia forces, on the hoist
   load's and on the centrifugal forces) and the `governing` factors;
8. `Table` (optional): a small table of one case for the report, e.g. the t_B sweep.

Everything else — labels, rigid-body and design forces per mass item and hoist load,
rigid and design slewing torque, the quasi-static boom-tip deflection, verdicts,
plausibility warnings, governing cases, the columnar `LoadSummary`, CSV/XLSX/JSON and
the PDF — the core builds the same way for every method (`loadcheck.case_results`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.results import Table

Role = Literal["structure_inertia", "load_inertia", "centrifugal"]
"""Which rigid-body forces a factor multiplies: the structure's inertia forces, the hoist
load's inertia force, or the centrifugal forces of both."""

ROLES: tuple[Role, ...] = ("structure_inertia", "load_inertia", "centrifugal")

CORE_NAMES = frozenset({
    # the configuration's inputs
    "load_kg", "radius_m", "rope_length_m", "omega1_rad_s", "omega2_rad_s",
    "structure_stiffness_n_per_m", "structure_mass_kg",
    # the rigid-body kinetics of every case
    "slewing_torque_rigid_nm", "tangential_acceleration_m_s2", "acceleration_time_s",
    "structure_inertia_kg_m2", "load_inertia_kg_m2", "x2_static_m",
    # what the core adds to every method's results
    "slewing_torque_design_nm", "boom_tip_deflection_m", "load_swing_angle_rad",
    # the key columns of the exports
    "configuration", "drive", "status",
})
"""Column names the core gives every method's results: a factor or quantity of a method
may not take one (its values would be shadowed)."""


@dataclass(frozen=True)
class Column:
    """What one factor or quantity of a method is, stated once for all its cases."""

    unit: str
    """SI unit, '1' for a dimensionless number (every factor)."""
    description: str
    source_document: str
    """The standard edition or paper the value rests on."""
    clause: str | None = None
    """Clause, equation or table label."""
    checked_against_licensed_text: bool | None = None
    """For values taken from a standard: checked against its licensed text? None for
    values a model computes."""


@dataclass(frozen=True, eq=False)
class Case:
    """One configuration × drive of a crane, with the options given to one method.

    Compared by identity: the core matches each `MethodResult` to its case with ``is``,
    never by position.
    """

    crane: CraneDefinition
    configuration: Configuration
    drive: Drive
    options: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class MethodResult:
    """A method's answer for one case: only what is its own."""

    case: Case
    factors: Mapping[str, float]
    """Every factor the descriptor declares, by name (plain floats, finite)."""
    quantities: Mapping[str, float] = field(default_factory=dict)
    """Named intermediate quantities; every one declared in the descriptor's
    `MethodDescriptor.quantities` (a quantity may be left out where it does not exist)."""
    tables: Sequence[Table] = ()
    """Optional small tables of this case (kept in the summary for governing cases)."""
    warnings: Sequence[str] = ()


@dataclass(frozen=True, eq=False)
class NotApplicable:
    """The method does not apply to this case (e.g. a drive without the character the
    method needs): recorded with the reason, not as an error."""

    case: Case
    reason: str


Outcome = MethodResult | NotApplicable
EvaluateCases = Callable[[Sequence[Case]], Iterable[Outcome]]


@dataclass(frozen=True)
class MethodDescriptor:
    """A load-case method: one standard edition, or a model such as Stölzner et al. 2020.

    `id` is stable: ``standard:edition`` (``iso8686-3:2018``) or author-year for a model
    from the literature (``stoelzner2020``). `evaluate` takes a batch of cases and
    returns one `MethodResult` or `NotApplicable` per case, in any order (matched by
    identity). If it raises, the core calls it again case by case and records the
    cases that still raise as errors; the run goes on.
    """

    id: str
    standard: str
    edition: str
    title: str
    clauses: tuple[str, ...]
    evaluate: EvaluateCases
    source_document: str
    """How results cite the method (the rigid-body forces and torques it scales too)."""
    factors: Mapping[str, Column]
    """Every factor a result gives, in the order the report and the exports show them."""
    roles: Mapping[Role, str]
    """Factor name for each of the three roles (every role needs one)."""
    governing: tuple[str, ...]
    """The factors the assumed Φ5 is checked against (by magnitude)."""
    quantities: Mapping[str, Column] = field(default_factory=dict)
    description: str = ""
    options: Mapping[str, str] | None = None
    """The method options it accepts (name → meaning). The engine refuses any other key
    under ``method_options[id]``; None means the method checks its options itself."""
    check_options: Callable[[Mapping[str, Any]], list[tuple[str, str]]] | None = None
    """Checks the values of the method's options before anything runs: returns (option
    key, sentence) for each bad value. The engine reports them as input errors."""
    data_file: str | None = None
    """The data file the method's values come from (a standard edition file), if any."""
    data_sha256: str | None = None

    def __post_init__(self) -> None:
        missing = [role for role in ROLES if role not in self.roles]
        if missing:
            raise ValueError(f"method {self.id!r}: roles {missing} have no factor")
        unknown = [n for n in (*self.roles.values(), *self.governing) if n not in self.factors]
        if unknown:
            raise ValueError(f"method {self.id!r}: roles or governing name factors "
                             f"{unknown} that are not among its factors {list(self.factors)}")
        clash = sorted(set(self.factors) & set(self.quantities))
        if clash:
            raise ValueError(f"method {self.id!r}: {clash} are both factors and quantities")
        taken = sorted((set(self.factors) | set(self.quantities)) & CORE_NAMES)
        if taken:
            raise ValueError(f"method {self.id!r}: {taken} are names of columns loadcheck's "
                             "core gives every method; name the method's values otherwise")


@dataclass(frozen=True)
class LoadedInput:
    """A crane definition as a reader produced it, with where it came from."""

    crane: CraneDefinition
    file_name: str
    sha256: str
    reader: str
    locations: Mapping[str, str] = field(default_factory=dict)


ReadInput = Callable[[Path, Mapping[str, Any]], LoadedInput]


@dataclass(frozen=True)
class ReaderDescriptor:
    """An input reader: which files it accepts and how it turns them into a crane.

    `suffixes` are the file endings it takes (``.json``, ``.xlsx``); `read(path,
    options)` returns a `LoadedInput` or raises `loadcheck.errors.InputError` with every
    problem found. `options` carries reader options from the command line (``layout``).
    When several readers take a suffix, the first whose `accepts(path, options)` is true
    is used (`accepts` None means it takes every such file).
    """

    id: str
    title: str
    suffixes: tuple[str, ...]
    read: ReadInput
    accepts: Callable[[Path, Mapping[str, Any]], bool] | None = None
