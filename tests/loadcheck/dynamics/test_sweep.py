"""The columnar coast-time sweep (`loadcheck.dynamics.sweep`): each case's rows, its
worst t_B and the missed-worst warning, checked case by case against plain Python."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from loadcheck.plugins.stoelzner2020 import vibration_model_sweeps

from loadcheck.configurations import configurations_of
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import Case
from loadcheck.dynamics.sweep import segment_argmax
from loadcheck.dynamics.vibration_model import STRUCTURE
from loadcheck.testing import example_crane


def test_segment_argmax_is_the_first_largest_of_each_segment():
    rng = np.random.default_rng(4)
    sizes = rng.integers(1, 7, 300)
    starts = np.concatenate([[0], np.cumsum(sizes)])
    values = rng.integers(0, 4, starts[-1]).astype(float)  # many ties
    values[rng.integers(0, values.size, 20)] = np.nan
    found = segment_argmax(values, starts)
    assert found.size == sizes.size
    for i, (a, b) in enumerate(itertools.pairwise(starts)):
        part = values[a:b]
        assert found[i] == a + int(np.argmax(part))  # numpy: the first NaN, else first max


def test_segment_argmax_refuses_an_empty_segment():
    with pytest.raises(ValueError, match="at least one listed coast time"):
        segment_argmax(np.array([1.0, 2.0]), np.array([0, 2, 2]))


def _crane_with(coast_times_s: list[float], search: str = "discrete") -> CraneDefinition:
    data = example_crane(working_range=False).model_dump(mode="json", exclude_none=True)
    data["analysis"]["coast_times_s"] = coast_times_s
    data["analysis"]["coast_time_search"] = search
    return CraneDefinition.model_validate(data)


def test_a_batch_of_cases_with_different_listed_coast_times_keeps_each_case_its_own():
    short = _crane_with([0.0, 5.0])
    long = _crane_with([0.0, 2.0, 4.0, 8.0, 16.0], search="continuous")
    cases = []
    for crane in (short, long, short):
        cases += [Case(crane, c, d) for c in configurations_of(crane)[:2] for d in crane.drives[:2]]
    _, together = vibration_model_sweeps(cases)
    worst = together.worst()
    for i, case in enumerate(cases):
        _, alone = vibration_model_sweeps([case])
        one = together[i]
        assert list(one.coast_times_s) == case.crane.analysis.coast_times_s
        np.testing.assert_allclose(one.q_m, alone[0].q_m, rtol=1e-12, atol=0)
        # the worst t_B by hand: the largest listed |x2|, or the continuous search's
        k = int(np.argmax(np.abs(one.q_m[:, STRUCTURE])))
        expected = (float(one.coast_times_s[k]), float(one.q_m[k, STRUCTURE]))
        if one.continuous is not None and abs(one.continuous[1][STRUCTURE]) > abs(expected[1]):
            expected = (one.continuous[0], float(one.continuous[1][STRUCTURE]))
            assert worst.continuous[i]
        assert worst.coast_time_s[i] == expected[0]
        assert worst.q[i, STRUCTURE] == expected[1]
        assert (one.continuous is not None) == (case.crane is long)
