"""A budget that bounds what it claims (issue 24, point 2): everything that scales is
counted, at most 1,000 mass items, the memory limit enforced during the run, and tune
with the same limits and an estimate."""

from __future__ import annotations

import json

import pytest

from loadcheck import budget, engine
from loadcheck.cli import main
from loadcheck.crane import CraneDefinition
from loadcheck.errors import LimitError
from loadcheck.testing import example_input, load_registry


def _items(data, count):
    items = data["masses"]["items"]
    data["masses"]["items"] = [dict(items[i % len(items)], name=f"item {i}")
                               for i in range(count)]
    return data


def _write(tmp_path, data, name="crane.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def test_more_than_1000_mass_items_are_refused(tmp_path, example_data, capsys):
    path = _write(tmp_path, _items(example_data, 1001))
    assert main(["validate", str(path)]) == 2
    assert "masses.items" in capsys.readouterr().err


def test_mass_items_count_in_work_and_memory(example_data):
    few = CraneDefinition.model_validate(_items(json.loads(json.dumps(example_data)), 8))
    many = CraneDefinition.model_validate(_items(example_data, 1000))
    methods = ["a:1", "b:1", "c:1", "d:1"]
    small, large = budget.estimate(few, methods), budget.estimate(many, methods)
    assert large.cases == small.cases
    # measured: 1,316 cases × 4 methods, 1,000 items instead of 8: 840 MB and 7.6 s more
    assert large.memory_bytes - small.memory_bytes >= 0.8e9
    assert (large.work - small.work) * budget.SECONDS_PER_WORK >= 7.0
    assert "1,000 mass items" in large.driver


def test_listed_coast_times_count_in_memory(tmp_path, example_data, capsys):
    """The audit's 100,000 listed t_B (estimate 3.4 GB, 8.0 GB peak) and the measured
    20,000 (8.7 GB peak over 56 cases) are refused up front under the default 4 GB."""
    example_data.pop("working_range")
    for count in (20_000, 100_000):
        example_data["analysis"]["coast_times_s"] = [i * 3600 / count for i in range(count)]
        example_data["analysis"]["duration_s"] = 3600
        assert main(["validate", str(_write(tmp_path, example_data))]) == 2
        err = capsys.readouterr().err
        assert "GB of memory" in err and f"{count:,} listed coast times" in err


def test_exports_count_in_the_work(example_data):
    crane = CraneDefinition.model_validate(example_data)
    methods = ["a:1", "b:1", "c:1", "d:1"]
    none = budget.estimate(crane, methods)
    both = budget.estimate(crane, methods, exports=("csv", "xlsx"))
    # measured on this input: CSV and XLSX together 7.5 s more than the JSON alone
    assert (both.work - none.work) * budget.SECONDS_PER_WORK >= 5.0


def test_the_memory_limit_stops_a_run_between_chunks():
    loaded = example_input(working_range=False)
    registry = load_registry()
    with pytest.raises(LimitError, match="was stopped"), \
            budget.enforced(budget.Limits(max_memory_bytes=1.0)):
        engine.run(loaded, registry, ["iso8686-3:2018"])
    engine.run(loaded, registry, ["iso8686-3:2018"])  # no limit left behind


def test_a_run_over_the_memory_limit_writes_nothing(tmp_path, example_data, monkeypatch,
                                                    capsys):
    example_data.pop("working_range")
    path = _write(tmp_path, example_data)
    monkeypatch.setattr(budget, "resident_bytes", lambda: 5e9)
    out = tmp_path / "s.json"
    assert main(["run", str(path), "--json", str(out), "--quiet"]) == 2
    assert "was stopped" in capsys.readouterr().err
    assert not out.exists()


def test_tune_takes_the_limits_and_prints_its_estimate(tmp_path, example_data, capsys):
    example_data.pop("working_range")
    example_data["configurations"] = example_data["configurations"][:1]
    example_data["drives"] = example_data["drives"][:1]
    path = _write(tmp_path, example_data)
    assert main(["tune", str(path), "--dry-run", "--time-limit", "600"]) == 0
    out = capsys.readouterr().out
    assert "estimate:" in out and "jerk times" in out
    assert main(["tune", str(path), "--max-work", "1", "--json", str(tmp_path / "t.json")]) == 2
    assert "--max-work" in capsys.readouterr().err
    assert not (tmp_path / "t.json").exists()


def test_tune_takes_the_bundled_example_under_the_default_budget_but_not_its_exact_curve(
        capsys):
    """The bundled example with its working range (188 configurations × 606 jerk times):
    with the bounded tuning curve (the default) about 7,800 curve cases, estimated well
    within the default budget (measured: 18 s CPU for the whole command, load 5); its
    exact curve (``--exact-curve``, every one of the 113,928 cases: 75 s CPU measured) is
    still refused up front, as the whole tune was before."""
    from loadcheck.testing import example_crane_path

    assert main(["tune", str(example_crane_path()), "--dry-run"]) == 0
    assert "bounded curve" in capsys.readouterr().out
    assert main(["tune", str(example_crane_path()), "--dry-run", "--exact-curve"]) == 2
    assert "acceleration-time search" in capsys.readouterr().err
