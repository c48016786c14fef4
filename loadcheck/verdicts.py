"""Verdicts the core adds to every method: the design's assumptions against the method.

- the assumed Φ5 (``design.phi5_assumed``) against each governing factor, by magnitude (a
  reversed force needs covering by its magnitude);
- the rigid-body and the design slewing torque against ``design.drive_torque_limit_nm``.

Computed over all cases of a method at once; `verdict_message` gives the sentence of one
case from its numbers, so the summary stores the numbers only.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from loadcheck.results import Number, VerdictColumn

TOLERANCE = 1e-9
"""Relative tolerance below which an assumed value counts as equal to the required one."""

TORQUE_CHECKS = {
    "slewing_torque_rigid_nm": "rigid-body slewing torque ≤ drive_torque_limit_nm",
    "slewing_torque_design_nm": "design slewing torque ≤ drive_torque_limit_nm",
}


def factor_verdict(name: str, assumed: float, values: NDArray[np.float64]) -> VerdictColumn:
    """assumed Φ5 ≥ |factor| per case (NaN where the case has no value)."""
    required = np.abs(values)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(required > 0, assumed / required - 1, np.nan)
    ok = assumed >= required * (1 - TOLERANCE)
    return _column(f"phi5_assumed ≥ {name}", name, assumed, ok, values, margin)


def torque_verdict(name: str, limit: float, values: NDArray[np.float64]) -> VerdictColumn:
    """|torque| ≤ the drive's limit per case."""
    torque = np.abs(values)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(torque > 0, limit / torque - 1, np.nan)
    ok = torque <= limit * (1 + TOLERANCE)
    return _column(TORQUE_CHECKS[name], name, limit, ok, values, margin)


def _column(check: str, subject: str, limit: float, ok: NDArray[np.bool_],
            values: NDArray[np.float64], margin: NDArray[np.float64]) -> VerdictColumn:
    present = ~np.isnan(values)
    status = np.where(ok, "pass", "fail").tolist()
    return VerdictColumn.model_construct(
        check=check, subject=subject, limit=float(limit),
        status=[s if p else None for s, p in zip(status, present.tolist(), strict=True)],
        margin=nullable(margin),
    )


def verdict_message(verdict: VerdictColumn, value: float, status: str,
                    margin: float | None) -> str:
    """The sentence of one case's verdict."""
    ok = status == "pass"
    if verdict.subject in TORQUE_CHECKS:
        what = "rigid-body" if verdict.subject == "slewing_torque_rigid_nm" else "design"
        return (f"the {what} slewing torque is {abs(value) / 1e3:.1f} kN·m; the drive's limit "
                f"is {verdict.limit / 1e3:.1f} kN·m"
                + (f" (margin {margin:+.1%})" if margin is not None else ""))
    return (f"assumed Φ5 = {verdict.limit:.3f} {'covers' if ok else 'does not cover'} "
            f"{verdict.subject} = {value:.3f}"
            + (" (by its magnitude)" if value < 0 else "")
            + (f" (margin {margin:+.1%})" if margin is not None else ""))


def nullable(values: NDArray[np.float64]) -> list[Number]:
    """A float column as a list, NaN as None (JSON null)."""
    out = values.tolist()
    if np.isnan(values).any():
        out = [None if v != v else v for v in out]
    return out
