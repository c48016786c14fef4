"""What page 1 and the console say about the proof: the binding verdict's utilisation and
the findings, read from a `LoadSummary` (computed values only, nothing estimated).

- `utilisations`: per strength check of the binding method, the largest utilisation
  η = demand / capacity over the cases, with its case;
- `findings`: every informative method whose governing factored load of some quantity
  (`MethodResults.load_effects`) exceeds the binding method's governing load of the same
  quantity, with the largest ratio and the case; computed values only: a load made with a
  factor the standard prescribes (a column with `checked_against_licensed_text` set, e.g.
  FEM 1.001's ψ = 2 on the structure, ISO 8686's Φ5) is no finding;
- `validity_flags`: the cases the drive cannot drive as the model assumes.
"""

from __future__ import annotations

from dataclasses import dataclass

from loadcheck.results import LoadSummary, MethodResults


@dataclass(frozen=True)
class Utilisation:
    check: str
    subject: str
    value: float
    case: int
    failing_cases: int
    counted_cases: int


@dataclass(frozen=True)
class Finding:
    """An informative method's load above the binding method's (ratio > 1)."""

    method: str
    quantity: str
    ratio: float
    """Its governing load over the binding method's governing load of the quantity."""
    value: float
    binding_value: float
    unit: str
    case: int


def utilisations(results: MethodResults, kind: str = "strength") -> list[Utilisation]:
    """The largest utilisation of each check of ``kind`` over the cases, with its case."""
    out = []
    for verdict in results.verdicts:
        if verdict.kind != kind or not verdict.utilisation:
            continue
        present = [(u, i) for i, u in enumerate(verdict.utilisation) if u is not None]
        if not present:
            continue
        value, case = max(present, key=lambda p: (p[0], -p[1]))
        out.append(Utilisation(
            check=verdict.check, subject=verdict.subject, value=value, case=case,
            failing_cases=sum(1 for s in verdict.status if s == "fail"),
            counted_cases=len(present)))
    return out


def findings(summary: LoadSummary) -> list[Finding]:
    """Per informative method, its largest excess over the binding method's loads (one
    finding per method: the quantity of the largest ratio); empty for a comparison."""
    binding = summary.binding_results
    if binding is None:
        return []
    reference = {e.quantity: e for e in binding.load_effects}
    out = []
    for results in summary.results:
        if results.method == binding.method:
            continue
        worst: Finding | None = None
        prescribed = {c.name for c in results.table.columns
                      if c.kind == "factor" and c.checked_against_licensed_text is not None}
        for effect in results.load_effects:
            if prescribed.intersection(effect.factors):
                continue  # the standard's value, not a finding of the method
            ref = reference.get(effect.quantity)
            if ref is None or ref.value == 0:
                continue
            ratio = abs(effect.value) / abs(ref.value)
            if ratio > 1 + 1e-9 and (worst is None or ratio > worst.ratio):
                worst = Finding(method=results.method, quantity=effect.quantity, ratio=ratio,
                                value=effect.value, binding_value=ref.value, unit=effect.unit,
                                case=effect.case)
        if worst is not None:
            out.append(worst)
    return out


def validity_flags(results: MethodResults) -> list[int]:
    """The cases whose drive torque exceeds the drive's limit (the model's motion cannot
    be imposed there)."""
    cases: set[int] = set()
    for verdict in results.verdicts:
        if verdict.kind == "validity":
            cases.update(i for i, s in enumerate(verdict.status) if s == "fail")
    return sorted(cases)


def finding_lines(summary: LoadSummary) -> list[str]:
    """The findings as sentences (for the console and page 1)."""
    names = summary.configuration_names
    drives = [d.name for d in summary.crane.drives]
    lines = []
    for f in findings(summary):
        c = summary.cases.configuration[f.case]
        d = summary.cases.drive[f.case]
        lines.append(
            f"{f.method}: {f.quantity} {f.ratio:.3f} times the binding method's "
            f"({abs(f.value):.4g} against {abs(f.binding_value):.4g} {f.unit}), at "
            f"{names[c]}, {drives[d]}")
    return lines
