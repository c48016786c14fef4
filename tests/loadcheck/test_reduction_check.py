"""Issue 22 point 3: where both methods ran, stoelzner2020's results carry a warning naming
stoelzner2020-nmode and the difference in Φ5,s beyond 5 % (made in the core after the run:
one plugin cannot see another's results)."""

from __future__ import annotations

import copy
import re

import pytest

from loadcheck import api
from loadcheck.reduction_check import reduction_warnings
from loadcheck.results import ColumnTable, MethodResults
from loadcheck.validation import validate_crane

from .dynamics.detailed_crane import DetailedCrane

COAST_TIMES_S = [0.0, 2.0, 4.0, 6.0]


def _crane(crane: DetailedCrane) -> dict:
    return {
        "schema_version": "1",
        "crane": {"manufacturer": "Test", "model": "detailed", "type": "top_slewing"},
        "masses": {"items": crane.mass_table()},
        "drives": [{"name": "D", "speed_rad_s": 0.021, "acceleration_rad_s2": 0.003}],
        "configurations": [{"name": "C", "load_kg": crane.load_kg, "radius_m": crane.radius_m,
                            "rope_length_m": crane.rope_length_m,
                            "structure_modes": crane.structure_modes(6)}],
        "analysis": {"coast_times_s": COAST_TIMES_S, "coast_time_search": "discrete"},
        "design": {"phi5_assumed": 1.5},
    }


TOWER = DetailedCrane(tower_stiffness_n_per_m=1.0e5, counterweight_kg=10000.0)
"""A tower mode below the jib's: the two-mass model is −12 % off (docs/modal-input.md)."""
TORSION = DetailedCrane(torsion_stiffness_nm_per_rad=1.0e8)
"""The first mode carries 92 % of Σ Γ_i²: the two-mass model within 2 %."""


def _warnings_naming_nmode(results: MethodResults) -> list:
    return [w for w in results.warnings if "stoelzner2020-nmode's" in w.message]


def test_a_tower_mode_puts_the_difference_on_stoelzner2020s_results():
    data = _crane(TOWER)
    data["configurations"].append({**copy.deepcopy(data["configurations"][0]), "name": "C2",
                                   "load_kg": 2500.0})
    summary = api.run(validate_crane(data, "crane.json"),
                      ["stoelzner2020", "stoelzner2020-nmode"])
    paper = summary.method_results("stoelzner2020")
    extended = summary.method_results("stoelzner2020-nmode")
    two = paper.table.values[paper.roles["structure_inertia"]]
    many = extended.table.values[extended.roles["structure_inertia"]]
    warned = _warnings_naming_nmode(paper)
    assert sorted(c for w in warned for c in w.cases) == [0, 1]
    for w in warned:
        (case,) = w.cases
        difference = two[case] / many[case] - 1.0
        assert abs(difference) > 0.05
        shown = re.search(r"is ([+−-]\d+\.\d) % from stoelzner2020-nmode's (\d\.\d{4})",
                          w.message.replace("%", " %"))
        assert shown is not None, w.message
        assert float(shown.group(1).replace("−", "-")) == pytest.approx(100 * difference,
                                                                       abs=0.05)
        assert float(shown.group(2)) == pytest.approx(many[case], abs=5e-5)
    # the N-mode method's results are not given the warning meant for the reduction
    assert not _warnings_naming_nmode(extended)


def test_a_reduction_within_five_percent_is_not_warned():
    summary = api.run(validate_crane(_crane(TORSION), "crane.json"),
                      ["stoelzner2020", "stoelzner2020-nmode"])
    paper = summary.method_results("stoelzner2020")
    extended = summary.method_results("stoelzner2020-nmode")
    (a,) = paper.table.values["phi5_structure"]
    (b,) = extended.table.values["phi5_structure"]
    assert abs(a / b - 1.0) < 0.05
    assert not _warnings_naming_nmode(paper)


def test_without_the_nmode_method_nothing_is_compared():
    summary = api.run(validate_crane(_crane(TOWER), "crane.json"), ["stoelzner2020"])
    assert not _warnings_naming_nmode(summary.method_results("stoelzner2020"))


def _results(method: str, values: list[float | None], status: list[str]) -> MethodResults:
    return MethodResults.model_construct(
        method=method, roles={"structure_inertia": "phi5_structure"},
        table=ColumnTable.model_construct(columns=[], values={"phi5_structure": values}),
        status=status, warnings=[])


def test_the_limit_and_the_cases_that_cannot_be_compared():
    reduced = _results("stoelzner2020", [1.049, 1.051, 0.949, 0.5, None, float("nan"), 2.0],
                       ["ok", "ok", "ok", "error", "ok", "ok", "not_applicable"])
    detailed = _results("stoelzner2020-nmode", [1.0] * 7, ["ok"] * 7)
    warned = reduction_warnings(reduced, detailed)
    assert [w.cases for w in warned] == [[1], [2]]
    assert "+5.1%" in warned[0].message and "-5.1%" in warned[1].message
