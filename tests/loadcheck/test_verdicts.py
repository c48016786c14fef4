"""Verdicts: assumed Φ5 against the governing factors, torque against the drive limit.

The verdicts are columns over every case of a method; NaN (a case without a value) has
no verdict; the sentence of one case is made from its numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcheck.verdicts import factor_verdict, torque_verdict, verdict_message


def _one(verdict, i, value):
    return verdict.status[i], verdict.margin[i], verdict_message(
        verdict, value, verdict.status[i], verdict.margin[i])


def test_pass_fail_and_margin():
    values = np.array([1.2, 1.8, 1.5, 1.5 * (1 + 1e-12)])
    verdict = factor_verdict("phi5_load", 1.5, values)  # Φ5 assumed 1.5
    assert verdict.check == "phi5_assumed ≥ phi5_load" and verdict.limit == 1.5
    assert verdict.status == ["pass", "fail", "pass", "pass"]  # equal, and equal to 1e-9
    assert verdict.margin[0] == pytest.approx(0.25)
    assert verdict.margin[1] == pytest.approx(1.5 / 1.8 - 1)
    status, _, message = _one(verdict, 1, 1.8)
    assert status == "fail" and "does not cover phi5_load = 1.800" in message
    status, _, message = _one(verdict, 0, 1.2)
    assert "assumed Φ5 = 1.500 covers phi5_load = 1.200" in message and "+25.0%" in message


def test_a_factor_just_above_the_assumption_fails():
    (status,) = factor_verdict("phi", 1.5, np.array([1.5 * (1 + 1e-6)])).status
    assert status == "fail"


def test_drive_torque_limit():
    verdict = torque_verdict("slewing_torque_rigid_nm", 50000.0,
                             np.array([57000.0, 45000.0, -57000.0]))
    # braking reverses the torque: its magnitude counts (a signed comparison would pass it)
    assert verdict.status == ["fail", "pass", "fail"]
    assert verdict.margin[0] == pytest.approx(50000 / 57000 - 1)
    assert verdict.margin[1] == pytest.approx(50000 / 45000 - 1)
    assert verdict.margin[2] == pytest.approx(50000 / 57000 - 1)
    status, _, message = _one(verdict, 0, 57000.0)
    assert status == "fail" and "57.0 kN·m" in message and "50.0 kN·m" in message
    assert "rigid-body" in message
    design = torque_verdict("slewing_torque_design_nm", 50000.0, np.array([40000.0]))
    assert design.check == "design slewing torque ≤ drive_torque_limit_nm"
    assert design.status == ["pass"]
    assert "the design slewing torque is 40.0 kN·m" in _one(design, 0, 40000.0)[2]


def test_a_negative_factor_counts_by_its_magnitude():
    verdict = factor_verdict("phi5_load", 1.5, np.array([-1.8, -0.5]))
    assert verdict.status == ["fail", "pass"]
    assert "by its magnitude" in _one(verdict, 0, -1.8)[2]
    assert verdict.margin[0] == pytest.approx(1.5 / 1.8 - 1)


def test_a_case_without_a_value_has_no_verdict():
    verdict = factor_verdict("phi", 1.5, np.array([math.nan, 2.0]))
    assert verdict.status == [None, "fail"]
    assert verdict.margin[0] is None  # JSON null, not NaN
    torque = torque_verdict("slewing_torque_design_nm", 1.0, np.array([math.nan]))
    assert torque.status == [None] and torque.margin == [None]


def test_a_zero_factor_passes_without_a_margin():
    verdict = factor_verdict("phi", 1.5, np.array([0.0]))
    assert verdict.status == ["pass"] and verdict.margin == [None]
