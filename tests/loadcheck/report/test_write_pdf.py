"""Writing the PDF: byte-identical for the same input and version, atomic, refusals."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from loadcheck.errors import OutputError, UsageError
from loadcheck.report import ReportOptions, write_pdf
from loadcheck.report import document as report_document

FAKE_ID = "acme-sway:2031"

RENDER_FROM_JSON = """
import sys
from pathlib import Path
from loadcheck.report import write_pdf
from loadcheck.results import LoadSummary
summary = LoadSummary.model_validate_json(Path(sys.argv[1]).read_text(encoding="utf-8"))
write_pdf(Path(sys.argv[2]), summary)
"""


def test_same_summary_gives_the_same_bytes(make_summary, registry, tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    summary = make_summary()
    first, second = tmp_path / "a.pdf", tmp_path / "b.pdf"
    write_pdf(first, summary, registry)
    write_pdf(second, summary, registry)
    assert first.read_bytes() == second.read_bytes()
    assert first.read_bytes().startswith(b"%PDF-")


def test_same_bytes_in_another_process_with_another_hash_seed(make_summary, tmp_path,
                                                              monkeypatch):
    """Nothing depends on set order, object ids or the clock."""
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    summary = make_summary()
    source = tmp_path / "summary.json"
    source.write_text(summary.model_dump_json(), encoding="utf-8")
    here = tmp_path / "here.pdf"
    write_pdf(here, summary)
    outputs = []
    for seed in ("1", "12345"):
        target = tmp_path / f"seed-{seed}.pdf"
        env = {**os.environ, "PYTHONHASHSEED": seed}
        env.pop("SOURCE_DATE_EPOCH", None)
        subprocess.run([sys.executable, "-c", RENDER_FROM_JSON, str(source), str(target)],
                       check=True, env=env)
        outputs.append(target.read_bytes())
    assert outputs[0] == outputs[1] == here.read_bytes()


def test_a_failure_mid_way_leaves_no_file(make_summary, registry, tmp_path, monkeypatch):
    summary = make_summary()
    target = tmp_path / "out" / "summary.pdf"

    def broken(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(report_document, "comparison_section", broken)
    with pytest.raises(OutputError, match="disk on fire"):
        write_pdf(target, summary, registry)
    assert not target.exists()
    assert list(target.parent.iterdir()) == []  # no temporary file left either


def test_a_failure_leaves_an_existing_report_untouched(make_summary, registry, tmp_path,
                                                       monkeypatch):
    summary = make_summary()
    target = tmp_path / "summary.pdf"
    write_pdf(target, summary, registry)
    before = target.read_bytes()

    def broken_build(self, *args, **kwargs):
        # fail while reportlab is already writing pages
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(report_document.ProofDocument, "build", broken_build)
    with pytest.raises(OutputError, match="No space left on device"):
        write_pdf(target, summary, registry)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["crane.json", "summary.pdf"]


def test_a_target_that_cannot_be_written_is_an_output_error(make_summary, tmp_path):
    summary = make_summary(configurations=1)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder", encoding="utf-8")
    with pytest.raises(OutputError, match="cannot be written"):
        write_pdf(blocker / "summary.pdf", summary)


def test_an_unknown_reference_method_is_refused_before_writing(make_summary, tmp_path):
    summary = make_summary(configurations=1)
    target = tmp_path / "summary.pdf"
    with pytest.raises(UsageError, match="not among the methods of this run"):
        write_pdf(target, summary, options=ReportOptions(reference_method="nope:0"))
    assert not target.exists()


def test_write_pdf_returns_the_page_count(make_summary, registry, tmp_path):
    from pypdf import PdfReader

    target: Path = tmp_path / "summary.pdf"
    pages = write_pdf(target, make_summary(configurations=1), registry)
    assert pages == len(PdfReader(target).pages)
