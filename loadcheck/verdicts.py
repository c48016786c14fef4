"""Verdicts the engine adds to every result: the design's assumptions against the method."""

from __future__ import annotations

from loadcheck.crane import CraneDefinition
from loadcheck.results import CaseResult, Verdict

TOLERANCE = 1e-9
"""Relative tolerance below which an assumed value counts as equal to the required one."""


def design_verdicts(crane: CraneDefinition, result: CaseResult) -> list[Verdict]:
    """Assumed Φ5 against each governing factor's magnitude; rigid-body torque against the
    drive limit."""
    verdicts: list[Verdict] = []
    assumed = crane.design.phi5_assumed
    for name in result.governing_factors:
        signed = result.factors[name].value
        required = abs(signed)  # a reversed force needs covering by its magnitude
        margin = assumed / required - 1 if required > 0 else None
        ok = assumed >= required * (1 - TOLERANCE)
        verdicts.append(
            Verdict(
                check=f"phi5_assumed ≥ {name}",
                status="pass" if ok else "fail",
                margin=margin,
                message=(
                    f"assumed Φ5 = {assumed:.3f} "
                    f"{'covers' if ok else 'does not cover'} {name} = {signed:.3f}"
                    + (" (by its magnitude)" if signed < 0 else "")
                    + (f" (margin {margin:+.1%})" if margin is not None else "")
                ),
            )
        )
    limit = crane.design.drive_torque_limit_nm
    torque = result.slewing_torque_rigid_nm
    if limit is not None and torque is not None:
        margin = limit / abs(torque.value) - 1 if torque.value else None
        ok = abs(torque.value) <= limit * (1 + TOLERANCE)
        verdicts.append(
            Verdict(
                check="rigid-body slewing torque ≤ drive_torque_limit_nm",
                status="pass" if ok else "fail",
                margin=margin,
                message=(
                    f"the drive needs {abs(torque.value) / 1e3:.1f} kN·m for the mean "
                    f"acceleration; its limit is {limit / 1e3:.1f} kN·m"
                ),
            )
        )
    return verdicts
