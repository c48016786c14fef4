"""Decisions instead of values (`Case.checked_factor_limit`, the sweep's ``decided_above``):
what ``loadcheck tune`` asks when it only needs to know whether a case stays within the
target. Within the limit the checked factors are the exact search's, to the bit; over it,
a factor above the limit comes back."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcheck import engine
from loadcheck.configurations import configurations_of
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import Case
from loadcheck.plugin_manager import load_plugins

METHOD = "stoelzner2020"


@pytest.fixture(scope="module")
def method():
    return load_plugins().methods[METHOD].descriptor


def _cases(example_data, seed: int, damping: float) -> list[Case]:
    """The example's explicit configurations × random jerk-limited and rectangular drives,
    the coast times searched continuously from 0 to 12 s."""
    rng = np.random.default_rng(seed)
    data = dict(example_data)
    data.pop("working_range", None)
    data["analysis"] = {"damping_ratio": damping, "coast_times_s": [0.0, 4.0, 8.0, 12.0],
                        "coast_time_search": "continuous"}
    drives = []
    for k in range(3):
        speed = float(rng.uniform(0.01, 0.04))
        t_a = float(rng.uniform(2.0, 8.0))
        drive = {"name": f"drive {k}", "speed_rad_s": speed, "acceleration_rad_s2": speed / t_a}
        if k:
            drive.update(profile="jerk_limited", jerk_time_s=round(float(
                rng.uniform(0.05, t_a / 2 - 0.01)), 2))
        drives.append(drive)
    data["drives"] = drives
    crane = CraneDefinition.model_validate(data)
    return [Case(crane=crane, configuration=c, drive=d)
            for c in configurations_of(crane) for d in crane.drives]


def _limited(cases: list[Case], limits) -> list[Case]:
    return [Case(crane=c.crane, configuration=c.configuration, drive=c.drive,
                 checked_factor_limit=float(limit)) for c, limit in zip(cases, limits,
                                                                         strict=True)]


@pytest.mark.parametrize("seed, damping", [(0, 0.0), (1, 0.03), (2, 0.0)])
def test_within_the_limit_exact_over_it_above(example_data, method, seed, damping):
    """Limits just below, at and above each case's exact largest checked factor (and far
    from it): every case within its limit gets the exact factors; every other case a
    checked factor above its limit."""
    cases = _cases(example_data, seed, damping)
    exact = engine.evaluate_cases(method, cases).governing_values(method.checked)
    largest = exact.max(axis=1)
    assert np.all(np.isfinite(largest))
    rng = np.random.default_rng(seed + 100)
    for relative in (0.999, 1.0, 1.001, 0.9, 1.1, None):
        if relative is None:
            limits = largest * rng.uniform(0.95, 1.05, size=largest.size)
        else:
            limits = largest * relative
        answers = engine.evaluate_cases(method, _limited(cases, limits))
        got = answers.governing_values(method.checked)
        within = largest <= limits
        assert np.array_equal(got[within], exact[within])
        assert np.all(got[~within].max(axis=1) > limits[~within])
        # a decision never reports more than the case's exact factor
        assert np.all(got[~within] <= exact[~within] * (1 + 1e-12))
        if relative == 0.9:
            assert (~within).all()


def test_an_infinite_limit_is_the_exact_search_without_the_quantities(example_data, method):
    cases = _cases(example_data, 3, 0.0)
    exact = engine.evaluate_cases(method, cases)
    limited = engine.evaluate_cases(method, _limited(cases, [math.inf] * len(cases)))
    assert np.array_equal(limited.governing_values(method.checked),
                          exact.governing_values(method.checked))
    # the tuner needs no quantity but the worst t_B of each (where it looks first in a
    # neighbouring case): no other is computed (the slewing-ring torque costs a search)
    worst_t_b = {"coast_time_s", "coast_time_load_peak_s"}
    assert all(set(b.quantities) == worst_t_b for b in limited.batches)
    assert any("slewing_ring_torque_nm" in b.quantities for b in exact.batches)
    for name in worst_t_b:  # the same with or without the limit
        got, want = (np.full(len(cases), np.nan) for _ in range(2))
        for answers, out in ((limited, got), (exact, want)):
            for b in answers.batches:
                out[b.position] = b.quantities[name]
        assert np.array_equal(got, want)


def test_mixed_batches_answer_each_case_as_asked(example_data, method):
    """Cases with and without a limit in one batch: each gets what it asked for."""
    cases = _cases(example_data, 4, 0.03)
    exact = engine.evaluate_cases(method, cases).governing_values(method.checked)
    mixed = [c if k % 2 else _limited([c], [0.5])[0] for k, c in enumerate(cases)]
    got = engine.evaluate_cases(method, mixed).governing_values(method.checked)
    assert np.array_equal(got[1::2], exact[1::2])
    assert np.all(got[0::2].max(axis=1) > 0.5)


@pytest.mark.parametrize("seed, damping", [(5, 0.0), (6, 0.03)])
def test_one_coast_time_bounds_the_searched_factors_from_below(example_data, method, seed,
                                                              damping):
    """What the tuner's screen rests on: at any one t_B of the searched range, the factors
    on the inertia forces (Φ5,s and Φ5,p,peak, each the largest over t_B of its own peak)
    are at most the continuous search's, and at the search's own worst t_B equal to it."""
    from loadcheck import tuning

    cases = _cases(example_data, seed, damping)
    exact = engine.evaluate_cases(method, cases)
    worst = {name: np.full(len(cases), np.nan) for name in ("coast_time_s",
                                                             "coast_time_load_peak_s")}
    for b in exact.batches:
        for name, out in worst.items():
            out[b.position] = b.quantities[name]
    evaluate = tuning._Evaluator(method, cases[0].crane)  # factors on the static basis
    pairs = [(c.configuration, c.drive) for c in cases]
    full = evaluate(pairs).values
    ratio = np.array([evaluate.basis_ratio(c, d) for c, d in pairs])
    np.testing.assert_array_equal(full, exact.governing_values(method.checked) * ratio[:, None])
    rng = np.random.default_rng(seed)
    low, high = evaluate.coast_time_range_s
    columns = tuning.screened_columns(method)
    assert [method.checked[k] for k in columns] == ["phi5_structure", "phi5_load_peak"]
    for times in ([(float(t),) for t in rng.uniform(low, high, size=len(cases))],
                  [tuple(sorted({float(a), float(b)})) for a, b in
                   zip(worst["coast_time_s"], worst["coast_time_load_peak_s"], strict=True)]):
        got = evaluate(pairs, decide_above=math.inf, coast_times_s=times).values
        assert np.all(got[:, columns] <= full[:, columns] * (1 + 1e-12))
    # at both worst t_B the search's own factors come back (to rounding)
    np.testing.assert_allclose(got[:, columns], full[:, columns], rtol=1e-9)
