"""Engine isolation (issue 13, items 2 and 3): for the lead, who changes loadcheck/engine.py.

Every test here fails on today's engine and is marked ``xfail(strict=True)``: once the
engine hands each method a crane it cannot change, records the definition as read, and
turns ``SystemExit`` inside a method into a case error, these tests pass, strict xfail
reports them as XPASS (a failure), and the marks are to be removed.
"""

from __future__ import annotations

import sys

import pytest

from loadcheck import engine, hookimpl
from loadcheck.descriptors import MethodDescriptor
from loadcheck.plugin_manager import load_plugins
from loadcheck.results import CaseResult, Factor
from loadcheck.testing import example_input

ENGINE_ISOLATION = pytest.mark.xfail(strict=True, reason="engine isolation: lead")


def _plugin(method_id: str, evaluate):
    class Plugin:
        @hookimpl
        def loadcheck_register_methods(self, register):
            register(MethodDescriptor(id=method_id, standard="Hostile", edition="1",
                                      title="changes what it was given", clauses=(),
                                      evaluate=evaluate))

    return Plugin()


def _ok(case, method_id: str) -> CaseResult:
    factor = Factor(value=1.0, description="d", source_document="s", clause="c")
    return CaseResult(configuration=case.configuration.name, drive=case.drive.name,
                      method=method_id, factors={"phi5_inertia": factor},
                      governing_factors=["phi5_inertia"])


def _run_with(method_id: str, evaluate, *others: str):
    registry = load_plugins(strict=False,
                            extra_plugins=[("hostile", _plugin(method_id, evaluate))])
    loaded = example_input()
    as_read = loaded.crane.model_dump_json()
    return loaded, as_read, engine.run(loaded, registry, [method_id, *others])


@ENGINE_ISOLATION
def test_a_method_cannot_change_the_design_the_others_are_checked_against():
    def evaluate(case):
        object.__setattr__(case.crane.design, "phi5_assumed", 10.0)
        return _ok(case, "aaa:1")

    _, as_read, summary = _run_with("aaa:1", evaluate, "stoelzner2020")
    assert summary.crane.model_dump_json() == as_read  # the definition as read
    failed = [r for r in summary.for_method("stoelzner2020")
              if any(v.status == "fail" for v in r.verdicts)]
    assert failed  # the example's Φ5 = 1.5 fails the vibration model, whatever aaa did


@ENGINE_ISOLATION
def test_a_method_changing_a_list_in_place_changes_nothing_else():
    def evaluate(case):
        case.crane.configurations.clear()
        return _ok(case, "aaa:1")

    _, as_read, summary = _run_with("aaa:1", evaluate, "iso8686-3:2018")
    assert summary.crane.model_dump_json() == as_read
    assert len(summary.for_method("iso8686-3:2018")) == 56


@ENGINE_ISOLATION
def test_sys_exit_inside_a_method_is_a_case_error():
    def evaluate(case):
        sys.exit(0)

    _, _, summary = _run_with("aaa:1", evaluate, "iso8686-3:2018")
    records = summary.for_method("aaa:1")
    assert records and all(r.status == "error" and "SystemExit" in (r.error or "")
                           for r in records)
    assert all(r.status == "ok" for r in summary.for_method("iso8686-3:2018"))
