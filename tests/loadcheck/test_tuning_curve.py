"""The tuning curve by branch and bound (`loadcheck.tuning._BoundedCurve`, the default of
``loadcheck tune``) against the exact curve (``--exact-curve``): the same answer, exact
points equal to the exact curve's, every lower bound at most the exact value."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import loadcheck
from loadcheck import hookimpl, tuning
from loadcheck.cli import main
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import Column, LoadedInput, MethodDescriptor, MethodResult
from loadcheck.plugin_manager import load_plugins
from tests.loadcheck.test_tuning import _crane_data, _jerk_drive, _run_factors

EXAMPLE_JSON = Path(__file__).resolve().parents[2] / "templates" / "example-crane.json"


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def _loaded(data) -> LoadedInput:
    return LoadedInput(crane=CraneDefinition.model_validate(data), file_name="crane.json",
                       sha256="0" * 64, reader="json")


def _answer(d: tuning.DriveTuning) -> tuple:
    """What a drive's tuning decides and reports (the curve's values aside)."""
    return (d.feasible_jerk_times_s, d.jerk_time_s, d.governing_factor,
            d.governing_configuration, d.governing_jerk_time_s, d.problems,
            [p.feasible for p in d.curve])


def assert_bounded_is_exact(bounded: tuning.Tuning, exact: tuning.Tuning) -> int:
    """The bounded tuning answers as the exact one; its exact points are the exact curve's
    (bit for bit) and its other points lower bounds, infeasible. Returns the number of
    lower-bound points."""
    assert bounded.curve == "bounded" and exact.curve == "exact"
    assert all(p.exact for d in exact.drives for p in d.curve)
    bounds = 0
    for b, e in zip(bounded.drives, exact.drives, strict=True):
        assert _answer(b) == _answer(e)
        for p, q in zip(b.curve, e.curve, strict=True):
            assert p.jerk_time_s == q.jerk_time_s
            if p.exact:
                assert p == q
            else:
                bounds += 1
                assert not p.feasible and not q.feasible
                assert p.governing_factor <= q.governing_factor  # a lower bound
                assert p.governing_factor > bounded.target
        if not b.feasible and b.governing_jerk_time_s is not None:  # the winner is exact
            k = [p.jerk_time_s for p in b.curve].index(b.governing_jerk_time_s)
            assert b.curve[k].exact
    return bounds


# --------------------------------------------------------------------------- random cranes


def _random_crane(example_data, seed: int) -> dict:
    """A random crane: 5 configurations (ω1 < √(g/l) < ω2), 3 drives with t_a of 2–8 s
    (t_j grids of 20–80 jerk-limited variants), a small damping."""
    rng = np.random.default_rng(seed)
    data = dict(example_data)
    data.pop("working_range", None)
    data["analysis"] = {"damping_ratio": float(rng.choice([0.0, 0.03])),
                        "coast_times_s": [0.0, 5.0, 10.0]}
    configurations = []
    for k in range(5):
        rope = float(rng.uniform(0.7, 20.0))
        pendulum = math.sqrt(9.81 / rope)
        configurations.append({
            "name": f"random {k}", "load_kg": float(rng.uniform(2e3, 12e3)),
            "radius_m": float(rng.uniform(10.0, 60.0)), "rope_length_m": rope,
            "omega1_rad_s": float(pendulum * rng.uniform(0.4, 0.9)),
            "omega2_rad_s": float(pendulum * rng.uniform(1.2, 3.0))})
    data["configurations"] = configurations
    data["drives"] = [{"name": f"drive {k}", "speed_rad_s": float(speed),
                       "acceleration_rad_s2": float(speed / rng.uniform(2.0, 8.0))}
                      for k, speed in enumerate(rng.uniform(0.01, 0.04, size=3))]
    return data


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_bounded_curve_gives_the_exact_curves_answer_on_random_cranes(
        example_data, registry, seed):
    """Random cranes (the vibration model; no t_j reaches the target, the answer is the
    smallest largest factor): the same answers as the exact curve, each lower bound at
    most the exact value. Feasible intervals: the table method below."""
    loaded = _loaded(_random_crane(example_data, seed))
    kwargs = {"target": 1.1, "check": False, "search_acceleration_time": False}
    exact = tuning.tune(loaded, registry, exact_curve=True, **kwargs)
    bounded = tuning.tune(loaded, registry, **kwargs)
    assert assert_bounded_is_exact(bounded, exact) > 0  # the test says something


def test_the_bounded_curve_gives_the_exact_curves_answer_on_the_example(registry):
    """The bundled example's 8 configurations × 7 drives (606 jerk times; its working
    range's 188 configurations are left to tests/benchmarks/bench_tuning.py: the exact
    curve takes about a minute there)."""
    data = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    data.pop("working_range")
    loaded = _loaded(data)
    kwargs = {"check": False, "search_acceleration_time": False}
    exact = tuning.tune(loaded, registry, exact_curve=True, **kwargs)
    bounded = tuning.tune(loaded, registry, **kwargs)
    assert assert_bounded_is_exact(bounded, exact) > 500  # most points bounds
    assert not any(d.feasible for d in exact.drives)


def test_the_exact_curve_is_the_run_of_every_configuration(example_data, registry):
    """``exact_curve``: every point is the largest governing factor over the
    configurations that `engine.run` gives for that jerk time (an independent path)."""
    data = _crane_data(example_data, [0, 4], [4])
    result = tuning.tune(_loaded(data), registry, target=2.4, exact_curve=True, check=False,
                         search_acceleration_time=False)
    points = result.drives[0].curve[::9]
    base = data["drives"][0]
    factors = _run_factors(data, [_jerk_drive(base, p.jerk_time_s, f"t_j {p.jerk_time_s}")
                                  for p in points], registry)
    for point, value in zip(points, factors, strict=True):
        assert point.exact
        assert point.governing_factor == pytest.approx(value, rel=1e-9)


# --------------------------------------------------------------------------- ties

TABLE_ID = "table"


class _TablePlugin:
    """A method whose factor is a table over (configuration, jerk-time grid index), on the
    static basis of the stated ω̇ exactly (the core scales a method's factor by a_max over
    that basis: the factor returned is the one that scales to the table's value in floating
    point), the same at every t_B; `fail_at` (configuration, index) raises."""

    def __init__(self, table: np.ndarray, fail_at: tuple[int, int] | None = None):
        self.table = table
        self.fail_at = fail_at

    @hookimpl
    def loadcheck_register_methods(self, register) -> None:
        source = "a test double"
        register(MethodDescriptor(
            id=TABLE_ID, standard="Table", edition="2031",
            title="factors from a table (a test double)", clauses=("§1",),
            evaluate=self.evaluate, source_document=source,
            factors={"phi_table": Column("1", "made-up factor", source_document=source,
                                         clause="§1"),
                     "phi_c": Column("1", "on centrifugal forces", source_document=source,
                                     clause="§2")},
            roles={"structure_inertia": "phi_table", "load_inertia": "phi_table",
                   "centrifugal": "phi_c"},
            checked=("phi_table",)))

    def evaluate(self, cases):
        out = []
        for case in cases:
            c = int(case.configuration.name.removeprefix("c"))
            k = round((case.drive.jerk_time_s or 0.0) / tuning.JERK_STEP_S)
            if (c, k) == self.fail_at:
                raise ValueError(f"no value at c{c}, t_j index {k}")
            stated = next(d for d in case.crane.drives if d.name == case.drive.name)
            ratio = case.drive.largest_acceleration_rad_s2 / stated.acceleration_rad_s2
            factor = _scaling_to(float(self.table[c, k]), ratio)
            assert factor is not None  # the table is `_reachable`
            out.append(MethodResult(case, factors={"phi_table": factor, "phi_c": 1.0}))
        return out


def _scaling_to(value: float, ratio: float) -> float | None:
    """The float f with f·ratio == value in floating point (near value/ratio), or None."""
    f = value / ratio
    for _ in range(8):
        if f * ratio == value:
            return f
        f = np.nextafter(f, math.inf if f * ratio < value else -math.inf)
    return None


def _reachable(table: np.ndarray, ratios: list[float]) -> np.ndarray:
    """The table with each value moved by the fewest ulps to one that every jerk time's
    basis ratio reaches (`_scaling_to`): equal values stay equal, at every t_j."""
    out = table.copy()
    for value in np.unique(table).tolist():
        up = down = value
        while True:
            found = next((v for v in (up, down)
                          if all(_scaling_to(v, r) is not None for r in ratios)), None)
            if found is not None:
                break
            up, down = float(np.nextafter(up, math.inf)), float(np.nextafter(down, -math.inf))
        out[table == value] = found
    return out


def _table_crane(example_data, configurations: int) -> tuple[dict, list[float]]:
    """One drive (t_a = 1 s) and the configuration names c0 …; the basis ratio a_max/ω̇
    of each jerk time of its grid."""
    data = dict(example_data)
    data.pop("working_range", None)
    data["configurations"] = [dict(example_data["configurations"][0], name=f"c{k}")
                              for k in range(configurations)]
    data["drives"] = [{"name": "d", "speed_rad_s": 0.02, "acceleration_rad_s2": 0.02 / 1.0}]
    drive = CraneDefinition.model_validate(data).drives[0]
    return data, [tuning.drive_variant(drive, t_j).largest_acceleration_rad_s2
                  / drive.acceleration_rad_s2 for t_j in tuning.jerk_time_grid(drive)]


def _tied_table(n: int) -> np.ndarray:
    """4 configurations × n jerk times: the smallest largest factor 2.0 at index 1 (two
    configurations, c1 and c2, tied there) and at the middle index (the bounded curve's
    first exact point), larger elsewhere; the other configurations below."""
    rng = np.random.default_rng(5)
    table = rng.uniform(1.2, 1.9, size=(4, n))
    for k in range(n):
        table[k % 4, k] = rng.uniform(2.1, 3.0)
    table[:, 1] = [1.5, 2.0, 2.0, 1.7]
    table[:, n // 2] = [1.6, 1.8, 1.9, 2.0]
    table[:, 3] = [2.0, 2.6, 1.5, 1.5]  # a lower bound of 2.0 at the first configuration
    return table


def test_ties_go_to_the_shorter_jerk_time_and_the_first_configuration(example_data):
    """Two jerk times tie for the smallest largest factor, the later one computed first
    (the middle); at the earlier one two configurations tie: the answer is the exact
    curve's (the shorter t_j, the first configuration), as `np.nanargmin` and `argmax`."""
    data, ratios = _table_crane(example_data, 4)
    n = len(ratios)
    table = _reachable(_tied_table(n), ratios)
    tie = float(table[1, 1])
    registry = load_plugins(extra_plugins=[("table", _TablePlugin(table))], strict=True)
    loaded = _loaded(data)
    for target, feasible in ((1.5, False), (tie, True)):
        kwargs = {"method_id": TABLE_ID, "target": target, "check": False,
                  "search_acceleration_time": False}
        exact = tuning.tune(loaded, registry, exact_curve=True, **kwargs)
        bounded = tuning.tune(loaded, registry, **kwargs)
        curve = [p.governing_factor for p in exact.drives[0].curve]
        assert curve == table.max(axis=0).tolist()  # the table, bit for bit
        assert curve.count(tie) == 2 and min(curve) == tie == table[2, 1]  # the ties
        assert assert_bounded_is_exact(bounded, exact) > 0
        drive = bounded.drives[0]
        assert drive.feasible == feasible
        if feasible:  # factor 2.0 = target: feasible, each a run of one grid value
            assert drive.jerk_time_s == drive.curve[1].jerk_time_s
        else:
            assert drive.governing_jerk_time_s == drive.curve[1].jerk_time_s
            assert drive.governing_factor == tie
            assert drive.governing_configuration == "c1"


@pytest.mark.parametrize("seed", range(8))
def test_random_tables_with_ties_and_feasible_intervals(example_data, seed):
    """Random factor tables on a 0.25 grid (ties everywhere: between configurations,
    between jerk times, at the target), smooth in t_j and with a dip, at targets that
    leave none, some or most t_j feasible: the bounded curve answers as the exact one."""
    rng = np.random.default_rng(seed)
    data, ratios = _table_crane(example_data, 6)
    n = len(ratios)
    k = np.arange(n)
    dip = rng.uniform(0, n)
    base = 1.5 + 1.1 * np.abs(k - dip) / n  # at most 3 with the noise: a target
    table = np.round((base[None, :] + rng.uniform(-0.8, 0.4, size=(6, n))) * 4) / 4
    table = _reachable(np.clip(table, 1.0, None), ratios)
    registry = load_plugins(extra_plugins=[("table", _TablePlugin(table))], strict=True)
    loaded = _loaded(data)
    largest = table.max(axis=0)
    bounds, feasible = [], []
    for target in (1.0, float(np.median(largest)), float(largest.max())):
        kwargs = {"method_id": TABLE_ID, "target": target, "check": False,
                  "search_acceleration_time": False}
        exact = tuning.tune(loaded, registry, exact_curve=True, **kwargs)
        assert [p.governing_factor for p in exact.drives[0].curve] == largest.tolist()
        bounds.append(assert_bounded_is_exact(tuning.tune(loaded, registry, **kwargs), exact))
        feasible.append(exact.drives[0].feasible)
    assert feasible == [False, True, True] and bounds[0] > 0 and bounds[2] == 0


def test_a_failure_the_bounded_curve_meets_computes_the_drive_in_full(example_data):
    """The method fails on one case of the first exact point: that drive is computed in
    full, so its problems and curve are the exact curve's."""
    data, ratios = _table_crane(example_data, 4)
    n = len(ratios)
    table = _reachable(_tied_table(n), ratios)
    plugin = _TablePlugin(table, fail_at=(2, n // 2))
    registry = load_plugins(extra_plugins=[("table", plugin)], strict=True)
    kwargs = {"method_id": TABLE_ID, "target": 1.5, "check": False,
              "search_acceleration_time": False}
    exact = tuning.tune(_loaded(data), registry, exact_curve=True, **kwargs)
    bounded = tuning.tune(_loaded(data), registry, **kwargs)
    assert len(exact.problems) == 1 and "no value at c2" in exact.problems[0]
    assert bounded.problems == exact.problems
    assert bounded.drives[0].curve == exact.drives[0].curve  # every point exact
    assert bounded.drives[0].curve[n // 2].governing_factor is None  # the failed t_j


# --------------------------------------------------------------------------- output


def test_the_json_and_the_summary_say_which_points_are_lower_bounds(example_data,
                                                                    write_json, tmp_path,
                                                                    capsys):
    data = dict(example_data)
    data.pop("working_range", None)
    data["configurations"] = example_data["configurations"][:3]
    data["drives"] = example_data["drives"][:1]
    source = write_json(data)
    answers = {}
    for name, extra in (("bounded", []), ("exact", ["--exact-curve"])):
        out = tmp_path / f"{name}.json"
        code = main(["tune", str(source), "--json", str(out), "--quiet", *extra])
        assert code == 1  # no t_j reaches the example's Φ5 = 1.5
        answers[name] = json.loads(out.read_text(encoding="utf-8"))
        printed = capsys.readouterr().out
        if name == "bounded":
            assert "lower bounds (≥)" in printed
            assert "failures looked for in the cases computed only" in printed
        else:
            assert "tuning curves: exact at every t_j" in printed
    bounded, exact = answers["bounded"], answers["exact"]
    assert bounded["tuning_curves"] == "bounded" and exact["tuning_curves"] == "exact"
    b, e = bounded["drives"][0]["tuning_curve"], exact["drives"][0]["tuning_curve"]
    assert set(e["governing_factor_is"]) == {"exact"}
    kinds = b["governing_factor_is"]
    assert "lower bound" in kinds and "exact" in kinds
    for kind, low, value in zip(kinds, b["governing_factor"], e["governing_factor"],
                                strict=True):
        assert low == value if kind == "exact" else low <= value
    assert any(n.startswith("Tuning curves: exact (every configuration computed) at the "
                            "feasible") for n in bounded["notes"])
    for key in ("jerk_time_s", "feasible_jerk_times_s", "governing_factor",
                "governing_configuration", "governing_jerk_time_s",
                "at_acceleration_time_needed"):
        assert bounded["drives"][0][key] == exact["drives"][0][key]
    from_python = loadcheck.tune(loadcheck.read(source), exact_curve=True)  # the API's
    assert from_python.curve == "exact"
    assert [p.governing_factor for p in from_python.drives[0].curve] == e["governing_factor"]
