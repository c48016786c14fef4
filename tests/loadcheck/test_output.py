"""Atomic outputs: a failure leaves the target untouched and no temporary file behind."""

from __future__ import annotations

import pytest

from loadcheck.errors import OutputError
from loadcheck.output import write_bytes_atomic, write_with_atomic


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
