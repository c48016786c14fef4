"""Continuous worst coast time: against a brute-force sweep of t_B."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import modal_system, peak_abs, slewing_acceleration
from loadcheck.dynamics.coast_time import coast_time_problem, worst_coast_time
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, identify

from .coast_time_reference import grid_search
from .conftest import assert_same_response, random_cranes


def _brute_force(system, load, profile, speed, acceleration, jerk, low, high, t_end):
    """max over t_B of |x2| by a fine grid, then a finer grid around the best."""
    grid = np.linspace(low, high, 4001)

    def values(coast):
        j = None if jerk is None else np.full(coast.size, jerk)
        s = slewing_acceleration(profile, np.full(coast.size, speed),
                                 np.full(coast.size, acceleration), coast, j)
        rows = system.take(np.zeros(coast.size, dtype=int))
        return np.abs(peak_abs(rows, load, s, STRUCTURE, t_end).value)

    v = values(grid)
    k = int(np.argmax(v))
    fine = np.linspace(grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)], 2001)
    w = values(fine)
    return float(fine[np.argmax(w)]), float(w.max())


@pytest.mark.parametrize(
    ("profile", "zeta", "jerk"),
    [("rectangular", 0.0, None), ("rectangular", 0.04, None), ("jerk_limited", 0.0, 1.2)],
)
def test_continuous_search_finds_the_brute_force_maximum(profile, zeta, jerk):
    p = identify([12000.0, 5000.0, 2500.0], [10.0, 5.0, 46.0], [0.9772, 1.2906, 0.3],
                 [2.1284, 3.0, 2.0])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    load = p.load_vector([20.0, 45.0, 75.0])
    speed = np.array([0.021, 0.0105, 0.042])
    acceleration = np.array([0.003, 0.0026, 0.0028])
    jerks = None if jerk is None else np.full(3, jerk)
    found = worst_coast_time(system, load, profile, speed, acceleration, jerks, 0.0, 20.0,
                             STRUCTURE, 70.0)
    for c in range(3):
        _t_b, value = _brute_force(system.take([c]), load[c], profile, speed[c], acceleration[c],
                                  jerk, 0.0, 20.0, 70.0)
        ours = abs(found.peak.value[c])
        assert ours >= value * (1 - 1e-12)
        assert ours == pytest.approx(value, rel=1e-9)
        assert 0.0 <= found.coast_time_s[c] <= 20.0


def test_zero_width_range_is_the_listed_value():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    found = worst_coast_time(system, p.load_vector(75.0), "rectangular", 0.021, 0.003, None,
                             4.0, 4.0, STRUCTURE, 60.0)
    s = slewing_acceleration("rectangular", 0.021, 0.003, 4.0)
    direct = peak_abs(system, p.load_vector(75.0), s, STRUCTURE, 60.0)
    assert found.coast_time_s[0] == 4.0
    assert found.peak.value[0] == pytest.approx(direct.value[0], rel=1e-14)


def test_bad_range_is_refused():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    with pytest.raises(ValueError, match="coast-time range"):
        worst_coast_time(system, p.load_vector(75.0), "rectangular", 0.021, 0.003, None,
                         5.0, 4.0, STRUCTURE, 60.0)


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.0),
                                               ("rectangular", 0.05)])
def test_the_absolute_tolerance_gives_the_factors_of_the_tight_search(profile, zeta,
                                                                      random_model):
    """A 1e-7 s bracket on t_B against a 1e-12 relative one: the same peaks to 1e-10."""
    rng = np.random.default_rng(40 + len(profile) + int(100 * zeta))
    get, p, system = random_cranes(random_model, rng, 60, zeta)
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    arguments = (system, p.load_vector(get("radius_m")), profile, get("speed_rad_s"),
                 get("acceleration_rad_s2"), jerk, 0.0, 20.0, STRUCTURE, 60.0)
    tight = worst_coast_time(*arguments, tolerance_s=0.0)
    found = worst_coast_time(*arguments)
    np.testing.assert_allclose(np.abs(found.peak.value), np.abs(tight.peak.value), rtol=1e-10)
    np.testing.assert_allclose(found.peak.q, tight.peak.q, rtol=1e-10,
                               atol=1e-10 * np.abs(tight.peak.q).max())


def test_of_equal_maxima_over_t_b_the_shortest_is_taken():
    """One undamped mode: once the coast spans a period, shifting t_B by the period T
    repeats the motion, so equal maxima recur over t_B; the search reports the shortest
    t_B of them, not whichever rounding favours."""
    omega = 2.0
    period = 2 * np.pi / omega
    system = modal_system([[1.0]], [[omega**2]])

    def peak(t_b):
        s = slewing_acceleration("rectangular", 0.02, 0.004, t_b)
        return abs(peak_abs(system, [1.0], s, 0, 120.0).value[0])

    found = worst_coast_time(system, [1.0], "rectangular", 0.02, 0.004, None, 0.0, 20.0, 0,
                             120.0)
    t_b = float(found.coast_time_s[0])
    top = abs(found.peak.value[0])
    assert t_b + period <= 20.0 and peak(t_b + period) == pytest.approx(top, rel=1e-9)
    if t_b >= period:
        assert peak(t_b - period) < top * (1 - 1e-9)


@pytest.mark.parametrize(("profile", "zeta", "dof"), [
    ("rectangular", 0.0, STRUCTURE), ("jerk_limited", 0.0, STRUCTURE),
    ("rectangular", 0.05, STRUCTURE), ("rectangular", 0.0, LOAD), ("jerk_limited", 0.03, LOAD),
])
def test_the_search_that_stops_early_gives_the_factors_of_the_whole_grid(profile, zeta, dof,
                                                                       random_model):
    """Against the search before it stopped early (`coast_time_reference`: the whole
    16-per-period grid, every bracket refined): the same peaks to 1e-10, or a higher one
    where that grid missed a local maximum (which the full grid's own values confirm:
    the higher value is an exact `peak_abs` at the t_B found)."""
    rng = np.random.default_rng(11 + len(profile) + int(100 * zeta) + dof)
    get, p, system = random_cranes(random_model, rng, 60, zeta)
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    load = p.load_vector(get("radius_m"))
    speed, acceleration = get("speed_rad_s"), get("acceleration_rad_s2")
    arguments = (system, load, profile, speed, acceleration, jerk, 0.0, 20.0, dof, 60.0)
    whole = grid_search(*arguments)
    found = worst_coast_time(*arguments)
    ours, theirs = np.abs(found.peak.value), np.abs(whole.peak.value)
    assert np.all(ours >= theirs * (1 - 1e-10))
    same = ours <= theirs * (1 + 1e-10)
    assert np.count_nonzero(~same) <= 3
    np.testing.assert_allclose(found.peak.q[same], whole.peak.q[same], rtol=1e-10,
                               atol=1e-10 * np.abs(whole.peak.q).max())
    s = slewing_acceleration(profile, speed, acceleration, found.coast_time_s, jerk)
    direct = peak_abs(system, load, s, dof, 60.0)
    np.testing.assert_allclose(np.abs(direct.value), ours, rtol=1e-14)
    assert found.evaluations < 0.7 * whole.evaluations


# --- The slope of f(t_B) = max_t |q_k(t; t_B)| that the one t_B search runs on ----------

@pytest.mark.parametrize(("profile", "zeta", "deceleration", "dof"), [
    ("rectangular", 0.0, None, STRUCTURE), ("jerk_limited", 0.0, None, STRUCTURE),
    ("rectangular", 0.05, None, STRUCTURE), ("rectangular", 0.0, 0.0045, STRUCTURE),
    ("jerk_limited", 0.03, 0.0017, LOAD),
])
def test_the_slope_over_t_b_is_the_finite_difference(profile, zeta, deceleration, dof,
                                                    random_model):
    """f' = sign(q_k(t*))·u̇_k(t* − D) (envelope theorem) against the central difference
    of f at random t_B away from kinks (t* on one branch over ±h, both one-sided
    differences alike), with braking at the acceleration's rate and at another."""
    rng = np.random.default_rng(7 + len(profile) + int(100 * zeta) + dof)
    get, p, system = random_cranes(random_model, rng, 40, zeta)
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    braking = None if deceleration is None else np.full(40, deceleration)
    *_, problem = coast_time_problem(system, p.load_vector(get("radius_m")), profile,
                                     get("speed_rad_s"), get("acceleration_rad_s2"), jerk,
                                     0.0, 20.0, dof, 60.0, braking)
    h = 1e-5
    case = np.arange(40)
    coast = rng.uniform(h, 20.0, 40)
    peak, f, slope = problem(case, coast)
    up, f_up, _ = problem(case, coast + h)
    down, f_down, _ = problem(case, coast - h)
    central = (f_up - f_down) / (2 * h)
    omega = np.max(system.natural_frequencies_rad_s, axis=1)
    one_branch = ((np.abs(up.t_max - peak.t_max) <= 1.5 * h)
                  & (np.abs(down.t_max - peak.t_max) <= 1.5 * h)
                  & (np.abs((f_up - f) - (f - f_down)) <= 1e-3 * omega * f * h))
    assert np.count_nonzero(one_branch) >= 30
    k = one_branch
    np.testing.assert_array_less(np.abs(slope[k] - central[k]),
                                 1e-6 * omega[k] * f[k] + 1e-4 * np.abs(central[k]))


def test_points_inserted_at_their_interval_are_ordered_as_a_stable_sort_orders_them():
    """New points go after the row of their interval's start, one per interval at most;
    the result is the (case, t_B) order a stable sort of old then new points gives, a
    new t_B equal to an old one after it (rounding at an interval's right end)."""
    from loadcheck.dynamics.coast_time import _interval_starts, _Points

    rng = np.random.default_rng(5)
    for _ in range(50):
        n_cases = int(rng.integers(1, 6))
        sizes = rng.integers(2, 9, size=n_cases)
        case = np.repeat(np.arange(n_cases), sizes)
        coast = np.concatenate([np.sort(rng.choice(np.arange(40.0), k, replace=False))
                                for k in sizes])
        value = rng.random(case.size)
        kept = (rng.random((case.size, 2)),)
        points = _Points(case, coast, value, -value, kept, n_cases)
        left = _interval_starts(case)
        after = np.sort(rng.choice(left, size=int(rng.integers(1, left.size + 1)),
                                   replace=False))
        where = rng.random(after.size)
        # inside, or exactly at either end of the interval
        new_coast = np.where(where < 0.2, coast[after], np.where(
            where > 0.8, coast[after + 1], 0.5 * (coast[after] + coast[after + 1])))
        new_value, new_kept = rng.random(after.size), (rng.random((after.size, 2)),)
        roots = rng.random(after.size) < 0.5
        points.insert(after, case[after], new_coast, new_value, -new_value, new_kept,
                      root=roots)
        order = np.lexsort((np.r_[coast, new_coast], np.r_[case, case[after]]))
        assert np.array_equal(points.case, np.r_[case, case[after]][order])
        assert np.array_equal(points.coast, np.r_[coast, new_coast][order])
        assert np.array_equal(points.value, np.r_[value, new_value][order])
        assert np.array_equal(points.slope, -np.r_[value, new_value][order])
        assert np.array_equal(points.kept[0], np.r_[kept[0], new_kept[0]][order])
        assert np.array_equal(points.root, np.r_[np.zeros(case.size, bool), roots][order])
        best = np.full(n_cases, -np.inf)
        np.maximum.at(best, points.case, points.value)
        assert np.array_equal(points.best, best)


def test_a_point_before_its_interval_is_refused():
    """An insertion that would break the (case, t_B) order is an error, not a silent
    misorder."""
    from loadcheck.dynamics.coast_time import _Points

    case, coast = np.array([0, 0, 0]), np.array([0.0, 2.0, 4.0])
    points = _Points(case, coast, np.ones(3), np.zeros(3), (np.zeros((3, 1)),), 1)
    with pytest.raises(RuntimeError, match="before the interval"):
        points.insert(np.array([1]), np.array([0]), np.array([1.5]), np.ones(1),
                      np.zeros(1), (np.zeros((1, 1)),))


@pytest.mark.parametrize(("profile", "zeta", "braking_ratio"),
                         [("rectangular", 0.0, 1.0), ("jerk_limited", 0.0, 1.0),
                          ("rectangular", 0.05, 1.3), ("jerk_limited", 0.03, 0.8)])
def test_the_rows_tables_by_superposition_are_the_closed_form_carried_through_the_knots(
        profile, zeta, braking_ratio):
    """`CycleTables` builds a row's table from u_a and u_d; `modal_segments` carries the
    state through every knot of the row's φ̈: the same excitation bit for bit, the same
    coefficients and the same q, q̇ at random times to rounding (1e-12 of their scale),
    t_B = 0 included (the braking starts at the acceleration's last knot)."""
    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.coast_time import cycle_tables

    from .conftest import random_vibration_model

    rng = np.random.default_rng(23 + len(profile) + int(100 * zeta))
    get, p, system = random_cranes(random_vibration_model, rng, 40, zeta)
    load = p.load_vector(get("radius_m"))
    speed, acceleration = get("speed_rad_s"), get("acceleration_rad_s2")
    braking = acceleration * braking_ratio
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    cycles = cycle_tables(system, load, profile, speed, acceleration, braking, jerk)
    assert cycles.usable
    case = np.repeat(np.arange(40), 3)
    coast = np.concatenate([[0.0], rng.uniform(0.0, 20.0, case.size - 1)])
    excitation = cycles.excitation(case, coast)
    reference = slewing_acceleration(profile, speed[case], acceleration[case], coast,
                                     None if jerk is None else jerk[case],
                                     deceleration_rad_s2=braking[case])
    for name in ("t_knots", "values", "slopes"):
        assert np.array_equal(getattr(excitation, name), getattr(reference, name))
    built = cycles.table(case, excitation)
    carried = modal_segments(system.take(case), load[case], reference)
    assert built.degree == carried.degree and built.undamped == carried.undamped
    assert np.array_equal(built.t_start, carried.t_start)
    scale = np.max(np.abs(carried.amplitude), axis=(0, 1))
    assert np.all(np.abs(built.amplitude - carried.amplitude) <= 1e-12 * scale)
    assert np.all(np.abs(built.poly - carried.poly) <= 1e-12 * scale)
    assert_same_response(built, carried, rng)
