"""``stoelzner2020-nmode``'s continuous t_B searches behind the Lipschitz screen
(`structure_modes.screened_search`): the same factors, torques and t_B as the searches
over the whole range; and Φ5,s at the listed t_B alone kept beside the search's."""

from __future__ import annotations

import pytest
from loadcheck.plugins import stoelzner2020_nmode as nm

from .test_stoelzner2020_nmode_quasi_static import crane_data, evaluate

VALUES = ("phi5_structure", "phi5_load", "phi5_load_peak")
TORQUES = ("slewing_ring_torque_nm", "drive_torque_nm")


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_screened_searches_give_the_whole_ranges_answers(monkeypatch, profile: str) -> None:
    data = crane_data(profile, "continuous")
    monkeypatch.setattr(nm, "SCREENED", False)
    whole = evaluate(data)
    monkeypatch.setattr(nm, "SCREENED", True)
    screened = evaluate(data)
    for a, b in zip(whole, screened, strict=True):
        for name in VALUES:
            assert b.factors[name] == pytest.approx(a.factors[name], rel=1e-9)
        for name in TORQUES:
            assert b.quantities[name] == pytest.approx(a.quantities[name], rel=1e-9)
        for name in ("coast_time_s", "coast_time_load_peak_s"):
            assert b.quantities[name] == pytest.approx(a.quantities[name], abs=1e-6)


def test_the_listed_coast_times_own_phi5_structure_is_kept() -> None:
    listed = evaluate(crane_data("rectangular", "discrete"))
    searched = evaluate(crane_data("rectangular", "continuous"))
    for a, b in zip(listed, searched, strict=True):
        assert "phi5_structure_listed" not in a.quantities
        assert b.quantities["phi5_structure_listed"] == pytest.approx(
            a.factors["phi5_structure"], rel=1e-12)
        assert b.factors["phi5_structure"] >= b.quantities["phi5_structure_listed"]


def test_without_drive_inertia_the_drive_torque_is_the_ring_torque() -> None:
    data = crane_data("rectangular", "continuous")
    with_inertia = evaluate(data)
    data["masses"]["drive_inertia_kg_m2"] = 0.0
    for a, b in zip(with_inertia, evaluate(data), strict=True):
        assert b.quantities["drive_torque_nm"] == b.quantities["slewing_ring_torque_nm"]
        assert b.quantities["t_drive_torque_s"] == b.quantities["t_ring_torque_s"]
        # the ring torque does not depend on J_drive
        assert b.quantities["slewing_ring_torque_nm"] == pytest.approx(
            a.quantities["slewing_ring_torque_nm"], rel=1e-12)
        assert abs(a.quantities["drive_torque_nm"]) > abs(a.quantities["slewing_ring_torque_nm"])
