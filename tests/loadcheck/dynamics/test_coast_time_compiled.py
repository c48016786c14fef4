"""The continuous t_B search in one compiled loop (`coast_time_compiled`) against the numpy
driver with the numpy peak search (the reference), on thousands of random cases.

Both evaluate exact peaks, so every value reported is a true value at the t_B reported:
they must agree to 1e-10 (the searches' values differ by rounding; a different crest of
f(t_B) would differ by far more). The t_B they settle on lie within the search's
absolute tolerance of the same root of f' (each within its bracket: 4× the tolerance
apart at most). The state at t* (x1 at the t_max of x2, Φ5,p) moves with t_B by about
ω·δ relative: 1e-8 of the largest coordinate at most (`coast_time.COAST_TIME_TOLERANCE_S`).
"""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import coast_time_compiled, modal_system
from loadcheck.dynamics.coast_time import COAST_TIME_TOLERANCE_S, worst_coast_time
from loadcheck.dynamics.combination import COAST_TIME_TOLERANCE_S as TORQUE_TOLERANCE_S
from loadcheck.dynamics.combination import SlewingCycles, combination_sweep
from loadcheck.dynamics.solver import SOLVER_ENV
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, identify

from .conftest import assert_same_response, random_cranes, random_vibration_model

N_CASES = 1000
WINDOW_S = 70.0


def _batch(seed: int, profile: str, zeta: float, braking: bool):
    rng = np.random.default_rng(seed)
    get, p, system = random_cranes(random_vibration_model, rng, N_CASES, zeta)
    speed, acceleration = get("speed_rad_s"), get("acceleration_rad_s2")
    # the braking phase at another rate (its jerk time within half its duration)
    deceleration = acceleration * rng.uniform(1.0, 1.4, N_CASES) if braking else None
    jerk = None
    if profile == "jerk_limited":
        shortest = speed / (acceleration if deceleration is None else deceleration)
        jerk = np.minimum(get("jerk_time_s"), 0.45 * shortest)
    return p, system, get("radius_m"), speed, acceleration, jerk, deceleration


@pytest.mark.parametrize(("profile", "zeta", "braking"), [
    ("rectangular", 0.0, False), ("rectangular", 0.04, True),
    ("jerk_limited", 0.0, True), ("jerk_limited", 0.02, False)])
@pytest.mark.parametrize("dof", [STRUCTURE, LOAD])
def test_the_compiled_loop_finds_the_numpy_drivers_worst_coast_time(profile, zeta, braking,
                                                                    dof, monkeypatch):
    p, system, radius, speed, acceleration, jerk, deceleration = _batch(
        7 + dof, profile, zeta, braking)
    found = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        found[path] = worst_coast_time(system, p.load_vector(radius), profile, speed,
                                       acceleration, jerk, 0.0, 20.0, dof, WINDOW_S,
                                       deceleration_rad_s2=deceleration)
    reference, compiled = found["numpy"], found["compiled"]
    assert reference.peak.solver == "numpy" and compiled.peak.solver == "compiled"
    np.testing.assert_allclose(np.abs(compiled.peak.value), np.abs(reference.peak.value),
                               rtol=1e-10)
    np.testing.assert_array_equal(np.sign(compiled.peak.value), np.sign(reference.peak.value))
    np.testing.assert_allclose(compiled.coast_time_s, reference.coast_time_s, rtol=0,
                               atol=4 * COAST_TIME_TOLERANCE_S)
    np.testing.assert_allclose(compiled.peak.t_max, reference.peak.t_max, rtol=0,
                               atol=4 * COAST_TIME_TOLERANCE_S)
    scale = np.max(np.abs(reference.peak.q), axis=1, keepdims=True)
    assert np.all(np.abs(compiled.peak.q - reference.peak.q) <= 1e-8 * scale)
    # the evaluations: the same search (a decision at a threshold within rounding may
    # differ in a few cases of the thousand)
    assert compiled.evaluations == pytest.approx(reference.evaluations, rel=1e-3)


@pytest.mark.parametrize(("profile", "zeta", "braking"), [
    ("rectangular", 0.0, False), ("rectangular", 0.03, True),
    ("jerk_limited", 0.0, False), ("jerk_limited", 0.02, True)])
@pytest.mark.parametrize("torque", ["ring", "drive"])
def test_the_compiled_loop_finds_the_numpy_drivers_worst_torque(profile, zeta, braking,
                                                                torque, monkeypatch):
    """The slewing-ring torque (J_s − m2·r²)·φ̈ − r·k2·x2 − r·f_d and the drive torque
    (+ J_drive·φ̈) over time and t_B, with listed t_B inside the range; with damping the
    damping forces f_d on q̇ (`ModalSystem.damping_force_weights`), as the plugin has them."""
    p, system, radius, speed, acceleration, jerk, deceleration = _batch(
        23, profile, zeta, braking)
    rng = np.random.default_rng(5)
    m2, k2 = p.structure_mass_kg, p.structure_stiffness_n_per_m
    j_s = m2 * radius**2 * rng.uniform(1.2, 6.0, N_CASES)
    direct = j_s - m2 * radius**2 + (rng.uniform(1e5, 2e6, N_CASES) if torque == "drive"
                                     else 0.0)
    weights = np.zeros((N_CASES, 2))
    weights[:, STRUCTURE] = -radius * k2
    cycles = SlewingCycles(profile, speed, acceleration, jerk, deceleration)
    listed = [np.array([0.0, 4.0, 11.0, 20.0])] * N_CASES
    rates = system.damping_force_weights(weights) if zeta > 0 else None
    assert rates is None or np.all(rates[:, STRUCTURE] != 0)
    found = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        found[path] = combination_sweep(system, p.load_vector(radius), cycles, weights,
                                        direct, WINDOW_S, listed, True, rates)
    reference, compiled = found["numpy"], found["compiled"]
    np.testing.assert_allclose(compiled.value, reference.value, rtol=1e-10)
    np.testing.assert_allclose(compiled.coast_time_s, reference.coast_time_s, rtol=0,
                               atol=4 * TORQUE_TOLERANCE_S)
    np.testing.assert_allclose(compiled.t_max, reference.t_max, rtol=0,
                               atol=4 * TORQUE_TOLERANCE_S)


def test_a_cache_compiled_from_other_sources_is_dropped(tmp_path):
    folder = tmp_path / "cache"
    folder.mkdir()
    source = tmp_path / "kernel.py"
    source.write_text("A = 1\n")
    code = [folder / "coast_kernel.search_batch-1.py311.nbi",
            folder / "coast_kernel.search_batch-1.py311.1.nbc"]
    for path in code:
        path.write_bytes(b"old")
    other = folder / "kernel.search_batch-1.py311.nbi"
    other.write_bytes(b"the peak search's own")
    assert coast_time_compiled.drop_stale(folder, [source])  # no stamp yet
    assert not any(p.exists() for p in code) and other.exists()
    for path in code:
        path.write_bytes(b"new")
    assert not coast_time_compiled.drop_stale(folder, [source])  # the same sources
    assert all(p.exists() for p in code)
    source.write_text("A = 2\n")
    assert coast_time_compiled.drop_stale(folder, [source])
    assert not any(p.exists() for p in code)


def _fem1001(seed: int, zeta: float, profile: str):
    """The FEM 1.001 model of random cases: m2 driven, the rope (k1 = m1·g/l) to m1, no
    spring to ground (a rigid-body mode, polynomial terms up to τ³)."""
    from .test_compiled import _fem1001 as model

    rng = np.random.default_rng(seed)
    cases = [random_vibration_model(rng) for _ in range(N_CASES // 2)]

    def get(key: str) -> np.ndarray:
        return np.array([c[key] for c in cases])

    system, load, _ = model(rng, get, len(cases), zeta)
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    return rng, system, load, get("speed_rad_s"), get("acceleration_rad_s2"), jerk


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.03)])
def test_rows_with_a_rigid_body_mode_superpose_as_the_knots_carry_them(profile, zeta):
    """A rigid-body mode moves on at its rate after t_a (`CycleTables`): the rows' tables
    equal `modal_segments` carried through every knot to rounding, and so do q, q̇, q̈."""
    from loadcheck.dynamics import slewing_acceleration
    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.coast_time import cycle_tables

    rng, system, load, speed, acceleration, jerk = _fem1001(41, zeta, profile)
    n = speed.size
    braking = acceleration * rng.uniform(0.8, 1.0, n)  # jerk time within half of it
    cycles = cycle_tables(system, load, profile, speed, acceleration, braking, jerk)
    assert cycles.usable and cycles.u_a.degree == 3
    case = np.repeat(np.arange(n), 2)
    coast = np.concatenate([[0.0], rng.uniform(0.0, 20.0, case.size - 1)])
    excitation = cycles.excitation(case, coast)
    reference = slewing_acceleration(profile, speed[case], acceleration[case], coast,
                                     None if jerk is None else jerk[case],
                                     deceleration_rad_s2=braking[case])
    built = cycles.table(case, excitation)
    carried = modal_segments(system.take(case), load[case], reference)
    assert built.degree == carried.degree == 3
    scale = np.max(np.abs(carried.poly), axis=(0, 1, 2))
    assert np.all(np.abs(built.poly - carried.poly) <= 1e-12 * scale)
    assert_same_response(built, carried, rng)


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.03)])
@pytest.mark.parametrize("dof", [0, 1])
def test_the_compiled_loop_agrees_with_a_rigid_body_mode(profile, zeta, dof, monkeypatch):
    """Both coordinates of the FEM 1.001 model (one of them the rigid-body motion)."""
    _rng, system, load, speed, acceleration, jerk = _fem1001(43 + dof, zeta, profile)
    found = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        found[path] = worst_coast_time(system, load, profile, speed, acceleration, jerk, 0.0,
                                       20.0, dof, WINDOW_S)
    reference, compiled = found["numpy"], found["compiled"]
    assert compiled.peak.solver == "compiled"
    np.testing.assert_allclose(np.abs(compiled.peak.value), np.abs(reference.peak.value),
                               rtol=1e-10)
    np.testing.assert_allclose(compiled.coast_time_s, reference.coast_time_s, rtol=0,
                               atol=4 * COAST_TIME_TOLERANCE_S)


def test_the_damping_forces_move_the_compiled_torque_as_the_numpy_drivers(monkeypatch):
    """With ζ > 0 the rate weights change the torque (by about 2ζ² at a crest), and the
    compiled loop moves with the numpy driver: both with and both without them agree."""
    p, system, radius, speed, acceleration, jerk, deceleration = _batch(
        29, "jerk_limited", 0.05, False)
    weights = np.zeros((N_CASES, 2))
    weights[:, STRUCTURE] = -radius * p.structure_stiffness_n_per_m
    direct = p.structure_mass_kg * radius**2 * 2.0
    cycles = SlewingCycles("jerk_limited", speed, acceleration, jerk, deceleration)
    listed = [np.array([0.0, 20.0])] * N_CASES
    rates = system.damping_force_weights(weights)
    value = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        for rated in (None, rates):
            value[path, rated is None] = combination_sweep(
                system, p.load_vector(radius), cycles, weights, direct, WINDOW_S, listed,
                True, rated).value
    moved = np.abs(value["numpy", False] / value["numpy", True] - 1)
    assert np.max(moved) > 1e-4  # the damping forces matter here
    for bare in (True, False):
        np.testing.assert_allclose(value["compiled", bare], value["numpy", bare], rtol=1e-10)


def test_rows_evaluated_on_the_compiled_path_are_the_loops_values_bit_for_bit(monkeypatch):
    """`coast_time_problem`'s rows on the compiled path are evaluated as the compiled loop
    evaluates them: at the loop's worst t_B the same q, t_max and slope's sign, bit for
    bit (a table of the worst t_B then shows exactly the factor)."""
    from loadcheck.dynamics.coast_time import coast_time_problem

    p, system, radius, speed, acceleration, jerk, _ = _batch(31, "jerk_limited", 0.02, False)
    monkeypatch.setenv(SOLVER_ENV, "compiled")
    arguments = (system, p.load_vector(radius), "jerk_limited", speed, acceleration, jerk,
                 0.0, 20.0, STRUCTURE, WINDOW_S)
    found = worst_coast_time(*arguments)
    *_, evaluate = coast_time_problem(*arguments)
    peak, magnitude, _slope = evaluate(np.arange(N_CASES), found.coast_time_s)
    assert peak.solver == "compiled"
    assert np.array_equal(peak.q, found.peak.q) and np.array_equal(peak.t_max, found.peak.t_max)
    assert np.array_equal(magnitude, np.abs(found.peak.value))


def test_rows_over_the_threads_are_the_rows_of_one_thread_bit_for_bit(monkeypatch):
    """The listed t_B of a batch (`compiled_rows`) split over the threads from
    `coast_time_compiled.PARALLEL_FROM_ROWS` rows give the same bits as in one thread: a
    row is evaluated on its own, whatever the chunk (and the same tally of grid points)."""
    from loadcheck.dynamics.coast_time import compiled_constants, cycle_tables
    from loadcheck.dynamics.peaks import compiled

    p, system, radius, speed, acceleration, jerk, deceleration = _batch(
        37, "jerk_limited", 0.02, True)
    tables = cycle_tables(system, p.load_vector(radius), "jerk_limited", speed, acceleration,
                          deceleration, jerk)
    rng = np.random.default_rng(37)
    case = np.repeat(np.arange(N_CASES), 3)
    coast = rng.uniform(0.0, 20.0, case.size)
    window = np.full(N_CASES, WINDOW_S)
    monkeypatch.setenv(SOLVER_ENV, "compiled")
    got = {}
    for threshold in (case.size + 1, 1):  # one thread, then over the threads
        monkeypatch.setattr(coast_time_compiled, "PARALLEL_FROM_ROWS", threshold)
        before = compiled._TALLY.copy()
        got[threshold] = (coast_time_compiled.compiled_rows(
            tables, STRUCTURE, window, case, coast, compiled_constants(0.0)),
            compiled._TALLY - before)
    (one, tally_one), (split, tally_split) = got[case.size + 1], got[1]
    for a, b in zip(one, split, strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(tally_one, tally_split) and tally_one[0] > 0


def test_a_range_longer_than_the_grid_can_follow_agrees(monkeypatch):
    """t_B over 0–900 s: more periods than `coast_time.GRID_MAX` / 4 grid intervals, so the
    first grid is clipped (coarser than the maxima), in both loops alike."""
    from loadcheck.dynamics.coast_time import GRID_MAX, first_grid_size

    p = identify([2500.0, 8000.0, 4000.0], [5.0, 20.0, 2.0], [1.0, 0.5, 1.5], [2.2, 3.5, 4.5])
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), 0.0)
    arguments = (system, p.load_vector([20.0, 45.0, 75.0]), "rectangular",
                 np.array([0.021, 0.0105, 0.042]), np.array([0.003, 0.0026, 0.0028]), None,
                 0.0, 900.0, STRUCTURE, 1000.0)
    omega = np.max(system.natural_frequencies_rad_s, axis=1)
    assert first_grid_size(np.zeros(3), np.full(3, 900.0), 2 * np.pi / omega) == 3 * (
        GRID_MAX // 4 + 1)
    found = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        found[path] = worst_coast_time(*arguments)
    np.testing.assert_allclose(np.abs(found["compiled"].peak.value),
                               np.abs(found["numpy"].peak.value), rtol=1e-10)
    np.testing.assert_allclose(found["compiled"].coast_time_s, found["numpy"].coast_time_s,
                               rtol=0, atol=4 * COAST_TIME_TOLERANCE_S)
