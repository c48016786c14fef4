"""`peak_abs`: the global maximum of |q_k(t)|, against dense sampling and integration."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import (
    acceleration_phase,
    modal_system,
    peak_abs,
    response,
    slewing_acceleration,
)
from loadcheck.dynamics.peaks import grid
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, identify

from .conftest import chain
from .signals import concatenate, shifted


def _batch(rng: np.random.Generator, random_model, n: int, profile: str):
    cases = [random_model(rng) for _ in range(n)]
    p = identify(*(np.array([c[k] for c in cases]) for k in (
        "load_kg", "rope_length_m", "omega1_rad_s", "omega2_rad_s")))
    get = lambda k: np.array([c[k] for c in cases])  # noqa: E731
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, get("speed_rad_s"), get("acceleration_rad_s2"),
                             get("coast_time_s"), jerk)
    return p, p.load_vector(get("radius_m")), s


def _sampled_max(system, load, s, dof, t_end, n_coarse=60001, n_fine=4001):
    """Dense sampling, then a second dense sampling around the best sample."""
    t = np.linspace(0.0, t_end, n_coarse)
    q, _ = response(system, load, s, t)
    j = int(np.argmax(np.abs(q[0, dof])))
    fine = np.linspace(t[max(j - 1, 0)], t[min(j + 1, t.size - 1)], n_fine)
    qf, _ = response(system, load, s, fine)
    return float(np.max(np.abs(qf[0, dof]))), float(np.max(np.abs(q[0, dof])))


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("rectangular", 0.05),
                                               ("jerk_limited", 0.0), ("jerk_limited", 0.2)])
@pytest.mark.parametrize("dof", [LOAD, STRUCTURE])
def test_peak_is_the_global_maximum(profile, zeta, dof, random_model):
    rng = np.random.default_rng(100 + dof + int(100 * zeta) + len(profile))
    p, load, s = _batch(rng, random_model, 40, profile)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    peak = peak_abs(system, load, s, dof, 60.0)
    for c in range(0, 40, 4):
        one = system.take([c])
        refined, coarse = _sampled_max(one, load[c], s.take([c]), dof, 60.0)
        ours = abs(peak.value[c])
        assert ours >= coarse * (1 - 1e-14)  # never below any sample
        assert ours == pytest.approx(refined, rel=1e-9)
        # value, q and t_max are consistent
        q, q_dot = response(one, load[c], s.take([c]), [peak.t_max[c]])
        np.testing.assert_allclose(peak.q[c], q[0, :, 0], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(peak.q_dot[c], q_dot[0, :, 0], rtol=1e-10,
                                   atol=1e-10 * np.abs(q_dot).max())
        assert peak.value[c] == peak.q[c, dof]


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.03)])
def test_peak_agrees_with_integration_events(profile, zeta, random_model, reference_peak):
    rng = np.random.default_rng(7 + len(profile))
    p, load, s = _batch(rng, random_model, 4, profile)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    peak = peak_abs(system, load, s, STRUCTURE, 60.0)
    for c in range(4):
        ref, _ = reference_peak(p.mass_matrix()[c], p.stiffness_matrix()[c], zeta, load[c],
                                s.t_knots[c], s.values[c], s.slopes[c], STRUCTURE, 60.0)
        assert peak.value[c] == pytest.approx(ref.value, rel=1e-8)
        assert peak.t_max[c] == pytest.approx(ref.t_max, abs=1e-5)
        assert peak.q[c, LOAD] == pytest.approx(ref.q[LOAD], rel=1e-6)


def test_all_equal_peaks_of_a_free_vibration():
    """One undamped mass after a pulse: every crest is the maximum; the value is exact."""
    omega, t_a = 2.0, 1.0
    pulse = acceleration_phase("rectangular", 0.003 * t_a, 0.003)
    peak = peak_abs(modal_system([[1.0]], [[omega**2]]), [1.0], pulse, 0, 60.0)
    assert abs(peak.value[0]) == pytest.approx(2 * np.sin(omega * t_a / 2) * 0.003 / omega**2,
                                               rel=1e-13)


def test_window_shorter_than_the_motion_and_maximum_at_its_end():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    s = slewing_acceleration("rectangular", 0.021, 0.003, 5.0)
    t_end = 0.4  # early in the acceleration: |x2| still grows
    peak = peak_abs(system, p.load_vector(75.0), s, STRUCTURE, t_end)
    assert peak.t_max[0] == pytest.approx(t_end, abs=1e-12)
    q, _ = response(system, p.load_vector(75.0), s, np.linspace(0, t_end, 2001))
    assert abs(peak.value[0]) == pytest.approx(np.abs(q[0, STRUCTURE]).max(), rel=1e-12)


def test_rigid_body_mode_growth_is_found_at_the_window_end():
    """FEM 1.001 model: the drive's displacement x grows with the slewing angle."""
    m1, m2, k1 = 2500.0, 30000.0, 2500.0 * 9.81 / 10.0
    system = modal_system([[m1, m1], [0.0, m2]], [[k1, 0.0], [-k1, 0.0]])
    s = slewing_acceleration("rectangular", 0.02, 0.004, 3.0)
    peak = peak_abs(system, [0.0, (m1 + m2) * 40.0], s, 1, 60.0)
    t = np.linspace(0, 60, 60001)
    q, _ = response(system, [0.0, (m1 + m2) * 40.0], s, t)
    assert abs(peak.value[0]) == pytest.approx(np.abs(q[0, 1]).max(), rel=1e-9)
    assert abs(peak.value[0]) >= np.abs(q[0, 1]).max() * (1 - 1e-14)


def test_zero_response_and_late_start():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    s = slewing_acceleration("rectangular", 0.021, 0.003, 5.0)
    zero = peak_abs(system, [0.0, 0.0], s, STRUCTURE, 60.0)
    assert zero.value[0] == 0.0
    late = peak_abs(system, p.load_vector(75.0), shifted(s, 30.0), STRUCTURE, 31.0)
    early = peak_abs(system, p.load_vector(75.0), s, STRUCTURE, 1.0)
    assert late.value[0] == pytest.approx(early.value[0], rel=1e-12)
    assert late.t_max[0] == pytest.approx(early.t_max[0] + 30.0, abs=1e-9)


def test_different_windows_per_case_and_broadcast_system():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    s = slewing_acceleration("rectangular", [0.021] * 3, [0.003] * 3, [0.0, 5.0, 10.0])
    windows = np.array([10.0, 30.0, 60.0])
    together = peak_abs(system, p.load_vector(75.0), s, STRUCTURE, windows)
    for c in range(3):
        alone = peak_abs(system, p.load_vector(75.0), s.take([c]), STRUCTURE, windows[c])
        assert together.value[c] == alone.value[0]
        assert together.t_max[c] <= windows[c]


def test_bad_arguments_are_refused():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    s = slewing_acceleration("rectangular", 0.021, 0.003, 5.0)
    with pytest.raises(ValueError, match="dof 2"):
        peak_abs(system, p.load_vector(75.0), s, 2, 60.0)
    with pytest.raises(ValueError, match="t_end"):
        peak_abs(system, p.load_vector(75.0), s, 1, 0.0)
    with pytest.raises(ValueError, match="negative"):
        peak_abs(system, p.load_vector(75.0), shifted(s, -1.0), 1, 60.0)
    with pytest.raises(ValueError, match="batch sizes"):
        peak_abs(system.take([0, 0]), p.load_vector(75.0), concatenate([s, s, s]), 1,
                 60.0)


def _fem_swing_model(rope_length_m: float):
    """FEM 1.001's model (q = [z, x]): the swing z after the motion is one undamped mode."""
    m1, m2 = 2500.0, 30000.0
    k1 = m1 * 9.81 / rope_length_m
    system = modal_system([[m1, m1], [0.0, m2]], [[k1, 0.0], [-k1, 0.0]])
    return system, np.array([0.0, (m1 + m2) * 40.0]), np.sqrt(9.81 / rope_length_m + k1 / m2)


def _refined_maximum(system, load, s, dof, t_from, t_to):
    """max |q_dof| on [t_from, t_to] by dense sampling, each local maximum resampled finely."""
    t = np.linspace(t_from, t_to, 40001)
    q = np.abs(response(system, load, s, t)[0][0, dof])
    local = np.nonzero((q[1:-1] >= q[:-2]) & (q[1:-1] >= q[2:]))[0] + 1
    best = max(q[0], q[-1])
    step = t[1] - t[0]
    for k in local:
        fine = np.linspace(t[k] - step, t[k] + step, 2001)
        best = max(best, np.abs(response(system, load, s, fine)[0][0, dof]).max())
    return best


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_t_max_among_equal_crests_is_the_earliest_and_stable(profile):
    """Equal crests recur after the motion; t_max is the first, whatever the rounding.

    The speed arrives as 0.0105 rad/s, through an rpm round trip (as from a workbook) and
    perturbed by ±1e-12 relative: t_max must not jump from crest to crest (a period apart).
    """
    system, load, omega = _fem_swing_model(rope_length_m=10.0)
    speed, acceleration = 0.0105, 0.01
    # a short t_a (< T/2) and t_B such that the residual swing after braking is largest
    coast = 3 * np.pi / omega - speed / acceleration
    rpm = speed * 60 / (2 * np.pi)
    speeds = np.array([speed, rpm * 2 * np.pi / 60, speed * (1 + 1e-12), speed * (1 - 1e-12)])
    jerk = np.full(4, 0.3) if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, speeds, acceleration, coast, jerk)
    peak = peak_abs(system.take(np.zeros(4, dtype=int)), load, s, 0, 60.0)
    end_of_motion = float(s.end_time_s[0])
    period = 2 * np.pi / omega
    # the premise: the maximum is one of the equal crests of the free vibration
    assert end_of_motion < peak.t_max[0] < end_of_motion + period / 2
    assert np.ptp(peak.t_max) < 1e-6
    assert np.ptp(np.abs(peak.value)) <= 1e-11 * abs(peak.value[0])
    # no earlier crest comes within the tolerance (independent check by dense sampling)
    one = (system, load, s.take([0]))
    earlier = _refined_maximum(*one, 0, 0.0, peak.t_max[0] - period / 8)
    assert earlier < abs(peak.value[0]) * (1 - 1e-9)
    later = _refined_maximum(*one, 0, peak.t_max[0] + period / 8, 60.0)
    assert later == pytest.approx(abs(peak.value[0]), rel=1e-9)  # the crests do recur


def test_t_max_is_the_first_of_the_equal_crests_after_a_pulse():
    """One undamped mass after a rectangular pulse: q = A·cos(ω(t − t_a) + φ) for t ≥ t_a."""
    omega, t_a, acceleration = 2.0, 1.0, 0.003
    pulse = acceleration_phase("rectangular", acceleration * t_a, acceleration)
    system = modal_system([[1.0]], [[omega**2]])
    peak = peak_abs(system, [1.0], pulse, 0, 60.0)
    # from the state at t_a: the first crest of |q| after it
    q, q_dot = response(system, [1.0], pulse, [t_a])
    phase = np.arctan2(-q_dot[0, 0, 0] / omega, q[0, 0, 0])  # q = A·cos(ωτ + phase)
    first = t_a + np.mod(-phase, np.pi) / omega
    assert peak.t_max[0] == pytest.approx(first, abs=1e-9)


@pytest.mark.parametrize("group_rows", [1, 10**9])  # one product per table, or batched
@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.05)])
def test_shared_tables_of_a_sweep_change_nothing(profile, zeta, group_rows, random_model,
                                                 monkeypatch):
    """Cases repeating one decomposed system (a t_B sweep) share their phasor tables."""
    monkeypatch.setattr(grid, "GROUP_ROWS", group_rows)  # read where the product is formed
    rng = np.random.default_rng(31 + len(profile))
    p, load, _ = _batch(rng, random_model, 6, profile)
    case = np.repeat(np.arange(6), 9)
    coast = np.tile(np.linspace(0.0, 20.0, 9), 6)
    c = random_model(rng)
    jerk = np.full(case.size, c["jerk_time_s"]) if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, c["speed_rad_s"], c["acceleration_rad_s2"], coast, jerk)
    shared = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta).take(case)
    alone = modal_system(p.mass_matrix()[case], p.stiffness_matrix()[case], zeta)
    assert shared.source is not None and alone.source is None
    a = peak_abs(shared, load[case], s, STRUCTURE, 60.0)
    b = peak_abs(alone, load[case], s, STRUCTURE, 60.0)
    np.testing.assert_allclose(a.value, b.value, rtol=1e-12)
    np.testing.assert_allclose(a.t_max, b.t_max, atol=1e-9)


def test_a_flat_stretch_near_critical_damping_is_settled_quickly():
    """Near-critical damping settles on its static value: |q| is flat near the best value,
    which must not make every interval ambiguous round after round (it used to explode in
    time and memory)."""
    from loadcheck.dynamics import modal_system, peak_abs, response, slewing_acceleration

    mass = np.array([[[2500.0, 2500.0], [0.0, 8884.0]]])
    stiffness = np.array([[[4905.0, 0.0], [-4905.0, 29600.0]]])
    load = -np.array([[2500.0, 8884.0]]) * 75.0
    excitation = slewing_acceleration("rectangular", 0.021, 0.003, 10.0)
    for zeta in (0.3, 0.5, 0.9):
        system = modal_system(mass, stiffness, zeta)
        peak = peak_abs(system, load, excitation, 1, 60.0)
        times = np.linspace(0.0, 60.0, 60001)
        q, _ = response(system, load, excitation, times)
        sampled = np.max(np.abs(q[0, 1]))
        assert sampled <= abs(peak.value[0]) * (1 + 1e-9)
        assert abs(peak.value[0]) <= sampled * (1 + 1e-6)  # dense samples come close


# --- a coordinate that jumps at its knots (`Coordinate.jumps`) ------------------------


def _jumping_excitation(rng, n, n_knots=6):
    """Random steps and ramps: s jumps at almost every knot, some knots repeated."""
    from loadcheck.dynamics import Excitation

    gaps = rng.uniform(0.0, 6.0, (n, n_knots))
    gaps[rng.random((n, n_knots)) < 0.15] = 0.0
    knots = np.cumsum(gaps, axis=1)
    values = rng.uniform(-0.004, 0.004, (n, n_knots))
    slopes = rng.uniform(-0.002, 0.002, (n, n_knots)) * (rng.random((n, n_knots)) < 0.5)
    slopes[:, -1] = 0.0
    return Excitation(knots, values, slopes)


def _combination(system, load, s, weights, c, times, left=False):
    """w·q(t) + c·s(t) of one case at ``times``; ``left``: s's left limits there."""
    from .signals import values_at

    q, _ = response(system, load, s, times[None, :])
    at = np.nextafter(times, -np.inf) if left else times
    return weights @ q[0] + c * values_at(s, at[None, :])[0]


def _sampled_combination(system, load, s, weights, c, t_end, n_coarse=60001, n_fine=4001):
    """Dense sampling with both one-sided limits at every knot in the window, then a
    second dense sampling around the best sample: (refined max |T|, coarse max |T|)."""
    knots = s.t_knots[0][s.t_knots[0] <= t_end]

    def largest(times):
        both = np.concatenate([_combination(system, load, s, weights, c, times),
                               _combination(system, load, s, weights, c, knots, left=True)])
        at = np.concatenate([times, knots])
        j = int(np.argmax(np.abs(both)))
        return abs(both[j]), at[j]

    t = np.union1d(np.linspace(0.0, t_end, n_coarse), knots)
    coarse, at = largest(t)
    j = int(np.searchsorted(t, at))
    fine, _ = largest(np.union1d(np.linspace(t[max(j - 1, 0)], t[min(j + 1, t.size - 1)],
                                             n_fine), knots))
    return max(fine, coarse), coarse


@pytest.mark.parametrize(("excitation", "zeta"), [
    ("rectangular", 0.0), ("rectangular", 0.05), ("jerk_limited", 0.0),
    ("jerk_limited", 0.2), ("steps and ramps", 0.0), ("steps and ramps", 0.03)])
def test_a_jumping_combination_is_the_global_maximum(excitation, zeta, random_model):
    """|w·q + c·s| of the vibration model against dense sampling with both limits at
    every knot; the value reported is one of the two limits at t_max, the larger one
    where t_max is a knot (the right one on equality)."""
    from loadcheck.dynamics.combination import largest_combination

    from .signals import values_at

    rng = np.random.default_rng(8100 + int(100 * zeta) + len(excitation))
    n = 12
    profile = "rectangular" if excitation == "steps and ramps" else excitation
    p, load, s = _batch(rng, random_model, n, profile)
    if excitation == "steps and ramps":
        s = _jumping_excitation(rng, n)
    elif profile == "rectangular":  # some with t_B = 0: a knot repeated
        s = slewing_acceleration("rectangular", 0.02, 0.003, np.r_[0.0, 0.0,
                                 rng.uniform(0.0, 20.0, n - 2)])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    weights = np.zeros((n, 2))
    weights[:, STRUCTURE] = -30.0 * p.structure_stiffness_n_per_m
    weights[:, LOAD] = weights[:, STRUCTURE] * rng.uniform(-0.5, 0.5, n)
    c = np.abs(weights[:, STRUCTURE]) * rng.uniform(-500.0, 500.0, n)
    window = np.where(rng.random(n) < 0.3, rng.uniform(2.0, 30.0, n), 60.0)
    found = largest_combination(system, load, s, weights, c, window)
    for k in range(n):
        one, s_k = system.take([k]), s.take([k])
        refined, coarse = _sampled_combination(one, load[k], s_k, weights[k], c[k], window[k])
        ours = abs(found.value[k])
        assert ours >= coarse * (1 - 1e-12)  # never below a sample (nor a knot's limit)
        assert ours == pytest.approx(refined, rel=1e-9)
        at = np.array([found.t_max[k]])
        right = _combination(one, load[k], s_k, weights[k], c[k], at)[0]
        left = _combination(one, load[k], s_k, weights[k], c[k], at, left=True)[0]
        assert min(abs(found.value[k] - right), abs(found.value[k] - left)) <= 1e-9 * ours
        if values_at(s_k, at)[0, 0] != values_at(s_k, np.nextafter(at, -np.inf))[0, 0]:
            larger = right if abs(right) >= abs(left) else left  # a jump at t_max
            assert found.value[k] == pytest.approx(larger, rel=1e-9)


@pytest.mark.parametrize("n_dof", [3, 4])
def test_a_jumping_combination_of_more_modes_is_the_global_maximum(n_dof):
    """Spring-mass chains (every mode elastic), damped, random steps and ramps."""
    from loadcheck.dynamics.combination import largest_combination

    rng = np.random.default_rng(8300 + n_dof)
    n = 8
    mass, stiffness, load = chain(rng, n, n_dof)
    system = modal_system(mass, stiffness, 0.02)
    s = _jumping_excitation(rng, n)
    weights = rng.uniform(-1e3, 1e3, (n, n_dof))
    c = rng.uniform(-1e6, 1e6, n)
    found = largest_combination(system, load, s, weights, c, 40.0)
    for k in range(n):
        refined, coarse = _sampled_combination(system.take([k]), load[k], s.take([k]),
                                               weights[k], c[k], 40.0)
        assert abs(found.value[k]) >= coarse * (1 - 1e-12)
        assert abs(found.value[k]) == pytest.approx(refined, rel=1e-9)


def test_jumps_is_set_only_where_the_combination_can_jump():
    """On for a rectangular profile's φ̈ with c ≠ 0; off for c = 0, for the jerk-limited
    profile (φ̈ continuous) and for a coordinate of the response (`peak_abs`)."""
    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.peaks.coordinate import Coordinate

    p = identify([8000.0], [10.0], [0.6], [1.9])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    load = p.load_vector([50.0])
    weights = np.array([[0.0, -1e5]])
    window = np.array([60.0])
    for profile, jerk, c, jumps in (("rectangular", None, 1e6, True),
                                    ("rectangular", None, 0.0, False),
                                    ("jerk_limited", 1.2, 1e6, False)):
        s = slewing_acceleration(profile, 0.01, 0.002, 3.0, jerk)
        table = modal_segments(system, load, s)
        row = Coordinate.of_combination(table, weights, s.values, s.slopes, np.array([c]),
                                        window)
        assert row.jumps is jumps
        assert Coordinate.of(table, STRUCTURE, window).jumps is False


@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_a_continuous_coordinate_searched_as_jumping_gives_the_same_peak(zeta, random_model):
    """Both modes are exact: a continuous coordinate (jerk-limited φ̈) searched with
    ``jumps`` on (every knot a candidate) has the same maximum as with it off."""
    import dataclasses

    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.peaks.coordinate import Coordinate
    from loadcheck.dynamics.peaks.search import _numpy_search

    rng = np.random.default_rng(8500 + int(100 * zeta))
    n = 300
    p, load, s = _batch(rng, random_model, n, "jerk_limited")
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    table = modal_segments(system, load, s)
    window = np.where(rng.random(n) < 0.3, rng.uniform(2.0, 30.0, n), 60.0)
    weights = np.zeros((n, 2))
    weights[:, STRUCTURE] = -30.0 * p.structure_stiffness_n_per_m
    c = np.abs(weights[:, STRUCTURE]) * rng.uniform(-500.0, 500.0, n)
    row = Coordinate.of_combination(table, weights, s.values, s.slopes, c, window)
    assert not row.jumps
    source = np.zeros(n, dtype=np.intp) if system.n_cases == 1 else np.arange(n)
    case = np.arange(n)
    values = []
    for coordinate in (row, dataclasses.replace(row, jumps=True)):
        segment, tau = _numpy_search(coordinate, window, source)
        values.append(coordinate.at(case, segment, tau, 0)[0])
    np.testing.assert_allclose(np.abs(values[1]), np.abs(values[0]), rtol=1e-9)


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_a_combination_with_rate_weights_is_w_q_plus_v_q_dot(profile, random_model):
    """`Coordinate.of_combination` with rate weights v: its closed form equals w·q + v·q̇
    + c·s of the response evaluated directly (`ModalSegments.evaluate`) at random points
    of every segment, damped and undamped, with rigid-body-free and 3-DOF systems."""
    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.peaks.coordinate import Coordinate

    rng = np.random.default_rng(4242)
    n = 200
    p, load, s = _batch(rng, random_model, n, profile)
    for zeta in (0.0, 0.07):
        system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
        table = modal_segments(system, load, s)
        window = np.full(n, 60.0)
        weights = rng.normal(size=(n, 2))
        rates = rng.normal(size=(n, 2))
        c = rng.normal(size=n)
        row = Coordinate.of_combination(table, weights, s.values, s.slopes, c, window, rates)
        case = np.repeat(np.arange(n), 8)
        segment = rng.integers(0, row.t_start.shape[0], case.size)
        tau = rng.random(case.size) * row.length[segment, case]
        q, q_dot = table.evaluate(case, segment + 1, tau, orders=1)
        knot = np.minimum(segment, s.values.shape[1] - 1)
        excitation = s.values[case, knot] + s.slopes[case, knot] * tau
        expected = (np.einsum("ij,ij->i", weights[case], q)
                    + np.einsum("ij,ij->i", rates[case], q_dot) + c[case] * excitation)
        got = row.at(case, segment, tau, 0)[0]
        scale = np.abs(weights[case] * q).sum(1) + np.abs(rates[case] * q_dot).sum(1) + 1.0
        np.testing.assert_allclose(got, expected, atol=1e-12 * scale.max())
