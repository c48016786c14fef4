"""Plausibility warnings: results that are computed correctly but physically doubtful.

Said out loud in the results and the report, never silently passed on:

- the hoist load's swing angle |Φ_load|·a_m/g beyond the small-angle range of the linear
  pendulum (`SWING_ANGLE_LIMIT_RAD`);
- a factor below 1 (the design forces then use 1: never below the rigid-body force);
- the sensitivity of the results to the natural frequencies, for configurations given
  by ω1, ω2 only: m2 and k2 (eqs. 5–6) blow up as ω1 → √(g/l), but the response depends
  on well-conditioned combinations of them, so the results are judged, not m2: the
  governing utilisation recomputed with ω1 and ω2 each moved by ± the analysis's
  frequency uncertainty (`FrequencySensitivity`), a warning when it spreads by more than
  `SENSITIVITY_LIMIT`. Configurations given by k2, m2 (or modes) invert nothing: there
  ω1 ≈ √(g/l) is a light load on a stiff structure, and nothing is warned;
- listed coast times t_B further apart than a quarter of the fastest period, while only
  the listed values are searched.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from loadcheck.configurations import ResolvedConfiguration
from loadcheck.crane import CraneDefinition
from loadcheck.dynamics.vibration_model import identify_one

SWING_ANGLE_LIMIT_RAD = math.radians(10.0)
"""Beyond about 10° the linear pendulum (sin θ ≈ θ, eq. 1's k1 = m1·g/l) is no longer exact."""
SENSITIVITY_LIMIT = 0.10
"""A governing utilisation that spreads by more than 10 % of itself when ω1, ω2 move by
± their uncertainty rests on frequencies more precise than a modal analysis gives."""
COAST_STEP_PER_PERIOD = 0.25
"""Listed t_B more than a quarter period apart can miss the worst coast time."""


def swing_warning(role_factor: str) -> str:
    return (f"the hoist load's swing angle |{role_factor}|·a_m/g exceeds "
            f"{math.degrees(SWING_ANGLE_LIMIT_RAD):g}° (column load_swing_angle_rad): beyond "
            "the small-angle range of the linear pendulum model, the result is not reliable")


def below_one_warning(factor: str) -> str:
    return (f"{factor} is below 1: the factored forces use 1 instead, never less than the "
            "rigid-body force (the factor itself is reported as computed)")


def case_warnings(
    factor_names: Sequence[str], factors: dict[str, NDArray[np.float64]],
    load_factor: str, swing_angle_rad: NDArray[np.float64],
) -> list[tuple[str, NDArray[np.bool_]]]:
    """(message, cases concerned) for the per-case warnings of one method."""
    out: list[tuple[str, NDArray[np.bool_]]] = []
    swing = swing_angle_rad > SWING_ANGLE_LIMIT_RAD
    if swing.any():
        out.append((swing_warning(load_factor), swing))
    for name in factor_names:
        low = np.abs(factors[name]) < 1.0
        if low.any():
            out.append((below_one_warning(name), low))
    return out


def input_warnings(crane: CraneDefinition,
                   configurations: Sequence[ResolvedConfiguration],
                   searching: Sequence[str] | None = None) -> list[str]:
    """Warnings on the input itself: coarse listed coast times, approval dates (ignored).

    `searching` are the ids of the run's methods that honour the listed coast times (their
    `MethodDescriptor.analysis`); the coast-time warning names them, and is left out when
    no method uses a coast time. None: every method (a caller that does not know)."""
    out = []
    analysis = crane.analysis
    times = sorted(set(analysis.coast_times_s))
    uses = "" if searching is None else f" (for {', '.join(searching)})"
    if analysis.coast_time_search == "discrete" and len(times) > 1 and configurations \
            and (searching is None or searching):
        step = max(b - a for a, b in itertools.pairwise(times))
        fastest = max(c.omega2_rad_s for c in configurations)
        quarter = COAST_STEP_PER_PERIOD * 2 * math.pi / fastest
        if step > quarter:
            out.append(
                f"the listed coast times{uses} are up to {step:g} s apart, more than a "
                f"quarter of the fastest period 2π/ω2 = {4 * quarter:.3g} s: the worst t_B "
                "may lie between them; search every t_B between them (coast time search "
                "\"continuous\" in the analysis block)")
    dated = [role for role in APPROVAL_ROLES
             if getattr(crane.crane, f"{role}_date", None) is not None]
    if dated:
        out.append(approval_dates_warning(dated))
    return out


APPROVAL_ROLES = ("prepared", "checked", "approved")
"""The roles of the approval block, in order."""


def approval_dates_warning(roles: Sequence[str]) -> str:
    return (f"the input gives a date for {', '.join(roles)}: ignored, the document is dated "
            "by hand or by the digital signature when it is signed (a date written before "
            "the document exists would certify a document nobody has seen)")


# ---- sensitivity to the natural frequencies --------------------------------------------

def frequency_given(configuration: ResolvedConfiguration) -> bool:
    """Whether the configuration was given by ω1, ω2 (k2, m2 identified by eqs. 5–6), the
    only input whose results can hinge on the inversion."""
    return (configuration.source == "configurations"
            and "structure_mass_kg" in configuration.derived
            and "omega1_rad_s" not in configuration.derived)


FREQUENCY_MOVES: tuple[tuple[str, float], ...] = (
    ("omega1_rad_s", -1.0), ("omega1_rad_s", 1.0), ("omega2_rad_s", -1.0),
    ("omega2_rad_s", 1.0))
"""ω1 and ω2 each moved down and up by the uncertainty, one at a time."""

MOVE_LABELS = {"omega1_rad_s": "ω1", "omega2_rad_s": "ω2"}


def moved_configurations(
    configuration: ResolvedConfiguration, uncertainty: float,
) -> tuple[list[ResolvedConfiguration], list[str]]:
    """The configuration with ω1, ω2 each moved by ± `uncertainty` (k2, m2 identified
    again, eqs. 5–6), and the moves left out because they leave ω1 < √(g/l) < ω2."""
    moved, left_out = [], []
    pendulum = configuration.pendulum_frequency_rad_s
    for field, sign in FREQUENCY_MOVES:
        omega = getattr(configuration, field) * (1 + sign * uncertainty)
        w1 = omega if field == "omega1_rad_s" else configuration.omega1_rad_s
        w2 = omega if field == "omega2_rad_s" else configuration.omega2_rad_s
        label = f"{MOVE_LABELS[field]} {'+' if sign > 0 else '−'}{uncertainty:.0%}"
        if not 0 < w1 < pendulum < w2:
            left_out.append(label)
            continue
        k2, m2 = identify_one(configuration.load_kg, configuration.rope_length_m, w1, w2)
        moved.append(configuration.model_copy(update={
            "name": f"{configuration.name} ({label})", "omega1_rad_s": w1,
            "omega2_rad_s": w2, "structure_stiffness_n_per_m": k2,
            "structure_mass_kg": m2}))
    return moved, left_out


def largest_per_configuration(values: Sequence[float | None], drives: int) -> list[float]:
    """The largest value over each configuration's drive settings (cases in
    configuration-major order); NaN where none was computed."""
    out = []
    for start in range(0, len(values), drives):
        found = [v for v in values[start:start + drives] if v is not None and math.isfinite(v)]
        out.append(max(found) if found else math.nan)
    return out


def utilisation_spread(nominal: float, moved: Sequence[float]) -> tuple[float, float, float]:
    """(smallest, largest, spread) of the governing utilisation over the nominal and the
    moved frequencies; spread = (largest − smallest) / nominal."""
    values = [nominal, *(v for v in moved if math.isfinite(v))]
    low, high = min(values), max(values)
    return low, high, (high - low) / nominal if nominal > 0 else math.nan


def sensitivity_warning(uncertainty: float, spread: float, nominal: float, low: float,
                        high: float, left_out: Sequence[str]) -> str:
    """The warning for one configuration whose governing utilisation spreads too much."""
    shown = f"{spread:.1%}" if round(spread * 1000) != round(SENSITIVITY_LIMIT * 1000) \
        else f"{spread:.3%}"  # never '10.0 %, more than 10 %'
    text = (f"the governing utilisation {nominal:.3f} spreads by {shown} (from "
            f"{low:.3f} to {high:.3f}) when ω1 and ω2 are each moved by ± {uncertainty:.0%} "
            f"(the frequency uncertainty), more than {SENSITIVITY_LIMIT:.0%}: the result "
            "rests on the modal analysis's frequencies more precisely than it gives them; "
            "check them, or give the structure by its stiffness and mass")
    if left_out:
        text += (f" ({', '.join(left_out)} left out: it would cross √(g/l), where no "
                 "structure has these frequencies)")
    return text


def unreachable_warning(uncertainty: float, left_out: Sequence[str]) -> str:
    """The warning for a configuration whose frequencies lie within the uncertainty of
    √(g/l): moving them by it leaves the model's range."""
    return (f"ω1 or ω2 lies within ± {uncertainty:.0%} (the frequency uncertainty) of the "
            f"pendulum frequency √(g/l): {', '.join(left_out)} would cross it, where eqs. 5–6 "
            "have no solution; the result is judged on the other moves only")
