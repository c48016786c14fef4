"""The sweep's probes (`coast_time_sweeps` with ``decided_above``, what ``loadcheck tune``
decides on): each probe is an exact peak of the case's own cycle, braking at its own rate
included, so it never exceeds the exact search's largest value; and the compiled path
(the probes through the compiled rows) decides as the numpy path (the reference)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from loadcheck.dynamics.solver import SOLVER_ENV
from loadcheck.dynamics.sweep import coast_time_sweeps
from loadcheck.dynamics.vibration_model import LOAD, STRUCTURE

from .conftest import random_cranes, random_vibration_model

N_CASES = 300


@dataclass(frozen=True)
class _Drive:
    speed_rad_s: float
    acceleration_rad_s2: float
    jerk_time_s: float | None
    profile: str
    deceleration_rad_s2: float | None


@dataclass(frozen=True)
class _Analysis:
    coast_times_s: tuple[float, ...] = (0.0, 6.0, 13.0, 20.0)
    duration_s: float = 60.0
    damping_ratio: float = 0.0
    coast_time_search: str = "continuous"


def _batch(seed: int, profile: str, zeta: float):
    """Random vibration models with drives that brake 1.3–2× faster than they accelerate."""
    rng = np.random.default_rng(seed)
    get, p, _ = random_cranes(random_vibration_model, rng, N_CASES, zeta)
    drives = []
    for speed, acceleration, jerk_time, faster in zip(
            get("speed_rad_s"), get("acceleration_rad_s2"), get("jerk_time_s"),
            rng.uniform(1.3, 2.0, N_CASES), strict=True):
        braking = acceleration * faster
        jerk = (min(jerk_time, 0.45 * speed / braking) if profile == "jerk_limited"
                else None)
        drives.append(_Drive(speed, acceleration, jerk, profile, braking))
    analysis = _Analysis(damping_ratio=zeta)
    return (drives, [analysis] * N_CASES, p.mass_matrix(), p.stiffness_matrix(),
            p.load_vector(get("radius_m")), get("omega1_rad_s"))


def _largest(sweeps, dof: int) -> np.ndarray:
    return np.abs(sweeps.worst().q[:, dof])


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.03)])
@pytest.mark.parametrize("dof", [STRUCTURE, LOAD])
def test_a_probe_never_exceeds_the_exact_search_where_the_drive_brakes_faster(
        profile, zeta, dof, monkeypatch):
    """Limits between each case's largest listed peak and its exact largest value, so that
    the probes decide: every value that comes back is at most the exact search's (a
    probe of a cycle braking at ω̇ instead of the drive's own rate would not be)."""
    batch = _batch(11 + dof, profile, zeta)
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        exact = coast_time_sweeps(*batch, dof)
        listed = np.maximum.reduceat(exact.peak, exact.starts[:-1])
        largest = _largest(exact, dof)
        limits = listed + (largest - listed) * np.random.default_rng(dof).uniform(
            0.0, 0.9, N_CASES)
        decided = coast_time_sweeps(*batch, dof, limits, False)
        got = _largest(decided, dof)
        assert np.all(got <= largest * (1 + 1e-12))
        assert np.sum(got > limits) > N_CASES // 10  # the probes decided many cases


@pytest.mark.parametrize(("profile", "zeta"), [("rectangular", 0.0), ("jerk_limited", 0.02)])
def test_the_compiled_probes_decide_as_the_numpy_probes(profile, zeta, monkeypatch):
    """The first stage (listed t_B and probes only) through the compiled rows against
    `peak_abs` of each row's cycle: the same cases probed and decided, the same t_B,
    values to 1e-10."""
    batch = _batch(29, profile, zeta)
    monkeypatch.setenv(SOLVER_ENV, "numpy")
    exact = coast_time_sweeps(*batch, STRUCTURE)
    limits = _largest(exact, STRUCTURE) * np.random.default_rng(3).uniform(0.8, 1.05, N_CASES)
    found = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(SOLVER_ENV, path)
        found[path] = coast_time_sweeps(*batch, STRUCTURE, limits, False)
    reference, compiled = found["numpy"], found["compiled"]
    np.testing.assert_array_equal(compiled.continuous_case, reference.continuous_case)
    decided = _largest(reference, STRUCTURE) > limits
    assert 0 < decided.sum() < N_CASES
    np.testing.assert_array_equal(_largest(compiled, STRUCTURE) > limits, decided)
    worst_numpy, worst_compiled = reference.worst(), compiled.worst()
    np.testing.assert_allclose(np.abs(worst_compiled.q[:, STRUCTURE]),
                               np.abs(worst_numpy.q[:, STRUCTURE]), rtol=1e-10)
    # every t_B is a listed one or a probe's: the same on both paths
    np.testing.assert_array_equal(worst_compiled.coast_time_s, worst_numpy.coast_time_s)
