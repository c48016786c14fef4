"""Independent references for the dynamics tests: numerical integration with scipy.

`integrate_peak` integrates M·q̈ + C·q̇ + K·q = b·s(t) with `solve_ivp` (DOP853, tight
tolerances), restarting at every knot of s(t) so that no step crosses a corner, and finds
the extrema of q_dof as events q̇_dof = 0 on the integrator's dense output. It shares no
code with the closed form but the excitation's knots and values.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loadcheck.dynamics import modal_system
from loadcheck.dynamics.vibration_model import identify

RTOL = 1e-11
ATOL_SCALE = 1e-14


@dataclass(frozen=True)
class ReferencePeak:
    t_max: float
    q: np.ndarray  # all coordinates at t_max
    value: float  # q_dof(t_max), signed


def chain(rng, n_cases, n_dof, free=False):
    """Random spring-mass chains of n_dof masses, fixed at one end (all modes elastic), or
    ``free`` at both (the first spring left out: one rigid-body mode)."""
    masses = rng.uniform(500.0, 20000.0, (n_cases, n_dof))
    springs = rng.uniform(2e3, 4e5, (n_cases, n_dof))
    mass = np.zeros((n_cases, n_dof, n_dof))
    stiffness = np.zeros((n_cases, n_dof, n_dof))
    for i in range(n_dof):
        mass[:, i, i] = masses[:, i]
        if i or not free:  # springs[0] holds the chain to the ground
            stiffness[:, i, i] += springs[:, i]
        if i + 1 < n_dof:
            stiffness[:, i, i] += springs[:, i + 1]
            stiffness[:, i, i + 1] = stiffness[:, i + 1, i] = -springs[:, i + 1]
    load = masses * rng.uniform(-40.0, 40.0, (n_cases, n_dof))
    return mass, stiffness, load


def damping_matrix(mass: np.ndarray, stiffness: np.ndarray, zeta: float) -> np.ndarray:
    """C = M·Φ·diag(2ζω)·Φ⁻¹, the modal damping the solver promises (rigid modes undamped)."""
    w2, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    omega = np.sqrt(np.clip(w2.real, 0.0, None))
    return (mass @ vectors @ np.diag(2 * zeta * omega) @ np.linalg.inv(vectors)).real


def integrate_peak(
    mass: np.ndarray,
    stiffness: np.ndarray,
    zeta: float,
    load: np.ndarray,
    knots: np.ndarray,
    values: np.ndarray,
    slopes: np.ndarray,
    dof: int,
    t_end: float,
    times: np.ndarray | None = None,
) -> tuple[ReferencePeak, np.ndarray | None]:
    """Global max of |q_dof| over [0, t_end] by integration; optionally q at ``times``."""
    n = mass.shape[0]
    mass_inverse = np.linalg.inv(mass)
    damping = damping_matrix(mass, stiffness, zeta)
    edges = np.unique(np.concatenate([[0.0], knots[(knots > 0) & (knots < t_end)], [t_end]]))
    state = np.zeros(2 * n)
    scale = np.abs(np.linalg.solve(stiffness + 1e-30 * np.eye(n), load)).max() if np.linalg.cond(
        stiffness) < 1e12 else 1.0
    candidates: list[tuple[float, np.ndarray]] = [(0.0, np.zeros(n))]
    sampled = None if times is None else np.zeros((n, times.size))
    for start, stop in itertools.pairwise(edges):
        k = np.searchsorted(knots, start, side="right") - 1
        v, w, t0 = (values[k], slopes[k], knots[k]) if k >= 0 else (0.0, 0.0, 0.0)

        def rhs(t: float, y: np.ndarray, v=v, w=w, t0=t0) -> np.ndarray:
            s = v + w * (t - t0)
            return np.concatenate([y[n:], mass_inverse @ (load * s - damping @ y[n:]
                                                          - stiffness @ y[:n])])

        def turning(t: float, y: np.ndarray) -> float:
            return y[n + dof]

        solution = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=RTOL,
                             atol=ATOL_SCALE * max(scale, 1e-12), dense_output=True,
                             events=turning)
        assert solution.success, solution.message
        for t_event, y_event in zip(solution.t_events[0], solution.y_events[0], strict=True):
            candidates.append((float(t_event), y_event[:n]))
        candidates.append((stop, solution.y[:n, -1]))
        if times is not None:
            inside = (times >= start) & (times <= stop)
            sampled[:, inside] = solution.sol(times[inside])[:n]
        state = solution.y[:, -1]
    t_max, q = max(candidates, key=lambda c: abs(c[1][dof]))
    return ReferencePeak(t_max=t_max, q=q, value=float(q[dof])), sampled


@pytest.fixture
def reference_peak():
    """The integration reference (a function, see `integrate_peak`)."""
    return integrate_peak


def random_vibration_model(rng: np.random.Generator) -> dict[str, float]:
    """A physically plausible configuration and drive of the vibration model."""
    rope = float(rng.uniform(0.7, 46.0))
    pendulum = np.sqrt(9.81 / rope)
    speed = float(rng.uniform(0.01, 0.045))
    acceleration = float(rng.uniform(0.0012, 0.004))
    return {
        "load_kg": float(rng.uniform(1000.0, 12000.0)),
        "rope_length_m": rope,
        "omega1_rad_s": float(pendulum * rng.uniform(0.3, 0.95)),
        "omega2_rad_s": float(max(pendulum * rng.uniform(1.05, 3.0), rng.uniform(1.0, 4.5))),
        "radius_m": float(rng.uniform(10.0, 75.0)),
        "speed_rad_s": speed,
        "acceleration_rad_s2": acceleration,
        "coast_time_s": float(rng.uniform(0.0, 20.0)),
        "jerk_time_s": float(rng.uniform(0.05, 0.5) * speed / acceleration),
    }


@pytest.fixture
def random_model():
    """Draws a random vibration-model case (a function of a numpy Generator)."""
    return random_vibration_model


def assert_same_response(built, carried, rng):
    """Two closed-form tables of the same rows (`ModalSegments`) give q, q̇, q̈ equal to
    1e-12 of each coordinate's largest at a random time per row over 60 s."""
    n = carried.t_start.shape[0]
    times = rng.uniform(0.0, 60.0, n)
    segment = np.sum(times[:, None] >= carried.t_start[:, 1:], axis=1)
    tau = np.maximum(times - carried.t_start[np.arange(n), segment], 0.0)
    rows = np.arange(n)
    for got, want in zip(built.evaluate(rows, segment, tau, orders=2),
                         carried.evaluate(rows, segment, tau, orders=2), strict=True):
        assert np.all(np.abs(got - want) <= 1e-12 * np.max(np.abs(want), axis=0))


def random_cranes(make, rng, count: int, zeta: float):
    """``count`` random two-mass cases (``make``: a random model fixture): their column
    getter, the identified parameters (eqs. 4–6) and the modal system with ζ."""
    cases = [make(rng) for _ in range(count)]

    def get(key: str) -> np.ndarray:
        return np.array([c[key] for c in cases])

    p = identify(get("load_kg"), get("rope_length_m"), get("omega1_rad_s"),
                 get("omega2_rad_s"))
    return get, p, modal_system(p.mass_matrix(), p.stiffness_matrix(), zeta)
