"""`Excitation`: piecewise-linear s(t), right-continuous, batched."""

from __future__ import annotations

import numpy as np
import pytest

from loadcheck.dynamics import Excitation

from .signals import concatenate, shifted, values_at


def _ramp_and_step() -> Excitation:
    # s = 0 before 1, ramp 2 + 3(t − 1) on [1, 2), −1 on [2, 4), 0 from 4 on
    return Excitation(
        t_knots=np.array([[1.0, 2.0, 4.0]]),
        values=np.array([[2.0, -1.0, 0.0]]),
        slopes=np.array([[3.0, 0.0, 0.0]]),
    )


def test_values_on_every_segment_and_outside():
    s = _ramp_and_step()
    t = np.array([0.0, 0.999, 1.0, 1.5, 1.999999, 2.0, 3.0, 4.0, 100.0])
    expected = [0.0, 0.0, 2.0, 3.5, 2.0 + 3 * 0.999999, -1.0, -1.0, 0.0, 0.0]
    np.testing.assert_allclose(values_at(s, t)[0], expected, rtol=1e-12)
    np.testing.assert_allclose(s.end_time_s, [4.0])


def test_repeated_knot_takes_the_last_entry():
    s = Excitation(np.array([[0.0, 1.0, 1.0, 2.0]]), np.array([[1.0, 5.0, -1.0, 0.0]]),
                   np.array([[0.0, 0.0, 0.0, 0.0]]))
    np.testing.assert_allclose(values_at(s, [0.5, 1.0, 1.5])[0], [1.0, -1.0, -1.0])


def test_shift_delays():
    s = _ramp_and_step()
    t = np.linspace(-1.0, 6.0, 701)
    np.testing.assert_allclose(values_at(shifted(s, 0.5), t), values_at(s, t - 0.5), atol=1e-12)


def test_batch_broadcasting_and_concatenate_pads():
    a = _ramp_and_step()
    b = Excitation(np.array([[0.0, 3.0]]), np.array([[1.0, 0.0]]), np.array([[0.0, 0.0]]))
    both = concatenate([a, b])
    assert both.n_cases == 2 and both.n_knots == 3
    t = np.linspace(0.0, 5.0, 51)
    np.testing.assert_allclose(values_at(both, t)[0], values_at(a, t)[0])
    np.testing.assert_allclose(values_at(both, t)[1], values_at(b, t)[0])
    per_case = values_at(both, np.stack([t, t + 1.0]))
    np.testing.assert_allclose(per_case[1], values_at(b, t + 1.0)[0])


@pytest.mark.parametrize(
    ("knots", "values", "slopes", "message"),
    [
        ([[1.0, 0.0]], [[1.0, 0.0]], [[0.0, 0.0]], "ascending"),
        ([[0.0, 1.0]], [[1.0, 1.0]], [[0.0, 1.0]], "slope after the last knot"),
        ([[0.0, np.nan]], [[1.0, 0.0]], [[0.0, 0.0]], "finite"),
    ],
)
def test_invalid_excitations_are_refused(knots, values, slopes, message):
    with pytest.raises(ValueError, match=message):
        Excitation(np.array(knots), np.array(values), np.array(slopes))
