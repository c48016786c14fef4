"""Verdicts: assumed Φ5 against the checked factors, utilisation η = demand / capacity; the
design torque against Φ5 × the rigid torque on the static basis; the drive torque limit as
a validity flag.

The verdicts are columns over every case of a method; NaN (a case without a value) has
no verdict; the sentence of one case is made from its numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcheck.verdicts import (
    drive_torque_validity,
    factor_verdict,
    torque_verdict,
    verdict_message,
)


def _one(verdict, i, value):
    return verdict.status[i], verdict.margin[i], verdict_message(
        verdict, value, verdict.status[i], verdict.margin[i], verdict.utilisation[i])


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
    assert "assumed Φ5 = 1.500 covers phi5_load = 1.200" in message
    assert "η = 0.800" in message
    assert verdict.utilisation[1] == pytest.approx(1.8 / 1.5)  # not bounded: 1.2-fold


def test_a_factor_just_above_the_assumption_fails():
    (status,) = factor_verdict("phi", 1.5, np.array([1.5 * (1 + 1e-6)])).status
    assert status == "fail"


def test_drive_torque_limit_is_validity():
    verdict = drive_torque_validity(50000.0, np.array([57000.0, 45000.0, -57000.0]))
    # braking reverses the torque: its magnitude counts (a signed comparison would pass it)
    assert verdict.kind == "validity"
    assert verdict.status == ["fail", "pass", "fail"]
    assert verdict.utilisation == pytest.approx([57 / 50, 45 / 50, 57 / 50])
    status, _, message = _one(verdict, 0, 57000.0)
    assert status == "fail" and "57.0 kN·m" in message and "50.0 kN·m" in message
    assert "cannot impose this motion" in message
    assert "cannot impose" not in _one(verdict, 1, 45000.0)[2]


def test_design_torque_against_the_rigid_torque_on_the_basis():
    """Demand 200 kN·m against Φ5 = 1.5 × 100 kN·m: η = 4/3, a 4.2-fold excess stays 4.2;
    120 kN·m passes at η = 0.8; a torque at most T_rig itself (100 kN·m) cannot fail
    (Φ5 assumed ≥ 1) and is no result."""
    verdict = torque_verdict(np.array([200e3, -420e3, 120e3, 100e3]),
                             np.array([150e3] * 4), 1.5)
    assert verdict.kind == "strength" and verdict.status == ["fail", "fail", "pass", None]
    assert verdict.utilisation == pytest.approx([4 / 3, 2.8, 0.8, None])
    assert "above Φ5 = 1.500" in _one(verdict, 0, 200e3)[2]


def test_a_negative_factor_counts_by_its_magnitude():
    verdict = factor_verdict("phi5_load", 1.5, np.array([-1.8, -0.5]))
    assert verdict.status == ["fail", "pass"]
    assert "by its magnitude" in _one(verdict, 0, -1.8)[2]
    assert verdict.margin[0] == pytest.approx(1.5 / 1.8 - 1)


def test_a_case_without_a_value_has_no_verdict():
    verdict = factor_verdict("phi", 1.5, np.array([math.nan, 2.0]))
    assert verdict.status == [None, "fail"]
    assert verdict.margin[0] is None  # JSON null, not NaN
    torque = torque_verdict(np.array([math.nan]), np.array([1.0]), 1.5)
    assert torque.status == [None] and torque.margin == [None]
    assert torque.utilisation == [None]


def test_a_zero_factor_passes_without_a_margin():
    verdict = factor_verdict("phi", 1.5, np.array([0.0]))
    assert verdict.status == ["pass"] and verdict.margin == [None]
