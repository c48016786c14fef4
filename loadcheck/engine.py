"""The engine: every selected method over every configuration × drive → `LoadSummary`."""

from __future__ import annotations

import contextlib
import copy
import gc
import math
import os
import platform
import traceback
from collections.abc import Callable, Iterator, Sequence
from datetime import UTC, datetime
from types import MappingProxyType

import numpy as np

from loadcheck import budget
from loadcheck.answers import Answers, CaseAnswer, CheckedBatch, matched, moved
from loadcheck.case_results import (
    MethodColumns,
    case_arrays,
    configuration_table,
    rigid_body_table,
)
from loadcheck.configurations import ResolvedConfiguration, configurations_of
from loadcheck.constants import __version__
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import (
    Case,
    LoadedInput,
    MethodDescriptor,
    MethodResult,
    NotApplicable,
    ResultBatch,
)
from loadcheck.dynamics import solver
from loadcheck.dynamics.solver import evaluations_by_path
from loadcheck.errors import InputError, Problem, UsageError, encodable_text
from loadcheck.plausibility import (
    SENSITIVITY_LIMIT,
    frequency_given,
    input_warnings,
    largest_per_configuration,
    moved_configurations,
    sensitivity_warning,
    unreachable_warning,
    utilisation_spread,
)
from loadcheck.plugin_manager import PluginRegistry, RegisteredMethod
from loadcheck.reduction_check import add_reduction_warnings
from loadcheck.results import (
    SUMMARY_SCHEMA_VERSION,
    Cases,
    CaseWarning,
    DataVerification,
    FrequencySensitivity,
    InputInfo,
    LoadSummary,
    MethodInfo,
    MethodResults,
    Provenance,
)


def select_methods(
    registry: PluginRegistry, method_ids: Sequence[str] | None = None
) -> list[RegisteredMethod]:
    """The methods to run: the given ids in that order, or every registered one."""
    if not method_ids:
        return [registry.methods[m] for m in sorted(registry.methods)]
    unknown = [m for m in method_ids if m not in registry.methods]
    if unknown:
        known = ", ".join(sorted(registry.methods)) or "none"
        raise UsageError(
            f"unknown method id {', '.join(map(repr, unknown))}; registered methods: {known}"
        )
    return [registry.methods[m] for m in dict.fromkeys(method_ids)]


def searching_methods(selected: Sequence[RegisteredMethod]) -> list[str]:
    """The ids of the selected methods that search coast times (the dynamic ones): what
    `budget.estimate` counts as a t_B search per case."""
    return [r.descriptor.id for r in selected if r.descriptor.honours("coast_times")]


def run_time() -> datetime:
    """Now, or ``SOURCE_DATE_EPOCH`` when set (reproducible outputs)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch and epoch.strip().isdigit() and len(epoch.strip()) <= 12:  # the CLI refuses more
        return datetime.fromtimestamp(int(epoch), tz=UTC)
    return datetime.now(tz=UTC).replace(microsecond=0)


CHUNK_CASES = 4096
"""Cases handed to a method at once at most: large enough for vectorised solvers, small
enough that memory stays bounded and progress moves; fewer where the continuous t_B
search's grid would hold too many rows at once (`budget.run_chunk_cases`)."""

Progress = Callable[[int, int], None]
"""Called with (cases done, cases in all) over every method of the run."""


def run(
    loaded: LoadedInput,
    registry: PluginRegistry,
    method_ids: Sequence[str] | None = None,
    created: datetime | None = None,
    *,
    keep_tables: str = "governing",
    progress: Progress | None = None,
) -> LoadSummary:
    """Run the selected methods on every case of the input and collect the summary.

    Each method gets its own deep copy of the crane definition, so nothing a method does
    to it reaches another method or the summary, which records the definition as read.
    A method that raises on a case gives that case ``status = 'error'`` with the cause;
    the rest of the run goes on. ``keep_tables='all'`` keeps every case's tables, else
    only those of the governing cases (overall and per drive).
    """
    selected = select_methods(registry, method_ids)
    check_method_options(loaded, registry)
    with _no_cyclic_collection(), np.errstate(**CORE_ERRSTATE), _solver_for(loaded.crane,
                                                                            selected):
        return _run(loaded, registry, selected, created, keep_tables, progress)


def _solver_for(crane: CraneDefinition, selected: Sequence[RegisteredMethod]
                ) -> contextlib.AbstractContextManager[None]:
    """The compiled peak search for the whole run where the budget's estimate of its t_B
    evaluations reaches `budget.RUN_COMPILED_FROM_EVALUATIONS` (the run's searches are batches
    far smaller than the run, each below `solver.choose`'s own threshold), else each
    search's own choice. Decided by the input alone: the same input takes the same path
    in any process. ``LOADCHECK_SOLVER`` still overrides."""
    ids = [r.descriptor.id for r in selected]
    expected = budget.estimate(crane, ids, searching=searching_methods(selected)).evaluations
    if expected >= budget.RUN_COMPILED_FROM_EVALUATIONS:
        return solver.compiled_preferred()
    return contextlib.nullcontext()


CORE_ERRSTATE = {"all": "ignore"}
"""numpy's floating-point error handling while the core computes, whatever a plugin set
(``np.seterr(all="raise")`` at import would otherwise make the core's own arithmetic
raise): an overflow or invalid operation gives inf or NaN, which the checks turn into a
case error, never a result; nothing is printed. Entered again around every plugin call
and every chunk the core gathers, so a plugin that changes it changes it for itself."""


@contextlib.contextmanager
def _no_cyclic_collection() -> Iterator[None]:
    """Python's cyclic garbage collector off during a run: the results are large acyclic
    lists of numbers, which it would rescan at every generation threshold (a quarter of
    the run's time at 40,000 configurations); reference counting frees them as usual."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _run(loaded: LoadedInput, registry: PluginRegistry, selected: list[RegisteredMethod],
         created: datetime | None, keep_tables: str, progress: Progress | None) -> LoadSummary:
    crane = loaded.crane
    as_read = crane  # never handed to a method: each gets a deep copy of its own
    configurations = configurations_of(crane)
    table = configuration_table(configurations)
    arrays = case_arrays(crane, configurations, crane.drives, table)
    total = arrays.size * len(selected)
    done = 0
    results: list[MethodResults] = []
    searched: list[dict[str, int]] = []
    sensitivity: list[FrequencySensitivity] = []
    for registered in selected:
        method = registered.descriptor
        before = evaluations_by_path()
        gathered = MethodColumns(method, arrays, keep_tables)
        for start, count, answers in _answers(method, crane, configurations):
            with np.errstate(**CORE_ERRSTATE):
                gathered.add(start, answers)
            del answers
            budget.check_memory()  # the limit is a bound, not only an estimate
            done += count
            if progress is not None:
                progress(done, total)
        with np.errstate(**CORE_ERRSTATE):
            results.append(gathered.finish(as_read))
            if method.id == crane.design.proof_method:  # the checked values: the binding ones
                sensitivity += _frequency_sensitivity(method, crane, configurations,
                                                      results[-1])
        searched.append({path: n - before.get(path, 0) for path, n in
                         sorted(evaluations_by_path().items()) if n > before.get(path, 0)})
    add_reduction_warnings(results)  # stoelzner2020 against stoelzner2020-nmode (issue 22)
    return LoadSummary.model_construct(
        summary_schema_version=SUMMARY_SCHEMA_VERSION,
        provenance=Provenance(
            loadcheck_version=__version__,
            python_version=platform.python_version(),
            created=created or run_time(),
            input=InputInfo(
                file_name=encodable_text(loaded.file_name),
                sha256=loaded.sha256,
                reader=encodable_text(loaded.reader),
                locations=dict(loaded.locations),
                notices=list(loaded.notices),
            ),
            plugins=registry.plugin_infos(),
            plugin_errors=list(registry.errors),
            plugin_warnings=list(registry.warnings),
            code=registry.code_info(),
        ),
        crane=as_read,
        methods=[
            MethodInfo(
                id=r.descriptor.id,
                standard=r.descriptor.standard,
                edition=r.descriptor.edition,
                title=r.descriptor.title,
                clauses=list(r.descriptor.clauses),
                plugin=r.origin.name,
                plugin_version=r.origin.version,
                data_file=r.descriptor.data_file,
                data_sha256=r.descriptor.data_sha256,
                data_verification=_verification(registry, r.descriptor),
                analysis=sorted(r.descriptor.analysis),
                peak_search=paths,
            )
            for r, paths in zip(selected, searched, strict=True)
        ],
        configurations=table,
        configuration_names=[c.name for c in configurations],
        cases=Cases.model_construct(configuration=arrays.configuration.tolist(),
                                    drive=arrays.drive.tolist()),
        rigid_body=rigid_body_table(crane, arrays),
        results=results,
        # the coast-time warning names the methods that searched a coast time on some case
        warnings=input_warnings(crane, configurations,
                                searching=[r.descriptor.id for r, m in
                                           zip(selected, results, strict=True)
                                           if r.descriptor.honours("coast_times")
                                           and any(s != "not_applicable" for s in m.status)]),
        frequency_sensitivity=sensitivity,
    )


def _verification(registry: PluginRegistry,
                  method: MethodDescriptor) -> DataVerification | None:
    """The verification record of the data file the method's values came from."""
    for edition in registry.editions.editions:
        if edition.path == method.data_file and edition.sha256 == method.data_sha256:
            record = edition.data.verification
            return DataVerification(**record.model_dump()) if record is not None else None
    return None


def _answers(method: MethodDescriptor, crane: CraneDefinition,
             configurations: Sequence[ResolvedConfiguration],
             checked_factor_limit: float | None = None
             ) -> Iterator[tuple[int, int, Answers]]:
    """The method's answers for every configuration × drive, chunk by chunk: (first case,
    cases, answers). The method gets a deep copy of the crane of its own. Chunks are of
    `budget.run_chunk_cases` cases: a method's answer for a case may differ in its last
    bits with the chunk it came in (the numpy path batches its arithmetic), never by more
    than the search's tolerances. ``checked_factor_limit`` as `Case.checked_factor_limit`
    on every case (+inf: the checked factors alone, exact)."""
    own = crane.model_copy(deep=True)
    options = MappingProxyType(copy.deepcopy(dict(own.method_options.get(method.id, {}))))
    own_configurations = [c.model_copy() for c in configurations]  # floats and text only
    cases = [Case(crane=own, configuration=c, drive=d, options=options,
                  checked_factor_limit=checked_factor_limit)
             for c in own_configurations for d in own.drives]
    size = budget.run_chunk_cases(own, own_configurations)
    for start in range(0, len(cases), size):
        chunk = cases[start:start + size]
        yield start, len(chunk), evaluate_cases(method, chunk)


def _frequency_sensitivity(method: MethodDescriptor, crane: CraneDefinition,
                           configurations: Sequence[ResolvedConfiguration],
                           results: MethodResults) -> list[FrequencySensitivity]:
    """The binding method's governing utilisation of every configuration given by ω1, ω2,
    recomputed with ω1 and ω2 each moved by ± analysis.frequency_uncertainty
    (`loadcheck.plausibility`); a spread above the limit becomes a warning on that
    configuration's cases. Informative methods check nothing and are not recomputed."""
    uncertainty = crane.analysis.frequency_uncertainty
    given = [i for i, c in enumerate(configurations) if frequency_given(c)]
    if not given or uncertainty <= 0 or not results.governing_factors:
        return []
    phi5 = crane.design.phi5_assumed
    drives = len(crane.drives)
    nominal = [v / phi5 for v in largest_per_configuration(results.governing_value, drives)]
    shifted: list[ResolvedConfiguration] = []
    owner: list[int] = []
    left_out: dict[int, list[str]] = {}
    for i in given:
        if not math.isfinite(nominal[i]):
            continue
        these, left_out[i] = moved_configurations(configurations[i], uncertainty)
        shifted += these
        owner += [i] * len(these)
    values: list[float] = []
    if shifted:
        arrays = case_arrays(crane, shifted, crane.drives, configuration_table(shifted))
        gathered = MethodColumns(method, arrays, "governing")
        # the utilisation rests on the checked factors alone: no limit (+inf) asks for
        # them exact and lets the method leave out the rest (the torque sweeps, tables)
        for start, _count, answers in _answers(method, crane, shifted, math.inf):
            gathered.add(start, answers)
        values = [v / phi5 for v in largest_per_configuration(
            gathered.finish(crane).governing_value, drives)]
    out = []
    warned: dict[str, list[int]] = {}
    for i in left_out:
        low, high, spread = utilisation_spread(
            nominal[i], [v for v, o in zip(values, owner, strict=True) if o == i])
        record = FrequencySensitivity(
            method=method.id, configuration=configurations[i].name,
            uncertainty=uncertainty, utilisation=nominal[i], utilisation_low=low,
            utilisation_high=high, spread=spread, left_out=left_out[i])
        out.append(record)
        message = None
        if spread > SENSITIVITY_LIMIT:
            message = sensitivity_warning(uncertainty, spread, record.utilisation, low,
                                          high, record.left_out)
        elif record.left_out and spread > 0:  # a method the frequencies do not move: silent
            message = unreachable_warning(uncertainty, record.left_out)
        if message is not None:
            warned.setdefault(message, []).extend(range(i * drives, (i + 1) * drives))
    results.warnings.extend(CaseWarning.model_construct(message=m, cases=c)
                            for m, c in warned.items())
    return out


def check_method_options(loaded: LoadedInput, registry: PluginRegistry) -> None:
    """Refuse options for methods that do not exist or keys a method does not take, and a
    binding method (``design.proof_method``) that no plugin registered.

    A misspelt method id or option key would otherwise be ignored without a word.
    """
    problems: list[Problem] = []
    known = ", ".join(sorted(registry.methods)) or "none"
    proof = loaded.crane.design.proof_method
    if proof is not None and proof not in registry.methods:
        problems.append(Problem(_where(loaded, "design.proof_method"),
                                f"the binding method {proof!r} is not registered; "
                                f"registered: {known}"))
    for method_id, options in loaded.crane.method_options.items():
        path = f"method_options.{method_id}"
        registered = registry.methods.get(method_id)
        if registered is None:
            problems.append(Problem(_where(loaded, path),
                                    f"no method {method_id!r} is registered; registered: {known}"))
            continue
        accepted = registered.descriptor.options
        if accepted is not None:
            for key in options:
                if key not in accepted:
                    takes = ", ".join(accepted) or "no options"
                    problems.append(Problem(_where(loaded, f"{path}.{key}"),
                                            f"{method_id} has no option {key!r}; it takes: "
                                            f"{takes}"))
        check = registered.descriptor.check_options
        if check is not None:
            for key, message in check(options):
                problems.append(Problem(_where(loaded, f"{path}.{key}"), message))
    if problems:
        raise InputError(loaded.file_name, problems)


def _where(loaded: LoadedInput, path: str) -> str:
    """Where an input value came from (a cell, a JSON path), else its JSON path."""
    return loaded.locations.get(path, path)


def evaluate_cases(method: MethodDescriptor, cases: Sequence[Case]) -> Answers:
    """The method's answers for the cases, in case order: per case a `MethodResult`, a
    `NotApplicable` or the text of the error that case gave, and the checked rows of the
    method's `ResultBatch`es.

    The method evaluates the whole batch; if that raises, each case again on its own, so
    one bad case does not take the batch down. Results are matched to cases by identity.
    """
    if not cases:
        return Answers([], [])
    try:
        with np.errstate(**CORE_ERRSTATE):
            answers = method.evaluate(cases)
        if isinstance(answers, MethodResult | ResultBatch | NotApplicable):
            return Answers([f"{method.id} returned one {type(answers).__name__} where a list "
                            "of them belongs (return [answer])"] * len(cases), [])
        answers = list(answers)
    except MemoryError:
        raise
    except (Exception, SystemExit) as exc:  # isolate the failing case below
        if len(cases) == 1:
            return Answers([_failure(method, exc)], [])
        each: list[CaseAnswer | None] = []
        batches: list[CheckedBatch] = []
        for k, case in enumerate(cases):
            alone = evaluate_cases(method, [case])
            each.extend(alone.each)
            batches.extend(moved(b, k) for b in alone.batches)
        return Answers(each, batches)
    return matched(method, cases, answers)


def _failure(method: MethodDescriptor, exc: BaseException) -> str:
    """The error of a case: what was raised and the file and line that raised it."""
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" (raised at {frames[-1].filename}:{frames[-1].lineno})" if frames else ""
    if isinstance(exc, SystemExit):
        return f"{method.id} tried to end loadcheck (SystemExit({exc.code!r})){where}"
    return f"{type(exc).__name__}: {exc}{where}"
