"""Findings (`loadcheck.findings`): an informative method's computed loads above the binding
method's; a load made with a factor a standard prescribes is never one (issue 20 point 5)."""

from __future__ import annotations

import json

import pytest

from loadcheck import engine
from loadcheck.findings import findings
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins
from loadcheck.results import LoadSummary


def _run(example_data, tmp_path, proof_method: str, damping: float = 0.0) -> LoadSummary:
    data = dict(example_data)
    data["analysis"] = {**data["analysis"], "damping_ratio": damping}
    data.pop("working_range", None)
    data["configurations"] = data["configurations"][:2]
    data["design"] = {**data["design"], "proof_method": proof_method}
    path = tmp_path / "crane.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    registry = load_plugins()
    return engine.run(read_input(path, registry, {}), registry)


def _prescribed(results) -> set[str]:
    return {c.name for c in results.table.columns
            if c.kind == "factor" and c.checked_against_licensed_text is not None}


def _excess(summary: LoadSummary, method: str, computed: bool) -> float:
    """The largest ratio of `method`'s loads to the binding method's, over the loads made
    with computed factors only (`computed`) or with a prescribed one."""
    binding = {e.quantity: e for e in summary.binding_results.load_effects}
    results = summary.method_results(method)
    prescribed = _prescribed(results)
    ratios = [abs(e.value) / abs(binding[e.quantity].value)
              for e in results.load_effects
              if e.quantity in binding and binding[e.quantity].value != 0
              and bool(prescribed.intersection(e.factors)) is not computed]
    return max(ratios, default=0.0)


def test_a_prescribed_factor_is_no_finding(example_data, tmp_path):
    # strong damping keeps the vibration model's factors below FEM 1.001's prescribed ψ = 2
    summary = _run(example_data, tmp_path, "stoelzner2020", damping=0.3)
    # FEM 1.001's prescribed ψ = 2 on the structure gives loads above the binding ones …
    assert _excess(summary, "fem1001:1998", computed=False) > 1.0
    # … yet only computed loads may be findings
    for finding in findings(summary):
        results = summary.method_results(finding.method)
        effect = next(e for e in results.load_effects if e.quantity == finding.quantity)
        assert not _prescribed(results).intersection(effect.factors), finding


def test_computed_loads_above_a_prescribed_binding_method_are_findings(example_data,
                                                                      tmp_path):
    summary = _run(example_data, tmp_path, "iso8686-3:2018")
    excess = _excess(summary, "stoelzner2020", computed=True)
    assert excess > 1.0  # the vibration model's computed loads exceed Φ5 = 1.5's
    found = {f.method: f for f in findings(summary)}
    assert found["stoelzner2020"].ratio == pytest.approx(excess, rel=1e-12)
    assert "iso8686-1:2012" not in found  # its Φ5 is prescribed too
