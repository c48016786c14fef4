"""What plugins register: typed descriptors for methods and readers.

A plugin hands these to the ``register`` callback of the registration hooks
(`loadcheck.hookspecs`); the host records which plugin registered what.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.results import CaseResult


@dataclass(frozen=True)
class Case:
    """One configuration × drive of a crane, with the options given to one method."""

    crane: CraneDefinition
    configuration: Configuration
    drive: Drive
    options: Mapping[str, Any] = field(default_factory=dict)


EvaluateCase = Callable[[Case], CaseResult]
EvaluateBatch = Callable[[Sequence[Case]], Sequence[CaseResult]]


@dataclass(frozen=True)
class MethodDescriptor:
    """A load-case method: one standard edition, or a model such as Stölzner et al. 2020.

    `id` is stable and reads ``standard:edition`` (``iso8686-3:2018``). `evaluate`
    computes one case and returns its `CaseResult` (the engine fills in configuration,
    drive and method). A method that is faster over many cases at once may also give
    `evaluate_batch`; the engine then calls it once with every case and falls back to
    `evaluate`, case by case, only if the batch raises.
    """

    id: str
    standard: str
    edition: str
    title: str
    clauses: tuple[str, ...]
    evaluate: EvaluateCase
    evaluate_batch: EvaluateBatch | None = None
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


@dataclass(frozen=True)
class LoadedInput:
    """A crane definition as a reader produced it, with where it came from."""

    crane: CraneDefinition
    file_name: str
    sha256: str
    reader: str
    locations: Mapping[str, str] = field(default_factory=dict)
    notices: tuple[str, ...] = ()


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
