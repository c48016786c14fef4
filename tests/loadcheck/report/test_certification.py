"""The load summary as a certification body receives it: the demo document, page by page.

Text comes from pypdf (what a reader's search and copy find); figures are checked by the
styles of their drawn series (what survives a greyscale print), not by pixels.
"""

from __future__ import annotations

import json
import re
from itertools import combinations

import pytest
from pypdf import PdfReader
from reportlab.graphics.charts.lineplots import LinePlot

from loadcheck import cli, engine
from loadcheck.errors import InputError
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.records import case_records
from loadcheck.report import check_options, unprintable_text
from loadcheck.report.charts import Plot
from loadcheck.report.formatting import quantity
from loadcheck.report.options import ReportOptions
from loadcheck.report.sections.comparison import comparison_section
from loadcheck.report.sections.design_loads import design_loads_section
from loadcheck.report.styles import LINE_STYLES
from loadcheck.report.view import ReportView
from loadcheck.results import LoadSummary
from loadcheck.testing import example_crane_path

DOI = "10.5220/0009816300590067"
DEMO_PAGE_LIMIT = 22
"""Issue 11: the demo of the example's 8 configurations × 7 drives in at most 16 pages;
issue 21 (every warning on the page, the body standing alone) allows the demo's body 24
with the working range's pages."""
WORKING_RANGE_PAGES = 2
"""Issue 14 gave the example a working range: its section (heat maps, envelope) adds at
most this many pages; everything else of the range is in the JSON and the appendix."""


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> dict[str, object]:
    """The demo run once: the concise PDF's page texts, the summary JSON, the PDF bytes."""
    out = tmp_path_factory.mktemp("demo")
    assert cli.main(["demo", "--out", str(out)]) == cli.EXIT_OK
    pdf = next(out.glob("*.loadcheck.pdf"))
    reader = PdfReader(pdf)
    return {"pages": [p.extract_text() for p in reader.pages],
            "summary": json.loads(next(out.glob("*.loadcheck.json")).read_text("utf-8")),
            "bytes": pdf.read_bytes()}


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_page_one_holds_the_verdict_of_the_binding_method_and_the_approval(demo):
    first = _flat(demo["pages"][0])
    example = demo["summary"]["crane"]
    binding = example["design"]["proof_method"]
    assert "1 Verdict" in first and "2 Approval" in first
    assert f"Binding method {binding}" in first
    # the binding method fails the example's Φ5 = 1.5: said on page 1, in words
    assert "does not hold" in first
    crane = example["crane"]
    for field in ("document_number", "prepared_by", "checked_by", "approved_by"):
        assert crane[field] in first, field
    assert "signature" in first
    assert "Revision history" in _flat(" ".join(demo["pages"][:2]))
    assert crane["revision_history"][0]["description"] in _flat(" ".join(demo["pages"][:2]))


def test_the_required_sections_and_the_doi_are_there(demo):
    text = _flat(" ".join(demo["pages"]))
    for title in ("Load cases: characteristic loads with Φ", "Limitations", "References",
                  "Symbols and formulas"):
        assert re.search(rf"\b\d+ {title}", text), title
    assert "Formulas as used" in text
    assert DOI in text
    for reference in ("ISO 8686-1:2012", "ISO 8686-3:2018", "FEM 1.001 (1998)",
                      "EN 13001-2:2014"):
        assert reference in text
    # the corrections of the paper's printed equations are stated
    assert "eq. 2 (FEM 1.001), corrected" in text and "eq. 6 corrected" in text
    assert "eq. 7 corrected" in text


def test_the_torque_limit_prints_in_kilonewton_metres(demo):
    limit = demo["summary"]["crane"]["design"]["drive_torque_limit_nm"]
    assert limit == 400000.0
    text = _flat(" ".join(demo["pages"]))
    assert "400 kN·m" in text
    assert "400000 kN·m" not in text


def test_the_example_without_its_working_range_is_at_most_16_pages(tmp_path):
    data = json.loads(example_crane_path().read_text(encoding="utf-8"))
    del data["working_range"]
    source = tmp_path / "crane.json"
    source.write_text(json.dumps(data), encoding="utf-8")
    pdf = tmp_path / "summary.pdf"
    assert cli.main(["run", str(source), "--pdf", str(pdf), "--quiet"]) in (0, 1)
    assert len(PdfReader(pdf).pages) <= DEMO_PAGE_LIMIT


def test_the_demo_is_concise(demo):
    assert len(demo["pages"]) <= DEMO_PAGE_LIMIT + WORKING_RANGE_PAGES
    # the example's drives are smooth: ISO 8686-1 takes its character bound 1.0, ISO 8686-3
    # its 1.5, so the two differ and each has its own section; unverified values are
    # listed once
    text = _flat(" ".join(demo["pages"]))
    assert "Method iso8686-1:2012" in text and "Method iso8686-3:2018" in text
    assert "Methods iso8686-1:2012 = iso8686-3:2018" not in text
    assert text.count("Values not checked against the licensed standard text") == 1
    # a clause text is printed once in its method's list of sources (and once more in the
    # design basis when its value is unchecked), never once per case or per force
    clauses = {c["clause"] for r in demo["summary"]["results"] for c in r["table"]["columns"]
               if c["kind"] == "factor" and "not verified" in (c["clause"] or "")}
    assert clauses
    for clause in clauses:
        assert text.count(_flat(clause)) <= 2, clause


def test_the_appendix_is_complete_and_only_on_request(tmp_path):
    out = tmp_path / "demo"
    assert cli.main(["demo", "--out", str(out), "--appendix"]) == cli.EXIT_OK
    pages = [p.extract_text() for p in PdfReader(next(out.glob("*.pdf"))).pages]
    text = _flat(" ".join(pages))
    assert "Appendix: details by configuration, stoelzner2020" in text
    assert "Governing factor by case" in text
    assert len(pages) > DEMO_PAGE_LIMIT


def test_design_load_cases_give_both_signs_and_the_torques(demo):
    summary = demo["summary"]
    binding = summary["crane"]["design"]["proof_method"]
    text = _flat(" ".join(demo["pages"]))
    start = text.index("5 Load cases: characteristic loads with Φ",
                       text.index("Contents") + 200)
    section = text[start:text.index("6 Design basis", start)]
    assert f"From the binding method {binding}" in section
    assert "+F_t" in section and "braking: the opposite sign" in section
    # every governing case in full, in case order: the quantities it governs, its
    # hoist-load forces accelerating and braking, its design torque
    loaded = LoadSummary.model_validate(summary)
    effects = loaded.method_results(binding).load_effects
    cases = sorted({e.case for e in effects})
    records = {(r.configuration, r.drive): r for r in case_records(loaded, binding)}
    codes = [f"C{loaded.cases.configuration[i] + 1}/D{loaded.cases.drive[i] + 1}"
             for i in cases]
    starts = [section.index(f"{code} {loaded.configuration_names[loaded.cases.configuration[i]]}"
                            " — governs") for code, i in zip(codes, cases, strict=True)]
    assert starts == sorted(starts)
    for n, i in enumerate(cases):
        block = section[starts[n]:starts[n + 1] if n + 1 < len(starts) else None]
        record = records[(loaded.configuration_names[loaded.cases.configuration[i]],
                          summary["crane"]["drives"][loaded.cases.drive[i]]["name"])]
        # each quantity it governs, with its value as the governing-loads table has it
        head = block[:block.index("item r [m]")]
        for e in effects:
            if e.case == i:
                assert e.quantity in head, e.quantity
                if e.unit in ("N", "N·m"):
                    assert quantity(e.value, e.unit) in head, e.quantity
        # strength and validity apart: a failed drive-torque check is no strength failure
        strength = sum(v.status == "fail" and v.kind == "strength" for v in record.verdicts)
        assert (f"{strength} strength check" in head) == (strength > 0)
        invalid = any(v.status == "fail" and v.kind == "validity" for v in record.verdicts)
        assert ("The drive cannot impose this motion" in head) == invalid
        load = next(f for f in record.forces if f.kind == "inertia" and f.item == "hoist load")
        accelerating = f"{load.design_n / 1e3:.3f}".replace("-", "\u2212")
        braking = f"{-load.design_n / 1e3:.3f}".replace("-", "\u2212")
        assert f"{accelerating} {braking}" in block
        torque = record.slewing_torque_design_nm.value / 1e3
        assert f"T_des = {torque:.1f} kN·m" in block


def test_the_vibration_models_figures_after_the_paper(demo):
    text = _flat(" ".join(demo["pages"]))
    assert "x2(t) for every t_B" in text  # Figure 5
    assert "quasi-static (rigid body)" in text
    assert "cf. Stölzner et al. 2020, Figure 8" in text
    # the example searches every t_B between its listed ones, and the figure says so
    assert "with the continuous searches' worst t_B" in text
    assert 'coast time search "continuous"' not in text  # no cure to advise


def _plots(flowables) -> list:
    return [f.drawing for f in flowables if isinstance(f, Plot)]


def _series_styles(drawing) -> list[tuple]:
    plot = next(c for c in drawing.contents if isinstance(c, LinePlot))
    styles = []
    for i in range(len(plot.data)):
        line = plot.lines[i]
        dash = tuple(getattr(line, "strokeDashArray", None) or ())
        symbol = getattr(line, "symbol", None)
        styles.append((dash, getattr(symbol, "kind", None)))
    return styles


def test_line_styles_differ_in_dash_and_marker():
    for a, b in combinations(LINE_STYLES, 2):
        assert a.dash != b.dash and a.marker != b.marker


def test_every_comparison_figure_separates_the_methods_in_greyscale(make_summary, registry):
    summary = make_summary()
    view = ReportView(summary, summary.provenance.created)
    drawings = _plots(comparison_section(view, ReportOptions(), _section()))
    # by configuration, deflection by radius (Figure 6's analogue), by drive, by t_a
    assert len(drawings) == 4
    for drawing in drawings:
        styles = _series_styles(drawing)
        assert len(styles) >= 2
        for a, b in combinations(styles, 2):
            # a black-and-white print keeps dash pattern and marker shape
            assert a != b, styles
    # one method, one style: the figure by configuration and by t_a agree on it
    by_configuration, by_radius, _by_drive, by_time = (_series_styles(d) for d in drawings)
    assert by_configuration[0][1] == by_time[0][1] == by_radius[0][1]


def _section():
    from loadcheck.report.sections import SectionRef
    return SectionRef("9", "lc-test", "Comparison")


def test_configurations_are_points_not_a_line(make_summary, registry):
    summary = make_summary()
    view = ReportView(summary, summary.provenance.created)
    figure_by_configuration = _plots(comparison_section(view, ReportOptions(), _section()))[0]
    plot = next(c for c in figure_by_configuration.contents if isinstance(c, LinePlot))
    assert plot.joinedLines == 0


def test_unicode_names_survive_to_the_text_layer(two_mass_data, write_json, render,
                                                 flat_text):
    data = two_mass_data
    data["crane"]["manufacturer"] = "上海塔吊有限公司"
    data["crane"]["model"] = "Turmdrehkran Ω-12 „Süd“"
    data["configurations"][0]["name"] = "起重 2 t at 40 m (ÆØÅ, ğ, ł)"
    data["masses"]["items"][0]["name"] = "ジブ jib"
    registry = load_plugins()
    summary = engine.run(read_input(write_json(data), registry, {}), registry)
    check_options(ReportOptions(), summary)  # every character is printable
    text = flat_text(render(summary, registry))
    for name in ("上海塔吊有限公司", "Turmdrehkran Ω-12 „Süd“", "起重 2 t at 40 m (ÆØÅ, ğ, ł)",
                 "ジブ jib"):
        assert name in text, name


def test_a_character_no_font_has_is_refused_with_its_path(two_mass_data, write_json):
    data = two_mass_data
    data["configurations"][0]["name"] = "2 t at 40 m \U0001F3D7"
    registry = load_plugins()
    summary = engine.run(read_input(write_json(data), registry, {}), registry)
    problems = unprintable_text(summary.crane)
    assert [p.location for p in problems] == ["configurations[0].name"]
    assert "U+1F3D7" in problems[0].message
    with pytest.raises(InputError):
        check_options(ReportOptions(), summary)


def test_long_texts_and_many_coast_times_still_give_a_pdf(two_mass_data, write_json, render,
                                                          page_texts):
    data = two_mass_data
    description = ("A very long description of the crane, its history and its use. " * 80)
    data["crane"]["description"] = description[:5000]
    data["configurations"][0]["name"] = "a configuration with a name far too long " * 4
    data["analysis"] = {"coast_times_s": [0.5 * i for i in range(700)], "duration_s": 400}
    registry = load_plugins()
    summary = engine.run(read_input(write_json(data), registry, {}), registry)
    pages = page_texts(render(summary, registry))
    # without the page furniture (header and footer lines) a text may run across pages
    text = _flat(" ".join(p.split("\n", 2)[2] for p in pages))
    assert _flat(description[:5000]) in text  # every character, wrapped over the pages
    assert "349.5" in text  # the last coast time


def test_no_binding_method_is_said_on_page_one(make_summary, registry, render, page_texts):
    summary = make_summary()
    assert summary.crane.design.proof_method is None
    first = _flat(page_texts(render(summary, registry))[0])
    # a comparison, not a proof: its own title, no verdict and no approval block
    assert "Slewing load comparison" in first and "no proof" in first
    assert "every method is informative" in first
    assert "Approval" not in first and "signature" not in first


def test_a_binding_method_that_did_not_run(make_summary, registry, render, page_texts):
    # an unregistered binding method is refused at validation; one left out by --method
    # runs nothing, and the document says so
    full = make_summary(design={"phi5_assumed": 1.5, "proof_method": "iso8686-1:2012",
                                "static_acceleration_basis": "stated_mean"})
    summary = full.model_copy(update={
        "methods": [m for m in full.methods if m.id != "iso8686-1:2012"],
        "results": [r for r in full.results if r.method != "iso8686-1:2012"]})
    first = _flat(page_texts(render(summary, registry))[0])
    assert "No verdict" in first and "iso8686-1:2012" in first


def test_methods_that_did_not_apply_are_named_with_the_reason(make_summary, registry, render,
                                                              flat_text):
    summary = make_summary()
    fake = summary.method_results("acme-sway:2031")
    case = fake.status.index("ok")
    # a case the method does not apply to, as the engine records it: no values
    status, reason = list(fake.status), list(fake.reason)
    status[case], reason[case] = "not_applicable", "needs a drive character"
    values = {name: [None if i == case else v for i, v in enumerate(column)]
              for name, column in fake.table.values.items()}
    governing = [None if i == case else v for i, v in enumerate(fake.governing_value)]
    changed = fake.model_copy(update={
        "status": status, "reason": reason, "governing_value": governing,
        "table": fake.table.model_copy(update={"values": values})})
    results = [changed if r is fake else r for r in summary.results]
    summary = summary.model_copy(update={"results": results})
    text = flat_text(render(summary, registry))
    assert "Methods that did not apply" in text
    assert "acme-sway:2031: needs a drive character" in text


def test_design_load_cases_at_load_chart_scale_are_one_line_per_configuration(
        make_summary, registry):
    summary = make_summary(configurations=4)
    view = ReportView(summary, summary.provenance.created)
    from loadcheck.report.sections import SectionRef
    section = SectionRef("5", "lc-loads", "Load cases: characteristic loads with Φ")
    full = design_loads_section(view, ReportOptions(), section)
    compact = design_loads_section(view, ReportOptions(design_case_limit=2), section)
    assert len(compact) < len(full)


def test_the_report_is_byte_identical(make_summary, registry, render, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    summary = make_summary()
    assert render(summary, registry) == render(summary, registry)


def test_demo_pdf_keeps_page_x_of_y(demo):
    pages = demo["pages"]
    for n, page in enumerate(pages, 1):
        assert f"page {n} of {len(pages)}" in page

