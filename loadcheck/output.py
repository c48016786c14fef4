"""Writing outputs: checked before any work, published together at the end.

Every output of a run is an `Output` — a target and a producer that fills a file
object. `check_targets` refuses, before anything is computed, a target that is not a
regular file or a new name in a folder (a device node such as ``/dev/null``, a FIFO, a
directory); ``-`` means standard output. `publish` then writes every producer into a
temporary file beside its target, and only when all of them are complete renames them
into place, one after the other, while holding a lock on each target folder, so that
two runs publishing into one folder never interleave their files. If anything fails
or the run is interrupted (SIGINT, and SIGTERM, which the CLI turns into `Terminated`), every
temporary file is removed and no target is touched. A replaced file keeps its
permission bits; a new one gets those the umask allows, as any other new file.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from loadcheck.errors import OutputError, UsageError

STDOUT = "-"
"""The target name that means standard output."""

Producer = Callable[[BinaryIO], None]


@dataclass(frozen=True)
class Output:
    """One output of a run: where it goes and what writes it."""

    target: Path | str
    produce: Producer
    label: str = "output"
    """What the file is, for messages (``JSON``, ``PDF``)."""

    @property
    def to_stdout(self) -> bool:
        return str(self.target) == STDOUT


class Terminated(BaseException):
    """SIGTERM arrived: unwind (removing temporary files) and end with 128 + 15."""

    exit_code = 128 + signal.SIGTERM


def check_targets(targets: Sequence[Path | str | None]) -> None:
    """Refuse, before any work, targets that are not regular files (or ``-``).

    A target that exists must be a regular file (a symbolic link to one is followed:
    the file it points to is replaced, the link is kept). A folder that cannot be made
    is found when the file is written (an `OutputError`). Only one target may be ``-``.
    """
    problems: list[str] = []
    stdout_count = 0
    for target in targets:
        if target is None:
            continue
        if str(target) == STDOUT:
            stdout_count += 1
            continue
        path = Path(target)
        try:
            info = path.stat()
        except OSError:  # not there (or its folder is not): found when it is written
            info = None
        if info is not None and not stat.S_ISREG(info.st_mode):
            problems.append(f"{path}: is {_kind(info.st_mode)}, not a regular file; outputs "
                            "are written only to regular files (or '-' for standard "
                            "output)")
            continue
    if stdout_count > 1:
        problems.append("only one output can go to standard output ('-')")
    if problems:
        raise UsageError("; ".join(problems))


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _final_path(target: Path) -> Path:
    """The file a target names: a symbolic link is followed, so the link is kept."""
    return Path(os.path.realpath(target)) if target.is_symlink() else target


def _current_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@dataclass
class _Pending:
    output: Output
    final: Path | None
    temp: Path | None
    data: bytes | None = None


def publish(outputs: Sequence[Output], before_rename: Callable[[], None] | None = None
            ) -> None:
    """Produce every output into a temporary file, then rename them all into place.

    `before_rename` is called once every output is complete and before the first
    rename (the CLI stops its time limit there, so a set is never published half).
    Standard output, if asked for, is written after the files are in place.
    """
    pending: list[_Pending] = []
    try:
        for output in outputs:
            if output.to_stdout:
                buffer = io.BytesIO()
                output.produce(buffer)
                pending.append(_Pending(output, None, None, buffer.getvalue()))
                continue
            final = _final_path(Path(output.target))
            temp = _temporary(final)
            pending.append(_Pending(output, final, temp))
            _fill(temp, output.produce)
        if before_rename is not None:
            before_rename()
        with _signals_deferred(), _folder_locks([p.final.parent for p in pending
                                                  if p.final is not None]):
            for item in pending:
                if item.final is not None and item.temp is not None:
                    _set_mode(item.temp, item.final)
                    try:
                        os.replace(item.temp, item.final)
                    except OSError as exc:
                        raise OutputError(f"{item.output.target}: cannot be written: "
                                          f"{exc.strerror}") from None
                    item.temp = None
    finally:
        for item in pending:
            if item.temp is not None:
                item.temp.unlink(missing_ok=True)
    for item in pending:
        if item.data is not None:
            sys.stdout.flush()
            sys.stdout.buffer.write(item.data)
            sys.stdout.buffer.flush()


def _temporary(final: Path) -> Path:
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp", dir=final.parent)
    except OSError as exc:
        raise OutputError(f"{final}: cannot be written: {exc.strerror}") from None
    os.close(fd)
    return Path(name)


def _fill(temp: Path, produce: Producer) -> None:
    try:
        with open(temp, "wb") as handle:
            produce(handle)
            handle.flush()
            os.fsync(handle.fileno())
    except OSError as exc:
        raise OutputError(f"{temp}: cannot be written: {exc.strerror or exc}") from None


def _set_mode(temp: Path, final: Path) -> None:
    """The replaced file's permission bits, or those the umask gives a new file."""
    try:
        mode = stat.S_IMODE(final.stat().st_mode)
    except FileNotFoundError:
        mode = 0o666 & ~_current_umask()
    os.chmod(temp, mode)


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back while the renames run, so a set is never half moved."""
    block = getattr(signal, "pthread_sigmask", None)
    if block is None:
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = block(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        block(signal.SIG_SETMASK, previous)


@contextlib.contextmanager
def _folder_locks(folders: Sequence[Path]) -> Iterator[None]:
    """Hold an exclusive lock on each folder (sorted, so two runs never deadlock)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: renames are still atomic one by one
        yield
        return
    handles: list[int] = []
    try:
        for folder in sorted({f.resolve() for f in folders}):
            try:
                fd = os.open(folder, os.O_RDONLY)
            except OSError:  # a folder we may write but not read: no lock, still atomic
                continue
            handles.append(fd)
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        for fd in handles:
            os.close(fd)


@contextlib.contextmanager
def atomic_file(target: Path) -> Iterator[BinaryIO]:
    """Open a temporary file next to `target`; rename it into place only on success.

    If the body raises, the temporary file is removed and `target` is untouched.
    """
    buffer = io.BytesIO()
    yield buffer
    write_bytes_atomic(target, buffer.getvalue())


def write_bytes_atomic(target: Path, data: bytes) -> None:
    """Write `data` to `target` atomically (a set of one `Output`)."""
    check_targets_or_output_error([target])
    publish([Output(target, lambda handle: handle.write(data))])


def write_with_atomic(target: Path, write: Callable[[BinaryIO], None]) -> None:
    """Let `write` fill a file object, then move the result to `target` atomically."""
    check_targets_or_output_error([target])
    publish([Output(target, write)])


def check_targets_or_output_error(targets: Sequence[Path | str | None]) -> None:
    """`check_targets`, reported as an output error (for writers called late)."""
    try:
        check_targets(targets)
    except UsageError as exc:
        raise OutputError(str(exc)) from None
