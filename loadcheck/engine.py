"""The engine: every selected method over every configuration × drive → `LoadSummary`."""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from datetime import UTC, datetime

from loadcheck import __version__
from loadcheck.descriptors import Case, LoadedInput
from loadcheck.errors import InputError, Problem, UsageError
from loadcheck.plugin_manager import PluginRegistry, RegisteredMethod
from loadcheck.results import (
    CaseResult,
    InputInfo,
    LoadSummary,
    MethodInfo,
    Provenance,
)
from loadcheck.verdicts import design_verdicts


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


def run_time() -> datetime:
    """Now, or ``SOURCE_DATE_EPOCH`` when set (reproducible outputs)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch and epoch.strip().isdigit():
        return datetime.fromtimestamp(int(epoch), tz=UTC)
    return datetime.now(tz=UTC).replace(microsecond=0)


def run(
    loaded: LoadedInput,
    registry: PluginRegistry,
    method_ids: Sequence[str] | None = None,
    created: datetime | None = None,
) -> LoadSummary:
    """Run the selected methods on every case of the input and collect the summary.

    A method that raises on a case gives that case a record with ``status = 'error'``
    and the cause; the rest of the run goes on.
    """
    selected = select_methods(registry, method_ids)
    check_method_options(loaded, registry)
    crane = loaded.crane
    results: list[CaseResult] = []
    for registered in selected:
        method = registered.descriptor
        options = crane.method_options.get(method.id, {})
        cases = [
            Case(crane=crane, configuration=c, drive=d, options=options)
            for c in crane.configurations
            for d in crane.drives
        ]
        for case, result in zip(cases, _evaluate(registered, cases), strict=True):
            verdicts = list(result.verdicts)
            if result.status == "ok":
                verdicts += design_verdicts(crane, result)
            results.append(result.model_copy(
                update={
                    "configuration": case.configuration.name,
                    "drive": case.drive.name,
                    "method": method.id,
                    "verdicts": verdicts,
                }
            ))
    return LoadSummary(
        provenance=Provenance(
            loadcheck_version=__version__,
            python_version=platform.python_version(),
            created=created or run_time(),
            input=InputInfo(
                file_name=loaded.file_name,
                sha256=loaded.sha256,
                reader=loaded.reader,
                locations=dict(loaded.locations),
            ),
            plugins=registry.plugin_infos(),
            plugin_errors=list(registry.errors),
        ),
        crane=crane,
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
            )
            for r in selected
        ],
        results=results,
    )


def check_method_options(loaded: LoadedInput, registry: PluginRegistry) -> None:
    """Refuse options for methods that do not exist or keys a method does not take.

    A misspelt method id or option key would otherwise be ignored without a word.
    """
    problems: list[Problem] = []
    known = ", ".join(sorted(registry.methods)) or "none"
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


def _evaluate(registered: RegisteredMethod, cases: list[Case]) -> list[CaseResult]:
    method = registered.descriptor
    if method.evaluate_batch is not None and cases:
        try:
            batch = list(method.evaluate_batch(cases))
            if len(batch) == len(cases) and all(isinstance(r, CaseResult) for r in batch):
                return batch
        except Exception:  # isolate the failing case below
            pass
    return [_evaluate_one(registered, case) for case in cases]


def _evaluate_one(registered: RegisteredMethod, case: Case) -> CaseResult:
    try:
        result = registered.descriptor.evaluate(case)
        if not isinstance(result, CaseResult):
            raise TypeError(f"evaluate() returned {type(result).__name__}, not a CaseResult")
        return result
    except Exception as exc:  # recorded for the case, the run goes on
        return CaseResult(
            configuration=case.configuration.name,
            drive=case.drive.name,
            method=registered.descriptor.id,
            status="error",
            error=f"{type(exc).__name__}: {exc}",
        )
