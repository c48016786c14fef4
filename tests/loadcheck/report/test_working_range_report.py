"""The working range in the PDF: every configuration run reaches the report, the heat maps
of the binding method, design load cases only for the governing configurations, and the
report's column aggregates equal what the per-case records say."""

from __future__ import annotations

import itertools
import json
import re
from datetime import UTC, datetime

import numpy as np
import pytest
from pypdf import PdfReader

from loadcheck import cli
from loadcheck.records import case_records
from loadcheck.report.document import document_symbols
from loadcheck.report.formatting import symbol
from loadcheck.report.heatmap import SCALE_STOPS, luma, scale_colour
from loadcheck.report.view import ReportView
from loadcheck.results import LoadSummary

FAKE_ID = "acme-sway:2031"


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> dict[str, object]:
    out = tmp_path_factory.mktemp("demo-range")
    assert cli.main(["demo", "--out", str(out), "--quiet"]) == cli.EXIT_OK
    pages = [p.extract_text() for p in PdfReader(next(out.glob("*.loadcheck.pdf"))).pages]
    summary = LoadSummary.model_validate(
        json.loads(next(out.glob("*.loadcheck.json")).read_text("utf-8")))
    return {"pages": pages, "text": _flat(" ".join(pages)), "summary": summary}


def _section(text: str, title: str, after: str) -> str:
    start = text.index(title, text.index("Contents") + 200)
    return text[start:text.index(after, start)]


def test_the_demo_runs_a_working_range(demo):
    summary = demo["summary"]
    assert len(summary.configuration_names) > len(summary.crane.configurations)


def test_a_generated_configurations_governing_case_is_in_the_pdf(demo):
    summary, text = demo["summary"], demo["text"]
    explicit = len(summary.crane.configurations)
    binding = summary.method_results(summary.crane.design.proof_method)
    generated = [i for i in binding.governing_by_drive.values()
                 if summary.cases.configuration[i] >= explicit]
    assert generated, "the example's range should govern some drive"
    loads = _section(text, "Load cases: characteristic loads with Φ", "Design basis")
    for i in generated:
        c = summary.cases.configuration[i]
        assert _listed(loads, c, summary.configuration_names[c]), c
    # the run's governing case, wherever it lies, is named on page 1 with its code
    worst = binding.governing_case
    code = f"C{summary.cases.configuration[worst] + 1}/D{summary.cases.drive[worst] + 1}"
    assert code in _flat(demo["pages"][0])


def test_design_load_cases_leave_out_the_ranges_other_configurations(demo):
    summary, text = demo["summary"], demo["text"]
    explicit = len(summary.crane.configurations)
    binding = summary.method_results(summary.crane.design.proof_method)
    governing = {summary.cases.configuration[i] for i in binding.governing_by_drive.values()}
    # … and those holding a governing case of a load quantity (printed in full)
    governing |= {summary.cases.configuration[e.case] for e in binding.load_effects}
    loads = _section(text, "Load cases: characteristic loads with Φ", "Design basis")
    left_out = [c for c in range(explicit, len(summary.configuration_names))
                if c not in governing]
    assert left_out
    for c in left_out[:20]:
        assert not _listed(loads, c, summary.configuration_names[c]), c
    for c in [*range(explicit), *governing]:  # the explicit and governing ones stay
        assert _listed(loads, c, summary.configuration_names[c]), c


def test_the_index_lists_every_configuration_that_governs_a_load(demo):
    summary, text = demo["summary"], demo["text"]
    explicit = len(summary.crane.configurations)
    binding = summary.method_results(summary.crane.design.proof_method)
    by_load = {summary.cases.configuration[e.case] for e in binding.load_effects}
    generated = sorted(c for c in by_load if c >= explicit)
    assert generated, "the example's range should hold a load's governing case"
    index = _section(text, "Governing factor by configuration", "Load cases: characteristic")
    for c in generated:
        assert _listed(index, c, summary.configuration_names[c]), c


def test_each_compact_line_is_its_configurations_largest_design_torque(demo):
    """The load-case section's one-line entries: per configuration the drive of the largest
    |T_des| under the binding method, with that case's T_des."""
    summary, text = demo["summary"], demo["text"]
    binding = summary.method_results(summary.crane.design.proof_method)
    torque = binding.table.values["slewing_torque_design_nm"]
    loads = _section(text, "Load cases: characteristic loads with Φ", "Design basis")
    lines = loads[loads.index("The other configurations listed, one line each"):]
    names = "|".join(re.escape(n) for n in summary.configuration_names)
    found = re.findall(rf"\bC(\d+) (?:{names}) D(\d+)((?: [−\d.]+){{6}})", lines)
    assert len(found) >= 3, "the demo should list several configurations in one line"
    for configuration, drive, numbers in found:
        c = int(configuration) - 1
        cases = [i for i, k in enumerate(summary.cases.configuration) if k == c
                 and torque[i] is not None]
        best = max(cases, key=lambda i: abs(torque[i]))
        assert summary.cases.drive[best] + 1 == int(drive), configuration
        t_des = float(numbers.split()[-1].replace("\u2212", "-"))
        assert t_des == pytest.approx(torque[best] / 1e3, abs=0.051), configuration


def _listed(section: str, configuration: int, name: str) -> bool:
    """Whether the section names a configuration by its code (alone, in a line of the
    compact table, or as a governing case 'C3/D5') and its name."""
    return re.search(rf"\bC{configuration + 1}(/D\d+)? {re.escape(name)}", section) is not None


def test_heat_maps_of_the_binding_methods_governing_factors(demo):
    summary, text = demo["summary"], demo["text"]
    binding = summary.method_results(summary.crane.design.proof_method)
    section = _section(text, "Working range", "Method")
    fractions = sorted({f for f in summary.configurations.values["load_fraction"]
                        if f is not None})
    with document_symbols(summary):  # each key by the symbol the document prints
        for key in binding.governing_factors:
            for fraction in fractions:
                assert f"{symbol(key)}, load fraction {fraction:g}" in section, (key, fraction)
    # the governing drive's largest cell is printed in its map
    worst = binding.governing_case
    drive = summary.cases.drive[worst]
    for key in binding.governing_factors:
        values = [v for i, v in enumerate(binding.table.values[key])
                  if summary.cases.drive[i] == drive and v is not None
                  and summary.configurations.values["load_fraction"][
                      summary.cases.configuration[i]] is not None]
        assert f"{max(values):.2f}".replace("-", "\u2212") in section
    assert "Envelope over rope length" in section


def test_the_colour_scale_darkens_with_the_value():
    greys = [luma(scale_colour(t)) for t in np.linspace(0.0, 1.0, 201)]
    assert all(b < a for a, b in itertools.pairwise(greys))
    assert greys[0] > 0.9 and greys[-1] < 0.15  # light to dark, readable in greyscale
    assert scale_colour(0.0) == pytest.approx(SCALE_STOPS[0])
    assert scale_colour(1.0) == pytest.approx(SCALE_STOPS[-1])


def test_the_view_reads_every_configuration_and_its_aggregates_match_the_records(
        make_summary):
    summary = make_summary()
    view = ReportView(summary, datetime(2030, 1, 1, tzinfo=UTC))
    assert [c.name for c in view.configurations] == summary.configuration_names
    for method in view.methods:
        records = case_records(summary, method.id)
        failing = [i for i, r in enumerate(records) if r.failed]
        assert method.failing_indices() == failing
        assert method.error_indices == [i for i, r in enumerate(records)
                                        if r.status == "error"]
        values = [r.governing_value for r in records if r.status == "ok"
                  and r.governing_value is not None]
        assert sorted(method.governing_values()) == sorted(values)
        assert int(method.warnings_per_case.sum()) == sum(len(r.warnings) for r in records)
        for i in (0, len(records) - 1):  # a record built on its own equals the full list's
            assert method.record(i) == records[i]
        keys = dict.fromkeys(k for r in records if r.status == "ok" for k in r.quantities)
        assert [k for kind, k in method.value_keys() if kind == "quantity"] == list(keys)
