"""What plugins register and what a method returns: the whole method contract.

A method plugin needs these ten concepts and no others (the guide, docs/plugin-authors.md,
has one section per concept):

1. `hookimpl` and the ``register`` callback of `loadcheck_register_methods`;
2. `MethodDescriptor`: id, title, source document, factors, roles, `evaluate` (the rest
   has defaults: standard and edition from the id, the checked factors from the roles);
3. `Case`: one configuration × drive of the crane, with the method's options;
4. `MethodResult`: the method's factors and quantities for one case (plain floats), or
   `ResultBatch`: the same for many cases as columns (for methods that compute with numpy);
5. `NotApplicable`: the method does not apply to a case, and why (its ``reason``);
6. `Column`: unit, description and clause of one factor or quantity, given once;
7. the factor `roles` (which factor acts on the structure's inertia forces, on the hoist
   load's and on the centrifugal forces) and the `checked` factors;
8. the analysis settings a method honours (`ANALYSIS_SETTINGS`);
9. `Table` (optional): a small table of one case for the report, e.g. the t_B sweep;
10. the contract version (`CONTRACT_VERSION`, what changed: `CONTRACT_CHANGES`).

Everything else — labels, rigid-body and design forces per mass item and hoist load,
rigid and design slewing torque, the quasi-static boom-tip deflection, verdicts,
plausibility warnings, governing cases, the columnar `LoadSummary`, CSV/XLSX/JSON and
the PDF — the core builds the same way for every method (`loadcheck.case_results`).

Every type here is a frozen dataclass built with keywords (the first fields of `Column`,
`MethodResult` and `NotApplicable` may also be given by position, as in the guide).
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from loadcheck.constants import METHOD_ID
from loadcheck.crane import CraneDefinition, Drive
from loadcheck.results import OPTIONAL_ROLES, ROLES, Role, Table

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from loadcheck.configurations import ResolvedConfiguration
    from loadcheck.standards_data import Edition

CONTRACT_VERSION = 2
"""The version of this contract. A descriptor says which one it was written for
(`MethodDescriptor.contract_version`); see `CONTRACT_CHANGES`."""

CONTRACT_CHANGES: dict[int, tuple[str, ...]] = {
    2: (
        "'governing' is named 'checked' and defaults to the factors of the roles "
        "structure_inertia and load_inertia",
        "'standard', 'edition' and 'clauses' are optional: they follow from the id and "
        "the columns' clauses",
        "every factor and quantity Column needs a clause (checked once, at registration); "
        "Column's source_document defaults to the method's and, like clause, symbol and "
        "checked_against_licensed_text, is given by keyword",
        "options not given (or None) means the method takes no options: every key under "
        "method_options[id] is refused; list the options the method takes",
        "'analysis' states which analysis settings the method honours (coast_times, "
        "coast_time_search, damping_ratio, duration); tune, the warnings and the report "
        "claim no more for it (contract 1 assumed every one)",
        "the optional role load_inertia_simultaneous (defaults to load_inertia)",
    ),
}
"""What changed in each contract version, against the one before (the guide's
changelog says the same)."""

ANALYSIS_SETTINGS: dict[str, str] = {
    "coast_times": "analysis.coast_times_s: the listed coast times t_B",
    "coast_time_search": "analysis.coast_time_search: the continuous search between them",
    "damping_ratio": "analysis.damping_ratio",
    "duration": "analysis.duration_s",
}
"""The analysis settings a method may honour, by the name `MethodDescriptor.analysis`
uses, with the input field each one is."""

CORE_NAMES = frozenset({
    # the configuration's inputs
    "load_kg", "radius_m", "rope_length_m", "omega1_rad_s", "omega2_rad_s",
    "structure_stiffness_n_per_m", "structure_mass_kg", "load_fraction",
    # the rigid-body kinetics of every case
    "slewing_torque_rigid_nm", "tangential_acceleration_m_s2", "acceleration_time_s",
    "slewing_acceleration_max_rad_s2", "slewing_acceleration_basis_rad_s2",
    "structure_inertia_kg_m2", "load_inertia_kg_m2", "x2_static_m",
    # what the core adds to every method's results
    "slewing_torque_design_nm", "suspension_point_deflection_m", "load_swing_angle_rad",
    # the key columns of the exports
    "configuration", "drive", "status",
})
"""Column names the core gives every method's results: a factor or quantity of a method
may not take one (its values would be shadowed)."""

OWN_STATIC_DEFLECTION = "x2_static_method_m"
"""An optional quantity: x2,m of the method's own structure model (e.g. the N structure
modes of ``stoelzner2020-nmode``). Where a case has it, the core's
``suspension_point_deflection_m`` scales it instead of the configuration's two-mass x2,m."""


@dataclass(frozen=True)
class Column:
    """What one factor or quantity of a method is, stated once for all its cases.

    ``Column("1", "factor on the inertia forces", clause="HR-1 §2")``: unit and
    description by position or keyword, everything else by keyword.
    """

    unit: str
    """SI unit, '1' for a dimensionless number (every factor)."""
    description: str
    _: KW_ONLY
    clause: str | None = None
    """Clause, equation or table label: required (the report cites one for every value);
    None only so that the descriptor can name every column without one at once."""
    source_document: str | None = None
    """The standard edition or paper the value rests on; None: the method's
    `MethodDescriptor.source_document`."""
    symbol: str | None = None
    """How the report prints the value (``Φ5,s``); None: derived from its name
    (``phi5_structure`` → Φ5,structure)."""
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
    configuration: ResolvedConfiguration
    """Every quantity known (ω1, ω2, k2, m2), explicit or generated by the working range."""
    drive: Drive
    options: Mapping[str, Any] = field(default_factory=dict)
    checked_factor_limit: float | None = None
    """Set by ``loadcheck tune``, which needs to know whether the checked factors stay
    within this value, and as +inf by the frequency-sensitivity reruns, which need the
    checked factors alone. A method may then leave out quantities, tables and warnings,
    and stop searching the case once one checked factor exceeds the limit (it then reports
    one above it; the others may be lower bounds). Every checked factor of a case whose
    factors are within the limit is the exact one. None (every run): all of it, exact."""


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


@dataclass(frozen=True, eq=False)
class ResultBatch:
    """`MethodResult`s of many cases as columns: row k answers ``cases[k]``.

    The fast form for a method that computes a whole batch with numpy: the core takes the
    columns as they are, checks them at once, and builds a case's tables only if it
    keeps them. It means exactly what one `MethodResult` per case would.
    """

    cases: Sequence[Case]
    factors: Mapping[str, ArrayLike]
    """Every factor the descriptor declares: one finite number per case."""
    quantities: Mapping[str, ArrayLike] = field(default_factory=dict)
    """Declared quantities, one finite number per case. A quantity that some cases lack
    is left out of their batch: return those cases in a batch of their own."""
    warnings: Mapping[int, Sequence[str]] = field(default_factory=dict)
    """Warnings by row, for the rows that have any."""
    tables: Callable[[int], Sequence[Table]] | None = None
    """The tables of row k, called only for the cases whose tables the summary keeps
    (the governing ones, or every case with ``--tables all``)."""


Outcome = MethodResult | ResultBatch | NotApplicable
"""What `MethodDescriptor.evaluate` returns, per case or per batch of cases."""
EvaluateCases = Callable[[Sequence[Case]], Iterable[Outcome]]


class ContractError(ValueError):
    """A descriptor that breaks the plugin contract: every problem in one message."""


@dataclass(frozen=True, kw_only=True)
class MethodDescriptor:
    """A load-case method: one standard edition, or a model such as Stölzner et al. 2020.

    Built with keywords. `id` is stable: ``standard:edition`` (``iso8686-3:2018``) or a
    plain name for a model from the literature (``stoelzner2020``), following `METHOD_ID`.
    `evaluate` takes a batch of cases and returns one `MethodResult` or `NotApplicable`
    per case, or `ResultBatch`es covering several cases each, in any order (matched by
    identity). If it raises, the core calls it again case by case and records the cases
    that still raise as errors, with the file and line that raised; the run goes on.

    Everything the report needs is checked here, once, when the descriptor is built (a
    `ContractError` naming every problem), never per case.
    """

    id: str
    title: str
    source_document: str
    """How results cite the method (the rigid-body forces and torques it scales too), and
    the source of every column that names none."""
    factors: Mapping[str, Column]
    """Every factor a result gives, in the order the report and the exports show them.
    Each factor is relative to the quasi-static response at the profile's largest
    acceleration a_max (dynamic amplification only, as ISO 8686's Φ5)."""
    roles: Mapping[Role, str]
    """Factor name by role: ``structure_inertia``, ``load_inertia`` and ``centrifugal``
    are required, ``load_inertia_simultaneous`` is optional (default: the factor of
    ``load_inertia``)."""
    evaluate: EvaluateCases
    checked: tuple[str, ...] = ()
    """The factors the assumed Φ5 is checked against (by magnitude); empty: those of the
    roles ``structure_inertia`` and ``load_inertia``."""
    standard: str = ""
    """Empty: the id's part before ``:`` (the whole id when it has none)."""
    edition: str = ""
    """Empty: the id's part after ``:`` (empty for a plain id)."""
    clauses: tuple[str, ...] = ()
    """The clauses the method applies; empty: the clauses of its columns, in order."""
    quantities: Mapping[str, Column] = field(default_factory=dict)
    description: str = ""
    options: Mapping[str, str] | None = None
    """The method options it accepts (name → meaning). The engine refuses any other key
    under ``method_options[id]``; not given (None) means the method takes no options."""
    check_options: Callable[[Mapping[str, Any]], list[tuple[str, str]]] | None = None
    """Checks the values of the method's options before anything runs: returns (option
    key, sentence) for each bad value. The engine reports them as input errors."""
    analysis: frozenset[str] = frozenset()
    """The analysis settings the method honours, names of `ANALYSIS_SETTINGS`
    (``coast_times``, ``coast_time_search``, ``damping_ratio``, ``duration``). Tune, the
    warnings and the report say the method searched only these; a method with none
    (a fixed factor) uses no coast time at all."""
    data_file: str | None = None
    """The data file the method's values come from (a standard edition file), if any."""
    data_sha256: str | None = None
    contract_version: int = CONTRACT_VERSION
    """The contract version the descriptor was written for (`CONTRACT_CHANGES`)."""
    governing: tuple[str, ...] | None = None
    """Contract 1's name of `checked`: taken as `checked`, with a warning."""
    contract_notes: tuple[str, ...] = field(init=False, default=(), repr=False, compare=False)
    """What the plugin manager warns about a descriptor written for an older contract."""

    def __post_init__(self) -> None:
        problems: list[str] = []
        notes: list[str] = []
        written_for = self.contract_version
        if self.governing is not None:
            if written_for == CONTRACT_VERSION:
                written_for = 1  # contract 1's field: the descriptor was written for it
            if self.checked and tuple(self.checked) != tuple(self.governing):
                problems.append("give 'checked' only ('governing' is its contract-1 name)")
            else:
                object.__setattr__(self, "checked", tuple(self.governing))
        if isinstance(written_for, bool) or not isinstance(written_for, int) \
                or written_for > CONTRACT_VERSION or written_for < 1:
            problems.append(f"contract_version {self.contract_version!r} is not one this "
                            f"loadcheck knows (1…{CONTRACT_VERSION}); a newer loadcheck may "
                            "be needed")
        elif written_for < CONTRACT_VERSION:
            changes = [c for v in range(written_for + 1, CONTRACT_VERSION + 1)
                       for c in CONTRACT_CHANGES[v]]
            notes.append(f"written for plugin contract {written_for}, this loadcheck has "
                         f"contract {CONTRACT_VERSION}; what changed: " + "; ".join(changes)
                         + f"; set contract_version={CONTRACT_VERSION} once the method "
                         "follows it (see the changelog in docs/plugin-authors.md)")
        object.__setattr__(self, "contract_notes", tuple(notes))
        if not isinstance(self.id, str) or not re.fullmatch(METHOD_ID, self.id):
            problems.append(f"the id does not follow the pattern {METHOD_ID} "
                            "('standard:edition' or a plain name, lower case)")
        else:
            standard, _, edition = self.id.partition(":")
            if not self.standard:
                object.__setattr__(self, "standard", standard)
            if not self.edition:
                object.__setattr__(self, "edition", edition)
        for name in ("title", "source_document"):
            value = getattr(self, name)
            if not isinstance(value, str) or not value.strip():
                problems.append(f"{name} is empty")
        if not callable(self.evaluate):
            problems.append("evaluate is not callable")
        problems += self._column_problems()
        problems += self._role_problems()
        if self.options is None:
            object.__setattr__(self, "options", MappingProxyType({}))
        elif not isinstance(self.options, Mapping):
            problems.append(f"options is no mapping of option name to meaning but "
                            f"{type(self.options).__name__}")
        readable = isinstance(self.analysis, Iterable) and not isinstance(self.analysis, str)
        unknown = (sorted(map(str, set(self.analysis) - set(ANALYSIS_SETTINGS))) if readable
                   else [repr(self.analysis)])
        if unknown:
            problems.append(f"analysis names {unknown}, which are no analysis settings; "
                            f"known: {', '.join(ANALYSIS_SETTINGS)}")
        else:
            object.__setattr__(self, "analysis", frozenset(self.analysis))
        if not unknown and "coast_time_search" in self.analysis \
                and "coast_times" not in self.analysis:
            problems.append("analysis has coast_time_search without coast_times (a search "
                            "between the listed coast times honours them)")
        if problems:
            raise ContractError(f"method {self.id!r}: " + "; ".join(problems))
        if not self.clauses:
            clauses = [c.clause for c in (*self.factors.values(), *self.quantities.values())]
            object.__setattr__(self, "clauses", tuple(dict.fromkeys(c for c in clauses if c)))
        else:
            object.__setattr__(self, "clauses", tuple(self.clauses))

    def _column_problems(self) -> list[str]:
        """Columns as the report needs them: a clause each; their source filled in."""
        problems: list[str] = []
        without_clause: list[str] = []
        for kind in ("factors", "quantities"):
            given = getattr(self, kind)
            if not isinstance(given, Mapping):
                problems.append(f"{kind} is no mapping of name to Column")
                continue
            filled: dict[str, Column] = {}
            for name, column in given.items():
                if not isinstance(column, Column):
                    problems.append(f"{kind}[{name!r}] is no Column but {type(column).__name__}")
                    continue
                if not isinstance(column.clause, str) or not column.clause.strip():
                    without_clause.append(name)
                filled[name] = (column if column.source_document
                                else replace(column, source_document=self.source_document))
            object.__setattr__(self, kind, MappingProxyType(filled))
        if not self.factors and isinstance(given, Mapping):
            problems.append("it declares no factors")
        if without_clause:
            problems.append(f"the columns {without_clause} have no clause; the report cites "
                            "one for every value: give Column(..., clause='§ 4.2')")
        clash = sorted(set(self.factors) & set(self.quantities))
        if clash:
            problems.append(f"{clash} are both factors and quantities")
        taken = sorted((set(self.factors) | set(self.quantities)) & CORE_NAMES)
        if taken:
            problems.append(f"{taken} are names of columns loadcheck's core gives every "
                            "method; name the method's values otherwise")
        return problems

    def _role_problems(self) -> list[str]:
        if not isinstance(self.roles, Mapping):
            return ["roles is no mapping of role to factor name"]
        problems: list[str] = []
        missing = [r for r in ROLES if r not in self.roles]
        if missing:
            problems.append(f"the roles {missing} have no factor (required: "
                            f"{', '.join(ROLES)})")
        strange = [r for r in self.roles if r not in ROLES and r not in OPTIONAL_ROLES]
        if strange:
            problems.append(f"{strange} are no roles (roles: "
                            f"{', '.join([*ROLES, *OPTIONAL_ROLES])})")
        if missing or strange:
            return problems
        object.__setattr__(self, "roles", MappingProxyType(dict(self.roles)))
        if not self.checked:
            object.__setattr__(self, "checked", tuple(dict.fromkeys(
                (self.roles["structure_inertia"], self.roles["load_inertia"]))))
        else:
            object.__setattr__(self, "checked", tuple(self.checked))
        unknown = [n for n in (*self.roles.values(), *self.checked) if n not in self.factors]
        if unknown:
            problems.append(f"roles or checked name factors {unknown} that are not among its "
                            f"factors {list(self.factors)}")
        if len(set(self.checked)) != len(self.checked):
            problems.append(f"checked names a factor twice: {list(self.checked)}")
        return problems

    def factor_for(self, role: Role) -> str:
        """The factor of a role; an optional role not given takes the factor of the role
        it defaults to (`OPTIONAL_ROLES`: ``load_inertia_simultaneous`` that of
        ``load_inertia``)."""
        if role in self.roles:
            return self.roles[role]
        return self.roles[OPTIONAL_ROLES[role]]

    def honours(self, setting: str) -> bool:
        """Whether the method honours one of `ANALYSIS_SETTINGS`."""
        return setting in self.analysis

    @classmethod
    def from_edition(cls, edition: Edition, **fields: Any) -> MethodDescriptor:
        """A descriptor of a standard edition file in one call: id, standard, edition,
        title, clauses, source document, description, data file and its SHA-256 from the
        file; the method's own fields (factors, roles, evaluate, …) as keywords, which
        also override the file's."""
        from loadcheck.standards_data import descriptor_fields

        return cls(**{**descriptor_fields(edition), **fields})


def coast_time_search_of(descriptor: MethodDescriptor, search: str) -> str:
    """How the method searched the coast times under ``analysis.coast_time_search =
    search``: 'continuous', 'discrete' (the listed t_B only) or 'none' (no t_B at all)."""
    if not descriptor.honours("coast_times"):
        return "none"
    return "continuous" if search == "continuous" and descriptor.honours(
        "coast_time_search") else "discrete"


def coast_times_searched(descriptor: MethodDescriptor, coast_times_s: Sequence[float],
                         search: str) -> str:
    """What a method searched of the coast times, in words, never more than it honours
    (`MethodDescriptor.analysis`)."""
    times = sorted(set(coast_times_s))
    how = coast_time_search_of(descriptor, search)
    if how == "none":
        return "no coast time t_B (the method's factors do not depend on it)"
    if how == "continuous" and len(times) > 1:
        return (f"every coast time t_B from {times[0]:g} s to {times[-1]:g} s "
                "(continuous search)")
    return "the listed coast times t_B " + ", ".join(f"{t:g}" for t in times) + " s"


@dataclass(frozen=True)
class LoadedInput:
    """A crane definition as a reader produced it, with where it came from."""

    crane: CraneDefinition
    file_name: str
    sha256: str
    reader: str
    locations: Mapping[str, str] = field(default_factory=dict)
    notices: tuple[str, ...] = ()

    @classmethod
    def in_memory(cls, crane: CraneDefinition, file_name: str, reader: str) -> LoadedInput:
        """A definition no file was read for (built in Python): its SHA-256 is that of its
        JSON; `file_name` and `reader` say where it came from."""
        data = crane.model_dump_json().encode("utf-8")
        return cls(crane=crane, file_name=file_name, sha256=hashlib.sha256(data).hexdigest(),
                   reader=reader)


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
