"""The sensitivity of the results to the natural frequencies (issue 21, point 2).

Judged on the results, never on m2: the governing utilisation of every configuration
given by ω1, ω2 is recomputed with ω1 and ω2 moved by ± the frequency uncertainty. Checked
here against independent runs of the engine with the moved frequencies as input.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import pytest

from loadcheck import engine
from loadcheck.crane import pendulum_frequency_rad_s
from loadcheck.dynamics.vibration_model import identify_one
from loadcheck.inputs import read_input
from loadcheck.plausibility import SENSITIVITY_LIMIT
from loadcheck.plugin_manager import load_plugins
from loadcheck.results import LoadSummary

METHOD = "stoelzner2020"


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def _run(registry, write_json, data: dict[str, Any], name: str = "crane.json",
         binding: str | None = METHOD) -> LoadSummary:
    data = copy.deepcopy(data)
    data["design"]["proof_method"] = binding
    data["design"]["static_acceleration_basis"] = "stated_mean"
    return engine.run(read_input(write_json(data, name), registry, {}), registry,
                      method_ids=[METHOD, "iso8686-3:2018"])


def _moved_runs(registry, write_json, data: dict[str, Any]) -> list[float]:
    """The governing utilisation of four independent runs, ω1 and ω2 each moved by ±2 %."""
    moved = []
    for field in ("omega1_rad_s", "omega2_rad_s"):
        for sign in (-1, 1):
            changed = copy.deepcopy(data)
            changed["configurations"][0][field] *= 1 + sign * 0.02
            moved.append(_governing(_run(registry, write_json, changed,
                                         f"{field}{sign}.json")))
    return moved


def _governing(summary: LoadSummary) -> float:
    values = [v for v in summary.method_results(METHOD).governing_value if v is not None]
    return max(values) / summary.crane.design.phi5_assumed


def test_moved_frequencies_are_recomputed_as_an_independent_run_gives_them(
        registry, write_json, two_mass_data):
    summary = _run(registry, write_json, two_mass_data)
    [record] = [r for r in summary.frequency_sensitivity if r.method == METHOD]
    assert record.uncertainty == pytest.approx(0.02)
    assert record.utilisation == pytest.approx(_governing(summary))
    moved = _moved_runs(registry, write_json, two_mass_data)
    assert record.utilisation_low == pytest.approx(min([*moved, record.utilisation]))
    assert record.utilisation_high == pytest.approx(max([*moved, record.utilisation]))
    assert record.spread == pytest.approx(
        (record.utilisation_high - record.utilisation_low) / record.utilisation)
    assert {r.method for r in summary.frequency_sensitivity} == {METHOD}  # the binding one
    rigid = _run(registry, write_json, two_mass_data, "rigid.json", "iso8686-3:2018")
    assert [r.spread for r in rigid.frequency_sensitivity] == [0]  # it knows no frequency
    informative = _run(registry, write_json, two_mass_data, "none.json", None)
    assert informative.frequency_sensitivity == []


def test_a_spread_above_the_limit_is_warned_on_the_configurations_cases(
        registry, write_json, two_mass_data):
    data = copy.deepcopy(two_mass_data)
    data["analysis"] = {"frequency_uncertainty": 0.08}
    summary = _run(registry, write_json, data)
    [record] = [r for r in summary.frequency_sensitivity if r.method == METHOD]
    warned = [w for w in summary.method_results(METHOD).warnings
              if "governing utilisation" in w.message]
    assert (record.spread > SENSITIVITY_LIMIT) == bool(warned)
    if warned:
        assert warned[0].cases == [0] and "± 8%" in warned[0].message


def test_no_sensitivity_and_no_warning_for_a_structure_given_by_stiffness_and_mass(
        registry, write_json, two_mass_data):
    """A light load on a stiff structure: ω1 within 1 % of √(g/l), given by k2, m2 —
    eqs. 5–6 are never inverted, so nothing is warned (the old 5 % band fired here)."""
    data = copy.deepcopy(two_mass_data)
    c = data["configurations"][0]
    limit = pendulum_frequency_rad_s(c["rope_length_m"])
    k2, m2 = identify_one(c["load_kg"], c["rope_length_m"], 0.995 * limit, 1.5 * limit)
    for key in ("omega1_rad_s", "omega2_rad_s"):
        del c[key]
    c.update(structure_stiffness_n_per_m=k2, structure_mass_kg=m2)
    summary = _run(registry, write_json, data)
    assert summary.frequency_sensitivity == []
    texts = [*summary.warnings, *(w.message for r in summary.results for w in r.warnings)]
    assert not any("√(g/l)" in t or "frequency uncertainty" in t for t in texts)


def test_a_move_across_the_pendulum_frequency_is_left_out_and_said(
        registry, write_json, two_mass_data):
    data = copy.deepcopy(two_mass_data)
    c = data["configurations"][0]
    c["omega1_rad_s"] = 0.99 * pendulum_frequency_rad_s(c["rope_length_m"])
    summary = _run(registry, write_json, data)
    [record] = [r for r in summary.frequency_sensitivity if r.method == METHOD]
    assert record.left_out == ["ω1 +2%"]
    assert math.isfinite(record.spread)
    texts = [w.message for w in summary.method_results(METHOD).warnings]
    assert any("ω1 +2%" in t for t in texts)


def test_approval_dates_in_the_input_are_ignored_with_a_warning(
        registry, write_json, two_mass_data):
    data = copy.deepcopy(two_mass_data)
    data["crane"].update(approved_by="C. Approver", approved_date="2026-12-04")
    summary = _run(registry, write_json, data)
    assert any("date for approved" in w and "ignored" in w for w in summary.warnings)
    plain = _run(registry, write_json, two_mass_data, "plain.json")
    assert not any("ignored" in w for w in plain.warnings)


def test_the_reruns_ask_for_the_checked_factors_alone_and_get_the_full_runs_values(
        registry, write_json, two_mass_data, monkeypatch):
    """The moved frequencies are rerun with no limit on the checked factors (+inf): the
    method leaves out its torque sweeps there, and the utilisation equals that of full
    runs of the moved inputs to 1e-10."""
    from loadcheck.plugins import stoelzner2020

    limits: list[float | None] = []
    torque_cases: list[int] = []
    original_torques, original_evaluate = stoelzner2020.ring_torques, engine.evaluate_cases

    def torques(cases, *args):
        torque_cases.append(len(cases))
        return original_torques(cases, *args)

    def evaluate(method, cases):
        if method.id == METHOD:
            limits.extend(c.checked_factor_limit for c in cases)
        return original_evaluate(method, cases)

    monkeypatch.setattr(stoelzner2020, "ring_torques", torques)
    monkeypatch.setattr(engine, "evaluate_cases", evaluate)
    summary = _run(registry, write_json, two_mass_data)
    drives = len(two_mass_data["drives"])
    # the run's own cases without a limit, then the four moves' with +inf, no torques
    assert limits == [None] * drives + [math.inf] * (4 * drives)
    assert sum(torque_cases) == drives
    monkeypatch.undo()
    [record] = [r for r in summary.frequency_sensitivity if r.method == METHOD]
    moved = _moved_runs(registry, write_json, two_mass_data)
    assert record.utilisation_low == pytest.approx(min([*moved, record.utilisation]),
                                                   rel=1e-10)
    assert record.utilisation_high == pytest.approx(max([*moved, record.utilisation]),
                                                    rel=1e-10)
