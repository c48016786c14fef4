"""Progress on stderr only where someone watches it."""

from __future__ import annotations

import io

from loadcheck import progress


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_nothing_when_stderr_is_not_a_terminal(monkeypatch):
    monkeypatch.setattr("sys.stderr", io.StringIO())
    with progress.progress_bar() as update:
        assert update is None


def test_nothing_when_quiet(monkeypatch):
    monkeypatch.setattr("sys.stderr", _Terminal())
    with progress.progress_bar(quiet=True) as update:
        assert update is None


def test_a_bar_on_a_terminal_once_the_run_is_slow(monkeypatch):
    terminal = _Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    monkeypatch.setattr(progress, "DELAY_S", 0.0)
    with progress.progress_bar() as update:
        assert update is not None
        update(500, 1000)
        update(1000, 1000)
    assert "loadcheck" in terminal.getvalue() and "/1000" in terminal.getvalue()
