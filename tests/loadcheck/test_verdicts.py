"""Verdicts: assumed Φ5 against the governing factors, torque against the drive limit."""

from __future__ import annotations

import pytest

from loadcheck.crane import CraneDefinition
from loadcheck.results import CaseResult, Factor, Quantity
from loadcheck.verdicts import design_verdicts


def _result(phi: float, torque: float | None = None) -> CaseResult:
    return CaseResult(
        configuration="c", drive="d", method="m",
        factors={"phi5_load": Factor(value=phi, description="d", source_document="s")},
        governing_factors=["phi5_load"],
        slewing_torque_rigid_nm=None if torque is None else Quantity(
            value=torque, unit="N·m", description="t", source_document="s"),
    )


def test_pass_fail_and_margin(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)  # Φ5 assumed 1.5
    (ok,) = design_verdicts(crane, _result(1.2))
    assert ok.status == "pass" and ok.margin == pytest.approx(0.25)
    (bad,) = design_verdicts(crane, _result(1.8))
    assert bad.status == "fail" and bad.margin == pytest.approx(1.5 / 1.8 - 1)
    assert "does not cover phi5_load = 1.800" in bad.message
    (equal,) = design_verdicts(crane, _result(1.5))
    assert equal.status == "pass"


def test_drive_torque_limit(two_mass_data):
    two_mass_data["design"]["drive_torque_limit_nm"] = 50000.0
    crane = CraneDefinition.model_validate(two_mass_data)
    _, torque = design_verdicts(crane, _result(1.0, torque=57000.0))
    assert torque.status == "fail" and "57.0 kN·m" in torque.message
    _, torque = design_verdicts(crane, _result(1.0, torque=45000.0))
    assert torque.status == "pass" and torque.margin == pytest.approx(50000.0 / 45000.0 - 1)
    # braking reverses the torque: its magnitude counts (a signed comparison would pass)
    _, torque = design_verdicts(crane, _result(1.0, torque=-57000.0))
    assert torque.status == "fail" and "57.0 kN·m" in torque.message
    assert torque.margin == pytest.approx(50000.0 / 57000.0 - 1)


def test_a_negative_factor_counts_by_its_magnitude(two_mass_data):
    crane = CraneDefinition.model_validate(two_mass_data)  # Φ5 assumed 1.5
    (verdict,) = design_verdicts(crane, _result(-1.8))
    assert verdict.status == "fail" and "by its magnitude" in verdict.message
    (verdict,) = design_verdicts(crane, _result(-0.5))
    assert verdict.status == "pass"
