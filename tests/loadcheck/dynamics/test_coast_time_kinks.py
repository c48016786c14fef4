"""The t_B search at a kink of f(t_B): a crest that ends where two branches meet (f' jumps
there), as where a drive torque's crest reaches the window's end during braking; and of
equal crests close together, the earlier.

Regula falsi on a jumping f' creeps towards the jump in steps far shorter than the distance
left; a stop on the step length then settled such brackets up to 1e-6 low (found by an
independent review). These tests check the found maximum against the neighbourhood of
the t_B found, not against the search's own steps."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import modal_system
from loadcheck.dynamics.coast_time import largest_over_coast_time, worst_coast_time
from loadcheck.dynamics.combination import SlewingCycles, combination_problem, combination_sweep
from loadcheck.dynamics.peaks.tuning import TIE_TOLERANCE
from loadcheck.dynamics.solver import SOLVER_ENV
from loadcheck.dynamics.vibration_model import STRUCTURE

from .conftest import random_cranes, random_vibration_model


@pytest.mark.parametrize(("rise", "fall", "kink"), [
    (0.01, -500.0, 5.0004), (2.0, -3.0, 7.3), (400.0, -0.5, 2.00017),
    (1e-3, -1e3, 5.0004)])  # the last: f on the trapezoid of the end slopes (review)
def test_a_crest_at_a_kink_is_found_to_the_value_tolerance(rise, fall, kink):
    """f = 1 + rise·(t_B − kink) left of the kink, 1 + fall·(t_B − kink) right of it
    (exact slopes, two straight branches): the maximum 1 at the kink, found within 1e-12
    and 1e-9 s, whatever the ratio of the slopes, also where the bracket's change of f
    lies near the trapezoid of its end slopes, so that the kink test cannot see it."""
    def evaluate(case, coast):
        slope = np.where(coast <= kink, rise, fall)
        value = 1 + slope * (coast - kink)
        return value, slope, (coast.copy(),)

    top = largest_over_coast_time(evaluate, np.zeros(1), np.full(1, 10.0), np.full(1, 1.0))
    assert top.value[0] == pytest.approx(1.0, rel=1e-12)
    assert abs(top.coast_time_s[0] - kink) <= 1e-9
    assert top.kept[0][0] == top.coast_time_s[0]


def _window_ends_in_braking(n: int, seed: int):
    """Random two-mass drive-torque cases, damped (ζ = 0.3), jerk-limited, braking five
    times faster than accelerating, in a window (18 s) that ends during the braking of
    the longest coasts: the crests of the torque reach the window's end as t_B grows."""
    rng = np.random.default_rng(seed)
    get, p, system = random_cranes(random_vibration_model, rng, n, 0.3)
    speed, acceleration = get("speed_rad_s"), get("acceleration_rad_s2")
    deceleration = 5.0 * acceleration
    jerk = np.minimum(get("jerk_time_s"), 0.5 * speed / deceleration)
    radius = get("radius_m")
    m2, k2 = p.structure_mass_kg, p.structure_stiffness_n_per_m
    direct = m2 * radius**2 * (rng.uniform(1.2, 6.0, n) - 1) + rng.uniform(1e5, 2e6, n)
    weights = np.zeros((n, 2))
    weights[:, STRUCTURE] = -radius * k2
    cycles = SlewingCycles("jerk_limited", speed, acceleration, jerk, deceleration)
    rates = system.damping_force_weights(weights)
    return system, p.load_vector(radius), cycles, weights, direct, rates


@pytest.mark.parametrize("path", ["numpy", "compiled"])
def test_no_t_b_near_the_worst_found_gives_a_larger_torque(path, monkeypatch):
    """Around each case's worst t_B (±1e-9 … ±1e-2 s, both sides, within the range) no
    exact evaluation exceeds the value found by more than 1e-10: the search does not stop
    short of a crest at a kink (the old stop left 17 % of these cases up to 1.1e-6 low)."""
    n, window, low, high = 300, 18.0, 0.0, 20.0
    system, load, cycles, weights, direct, rates = _window_ends_in_braking(n, 105)
    monkeypatch.setenv(SOLVER_ENV, path)
    found = combination_sweep(system, load, cycles, weights, direct, window,
                              [np.array([low, high])] * n, True, rates)
    monkeypatch.setenv(SOLVER_ENV, "numpy")
    evaluate = combination_problem(system, load, cycles, weights, direct,
                                   np.full(n, window), rates)
    shifts = np.concatenate([-np.logspace(-9, -2, 29), np.logspace(-9, -2, 29)])
    case = np.repeat(np.arange(n), shifts.size)
    coast = np.clip(found.coast_time_s[case] + np.tile(shifts, n), low, high)
    _, nearby, _ = evaluate(case, coast)
    gain = nearby.reshape(n, shifts.size).max(axis=1) / np.abs(found.value) - 1
    assert gain.max() <= 1e-10, (np.argmax(gain), gain.max())


@pytest.mark.parametrize(("left", "right", "left_top", "right_top", "period"), [
    (0.20, 0.36, 1.0, 1.0005, 2.0), (0.26, 0.36, 1.0005, 1.0, 1.0),
    (0.30, 0.42, 1.005, 1.0, 4.0), (0.26, 0.42, 1.0, 1.0, 2.0)])
def test_of_two_crests_in_one_bracket_the_higher_is_found(left, right, left_top, right_top,
                                                          period):
    """f the larger of two parabolas (crests at ``left`` and ``right``, a trough's kink
    between them), both within one bracket of the first grid (the fastest mode's
    ``period``): the kinked bracket is halved until each crest has its own, so the higher
    one is found whichever side it is on (refined as one bracket, the tangents' step
    settles on either; of equal ones the earlier)."""
    curvature = 50.0

    def evaluate(case, coast):
        a = left_top - curvature * (coast - left) ** 2
        b = right_top - curvature * (coast - right) ** 2
        on_left = a >= b
        value = np.where(on_left, a, b)
        slope = -2 * curvature * (coast - np.where(on_left, left, right))
        return value, slope, (coast.copy(),)

    top = largest_over_coast_time(evaluate, np.zeros(1), np.full(1, 1.0), np.full(1, period))
    crest = left if left_top >= right_top else right
    assert top.value[0] == pytest.approx(max(left_top, right_top), rel=1e-12)
    assert abs(top.coast_time_s[0] - crest) <= 1e-6


def _commensurate_chains(rng: np.random.Generator, count: int):
    """Undamped two-mass chains whose second mode is exactly twice the first (ω2 = 2·ω1):
    f(t_B) then has distinct crests of equal height within a quarter period of the
    faster mode (found by an independent review)."""
    mass = np.zeros((count, 2, 2))
    stiffness = np.zeros((count, 2, 2))
    for i in range(count):
        m = rng.uniform(1e3, 1e4, 2)
        w1 = rng.uniform(0.7, 3.0)
        turn = rng.uniform(0, np.pi)
        q = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
        root = np.diag(np.sqrt(m))
        mass[i] = np.diag(m)
        stiffness[i] = root @ q @ np.diag([w1**2, 4 * w1**2]) @ q.T @ root
    load = np.einsum("nii->ni", mass) * rng.uniform(-40, 40, (count, 2))
    return modal_system(mass, stiffness, 0.0), load


@pytest.mark.parametrize("path", ["numpy", "compiled"])
def test_of_two_equal_crests_close_together_the_earlier_is_taken(path, monkeypatch):
    """The tie rule (of values within 1e-9 the shortest t_B) where two distinct crests of
    f(t_B) are equal and closer than a quarter period of the faster mode: searched again
    up to just before the t_B found, no earlier crest reaches the tie band."""
    monkeypatch.setenv(SOLVER_ENV, path)
    rng = np.random.default_rng(7)
    n = 24
    system, load = _commensurate_chains(rng, n)
    speed, acceleration = rng.uniform(0.01, 0.04, n), rng.uniform(0.002, 0.01, n)
    braking = acceleration * rng.uniform(0.7, 1.4, n)
    window = (speed / acceleration + speed / braking + 20
              + 8 * np.pi / system.natural_frequencies_rad_s[:, 0])
    found = worst_coast_time(system, load, "rectangular", speed, acceleration, None, 0.0, 20.0,
                             STRUCTURE, window, deceleration_rad_s2=braking)
    early = found.coast_time_s > 0.05
    before = worst_coast_time(system.take(np.flatnonzero(early)), load[early], "rectangular",
                              speed[early], acceleration[early], None, 0.0,
                              found.coast_time_s[early] - 0.01, STRUCTURE, window[early],
                              deceleration_rad_s2=braking[early])
    assert np.all(np.abs(before.peak.value)
                  < np.abs(found.peak.value[early]) * (1 - TIE_TOLERANCE))
