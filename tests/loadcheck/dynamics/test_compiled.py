"""The compiled peak search against the numpy path (the reference) on thousands of cases.

Both must report the same maximum (1e-12 relative) at the same crest (t_max equal to
1e-11 s: a different crest would lie a fraction of a period away), and the same state
of every coordinate there: rectangular and jerk-limited cycles, undamped and damped,
both coordinates of the vibration model, systems of 3 and 4 degrees of freedom and the
FEM 1.001 model with its rigid-body mode (polynomial terms up to τ³).
"""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import modal_system, peak_abs, slewing_acceleration
from loadcheck.dynamics.peaks.tuning import ARC_SLACK, BLOCK, BOUND_BLOCK
from loadcheck.dynamics.solver import SOLVER_ENV
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE, identify

from .conftest import chain, random_vibration_model

N_CASES = 1500


def both(monkeypatch, *arguments):
    """The numpy path's and the compiled search's answer to the same call."""
    monkeypatch.setenv(SOLVER_ENV, "numpy")
    reference = peak_abs(*arguments)
    monkeypatch.setenv(SOLVER_ENV, "compiled")
    compiled = peak_abs(*arguments)
    assert reference.solver == "numpy" and compiled.solver == "compiled"
    return reference, compiled


def assert_same(reference, compiled, rate_scale=None):
    """``rate_scale``: what q̇ is measured against where the default, the largest |q̇| at
    t_max, is only rounding (one coordinate: q̇ = 0 at every crest)."""
    scale = np.max(np.abs(reference.value))
    np.testing.assert_allclose(compiled.value, reference.value, rtol=1e-12, atol=1e-14 * scale)
    np.testing.assert_allclose(compiled.t_max, reference.t_max, rtol=0, atol=1e-11)
    np.testing.assert_allclose(compiled.q, reference.q, rtol=1e-12,
                               atol=1e-14 * np.max(np.abs(reference.q)))
    if rate_scale is None:
        rate_scale = np.max(np.abs(reference.q_dot))
    np.testing.assert_allclose(compiled.q_dot, reference.q_dot, rtol=1e-9,
                               atol=1e-12 * rate_scale)


def excitations(rng, n, profile):
    cases = [random_vibration_model(rng) for _ in range(n)]
    get = lambda k: np.array([c[k] for c in cases])  # noqa: E731
    jerk = get("jerk_time_s") if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, get("speed_rad_s"), get("acceleration_rad_s2"),
                             get("coast_time_s"), jerk)
    return cases, get, s


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.03, 0.3])
@pytest.mark.parametrize("dof", [LOAD, STRUCTURE])
def test_the_vibration_model_agrees_with_the_numpy_path(profile, zeta, dof, monkeypatch):
    rng = np.random.default_rng(7000 + 10 * dof + int(100 * zeta) + len(profile))
    _, get, s = excitations(rng, N_CASES, profile)
    p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                 get("omega2_rad_s"))
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    # windows of every length: some end inside the cycle, most long after it
    window = np.where(rng.random(N_CASES) < 0.2, rng.uniform(0.5, 30.0, N_CASES), 60.0)
    assert_same(*both(monkeypatch, system, p.load_vector(get("radius_m")), s, dof, window))


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.005, 0.05, 0.15])
def test_decaying_free_vibration_over_long_windows_agrees(profile, zeta, monkeypatch):
    """Damped cases over windows of 20–300 s: the free vibration's envelope falls below the
    largest value long before the window ends (where the compiled search stops gridding a
    segment), in some cases only just; both coordinates."""
    rng = np.random.default_rng(8100 + int(1000 * zeta) + len(profile))
    _, get, s = excitations(rng, N_CASES, profile)
    p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                 get("omega2_rad_s"))
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    window = rng.uniform(20.0, 300.0, N_CASES)
    for dof in (LOAD, STRUCTURE):
        assert_same(*both(monkeypatch, system, p.load_vector(get("radius_m")), s, dof,
                          window))


@pytest.mark.parametrize("n_dof", [3, 4])
@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_systems_of_more_degrees_of_freedom_agree(n_dof, profile, zeta, monkeypatch):
    rng = np.random.default_rng(900 + 10 * n_dof + len(profile) + int(100 * zeta))
    n = N_CASES // 3
    _, _, s = excitations(rng, n, profile)
    mass, stiffness, load = chain(rng, n, n_dof)
    system = modal_system(mass, stiffness, zeta)
    for dof in range(n_dof):
        assert_same(*both(monkeypatch, system, load, s, dof, 60.0))


def _fem1001(rng, get, n: int, zeta: float):
    """The FEM 1.001 model of ``n`` random cases: m2 driven, the rope (k1 = m1·g/l) to m1,
    no spring to ground (a rigid-body mode); its modal system, load vector and k1."""
    m1, m2 = get("load_kg"), rng.uniform(2e4, 4e5, n)
    k1 = m1 * 9.81 / get("rope_length_m")
    mass = np.zeros((n, 2, 2))
    mass[:, 0, 0], mass[:, 1, 1] = m1, m2
    stiffness = np.zeros((n, 2, 2))
    stiffness[:, 0, 0] = stiffness[:, 1, 1] = k1
    stiffness[:, 0, 1] = stiffness[:, 1, 0] = -k1
    load = np.stack([np.zeros(n), (m1 + m2) * get("radius_m")], axis=1)
    return modal_system(mass, stiffness, zeta), load, k1


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_a_rigid_body_mode_agrees(profile, zeta, monkeypatch):
    """The FEM 1.001 model: m2 driven, the rope to m1, no spring to ground (ω = 0), undamped
    and damped (the rigid-body mode's envelope does not decay)."""
    rng = np.random.default_rng(31 + len(profile) + int(100 * zeta))
    n = N_CASES // 3
    _, get, s = excitations(rng, n, profile)
    system, load, _ = _fem1001(rng, get, n, zeta)
    for dof in (0, 1):
        assert_same(*both(monkeypatch, system, load, s, dof, rng.uniform(5.0, 60.0, n)))


def test_rest_and_short_windows_agree(monkeypatch):
    """No load at all (q = 0: t_max = 0 on both paths) and windows inside the first phase."""
    rng = np.random.default_rng(5)
    _, get, s = excitations(rng, 200, "rectangular")
    p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                 get("omega2_rad_s"))
    system = modal_system(p.mass_matrix(), p.stiffness_matrix())
    zero = np.zeros((200, 2))
    reference, compiled = both(monkeypatch, system, zero, s, STRUCTURE, 60.0)
    assert np.all(compiled.t_max == 0) and np.all(compiled.value == 0)
    assert_same(reference, compiled)
    assert_same(*both(monkeypatch, system, p.load_vector(get("radius_m")), s, LOAD,
                      rng.uniform(0.01, 2.0, 200)))


@pytest.mark.parametrize("n_modes", [2, 3, 5])
@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.03])
def test_the_pendulum_on_n_structure_modes_agrees(n_modes, profile, zeta, monkeypatch):
    """`structure_modes.NModeModel` (the stoelzner2020-nmode method's systems): the load's
    swing, the suspension point and every other mode's coordinate."""
    from loadcheck.dynamics.structure_modes import NModeModel, StructureModes
    from loadcheck.dynamics.vibration_model import rope_stiffness

    rng = np.random.default_rng(4000 + 10 * n_modes + len(profile) + int(100 * zeta))
    n = N_CASES // 3
    _, get, s = excitations(rng, n, profile)
    omega = np.sort(rng.uniform(0.6, 12.0, (n, n_modes)), axis=1)
    phi = rng.uniform(0.002, 0.012, (n, n_modes)) * rng.choice([-1.0, 1.0], (n, n_modes))
    share = rng.dirichlet(np.ones(n_modes), n)  # p_i, Σ p_i = 1
    radius = get("radius_m")
    model = NModeModel(get("load_kg"), rope_stiffness(get("load_kg"), get("rope_length_m")),
                       radius, StructureModes(omega, phi, share * radius[:, None] / phi))
    mass, stiffness, load = model.matrices()
    system = modal_system(mass, stiffness, zeta)
    window = np.where(rng.random(n) < 0.2, rng.uniform(0.5, 30.0, n), 60.0)
    for dof in range(n_modes + 1):
        assert_same(*both(monkeypatch, system, load, s, dof, window))


def _eight_modes(rng, n, get):
    """The pendulum on 8 structure modes spread as in `bench_nmode` (the first at 2–5 rad/s
    with p = 0.9, the others up to 12× higher with small participations): 9 coupled modes,
    the grid following the fastest, the response mostly the slow ones'."""
    from loadcheck.dynamics.structure_modes import NModeModel, StructureModes
    from loadcheck.dynamics.vibration_model import rope_stiffness

    low = rng.uniform(2.0, 5.0, (n, 1))
    omega = np.sort(np.concatenate([low, low * rng.uniform(1.3, 12.0, (n, 7))], axis=1),
                    axis=1)
    phi = (rng.choice([-1.0, 1.0], (n, 8))
           / np.sqrt(rng.uniform(5e3, 3e4, (n, 8)) * np.linspace(1.0, 4.0, 8)))
    share = np.full((n, 8), 0.1 / 7)
    share[:, 0] = 0.9
    radius = get("radius_m")
    model = NModeModel(get("load_kg"), rope_stiffness(get("load_kg"), get("rope_length_m")),
                       radius, StructureModes(omega, phi, share * radius[:, None] / phi))
    return model.matrices()


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("zeta", [0.0, 0.03, 0.15])
def test_eight_structure_modes_agree(profile, zeta, monkeypatch):
    """9 coupled modes over a wide band (`_eight_modes`), where the compiled search leaves
    out runs of `BLOCK` points whose bound stays below the best value (`kernel._corners`),
    and where damped the rest of a segment once its decaying envelope cannot reach it
    (windows up to 300 s): every coordinate and a combination with the excitation (the
    ring torque's form) agree with the numpy path; and runs were left out (fewer grid
    values computed than the block corners alone would be)."""
    from loadcheck.dynamics.peaks import compiled

    rng = np.random.default_rng(4800 + len(profile) + int(100 * zeta))
    n = N_CASES // 3
    _, get, s = excitations(rng, n, profile)
    mass, stiffness, load = _eight_modes(rng, n, get)
    system = modal_system(mass, stiffness, zeta)
    window = np.where(rng.random(n) < 0.2, rng.uniform(0.5, 30.0, n),
                      rng.uniform(60.0, 300.0, n) if zeta > 0 else 60.0)
    points, evaluated = compiled.grid_points()
    for dof in (0, 1, 4, 8):
        assert_same(*both(monkeypatch, system, load, s, dof, window))
    points, evaluated = (a - b for a, b in zip(compiled.grid_points(), (points, evaluated),
                                               strict=True))
    assert evaluated < points / BOUND_BLOCK
    weights = rng.uniform(-1e5, 1e5, (n, 9)) * (rng.random((n, 9)) < 0.7)
    c = rng.uniform(-1e8, 1e8, n) * (rng.random(n) < 0.8)
    assert_same_combination(*both_combinations(monkeypatch, system, load, s, weights, c,
                                               window))


def test_a_single_mode_system_agrees(monkeypatch):
    """One degree of freedom (one mode: the compiled search's general path, not its
    two-mode one), undamped and damped, both profiles."""
    rng = np.random.default_rng(77)
    n = N_CASES // 3
    for profile in ("rectangular", "jerk_limited"):
        _, get, s = excitations(rng, n, profile)
        mass = rng.uniform(500.0, 20000.0, (n, 1, 1))
        stiffness = mass * rng.uniform(0.3, 20.0, (n, 1, 1))
        load = mass[:, :, 0] * get("radius_m")[:, None]
        omega = np.sqrt(stiffness / mass)[:, 0, 0]
        for zeta in (0.0, 0.1):
            system = modal_system(mass, stiffness, zeta)
            reference, compiled = both(monkeypatch, system, load, s, 0,
                                       rng.uniform(5.0, 60.0, n))
            assert_same(reference, compiled,
                        rate_scale=np.max(omega * np.abs(reference.value)))


def searches(row, window):
    """(t_max, |q(t_max)|) of the numpy path and of the compiled search on a `Coordinate`."""
    from loadcheck.dynamics.peaks import compiled
    from loadcheck.dynamics.peaks.search import _numpy_search

    n = row.n_cases
    case = np.arange(n)
    out = []
    for segment, tau in (_numpy_search(row, window, np.zeros(n, dtype=np.intp)),
                         compiled.earliest_top_crest(row, window)):
        assert np.all(segment >= 0)
        value = row.at(case, segment, tau, 0)[0]
        out.append((row.t_start[segment, case] + tau, np.abs(value)))
    return out


def periodic(rng, n, omega, harmonic, n_segments=1):
    """Undamped two-mode coordinates q = P + Re(G1·e^{iωτ}) + Re(G2·e^{ikωτ}), k =
    ``harmonic``, on segments of random lengths: periodic within each segment, so its
    equal crests repeat (ties)."""
    from loadcheck.dynamics.peaks.coordinate import Coordinate, segment_lengths

    t_start = np.cumsum(np.concatenate([np.zeros((1, n)),
                                        rng.uniform(1.0, 8.0, (n_segments - 1, n))]), axis=0)
    window = np.full(n, 60.0)
    poly = np.zeros((4, n_segments, n))
    poly[0] = rng.uniform(-1.0, 1.0, (n_segments, n))
    osc = (rng.uniform(0.5, 2.0, (2, n_segments, n))
           * np.exp(1j * rng.uniform(0, 2 * np.pi, (2, n_segments, n))))
    lam = 1j * np.stack([omega, harmonic * omega])
    row = Coordinate(t_start=t_start, length=segment_lengths(t_start, window), poly=poly,
                     osc=osc, lam=lam, undamped=True, degree=0)
    return row, window


def fast_and_slow(row, window):
    """Per case: whether some modes' phase may pass π over a run of `BLOCK` grid points
    (the fast modes `kernel._corners` leaves out of its first pass where undamped) and
    some not, on the search's grid step (`grid.target_step`)."""
    from loadcheck.dynamics.peaks.grid import target_step

    step = target_step(row, window)
    wide = np.abs(row.lam) * BLOCK * step > np.pi * (1 - ARC_SLACK)
    return np.any(wide, axis=0) & ~np.all(wide, axis=0)


def test_ties_among_fast_modes_agree():
    """Undamped q = P + Re(G·e^{iωτ}) + Σ_k Re(G_k·e^{ikωτ}) with small harmonics k = 5…8
    (fast modes, out of the first pass over the leap corners): periodic, so each period
    repeats the top crest; the earliest counts, on both paths, also where the segment's
    top lies at a leap corner that pass 1 did not evaluate."""
    from loadcheck.dynamics.peaks.coordinate import Coordinate, segment_lengths

    rng = np.random.default_rng(2424)
    n = 400
    omega = rng.uniform(1.0, 4.0, n)
    harmonics = np.array([1.0, 5.0, 6.0, 7.0, 8.0])
    t_start = np.cumsum(np.concatenate([np.zeros((1, n)), rng.uniform(1.0, 8.0, (2, n))]),
                        axis=0)
    window = rng.uniform(20.0, 90.0, n)
    poly = np.zeros((4, 3, n))
    poly[0] = rng.uniform(-1.0, 1.0, (3, n))
    size = np.concatenate([rng.uniform(0.5, 2.0, (1, 3, n)),
                           rng.uniform(0.0, 0.05, (4, 3, n))])
    osc = size * np.exp(1j * rng.uniform(0, 2 * np.pi, (5, 3, n)))
    row = Coordinate(t_start=t_start, length=segment_lengths(t_start, window), poly=poly,
                     osc=osc, lam=1j * harmonics[:, None] * omega, undamped=True, degree=0)
    assert np.all(fast_and_slow(row, window))
    (t_ref, v_ref), (t_comp, v_comp) = searches(row, window)
    np.testing.assert_allclose(v_comp, v_ref, rtol=1e-12)
    np.testing.assert_allclose(t_comp, t_ref, rtol=0, atol=1e-11)


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
def test_free_chains_of_eight_masses_agree(profile, monkeypatch):
    """Undamped chains of 8 masses free at both ends (a rigid-body mode: polynomial terms
    up to τ³ in every run's bound) with fast and slow modes on the grid: compiled and
    numpy agree on every coordinate, windows 1–120 s."""
    from loadcheck.dynamics.closed_form import modal_segments
    from loadcheck.dynamics.peaks.coordinate import Coordinate

    rng = np.random.default_rng(6700 + len(profile))
    n = N_CASES // 3
    mass, stiffness, load = chain(rng, n, 8, free=True)
    speed, rate = rng.uniform(0.01, 0.05, n), rng.uniform(0.002, 0.02, n)
    jerk = 0.3 * speed / rate if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, speed, rate, rng.uniform(0.0, 10.0, n), jerk)
    system = modal_system(mass, stiffness, 0.0)
    window = rng.uniform(1.0, 120.0, n)
    row = Coordinate.of(modal_segments(system, load, s), 0, window)
    assert np.mean(fast_and_slow(row, window)) > 0.5
    for dof in (0, 3, 7):
        reference, compiled = both(monkeypatch, system, load, s, dof, window)
        assert_same(reference, compiled)


def test_cases_that_outgrow_the_workspace_agree():
    """Cases with more crests within `TIE_TOLERANCE` of the maximum than the compiled
    search has room for (a periodic q: every period repeats the top crest, the earliest
    counts) and grids longer than its workspace (fast modes over a long window): it
    searches them again with more room, and reports what the numpy path reports."""
    from loadcheck.dynamics.peaks import compiled

    rng = np.random.default_rng(2323)
    # 48–57 equal crests in 60 s on a grid that fits (two modes of one frequency: ~400
    # points); ~60 crests on ~1,000 points; then 4,000–20,000 grid points per case
    for omega, harmonic, n_segments in ((rng.uniform(5.0, 6.0, 200), 1.0, 1),
                                        (rng.uniform(5.0, 7.0, 200), 2.0, 1),
                                        (rng.uniform(30.0, 150.0, 200), 2.0, 3)):
        row, window = periodic(rng, omega.size, omega, harmonic, n_segments)
        before = compiled.searched_again()
        (t_ref, v_ref), (t_comp, v_comp) = searches(row, window)
        assert compiled.searched_again() > before  # the room of a batch grows as needed
        np.testing.assert_allclose(v_comp, v_ref, rtol=1e-12)
        np.testing.assert_allclose(t_comp, t_ref, rtol=0, atol=1e-11)


# --- a coordinate that jumps at its knots (the ring and drive torques) ------------------


def both_combinations(monkeypatch, *arguments):
    """`largest_combination` on the numpy path and on the compiled search."""
    from loadcheck.dynamics import solver
    from loadcheck.dynamics.combination import largest_combination

    used = solver.evaluations_by_path()
    monkeypatch.setenv(SOLVER_ENV, "numpy")
    reference = largest_combination(*arguments)
    monkeypatch.setenv(SOLVER_ENV, "compiled")
    compiled = largest_combination(*arguments)
    after = solver.evaluations_by_path()
    n = reference.value.size
    assert after.get("numpy", 0) - used.get("numpy", 0) == n
    assert after.get("compiled", 0) - used.get("compiled", 0) == n
    return reference, compiled


def assert_same_combination(reference, compiled):
    scale = np.max(np.abs(reference.value))
    np.testing.assert_allclose(compiled.value, reference.value, rtol=1e-12,
                               atol=1e-14 * scale)
    np.testing.assert_allclose(compiled.t_max, reference.t_max, rtol=0, atol=1e-11)


def jumping_excitation(rng, n, n_knots=6):
    """Random steps and ramps: knots (some repeated), values and slopes drawn freely, so
    s jumps at almost every knot; the last slope 0."""
    from loadcheck.dynamics import Excitation

    gaps = rng.uniform(0.0, 6.0, (n, n_knots))
    gaps[rng.random((n, n_knots)) < 0.15] = 0.0  # repeated knots
    knots = np.cumsum(gaps, axis=1)
    values = rng.uniform(-0.004, 0.004, (n, n_knots))
    slopes = rng.uniform(-0.002, 0.002, (n, n_knots)) * (rng.random((n, n_knots)) < 0.5)
    slopes[:, -1] = 0.0
    return Excitation(knots, values, slopes)


def combination_weights(rng, p, radius, n):
    """Weights of T = c·s − r·k2·x2 + (a random share of x1), c from 0 to 100× the
    structure term's scale, either sign."""
    weights = np.zeros((n, 2))
    weights[:, STRUCTURE] = -radius * p.structure_stiffness_n_per_m
    weights[:, LOAD] = weights[:, STRUCTURE] * rng.uniform(-0.5, 0.5, n)
    scale = np.abs(weights[:, STRUCTURE]) * 0.05 / 0.003
    c = scale * rng.uniform(-100.0, 100.0, n) * (rng.random(n) < 0.9)
    return weights, c


@pytest.mark.parametrize("excitation", ["rectangular", "random steps and ramps"])
@pytest.mark.parametrize("zeta", [0.0, 0.03, 0.3])
def test_jumped_combinations_agree_with_the_numpy_path(excitation, zeta, monkeypatch):
    """T = w·q + c·s with s jumping at its knots: windows ending inside a segment, at a
    knot exactly, and long after the motion; t_B = 0 (a knot repeated) in some cases."""
    rng = np.random.default_rng(6100 + len(excitation) + int(100 * zeta))
    n = N_CASES
    _, get, s = excitations(rng, n, "rectangular")
    if excitation == "rectangular":
        coast = np.where(rng.random(n) < 0.2, 0.0, get("coast_time_s"))
        s = slewing_acceleration("rectangular", get("speed_rad_s"),
                                 get("acceleration_rad_s2"), coast)
    else:
        s = jumping_excitation(rng, n)
    p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                 get("omega2_rad_s"))
    system = modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
    weights, c = combination_weights(rng, p, get("radius_m"), n)
    knot = s.t_knots[np.arange(n), rng.integers(1, s.n_knots, n)]
    window = np.select([rng.random(n) < 0.2, rng.random(n) < 0.25],
                       [rng.uniform(0.5, 30.0, n), np.maximum(knot, 0.1)], 60.0)
    reference, compiled = both_combinations(
        monkeypatch, system, p.load_vector(get("radius_m")), s, weights, c, window)
    assert_same_combination(reference, compiled)


@pytest.mark.parametrize("n_dof", [3, 4])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_jumped_combinations_of_more_degrees_of_freedom_agree(n_dof, zeta, monkeypatch):
    rng = np.random.default_rng(6300 + 10 * n_dof + int(100 * zeta))
    n = N_CASES // 2
    s = jumping_excitation(rng, n)
    mass, stiffness, load = chain(rng, n, n_dof)
    system = modal_system(mass, stiffness, zeta)
    weights = rng.uniform(-1e5, 1e5, (n, n_dof))
    c = rng.uniform(-1e8, 1e8, n)
    assert_same_combination(*both_combinations(monkeypatch, system, load, s, weights, c,
                                               rng.uniform(5.0, 60.0, n)))


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize("n_dof", [2, 4])
def test_damped_forces_with_their_damping_forces_agree(profile, n_dof, monkeypatch):
    """T = w·q + v·q̇ + c·s with the damping forces v of elastic forces w = −u·K
    (`ModalSystem.damping_force_weights`: each mode's phasor turned by 2·arcsin ζ), as the
    damped ring torque has them: compiled and numpy agree, ζ from 0.01 to 0.3."""
    rng = np.random.default_rng(6500 + 10 * n_dof + len(profile))
    n = N_CASES // 2
    zeta = float(rng.choice([0.01, 0.05, 0.3]))
    _, get, s = excitations(rng, n, profile)
    if n_dof == 2:
        p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                     get("omega2_rad_s"))
        mass, stiffness, load = p.mass_matrix(), p.stiffness_matrix(), p.load_vector(
            get("radius_m"))
    else:
        mass, stiffness, load = chain(rng, n, n_dof)
    system = modal_system(mass, stiffness, zeta)
    u = rng.uniform(-1.0, 1.0, (n, n_dof))
    weights = -np.einsum("nd,nde->ne", u, stiffness)
    rates = system.damping_force_weights(weights)
    assert np.any(rates != 0)
    c = np.abs(weights).max(axis=1) * rng.uniform(-20.0, 20.0, n)
    assert_same_combination(*both_combinations(monkeypatch, system, load, s, weights, c,
                                               rng.uniform(5.0, 60.0, n), rates))


@pytest.mark.parametrize("profile", ["rectangular", "jerk_limited"])
@pytest.mark.parametrize(("n_dof", "zeta"), [(3, 0.0), (4, 0.05)])
def test_free_chains_with_a_rigid_body_mode_agree(profile, n_dof, zeta, monkeypatch):
    """Chains free at both ends (one rigid-body mode: polynomial terms up to τ³) of 3 and 4
    masses take the general N-mode grid, whose block bound has a polynomial curvature
    term that only a rigid-body mode makes non-zero: compiled and numpy agree on every
    coordinate (the two-mode FEM 1.001 model takes the two-mode code instead)."""
    rng = np.random.default_rng(6600 + 10 * n_dof + len(profile))
    n = N_CASES // 4
    mass, stiffness, load = chain(rng, n, n_dof, free=True)
    speed, rate = rng.uniform(0.01, 0.05, n), rng.uniform(0.002, 0.02, n)
    jerk = 0.3 * speed / rate if profile == "jerk_limited" else None
    s = slewing_acceleration(profile, speed, rate, rng.uniform(0.0, 10.0, n), jerk)
    system = modal_system(mass, stiffness, zeta)
    assert np.all(system.rigid.sum(axis=1) == 1)
    window = rng.uniform(1.0, 60.0, n)
    for dof in range(n_dof):
        assert_same(*both(monkeypatch, system, load, s, dof, window))


def test_jumped_combinations_with_a_rigid_body_mode_agree(monkeypatch):
    """The FEM 1.001 model (polynomial terms up to τ³) with a jumping excitation term."""
    rng = np.random.default_rng(6401)
    n = N_CASES // 2
    _, get, s = excitations(rng, n, "rectangular")
    system, load, k1 = _fem1001(rng, get, n, 0.0)
    weights = np.stack([k1, -k1], axis=1) * rng.uniform(-1.0, 1.0, (n, 1))
    c = rng.uniform(-1e7, 1e7, n)
    assert_same_combination(*both_combinations(monkeypatch, system, load, s, weights, c,
                                               rng.uniform(5.0, 60.0, n)))


def test_cached_code_of_other_constants_is_dropped(tmp_path):
    """The kernel's cache is keyed by its constants module too: code compiled with other
    constants is removed (compiled again), code of the same constants and other files
    stay."""
    from loadcheck.dynamics.peaks.compiled import CONSTANTS_STAMP, drop_stale

    constants = tmp_path / "tuning.py"
    constants.write_text("POINTS_PER_PERIOD = 16\n")
    cache = tmp_path / "cache"
    cache.mkdir()
    old = [cache / "kernel._grid-626.py311.nbi", cache / "kernel._grid-626.py311.1.nbc"]
    other = cache / "elsewhere._f-1.py311.nbi"
    for path in [*old, other]:
        path.write_bytes(b"x")
    assert drop_stale(cache, [constants])  # no stamp: compiled before it was kept
    assert not any(p.exists() for p in old) and other.exists()
    assert (cache / CONSTANTS_STAMP).exists()
    for path in old:  # compiled anew with these constants
        path.write_bytes(b"y")
    assert not drop_stale(cache, [constants])
    assert all(p.exists() for p in old)
    constants.write_text("POINTS_PER_PERIOD = 12\n")  # an edit of the constants alone
    assert drop_stale(cache, [constants])
    assert not any(p.exists() for p in old) and other.exists()
