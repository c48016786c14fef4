"""The PDF as a certification engineer reads it: text found with pypdf, pages, links."""

from __future__ import annotations

import io
import re
from datetime import UTC, datetime

import pytest
from pypdf import PdfReader

from loadcheck import engine, hookimpl
from loadcheck.descriptors import Column, MethodDescriptor
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.records import case_records
from loadcheck.report.formatting import factor
from loadcheck.report.options import ReportOptions
from loadcheck.report.view import ReportView, governing_value

FAKE_ID = "acme-sway:2031"


def test_finds_crane_methods_factors_pages_and_hash(make_summary, registry, render, page_texts):
    summary = make_summary()
    pdf = render(summary, registry, ReportOptions(appendix=True))
    pages = page_texts(pdf)
    text = "\n".join(pages)
    crane = summary.crane.crane
    assert crane.manufacturer in text and crane.model in text and "HC-0001" in text
    # no binding method: a comparison, without the approval block (its names are in the
    # title block's crane data only when a proof is made)
    assert "Slewing load comparison" in pages[0] and "A. Engineer" not in pages[0]
    for method in summary.methods:
        assert method.id in text, method.id
    sha = summary.provenance.input.sha256
    assert sha in pages[0]
    for number, page in enumerate(pages, 1):
        assert f"page {number} of {len(pages)}" in page
        assert sha[:12] in page
        assert f"loadcheck {summary.provenance.loadcheck_version}" in page
    # with the appendix: the fake method's factors of one case, to three decimals
    case = next(r for r in case_records(summary, FAKE_ID) if r.status == "ok")
    for name in ("phi_sway", "phi_sway_load"):
        assert f"{case.factors[name].value:.3f}" in text
    assert "ACME eq. 8a" in text and FAKE_SOURCE_TEXT in text


FAKE_SOURCE_TEXT = "ACME Sway Guide 2031"


def test_the_glance_page_says_where_the_assumption_fails(make_summary, registry, render,
                                                         page_texts):
    summary = make_summary()
    pages = page_texts(render(summary, registry))
    glance = next(p for p in pages
                  if re.search(r"\b\d Summary at a glance", p) and "Above it" in p)
    worst = max((r for r in case_records(summary, FAKE_ID) if r.status == "ok"),
                key=lambda r: governing_value(r) or 0)
    value = governing_value(worst)
    assert value is not None and value > summary.crane.design.phi5_assumed
    # the largest utilisation η of the method's strength checks, from the verdicts
    results = summary.method_results(FAKE_ID)
    eta, _case = max((u, i) for v in results.verdicts if v.kind == "strength"
                    for i, u in enumerate(v.utilisation) if u is not None)
    assert eta > 1
    flat = glance.replace("\n", " ")
    assert f"largest utilisation η = {factor(eta)} at C" in flat
    assert "margin" not in flat
    # a comparison (no method binds) judges nothing: no "does not cover"
    assert "does not cover" not in flat and "no verdict" in flat


def test_third_party_method_gets_a_full_section(make_summary, registry, render, flat_text,
                                                acme_plugin):
    summary = make_summary()
    text = flat_text(render(summary, registry))
    assert f"Method {FAKE_ID}" in text
    # its own table, its plot of the plot_columns, the hook's figure with its legend
    assert "ACME sweep" in text
    assert "ACME sweep: Φ_sway against t_B" in text  # a symbol, not the key
    assert "ACME time history of the worst case" in text
    assert "Figure data from plugin acme_sway" in text
    assert "t_max = 1.000 s" in text
    assert "acceleration" in text and "deceleration" in text
    # every value with its clause, the error, the warning, the unchecked factor
    unwrapped = text.replace(" _", "_").replace("_ ", "_")  # keys wrap at underscores
    for label in ("sway_stiffness_n_per_m", "suspension_point_deflection_m", "ACME eq. 7"):
        assert label in unwrapped
    assert "sway model undefined for this case" in text
    assert "ACME: the rope is long" in text
    assert "phi_centrifugal" in text
    assert acme_plugin.figure_calls == [m.id for m in summary.methods]


def test_comparison_divides_by_the_chosen_reference(make_summary, registry, render,
                                                    flat_text):
    summary = make_summary()
    others = [m.id for m in summary.methods if m.id != FAKE_ID]
    assert others, "the built-in methods are missing"
    pdf = render(summary, registry, ReportOptions(reference_method=FAKE_ID))
    text = flat_text(pdf)
    assert f"Ratios are taken to the governing factor of {FAKE_ID}" in text
    assert f"Ratio to {FAKE_ID}, case by case" in text
    # a ratio of one case, as printed
    other = case_records(summary, others[0])[0]
    reference = next(r for r in case_records(summary, FAKE_ID)
                     if (r.configuration, r.drive) == (other.configuration, other.drive))
    ratio = governing_value(other) / governing_value(reference)
    assert f"{ratio:.3f}" in text
    # the suspension-point deflection the core gives the fake method is compared
    assert "Largest suspension-point deflection per drive setting" in text
    assert f"{FAKE_ID}: x2,des" in text  # the core's symbol for it


def test_without_a_reference_the_comparison_says_so(make_summary, registry, render, page_texts):
    summary = make_summary()
    text = " ".join(page_texts(render(summary, registry, ReportOptions())))
    if "stoelzner2020" not in [m.id for m in summary.methods]:
        assert "No reference method" in text


def test_index_page_numbers_point_at_the_configuration_details(make_summary, registry, render,
                                                                page_texts):
    summary = make_summary(configurations=4)
    pdf = render(summary, registry, ReportOptions(appendix=True))
    pages = page_texts(pdf)
    groups = ReportView(summary, summary.provenance.created).applied_groups
    index_page = next(i for i, p in enumerate(pages) if "Page of each configuration" in p)
    # each row: the configuration, then one page number per method group (each drawn from
    # a form, so each comes out on its own line)
    row = re.compile(r"^(C\d) [^\n]*" + r"\n(\d+)" * len(groups), re.MULTILINE)
    listed = {m.group(1): [int(g) for g in m.groups()[1:]]
              for m in row.finditer(pages[index_page])}
    assert sorted(listed) == ["C1", "C2", "C3", "C4"]
    for n, group in enumerate(groups, 1):
        start = next(i for i, p in enumerate(pages) if i > 1 and
                     f"A{n} Appendix: details by configuration, {group.label}"
                     in p.replace("\n", " "))
        for code, numbers in listed.items():
            # the page where the configuration's details of this group really begin
            actual = next(i + 1 for i, p in enumerate(pages) if i >= start and
                          re.search(rf"^{code}\s.*\n\s*m1 = ", p, re.MULTILINE))
            assert numbers[n - 1] == actual, (group.label, code)
    # and the numbers are links
    annotations = PdfReader(io.BytesIO(pdf)).pages[index_page].get("/Annots") or []
    assert len(annotations) == 4 * len(groups)


def test_outline_has_sections_methods_and_configurations(make_summary, registry, render):
    summary = make_summary()
    reader = PdfReader(io.BytesIO(render(summary, registry, ReportOptions(appendix=True))))

    def titles(outline) -> list[str]:
        out = []
        for item in outline:
            out += titles(item) if isinstance(item, list) else [item.title]
        return out

    found = titles(reader.outline)
    # a comparison: no approval section, so the glance is section 2
    assert "2 Summary at a glance" in found and "1 No verdict: a comparison" in found
    assert any(t.endswith(f"Method {FAKE_ID}") for t in found)
    assert "C3 4 t at 20 m" in found


def test_the_glance_lists_configurations_and_the_appendix_every_case(
        make_summary, registry, render, page_texts):
    summary = make_summary(configurations=3)
    concise = " ".join(page_texts(render(summary, registry)))
    assert "Governing factor by configuration" in concise
    assert "Governing factor by case" not in concise
    assert "Appendix" not in concise
    full = " ".join(page_texts(render(summary, registry, ReportOptions(appendix=True))))
    assert "Governing factor by case" in full and "Appendix" in full


def test_all_case_tables_on_request(make_summary, registry, render, page_texts):
    worst_only = " ".join(page_texts(render(make_summary(configurations=2), registry)))
    summary = make_summary(configurations=2, keep_tables="all")
    every = " ".join(page_texts(render(summary, registry, ReportOptions(case_tables="all"))))
    assert "C1/D1: ACME sweep" not in worst_only
    assert "C1/D1: ACME sweep" in every and "C2/D1: ACME sweep" in every


def test_dates_from_source_date_epoch_or_the_summary(make_summary, registry, render,
                                                     page_texts, monkeypatch):
    summary = make_summary()
    summary = summary.model_copy(update={"provenance": summary.provenance.model_copy(
        update={"created": datetime(2031, 5, 6, 7, 8, tzinfo=UTC)})})
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    pdf = render(summary, registry)
    assert "2031-05-06 07:08 UTC" in page_texts(pdf)[0]
    assert PdfReader(io.BytesIO(pdf)).metadata.creation_date.year == 2031
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")  # 2023-11-14 22:13:20 UTC
    pdf = render(summary, registry)
    assert "2023-11-14 22:13 UTC" in page_texts(pdf)[0]
    created = PdfReader(io.BytesIO(pdf)).metadata.creation_date
    assert (created.year, created.month, created.day) == (2023, 11, 14)


class BrokenFigures:
    """A plugin whose figures hook raises."""

    @hookimpl
    def loadcheck_report_figures(self, method_id, summary):
        raise RuntimeError("figure data went missing")


class WrongFigures:
    """A plugin whose figures hook answers something that is no list of figures."""

    def __init__(self, answer):
        self.answer = answer

    @hookimpl
    def loadcheck_report_figures(self, method_id, summary):
        return self.answer


def test_figure_hook_failures_cost_only_their_figures(make_summary, render, page_texts,
                                                      acme_plugin):
    summary = make_summary(configurations=1)
    registry = load_plugins(extra_plugins=[("acme_sway", acme_plugin),
                                           ("broken_figures", BrokenFigures())])
    text = " ".join(page_texts(render(summary, registry)))
    assert "plugin broken_figures: RuntimeError: figure data went missing" in text
    assert "ACME time history of the worst case" in text


@pytest.mark.parametrize("answer", [42, [1, 2]])
def test_figure_hook_answers_that_are_no_figures_are_reported(make_summary, render,
                                                              page_texts, answer):
    summary = make_summary(configurations=1)
    registry = load_plugins(extra_plugins=[("wrong_figures", WrongFigures(answer))])
    text = " ".join(page_texts(render(summary, registry))).replace("\n", " ")
    assert "plugin wrong_figures answered" in text
    assert "not a list of loadcheck.results.Figure" in text


class AlwaysFails:
    """A method that fails on every case."""

    @hookimpl
    def loadcheck_register_methods(self, register):
        register(MethodDescriptor(
            id="broken:1", standard="Broken", edition="1", title="always fails", clauses=(),
            evaluate=self.evaluate, source_document="Broken",
            factors={"phi_broken": Column("1", "never computed", clause="B 1")},
            roles={"structure_inertia": "phi_broken", "load_inertia": "phi_broken",
                   "centrifugal": "phi_broken"},
            checked=("phi_broken",)))

    def evaluate(self, cases):
        raise ZeroDivisionError("no result here")


def test_a_method_that_fails_everywhere_still_gets_its_section(two_mass_data, write_json,
                                                               render, flat_text):
    registry = load_plugins(extra_plugins=[("broken", AlwaysFails())])
    data = two_mass_data
    data["crane"]["manufacturer"] = ("A manufacturer with a very long name " * 5).strip()
    summary = engine.run(read_input(write_json(data), registry, {}), registry)
    text = flat_text(render(summary, registry))
    assert "Method broken:1" in text
    assert "The method gave no result with a governing factor." in text
    assert "ZeroDivisionError: no result here" in text
    assert "could not be computed" in text
