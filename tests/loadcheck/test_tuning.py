"""Drive tuning (`loadcheck.tuning`, ``loadcheck tune``): closed forms, the answer fed back
into `run`, the acceleration-time search, the command line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from loadcheck import engine, hookimpl, tuning
from loadcheck.cli import main
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import Column, LoadedInput, MethodDescriptor, MethodResult
from loadcheck.dynamics import Excitation, acceleration_phase, modal_system, peak_abs
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins

# --------------------------------------------------------------------------- one mass


def _one_mass_peak(omega_n: float, excitation: Excitation, t_end: float) -> float:
    """Largest |q| of q̈ + ω_n²·q = s(t) from rest (one degree of freedom)."""
    system = modal_system(np.array([[1.0]]), np.array([[omega_n**2]]))
    return float(abs(peak_abs(system, np.array([1.0]), excitation, 0, t_end).value[0]))


@pytest.mark.parametrize("omega_n, t_j", [(2.0, 0.4), (2.0, 1.3), (3.7, 2.05), (1.1, 5.0)])
def test_one_jerk_limited_step_gives_the_closed_form_peak(omega_n, t_j):
    """A ramp to A over t_j, then A held: peak/static = 1 + |sin(ω t_j/2)|/(ω t_j/2)."""
    plateau = 0.3
    step = Excitation(np.array([[0.0, t_j]]), np.array([[0.0, plateau]]),
                      np.array([[plateau / t_j, 0.0]]))
    peak = _one_mass_peak(omega_n, step, t_j + 4 * 2 * math.pi / omega_n)
    half = omega_n * t_j / 2
    assert peak / (plateau / omega_n**2) == pytest.approx(1 + abs(math.sin(half)) / half,
                                                          rel=1e-9)


@pytest.mark.parametrize("t_a, t_j, k", [(7.0, 1.0, 1), (7.0, 2.5, 3), (5.0, 2.5, 2)])
def test_the_plateau_raises_the_factor_by_t_a_over_t_a_minus_t_j(t_a, t_j, k):
    """At the same mean acceleration ω/t_a, a ramp with ω_n·t_j = 2πk leaves no vibration,
    so the peak is the plateau's quasi-static response: t_a/(t_a − t_j) times the mean's."""
    omega_n = 2 * math.pi * k / t_j
    speed = 0.021
    phase = acceleration_phase("jerk_limited", speed, speed / t_a, t_j)
    peak = _one_mass_peak(omega_n, phase, t_a + 10.0)
    mean_static = (speed / t_a) / omega_n**2
    assert peak / mean_static == pytest.approx(t_a / (t_a - t_j), rel=1e-9)


def test_the_triangular_ramp_doubles_the_mean_acceleration():
    t_a = 6.0
    phase = acceleration_phase("jerk_limited", 0.02, 0.02 / t_a, t_a / 2)
    peak = _one_mass_peak(2 * math.pi / (t_a / 2), phase, 20.0)  # ω_n·t_j = 2π
    assert peak / ((0.02 / t_a) / (2 * math.pi / 3) ** 2) == pytest.approx(2.0, rel=1e-9)


# --------------------------------------------------------------------------- grids


def test_intervals_and_the_recommendation():
    feasible = [False, True, True, False, True, True, True, True, False, True]
    runs = tuning.feasible_intervals(range(10), feasible)
    assert runs == [(1, 2), (4, 7), (9, 9)]
    assert tuning.recommended_index(runs) == 5  # widest run 4…7: the lower middle
    assert tuning.recommended_index([(0, 2), (5, 7)]) == 1  # equal runs: the shorter t_j
    assert tuning.recommended_index([]) is None


def test_the_jerk_time_grid_reaches_half_the_acceleration_time(example_data):
    crane = CraneDefinition.model_validate(example_data)
    for drive in crane.drives:
        grid = tuning.jerk_time_grid(drive)
        t_a = drive.acceleration_time_s
        assert grid[0] == 0.0
        assert np.allclose(np.diff(grid), tuning.JERK_STEP_S)
        assert 2 * grid[-1] <= t_a < 2 * (grid[-1] + tuning.JERK_STEP_S) + 1e-9
        for t_j in grid[1:]:  # every grid value is a valid drive setting
            tuning.drive_variant(drive, t_j).model_validate(
                tuning.drive_variant(drive, t_j).model_dump())


# --------------------------------------------------------------------------- tuning


def _crane_data(example_data, configurations, drives, damping=0.05):
    """The example cut to the given explicit configurations and drives (no working range:
    these tests are about the tuning of a few cases)."""
    data = dict(example_data)
    data.pop("working_range", None)
    data["configurations"] = [example_data["configurations"][i] for i in configurations]
    data["drives"] = [example_data["drives"][i] for i in drives]
    data["analysis"] = {"damping_ratio": damping, "coast_times_s": [0.0, 5.0, 10.0]}
    return data


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def _loaded(data) -> LoadedInput:
    return LoadedInput(crane=CraneDefinition.model_validate(data), file_name="crane.json",
                       sha256="0" * 64, reader="json")


def _run_factors(data, drives, registry) -> list[float]:
    """The largest governing factor of each drive, through `engine.run` on a crane whose
    drives are `drives` (dicts), continuous coast-time search."""
    changed = json.loads(json.dumps(data))
    changed["drives"] = drives
    changed["analysis"]["coast_time_search"] = "continuous"
    summary = engine.run(_loaded(changed), registry, ["stoelzner2020"])
    results = summary.method_results("stoelzner2020")
    assert all(s == "ok" for s in results.status)
    worst = [0.0] * len(drives)
    for i, k in enumerate(summary.cases.drive):
        worst[k] = max(worst[k], results.governing_value[i])
    return worst


def _jerk_drive(drive: dict, t_j: float, name: str, acceleration: float | None = None) -> dict:
    out = dict(drive, name=name)
    if acceleration is not None:
        out["acceleration_rad_s2"] = acceleration
    if t_j > 0:
        out.update(profile="jerk_limited", jerk_time_s=t_j)
    return out


TARGET = 2.4
EXAMPLE_JSON = Path(__file__).resolve().parents[2] / "templates" / "example-crane.json"


@pytest.fixture(scope="module")
def tuned(registry):
    example = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    data = _crane_data(example, [0, 4], [4])
    return data, tuning.tune(_loaded(data), registry, target=TARGET)


def test_the_recommended_jerk_time_keeps_every_factor_within_the_target(tuned, registry):
    data, result = tuned
    drive = result.drives[0]
    assert drive.feasible and drive.jerk_time_s is not None
    assert result.check is not None and result.check.passed
    (first, last), = [i for i in drive.feasible_jerk_times_s
                      if i[0] <= drive.jerk_time_s <= i[1]]
    assert last > first  # an interval with a middle, so the test says something
    base = data["drives"][0]
    names = ["recommended", "below", "above"]
    settings = [drive.jerk_time_s, round(first - tuning.JERK_STEP_S, 10),
                round(last + tuning.JERK_STEP_S, 10)]
    t_a = base["speed_rad_s"] / base["acceleration_rad_s2"]
    wanted = [(n, t) for n, t in zip(names, settings, strict=True) if 0 <= 2 * t <= t_a]
    assert len(wanted) >= 2
    factors = _run_factors(data, [_jerk_drive(base, t, n) for n, t in wanted], registry)
    assert factors[0] <= TARGET
    assert factors[0] == pytest.approx(drive.governing_factor, rel=1e-9)
    for factor in factors[1:]:  # just outside the interval: above the target
        assert factor > TARGET


def test_the_curve_is_the_largest_factor_of_every_configuration(tuned, registry):
    data, result = tuned
    drive = result.drives[0]
    points = drive.curve[::17]
    base = data["drives"][0]
    factors = _run_factors(data, [_jerk_drive(base, p.jerk_time_s, f"t_j {p.jerk_time_s}")
                                  for p in points], registry)
    for point, factor in zip(points, factors, strict=True):  # the default, bounded curve:
        if point.exact:
            assert point.governing_factor == pytest.approx(factor, rel=1e-9)
        else:  # a lower bound, over the target
            assert TARGET < point.governing_factor <= factor * (1 + 1e-9)
        assert point.feasible == (factor <= TARGET)
    assert any(p.exact for p in points)


@pytest.mark.parametrize("basis", ["stated_mean", "profile_max", "drive_torque_limit"])
def test_the_check_measures_against_the_stated_drives_static_basis(basis, example_data,
                                                                   registry):
    """The closing check reruns the recommended drive through `engine.run`, whose checked
    factors are relative to the rerun drive's own static basis; turned to the stated
    drive's basis (`tuning.basis_scale`) they are tune's own factors, on every basis (a
    review found the check scaling by the mean ω̇ alone: under 'profile_max' and
    'drive_torque_limit' it understated them up to 2× and passed)."""
    data = _crane_data(example_data, [0], [2])
    data["design"]["static_acceleration_basis"] = basis
    result = tuning.tune(_loaded(data), registry, target=2.0)
    drive = result.drives[0]
    answer = drive if drive.jerk_time_s is not None else drive.needed
    assert answer is not None and result.check is not None
    (check,) = result.check.drives
    assert check.governing_factor == pytest.approx(answer.governing_factor, rel=1e-9)
    assert check.passed


def test_a_drive_that_cannot_reach_the_target_gets_the_acceleration_time_that_would(
        example_data, registry):
    data = _crane_data(example_data, [0], [2])
    target = 2.0
    result = tuning.tune(_loaded(data), registry, target=target)
    drive = result.drives[0]
    assert not drive.feasible and drive.jerk_time_s is None
    assert drive.feasible_jerk_times_s == ()
    assert drive.governing_factor > target
    assert drive.governing_factor == pytest.approx(min(p.governing_factor for p in drive.curve))
    needed = drive.needed
    assert needed is not None
    own_t_a = drive.acceleration_time_s
    assert needed.acceleration_time_s >= own_t_a
    assert needed.acceleration_time_s == pytest.approx(round(needed.acceleration_time_s, 1))
    base = data["drives"][0]
    stated = base["acceleration_rad_s2"]
    speed = base["speed_rad_s"]
    # at the t_a needed: within the target against the stated ω̇, through run
    slower = speed / needed.acceleration_time_s
    (factor,) = _run_factors(data, [_jerk_drive(base, needed.jerk_time_s, "needed", slower)],
                             registry)
    assert factor * slower / stated <= target
    assert factor * slower / stated == pytest.approx(needed.governing_factor, rel=1e-9)
    assert result.check is not None and result.check.passed
    # 0.1 s shorter (still ≥ the drive's own): no jerk time reaches it
    shorter = round(needed.acceleration_time_s - tuning.ACCELERATION_STEP_S, 10)
    if shorter >= own_t_a:
        acceleration = speed / shorter
        grid = tuning.jerk_time_grid(tuning.drive_variant(
            CraneDefinition.model_validate(data).drives[0], 0.0, acceleration))
        factors = _run_factors(data, [_jerk_drive(base, t, f"t_j {t}", acceleration)
                                      for t in grid], registry)
        assert min(factors) * acceleration / stated > target


# --------------------------------------------------------------------------- command line


@pytest.fixture
def small_crane(example_data, write_json):
    return write_json(_crane_data(example_data, [0], [4]))


def test_tune_writes_the_json_of_the_issue(small_crane, tmp_path, capsys):
    out = tmp_path / "tuning.json"
    assert main(["tune", str(small_crane), "--json", str(out), "--target", "2.05"]) == 0
    printed = capsys.readouterr().out
    assert 'profile = "jerk_limited", jerk_time_s = ' in printed
    assert "check" in printed and "passed" in printed
    data = json.loads(out.read_text(encoding="utf-8"))
    assert data["method"] == "stoelzner2020" and data["target"] == 2.05
    (drive,) = data["drives"]
    for key in ("name", "jerk_time_s", "feasible_jerk_times_s", "governing_factor",
                "governing_configuration", "acceleration_time_s_needed"):
        assert key in drive
    assert drive["acceleration_time_s_needed"] is None
    first, last = drive["feasible_jerk_times_s"][0]
    assert first <= drive["jerk_time_s"] <= last
    assert drive["settings"] == {"profile": "jerk_limited",
                                 "jerk_time_s": drive["jerk_time_s"]}
    assert drive["governing_factor"] <= 2.05
    assert data["check"]["passed"] is True


def test_tune_says_when_no_jerk_time_reaches_the_target(example_data, write_json, tmp_path,
                                                        capsys):
    path = write_json(_crane_data(example_data, [0], [2]))
    out = tmp_path / "tuning.json"
    assert main(["tune", str(path), "--json", str(out), "--target", "2"]) == 1
    printed = capsys.readouterr().out
    assert "no t_j reaches 2" in printed
    assert "against the static basis (stated_mean)" in printed
    assert "static calculation's rigid-body loads on the basis stated_mean" in printed
    (drive,) = json.loads(out.read_text(encoding="utf-8"))["drives"]
    assert drive["jerk_time_s"] is None and drive["feasible_jerk_times_s"] == []
    assert drive["acceleration_time_s_needed"] >= drive["acceleration_time_s"]
    assert "stated" in drive["at_acceleration_time_needed"]["basis"]


@pytest.mark.parametrize("value, words", [("0.9", "below 1"), ("3.5", "above 3"),
                                          ("nan", "not a number")])
def test_a_target_outside_1_to_3_is_refused(small_crane, value, words, capsys):
    assert main(["tune", str(small_crane), "--target", value]) == 2
    err = capsys.readouterr().err
    assert f"--target: {value}" in err and words in err
    assert "Traceback" not in err


def test_an_assumed_phi5_above_3_as_default_target_is_refused_at_its_place(
        example_data, write_json, capsys):
    example_data["design"]["phi5_assumed"] = 3.2
    assert main(["tune", str(write_json(example_data))]) == 2
    err = capsys.readouterr().err
    assert "design.phi5_assumed" in err and "above 3" in err and "--target" in err


def test_unknown_method_and_bad_input_are_refused(small_crane, example_data, write_json,
                                                  tmp_path, capsys):
    assert main(["tune", str(small_crane), "--method", "nonesuch"]) == 2
    assert "--method 'nonesuch'" in capsys.readouterr().err
    example_data["drives"][0]["speed_rad_s"] = -1.0
    assert main(["tune", str(write_json(example_data, "bad.json"))]) == 2
    err = capsys.readouterr().err
    assert "drives[0].speed_rad_s" in err and "Traceback" not in err
    assert main(["tune", str(small_crane), "--json", str(small_crane)]) == 2
    assert "would overwrite" in capsys.readouterr().err
    assert main(["tune", str(tmp_path / "missing.json")]) == 2


def test_tune_runs_a_rigid_body_method_too(small_crane, tmp_path, capsys):
    """ISO 8686-3's Φ5 = 1.5 on the rigid-body loads at a_max = ω/(t_a − t_j): against the
    stated ω̇ the load is 1.5·t_a/(t_a − t_j), so a target of 1.5 admits t_j = 0 only, a
    target of 1.5·t_a/(t_a − t_j*) every t_j ≤ t_j*; below 1.5 t_a must grow by
    1.5/target."""
    out = tmp_path / "t.json"
    assert main(["tune", str(small_crane), "--method", "iso8686-3:2018", "--target", "1.5",
                 "--json", str(out)]) == 0
    (drive,) = json.loads(out.read_text(encoding="utf-8"))["drives"]
    grid = drive["tuning_curve"]["jerk_time_s"]
    assert drive["feasible_jerk_times_s"] == [[0.0, 0.0]]
    t_a = drive["acceleration_time_s"]
    t_j = grid[len(grid) // 2]
    target = 1.5 * t_a / (t_a - t_j) * (1 + 1e-9)
    assert main(["tune", str(small_crane), "--method", "iso8686-3:2018", "--target",
                 repr(target), "--json", str(out)]) == 0
    (drive,) = json.loads(out.read_text(encoding="utf-8"))["drives"]
    assert drive["feasible_jerk_times_s"] == [[0.0, t_j]]
    assert main(["tune", str(small_crane), "--method", "iso8686-3:2018", "--target", "1.2",
                 "--json", str(out)]) == 1
    (drive,) = json.loads(out.read_text(encoding="utf-8"))["drives"]
    needed = math.ceil(drive["acceleration_time_s"] * 1.5 / 1.2 / 0.1 - 1e-9) * 0.1
    assert drive["acceleration_time_s_needed"] == pytest.approx(needed)
    capsys.readouterr()


def test_tune_help():
    with pytest.raises(SystemExit) as info:
        main(["tune", "--help"])
    assert info.value.code == 0


def test_read_input_is_what_tune_reads(small_crane, registry):
    loaded = read_input(small_crane, registry, {})
    assert tuning.tune(loaded, registry, target=2.05, check=False).check is None


# --------------------------------------------------------------------------- fast search


def _random_crane(example_data, seed: int) -> dict:
    """A small random crane: 2 configurations (ω1 < √(g/l) < ω2), 2 drives with short
    acceleration times (so that the exhaustive acceleration-time search stays small)."""
    rng = np.random.default_rng(seed)
    data = _crane_data(example_data, [0], [0], damping=float(rng.choice([0.0, 0.03])))
    configurations = []
    for k in range(2):
        rope = float(rng.uniform(0.7, 20.0))
        pendulum = math.sqrt(9.81 / rope)
        configurations.append({
            "name": f"random {k}", "load_kg": float(rng.uniform(2e3, 12e3)),
            "radius_m": float(rng.uniform(10.0, 60.0)), "rope_length_m": rope,
            "omega1_rad_s": float(pendulum * rng.uniform(0.4, 0.9)),
            "omega2_rad_s": float(pendulum * rng.uniform(1.2, 3.0))})
    data["configurations"] = configurations
    data["drives"] = [{"name": f"drive {k}", "speed_rad_s": float(speed),
                       "acceleration_rad_s2": float(speed / rng.uniform(1.5, 4.0))}
                      for k, speed in enumerate(rng.uniform(0.01, 0.04, size=2))]
    data["design"] = dict(data["design"], phi5_assumed=float(rng.uniform(1.15, 1.6)))
    return data


def _answers(result: tuning.Tuning) -> list:
    """What a tuning decides and reports per drive (not how it searched); of the curve the
    feasibility and the exact points (the bounded curve's lower bounds are compared with
    the exact curve by `_bounds_hold`)."""
    return [([(p.jerk_time_s, p.feasible) for p in d.curve], d.feasible_jerk_times_s,
             d.jerk_time_s, d.governing_factor, d.governing_configuration,
             d.governing_jerk_time_s, d.needed, d.searched_up_to_s, d.problems)
            for d in result.drives]


def _bounds_hold(bounded: tuning.Tuning, exact: tuning.Tuning) -> bool:
    """Every point of the bounded curves is the exact curve's, or at most it (a bound)."""
    return all(p == q if p.exact else p.governing_factor <= q.governing_factor
               for b, e in zip(bounded.drives, exact.drives, strict=True)
               for p, q in zip(b.curve, e.curve, strict=True))


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 14])  # 14: feasibility not monotone in t_a
def test_the_fast_search_gives_the_answers_of_the_exhaustive_one(example_data, registry,
                                                                 seed):
    """Galloping and bisection over t_a, decision exits (the method told the target) and
    the killer configuration first give exactly the answers of the exhaustive search that
    computes every case exactly (same commit) on random cranes."""
    loaded = _loaded(_random_crane(example_data, seed))
    fast = tuning.tune(loaded, registry, check=False, acceleration_search="bisection")
    reference = tuning.tune(loaded, registry, check=False, acceleration_search="exhaustive",
                            decision_exits=False, exact_curve=True)  # every case exact
    assert all(p.exact for d in reference.drives for p in d.curve)
    assert _answers(fast) == _answers(reference) and _bounds_hold(fast, reference)
    exits = tuning.tune(loaded, registry, check=False, acceleration_search="exhaustive")
    assert _answers(exits) == _answers(reference) and _bounds_hold(exits, reference)
    in_order = tuning.tune(loaded, registry, check=False)  # the default
    assert _answers(in_order) == _answers(reference) and _bounds_hold(in_order, reference)
    assert any(not p.exact for d in in_order.drives for p in d.curve)  # a bounded curve
    assert any(d.needed is not None for d in reference.drives)  # the search had work
    for d, ref in zip(in_order.drives, reference.drives, strict=True):
        if d.acceleration_search is not None:
            assert d.acceleration_search.strategy == "in order"
            assert d.acceleration_search.minimality == "proven"
            assert d.acceleration_search.shorter_judged == ref.acceleration_search.shorter_judged
    searched = [d for d in fast.drives if d.acceleration_search is not None]
    for d in searched:
        info = d.acceleration_search
        assert info.strategy == "galloping and bisection"
        assert info.minimality == ("proven" if info.shorter_assumed == 0 else "assumed")
        ref = next(r for r in reference.drives if r.drive.name == d.drive.name)
        # the exhaustive search judged every shorter t_a; the fast one accounts for each
        assert info.shorter_judged + info.shorter_screened_out + info.shorter_assumed \
            == ref.acceleration_search.shorter_judged


def test_the_search_in_order_builds_no_acceleration_time_past_its_answer(
        example_data, registry, monkeypatch):
    """The search in order takes one grid t_a per drive and round: no t_a past a drive's
    answer is built (nor any twice); and with the evaluator's stores of crane copies and
    basis ratios cut to three entries (the bound that keeps the memory flat) the answers
    are still the exhaustive search's."""
    loaded = _loaded(_random_crane(example_data, 1))
    reference = tuning.tune(loaded, registry, check=False, acceleration_search="exhaustive")
    built: list[tuple[str, float]] = []
    stored: list[int] = []
    point, at_coast_time = tuning._OrderedSearch._point, tuning._Evaluator.at_coast_time

    def counted_point(self, drive, t_a):
        built.append((self.tunings[drive].drive.name, t_a))
        return point(self, drive, t_a)

    def counted_at_coast_time(self, coast_times_s):
        crane = at_coast_time(self, coast_times_s)
        stored.append(len(self._at_coast_time))
        return crane

    monkeypatch.setattr(tuning._OrderedSearch, "_point", counted_point)
    monkeypatch.setattr(tuning._Evaluator, "at_coast_time", counted_at_coast_time)
    monkeypatch.setattr(tuning, "COAST_TIME_CRANES_KEPT", 3)
    in_order = tuning.tune(loaded, registry, check=False)
    assert _answers(in_order) == _answers(reference)
    assert stored and max(stored) <= 3
    assert len(built) == len(set(built))
    searched = [d for d in reference.drives if d.needed is not None]
    assert searched
    for d in searched:
        assert max(t for name, t in built if name == d.drive.name) \
            == d.needed.acceleration_time_s


def test_without_the_proof_minimality_is_stated_as_an_assumption(example_data, registry):
    """Bisection alone rests on feasibility being monotone in t_a: every drive it searched
    says its minimality is assumed, and where it misses the exhaustive answer it misses it
    by a longer t_a (random crane 14 had a feasible t_a below an infeasible one before the
    loads were measured on the static basis; no crane known now does)."""
    loaded = _loaded(_random_crane(example_data, 14))
    assumed = tuning.tune(loaded, registry, check=False, acceleration_search="bisection",
                          prove_minimality=False)
    reference = tuning.tune(loaded, registry, check=False, acceleration_search="exhaustive")
    searched = [d for d in assumed.drives if d.acceleration_search is not None]
    assert searched and all(d.acceleration_search.minimality == "assumed" for d in searched)
    for a, r in zip(assumed.drives, reference.drives, strict=True):
        if a.needed != r.needed:
            assert a.needed.acceleration_time_s > r.needed.acceleration_time_s


def _monotone_where_visited(info: tuning.AccelerationTimeSearch, answer_s: float | None
                            ) -> bool:
    """Whether every t_a the bisection judged agrees with feasibility switching once, at
    the exhaustive search's answer (infeasible below, feasible from it on)."""
    return all(feasible == (answer_s is not None and t_a >= answer_s - 1e-9)
               for t_a, feasible in info.visited)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_bisection_on_the_monotonicity_assumption_gives_the_exhaustive_answer(
        example_data, registry, seed):
    """Where feasibility is monotone in t_a at every t_a galloping and bisection judged,
    its answer is the exhaustive search's (every case computed exactly), and the output
    says that minimality rests on the assumption: the JSON, the summary and the notes."""
    loaded = _loaded(_random_crane(example_data, seed))
    assumed = tuning.tune(loaded, registry, check=False, acceleration_search="bisection",
                          prove_minimality=False)
    reference = tuning.tune(loaded, registry, check=False, acceleration_search="exhaustive",
                            decision_exits=False, exact_curve=True)
    searched = 0
    for a, r in zip(assumed.drives, reference.drives, strict=True):
        if a.acceleration_search is None:
            assert r.acceleration_search is None
            continue
        searched += 1
        info = a.acceleration_search
        assert info.strategy == "galloping and bisection" and info.visited
        answer = None if r.needed is None else r.needed.acceleration_time_s
        assert _monotone_where_visited(info, answer)  # these cranes are monotone there
    assert searched
    assert _answers(assumed) == _answers(reference)
    text = "\n".join(tuning.summary_lines(assumed))
    notes = " ".join(assumed.notes)
    for d in assumed.to_json()["drives"]:
        found = d["acceleration_time_search"]
        if found is not None and found["minimality"] == "assumed":
            assert "monotone" in found["assumption"] and "monotone" in found["text"]
            assert "ASSUMPTION that feasibility is monotone in t_a" in text
            assert "assumption" in notes


def test_the_bisection_brackets_the_switch_between_neighbouring_grid_values():
    """Galloping and bisection over a feasibility that switches once end with the largest
    infeasible and the smallest feasible index adjacent, from any start."""
    for size in (1, 2, 5, 17, 90):
        for switch in range(size + 1):  # feasible from index `switch` on (size: never)
            for start in range(size):
                steps = tuning._bracket(start, size)
                index = next(steps)
                while True:
                    try:
                        index = steps.send(index >= switch)
                    except StopIteration as done:
                        lo, hi = done.value
                        break
                assert hi == (switch if switch < size else None)
                if hi is not None:
                    assert lo == hi - 1


def test_tune_names_the_monotonicity_assumption_on_the_command_line(example_data, write_json,
                                                                   tmp_path, capsys):
    path = write_json(_crane_data(example_data, [0], [2]))
    out = tmp_path / "tuning.json"
    assert main(["tune", str(path), "--json", str(out), "--target", "2",
                 "--acceleration-search", "monotone", "--quiet"]) == 1
    printed = capsys.readouterr().out
    assert "ASSUMPTION that feasibility is monotone in t_a" in printed
    (drive,) = json.loads(out.read_text(encoding="utf-8"))["drives"]
    assert drive["acceleration_time_search"]["strategy"] == "galloping and bisection"
    assert drive["acceleration_time_search"]["minimality"] == "assumed"


ISLAND_ID = "island:2031"
ISLAND_S = (3.0, 3.3)
"""The fake method's t_a of a feasible island below an infeasible stretch."""
FEASIBLE_FROM_S = 4.5
STATED_S = 1.0
"""The drive's own t_a (ω/ω̇ as the input states it)."""


class _IslandPlugin:
    """A method whose feasibility is NOT monotone in t_a: on the static basis of the stated
    ω̇ its factor is 1.2 (within a target 1.5) on the island of t_a in ISLAND_S and from
    FEASIBLE_FROM_S on, 2.0 elsewhere; the same at every t_B and t_j, so that a drive's
    answer is its shortest feasible t_a alone."""

    @hookimpl
    def loadcheck_register_methods(self, register) -> None:
        source = "a test double"
        register(MethodDescriptor(
            id=ISLAND_ID, standard="Island", edition="2031",
            title="feasibility with an island in t_a (a test double)", clauses=("§1",),
            evaluate=self.evaluate, source_document=source,
            factors={"phi_island": Column("1", "made-up factor", source_document=source,
                                          clause="§1"),
                     "phi_c": Column("1", "on centrifugal forces", source_document=source,
                                     clause="§2")},
            roles={"structure_inertia": "phi_island", "load_inertia": "phi_island",
                   "centrifugal": "phi_c"},
            checked=("phi_island",)))

    def evaluate(self, cases):
        out = []
        for case in cases:
            t_a = case.drive.speed_rad_s / case.drive.acceleration_rad_s2
            feasible = (ISLAND_S[0] - 1e-9 <= t_a <= ISLAND_S[1] + 1e-9
                        or t_a >= FEASIBLE_FROM_S - 1e-9)
            checked = 1.2 if feasible else 2.0  # on the static basis of the stated t_a:
            phi = checked * t_a / STATED_S  # the core scales the factor by a_max / a_basis
            out.append(MethodResult(case, factors={"phi_island": phi, "phi_c": 1.0}))
        return out


def test_bisection_proves_minimality_where_feasibility_is_not_monotone(example_data):
    """Galloping and bisection find the long feasible stretch; with the proof they judge
    the shorter t_a they skipped and return the island's, as the exhaustive search and the
    default (in order) do; without it, the longer t_a, and say that minimality rests on
    the assumption."""
    registry = load_plugins(extra_plugins=[("island", _IslandPlugin())], strict=True)
    data = _crane_data(example_data, [0], [0])
    data["drives"] = [{"name": "d", "speed_rad_s": 0.02,
                       "acceleration_rad_s2": 0.02 / STATED_S}]
    loaded = _loaded(data)
    kwargs = {"method_id": ISLAND_ID, "target": 1.5, "check": False}
    reference = tuning.tune(loaded, registry, acceleration_search="exhaustive", **kwargs)
    proven = tuning.tune(loaded, registry, acceleration_search="bisection", **kwargs)
    assumed = tuning.tune(loaded, registry, acceleration_search="bisection",
                          prove_minimality=False, **kwargs)
    island = reference.drives[0].needed.acceleration_time_s
    assert ISLAND_S[0] - 1e-9 <= island <= ISLAND_S[1] + 1e-9  # the exhaustive answer
    assert _answers(proven) == _answers(reference)
    assert proven.drives[0].acceleration_search.minimality == "proven"
    assert _answers(tuning.tune(loaded, registry, **kwargs)) == _answers(reference)  # default
    longer = assumed.drives[0].needed.acceleration_time_s
    assert longer >= FEASIBLE_FROM_S - 1e-9  # bisection alone missed the island …
    assert assumed.drives[0].acceleration_search.minimality == "assumed"  # … and says so
