"""Verdicts the core adds to every method: demand against capacity, as utilisation.

- strength: the assumed Φ5 (``design.phi5_assumed``) against each checked factor on the
  static calculation's acceleration basis, i.e. the factored load against Φ5 assumed ×
  the rigid-body load the static calculation used; utilisation η = checked factor /
  Φ5 assumed; and the design slewing torque against Φ5 assumed × the rigid-body torque on
  that basis;
- validity (not strength): the drive torque against ``design.drive_torque_limit_nm`` —
  where it is exceeded the drive cannot impose the motion the model assumes.

Computed over all cases of a method at once; `verdict_message` gives the sentence of one
case from its numbers, so the summary stores the numbers only.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from loadcheck.results import Number, VerdictColumn

TOLERANCE = 1e-9
"""Relative tolerance below which a demand counts as equal to the capacity."""

DRIVE_TORQUE = "drive_torque_nm"
DESIGN_TORQUE = "slewing_torque_design_nm"
VALIDITY_CHECK = "drive torque ≤ drive_torque_limit_nm (validity: can the drive impose it)"


def factor_verdict(name: str, assumed: float, values: NDArray[np.float64],
                   counted_above: float | None = None) -> VerdictColumn:
    """assumed Φ5 ≥ |checked factor| per case (NaN where the case has no value).

    With ``counted_above``, a case whose demand is at most that value has no verdict: the
    assumed Φ5 is at least 1 by the input model, so a checked factor of 1 cannot fail and
    is not a result."""
    demand = np.abs(np.asarray(values, dtype=float))
    if counted_above is not None:
        demand = np.where(demand <= counted_above * (1 + TOLERANCE), np.nan, demand)
    return _column(f"phi5_assumed ≥ {name}", name, assumed, demand, "strength")


RING_TORQUE = "slewing_ring_torque_nm"


def torque_verdict(demand_nm: NDArray[np.float64], capacity_nm: NDArray[np.float64],
                   assumed: float, subject: str = DESIGN_TORQUE) -> VerdictColumn:
    """|torque| ≤ Φ5 assumed × the rigid-body torque on the static basis.

    ``capacity_nm`` is Φ5 assumed × T_rig(a_basis) per case (without J_drive for the
    slewing-ring torque ``slewing_ring_torque_nm``); the column's limit is Φ5. A case
    whose torque is at most T_rig(a_basis) has no verdict: the assumed Φ5 is at least 1,
    so it cannot fail and is not a result (as `factor_verdict`'s ``counted_above``)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        demand = np.abs(demand_nm) / capacity_nm * assumed
    demand = np.where(demand <= 1.0 + TOLERANCE, np.nan, demand)
    what = "slewing-ring torque" if subject == RING_TORQUE else "design slewing torque"
    return _column(f"{what} ≤ phi5_assumed × rigid-body torque on the static basis",
                   subject, assumed, demand, "strength")


def drive_torque_validity(limit: float, drive_torque_nm: NDArray[np.float64]) -> VerdictColumn:
    """|drive torque| ≤ the drive's limit per case: a validity flag, not strength."""
    return _column(VALIDITY_CHECK, DRIVE_TORQUE, limit, np.abs(drive_torque_nm), "validity")


def _column(check: str, subject: str, limit: float, demand: NDArray[np.float64],
            kind: str) -> VerdictColumn:
    present = ~np.isnan(demand)
    with np.errstate(divide="ignore", invalid="ignore"):
        utilisation = demand / limit
        margin = np.where(demand > 0, limit / demand - 1, np.nan)
    ok = demand <= limit * (1 + TOLERANCE)
    status = np.where(ok, "pass", "fail").tolist()
    return VerdictColumn.model_construct(
        check=check, subject=subject, limit=float(limit), kind=kind,
        status=[s if p else None for s, p in zip(status, present.tolist(), strict=True)],
        margin=nullable(np.where(present, margin, np.nan)),
        utilisation=nullable(np.where(present, utilisation, np.nan)),
    )


def verdict_message(verdict: VerdictColumn, value: float, status: str,
                    margin: float | None, utilisation: float | None = None) -> str:
    """The sentence of one case's verdict (``value``: the subject's value in that case)."""
    eta = "" if utilisation is None else f" (utilisation η = {utilisation:.3f})"
    if verdict.kind == "validity":
        exceeded = status != "pass"
        return (f"the drive torque is {abs(value) / 1e3:.1f} kN·m; the drive's limit is "
                f"{verdict.limit / 1e3:.1f} kN·m"
                + (": the drive cannot impose this motion (the model assumes it does)"
                   if exceeded else "") + eta)
    if verdict.subject in (DESIGN_TORQUE, RING_TORQUE):
        what = "slewing-ring" if verdict.subject == RING_TORQUE else "design slewing"
        return (f"the {what} torque is {abs(value) / 1e3:.1f} kN·m "
                f"{'within' if status == 'pass' else 'above'} Φ5 = {verdict.limit:.3f} × the "
                "rigid-body torque on the static basis" + eta)
    ok = status == "pass"
    return (f"assumed Φ5 = {verdict.limit:.3f} {'covers' if ok else 'does not cover'} "
            f"{verdict.subject} = {value:.3f}"
            + (" (by its magnitude)" if value < 0 else "") + eta)


def nullable(values: NDArray[np.float64]) -> list[Number]:
    """A float column as a list, NaN as None (JSON null)."""
    out = np.asarray(values, dtype=float).tolist()
    if np.isnan(values).any():
        out = [None if v != v else v for v in out]
    return out
