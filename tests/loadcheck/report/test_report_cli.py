"""The PDF from the command line: ``run --pdf``, ``demo``, ``--reference-method``."""

from __future__ import annotations

import json

from pypdf import PdfReader

from loadcheck import cli


def test_run_writes_the_pdf(two_mass_data, write_json, tmp_path, capsys):
    source = write_json(two_mass_data)
    target = tmp_path / "out" / "summary.pdf"
    code = cli.main(["run", str(source), "--pdf", str(target)])
    assert code in (cli.EXIT_OK, cli.EXIT_VERDICT_FAILED)
    reader = PdfReader(target)
    assert f"wrote {target} ({len(reader.pages)} pages)" in capsys.readouterr().out
    first = reader.pages[0].extract_text()
    assert "Hand Check" in first and f"page 1 of {len(reader.pages)}" in first


def test_demo_writes_the_pdf_beside_the_json(tmp_path, capsys):
    out = tmp_path / "demo"
    assert cli.main(["demo", "--out", str(out), "--method", "iso8686-3:2018"]) == cli.EXIT_OK
    jsons = list(out.glob("*.loadcheck.json"))
    pdfs = list(out.glob("*.loadcheck.pdf"))
    assert len(jsons) == 1 and len(pdfs) == 1
    assert jsons[0].name.removesuffix(".json") == pdfs[0].name.removesuffix(".pdf")
    summary = json.loads(jsons[0].read_text(encoding="utf-8"))
    text = " ".join(page.extract_text() for page in PdfReader(pdfs[0]).pages)
    assert summary["crane"]["crane"]["model"] in text
    assert summary["provenance"]["input"]["sha256"] in text


def test_an_unknown_reference_method_writes_nothing(two_mass_data, write_json, tmp_path,
                                                    capsys):
    source = write_json(two_mass_data)
    pdf, summary_json = tmp_path / "s.pdf", tmp_path / "s.json"
    code = cli.main(["run", str(source), "--pdf", str(pdf), "--json", str(summary_json),
                     "--reference-method", "nope:1"])
    assert code == cli.EXIT_BAD_INPUT
    assert "'nope:1' is not among the methods of this run" in capsys.readouterr().err
    assert not pdf.exists() and not summary_json.exists()


def test_an_unwritable_pdf_is_exit_code_5(two_mass_data, write_json, tmp_path, capsys):
    source = write_json(two_mass_data)
    blocker = tmp_path / "a file"
    blocker.write_text("", encoding="utf-8")
    code = cli.main(["run", str(source), "--pdf", str(blocker / "s.pdf")])
    assert code == cli.EXIT_OUTPUT_ERROR
    assert "cannot be written" in capsys.readouterr().err


def test_run_with_appendix_adds_every_case(two_mass_data, write_json, tmp_path):
    source = write_json(two_mass_data)
    concise, full = tmp_path / "concise.pdf", tmp_path / "full.pdf"
    cli.main(["run", str(source), "--pdf", str(concise)])
    cli.main(["run", str(source), "--pdf", str(full), "--appendix"])
    concise_text = " ".join(p.extract_text() for p in PdfReader(concise).pages)
    full_text = " ".join(p.extract_text() for p in PdfReader(full).pages)
    assert "Appendix: every case" not in concise_text
    assert "Appendix: every case" in full_text
    assert len(PdfReader(full).pages) > len(PdfReader(concise).pages)
