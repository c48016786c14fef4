"""Slewing motion profiles: the cycle of Stölzner et al. (2020) Figure 4."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.integrate import quad

from loadcheck.dynamics import PROFILES, Excitation, acceleration_phase, slewing_acceleration

from .signals import values_at


def _integrals(s: Excitation, case: int, t_end: float) -> tuple[float, float]:
    """Speed and angle at t_end by quadrature over each segment."""
    knots = s.t_knots[case]
    knots = np.unique(np.concatenate([knots[knots < t_end], [0.0, t_end]]))
    f = lambda t: values_at(s, [t])[case, 0]  # noqa: E731
    speed = sum(quad(f, a, b)[0] for a, b in itertools.pairwise(knots))
    angle = sum(
        quad(lambda t: (t_end - t) * f(t), a, b)[0]
        for a, b in itertools.pairwise(knots)
    )
    return speed, angle


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_cycle_reaches_speed_then_stops(profile):
    speed, acceleration, coast = np.array([0.021, 0.042]), np.array([0.003, 0.0028]), np.array(
        [4.0, 0.0])
    jerk = np.array([1.0, 3.0]) if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, speed, acceleration, coast, jerk)
    t_a = speed / acceleration
    np.testing.assert_allclose(s.end_time_s, 2 * t_a + coast, rtol=1e-14)
    for case in range(2):
        reached, _ = _integrals(s, case, float(t_a[case]))
        assert reached == pytest.approx(speed[case], rel=1e-10)  # mean acceleration ω/t_a
        stopped, angle = _integrals(s, case, float(s.end_time_s[case]) + 1.0)
        assert abs(stopped) < 1e-12
        # angle slewed: ω·(t_a + t_B) for any profile symmetric in time within each phase
        assert angle == pytest.approx(speed[case] * (t_a[case] + coast[case]), rel=1e-10)
        assert values_at(s, [float(s.end_time_s[case]) + 5.0])[case, 0] == 0.0


def test_rectangular_is_plus_minus_mean_acceleration():
    s = slewing_acceleration("rectangular", 0.021, 0.003, 2.0)
    t = np.array([0.0, 3.5, 6.999, 7.0, 8.9, 9.0, 15.999, 16.0, 20.0])
    np.testing.assert_allclose(values_at(s, t)[0],
                               [0.003, 0.003, 0.003, 0, 0, -0.003, -0.003, 0, 0])


def test_jerk_limited_plateau_keeps_the_mean():
    speed, acceleration, jerk = 0.021, 0.003, 1.5
    t_a = speed / acceleration
    s = slewing_acceleration("jerk_limited", speed, acceleration, 0.0, jerk)
    plateau = speed / (t_a - jerk)
    np.testing.assert_allclose(values_at(s, [0.0, jerk / 2, jerk, t_a / 2, t_a - jerk / 2])[0],
                               [0.0, plateau / 2, plateau, plateau, plateau / 2], rtol=1e-12)
    assert plateau > acceleration


def test_unknown_profile_and_bad_jerk_are_refused():
    with pytest.raises(ValueError, match="unknown motion profile 'sinusoidal'"):
        slewing_acceleration("sinusoidal", 0.02, 0.003, 0.0)
    with pytest.raises(ValueError, match="jerk_time_s"):
        slewing_acceleration("jerk_limited", 0.021, 0.003, 0.0)
    with pytest.raises(ValueError, match="at most half"):
        slewing_acceleration("jerk_limited", 0.021, 0.003, 0.0, 4.0)
    with pytest.raises(ValueError, match="coast time"):
        slewing_acceleration("rectangular", 0.021, 0.003, -1.0)


def test_a_new_profile_is_one_registry_entry():
    def triangular(speed, t_a, jerk):
        zero = np.zeros_like(speed)
        peak = 2 * speed / t_a
        return Excitation(
            np.stack([zero, t_a / 2, t_a], axis=1),
            np.stack([zero, peak, zero], axis=1),
            np.stack([peak / (t_a / 2), -peak / (t_a / 2), zero], axis=1),
        )

    PROFILES["triangular"] = triangular
    try:
        s = slewing_acceleration("triangular", 0.02, 0.004, 1.0)
        reached, _ = _integrals(s, 0, 5.0)
        assert reached == pytest.approx(0.02, rel=1e-12)
        assert acceleration_phase("triangular", 0.02, 0.004).n_knots == 3
    finally:
        del PROFILES["triangular"]
