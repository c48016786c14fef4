"""Exact response of linear multi-degree-of-freedom systems to slewing motion profiles.

The shared solver of the vibration model (Stölzner et al. 2020, eq. 3) and of the FEM
1.001 two-degree-of-freedom model (eq. 2): it solves

    M·q̈ + C·q̇ + K·q = b·s(t),    q(0) = q̇(0) = 0,

for a batch of cases at once, by modal superposition of closed-form step and ramp
responses — no ODE integrator. s(t) is a piecewise-linear scalar (`Excitation`), b a load
vector, M and K need not be symmetric (eq. 3 is not), C is given by a modal damping
ratio ζ on every elastic mode.

Contract details (refinements of the shared API, same meaning):

- `Excitation` stores, per case, ascending knots ``t_knots`` (n_cases, n_knots) and for
  each knot the value ``values`` and slope ``slopes`` of s(t) just after it, so segment k is
  [t_k, t_k+1) and the entry of the last knot describes t ≥ t_last; its slope must be 0
  (s holds its last value, zero for every slewing profile). s = 0 before the first knot.
  Repeated knots (zero-length segments) are allowed, so cases with different numbers of
  knots can be padded into one batch (repeat the last knot with its value and slope 0).
  `end_time_s` is the last knot.
- `Peak` also carries ``q_dot`` (n_cases, n), the velocities at t_max. Of crests within
  `peaks.tuning.TIE_TOLERANCE` (1e-9 relative) of the global maximum — equal crests recur in
  undamped free vibration — t_max is the earliest, so that it does not jump under
  rounding-level changes of the input; the value is the maximum to that tolerance.
- `slewing_acceleration` builds the cycle from one acceleration phase a(t) (defined once
  per profile in `PROFILES`): φ̈(t) = a(t) − a(t − t_a − t_B). `acceleration_phase`
  gives a(t) alone.
- "From rest" means at rest before the first knot; `peak_abs` searches [0, t_end] and
  needs knots ≥ 0. A system or excitation batch of one case broadcasts to the other's
  batch; `ModalSystem.take` repeats systems without decomposing again and records the
  repeated system in ``ModalSystem.source``, so that `peak_abs` shares its phasor tables
  among the cases of one system (a t_B sweep).

Beyond the contract: `loadcheck.dynamics.coast_time.worst_coast_time` (the worst t_B
anywhere in a range, for ``coast_time_search = 'continuous'``) and
`loadcheck.dynamics.vibration_model` (eqs. 1, 4–8 of the paper: m2, k2 from ω1, ω2).

Modules: `excitation`, `profiles`, `modal` (M⁻¹K = Φ·diag(ω²)·Φ⁻¹, in closed form for
2×2), `closed_form` (exact per-segment modal coefficients, laid out modes first and cases
last), `response` (time histories), `peaks` (global maximum, one module per step of the
search, with the accuracy argument in its docstring), `coast_time`, `vibration_model`.
Speed: `tests/benchmarks/bench_dynamics.py`.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

# Eager: the function has its module's name, and importing the module later would bind
# the name to the module instead of the function.
from loadcheck.dynamics.response import response

if TYPE_CHECKING:
    from loadcheck.dynamics.excitation import Excitation
    from loadcheck.dynamics.modal import ModalSystem, modal_system
    from loadcheck.dynamics.peaks import Peak, peak_abs
    from loadcheck.dynamics.profiles import PROFILES, acceleration_phase, slewing_acceleration

_HOMES = {
    "Excitation": "excitation",
    "ModalSystem": "modal",
    "modal_system": "modal",
    "Peak": "peaks",
    "peak_abs": "peaks",
    "PROFILES": "profiles",
    "acceleration_phase": "profiles",
    "slewing_acceleration": "profiles",
}
"""Where each public name lives: imported on first use (PEP 562), so that importing one
module of the package (the input model needs `vibration_model`) does not load the whole
solver and its peak search."""

__all__ = [
    "PROFILES",
    "Excitation",
    "ModalSystem",
    "Peak",
    "acceleration_phase",
    "modal_system",
    "peak_abs",
    "response",
    "slewing_acceleration",
]


_MODULES = frozenset({"closed_form", "coast_time", "excitation", "modal", "peaks", "profiles",
                      "response", "sweep", "vibration_model"})
"""The submodules, which an eager ``__init__`` would have made attributes of the package."""


def __getattr__(name: str) -> object:
    if name in _MODULES:
        return import_module(f"{__name__}.{name}")
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(f"{__name__}.{home}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
