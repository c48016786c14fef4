"""loadcheck from Python: read a crane, run the methods, tune the drives, write the PDF.

The same checks and messages as the command line, without the command line: bad input
raises `loadcheck.errors.InputError` carrying every problem with its file, sheet and cell
(or JSON path); an unknown method `UsageError`; a plugin conflict `PluginError`. Nothing
is printed, nothing is written but the file asked for, and the input is only read::

    import loadcheck

    crane = loadcheck.read("crane.xlsx")             # or crane.json
    summary = loadcheck.run(crane)                   # every installed method
    table = summary.table("stoelzner2020")           # the CSV's columns as numpy arrays
    loadcheck.write_pdf(summary, "summary.pdf")

The plugins are loaded once per process, as installed (the entry-point group
``loadcheck``), strictly: a plugin that fails to load is an error, not a warning.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from loadcheck import budget, engine
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import LoadedInput
from loadcheck.inputs import read_input
from loadcheck.output import write_with_atomic
from loadcheck.plugin_manager import PluginRegistry, load_plugins
from loadcheck.results import LoadSummary

if TYPE_CHECKING:
    from loadcheck.tuning import Tuning

IN_MEMORY_FILE = "(crane built in Python)"
IN_MEMORY_READER = "loadcheck.api"
"""The file and reader named in the provenance of a definition no file was read for."""


@cache
def _registry() -> PluginRegistry:
    """The installed plugins, loaded on first use (strict: a broken plugin is an error)."""
    return load_plugins(strict=True)


def read(path: str | os.PathLike[str], layout: str | os.PathLike[str] | None = None
         ) -> LoadedInput:
    """The crane definition in a JSON file or a workbook, as read, with its provenance.

    ``.crane`` is the `CraneDefinition`; ``.file_name``, ``.sha256``, ``.reader`` and
    ``.locations`` (the cell or JSON path of every value) go into the summary's provenance.
    ``layout``: a workbook layout file for a manufacturer's own workbook (``--layout``).

    :raises loadcheck.errors.InputError: every problem of the file, each located.
    """
    options: dict[str, object] = {} if layout is None else {"layout": Path(layout)}
    return read_input(Path(path), _registry(), options)


def run(crane: LoadedInput | CraneDefinition, methods: Sequence[str] | None = None, *,
        tables: str = "governing") -> LoadSummary:
    """Run the methods (their ids; default every installed one) on every configuration ×
    drive of the crane, as ``loadcheck run`` does, and return the `LoadSummary`.

    ``crane``: what `read` returned, or a `CraneDefinition` built or changed in Python (its
    provenance then names no file, and its SHA-256 is that of its JSON). ``tables='all'``
    keeps every case's tables (the t_B sweep …), else only the governing cases'.

    :raises loadcheck.errors.LimitError: a run over the work or memory budget
        (``LOADCHECK_MAX_WORK``, ``LOADCHECK_MAX_MEMORY`` raise it), as on the command line.
    """
    loaded = _loaded(crane)
    registry = _registry()
    selected = engine.select_methods(registry, methods)
    limits = budget.limits_of(None, None)
    budget.check(budget.estimate(loaded.crane, [r.descriptor.id for r in selected],
                                 keep_tables=tables,
                                 searching=engine.searching_methods(selected)), limits)
    with budget.enforced(limits):  # the memory limit checked per chunk, as on the CLI
        return engine.run(loaded, registry, methods, keep_tables=tables)


def tune(crane: LoadedInput | CraneDefinition, method: str | None = None,
         target: float | None = None, *, exact_curve: bool = False) -> Tuning:
    """The jerk time of each drive's ramp that keeps the method's checked factors within the
    target (``loadcheck tune``); default method ``design.proof_method``, else
    ``stoelzner2020``; default target ``design.phi5_assumed``. ``exact_curve``: the tuning
    curves exact at every t_j (``--exact-curve``; default: exact where the answer needs
    it, lower bounds elsewhere, `loadcheck.tuning.CurvePoint.exact`)."""
    from loadcheck import tuning

    if target is not None and (problem := tuning.check_target(target, "target")):
        from loadcheck.errors import UsageError

        raise UsageError(problem)
    return tuning.tune(_loaded(crane), _registry(), method, target, exact_curve=exact_curve)


def write_pdf(summary: LoadSummary, path: str | os.PathLike[str], *, appendix: bool = False,
              reference_method: str | None = None) -> int:
    """Write the load summary as a PDF (atomically: a failure leaves no half-written file)
    and return its page count. ``appendix``: add every case's tables; ``reference_method``:
    the method the comparison refers to (default the binding one)."""
    from loadcheck import report

    options = report.ReportOptions(reference_method=reference_method, appendix=appendix)
    report.check_options(options, summary)
    figures, problems = report.collect_figures(_registry(), summary)
    pages = 0

    def produce(handle) -> None:
        nonlocal pages
        pages = report.build_report(summary, handle, figures, problems, options)

    write_with_atomic(Path(path), produce)
    return pages


def _loaded(crane: LoadedInput | CraneDefinition) -> LoadedInput:
    if isinstance(crane, LoadedInput):
        return crane
    if not isinstance(crane, CraneDefinition):
        raise TypeError(f"run and tune take what loadcheck.read returned or a "
                        f"CraneDefinition, not {type(crane).__name__}")
    return LoadedInput.in_memory(crane, IN_MEMORY_FILE, IN_MEMORY_READER)
