"""Test helpers for plugin authors, as ``tox.pytest`` is for tox's.

A method plugin returns factors by role and its own quantities; loadcheck's core builds
the forces, torques, deflection and verdicts. A plugin's own tests check both halves:
the `MethodDescriptor` it registers (every factor and quantity described with unit,
source and clause) and its results on the bundled example crane::

    import my_plugin                      # the plugin module, installed or not
    from loadcheck.testing import assert_report_ready, method_descriptor, run_summary

    def test_my_method_is_report_ready():
        summary = run_summary("mystandard:2026", my_plugin)
        assert_report_ready(summary, descriptor=method_descriptor("mystandard:2026",
                                                                  my_plugin))

`run_method` gives the records of one method (`loadcheck.results.CaseResult`, one per
configuration × drive) for assertions on single values. Both run the full example (its
explicit configurations and its working range); ``example_input(working_range=False)``
is the same crane with its explicit configurations only, for fast tests::

    records = run_method("mystandard:2026", my_plugin,
                         crane=example_input(working_range=False)) `uninstalled_distribution`
writes the distribution metadata of a plugin project that is not installed (a
``*.dist-info`` folder with ``METADATA`` and ``entry_points.txt``), so a test can show
that the plugin is found through its entry point, as after ``pip install``, while
installing nothing into site-packages.

Nothing here is used by loadcheck itself; it only calls the public API.
"""

from __future__ import annotations

import hashlib
import math
import re
import sys
import tomllib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from importlib import invalidate_caches, resources
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path
from types import ModuleType
from typing import Any

from loadcheck import engine
from loadcheck.answers import batch_results
from loadcheck.case_results import HOIST_LOAD
from loadcheck.configurations import ResolvedConfiguration, configurations_of
from loadcheck.constants import METHOD_ID
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import (
    Case,
    Column,
    LoadedInput,
    MethodDescriptor,
    MethodResult,
    NotApplicable,
    Outcome,
    ResultBatch,
)
from loadcheck.hookspecs import PROJECT_NAME
from loadcheck.plugin_manager import PluginRegistry, load_plugins
from loadcheck.readers.json_reader import read_json
from loadcheck.records import case_records
from loadcheck.results import CaseResult, LoadSummary, Quantity

EXAMPLE_CRANE_FILE = "example-crane.json"
"""The bundled example crane: 8 explicit configurations and a working range that generates
180 more, × the 7 drives of Stölzner et al. (2020)."""

TEST_RUN_TIME = datetime(2020, 1, 1, tzinfo=UTC)
"""The ``created`` time of summaries made here, so that they are reproducible."""

RELATIVE_TOLERANCE = 1e-9

Plugin = ModuleType | object | tuple[str, object] | Path
"""A plugin to run: a module or object with hook implementations, or (name, plugin)."""


# -- the example crane ---------------------------------------------------------------


def example_crane_path() -> Path:
    """Where the bundled example crane's JSON file is installed."""
    return Path(str(resources.files("loadcheck.templates").joinpath(EXAMPLE_CRANE_FILE)))


def example_input(working_range: bool = True,
                  coast_time_search: str | None = None) -> LoadedInput:
    """The bundled example crane as the JSON reader gives it (with its provenance).

    :param working_range: keep the example's ``working_range`` (its 8 explicit
        configurations, then the 180 it generates: 1,316 cases per method). False gives
        the same crane without the ``working_range`` block, validated again: only the 8
        explicit configurations × 7 drives, 56 cases, for fast tests of a method's
        physics and verdicts per configuration.
    :param coast_time_search: None keeps the example's (``continuous``: every t_B between
        the listed ones); ``discrete`` searches the paper's 11 listed t_B alone, for tests
        that reproduce the paper's values.
    Either change is named in the provenance (``... (without working_range)``,
    ``... (discrete t_B)``), which then hashes the crane, not the file.
    """
    loaded = read_json(example_crane_path())
    if working_range and coast_time_search is None:
        return loaded
    data = loaded.crane.model_dump(mode="json", exclude_none=True)
    changes = []
    if not working_range:
        data.pop("working_range", None)
        changes.append("without working_range")
    if coast_time_search is not None:
        data["analysis"]["coast_time_search"] = coast_time_search
        changes.append(f"{coast_time_search} t_B")
    crane = CraneDefinition.model_validate(data)
    return LoadedInput(
        crane=crane,
        file_name=f"{loaded.file_name} ({', '.join(changes)})",
        sha256=hashlib.sha256(crane.model_dump_json().encode("utf-8")).hexdigest(),
        reader=loaded.reader,
        locations={k: v for k, v in loaded.locations.items()
                   if not k.startswith("working_range")},
        notices=loaded.notices,
    )


def example_crane(working_range: bool = True,
                  coast_time_search: str | None = None) -> CraneDefinition:
    """The bundled example crane as a `CraneDefinition` (`working_range` and
    `coast_time_search` as in `example_input`)."""
    return example_input(working_range, coast_time_search).crane


def with_drive_fields(crane: CraneDefinition, **fields: Any) -> CraneDefinition:
    """The crane with the given fields set on every drive (``None`` removes a field),
    validated again: e.g. ``with_drive_fields(crane, character="sudden")``."""
    data = crane.model_dump(mode="json", exclude_none=True)
    for drive in data["drives"]:
        for key, value in fields.items():
            if value is None:
                drive.pop(key, None)
            else:
                drive[key] = value
    return CraneDefinition.model_validate(data)


def with_method_options(
    crane: CraneDefinition, method_id: str, options: Mapping[str, Any]
) -> CraneDefinition:
    """The crane with ``method_options[method_id]`` replaced by `options`, validated again."""
    data = crane.model_dump(mode="json", exclude_none=True)
    data.setdefault("method_options", {})[method_id] = dict(options)
    return CraneDefinition.model_validate(data)


# -- running one method ----------------------------------------------------------------


def load_registry(*plugins: Plugin, installed: bool = True) -> PluginRegistry:
    """The plugins as loadcheck loads them, plus the given ones (not yet installed).

    :param plugins: plugin modules or objects (or ``(name, plugin)`` pairs) to register
        besides the installed ones, or the `Path` of a one-file plugin, loaded as
        ``--plugin-file`` loads it (strictly: a failing file raises `PluginError`). An
        installed entry point that names the same module
        as a given plugin is left out, so a test passes the same way whether the plugin's
        distribution is installed or not.
    :param installed: also load the installed entry points (the built-ins among them).
    """
    files = [p for p in plugins if isinstance(p, Path)]
    named = [_named(plugin) for plugin in plugins if not isinstance(plugin, Path)]
    given_modules = {getattr(p, "__name__", None) for _, p in named if isinstance(p, ModuleType)}
    points: list[EntryPoint] = []
    if installed:
        points = [ep for ep in entry_points(group=PROJECT_NAME) if ep.module not in given_modules]
    return load_plugins(strict=False, entry_point_list=points, extra_plugins=named,
                        plugin_files=files)


def _named(plugin: Plugin) -> tuple[str, object]:
    if isinstance(plugin, tuple):
        name, obj = plugin
        return str(name), obj
    name = getattr(plugin, "__name__", None) or type(plugin).__name__
    return name, plugin


def run_summary(
    method_id: str,
    *plugins: Plugin,
    crane: CraneDefinition | LoadedInput | None = None,
    installed: bool = True,
) -> LoadSummary:
    """Run one method on the example crane (or `crane`) and return the whole `LoadSummary`.

    The example is the full one, with its working range (1,316 cases per method); pass
    ``crane=example_input(working_range=False)`` for its 56 explicit cases only.

    :raises AssertionError: when the method is not registered, with every plugin problem
        the plugin manager reported (a plugin that failed to import, a malformed data file).
    """
    registry = _registry_with(method_id, plugins, installed)
    return engine.run(_loaded(crane), registry, [method_id], created=TEST_RUN_TIME)


def run_method(
    method_id: str,
    *plugins: Plugin,
    crane: CraneDefinition | LoadedInput | None = None,
    installed: bool = True,
) -> list[CaseResult]:
    """Run one method on the example crane (or `crane`); its records, one per case.

    The records are the core's (`LoadSummary.for_method`): the method's factors and
    quantities with the forces, torques, deflection and verdicts the core adds, in the
    order configuration × drive, the configurations as `configurations_of(crane)` lists
    them (the explicit ones, then the working range's). On the full example that is
    1,316 records; ``crane=example_input(working_range=False)`` gives the 56 explicit ones.
    """
    return case_records(run_summary(method_id, *plugins, crane=crane, installed=installed),
        method_id
    )


def results_by_case(outcomes: Iterable[Outcome], cases: Sequence[Case]
                    ) -> list[MethodResult | NotApplicable]:
    """What a method's ``evaluate`` returned, as one `MethodResult` or `NotApplicable` per
    case in the order of `cases` (`ResultBatch`es unrolled, matched by identity).

    :raises AssertionError: when a case has no answer, or more than one.
    """
    found: dict[int, MethodResult | NotApplicable] = {}
    for outcome in outcomes:
        for answer in (batch_results(outcome) if isinstance(outcome, ResultBatch)
                       else [outcome]):
            assert id(answer.case) not in found, f"two answers for {answer.case}"
            found[id(answer.case)] = answer
    missing = [k for k, case in enumerate(cases) if id(case) not in found]
    assert not missing, f"no answer for the cases at {missing}"
    return [found[id(case)] for case in cases]


def method_descriptor(method_id: str, *plugins: Plugin, installed: bool = True
                      ) -> MethodDescriptor:
    """The `MethodDescriptor` registered under `method_id`, as loadcheck loads it.

    :raises AssertionError: when the method is not registered (with the plugin problems).
    """
    return _registry_with(method_id, plugins, installed).methods[method_id].descriptor


def _registry_with(method_id: str, plugins: Sequence[Plugin], installed: bool
                   ) -> PluginRegistry:
    """The plugins loaded as `load_registry` does; fails unless `method_id` registered.

    :raises AssertionError: naming the registered methods and every plugin problem.
    """
    registry = load_registry(*plugins, installed=installed)
    if method_id not in registry.methods:
        problems = "".join(f"\n  - {e}" for e in registry.errors) or " none reported"
        raise AssertionError(
            f"method {method_id!r} is not registered; registered: "
            f"{', '.join(sorted(registry.methods)) or 'none'}; plugin problems:{problems}"
        )
    return registry


def _loaded(crane: CraneDefinition | LoadedInput | None) -> LoadedInput:
    if crane is None:
        return example_input()
    if isinstance(crane, LoadedInput):
        return crane
    return LoadedInput.in_memory(crane, "(crane built in a test)", "loadcheck.testing")


# -- what the report needs -------------------------------------------------------------

def assert_report_ready(
    results: LoadSummary | Sequence[CaseResult], crane: CraneDefinition | None = None,
    descriptor: MethodDescriptor | None = None,
) -> None:
    """Fail with every problem `report_problems` finds, one per line."""
    pairs = _problem_pairs(results, crane, descriptor)
    if pairs:
        raise AssertionError(grouped_problems(pairs))


CASES_NAMED = 3
"""Cases named for a problem that many cases share; the rest are counted."""


def grouped_problems(pairs: Sequence[tuple[str | None, str]]) -> str:
    """Problems as one line each, those that many cases share once, with their count and
    the first `CASES_NAMED` cases (a load chart of 10,000 cases with one gap is one line)."""
    by_problem: dict[str, list[str]] = {}
    for where, problem in pairs:
        by_problem.setdefault(problem, []).append(where or "")
    lines = []
    for problem, places in by_problem.items():
        named = [w for w in places if w]
        if not named:
            lines.append(f"  - {problem}")
        elif len(named) == 1:
            lines.append(f"  - {named[0]}: {problem}")
        else:
            more = f" and {len(named) - CASES_NAMED} more" if len(named) > CASES_NAMED else ""
            lines.append(f"  - {problem} — in {len(named)} cases: "
                         f"{'; '.join(named[:CASES_NAMED])}{more}")
    return f"{len(by_problem)} problem(s) for the report ({len(pairs)} in all):\n" + \
        "\n".join(lines)


def report_problems(
    results: LoadSummary | Sequence[CaseResult], crane: CraneDefinition | None = None,
    descriptor: MethodDescriptor | None = None,
) -> list[str]:
    """Everything in a method's descriptor and results that the load summary or the report
    cannot use.

    With a `descriptor`: `descriptor_problems`, and every case with a result gives each
    factor it declares. Per record: status ``ok`` (``not_applicable`` only with its
    reason); factors, each finite with ``source_document`` and ``clause``;
    ``governing_factors`` non-empty and each among the factors; an inertia and a
    centrifugal force on every mass item and the hoist load, each with its clause, its
    factor max(|factor|, 1) of a factor among the factors and ``design_n = factor ×
    rigid_body_n``; both slewing torques; the quantity ``acceleration_time_s``; every
    quantity finite with unit, ``source_document`` and ``clause``; tables whose rows fit
    their columns; ``clauses`` non-empty; a record that survives the JSON round trip.
    With a crane (or a `LoadSummary`, which carries it): one record per configuration ×
    drive (every configuration of `configurations_of(crane)`: the explicit ones, then the
    working range's), t_a = ω/ω̇ and the rigid-body torque ω̇·(Σ m_i·r_i² + J_drive + m1·r²) of each
    case. With a `LoadSummary`: each method's `MethodInfo` (id ``standard:edition``,
    title, clauses), and its records.
    """
    return [problem if where is None else f"{where}: {problem}"
            for where, problem in _problem_pairs(results, crane, descriptor)]


def _problem_pairs(
    results: LoadSummary | Sequence[CaseResult], crane: CraneDefinition | None,
    descriptor: MethodDescriptor | None,
) -> list[tuple[str | None, str]]:
    """`report_problems` as (case, problem) pairs; the case None where none is concerned."""
    problems: list[tuple[str | None, str]] = []
    if descriptor is not None:
        problems.extend((None, p) for p in descriptor_problems(descriptor))
    if isinstance(results, LoadSummary):
        crane = crane or results.crane
        for info in results.methods:
            problems.extend((None, p) for p in _method_info_problems(
                info.id, info.standard, info.edition, info.title, info.clauses))
        records = [r for info in results.methods for r in case_records(results, info.id)]
    else:
        records = list(results)
    if not records:
        return [*problems, (None, "no records at all")]
    configurations = ({c.name: c for c in configurations_of(crane)} if crane is not None
                      else None)
    for record in records:
        where = f"{record.method} / {record.configuration} / {record.drive}"
        problems.extend((where, p) for p in _record_problems(record, crane, configurations))
        if descriptor is not None and record.method == descriptor.id and record.status == "ok":
            missing = [n for n in descriptor.factors if n not in record.factors]
            if missing:
                problems.append((where, f"no value for the declared factors {missing}"))
    if descriptor is not None and not any(r.method == descriptor.id for r in records):
        problems.append((None, f"no record of method {descriptor.id}"))
    if crane is not None:
        problems.extend((None, p) for p in _coverage_problems(records, crane))
    return problems


def descriptor_problems(descriptor: MethodDescriptor) -> list[str]:
    """What a `MethodDescriptor` lacks for the summary and the report: id, standard,
    edition, title and clauses; each factor and quantity with unit (``1`` for a factor),
    description, ``source_document`` and ``clause``; checked factors, each once (names
    the core uses are refused when the descriptor is made)."""
    d = descriptor
    problems = _method_info_problems(d.id, d.standard, d.edition, d.title, d.clauses)
    if not d.source_document.strip():
        problems.append(f"method {d.id}: source_document is empty")
    for kind, columns in (("factor", d.factors), ("quantity", d.quantities)):
        for name, column in columns.items():
            problems.extend(f"method {d.id}: {kind} {name} {p}"
                            for p in _column_problems(column, factor=kind == "factor"))
    if not d.factors:
        problems.append(f"method {d.id}: no factors")
    if not d.checked:
        problems.append(f"method {d.id}: checked is empty: no verdict checks the assumed Φ5")
    if len(set(d.checked)) != len(d.checked):
        problems.append(f"method {d.id}: checked lists a factor twice")
    return problems


def _column_problems(column: Column, factor: bool) -> list[str]:
    problems = []
    if factor and column.unit != "1":
        problems.append(f"has unit {column.unit!r}, not '1' (a factor is dimensionless)")
    if not column.unit.strip():
        problems.append("has no unit ('1' for a dimensionless number)")
    if not column.description.strip():
        problems.append("has no description")
    if not (column.source_document or "").strip():
        problems.append("has no source_document")
    if not (column.clause or "").strip():
        problems.append("has no clause (or equation) label")
    return problems


def _method_info_problems(
    method_id: str, standard: str, edition: str, title: str, clauses: Sequence[str]
) -> list[str]:
    problems = []
    if not re.fullmatch(METHOD_ID, method_id):
        problems.append(f"method id {method_id!r} does not read 'standard:edition' "
                        "(lower case, e.g. 'iso8686-3:2018') or an author-year id "
                        "(e.g. 'stoelzner2020')")
    for name, value in (("standard", standard), ("edition", edition), ("title", title)):
        if not value.strip():
            problems.append(f"method {method_id}: {name} is empty")
    if not clauses or not all(c.strip() for c in clauses):
        problems.append(f"method {method_id}: no clauses listed (or an empty one)")
    return problems


def _record_problems(record: CaseResult, crane: CraneDefinition | None,
                     configurations: Mapping[str, ResolvedConfiguration] | None) -> list[str]:
    if record.status == "not_applicable" and (record.reason or "").strip():
        return []
    if record.status != "ok":
        return [f"status {record.status!r}: {record.reason}"]
    problems: list[str] = []
    if not re.fullmatch(METHOD_ID, record.method):
        problems.append(f"method id {record.method!r} does not read 'standard:edition' "
                        "or an author-year id")
    if not record.factors:
        problems.append("no factors")
    for name, factor in record.factors.items():
        problems.extend(_quantity_problems(f"factor {name}", factor))
    if not record.governing_factors:
        problems.append("governing_factors is empty: no verdict checks the assumed Φ5")
    for name in record.governing_factors:
        if name not in record.factors:
            problems.append(f"governing factor {name!r} is not among the factors "
                            f"{sorted(record.factors)}")
    if len(set(record.governing_factors)) != len(record.governing_factors):
        problems.append("governing_factors lists a factor twice")
    problems.extend(_force_problems(record, crane))
    for key in ("slewing_torque_rigid_nm", "slewing_torque_design_nm"):
        torque = getattr(record, key)
        if torque is None:
            problems.append(f"{key} is missing")
        else:
            problems.extend(_quantity_problems(key, torque, unit="N·m"))
    t_a = record.quantities.get("acceleration_time_s")
    if t_a is None:
        problems.append("quantity 'acceleration_time_s' is missing")
    elif t_a.unit != "s":
        problems.append(f"quantity 'acceleration_time_s' has unit {t_a.unit!r}, not 's'")
    for name, quantity in record.quantities.items():
        problems.extend(_quantity_problems(f"quantity {name}", quantity))
    if crane is not None and configurations is not None:
        problems.extend(_physics_problems(record, crane, configurations))
    problems.extend(_table_problems(record))
    if not record.clauses:
        problems.append("clauses is empty")
    if any(not c.strip() for c in record.clauses):
        problems.append("clauses holds an empty label")
    if any(not w.strip() for w in record.warnings):
        problems.append("warnings holds an empty message")
    try:
        if CaseResult.model_validate_json(record.model_dump_json()) != record:
            problems.append("the record changes in the JSON round trip")
    except ValueError as exc:
        problems.append(f"the record does not survive the JSON round trip: {exc}")
    return problems


def _quantity_problems(label: str, quantity: Quantity, unit: str | None = None) -> list[str]:
    problems = []
    if not math.isfinite(quantity.value):
        problems.append(f"{label} = {quantity.value} is not a finite number")
    if unit is not None and quantity.unit != unit:
        problems.append(f"{label} has unit {quantity.unit!r}, not {unit!r}")
    if not quantity.unit.strip():
        problems.append(f"{label} has no unit ('1' for a dimensionless number)")
    if not quantity.description.strip():
        problems.append(f"{label} has no description")
    if not quantity.source_document.strip():
        problems.append(f"{label} has no source_document")
    if not (quantity.clause or "").strip():
        problems.append(f"{label} has no clause (or equation) label")
    return problems


def _force_problems(record: CaseResult, crane: CraneDefinition | None) -> list[str]:
    problems = []
    if not record.forces:
        return ["no forces"]
    for force in record.forces:
        label = f"{force.kind} force on {force.item!r}"
        values = (force.rigid_body_n, force.factor, force.design_n)
        if not all(math.isfinite(v) for v in values):
            problems.append(f"{label} is not finite")
            continue
        factor = record.factors.get(force.factor_name)
        if factor is None:
            problems.append(f"{label}: factor {force.factor_name!r} is not among the factors")
        elif not _close(max(abs(factor.value), 1.0), force.factor):
            problems.append(f"{label}: factor {force.factor:g} differs from "
                            f"max(|{force.factor_name}|, 1) = {max(abs(factor.value), 1.0):g}")
        if not _close(force.design_n, force.factor * force.rigid_body_n):
            problems.append(f"{label}: design_n {force.design_n:g} N is not factor × "
                            f"rigid_body_n = {force.factor * force.rigid_body_n:g} N")
        if not (force.clause or "").strip():
            problems.append(f"{label} has no clause label")
    if crane is not None:
        expected = {(item.name, kind) for item in crane.masses.items
                    for kind in ("inertia", "centrifugal")}
        expected |= {(HOIST_LOAD, "inertia"), (HOIST_LOAD, "centrifugal")}
        found = [(f.item, f.kind) for f in record.forces]
        for item, kind in sorted(expected - set(found)):
            problems.append(f"no {kind} force on {item!r}")
        for item, kind in sorted({x for x in found if found.count(x) > 1}):
            problems.append(f"two {kind} forces on {item!r}")
    return problems


def _physics_problems(record: CaseResult, crane: CraneDefinition,
                      configurations: Mapping[str, ResolvedConfiguration]) -> list[str]:
    """The rigid-body numbers every method shares, recomputed from the crane (the
    configurations by name, as `configurations_of` gives them)."""
    drive = next((d for d in crane.drives if d.name == record.drive), None)
    configuration = configurations.get(record.configuration)
    if drive is None or configuration is None:
        return [f"the crane has no drive {record.drive!r} or no configuration "
                f"{record.configuration!r}"]
    problems = []
    t_a = record.quantities.get("acceleration_time_s")
    if t_a is not None and not _close(t_a.value, drive.acceleration_time_s):
        problems.append(f"acceleration_time_s = {t_a.value:g} s, but ω/ω̇ = "
                        f"{drive.acceleration_time_s:g} s")
    torque = record.slewing_torque_rigid_nm
    expected = drive.largest_acceleration_rad_s2 * (
        crane.structure_inertia_at(configuration.radius_m)
        + configuration.load_kg * configuration.radius_m**2
    )
    if torque is not None and not _close(torque.value, expected):
        problems.append(f"slewing_torque_rigid_nm = {torque.value:g} N·m, but "
                        f"a_max·(Σ m_i·r_i² + J_drive + m1·r²) = {expected:g} N·m")
    return problems


def _table_problems(record: CaseResult) -> list[str]:
    problems = []
    for table in record.tables:
        label = f"table {table.title!r}"
        if not table.title.strip():
            problems.append("a table has no title")
        if len(table.units) != len(table.columns):
            problems.append(f"{label}: {len(table.columns)} columns but {len(table.units)} units")
        for number, row in enumerate(table.rows, start=1):
            if len(row) != len(table.columns):
                problems.append(f"{label}: row {number} has {len(row)} values for "
                                f"{len(table.columns)} columns")
            if not all(math.isfinite(v) for v in row):
                problems.append(f"{label}: row {number} holds a value that is not finite")
        for column in table.plot_columns:
            if column not in table.columns[1:]:
                problems.append(f"{label}: plot column {column!r} is not one of the columns "
                                "after the first (the x axis)")
    return problems


def _coverage_problems(records: Iterable[CaseResult], crane: CraneDefinition) -> list[str]:
    expected = [(c.name, d.name) for c in configurations_of(crane) for d in crane.drives]
    by_method: dict[str, list[tuple[str, str]]] = {}
    for record in records:
        by_method.setdefault(record.method, []).append((record.configuration, record.drive))
    problems = []
    for method, cases in by_method.items():
        found = set(cases)
        missing = [case for case in expected if case not in found]
        if missing:
            problems.append(f"{method}: no record for {len(missing)} of {len(expected)} "
                            f"cases, e.g. {missing[0]}")
        if len(found) != len(cases):
            problems.append(f"{method}: a configuration × drive has two records")
    return problems


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=RELATIVE_TOLERANCE, abs_tol=1e-12)


# -- a plugin project's entry point, without installing it -----------------------------


@dataclass(frozen=True)
class UninstalledDistribution:
    """The metadata written for a plugin project, and the folders to put on ``sys.path``."""

    name: str
    version: str
    dist_info: Path
    sys_path: tuple[Path, ...]
    """The folder holding the dist-info, then the project's import root (``src/``)."""

    @contextmanager
    def on_sys_path(self) -> Iterator[UninstalledDistribution]:
        """Put `sys_path` in front of ``sys.path`` for the ``with`` block."""
        added = [str(p) for p in self.sys_path]
        sys.path[:0] = added
        invalidate_caches()
        try:
            yield self
        finally:
            for entry in added:
                if entry in sys.path:
                    sys.path.remove(entry)
            invalidate_caches()


def uninstalled_distribution(project_dir: Path, into: Path) -> UninstalledDistribution:
    """Write ``<name>-<version>.dist-info`` for the project at `project_dir` into `into`.

    Name, version and the entry points come from the project's ``pyproject.toml``
    (``[project]`` ``name``, a literal ``version``, ``[project.entry-points.*]``); the
    import root is ``src/`` when the project has one, else the project folder. With
    both folders on ``sys.path``, ``importlib.metadata`` finds the entry points as it
    would after ``pip install``, though nothing was installed.
    """
    project_dir = Path(project_dir)
    pyproject = project_dir / "pyproject.toml"
    project = tomllib.loads(pyproject.read_text(encoding="utf-8")).get("project", {})
    name, version = project.get("name"), project.get("version")
    if not isinstance(name, str) or not isinstance(version, str):
        raise ValueError(f"{pyproject}: [project] needs a literal 'name' and 'version'")
    lines: list[str] = []
    for group, points in project.get("entry-points", {}).items():
        lines.append(f"[{group}]")
        lines.extend(f"{key} = {value}" for key, value in points.items())
        lines.append("")
    into.mkdir(parents=True, exist_ok=True)
    normalized = re.sub(r"[-_.]+", "_", name).lower()
    dist_info = into / f"{normalized}-{version}.dist-info"
    dist_info.mkdir(exist_ok=True)
    (dist_info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {name}\nVersion: {version}\n", encoding="utf-8"
    )
    (dist_info / "entry_points.txt").write_text("\n".join(lines), encoding="utf-8")
    source = project_dir / "src"
    import_root = source if source.is_dir() else project_dir
    return UninstalledDistribution(name, version, dist_info, (into, import_root))
