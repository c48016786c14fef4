"""Outputs: regular files only, published together; a failure leaves no target changed."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys

import pytest

from loadcheck.errors import OutputError, UsageError
from loadcheck.output import Output, check_targets, publish, write_bytes_atomic, write_with_atomic


def test_writes_and_replaces(tmp_path):
    target = tmp_path / "sub" / "out.json"
    write_bytes_atomic(target, b"first")
    write_bytes_atomic(target, b"second")
    assert target.read_bytes() == b"second"
    assert [p.name for p in target.parent.iterdir()] == ["out.json"]


def test_failure_midway_keeps_the_old_file(tmp_path):
    target = tmp_path / "out.pdf"
    target.write_bytes(b"old")

    def fail(handle):
        handle.write(b"half a report")
        raise RuntimeError("renderer crashed")

    with pytest.raises(RuntimeError):
        write_with_atomic(target, fail)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.pdf"]


def test_unwritable_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_bytes(b"")
    with pytest.raises(OutputError, match="cannot be written"):
        write_bytes_atomic(blocker / "x.json", b"")


# -- issue 13: only regular files, published together, modes, signals -------------------

def _write(data: bytes):
    return lambda handle: handle.write(data)


def test_a_directory_target_is_refused_before_any_work(tmp_path):
    with pytest.raises(UsageError, match="is a folder, not a regular file"):
        check_targets([tmp_path])


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs are POSIX")
def test_a_fifo_target_is_refused(tmp_path):
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    with pytest.raises(UsageError, match="FIFO"):
        check_targets([fifo])


@pytest.fixture
def device_node(tmp_path):
    """A character device like /dev/null, made in tmp_path (so a regression replaces
    only this copy, never the system's /dev/null)."""
    if not hasattr(os, "mknod") or os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    node = tmp_path / "null"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    return node


def test_a_device_target_is_refused_and_left_a_device(device_node):
    with pytest.raises(UsageError, match="is a device"):
        check_targets([device_node])
    with pytest.raises(OutputError, match="is a device"):
        write_bytes_atomic(device_node, b"{}")
    assert stat.S_ISCHR(os.stat(device_node).st_mode)


def test_stdout_once_is_allowed_twice_is_not():
    check_targets(["-", None])
    with pytest.raises(UsageError, match="only one output"):
        check_targets(["-", "-"])


def test_a_symbolic_link_to_a_file_keeps_the_link(tmp_path):
    real = tmp_path / "real.json"
    real.write_bytes(b"old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    write_bytes_atomic(link, b"new")
    assert link.is_symlink() and real.read_bytes() == b"new"


def test_outputs_are_renamed_only_when_all_are_complete(tmp_path):
    first, second = tmp_path / "a.json", tmp_path / "a.pdf"
    first.write_bytes(b"old json")
    second.write_bytes(b"old pdf")

    def crash(handle):
        handle.write(b"half")
        raise RuntimeError("renderer crashed")

    with pytest.raises(RuntimeError):
        publish([Output(first, _write(b"new json")), Output(second, crash)])
    assert first.read_bytes() == b"old json" and second.read_bytes() == b"old pdf"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "a.pdf"]
    publish([Output(first, _write(b"new json")), Output(second, _write(b"new pdf"))])
    assert first.read_bytes() == b"new json" and second.read_bytes() == b"new pdf"


def test_the_time_limit_hook_runs_before_the_first_rename(tmp_path):
    target = tmp_path / "a.json"
    seen = []
    publish([Output(target, _write(b"x"))], before_rename=lambda: seen.append(target.exists()))
    assert seen == [False] and target.exists()


def test_an_existing_file_keeps_its_mode(tmp_path):
    target = tmp_path / "secret.json"
    target.write_bytes(b"old")
    target.chmod(0o600)
    write_bytes_atomic(target, b"new")
    assert stat.S_IMODE(target.stat().st_mode) == 0o600


def test_a_new_file_follows_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        write_bytes_atomic(tmp_path / "new.json", b"x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.json").stat().st_mode) == 0o640


def test_a_full_disk_is_an_output_error_leaving_nothing(tmp_path, monkeypatch):
    import errno

    def no_space(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", no_space)
    with pytest.raises(OutputError, match="No space left on device"):
        write_bytes_atomic(tmp_path / "a.json", b"x")
    assert list(tmp_path.iterdir()) == []


SIGTERM_WHILE_WRITING = """
import os, signal, sys, time
from pathlib import Path
from loadcheck import cli
from loadcheck.output import Output, Terminated, publish

target = Path(sys.argv[1])

def produce(handle):
    handle.write(b"x" * 1_000_000)
    handle.flush()
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(30)

with cli._signals_handled():
    try:
        publish([Output(target.with_suffix(".json"), lambda h: h.write(b"{}")),
                 Output(target, produce)])
    except Terminated:
        sys.exit(Terminated.exit_code)
"""


@pytest.mark.skipif(not hasattr(signal, "SIGTERM"), reason="POSIX signals")
def test_sigterm_while_writing_removes_the_temporary_files(tmp_path):
    target = tmp_path / "out.pdf"
    run = subprocess.run([sys.executable, "-c", SIGTERM_WHILE_WRITING, str(target)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 128 + signal.SIGTERM, run.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="flock is POSIX")
def test_a_run_publishing_into_a_folder_waits_for_the_one_publishing_there(tmp_path):
    import fcntl
    import threading

    first, second = tmp_path / "a.json", tmp_path / "a.pdf"
    first.write_bytes(b"run 1")
    second.write_bytes(b"run 1")
    folder = os.open(tmp_path, os.O_RDONLY)
    fcntl.flock(folder, fcntl.LOCK_EX)  # another run is between its two renames
    done = threading.Event()
    worker = threading.Thread(target=lambda: (publish([Output(first, _write(b"run 2")),
                                                       Output(second, _write(b"run 2"))]),
                                              done.set()))
    worker.start()
    try:
        assert not done.wait(0.5)
        assert first.read_bytes() == second.read_bytes() == b"run 1"
    finally:
        os.close(folder)  # releases the lock
    worker.join(10)
    assert done.is_set() and first.read_bytes() == second.read_bytes() == b"run 2"
