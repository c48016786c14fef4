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


def test_closed_form_two_by_two_agrees_with_lapack():
    """The 2×2 path (adjugate, trace/determinant roots) against numpy's general eig."""
    rng = np.random.default_rng(8)
    n = 500
    m1, m2 = rng.uniform(500.0, 20000.0, n), rng.uniform(1000.0, 90000.0, n)
    k1, k2 = rng.uniform(100.0, 1e5, n), rng.uniform(1e3, 1e6, n)
    mass = np.zeros((n, 2, 2))
    mass[:, 0, 0], mass[:, 0, 1], mass[:, 1, 1] = m1, m1, m2
    stiffness = np.zeros((n, 2, 2))
    stiffness[:, 0, 0], stiffness[:, 1, 0], stiffness[:, 1, 1] = k1, -k1, k2
    s = modal_system(mass, stiffness)
    dynamic = np.linalg.solve(mass, stiffness)
    expected = np.sort(np.linalg.eigvals(dynamic).real, axis=1)
    np.testing.assert_allclose(s.omega_squared, expected, rtol=1e-12)
    rebuilt = s.modes @ (s.omega_squared[:, :, None] * s.modes_inverse)
    np.testing.assert_allclose(rebuilt, dynamic, rtol=1e-11, atol=1e-12 * np.abs(dynamic).max())
    np.testing.assert_allclose(np.linalg.norm(s.modes, axis=1), 1.0, rtol=1e-14)


def test_take_records_the_repeated_system():
    s = modal_system(np.eye(2)[None].repeat(3, 0), np.diag([1.0, 4.0])[None] * np.array(
        [1.0, 2.0, 3.0])[:, None, None])
    assert s.source is None
    t = s.take([2, 0, 2]).take([1, 2])
    assert t.source.tolist() == [0, 2]


@pytest.mark.parametrize("zeta", [0.0, 0.03, 0.2])
def test_damping_force_weights_are_minus_u_c(zeta):
    """For an elastic force w = −u·K the damping force weights are v = −u·C with the
    classical damping matrix C = M·Φ·diag(2ζω)·Φ⁻¹, built here independently (LAPACK),
    on non-symmetric 2-DOF (eq. 3) and 3-DOF systems; zero for ζ = 0."""
    rng = np.random.default_rng(77)
    for size in (2, 3):
        for _ in range(20):
            a = rng.normal(size=(size, size))
            mass = a @ a.T + size * np.eye(size)
            b = rng.normal(size=(size, size))
            stiffness = b @ b.T + size * np.eye(size)
            mass[0, 1] += 0.3  # non-symmetric, like eq. 3
            system = modal_system(mass, stiffness, zeta)
            values, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
            damping = (mass @ vectors @ np.diag(2 * zeta * np.sqrt(values.real))
                       @ np.linalg.inv(vectors)).real
            u = rng.normal(size=size)
            got = system.damping_force_weights(-u @ stiffness)[0]
            np.testing.assert_allclose(got, -u @ damping, atol=1e-10 * np.abs(u @ damping).max()
                                       + 1e-14)


def test_damping_force_weights_refuse_weights_on_a_rigid_body_mode():
    """A rigid-body mode carries no elastic force: weights that load it are no force."""
    mass = np.diag([2.0, 3.0])
    stiffness = np.array([[1.0, -1.0], [-1.0, 1.0]])  # free-free: one rigid mode
    system = modal_system(mass, stiffness, 0.05)
    u = np.array([0.4, -1.3])
    v = system.damping_force_weights(-u @ stiffness)  # an elastic force: fine
    assert np.all(np.isfinite(v))
    with pytest.raises(ValueError, match="rigid-body mode"):
        system.damping_force_weights(np.array([1.0, 1.0]))
