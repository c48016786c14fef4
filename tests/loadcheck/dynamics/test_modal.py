"""Modal decomposition of non-symmetric M⁻¹K, rigid-body modes, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import modal_system


def test_decomposition_reconstructs_the_dynamic_matrix():
    mass = np.array([[2500.0, 2500.0], [0.0, 30000.0]])  # eq. 3: not symmetric
    stiffness = np.array([[4905.0, 0.0], [-4905.0, 1.2e5]])
    s = modal_system(mass, stiffness)
    rebuilt = s.modes[0] @ np.diag(s.omega_squared[0]) @ s.modes_inverse[0]
    np.testing.assert_allclose(rebuilt, np.linalg.solve(mass, stiffness), rtol=1e-12, atol=1e-12)
    assert np.all(np.diff(s.omega_squared[0]) > 0)  # sorted ascending
    assert not s.rigid.any()


def test_singular_stiffness_gives_an_exact_rigid_body_mode():
    """FEM 1.001's model (q = [z, x]): K = [[k1, 0], [−k1, 0]] has one zero frequency."""
    m1, m2, k1 = 2500.0, 30000.0, 2500.0 * 9.81 / 10.0
    s = modal_system([[m1, m1], [0.0, m2]], [[k1, 0.0], [-k1, 0.0]])
    assert s.rigid[0].tolist() == [True, False]
    assert s.omega_squared[0, 0] == 0.0
    assert s.omega_squared[0, 1] == pytest.approx(9.81 / 10.0 + k1 / m2, rel=1e-12)


def test_batch_take_repeats_without_decomposing_again():
    s = modal_system(np.eye(2)[None].repeat(3, 0), np.diag([1.0, 4.0])[None] * np.array(
        [1.0, 2.0, 3.0])[:, None, None])
    t = s.take([2, 0, 2])
    np.testing.assert_allclose(t.natural_frequencies_rad_s[:, 1], [np.sqrt(12), 2.0, np.sqrt(12)])


@pytest.mark.parametrize(
    ("mass", "stiffness", "message"),
    [
        ([[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [-1.0, 0.0]], "complex eigenvalues"),
        ([[1.0, 0.0], [0.0, 1.0]], [[-1.0, 0.0], [0.0, 1.0]], "negative eigenvalue"),
        ([[1.0, 1.0], [1.0, 1.0]], [[1.0, 0.0], [0.0, 1.0]], "singular"),
        ([[1.0, 0.0], [0.0, 1.0]], [[1.0, 1.0], [0.0, 1.0]], "defective"),
    ],
)
def test_systems_that_do_not_vibrate_are_refused(mass, stiffness, message):
    with pytest.raises(ValueError, match=message):
        modal_system(mass, stiffness)


def test_damping_ratio_must_be_below_one():
    with pytest.raises(ValueError, match="damping ratio"):
        modal_system(np.eye(2), np.eye(2), 1.0)
