"""The signed document (issue 21): every warning on the page, approval fields for signing,
page headers that tell inputs apart, provenance, figures, page budgets and layout.

Text comes from pypdf; empty space at a page's end is measured on the rendered page
(pdftoppm), where it is available.
"""

from __future__ import annotations

import copy
import io
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from pypdf import PdfReader

from loadcheck import cli, engine
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.report import build_report
from loadcheck.report.document import document_symbols
from loadcheck.report.formatting import number
from loadcheck.report.sections.warnings import (
    LISTED_CASES,
    governing_cases,
    governing_warnings,
    method_groups,
)
from loadcheck.report.view import ReportView, created_time
from loadcheck.results import CaseWarning, LoadSummary


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> dict[str, object]:
    out = tmp_path_factory.mktemp("signed")
    assert cli.main(["demo", "--out", str(out)]) == cli.EXIT_OK
    pdf = next(out.glob("*.loadcheck.pdf"))
    summary = LoadSummary.model_validate_json(next(out.glob("*.loadcheck.json")).read_bytes())
    reader = PdfReader(pdf)
    return {"path": pdf, "reader": reader, "pages": [p.extract_text() for p in reader.pages],
            "summary": summary}


def _text(demo) -> str:
    return _flat(" ".join(demo["pages"]))


# ---- 1. every warning on the page -----------------------------------------------------

def test_every_warning_of_the_console_and_the_json_is_in_the_pdf(demo):
    text = _text(demo)
    summary: LoadSummary = demo["summary"]
    for warning in summary.warnings:
        assert _flat(warning) in text
    view = ReportView(summary, created_time(summary, None))
    with document_symbols(summary):  # the texts with the symbols the document prints
        groups = [g for m in view.methods for g in method_groups(m)]
    assert len(groups) >= 5
    for group in groups:
        assert _flat(group.text)[:80] in text, group.text
    for notice in summary.provenance.input.notices:
        assert _flat(notice) in text


def test_the_inputs_warnings_are_in_the_pdf(make_summary, registry, render, flat_text):
    """A warning on the input (here: listed coast times far apart, searched alone) is on
    the page, in its own words, in the Warnings section."""
    summary = make_summary(analysis={"coast_times_s": [0.0, 20.0],
                                     "coast_time_search": "discrete"})
    assert summary.warnings, "two listed t_B 20 s apart, searched alone, are warned of"
    text = flat_text(render(summary, registry))
    start = text.index("Warnings Every warning of the run")
    section = text[start:text.index("Load cases: characteristic loads", start)]
    for warning in summary.warnings:
        assert _flat(warning) in section


def test_warning_groups_give_the_count_and_at_most_ten_cases(demo):
    text = _text(demo)
    start = text.index("Warnings Every warning of the run")
    section = text[start:text.index("Sensitivity to the natural frequencies", start)]
    summary: LoadSummary = demo["summary"]
    many = max((w for r in summary.results for w in r.warnings), key=lambda w: len(w.cases))
    assert len(many.cases) > LISTED_CASES
    assert f"and {len(many.cases) - LISTED_CASES} more" in section
    for listed in re.findall(r"((?:C\d+/D\d+, ){9,}C\d+/D\d+)", section):
        assert listed.count("/") <= LISTED_CASES


def test_the_warnings_of_the_governing_cases_are_in_the_verdict(demo):
    first = _flat(demo["pages"][0])
    assert "Warnings on the governing cases and the run" in first
    for warning in demo["summary"].warnings:
        statement = warning.partition(": ")[0]  # the verdict gives each statement
        assert _flat(statement) in first


# ---- 5. approval and revision ---------------------------------------------------------

def _approval_block(first_page: str) -> str:
    first = _flat(first_page)
    approval = first[first.index("2 Approval"):]
    return approval[:approval.index("Revision history")] if "Revision history" in \
        approval else approval


def test_the_approval_block_prints_names_but_no_date_and_has_a_signature_field_per_role(demo):
    crane = demo["summary"].crane.crane
    assert not (crane.prepared_date or crane.checked_date or crane.approved_date), (
        "the example gives no approval dates (the document is dated when it is signed)")
    approval = _approval_block(demo["pages"][0])
    for role, name in (("prepared", crane.prepared_by), ("checked", crane.checked_by),
                       ("approved", crane.approved_by)):
        assert f"{role} {name}" in approval
    assert not re.search(r"\d{4}-\d{2}-\d{2}", approval)
    fields = demo["reader"].get_fields()
    assert {name: f.get("/FT") for name, f in fields.items()} == {
        "prepared": "/Sig", "checked": "/Sig", "approved": "/Sig"}
    widgets = [a.get_object() for a in demo["reader"].pages[0].get("/Annots", [])
               if a.get_object().get("/FT") == "/Sig"]
    assert len(widgets) == 3
    assert all(w["/V"] if "/V" in w else True for w in widgets)  # no value: unsigned
    assert not any("/V" in w for w in widgets)


def test_approval_dates_given_in_the_input_are_not_printed(tmp_path):
    """Dates on a fixture (the example's crane with dates, no working range, one method):
    the approval block names the roles, prints none of the dates, and the run warns."""
    data = json.loads((Path(__file__).resolve().parents[3] / "templates" /
                       "example-crane.json").read_text(encoding="utf-8"))
    data.pop("working_range", None)
    dates = {"prepared_date": "2026-11-30", "checked_date": "2026-12-02",
             "approved_date": "2026-12-04"}
    data["crane"].update(dates)
    path = tmp_path / "dated.json"
    path.write_text(json.dumps(data, ensure_ascii=False), encoding="utf-8")
    registry = load_plugins()
    summary = engine.run(read_input(path, registry, {}), registry, ["iso8686-3:2018"])
    assert any("date for prepared, checked, approved" in w for w in summary.warnings)
    out = io.BytesIO()
    build_report(summary, out)
    approval = _approval_block(PdfReader(io.BytesIO(out.getvalue())).pages[0].extract_text())
    assert "approved loadcheck example approver" in approval
    for date in dates.values():
        assert date not in approval


def test_every_page_header_gives_document_number_revision_and_input_hash(demo):
    summary: LoadSummary = demo["summary"]
    crane = summary.crane.crane
    short = summary.provenance.input.sha256[:12]
    for n, page in enumerate(demo["pages"], 1):
        head = _flat(page)[:160]
        assert crane.document_number in head, n
        assert f"rev. {crane.revision}" in head, n
        assert f"input SHA-256 {short}" in head, n


def test_two_inputs_of_one_revision_have_different_headers(tmp_path, example_data):
    registry = load_plugins()
    heads = []
    for k, load in enumerate((12000.0, 11000.0)):
        data = copy.deepcopy(example_data)
        data.pop("working_range", None)
        data["configurations"] = data["configurations"][:1]
        data["configurations"][0]["load_kg"] = load
        path = tmp_path / f"crane{k}.json"
        path.write_text(json.dumps(data), encoding="utf-8")
        summary = engine.run(read_input(path, registry, {}), registry)
        out = io.BytesIO()
        build_report(summary, out)
        heads.append(_flat(PdfReader(io.BytesIO(out.getvalue())).pages[1].extract_text())[:120])
    assert heads[0] != heads[1]
    assert all("rev. A" in h for h in heads)


# ---- 8. only embedded fonts -----------------------------------------------------------

def test_every_font_resource_is_embedded(demo):
    for n, page in enumerate(demo["reader"].pages, 1):
        for name, ref in page["/Resources"]["/Font"].items():
            font = ref.get_object()
            descendants = font.get("/DescendantFonts")
            descriptor = (descendants[0].get_object() if descendants else font).get(
                "/FontDescriptor")
            assert descriptor is not None, (n, name, font.get("/BaseFont"))
            descriptor = descriptor.get_object()
            assert any(k in descriptor for k in ("/FontFile", "/FontFile2", "/FontFile3")), \
                (n, name, font.get("/BaseFont"))


# ---- rendered pages -------------------------------------------------------------------

def _render_pages(pdf: Path, out: Path) -> list[Path]:
    subprocess.run(["pdftoppm", "-r", "40", "-gray", str(pdf), str(out / "p")], check=True)
    return sorted(out.glob("p-*.pgm"))


def empty_fraction_at_end(image: Path, margin_rows: float = 0.075) -> float:
    """The fraction of the body height below the page's last ink (footer excluded)."""
    data = image.read_bytes()
    parts = data.split(maxsplit=4)
    width, height = int(parts[1]), int(parts[2])
    pixels = parts[4][-width * height:]
    top, bottom = int(height * margin_rows), int(height * (1 - margin_rows))
    last = top
    for row in range(top, bottom):
        line = pixels[row * width:(row + 1) * width]
        if min(line) < 200:
            last = row
    return (bottom - last) / (bottom - top)


def assert_no_page_a_quarter_empty(pdf: Path, pages: list[str], folder: Path) -> None:
    """No page but the last more than 25 % empty at its end unless a section starts on
    the next one (measured on the rendered pages)."""
    images = _render_pages(pdf, folder)
    assert len(images) == len(pages)
    heading = re.compile(r"^\s*(\d+|A\d*) [A-Z][a-z]")
    for n, image in enumerate(images[:-1]):
        following = pages[n + 1].split("\n", 2)[-1].lstrip("\n")  # below header, footer
        if not heading.match(following):
            assert empty_fraction_at_end(image) <= 0.25, f"page {n + 1}"


needs_pdftoppm = pytest.mark.skipif(shutil.which("pdftoppm") is None,
                                    reason="needs poppler's pdftoppm")


@needs_pdftoppm
def test_no_page_is_more_than_a_quarter_empty_unless_a_section_starts_next(demo, tmp_path):
    assert_no_page_a_quarter_empty(demo["path"], demo["pages"], tmp_path)


# ---- 4. provenance --------------------------------------------------------------------

def test_lists_read_from_cells_cite_their_range_never_default(demo):
    summary: LoadSummary = demo["summary"]
    locations = summary.provenance.input.locations
    text = _text(demo)
    lists = {}
    for path in locations:
        match = re.fullmatch(r"(.+)\[(\d+)\]", path)
        if match and "." not in path[match.end(1):]:
            lists.setdefault(match.group(1), []).append(int(match.group(2)))
    assert {"analysis.coast_times_s", "working_range.radii_m",
            "working_range.rope_lengths_m", "working_range.load_fractions"} <= set(lists)
    for field, indices in lists.items():
        first, last = locations[f"{field}[0]"], locations[f"{field}[{max(indices)}]"]
        cell = last.rsplit("!", 1)[1]
        assert f"{first}:{cell}" in text, field


def test_the_basis_gives_every_standards_data_files_sha256_and_dated_references(demo):
    text = _text(demo)
    summary: LoadSummary = demo["summary"]
    files = [m for m in summary.methods if m.data_file]
    assert files
    for method in files:
        assert method.data_sha256 in text
        assert Path(method.data_file).name in text
    references = text[text.index("References ref. document"):]
    references = references[:references.index("Symbols and formulas")]
    for entry in re.split(r"\[\d\]", references)[1:]:
        assert re.search(r"\b(19|20)\d\d\b", entry), entry


# ---- 9. verification record -----------------------------------------------------------

VERIFIED = """
method_id = "iso8686-3v:2018"
kind = "rigid_body"
standard = "ISO 8686-3"
edition = "2018"
year = 2018
title = "Tower cranes, checked copy"
source_document = "ISO 8686-3:2018"

[verification]
by = "A. Checker, Certification Body"
on = "2026-11-30"
against = "ISO 8686-3:2018, licensed copy no. 12345"

[clauses]
inertia = "ISO 8686-3:2018, Φ5 on slewing inertia"
centrifugal = "ISO 8686-3:2018, centrifugal forces"
load_position = "ISO 8686-1:2012, load position"

[factors.phi5_inertia]
value = 1.5
clause = "ISO 8686-3:2018, Φ5"
description = "Φ5 on the rigid-body inertia forces of slewing"
source = "licensed text"
checked_against_licensed_text = true

[factors.phi5_centrifugal]
value = 1.0
clause = "ISO 8686-3:2018, Φ5 = 1"
description = "Φ5 on the centrifugal forces"
source = "licensed text"
checked_against_licensed_text = true
"""

NOTICE = "Normative values not verified against the licensed text — not valid as a proof"


def _document(tmp_path, example_data, binding: str) -> tuple[LoadSummary, str]:
    folder = tmp_path / "standards"
    folder.mkdir(exist_ok=True)
    (folder / "iso8686-3v_2018.toml").write_text(VERIFIED, encoding="utf-8")
    registry = load_plugins(standards_dirs=[folder])
    data = copy.deepcopy(example_data)
    data.pop("working_range", None)
    data["configurations"] = data["configurations"][:2]
    data["design"]["proof_method"] = binding
    path = tmp_path / f"{binding.replace(':', '_')}.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    summary = engine.run(read_input(path, registry, {}), registry,
                         method_ids=[binding, "stoelzner2020"])
    out = io.BytesIO()
    build_report(summary, out)
    pages = [p.extract_text() for p in PdfReader(io.BytesIO(out.getvalue())).pages]
    return summary, _flat(" ".join(pages))


def test_a_verified_data_file_prints_its_record_and_page_one_has_no_notice(
        tmp_path, example_data):
    summary, text = _document(tmp_path, example_data, "iso8686-3v:2018")
    [info] = [m for m in summary.methods if m.id == "iso8686-3v:2018"]
    assert info.data_verification is not None
    assert ("by A. Checker, Certification Body on 2026-11-30, against ISO 8686-3:2018, "
            "licensed copy no. 12345") in text
    assert NOTICE not in text


def test_page_one_says_not_valid_while_the_binding_methods_values_are_unverified(
        tmp_path, example_data, demo):
    _, text = _document(tmp_path, example_data, "iso8686-3:2018")
    first = text[:text.index("2 Approval")]
    assert NOTICE in first
    assert "not verified: no verification record" in text
    assert NOTICE in _flat(demo["pages"][0])


def test_checked_values_need_a_verification_record(tmp_path):
    from loadcheck.standards_data import EditionFileError, read_edition

    path = tmp_path / "claimed.toml"
    path.write_text(VERIFIED.replace(VERIFIED[VERIFIED.index("[verification]"):
                                              VERIFIED.index("[clauses]")], ""),
                    encoding="utf-8")
    with pytest.raises(EditionFileError) as error:
        read_edition(path)
    assert "factors.phi5_inertia.checked_against_licensed_text" in str(error.value)
    assert "[verification]" in str(error.value)


def test_the_shipped_standards_files_stay_unverified():
    from loadcheck.standards_data import load_editions

    editions = load_editions().editions
    assert editions
    for edition in editions:
        assert edition.data.verification is None
        assert not any(f.checked_against_licensed_text for f in edition.data.factors.values())


# ---- 7. a body that stands alone, page budgets ------------------------------------------

DEMO_BODY_PAGES = 24
DEMO_APPENDIX_PAGES = 200


def _top_outline(reader: PdfReader) -> list[str]:
    return [entry.title for entry in reader.outline if not isinstance(entry, list)]


def test_the_demo_body_fits_its_page_budget(demo):
    assert len(demo["pages"]) <= DEMO_BODY_PAGES
    assert not any(t.startswith("A") for t in _top_outline(demo["reader"]))


def test_the_appendix_holds_the_binding_method_only_and_fits_its_budget(tmp_path):
    assert cli.main(["demo", "--appendix", "--out", str(tmp_path)]) == cli.EXIT_OK
    reader = PdfReader(next(tmp_path.glob("*.loadcheck.pdf")))
    summary = LoadSummary.model_validate_json(next(tmp_path.glob("*.json")).read_bytes())
    binding = summary.crane.design.proof_method
    details = [t for t in _top_outline(reader) if "details by configuration" in t]
    assert details == [f"A1 Appendix: details by configuration, {binding}"]
    assert len(reader.pages) <= DEMO_APPENDIX_PAGES
    if shutil.which("pdftoppm") is not None:
        images = tmp_path / "pages"
        images.mkdir()
        assert_no_page_a_quarter_empty(next(tmp_path.glob("*.loadcheck.pdf")),
                                       [p.extract_text() for p in reader.pages], images)


def test_appendix_all_details_every_method(example_data, tmp_path):
    from loadcheck.report.options import ReportOptions

    data = copy.deepcopy(example_data)
    data.pop("working_range", None)
    data["configurations"] = data["configurations"][:2]
    path = tmp_path / "crane.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    registry = load_plugins()
    summary = engine.run(read_input(path, registry, {}), registry)
    view = ReportView(summary, created_time(summary, None))
    for appendix, expected in (("all", [g.label for g in view.applied_groups]),
                               (True, [data["design"]["proof_method"]])):
        out = io.BytesIO()
        build_report(summary, out, options=ReportOptions(appendix=appendix))
        titles = [t.split(", ", 1)[1] for t in _top_outline(PdfReader(io.BytesIO(out.getvalue())))
                  if "details by configuration" in t]
        assert titles == expected, appendix


def test_forces_the_same_in_every_configuration_are_printed_once(tmp_path):
    from loadcheck.report.sections.method import constant_forces

    assert cli.main(["demo", "--out", str(tmp_path)]) == cli.EXIT_OK
    summary = LoadSummary.model_validate_json(next(tmp_path.glob("*.json")).read_bytes())
    view = ReportView(summary, created_time(summary, None))
    constant = constant_forces(view, view.binding)
    # a mass item's centrifugal force m·r·ω² with Φ = 1 depends on the drive only; the
    # hoist load's and that of an item at the load radius (the trolley) depend on the
    # configuration and are never among them
    fixed = {i.name for i in summary.crane.masses.items if not i.at_load_radius}
    moving = {i.name for i in summary.crane.masses.items if i.at_load_radius}
    assert moving, "the example's trolley runs at the load radius"
    assert {(name, "centrifugal") for name in fixed} <= set(constant)
    assert not any(item == "hoist load" or item in moving for item, _ in constant)


# ---- 6. figures -------------------------------------------------------------------------

def _line_plot(drawing):
    from reportlab.graphics.charts.lineplots import LinePlot

    return next(c for c in drawing.contents if isinstance(c, LinePlot))


def test_figures_are_numbered_in_order_and_referenced_from_the_text(demo):
    text = _text(demo)
    numbers = [int(n) for n in re.findall(r"Figure (\d+)\. ", text)]
    assert numbers, "the demo has figures"
    assert numbers == list(range(1, len(numbers) + 1))
    referenced = set()
    for a, b in re.findall(r"Figures (\d+) to (\d+) below", text):
        referenced.update(range(int(a), int(b) + 1))
    referenced.update(int(n) for n in re.findall(r"Figure (\d+) below", text))
    assert referenced == set(numbers)


def test_a_crowded_figure_emphasises_the_worst_and_greys_the_others():
    from reportlab.lib import colors

    from loadcheck.report.charts import figure_drawing
    from loadcheck.results import Figure, Series

    series = [Series(label=f"t_B = {t} s" + (" (worst)" if t == 12 else ""),
                     x=[0.0, 1.0, 2.0], y=[0.0, t / 10, 0.0]) for t in range(0, 22, 2)]
    drawing = figure_drawing(Figure(title="x2(t)", x_label="t", x_unit="s",
                                    y_label="x2", y_unit="m", series=series))
    plot = _line_plot(drawing)
    widths = [plot.lines[i].strokeWidth for i in range(len(series))]
    colours = [plot.lines[i].strokeColor for i in range(len(series))]
    bold = [i for i, w in enumerate(widths) if w > 1.5]
    assert len(bold) == 1 and colours[bold[0]] == colors.black
    grey = [c for i, c in enumerate(colours) if i != bold[0]]
    assert all(abs(c.red - c.green) < 1e-6 and abs(c.green - c.blue) < 1e-6 and c.red > 0.6
               for c in grey)  # light grey: the same in a greyscale print, far from black
    assert plot.data[bold[0]][1][1] == pytest.approx(1.2)  # the worst one is on top


def test_discrete_values_are_markers_and_the_x_axis_ends_at_the_data():
    from loadcheck.report.charts import figure_drawing
    from loadcheck.results import Figure, Series

    figure = Figure(title="factor over t_B", x_label="t_B", x_unit="s", y_label="Φ",
                    y_unit="1", series=[Series(label="Φ5,s", x=[0.0, 35.0, 70.0],
                                               y=[1.2, 2.0, 1.5])])
    plot = _line_plot(figure_drawing(figure, points_only=True))
    assert plot.joinedLines == 0
    assert plot.lines[0].symbol is not None
    assert plot.xValueAxis.valueMin == 0.0 and plot.xValueAxis.valueMax == 70.0
    assert max(plot.xValueAxis.valueSteps) <= 70.0


def test_the_coast_time_table_is_plotted_as_markers(demo, monkeypatch):
    """The binding method's t_B sweep is a table: its figure's points are not joined."""
    import loadcheck.report.sections.method as method_module

    summary: LoadSummary = demo["summary"]
    view = ReportView(summary, created_time(summary, None))
    worst = view.binding.worst()
    tables = [t for t in worst.tables if method_module.table_figure(t) is not None]
    assert tables
    calls = []
    original = method_module.figure_drawing

    def spy(*args, **kwargs):
        calls.append(kwargs.get("points_only", False))
        return original(*args, **kwargs)

    import loadcheck.report.charts as charts_module

    # beside the table (the method's own call) or below it (inside charts.figure_block)
    monkeypatch.setattr(method_module, "figure_drawing", spy)
    monkeypatch.setattr(charts_module, "figure_drawing", spy)
    method_module._table_with_plot(view, worst, tables[0])
    assert calls == [True]


# ---- 3. why these factors, limitations ------------------------------------------------

def test_the_verdict_says_why_the_factors_are_so_large_and_what_would_lower_them(demo):
    summary: LoadSummary = demo["summary"]
    view = ReportView(summary, created_time(summary, None))
    worst = view.binding.record(view.binding.largest_factor_index())
    drive = view.drive_by_name[worst.drive]
    configuration = view.configurations_by_name[worst.configuration]
    times = sorted(summary.crane.analysis.coast_times_s)
    first = _flat(demo["pages"][0])
    why = first[first.index("Why these factors."):]
    why = why[:why.index("Basis of the binding method")]
    assert view.case_code(worst) in why
    assert drive.profile == "rectangular" and "4 jumps of the angular acceleration" in why
    assert "ζ = 0" in why
    # the t_B of the largest governing factor: the hoist load's own when that is its peak
    key = max(worst.governing_factors, key=lambda k: abs(worst.factors[k].value))
    load_peak = key == summary.method_results(view.binding.id).roles["load_inertia"]
    coast = worst.quantities["coast_time_load_peak_s" if load_peak else "coast_time_s"].value
    assert f"t_B = {number(coast)} s" in why and f"({times[0]:g}–{times[-1]:g} s)" in why
    assert f"l = {configuration.rope_length_m:g} m" in why
    assert "damping ratio" in why and "jerk-limited" in why and "loadcheck tune" in why
    assert f"Searched: t_B from {times[0]:g} to {times[-1]:g} s" in why
    assert "recognised theoretical analysis" in first  # the binding method is no standard


def test_the_limitations_name_the_loads_and_what_is_not_covered(demo):
    text = _text(demo)
    limitations = text[text.index("Limitations The loads"):text.index("References ref.")]
    for words in ("characteristic loads", "γp are not applied", "A1", "B1",
                  "relative to", "ζ = 0", "conservative", "Rigid-rotation shape",
                  "counterweight", "fatigue", "emergency stop"):
        assert words in limitations, words
    assert "design load" not in text.lower()


# ---- the document's own words (issues 20 point 5, 21 points 3, 6, 8) ---------------------

def test_figure_6_analogue_plots_the_largest_deflection_over_the_radius(demo):
    from loadcheck.report.sections.comparison import deflection_by_radius, deflection_columns

    text = _text(demo)
    assert re.search(r"Figure \d+\. Largest lateral suspension-point deflection over the load "
                     r"radius, dynamic against quasi-static \(after Stölzner et al\. 2020, "
                     r"Figure 6\)", text)
    summary = demo["summary"]
    view = ReportView(summary, created_time(summary, None))
    series = {m.id: s for s, m in deflection_by_radius(view, deflection_columns(view))}
    radius = [summary.configurations.values["radius_m"][c] for c in summary.cases.configuration]
    rigid = summary.rigid_body.quantities.values["x2_static_m"]
    for method in ("stoelzner2020", "iso8686-3:2018"):
        results = summary.method_results(method)
        values = results.table.values["suspension_point_deflection_m"]
        brute: dict[float, float] = {}
        for i, v in enumerate(values):
            if results.status[i] == "ok" and v is not None:
                brute[radius[i]] = max(brute.get(radius[i], 0.0), abs(v))
        assert series[method].x == sorted(brute)
        assert series[method].y == pytest.approx([brute[r] for r in sorted(brute)], rel=1e-12)
    # ISO 8686-3 is quasi-static: Φ5 = 1.5 on x2,m, checked against the rigid-body x2,m
    iso = {}
    for i, x2m in enumerate(rigid):
        iso[radius[i]] = max(iso.get(radius[i], 0.0), 1.5 * abs(x2m))
    assert series["iso8686-3:2018"].y == pytest.approx([iso[r] for r in sorted(iso)], rel=1e-9)
    assert series["iso8686-3:2018"].label.endswith("(quasi-static)")
    assert series["stoelzner2020"].label.endswith("(dynamic)")
    # the paper's finding (Figure 6): the dynamic deflection exceeds ISO 8686-3's at every
    # load position
    assert all(d > q for d, q in zip(series["stoelzner2020"].y, series["iso8686-3:2018"].y,
                                     strict=True))


def _outside_inputs(demo) -> str:
    """The document's text without the Inputs section and the working range's list of
    inputs (which name every field by its key, with its cell, for tracing)."""
    lines, keep = [], True
    for page in demo["pages"]:
        for line in page.splitlines():
            if re.fullmatch(r"\d+ Inputs", line.strip()):
                keep = False
            elif re.fullmatch(r"\d+ Working range", line.strip()):
                keep = True
            if keep and not line.startswith("working_range."):
                lines.append(line)
    return _flat(" ".join(lines))


def test_the_text_names_no_input_path_and_no_command_line_flag(demo):
    text = _outside_inputs(demo)
    assert not re.findall(r"\b(?:design|analysis|masses|crane)\.[a-z_]+\b(?!\.)",
                          text.replace("example-crane.xlsx", "")), "input paths in the text"
    assert not re.findall(r"method_options\[", text)
    assert not re.findall(r"(?<![\w-])--[a-z]", text), "command-line flags in the text"
    assert "margin" not in text  # utilisation η everywhere (issue 20 point 5)


def test_one_symbol_per_quantity_in_the_method_tables_and_the_text(demo):
    text = _text(demo)
    # the vibration model's factors by the paper's symbols, everywhere
    assert "Φ5,structure" not in text and "Φ5,load" not in text
    assert "Φ5,s" in text and "Φ5,p,peak" in text
    for word in ("x2,static", "load swing angle rad", "suspension point deflection"):
        assert word not in text, word
    # keys stay beside their symbol for tracing, broken only at an underscore
    assert "tangential_acceleration_m_s2" in text.replace("_ ", "_")
    assert "_m_s 2" not in text and "_m_s / 2" not in text


def test_the_basis_of_a_non_standard_binding_method_names_who_accepted_it(
        tmp_path, example_data, demo):
    assert "the input names no acceptance" in _text(demo)
    data = copy.deepcopy(example_data)
    data.pop("working_range", None)
    data["configurations"] = data["configurations"][:1]
    data["drives"] = data["drives"][:1]
    data["design"]["proof_method_accepted_by"] = "Certification Body X, letter 2026-11-30"
    path = tmp_path / "accepted.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    registry = load_plugins()
    summary = engine.run(read_input(path, registry, {}), registry,
                         method_ids=["stoelzner2020"])
    out = io.BytesIO()
    build_report(summary, out)
    page_one = _flat(PdfReader(io.BytesIO(out.getvalue())).pages[0].extract_text())
    assert "accepted by Certification Body X, letter 2026-11-30" in page_one


def test_the_verdict_gives_each_warning_statement_once_with_its_governing_cases(demo):
    """A statement that several governing cases share (its numbers after the colon
    differ) is printed once on page 1, with every governing case it concerns."""
    summary: LoadSummary = demo["summary"]
    binding = summary.crane.design.proof_method
    view = ReportView(summary, created_time(summary, None))
    method = next(m for m in view.methods if m.id == binding)
    first, second = governing_cases(method)[:2]
    statement = "the brake pads of the drive are worn beyond their limit"
    extra = [CaseWarning(message=f"{statement}: {k} mm left", cases=[case])
             for k, case in ((1.5, first), (0.5, second))]
    results = [r.model_copy(update={"warnings": [*r.warnings, *extra]})
               if r.method == binding else r for r in summary.results]
    changed = ReportView(summary.model_copy(update={"results": results}),
                         created_time(summary, None))
    with document_symbols(summary):
        paragraph = _flat(" ".join(p.text for p in governing_warnings(changed)))
    assert paragraph.count(statement) == 1
    codes = ", ".join(view.code_of(i) for i in sorted((first, second)))
    assert f"{statement} ({codes})" in paragraph
    assert "mm left" not in paragraph  # the numbers are in the Warnings section
