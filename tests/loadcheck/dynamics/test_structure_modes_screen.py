"""The Lipschitz screen of the continuous t_B search (`structure_modes.screened_search`):
its bound on how fast f(t_B) = max_t |w·q + v·q̇ + c·φ̈| moves with t_B holds on random
systems, and the screened search finds what the search over the whole range finds."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import modal_system
from loadcheck.dynamics.coast_time import coast_time_problem, worst_coast_time
from loadcheck.dynamics.combination import SlewingCycles, combination_problem, combination_sweep
from loadcheck.dynamics.structure_modes import (
    chord_bend_top,
    coast_time_curvature,
    coast_time_curvature_free,
    coast_time_lipschitz,
    cycle_phase_variation,
    free_curvature_width,
    phase_end_moduli,
    phase_end_rates,
    phase_lengths,
    phase_variation,
    screened_search,
)

from .conftest import chain

CASES = 6
LOW, HIGH = 0.0, 12.0


def _setting(seed: int, profile: str, zeta: float, n_dof: int = 3):
    rng = np.random.default_rng(seed)
    mass, stiffness, load = chain(rng, CASES, n_dof)
    system = modal_system(mass, stiffness, zeta)
    speed = rng.uniform(0.01, 0.04, CASES)
    accel = rng.uniform(0.002, 0.01, CASES)
    braking = accel * rng.uniform(0.7, 1.4, CASES)
    jerk = 0.25 * speed / accel if profile == "jerk_limited" else None
    slowest = system.natural_frequencies_rad_s[:, 0]
    window = speed / accel + speed / braking + HIGH + 2 * 2 * np.pi / slowest + 1.0
    return rng, system, load, speed, accel, braking, jerk, window


def test_phase_variation_of_a_rectangular_phase():
    assert phase_variation("rectangular", [0.02], [0.004])[0] == pytest.approx(0.008)


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_f_moves_no_faster_than_the_bound(profile, zeta):
    """|f(t_B) − f(t_B')| ≤ L·|t_B − t_B'| on a dense t_B grid, for a coordinate, for a
    combination with a direct term in φ̈ (the ring torque's form) and for one with rate
    weights on q̇ too (the damped ring torque's damping forces, and any other v)."""
    rng, system, load, speed, accel, braking, jerk, window = _setting(3, profile, zeta)
    coast = np.linspace(LOW, HIGH, 1201)
    case = np.repeat(np.arange(CASES), coast.size)
    t_b = np.tile(coast, CASES)
    variation = cycle_phase_variation(profile, speed, accel, jerk, braking)
    weights = rng.normal(size=(CASES, 3))
    direct = rng.normal(size=CASES) * 1e3
    cycles = SlewingCycles(profile, speed, accel, jerk, braking)
    combination = combination_problem(system, load, cycles, weights, direct, window)
    slowest = system.natural_frequencies_rad_s[:, :1]
    rates = (system.damping_force_weights(weights)
             + rng.normal(size=(CASES, 3)) * np.abs(weights) / slowest)
    rated = combination_problem(system, load, cycles, weights, direct, window, rates)
    _, _, _, _, coordinate = coast_time_problem(system, load, profile, speed, accel, jerk,
                                                LOW, HIGH, 1, window, braking)
    one_hot = np.zeros((CASES, 3))
    one_hot[:, 1] = 1.0
    exact = phase_end_rates(system, load, profile, speed, accel, jerk, braking)
    for f, w, v in ((coordinate(case, t_b)[1], one_hot, None),
                    (combination(case, t_b)[1], weights, None),
                    (rated(case, t_b)[1], weights, rates)):
        bound = coast_time_lipschitz(system, load, w, variation, v)
        tighter = coast_time_lipschitz(system, load, w, variation, v, exact)
        assert np.all(tighter <= bound * (1 + 1e-12))
        steps = np.abs(np.diff(f.reshape(CASES, -1), axis=1)) / np.diff(coast)
        worst = np.max(steps, axis=1)
        assert np.all(worst <= tighter * (1 + 1e-9))
        assert np.max(worst / bound) > 0.2  # and not vacuous: near the steepest slope
        assert np.max(worst / tighter) > 0.3


def test_phase_end_rates_of_one_undamped_mode():
    """One mode ξ̈ + ω²ξ = g·a under a rectangular phase of length t_a: after it the free
    vibration's rate amplitude is |g|·a·|2·sin(ω·t_a/2)|/ω (at most its bound |g|·V/ω,
    V = 2a)."""
    mass, stiffness = np.array([[[2.0]]]), np.array([[[50.0]]])
    system = modal_system(mass, stiffness)
    load = np.array([[3.0]])
    speed, accel = np.array([0.02]), np.array([0.003])
    found = phase_end_rates(system, load, "rectangular", speed, accel, None, accel)
    omega, g, t_a = 5.0, 1.5, 0.02 / 0.003
    assert found[0, 0] == pytest.approx(abs(g) * 0.003 * abs(2 * np.sin(omega * t_a / 2))
                                        / omega, rel=1e-10)


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_f_bends_no_more_than_the_curvature_bound(profile, zeta):
    """f(m) ≤ max(f(a), f(b)) + M·(b − a)²/8 at the midpoint m of every interval [a, b] of
    a dense t_B grid, widths from 2 grid steps to a quarter of the range, for x2, x1 and a
    random w·q (`coast_time_curvature`); and the bound is approached somewhere."""
    rng, system, load, speed, accel, braking, jerk, window = _setting(7, profile, zeta)
    coast = np.linspace(LOW, HIGH, 2049)
    case = np.repeat(np.arange(CASES), coast.size)
    t_b = np.tile(coast, CASES)
    braking_variation = phase_variation(profile, speed, braking, jerk)
    nearest = 0.0
    for dof, w in ((1, None), (0, None), (1, rng.normal(size=(CASES, 3)))):
        if w is None:
            w = np.zeros((CASES, 3))
            w[:, dof] = 1.0
            _, _, _, _, problem = coast_time_problem(system, load, profile, speed, accel,
                                                     jerk, LOW, HIGH, dof, window, braking)
            f = problem(case, t_b)[1].reshape(CASES, -1)
        else:
            cycles = SlewingCycles(profile, speed, accel, jerk, braking)
            problem = combination_problem(system, load, cycles, w, np.zeros(CASES), window)
            f = problem(case, t_b)[1].reshape(CASES, -1)
        bound = coast_time_curvature(system, load, w, braking_variation)
        for half in (1, 4, 16, 64, 256):
            a, m, b = f[:, :-2 * half], f[:, half:-half], f[:, 2 * half:]
            allowance = bound[:, None] * (2 * half * (coast[1] - coast[0]))**2 / 8
            rise = m - np.maximum(a, b)
            assert np.all(rise <= allowance * (1 + 1e-9) + 1e-12 * np.max(f))
            nearest = max(nearest, float(np.max(rise / allowance)))
    assert nearest > 0.05  # not vacuous


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_f_bends_no_more_than_the_free_vibration_bound(profile, zeta):
    """On every interval [a, b] of a dense t_B grid (widths of 2 to 256 steps, up to 1.5 s)
    the window has room for (`free_curvature_width`), for x2, for a combination with a
    direct term in φ̈ (the ring torque's form: φ̈ jumps with t_B) and for one with rate
    weights on q̇ too (`FreeVibrationBound`, `coast_time_curvature_free`):
    - at every point inside, f lies below its chord plus M·(t_B − a)·(b − t_B)/2 with the
      members' curvature M (`FreeVibrationBound.curvature`), approached somewhere, and
      half of M fails;
    - everywhere on it f stays below `FreeVibrationBound.top` (the slow modes by their
      curvature, the fast ones by their amplitude), approached somewhere."""
    rng, system, load, speed, accel, braking, jerk, window = _setting(11, profile, zeta)
    coast = np.linspace(LOW, HIGH, 2049)
    step = coast[1] - coast[0]
    case = np.repeat(np.arange(CASES), coast.size)
    t_b = np.tile(coast, CASES)
    moduli = phase_end_moduli(system, load, profile, speed, accel, jerk, braking)
    room = free_curvature_width(window, phase_lengths(profile, speed, accel, jerk, braking))
    weights = rng.normal(size=(CASES, 3))
    direct = rng.normal(size=CASES) * 1e3
    cycles = SlewingCycles(profile, speed, accel, jerk, braking)
    slowest = system.natural_frequencies_rad_s[:, :1]
    rates = (system.damping_force_weights(weights)
             + rng.normal(size=(CASES, 3)) * np.abs(weights) / slowest)
    one_hot = np.zeros((CASES, 3))
    one_hot[:, 1] = 1.0
    _, _, _, _, coordinate = coast_time_problem(system, load, profile, speed, accel, jerk,
                                                LOW, HIGH, 1, window, braking)
    forms = ((coordinate, one_hot, None),
             (combination_problem(system, load, cycles, weights, direct, window), weights,
              None),
             (combination_problem(system, load, cycles, weights, direct, window, rates),
              weights, rates))
    nearest, nearest_top, broken = 0.0, 0.0, False
    cases = np.arange(CASES)
    for problem, w, v in forms:
        f = problem(case, t_b)[1].reshape(CASES, -1)
        free = coast_time_curvature_free(system, w, moduli, room, v)
        bound = free.curvature()
        assert np.all(np.isfinite(bound))
        for half in (1, 4, 16, 64, 128):
            width = 2 * half * step
            n_left = f.shape[1] - 2 * half
            a, b = f[:, :n_left], f[:, 2 * half:]
            held = width <= room[:, None] - coast[None, 2 * half:]
            assert np.any(held)
            top = free.top(np.repeat(cases, n_left), a.ravel(), b.ravel(),
                           np.tile(coast[:n_left], CASES),
                           np.tile(coast[2 * half:], CASES)).reshape(CASES, n_left)
            assert np.all(np.isinf(top[~held]))
            highest = np.maximum(a, b)
            for k in range(1, 2 * half):
                x = k * step
                inner = f[:, k:n_left + k]
                allowance = bound[:, None] * x * (width - x) / 2
                chord = a + (b - a) * (x / width)
                rise = np.where(held, inner - chord, -np.inf)
                assert np.all(rise <= allowance * (1 + 1e-9) + 1e-12 * np.max(f))
                nearest = max(nearest, float(np.max(rise / allowance)))
                broken |= bool(np.any(rise > 0.5 * allowance + 1e-12 * np.max(f)))
                assert np.all(inner[held] <= top[held] * (1 + 1e-9) + 1e-12 * np.max(f))
                with np.errstate(invalid="ignore", divide="ignore"):
                    share = (inner - highest) / (top - highest)
                nearest_top = max(nearest_top, float(np.nanmax(np.where(held, share, 0.0))))
    assert nearest > 0.05  # not vacuous
    assert broken  # half the curvature would not hold
    assert nearest_top > 0.05


def test_chord_bend_top_is_the_largest_of_chord_and_parabola():
    """`chord_bend_top` against a dense sampling of chord + M·(t − a)·(b − t)/2: equal to
    the sampling's top (to its resolution), never below it, and at most max + M·w²/8."""
    rng = np.random.default_rng(4)
    f_a, f_b = rng.uniform(0, 2, 400), rng.uniform(0, 2, 400)
    width, bend = rng.uniform(0.1, 3, 400), rng.uniform(0, 2, 400)
    bend[:20] = 0.0
    u = np.linspace(0, 1, 20001)[None, :]
    x = u * width[:, None]
    sampled = np.max(f_a[:, None] + (f_b - f_a)[:, None] * u
                     + bend[:, None] * x * (width[:, None] - x) / 2, axis=1)
    top = chord_bend_top(f_a, f_b, width, bend)
    assert np.all(top >= sampled - 1e-12)
    np.testing.assert_allclose(top, sampled, rtol=1e-7)
    assert np.all(top <= np.maximum(f_a, f_b) + bend * width**2 / 8 + 1e-12)
    assert np.all(chord_bend_top(f_a, f_b, width, np.inf) == np.inf)


@pytest.mark.parametrize("zeta", [0.0, 0.05])
@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_screened_search_finds_what_the_whole_range_gives(profile, zeta):
    """The worst t_B of x2 and of a combination, screened and over the whole range: the
    same value (1e-9) at the same t_B (the searches' tolerance), never below it; undamped
    and damped."""
    rng, system, load, speed, accel, braking, jerk, window = _setting(5, profile, zeta, 4)
    listed = np.linspace(LOW, HIGH, 7)
    listed_case = np.repeat(np.arange(CASES), listed.size)
    listed_coast = np.tile(listed, CASES)
    low, high = np.full(CASES, LOW), np.full(CASES, HIGH)
    variation = cycle_phase_variation(profile, speed, accel, jerk, braking)
    omega = system.natural_frequencies_rad_s[:, -1]
    periods = 2 * np.pi / omega

    # x2
    _, _, _, _, problem = coast_time_problem(system, load, profile, speed, accel, jerk, low,
                                             high, 1, window, braking)
    whole = worst_coast_time(system, load, profile, speed, accel, jerk, low, high, 1, window,
                             deceleration_rad_s2=braking)
    one_hot = np.zeros((CASES, 4))
    one_hot[:, 1] = 1.0

    def evaluate(case, t_b):
        peak, value, _ = problem(case, t_b)
        return value, (peak.t_max,)

    def runs(owner, a, b):
        found = worst_coast_time(system.take(owner), load[owner], profile, speed[owner],
                                 accel[owner], None if jerk is None else jerk[owner], a, b, 1,
                                 window[owner], deceleration_rad_s2=braking[owner])
        return found.coast_time_s, np.abs(found.peak.value), (found.peak.t_max,)

    screened = screened_search(evaluate, runs, low, high, periods,
                               coast_time_lipschitz(system, load, one_hot, variation),
                               listed_case, listed_coast, evaluate(listed_case, listed_coast)[0])
    assert np.any(screened.searched_fraction < 0.5)  # the screen left parts out
    np.testing.assert_allclose(screened.value, np.abs(whole.peak.value), rtol=1e-9)
    np.testing.assert_allclose(screened.coast_time_s, whole.coast_time_s, atol=1e-6)
    # with the curvature bound too: less searched, the same answer
    bent = screened_search(evaluate, runs, low, high, periods,
                           coast_time_lipschitz(system, load, one_hot, variation),
                           listed_case, listed_coast, evaluate(listed_case, listed_coast)[0],
                           coast_time_curvature(system, load, one_hot,
                                                phase_variation(profile, speed, braking, jerk)))
    assert np.all(bent.searched_fraction <= screened.searched_fraction + 1e-12)
    np.testing.assert_allclose(bent.value, np.abs(whole.peak.value), rtol=1e-9)
    np.testing.assert_allclose(bent.coast_time_s, whole.coast_time_s, atol=1e-6)

    # a combination w·q + c·φ̈
    weights = rng.normal(size=(CASES, 4))
    direct = rng.normal(size=CASES) * 1e3
    cycles = SlewingCycles(profile, speed, accel, jerk, braking)
    combination = combination_problem(system, load, cycles, weights, direct, window)
    reference = combination_sweep(system, load, cycles, weights, direct, window,
                                  [listed] * CASES, True)

    def evaluate_c(case, t_b):
        found, value, _ = combination(case, t_b)
        return value, (found.value,)

    def runs_c(owner, a, b):
        found = combination_sweep(system.take(owner), load[owner], cycles.take(owner),
                                  weights[owner], direct[owner], window[owner],
                                  [np.array([x, y]) for x, y in zip(a, b, strict=True)], True)
        return found.coast_time_s, np.abs(found.value), (found.value,)

    screened = screened_search(evaluate_c, runs_c, low, high, periods,
                               coast_time_lipschitz(system, load, weights, variation),
                               listed_case, listed_coast,
                               evaluate_c(listed_case, listed_coast)[0])
    np.testing.assert_allclose(screened.kept[0], reference.value, rtol=1e-9)
    np.testing.assert_allclose(screened.coast_time_s, reference.coast_time_s, atol=1e-4)

    # the same with rate weights (the damped torque's form) and the free-vibration bound:
    # less searched, the same answer
    rates = system.damping_force_weights(weights) if zeta > 0 else None
    rated = combination_problem(system, load, cycles, weights, direct, window, rates)
    reference = combination_sweep(system, load, cycles, weights, direct, window,
                                  [listed] * CASES, True, rates)

    def evaluate_r(case, t_b):
        found, value, _ = rated(case, t_b)
        return value, (found.value,)

    def runs_r(owner, a, b):
        found = combination_sweep(system.take(owner), load[owner], cycles.take(owner),
                                  weights[owner], direct[owner], window[owner],
                                  [np.array([x, y]) for x, y in zip(a, b, strict=True)], True,
                                  None if rates is None else rates[owner])
        return found.coast_time_s, np.abs(found.value), (found.value,)

    moduli = phase_end_moduli(system, load, profile, speed, accel, jerk, braking)
    lipschitz = coast_time_lipschitz(system, load, weights, variation, rates,
                                     np.maximum(*moduli))
    at_listed = evaluate_r(listed_case, listed_coast)[0]
    plain = screened_search(evaluate_r, runs_r, low, high, periods, lipschitz, listed_case,
                            listed_coast, at_listed)
    free = coast_time_curvature_free(
        system, weights, moduli,
        free_curvature_width(window, phase_lengths(profile, speed, accel, jerk, braking)),
        rates)
    bent = screened_search(evaluate_r, runs_r, low, high, periods, lipschitz, listed_case,
                           listed_coast, at_listed, None, free)
    assert np.sum(bent.searched_fraction) < np.sum(plain.searched_fraction)
    for found in (plain, bent):
        np.testing.assert_allclose(found.kept[0], reference.value, rtol=1e-9)
        np.testing.assert_allclose(found.coast_time_s, reference.coast_time_s, atol=1e-4)


def test_the_screen_refuses_a_window_that_ends_during_braking():
    """The Lipschitz bound rests on the braking response having settled at the window's
    end: a window ending before t_a + t_B + t_d of the longest t_B is refused (the review
    measured slopes up to 2,645 × L there); one that holds it passes."""
    from loadcheck.dynamics.structure_modes import require_settled_window

    speed, acceleration = np.array([0.01, 0.02]), np.array([0.002, 0.004])
    braking = np.array([0.002, 0.002])
    ends = speed / acceleration + 8.0 + speed / braking  # 18 s, 23 s
    require_settled_window(ends, speed, acceleration, braking, np.array([8.0, 8.0]))
    with pytest.raises(ValueError, match=r"^1 case.*ends before the braking"):
        require_settled_window(ends - np.array([0.0, 0.5]), speed, acceleration, braking,
                               np.array([8.0, 8.0]))
