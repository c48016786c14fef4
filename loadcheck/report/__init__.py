"""The PDF proof-of-strength load summary.

`write_pdf` collects the figures plugins contribute (hook ``loadcheck_report_figures``)
and writes the report atomically; `build_report` lays out a `LoadSummary` into any
binary file object. The report renders every method from the generic result fields, so a
third party's method appears without the report knowing it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

from loadcheck.crane import CraneDefinition
from loadcheck.errors import InputError, LoadcheckError, OutputError, Problem, UsageError
from loadcheck.output import write_with_atomic
from loadcheck.plugin_manager import PluginRegistry
from loadcheck.report import fonts
from loadcheck.report.document import build_report
from loadcheck.report.options import DEFAULT_REFERENCE_METHODS, ReportOptions
from loadcheck.report.sections.method import PluginFigure
from loadcheck.results import Figure, LoadSummary

__all__ = [
    "DEFAULT_REFERENCE_METHODS",
    "PluginFigure",
    "ReportOptions",
    "build_report",
    "check_options",
    "collect_figures",
    "unprintable_text",
    "write_pdf",
]


def collect_figures(
    registry: PluginRegistry | None, summary: LoadSummary
) -> tuple[dict[str, list[PluginFigure]], dict[str, list[str]]]:
    """Ask every plugin for the figures of every method's section.

    Each plugin's ``loadcheck_report_figures`` implementation is called on its own, so
    that a plugin that raises or answers with something else than a list of `Figure`
    costs only its own figures (recorded as a problem, printed in the method's section).

    :return: (figures by method id, problems by method id).
    """
    figures: dict[str, list[PluginFigure]] = {}
    problems: dict[str, list[str]] = {}
    if registry is None:
        return figures, problems
    caller = registry.manager.hook.loadcheck_report_figures
    for method in summary.methods:
        for impl in caller.get_hookimpls():
            try:
                answer = impl.function(method_id=method.id, summary=summary)
            except Exception as exc:  # one plugin's failure must not lose the report
                problems.setdefault(method.id, []).append(
                    f"plugin {impl.plugin_name}: {type(exc).__name__}: {exc}")
                continue
            if answer is None:
                continue
            if not isinstance(answer, Sequence) or not all(isinstance(f, Figure)
                                                           for f in answer):
                problems.setdefault(method.id, []).append(
                    f"plugin {impl.plugin_name} answered {type(answer).__name__}, not a list "
                    "of loadcheck.results.Figure")
                continue
            figures.setdefault(method.id, []).extend(
                PluginFigure(impl.plugin_name, f) for f in answer)
    return figures, problems


def unprintable_text(crane: CraneDefinition) -> list[Problem]:
    """Every text of the crane definition with a character no bundled font can print
    (e.g. an emoji), located by its JSON path: the PDF would lose it."""
    problems: list[Problem] = []

    def walk(value: object, path: str) -> None:
        if isinstance(value, str):
            missing = fonts.unprintable(value)
            if missing:
                shown = ", ".join(f"{ch!r} (U+{ord(ch):04X})" for ch in missing)
                problems.append(Problem(path or "(top level)",
                                        f"{shown} cannot be printed in the PDF report (no "
                                        "font for it); write it without that character"))
        elif isinstance(value, dict):
            for key, item in value.items():
                walk(key, f"{path}.{key}" if path else str(key))
                walk(item, f"{path}.{key}" if path else str(key))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                walk(item, f"{path}[{i}]")

    walk(crane.model_dump(mode="json"), "")
    return problems


def check_options(options: ReportOptions, summary: LoadSummary) -> None:
    """Refuse a reference method the run did not use, and input text the PDF cannot
    print (every problem at its JSON path)."""
    ids = [m.id for m in summary.methods]
    if options.reference_method is not None and options.reference_method not in ids:
        raise UsageError(
            f"--reference-method {options.reference_method!r} is not among the methods of "
            f"this run: {', '.join(ids) or 'none'}")
    problems = unprintable_text(summary.crane)
    if problems:
        raise InputError(summary.provenance.input.file_name, problems)


def write_pdf(
    target: Path,
    summary: LoadSummary,
    registry: PluginRegistry | None = None,
    options: ReportOptions | None = None,
) -> int:
    """Write the report of `summary` to `target` atomically; return the number of pages.

    A failure at any point leaves no file at `target` (and an existing one untouched) and
    raises `OutputError` naming the file and the cause.
    """
    options = options or ReportOptions()
    check_options(options, summary)
    figures, problems = collect_figures(registry, summary)
    pages = 0

    def write(handle: BinaryIO) -> None:
        nonlocal pages
        pages = build_report(summary, handle, figures, problems, options)

    try:
        write_with_atomic(Path(target), write)
    except LoadcheckError:
        raise
    except OSError as exc:
        raise OutputError(f"{target}: cannot be written: {exc.strerror or exc}") from None
    except Exception as exc:  # a report that cannot be laid out is reported, not a traceback
        raise OutputError(f"{target}: the PDF report could not be written: "
                          f"{type(exc).__name__}: {exc}") from exc
    return pages
