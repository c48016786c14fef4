"""Segment coefficients: continuity at the knots and the jump of q̈ by the excitation's step."""

from __future__ import annotations

import numpy as np

from loadcheck.dynamics import modal_system, slewing_acceleration
from loadcheck.dynamics.closed_form import modal_segments
from loadcheck.dynamics.vibration_model import identify

from .signals import shifted


def test_state_is_continuous_and_acceleration_jumps_by_the_step():
    p = identify([2500.0, 12000.0], [5.0, 0.7], [1.0, 1.97], [2.2, 3.98])
    mass, stiffness = p.mass_matrix(), p.stiffness_matrix()
    load = p.load_vector([75.0, 20.0])
    s = slewing_acceleration("rectangular", [0.021, 0.0105], [0.003, 0.0015], [3.0, 0.0])
    for zeta in (0.0, 0.07):
        table = modal_segments(modal_system(mass, stiffness, zeta), load, s)
        for k in range(1, s.n_knots):
            case = np.arange(2)
            length = s.t_knots[:, k] - s.t_knots[:, k - 1]
            before = table.evaluate(case, np.full(2, k), length, orders=2)
            after = table.evaluate(case, np.full(2, k + 1), np.zeros(2), orders=2)
            scale = [np.abs(b).max() for b in before]
            np.testing.assert_allclose(after[0], before[0], atol=1e-12 * scale[0])
            np.testing.assert_allclose(after[1], before[1], atol=1e-12 * scale[1])
            # M·Δq̈ = b·Δs at a step of s (q, q̇ continuous)
            step = s.values[:, k] - (s.values[:, k - 1] + s.slopes[:, k - 1] * length)
            jump = np.einsum("cij,cj->ci", mass, after[2] - before[2])
            np.testing.assert_allclose(jump, load * step[:, None], atol=1e-9 * np.abs(load).max()
                                       * 0.003)


def test_rest_before_the_first_knot():
    p = identify(2500.0, 5.0, 1.0, 2.2)
    s = shifted(slewing_acceleration("rectangular", 0.021, 0.003, 3.0), 2.0)
    table = modal_segments(modal_system(p.mass_matrix(), p.stiffness_matrix()), p.load_vector(75.0),
                           s)
    q, q_dot = table.evaluate(np.zeros(3, dtype=int), np.zeros(3, dtype=int), np.array(
        [0.0, 1.0, 1.9]))
    assert np.all(q == 0) and np.all(q_dot == 0)
