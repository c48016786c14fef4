"""The report's reading of a summary: governing values, worst cases, how values vary."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

from loadcheck.report.options import DEFAULT_REFERENCE_METHODS, ReportOptions
from loadcheck.report.sections.method import value_columns
from loadcheck.report.view import ReportView, created_time, governing_factor, governing_value
from loadcheck.results import CaseResult, Factor

FAKE_ID = "acme-sway:2031"


def _factor(value: float) -> Factor:
    return Factor(value=value, description="", source_document="test")


def test_governing_value_is_the_largest_governing_factor():
    result = CaseResult(configuration="c", drive="d", method="m",
                        factors={"a": _factor(1.2), "b": _factor(2.5), "c": _factor(9.0)},
                        governing_factors=["a", "b"])
    assert governing_value(result) == 2.5
    assert governing_factor(result)[0] == "b"
    assert governing_value(result.model_copy(update={"governing_factors": []})) is None


def test_worst_case_margin_and_numbering(make_summary):
    summary = make_summary()
    view = ReportView(summary, datetime(2030, 1, 1, tzinfo=UTC))
    method = view.method(FAKE_ID)
    assert method is not None
    worst = method.worst()
    values = [governing_value(r) for r in method.ok_results]
    assert governing_value(worst) == max(values)
    assert view.case_code(worst) == "C3/D2"  # the heaviest load on the faster drive
    # η per case: the largest utilisation of the method's strength checks
    strength = [v for v in method.columns.verdicts if v.kind == "strength" and v.utilisation]
    for i in method.ok_indices:
        given = [v.utilisation[i] for v in strength if v.utilisation[i] is not None]
        if given:
            assert method.utilisation[i] == max(given)
    assert len(method.errored) == 1
    assert method.governing_names() == ["phi_sway", "phi_sway_load"]


def test_values_are_classified_by_what_they_depend_on(make_summary):
    summary = make_summary()
    view = ReportView(summary, datetime(2030, 1, 1, tzinfo=UTC))
    columns = {c.key: c for c in value_columns(view, view.method(FAKE_ID))}
    assert columns["phi_centrifugal"].varies == "nothing"
    assert columns["sway_stiffness_n_per_m"].varies == "configuration"
    assert columns["acceleration_time_s"].varies == "drive"
    assert columns["phi_sway"].varies == "case"
    assert columns["phi_sway"].governing and not columns["phi_centrifugal"].governing
    order = list(columns)
    assert order[:2] == ["phi_sway", "phi_sway_load"]  # governing factors first


def test_created_time_prefers_source_date_epoch(make_summary):
    summary = make_summary(configurations=1)
    assert created_time(summary, "1700000000") == datetime(2023, 11, 14, 22, 13, 20, tzinfo=UTC)
    assert created_time(summary, None) == summary.provenance.created
    assert created_time(summary, "not a number") == summary.provenance.created


def test_reference_method_is_configuration():
    ids = ["iso8686-3:2018", *DEFAULT_REFERENCE_METHODS]
    assert ReportOptions().reference_for(ids) == DEFAULT_REFERENCE_METHODS[0]
    assert ReportOptions().reference_for(["iso8686-3:2018"]) is None
    assert ReportOptions(reference_method="iso8686-3:2018").reference_for(ids) == "iso8686-3:2018"


def test_the_report_names_no_method():
    """The report renders every method from the generic fields: its code names none of
    them (the one configured default reference aside)."""
    package = Path(__file__).resolve().parents[3] / "loadcheck" / "report"
    names = ["iso8686", "fem1001", "stoelzner2020", "phi5_structure", "phi5_load", "psi_load",
             "phi5_inertia", "m2_kg", "k2_n_per_m"]
    for path in sorted(package.rglob("*.py")):
        if path.name == "options.py":
            continue
        text = path.read_text(encoding="utf-8")
        for name in names:
            assert name not in text, f"{path.name} names {name}"
