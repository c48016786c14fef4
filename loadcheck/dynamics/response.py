"""Time histories q(t), q̇(t) in closed form (modal superposition, no integrator)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from loadcheck.dynamics.closed_form import modal_segments
from loadcheck.dynamics.excitation import Excitation, FloatArray, _as_case_times
from loadcheck.dynamics.modal import ModalSystem


def response(
    system: ModalSystem, load: ArrayLike, excitation: Excitation, times: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Exact q(t), q̇(t) of M·q̈ + C·q̇ + K·q = b·s(t), at rest before the first knot.

    ``load`` b: (n,) or (n_cases, n); ``times``: (n_times,) or (n_cases, n_times).
    Returns q and q̇ of shape (n_cases, n, n_times).
    """
    table = modal_segments(system, load, excitation)
    t = _as_case_times(times, table.n_cases)
    segment = table.segment_of(t)
    start = np.take_along_axis(table.t_start, segment, axis=1)
    tau = np.maximum(t - start, 0.0)
    case = np.broadcast_to(np.arange(table.n_cases)[:, None], t.shape)
    q, q_dot = table.evaluate(case, segment, tau, orders=1)
    return np.moveaxis(q, -1, 1), np.moveaxis(q_dot, -1, 1)
