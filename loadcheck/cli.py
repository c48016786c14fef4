"""The ``loadcheck`` command line.

Exit codes (also in ``loadcheck --help`` and the README):

0  the run finished and every verdict passed (``demo``: the run finished)
1  the run finished and at least one verdict failed
2  bad input or bad usage: the message says what and where; nothing was computed
3  plugin error: two plugins claim one id, or a plugin failed in strict mode
4  the run finished but a method failed on at least one case (recorded in the results)
5  an output file could not be written
6  internal error: a bug in loadcheck or a plugin (``LOADCHECK_DEBUG=1`` shows the traceback)
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from loadcheck import __version__, engine, exports, standards_data
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import LoadedInput
from loadcheck.errors import LoadcheckError, UsageError
from loadcheck.inputs import read_input
from loadcheck.output import write_bytes_atomic
from loadcheck.plugin_manager import PluginRegistry, load_plugins
from loadcheck.progress import progress_bar
from loadcheck.results import LoadSummary

EXIT_OK = 0
EXIT_VERDICT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_PLUGIN_ERROR = 3
EXIT_CASE_ERROR = 4
EXIT_OUTPUT_ERROR = 5
EXIT_INTERNAL_ERROR = 6

EXIT_CODES = """\
exit codes:
  0  finished, every verdict passed (demo: finished)
  1  finished, at least one verdict failed
  2  bad input or usage (message on stderr names file and location)
  3  plugin error (duplicate id, or a plugin failed with --strict-plugins)
  4  finished, but a method failed on at least one case (recorded in the results)
  5  an output file could not be written
  6  internal error (a bug in loadcheck or a plugin; LOADCHECK_DEBUG=1 shows the traceback)
"""

EXAMPLE_INPUT = "example-crane.xlsx"
EXAMPLE_JSON = "example-crane.json"
"""The same example crane as JSON; ``loadcheck template --example`` writes it as a workbook."""


def example_input_path() -> Path:
    """The bundled example crane workbook that ``loadcheck demo`` runs on."""
    return Path(str(resources.files("loadcheck.templates").joinpath(EXAMPLE_INPUT)))


def example_json_path() -> Path:
    """The bundled example crane as JSON (the source of the example workbook)."""
    return Path(str(resources.files("loadcheck.templates").joinpath(EXAMPLE_JSON)))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="loadcheck",
        description="Dynamic slewing loads on tower cranes: ISO 8686, FEM 1.001 and the "
        "vibration model of Stölzner et al. (2020), side by side.",
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"loadcheck {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--strict-plugins",
        action="store_true",
        help="fail when any plugin fails to load (also LOADCHECK_STRICT_PLUGINS=1)",
    )
    common.add_argument(
        "--standards-dir",
        action="append",
        default=[],
        metavar="DIR",
        help="another folder of standard edition files (repeatable; also "
        "LOADCHECK_STANDARDS_PATH)",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name: str, help_text: str) -> argparse.ArgumentParser:
        return sub.add_parser(
            name, parents=[common], help=help_text, description=help_text,
            epilog=EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter,
        )

    run = add("run", "run the methods on a crane definition and write the load summary")
    run.add_argument("input", type=Path, help="crane definition (.json, .xlsx, .xlsm)")
    run.add_argument("--json", type=Path, metavar="PATH", help="write the LoadSummary as JSON")
    run.add_argument("--pdf", type=Path, metavar="PATH",
                     help="write the load summary as a PDF for the proof of strength")
    run.add_argument("--csv", type=Path, metavar="DIR",
                     help="write one CSV per method into DIR (<method id, ':' as '_'>.csv)")
    run.add_argument("--xlsx", type=Path, metavar="PATH",
                     help="write the results as a workbook, one sheet per method")
    _add_run_options(run)
    _add_report_options(run)
    _add_layout_option(run)
    _add_method_option(run)
    run.set_defaults(handler=cmd_run)

    demo = add("demo", "run every method on the bundled example crane")
    demo.add_argument("--out", type=Path, default=Path("loadcheck-demo"), metavar="DIR",
                      help="folder for the results (default: ./loadcheck-demo)")
    _add_method_option(demo)
    _add_report_options(demo)
    _add_run_options(demo)
    demo.set_defaults(handler=cmd_demo)

    validate = add("validate", "check a crane definition without running anything; list "
                   "every problem")
    validate.add_argument("input", type=Path, help="crane definition (.json, .xlsx, .xlsm)")
    _add_layout_option(validate)
    validate.set_defaults(handler=cmd_validate)

    template = add("template", "write the blank loadcheck workbook template (or a filled one)")
    template.add_argument("out", type=Path, metavar="OUT.xlsx", help="workbook to write")
    filled = template.add_mutually_exclusive_group()
    filled.add_argument("--from", dest="source", type=Path, metavar="INPUT",
                        help="fill it with this crane definition (.json or a workbook)")
    filled.add_argument("--example", action="store_true",
                        help="fill it with the bundled example crane")
    template.set_defaults(handler=cmd_template)

    plugins = add("plugins", "list the registered methods and readers with their plugins")
    plugins.set_defaults(handler=cmd_plugins)

    schema = add("schema", "print the JSON schema of the crane definition (or of the "
                 "load summary)")
    schema.add_argument("--summary", action="store_true",
                        help="the schema of the LoadSummary JSON that run --json writes")
    schema.set_defaults(handler=cmd_schema)

    tune = add("tune", "find the jerk time of each slewing drive's ramp (profile "
               "'jerk_limited') that keeps every governing factor within the target")
    tune.add_argument("input", type=Path, help="crane definition (.json, .xlsx, .xlsm)")
    tune.add_argument("--json", type=Path, metavar="OUT", help="write the tuning as JSON")
    tune.add_argument("--pdf", type=Path, metavar="OUT",
                      help="write the tuning curves and the settings to enter as a PDF")
    tune.add_argument("--method", metavar="ID", help="the method to tune with (default: "
                      "design.proof_method, else stoelzner2020)")
    tune.add_argument("--target", type=float, metavar="PHI", help="the largest factor "
                      "allowed, 1 to 3 (default: design.phi5_assumed)")
    tune.add_argument("--quiet", action="store_true", help="no progress display on stderr")
    _add_layout_option(tune)
    tune.set_defaults(handler=cmd_tune)
    return parser


def _add_layout_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--layout", type=Path, metavar="PATH",
                        help="workbook layout file (TOML) for a workbook that is not the "
                        "loadcheck template")


def _add_report_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--reference-method", metavar="ID",
                        help="method whose governing factor the PDF's comparison divides the "
                        "others by (default: stoelzner2020 when it ran)")


def _add_run_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tables", choices=("governing", "all"), default="governing",
                        help="keep the per-case tables (t_B sweeps) of the governing cases "
                        "only (default) or of every case")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress display on stderr")


def _add_method_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--method", action="append", default=[], metavar="ID",
                        help="run only this method (repeatable; default: all)")


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except LoadcheckError as exc:
        print(f"loadcheck: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("loadcheck: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: say so in one line, the traceback only on request
        if os.environ.get("LOADCHECK_DEBUG"):
            raise
        print(f"loadcheck: internal error ({type(exc).__name__}: {exc}); this is a bug in "
              "loadcheck or a plugin, please report it with the input "
              "(set LOADCHECK_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_INTERNAL_ERROR
    finally:
        standards_data.reset_search_dirs()


def registry_for(args: argparse.Namespace) -> PluginRegistry:
    """Load the plugins as the options say; report skipped plugins on stderr.

    The standards folders are exactly those of this command: `main` forgets them when
    the command ends, so a later call in the same process does not see them.
    """
    for folder in args.standards_dir:
        standards_data.add_search_dir(folder)
    registry = load_plugins(strict=True if args.strict_plugins else None)
    for message in registry.errors:
        print(f"loadcheck: warning: {message}", file=sys.stderr)
    return registry


def check_output_paths(inputs: Sequence[Path | None], outputs: Sequence[Path | None]) -> None:
    """Refuse an output that would overwrite an input, or two outputs on one file."""
    seen: dict[Path, Path] = {}
    for path in inputs:
        if path is not None:
            seen[path.resolve()] = path
    for path in outputs:
        if path is None:
            continue
        key = path.resolve()
        if key in seen:
            raise UsageError(f"{path} would overwrite {seen[key]}: inputs are never written, "
                             "and each output needs its own file")
        seen[key] = path


def cmd_run(args: argparse.Namespace) -> int:
    check_output_paths([args.input, getattr(args, "layout", None)],
                       [args.json, args.pdf, args.xlsx, args.csv])
    registry = registry_for(args)
    loaded = read_input(args.input, registry, reader_options(args))
    summary = run_engine(args, loaded, registry)
    write_outputs(args, summary, registry)
    print_summary(summary)
    return exit_code_for(summary)


def cmd_demo(args: argparse.Namespace) -> int:
    registry = registry_for(args)
    loaded = read_input(example_input_path(), registry, {})
    summary = run_engine(args, loaded, registry)
    stem = Path(loaded.file_name).stem
    args.json = args.out / f"{stem}.loadcheck.json"
    args.pdf = args.out / f"{stem}.loadcheck.pdf"
    write_outputs(args, summary, registry)
    print_summary(summary)
    print(f"results written to {args.out}/")
    code = exit_code_for(summary)
    return EXIT_OK if code == EXIT_VERDICT_FAILED else code


def run_engine(args: argparse.Namespace, loaded: LoadedInput,
               registry: PluginRegistry) -> LoadSummary:
    """The engine with the command's options, and progress on stderr when it is a terminal."""
    with progress_bar(quiet=getattr(args, "quiet", False)) as progress:
        return engine.run(loaded, registry, args.method, keep_tables=args.tables,
                          progress=progress)


def reader_options(args: argparse.Namespace) -> dict[str, object]:
    """Options handed to the reader (e.g. a workbook layout file)."""
    options: dict[str, object] = {}
    if getattr(args, "layout", None) is not None:
        options["layout"] = args.layout
    return options


def cmd_tune(args: argparse.Namespace) -> int:
    """``loadcheck tune``: the computation is `loadcheck.tuning`."""
    from loadcheck import tuning

    check_output_paths([args.input, args.layout], [args.json, args.pdf])
    if args.target is not None and (problem := tuning.check_target(args.target, "--target")):
        raise UsageError(problem)
    registry = registry_for(args)
    loaded = read_input(args.input, registry, reader_options(args))
    with progress_bar(quiet=args.quiet) as progress:
        result = tuning.tune(loaded, registry, args.method, args.target, progress=progress)
    if args.json:
        write_bytes_atomic(args.json, result.to_json_bytes())
        print(f"wrote {args.json}")
    if args.pdf:
        from loadcheck.report.tuning import tuning_pdf_bytes

        data, pages = tuning_pdf_bytes(result)
        write_bytes_atomic(args.pdf, data)
        print(f"wrote {args.pdf} ({pages} pages)")
    print("\n".join(tuning.summary_lines(result)))
    return tuning.exit_code(result)


def cmd_validate(args: argparse.Namespace) -> int:
    registry = registry_for(args)
    loaded = read_input(args.input, registry, reader_options(args))
    engine.check_method_options(loaded, registry)
    crane = loaded.crane
    print(f"{args.input}: valid, read by {loaded.reader}: {crane.crane.manufacturer} "
          f"{crane.crane.model}, {len(crane.masses.items)} mass items, "
          f"{len(crane.drives)} drives, {len(crane.configurations)} configurations")
    return EXIT_OK


def cmd_template(args: argparse.Namespace) -> int:
    from loadcheck.readers.template_writer import write_template

    if args.out.suffix.lower() not in {".xlsx", ".xlsm"}:
        raise UsageError(f"{args.out}: a workbook template is written as .xlsx")
    check_output_paths([args.source], [args.out])
    crane = None
    if args.source is not None or args.example:
        source = args.source if args.source is not None else example_json_path()
        crane = read_input(source, registry_for(args), {}).crane
    write_template(args.out, crane)
    print(f"wrote {args.out}")
    return EXIT_OK


def write_outputs(args: argparse.Namespace, summary: LoadSummary,
                  registry: PluginRegistry) -> None:
    pdf = getattr(args, "pdf", None)
    if pdf:
        from loadcheck import report  # reportlab loads only when a PDF is asked for

        options = report.ReportOptions(reference_method=getattr(args, "reference_method", None))
        report.check_options(options, summary)
    if getattr(args, "json", None):
        write_bytes_atomic(args.json, summary_json_bytes(summary))
        print(f"wrote {args.json}")
    if getattr(args, "csv", None):
        for name, data in exports.csv_files(summary).items():
            write_bytes_atomic(args.csv / name, data)
        print(f"wrote {len(summary.methods)} CSV file(s) to {args.csv}/")
    if getattr(args, "xlsx", None):
        write_bytes_atomic(args.xlsx, exports.xlsx_bytes(summary))
        print(f"wrote {args.xlsx}")
    if pdf:
        pages = report.write_pdf(pdf, summary, registry, options)
        print(f"wrote {pdf} ({pages} pages)")


def summary_json(summary: LoadSummary) -> str:
    """The LoadSummary as JSON text (`summary_json_bytes`)."""
    return summary_json_bytes(summary).decode("utf-8")


def summary_json_bytes(summary: LoadSummary) -> bytes:
    """The LoadSummary as UTF-8 JSON (schema: ``loadcheck schema --summary``), compact and
    straight to bytes: one load chart can hold hundreds of thousands of numbers."""
    return summary.__pydantic_serializer__.to_json(summary) + b"\n"


def exit_code_for(summary: LoadSummary) -> int:
    if any(s == "error" for m in summary.results for s in m.status):
        return EXIT_CASE_ERROR
    if summary.failed:
        return EXIT_VERDICT_FAILED
    return EXIT_OK


def print_summary(summary: LoadSummary) -> None:
    crane = summary.crane.crane
    prov = summary.provenance
    print(f"loadcheck {prov.loadcheck_version}: {crane.manufacturer} {crane.model} "
          f"({prov.input.file_name}, sha256 {prov.input.sha256[:12]}…)")
    print(f"{len(summary.configuration_names)} configurations × {len(summary.crane.drives)} "
          f"drives; assumed Φ5 = {summary.crane.design.phi5_assumed:g}")
    for warning in summary.warnings:
        print(f"  warning: {warning}")
    for results in summary.results:
        n = len(results.status)
        parts = []
        for name in results.governing_factors:
            values = [v for v in results.table.values[name] if v is not None]
            if values:
                parts.append(f"{name} {min(values):.3f}…{max(values):.3f}")
        failed = sum(1 for i in range(n) if results.status[i] == "ok"
                     and any(v.status[i] == "fail" for v in results.verdicts))
        line = f"  {results.method:<18} {', '.join(parts) or '-'}; verdicts failed in " \
               f"{failed}/{n} cases"
        errors = results.status.count("error")
        if errors:
            line += f"; {errors} cases errored"
        not_applicable = results.status.count("not_applicable")
        if not_applicable:
            reason = next(r for r, s in zip(results.reason, results.status, strict=True)
                          if s == "not_applicable")
            line += f"; does not apply to {not_applicable} cases ({reason})"
        print(line)


def cmd_plugins(args: argparse.Namespace) -> int:
    registry = registry_for(args)
    rows = [("method id", "standard", "edition", "plugin", "version")]
    for method_id in sorted(registry.methods):
        r = registry.methods[method_id]
        rows.append((method_id, r.descriptor.standard, r.descriptor.edition, r.origin.name,
                     _version(r.origin.distribution, r.origin.version)))
    _print_table(rows)
    print()
    rows = [("reader id", "suffixes", "title", "plugin", "version")]
    for reader_id in sorted(registry.readers):
        r = registry.readers[reader_id]
        rows.append((reader_id, " ".join(r.descriptor.suffixes), r.descriptor.title,
                     r.origin.name, _version(r.origin.distribution, r.origin.version)))
    _print_table(rows)
    if registry.errors:
        print(f"\n{len(registry.errors)} plugin problem(s), see the warnings above")
    return EXIT_OK


def _version(distribution: str | None, version: str | None) -> str:
    return f"{distribution} {version}" if distribution else "-"


def _print_table(rows: list[tuple[str, ...]]) -> None:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip())


def cmd_schema(args: argparse.Namespace) -> int:
    model = LoadSummary if args.summary else CraneDefinition
    print(json.dumps(model.model_json_schema(), indent=2, ensure_ascii=False))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
