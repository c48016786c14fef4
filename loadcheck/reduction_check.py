"""The paper's one-mode reduction measured against the N-mode model, once both have run.

Given the structure's own modes, ``stoelzner2020`` reduces them to the paper's two-mass
model (ω1, ω2 by the paper's rule, eqs. 5–6) and ``stoelzner2020-nmode`` couples the
hoist load to every mode (issue 22). A plugin sees only its own cases, so the comparison
is made here, after the run has every method's results: where the reduced method's Φ5,s
(its factor of role ``structure_inertia``) differs from the N-mode method's on the same
case by more than `REDUCTION_DIFFERENCE`, the reduced method's results carry a warning
naming the N-mode method and the difference. Cases where either method did not give a
finite factor (not applicable, error) are not compared.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from loadcheck.dynamics.structure_modes import REDUCTION_DIFFERENCE
from loadcheck.results import CaseWarning, MethodResults

REDUCED_AND_DETAILED: tuple[tuple[str, str], ...] = (("stoelzner2020", "stoelzner2020-nmode"),)
"""(method that reduces the structure to one mode, method on all the modes given)."""

ROLE = "structure_inertia"
"""The factor compared: Φ5,s, on the structure's inertia forces."""


def reduction_warnings(reduced: MethodResults, detailed: MethodResults
                       ) -> list[CaseWarning]:
    """The warnings for `reduced`'s cases whose Φ5,s differs from `detailed`'s by more than
    `REDUCTION_DIFFERENCE` (relative to `detailed`'s), one per case."""
    mine = reduced.table.values.get(reduced.roles.get(ROLE, ""), [])
    theirs = detailed.table.values.get(detailed.roles.get(ROLE, ""), [])
    out: dict[str, list[int]] = {}
    for case, (a, b, status_a, status_b) in enumerate(zip(
            mine, theirs, reduced.status, detailed.status, strict=True)):
        if status_a != "ok" or status_b != "ok" or a is None or b is None:
            continue
        a, b = float(a), float(b)
        if not (math.isfinite(a) and math.isfinite(b)) or b == 0.0:
            continue
        difference = a / b - 1.0
        if abs(difference) > REDUCTION_DIFFERENCE:
            message = (
                f"Φ5,s = {a:.4f} here is {difference:+.1%} from {detailed.method}'s {b:.4f} "
                f"on the same structure modes (limit ±{REDUCTION_DIFFERENCE:.0%}): the "
                "paper's reduction of the structure to one mode (ω1, ω2 by its rule, eqs. "
                f"5–6) is poor for this case; {detailed.method} couples the hoist load to "
                "every mode given")
            out.setdefault(message, []).append(case)
    return [CaseWarning.model_construct(message=m, cases=c) for m, c in out.items()]


def add_reduction_warnings(results: Sequence[MethodResults]) -> None:
    """Append to each reduced method's results the warnings of `reduction_warnings`, where
    the run has both it and its detailed method (in place)."""
    by_method = {r.method: r for r in results}
    for reduced_id, detailed_id in REDUCED_AND_DETAILED:
        reduced, detailed = by_method.get(reduced_id), by_method.get(detailed_id)
        if reduced is not None and detailed is not None:
            reduced.warnings.extend(reduction_warnings(reduced, detailed))
