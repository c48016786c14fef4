"""The engine: every method × configuration × drive; failures stay with their case."""

from __future__ import annotations

import json

import pytest

from loadcheck import engine, hookimpl
from loadcheck.descriptors import MethodDescriptor
from loadcheck.errors import InputError, UsageError
from loadcheck.plugin_manager import load_plugins
from loadcheck.readers.json_reader import parse_json
from loadcheck.results import CaseResult, Factor


def _loaded(data):
    return parse_json(json.dumps(data).encode(), "crane.json")


class _Fragile:
    """A method that fails on one drive only, and batches that always raise."""

    @hookimpl
    def loadcheck_register_methods(self, register):
        def evaluate(case):
            if case.drive.name == "bad":
                raise ZeroDivisionError("no period")
            factor = Factor(value=2.0, description="d", source_document="s", clause="c")
            return CaseResult(configuration="?", drive="?", method="?",
                              factors={"phi": factor}, governing_factors=["phi"])

        def batch(cases):
            raise RuntimeError("batch path broken")

        register(MethodDescriptor(id="fragile:1", standard="F", edition="1", title="t",
                                  clauses=("c",), evaluate=evaluate, evaluate_batch=batch))


def test_runs_every_case_of_every_method(example_data):
    registry = load_plugins()
    summary = engine.run(_loaded(example_data), registry)
    cases = len(example_data["configurations"]) * len(example_data["drives"])
    for method in ("iso8686-1:2012", "iso8686-3:2018"):
        records = summary.for_method(method)
        assert len(records) == cases
        assert {(r.configuration, r.drive) for r in records} == {
            (c["name"], d["name"]) for c in example_data["configurations"]
            for d in example_data["drives"]}
    assert summary.provenance.input.sha256 and summary.provenance.input.file_name == "crane.json"
    assert {p.name for p in summary.provenance.plugins} >= {"rigid_body", "json_reader"}


def test_method_selection_keeps_order_and_refuses_unknown_ids(two_mass_data):
    registry = load_plugins()
    summary = engine.run(_loaded(two_mass_data), registry, ["iso8686-3:2018"])
    assert [m.id for m in summary.methods] == ["iso8686-3:2018"]
    with pytest.raises(UsageError, match=r"iso8686-3:2099.*registered methods: .*iso8686-1"):
        engine.run(_loaded(two_mass_data), registry, ["iso8686-3:2099"])


def test_a_failing_case_is_recorded_and_the_run_goes_on(two_mass_data):
    two_mass_data["drives"].append(
        {"name": "bad", "speed_rad_s": 0.01, "acceleration_rad_s2": 0.002})
    registry = load_plugins(extra_plugins=[("fragile", _Fragile())])
    summary = engine.run(_loaded(two_mass_data), registry, ["fragile:1"])
    by_drive = {r.drive: r for r in summary.results}
    assert by_drive["bad"].status == "error"
    assert by_drive["bad"].error == "ZeroDivisionError: no period"
    assert by_drive["slow"].status == "ok" and by_drive["slow"].method == "fragile:1"
    assert by_drive["slow"].configuration == "2 t at 40 m"
    assert summary.failed


def test_design_verdicts_compare_phi5_assumed(two_mass_data):
    registry = load_plugins(extra_plugins=[("fragile", _Fragile())])
    summary = engine.run(_loaded(two_mass_data), registry, ["fragile:1", "iso8686-3:2018"])
    fragile = summary.for_method("fragile:1")[0]
    (verdict,) = fragile.verdicts
    assert verdict.status == "fail" and verdict.margin == pytest.approx(1.5 / 2.0 - 1)
    iso = summary.for_method("iso8686-3:2018")[0]
    assert [v.status for v in iso.verdicts] == ["pass"]


def test_source_date_epoch_fixes_the_time(two_mass_data, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    summary = engine.run(_loaded(two_mass_data), load_plugins())
    assert summary.provenance.created.isoformat() == "2023-11-14T22:13:20+00:00"


def test_options_for_an_unknown_method_are_refused(two_mass_data):
    two_mass_data["method_options"] = {"iso8686-1:2021": {"phi5": 1.9}}
    with pytest.raises(InputError) as info:
        engine.run(_loaded(two_mass_data), load_plugins())
    (problem,) = info.value.problems
    assert problem.location == "method_options.iso8686-1:2021"
    assert "no method 'iso8686-1:2021' is registered" in problem.message


def test_misspelt_option_key_is_refused(two_mass_data):
    two_mass_data["method_options"] = {"iso8686-1:2012": {"phi_5": 1.9}}
    with pytest.raises(InputError) as info:
        engine.run(_loaded(two_mass_data), load_plugins())
    (problem,) = info.value.problems
    assert "has no option 'phi_5'; it takes: phi5" in problem.message


def test_methods_record_their_data_file(two_mass_data):
    summary = engine.run(_loaded(two_mass_data), load_plugins(), ["iso8686-3:2018"])
    (method,) = summary.methods
    assert method.data_file.endswith("iso8686-3_2018.toml") and len(method.data_sha256) == 64


class _Inconsistent:
    """A method naming a governing factor it does not report."""

    @hookimpl
    def loadcheck_register_methods(self, register):
        def evaluate(case):
            return CaseResult(configuration="?", drive="?", method="?",
                              governing_factors=["phi"])

        register(MethodDescriptor(id="inconsistent:1", standard="I", edition="1", title="t",
                                  clauses=("c",), evaluate=evaluate))


def test_an_inconsistent_result_is_a_case_error(two_mass_data):
    registry = load_plugins(extra_plugins=[("inconsistent", _Inconsistent())])
    (result,) = engine.run(_loaded(two_mass_data), registry, ["inconsistent:1"]).results
    assert result.status == "error" and "governing_factors ['phi']" in result.error
