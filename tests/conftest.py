"""Shared fixtures: the bundled example crane and a small two-mass crane for hand checks."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parent.parent
EXAMPLE_JSON = REPO / "templates" / "example-crane.json"


@pytest.fixture
def example_data() -> dict[str, Any]:
    """The bundled example crane as a JSON object (a fresh copy per test)."""
    return json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))


TWO_MASS_CRANE: dict[str, Any] = {
    "schema_version": "1",
    "crane": {"manufacturer": "Hand Check", "model": "two-mass", "type": "top_slewing"},
    "masses": {
        "items": [
            {"name": "jib", "mass_kg": 10000.0, "radius_m": 30.0},
            {"name": "counterweight", "mass_kg": 20000.0, "radius_m": -10.0},
        ],
        "drive_inertia_kg_m2": 50000.0,
    },
    "drives": [{"name": "slow", "speed_rad_s": 0.02, "acceleration_rad_s2": 0.004}],
    "configurations": [
        {
            "name": "2 t at 40 m",
            "load_kg": 2000.0,
            "radius_m": 40.0,
            "rope_length_m": 10.0,
            "omega1_rad_s": 0.9,
            "omega2_rad_s": 2.0,
        }
    ],
    "design": {"phi5_assumed": 1.5},
}


@pytest.fixture
def two_mass_data() -> dict[str, Any]:
    """A crane small enough to check by hand: two mass items, one drive, one position."""
    return copy.deepcopy(TWO_MASS_CRANE)


@pytest.fixture
def write_json(tmp_path: Path):
    """Write a JSON object to a file in tmp_path and return its path."""

    def write(data: Any, name: str = "crane.json") -> Path:
        path = tmp_path / name
        path.write_text(json.dumps(data, ensure_ascii=False), encoding="utf-8")
        return path

    return write
