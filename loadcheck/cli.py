"""The ``loadcheck`` command line.

Exit codes (also in ``loadcheck --help`` and the README):

0  the binding verdict holds and no governing case carries a validity flag; a comparison
   run (no ``design.proof_method``) that finished (``demo``: the run finished)
1  the binding verdict fails, or a governing case is invalid (the drive cannot impose it)
2  bad input or bad usage: the message says what and where; nothing was computed
3  plugin error: two plugins claim one id, or a plugin failed in strict mode
4  the run finished but a method failed on at least one case (recorded in the results)
5  an output file could not be written
6  internal error: a bug in loadcheck or a plugin (``LOADCHECK_DEBUG=1`` shows the traceback)
7  the run exceeded ``--time-limit``: nothing was written
130, 143  interrupted by SIGINT (Ctrl-C) or SIGTERM: nothing was written
141  standard output was closed by its reader (``| head -1``): the run ends quietly
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import signal
import sys
import uuid
from builtins import print as builtins_print
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO, TextIO

# The cyclic garbage collector is paused while the modules below load, and what they
# built is then frozen (`gc.freeze`: left out of every later collection). Their pydantic
# models, dataclasses and numpy are tens of thousands of objects that live as long as the
# process and hold almost no garbage (a few hundred objects); passing over them again and
# again, while loading, during the run and once more at exit, took about 40 ms of a 0.3 s
# run (tests/benchmarks/bench_start.py).
_COLLECTING = gc.isenabled()
gc.disable()
try:
    from loadcheck import budget, engine, exports
    from loadcheck.configurations import configurations_of
    from loadcheck.constants import __version__
    from loadcheck.crane import CraneDefinition
    from loadcheck.descriptors import LoadedInput
    from loadcheck.errors import (
        LimitError,
        LoadcheckError,
        OutputError,
        TimeLimitExceeded,
        UsageError,
        terminal_text,
    )
    from loadcheck.inputs import read_input
    from loadcheck.output import STDOUT, Output, Terminated, check_targets, publish
    from loadcheck.plugin_manager import PluginRegistry, load_plugins
    from loadcheck.progress import progress_bar
    from loadcheck.results import LoadSummary
finally:
    if _COLLECTING:
        gc.freeze()
        gc.enable()

if TYPE_CHECKING:
    from loadcheck.report import ReportOptions

EXIT_OK = 0
EXIT_VERDICT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_PLUGIN_ERROR = 3
EXIT_CASE_ERROR = 4
EXIT_OUTPUT_ERROR = 5
EXIT_INTERNAL_ERROR = 6
EXIT_TIME_LIMIT = TimeLimitExceeded.exit_code
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 128 + 13
TIME_LIMIT_ENV = "LOADCHECK_TIME_LIMIT"

EXIT_CODES = """\
exit codes:
  0  finished, every verdict passed (demo: finished)
  1  the binding verdict fails, or a governing case is invalid (the drive cannot
     impose its motion); a comparison (no design.proof_method) exits 0
  2  bad input or usage (message on stderr names file and location)
  3  plugin error (duplicate id, or a plugin failed with --strict-plugins)
  4  finished, but a method failed on at least one case (recorded in the results)
  5  an output file could not be written
  6  internal error (a bug in loadcheck or a plugin; LOADCHECK_DEBUG=1 shows the traceback)
  7  the time limit was exceeded (--time-limit, LOADCHECK_TIME_LIMIT); nothing written
  130/143 interrupted (SIGINT/SIGTERM), 141 standard output closed by its reader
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
        "--plugin-file",
        action="append",
        default=[],
        metavar="PATH",
        type=Path,
        help="load a one-file plugin like an installed one (repeatable); strict: a file "
        "that fails is exit 3",
    )
    common.add_argument(
        "--plugins",
        metavar="builtin|NAME,…",
        help="load only these plugins: 'builtin' (loadcheck's own, for certification runs) "
        "or names separated by commas, 'builtin' among them for loadcheck's own (also "
        "LOADCHECK_PLUGINS; default: every installed plugin)",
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
    run.add_argument("--json", type=Path, metavar="PATH",
                     help="write the LoadSummary as JSON ('-' for standard output)")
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
    _add_limit_options(run)
    run.set_defaults(handler=cmd_run)

    demo = add("demo", "run every method on the bundled example crane")
    demo.add_argument("--out", type=Path, default=Path("loadcheck-demo"), metavar="DIR",
                      help="folder for the results (default: ./loadcheck-demo)")
    _add_method_option(demo)
    _add_report_options(demo)
    _add_run_options(demo)
    _add_limit_options(demo)
    demo.set_defaults(handler=cmd_demo)

    validate = add("validate", "check a crane definition without running anything; list "
                   "every problem")
    validate.add_argument("input", type=Path, help="crane definition (.json, .xlsx, .xlsm)")
    _add_layout_option(validate)
    _add_method_option(validate)
    _add_limit_options(validate)
    validate.set_defaults(handler=cmd_validate)

    template = add("template", "write the blank loadcheck workbook template (or a filled one)")
    template.add_argument("out", type=Path, metavar="OUT.xlsx", help="workbook to write")
    filled = template.add_mutually_exclusive_group()
    filled.add_argument("--from", dest="source", type=Path, metavar="INPUT",
                        help="fill it with this crane definition (.json or a workbook)")
    filled.add_argument("--example", action="store_true",
                        help="fill it with the bundled example crane")
    template.add_argument("--layout", type=Path, metavar="PATH",
                          help="layout file (TOML) of the workbook given with --from: "
                          "converts a manufacturer's own workbook into the template")
    template.add_argument("--force", action="store_true",
                          help="overwrite OUT.xlsx if it exists (never done without)")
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
    tune.add_argument("--acceleration-search", choices=TUNE_SEARCHES, default="in-order",
                      help="how the shortest acceleration time t_a is searched for a drive "
                           "with no feasible t_j: 'in-order' (default: every grid t_a judged, "
                           "minimality proven), 'bisection' (galloping and bisection, the "
                           "shorter t_a then screened and judged: also proven) or 'monotone' "
                           "(galloping and bisection alone: minimality rests on the "
                           "assumption that feasibility is monotone in t_a, said in the "
                           "output); 'exhaustive': every grid t_a in turn, configuration "
                           "by configuration (the reference, slow)")
    tune.add_argument("--exact-curve", action="store_true",
                      help="compute the tuning curve exactly at every t_j (every "
                           "configuration); by default it is exact only where the answer "
                           "needs it (the feasible t_j, the smallest largest factor) and "
                           "elsewhere a lower bound (≥) that proves the t_j neither: the "
                           "same answer, much faster on many configurations")
    tune.add_argument("--dry-run", action="store_true",
                      help="print the estimate of the tuning's work and memory, tune nothing")
    _add_layout_option(tune)
    _add_limit_options(tune)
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
    parser.add_argument("--appendix", nargs="?", const="binding", choices=("binding", "all"),
                        help="add the PDF's appendix: every configuration's values and design "
                        "forces for every drive setting, of the binding method (or of every "
                        "method: --appendix all)")


def _add_run_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tables", choices=("governing", "all"), default="governing",
                        help="keep the per-case tables (t_B sweeps) of the governing cases "
                        "only (default) or of every case")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress display on stderr")


def _add_limit_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--time-limit", metavar="SECONDS",
                        help="stop the run after this many seconds, writing nothing (exit 7; "
                        f"also {TIME_LIMIT_ENV}; default: no limit)")
    parser.add_argument("--max-work", metavar="UNITS",
                        help="refuse inputs estimated above this much work (default "
                        f"{budget.DEFAULT_MAX_WORK:.3g}; 'inf' for none; also "
                        f"{budget.MAX_WORK_ENV})")
    parser.add_argument("--max-memory", metavar="BYTES",
                        help="refuse inputs estimated to need more memory (e.g. 8G; default "
                        f"{budget.DEFAULT_MAX_MEMORY_BYTES / 1e9:g}G; 'inf' for none; also "
                        f"{budget.MAX_MEMORY_ENV})")


def _add_method_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--method", action="append", default=[], metavar="ID",
                        help="run only this method (repeatable; default: all)")


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; every outcome is an exit code and at most a few lines on stderr."""
    args = build_parser().parse_args(argv)
    _replace_unencodable(sys.stdout)
    _replace_unencodable(sys.stderr)
    try:
        with _signals_handled(), _time_limit(args), _stdout_kept_for_outputs(args):
            check_environment()
            code = int(args.handler(args))
            sys.stdout.flush()
            return code
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except TimeLimitExceeded as exc:
        _error(str(exc))
        return EXIT_TIME_LIMIT
    except LoadcheckError as exc:
        _error(str(exc))
        return exc.exit_code
    except MemoryError:
        _error(budget.OUT_OF_MEMORY)
        return LimitError.exit_code
    except KeyboardInterrupt:
        _error("interrupted; nothing was written")
        return EXIT_INTERRUPTED
    except Terminated:
        _error("terminated; nothing was written")
        return Terminated.exit_code
    except OSError as exc:  # the environment, not a bug: a one-line message
        where = f"{exc.filename}: " if exc.filename else ""
        _error(f"{where}{exc.strerror or exc} (an operating-system error; nothing was written)")
        return EXIT_OUTPUT_ERROR if _phase.outputs else EXIT_BAD_INPUT
    except SystemExit as exc:  # a plugin (or a library) ended the process
        if os.environ.get("LOADCHECK_DEBUG"):
            raise
        _error(f"internal error: something called sys.exit({exc.code!r}) during the run "
               "(a plugin?); nothing was written. This is a bug in loadcheck or a plugin "
               "(set LOADCHECK_DEBUG=1 for the traceback)")
        return EXIT_INTERNAL_ERROR
    except Exception as exc:  # a bug: say so in one line, the traceback only on request
        if os.environ.get("LOADCHECK_DEBUG"):
            raise
        _error(f"internal error ({type(exc).__name__}: {exc}); this is a bug in "
               "loadcheck or a plugin, please report it with the input "
               "(set LOADCHECK_DEBUG=1 for the traceback)")
        return EXIT_INTERNAL_ERROR
    finally:
        _phase.outputs = False


class _Phase:
    outputs = False
    """True while the outputs are written: an OS error then means exit 5, else 2."""
    stdout: BinaryIO | None = None
    """Standard output's bytes, kept for an output written there (``--json -``) while
    everything else printed (by loadcheck or a plugin) goes to stderr."""


def _to_stdout(args: argparse.Namespace) -> bool:
    return any(str(getattr(args, name, None)) == STDOUT for name in ("json", "pdf", "xlsx"))


@contextmanager
def _stdout_kept_for_outputs(args: argparse.Namespace) -> Iterator[None]:
    """With an output on standard output, every ``print`` of the run — a plugin's too —
    goes to stderr, and only the output's bytes reach stdout."""
    if not _to_stdout(args):
        yield
        return
    _phase.stdout = sys.stdout.buffer
    previous = sys.stdout
    sys.stdout = sys.stderr
    try:
        yield
    finally:
        sys.stdout = previous
        _phase.stdout = None


_phase = _Phase()


def _error(message: str) -> None:
    try:
        print(f"loadcheck: {terminal_text(message)}", file=sys.stderr)
    except (OSError, ValueError):  # stderr closed too: nothing more can be said
        pass


def _replace_unencodable(stream: TextIO) -> None:
    """Characters the terminal's encoding lacks (cp1252, ascii) become replacements."""
    reconfigure = getattr(stream, "reconfigure", None)
    if reconfigure is not None:
        try:
            reconfigure(errors="replace")
        except (ValueError, OSError):
            pass


def _silence_stdout() -> None:
    """After a closed pipe, point stdout at /dev/null so the exit flush stays quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


@contextmanager
def _signals_handled() -> Iterator[None]:
    """SIGTERM unwinds like Ctrl-C, so temporary files are removed; restored after."""
    try:
        previous = signal.getsignal(signal.SIGTERM)
        signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated()


class _Timer:
    """The time limit of the running command (stopped before the outputs are renamed)."""

    limit_s: float | None = None

    def stop(self) -> None:
        if self.limit_s is not None and hasattr(signal, "setitimer"):
            signal.setitimer(signal.ITIMER_REAL, 0)


_timer = _Timer()


@contextmanager
def _time_limit(args: argparse.Namespace) -> Iterator[None]:
    """Raise `TimeLimitExceeded` in the main thread once the limit has passed."""
    limit = time_limit_of(getattr(args, "time_limit", None))
    if limit is None or not hasattr(signal, "setitimer"):
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise TimeLimitExceeded(limit)

    try:
        previous = signal.signal(signal.SIGALRM, expire)
    except ValueError:  # not the main thread: no way to interrupt the run
        yield
        return
    _timer.limit_s = limit
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        _timer.limit_s = None


def time_limit_of(option: str | None) -> float | None:
    """The time limit in seconds from ``--time-limit`` or ``LOADCHECK_TIME_LIMIT``."""
    raw, name = (option, "--time-limit") if option is not None else (
        os.environ.get(TIME_LIMIT_ENV), TIME_LIMIT_ENV)
    if raw is None or not raw.strip():
        return None
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value < 1e9):
        raise UsageError(f"{name} = {raw!r}: give the time limit as a number of seconds "
                         "greater than 0 (e.g. 600)")
    return value


SOURCE_DATE_EPOCH = "SOURCE_DATE_EPOCH"
MAX_EPOCH = 253_402_300_799
"""The last second of the year 9999, the last date a timestamp can show."""


def check_environment() -> None:
    """Refuse environment variables loadcheck would otherwise misread or ignore."""
    raw = os.environ.get(SOURCE_DATE_EPOCH)
    if raw is not None and raw != "":
        text = raw.strip()
        # the length first: int() of thousands of digits raises (Python's digit limit)
        if (not text.isdecimal() or not text.isascii() or len(text) > len(str(MAX_EPOCH))
                or int(text) > MAX_EPOCH):
            shown = raw if len(raw) <= 40 else f"{raw[:20]}… ({len(raw):,} characters)"
            raise UsageError(f"{SOURCE_DATE_EPOCH}={shown!r} is not a time: give whole "
                             f"seconds since 1970-01-01 UTC (0 to {MAX_EPOCH}), or unset it")
    from loadcheck.plugin_manager import strict_from_environment, trace_from_environment

    strict_from_environment()
    trace_from_environment()
    from loadcheck.dynamics.solver import SolverChoiceError, requested_solver

    try:
        requested_solver()
    except SolverChoiceError as error:
        raise UsageError(str(error)) from None


def registry_for(args: argparse.Namespace) -> PluginRegistry:
    """Load the plugins as the options say; report skipped plugins on stderr.

    The standards folders of ``--standards-dir``, the ``--plugin-file`` files and the
    ``--plugins`` selection are handed to this load only.
    """
    registry = load_plugins(strict=True if args.strict_plugins else None,
                            standards_dirs=list(args.standards_dir),
                            plugin_files=list(args.plugin_file),
                            selection=args.plugins)
    for message in (*registry.errors, *registry.warnings):
        print(f"loadcheck: warning: {terminal_text(message)}", file=sys.stderr)
    return registry


def read_and_notice(path: Path, registry: PluginRegistry, options: dict[str, object]
                    ) -> LoadedInput:
    """`read_input`, with what the reader noticed (macros not run, hidden sheets read,
    values from linked workbooks) said on stderr."""
    loaded = read_input(path, registry, options)
    for notice in loaded.notices:
        print(f"loadcheck: notice: {terminal_text(notice)}", file=sys.stderr)
    return loaded


def check_output_paths(inputs: Sequence[Path | None], outputs: Sequence[Path | None],
                       in_folders: Sequence[Path | None] = ()) -> None:
    """Refuse an output that would overwrite an input, two outputs on one file, or an
    output that is not a regular file (a device, a FIFO, a folder); ``-`` is stdout.

    `in_folders` are the files loadcheck names inside a folder (the CSVs, manifests):
    a symbolic link there is replaced, never followed.
    """
    check_targets(outputs)
    check_targets(in_folders, follow=False)
    seen: dict[Path, Path] = {}
    for path in inputs:
        if path is not None:
            seen[path.resolve()] = path
    for path, key in [*((p, p.resolve()) for p in outputs if p is not None),
                      *((p, p.parent.resolve() / p.name) for p in in_folders if p is not None)]:
        if str(path) == STDOUT:
            continue
        if key in seen:
            raise UsageError(f"{path} would overwrite {seen[key]}: inputs are never written, "
                             "and each output needs its own file")
        seen[key] = path


def _out(args: argparse.Namespace) -> TextIO:
    """Where the human-readable lines go: stderr when stdout carries an output (the
    JSON, a PDF or a workbook), so nothing else is mixed into it."""
    return sys.stderr if _to_stdout(args) else sys.stdout


def cmd_run(args: argparse.Namespace) -> int:
    inputs = [args.input, getattr(args, "layout", None)]
    check_output_paths(inputs, [args.json, args.pdf, args.xlsx])
    if args.csv is not None and args.csv.exists() and not args.csv.is_dir():
        raise UsageError(f"--csv {args.csv}: not a folder; the CSV files are written into a "
                         "folder, one per method")
    limits = budget.limits_of(args.max_work, args.max_memory)
    registry = registry_for(args)
    selected = engine.select_methods(registry, args.method)
    xlsx_manifest = (xlsx_manifest_path(args.xlsx)
                     if args.xlsx is not None and str(args.xlsx) != STDOUT else None)
    in_folders: list[Path | None] = [xlsx_manifest]
    if args.csv is not None:
        names = exports.csv_names([r.descriptor.id for r in selected])
        in_folders += [args.csv / name for name in [*names.values(), exports.MANIFEST_NAME]]
    check_output_paths(inputs, [args.json, args.pdf, args.xlsx], in_folders)
    loaded = read_and_notice(args.input, registry, reader_options(args))
    exports_asked = [kind for kind in ("csv", "xlsx") if getattr(args, kind) is not None]
    budget.check(budget.estimate(loaded.crane, [r.descriptor.id for r in selected],
                                 exports=exports_asked, keep_tables=args.tables,
                                 searching=engine.searching_methods(selected)), limits)
    with budget.enforced(limits):
        summary = with_run_id(run_engine(args, loaded, registry))
    write_outputs(args, summary, registry)
    print_summary(summary, file=_out(args))
    return exit_code_for(summary)


def cmd_demo(args: argparse.Namespace) -> int:
    limits = budget.limits_of(args.max_work, args.max_memory)
    registry = registry_for(args)
    loaded = read_input(example_input_path(), registry, {})
    stem = Path(loaded.file_name).stem
    args.json = args.out / f"{stem}.loadcheck.json"
    args.pdf = args.out / f"{stem}.loadcheck.pdf"
    check_output_paths([], [args.json, args.pdf])
    selected = engine.select_methods(registry, args.method)
    budget.check(budget.estimate(loaded.crane, [r.descriptor.id for r in selected],
                                 keep_tables=args.tables,
                                 searching=engine.searching_methods(selected)), limits)
    with budget.enforced(limits):
        summary = with_run_id(run_engine(args, loaded, registry))
    write_outputs(args, summary, registry)
    print_summary(summary)
    print(f"results written to {terminal_text(str(args.out))}/")
    code = exit_code_for(summary)
    return EXIT_OK if code == EXIT_VERDICT_FAILED else code


def run_engine(args: argparse.Namespace, loaded: LoadedInput,
               registry: PluginRegistry) -> LoadSummary:
    """The engine with the command's options, and progress on stderr when it is a terminal."""
    from loadcheck.dynamics.solver import compile_notice

    with progress_bar(quiet=getattr(args, "quiet", False)) as progress, \
            compile_notice(getattr(progress, "notice", None)):
        return engine.run(loaded, registry, args.method, keep_tables=args.tables,
                          progress=progress)


def with_run_id(summary: LoadSummary) -> LoadSummary:
    """The summary with a fresh run id, which every output of the run names."""
    provenance = summary.provenance.model_copy(update={"run_id": new_run_id(summary)})
    return summary.model_copy(update={"provenance": provenance})


def new_run_id(summary: LoadSummary) -> str:
    """A random id; with ``SOURCE_DATE_EPOCH`` one derived from what the run was.

    Derived (reproducible builds): from the time, the input's SHA-256, the version and
    the methods with their data files, so the same run gives the same bytes.
    """
    if os.environ.get(SOURCE_DATE_EPOCH):
        prov = summary.provenance
        key = "|".join([prov.created.isoformat(), prov.input.sha256, prov.loadcheck_version,
                        *(f"{m.id}:{m.data_sha256}" for m in summary.methods)])
        return uuid.uuid5(uuid.NAMESPACE_URL, "loadcheck:" + key).hex
    return uuid.uuid4().hex


def reader_options(args: argparse.Namespace) -> dict[str, object]:
    """Options handed to the reader (e.g. a workbook layout file)."""
    options: dict[str, object] = {}
    if getattr(args, "layout", None) is not None:
        options["layout"] = args.layout
    return options


TUNE_SEARCHES = {"in-order": ("in order", True), "bisection": ("bisection", True),
                 "monotone": ("bisection", False), "exhaustive": ("exhaustive", True)}
"""``tune --acceleration-search``: `loadcheck.tuning.tune`'s acceleration_search and
prove_minimality."""


def cmd_tune(args: argparse.Namespace) -> int:
    """``loadcheck tune``: the computation is `loadcheck.tuning`."""
    from loadcheck import tuning

    check_output_paths([args.input, args.layout], [args.json, args.pdf])
    if args.target is not None and (problem := tuning.check_target(args.target, "--target")):
        raise UsageError(problem)
    limits = budget.limits_of(args.max_work, args.max_memory)
    registry = registry_for(args)
    loaded = read_and_notice(args.input, registry, reader_options(args))
    # what tune refuses first is refused before the estimate (the same checks it makes)
    tuning._choose_method(loaded, registry, args.method)
    tuning._choose_target(loaded, args.target)
    engine.check_method_options(loaded, registry)
    estimate = tune_estimate(loaded.crane, args.exact_curve)
    if args.dry_run:
        print(estimate.describe(), file=_out(args))
        budget.check(estimate, limits)
        return EXIT_OK
    budget.check(estimate, limits)
    with progress_bar(quiet=args.quiet) as progress, budget.enforced(limits):
        search, prove = TUNE_SEARCHES[args.acceleration_search]
        result = tuning.tune(loaded, registry, args.method, args.target, progress=progress,
                             acceleration_search=search, prove_minimality=prove,
                             exact_curve=args.exact_curve)
    outputs = []
    if args.json:
        outputs.append(Output(args.json, lambda handle: handle.write(result.to_json_bytes()),
                              "JSON"))
    if args.pdf:
        from loadcheck.report.tuning import tuning_pdf_bytes

        def pdf(handle: BinaryIO) -> None:
            data, pdf.pages = tuning_pdf_bytes(result)  # type: ignore[attr-defined]
            handle.write(data)

        outputs.append(Output(args.pdf, pdf, "PDF"))
    _publish(outputs, args)
    print("\n".join(tuning.summary_lines(result)), file=_out(args))
    return tuning.exit_code(result)


def tune_estimate(crane: CraneDefinition, exact_curve: bool = False) -> budget.Estimate:
    """`budget.estimate_tune` with the grids `loadcheck.tuning` will search."""
    from loadcheck import tuning

    jerk_times = sum(len(tuning.jerk_time_grid(d)) for d in crane.drives)
    candidates = 0
    for drive in crane.drives:
        span = budget.TUNE_SEARCH_SPAN * drive.acceleration_time_s
        candidates += sum(len(tuning.jerk_time_grid(tuning.drive_variant(
            drive, 0.0, drive.speed_rad_s / t_a)))
            for t_a in tuning.acceleration_time_grid(drive) if t_a <= span)
    return budget.estimate_tune(crane, jerk_times, candidates, exact_curve)


def cmd_validate(args: argparse.Namespace) -> int:
    limits = budget.limits_of(args.max_work, args.max_memory)
    registry = registry_for(args)
    loaded = read_and_notice(args.input, registry, reader_options(args))
    engine.check_method_options(loaded, registry)
    selected = engine.select_methods(registry, args.method)
    crane = loaded.crane
    print(terminal_text(
        f"{args.input}: valid, read by {loaded.reader}: {crane.crane.manufacturer} "
        f"{crane.crane.model}, {len(crane.masses.items)} mass items, "
        f"{len(crane.drives)} drives, {len(crane.configurations)} configurations"
        + (f", {len(configurations_of(crane)) - len(crane.configurations)} more from the "
           "working range" if crane.working_range is not None else "")))
    estimate = budget.estimate(crane, [r.descriptor.id for r in selected],
                               searching=engine.searching_methods(selected))
    print(estimate.describe())
    budget.check(estimate, limits)
    return EXIT_OK


def cmd_template(args: argparse.Namespace) -> int:
    from loadcheck.readers.template_writer import write_template

    if args.out.suffix.lower() not in {".xlsx", ".xlsm"}:
        raise UsageError(f"{args.out}: a workbook template is written as .xlsx")
    if args.layout is not None and args.source is None:
        raise UsageError("--layout is the layout of the workbook given with --from; give "
                         "--from WORKBOOK too")
    check_output_paths([args.source, args.layout], [args.out])
    if args.out.exists() and not args.force:
        raise UsageError(f"{args.out} exists and may be a filled workbook: it is not "
                         "overwritten; choose another name, or add --force to replace it")
    crane = None
    if args.source is not None or args.example:
        source = args.source if args.source is not None else example_json_path()
        options = {"layout": args.layout} if args.layout is not None else {}
        loaded = read_and_notice(source, registry_for(args), options)
        crane = loaded.crane
    write_template(args.out, crane)
    print(f"wrote {args.out}")
    return EXIT_OK


def output_list(args: argparse.Namespace, summary: LoadSummary,
                registry: PluginRegistry) -> list[Output]:
    """Every output the options ask for, as (target, producer), published together."""
    outputs: list[Output] = []
    if getattr(args, "json", None):
        outputs.append(Output(args.json, lambda handle: handle.write(
            summary_json_bytes(summary)), "JSON"))
    if getattr(args, "csv", None):
        files = exports.csv_files(summary)
        for name, data in files.items():
            outputs.append(Output(args.csv / name, lambda handle, data=data: handle.write(data),
                                  "CSV", follow_symlink=False))
        manifest = exports.manifest_bytes(summary, files)
        outputs.append(Output(args.csv / exports.MANIFEST_NAME,
                              lambda handle: handle.write(manifest), "manifest",
                              follow_symlink=False))
    if getattr(args, "xlsx", None):
        workbook = exports.xlsx_bytes(summary)
        outputs.append(Output(args.xlsx, lambda handle: handle.write(workbook), "XLSX"))
        if str(args.xlsx) != STDOUT:
            manifest_xlsx = exports.manifest_bytes(summary, {Path(args.xlsx).name: workbook})
            outputs.append(Output(xlsx_manifest_path(args.xlsx),
                                  lambda handle: handle.write(manifest_xlsx), "manifest",
                                  follow_symlink=False))
    pdf = getattr(args, "pdf", None)
    if pdf:
        from loadcheck import report  # reportlab loads only when a PDF is asked for

        options = report.ReportOptions(reference_method=getattr(args, "reference_method", None),
                                       appendix=getattr(args, "appendix", None) or False)
        report.check_options(options, summary)
        outputs.append(Output(pdf, pdf_producer(summary, registry, options), "PDF"))
    return outputs


def xlsx_manifest_path(xlsx: Path) -> Path:
    """``results.xlsx`` → ``results.manifest.json`` beside it."""
    return Path(xlsx).with_name(f"{Path(xlsx).stem}.{exports.MANIFEST_NAME}")


def earlier_exports(args: argparse.Namespace, outputs: Sequence[Output]) -> list[Path]:
    """CSV files of an earlier run in the ``--csv`` folder (its manifest names them) that
    this run does not write again: removed with the new set in place, as one set."""
    folder = getattr(args, "csv", None)
    if not folder:
        return []
    written = {Path(o.target).name for o in outputs if not o.to_stdout
               and Path(o.target).parent == Path(folder)}
    return [Path(folder) / name for name in exports.previous_export_files(Path(folder))
            if name not in written]


def pdf_producer(summary: LoadSummary, registry: PluginRegistry,
                 options: ReportOptions) -> Callable[[BinaryIO], None]:
    """Lays out the report into a file object; a layout failure is an output error."""
    def produce(handle: BinaryIO) -> None:
        from loadcheck import report

        figures, problems = report.collect_figures(registry, summary)
        try:
            produce.pages = report.build_report(  # type: ignore[attr-defined]
                summary, handle, figures, problems, options)
        except (LoadcheckError, OSError):
            raise
        except Exception as exc:  # a report that cannot be laid out is reported
            raise OutputError(f"the PDF report could not be written: "
                              f"{type(exc).__name__}: {exc}") from exc

    produce.pages = 0  # type: ignore[attr-defined]
    return produce


def write_outputs(args: argparse.Namespace, summary: LoadSummary,
                  registry: PluginRegistry) -> None:
    """Produce every output, then publish them all; say what was written."""
    outputs = output_list(args, summary, registry)
    _publish(outputs, args, remove=earlier_exports(args, outputs))


def _publish(outputs: list[Output], args: argparse.Namespace,
             remove: Sequence[Path] = ()) -> None:
    _phase.outputs = True
    try:
        publish(outputs, before_rename=_timer.stop, remove=remove, stdout=_phase.stdout)
    except BrokenPipeError:  # standard output closed by its reader: ends quietly
        raise
    except OSError as exc:
        raise OutputError(f"{exc.filename or 'output'}: cannot be written: "
                          f"{exc.strerror or exc}") from None
    finally:
        _phase.outputs = False
    out = _out(args)
    for output in outputs:
        if output.to_stdout:
            continue
        pages = getattr(output.produce, "pages", None)
        extra = f" ({pages} pages)" if pages else ""
        print(terminal_text(f"wrote {output.target}{extra}"), file=out)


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


def print_summary(summary: LoadSummary, file: TextIO | None = None) -> None:
    def print(text: str) -> None:
        builtins_print(terminal_text(text), file=file or sys.stdout)

    from loadcheck.findings import finding_lines

    outcome = summary.proof_outcome
    for line in finding_lines(summary):
        builtins_print(terminal_text(f"loadcheck: finding: {line}"), file=sys.stderr)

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
                     and any(v.status[i] == "fail" for v in results.verdicts
                             if v.kind == "strength"))
        invalid = sum(1 for i in range(n) if results.status[i] == "ok"
                      and any(v.status[i] == "fail" for v in results.verdicts
                              if v.kind == "validity"))
        line = f"  {results.method:<18} {', '.join(parts) or '-'}; checks failed in " \
               f"{failed}/{n} cases"
        if invalid:
            line += f"; drive torque above its limit in {invalid} cases (validity)"
        errors = results.status.count("error")
        if errors:
            line += f"; {errors} cases errored"
        not_applicable = results.status.count("not_applicable")
        if not_applicable:
            reason = next(r for r, s in zip(results.reason, results.status, strict=True)
                          if s == "not_applicable")
            line += f"; does not apply to {not_applicable} cases ({reason})"
        print(line)
    proof = summary.crane.design.proof_method
    print({"comparison": "comparison: no binding method (design.proof_method), no verdict"
           if proof is None or summary.binding_results is not None
           else f"comparison: the binding method {proof} did not run, no verdict",
           "holds": f"proof under {proof}: holds",
           "fails": f"proof under {proof}: fails",
           "invalid": f"proof under {proof}: holds in strength, but a governing case is "
                      "invalid (the drive cannot impose its motion)"}[outcome])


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
        print(terminal_text("  ".join(cell.ljust(w)
                                      for cell, w in zip(row, widths, strict=True)).rstrip()))


def cmd_schema(args: argparse.Namespace) -> int:
    model = LoadSummary if args.summary else CraneDefinition
    print(json.dumps(model.model_json_schema(), indent=2, ensure_ascii=False))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
