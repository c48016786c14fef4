"""The summary as the report reads it: cases by method, numbering, governing values.

Everything here uses the generic result fields only (factors, governing_factors,
quantities, verdicts …); no method is known by name.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import UTC, datetime

from loadcheck.crane import Configuration, Drive
from loadcheck.results import (
    CaseResult,
    Factor,
    LoadSummary,
    MethodInfo,
    PluginInfo,
    Quantity,
)


@dataclass
class MethodView:
    """One method's results, indexed by configuration and drive."""

    info: MethodInfo
    results: list[CaseResult]
    by_case: dict[tuple[str, str], CaseResult] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.by_case = {(r.configuration, r.drive): r for r in self.results}

    @property
    def id(self) -> str:
        return self.info.id

    @property
    def ok_results(self) -> list[CaseResult]:
        return [r for r in self.results if r.status == "ok"]

    @property
    def errored(self) -> list[CaseResult]:
        return [r for r in self.results if r.status == "error"]

    @property
    def not_applicable(self) -> list[CaseResult]:
        """Cases the method does not apply to (`error` holds the reason)."""
        return [r for r in self.results if r.status == "not_applicable"]

    def governing_names(self) -> list[str]:
        """Every factor key any of this method's results names as governing, in order."""
        return list(dict.fromkeys(n for r in self.ok_results for n in r.governing_factors))

    def worst(self) -> CaseResult | None:
        """The case with the largest governing value (first such case in run order)."""
        best: CaseResult | None = None
        best_value = float("-inf")
        for result in self.ok_results:
            value = governing_value(result)
            if value is not None and value > best_value:
                best, best_value = result, value
        return best

    def value_keys(self) -> list[tuple[str, str]]:
        """(kind, key) of every factor, torque and quantity the results carry, in order:
        governing factors first, then the other factors, torques, quantities."""
        governing = self.governing_names()
        factors = dict.fromkeys(k for r in self.ok_results for k in r.factors)
        quantities = dict.fromkeys(k for r in self.ok_results for k in r.quantities)
        keys: list[tuple[str, str]] = [("factor", k) for k in governing if k in factors]
        keys += [("factor", k) for k in factors if k not in governing]
        for torque in ("slewing_torque_rigid_nm", "slewing_torque_design_nm"):
            if any(getattr(r, torque) is not None for r in self.ok_results):
                keys.append(("torque", torque))
        keys += [("quantity", k) for k in quantities]
        return keys

    def first_value(self, kind: str, key: str) -> Quantity | None:
        """The first result's record of this value (for its unit, description, clause)."""
        for result in self.ok_results:
            value = value_of(result, kind, key)
            if value is not None:
                return value
        return None


def value_of(result: CaseResult, kind: str, key: str) -> Quantity | None:
    """A factor, torque or quantity of one result by kind and key."""
    if kind == "factor":
        return result.factors.get(key)
    if kind == "torque":
        return getattr(result, key)
    return result.quantities.get(key)


def governing_value(result: CaseResult) -> float | None:
    """The largest of a result's governing factors: what the assumed Φ5 must cover."""
    return result.governing_value


def governing_factor(result: CaseResult) -> tuple[str, Factor] | None:
    """The governing factor with the largest magnitude, with its key."""
    pairs = [(n, result.factors[n]) for n in result.governing_factors if n in result.factors]
    return max(pairs, key=lambda p: abs(p[1].value)) if pairs else None


def numbers_of(result: CaseResult) -> tuple:
    """What a result computed, as comparable numbers (its factors by key, design forces,
    torques), for telling whether two methods give identical numbers."""
    torques = tuple(q.value if q is not None else None
                    for q in (result.slewing_torque_rigid_nm, result.slewing_torque_design_nm))
    return (result.status,
            tuple(sorted((k, f.value) for k, f in result.factors.items())),
            tuple(sorted(result.governing_factors)),
            tuple((f.item, f.kind, f.design_n) for f in result.forces),
            torques)


@dataclass
class MethodGroup:
    """Methods that gave identical numbers in every case: they share one section."""

    methods: list[MethodView]
    style_index: int

    @property
    def first(self) -> MethodView:
        return self.methods[0]

    @property
    def label(self) -> str:
        """'a:1' or 'a:1 = b:2'."""
        return " = ".join(m.id for m in self.methods)

    @property
    def ids(self) -> list[str]:
        return [m.id for m in self.methods]


def failed_checks(result: CaseResult) -> list[str]:
    """The checks of a result's verdicts that failed."""
    return [v.check for v in result.verdicts if v.status == "fail"]


class ReportView:
    """The summary with numbering (C1 …, D1 …) and the results of each method."""

    def __init__(self, summary: LoadSummary, created: datetime):
        self.summary = summary
        self.created = created
        self.crane = summary.crane
        self.configurations: list[Configuration] = list(summary.crane.configurations)
        self.drives: list[Drive] = list(summary.crane.drives)
        self.config_code = {c.name: f"C{i}" for i, c in enumerate(self.configurations, 1)}
        self.drive_code = {d.name: f"D{i}" for i, d in enumerate(self.drives, 1)}
        self.drive_by_name = {d.name: d for d in self.drives}
        self.configurations_by_name = {c.name: c for c in self.configurations}
        self.methods = [MethodView(m, summary.for_method(m.id)) for m in summary.methods]
        self.groups = _group_identical(self.methods)
        self.group_of = {m.id: g for g in self.groups for m in g.methods}

    @property
    def proof_method_id(self) -> str | None:
        """design.proof_method as the user gave it."""
        return self.crane.design.proof_method

    @property
    def binding(self) -> MethodView | None:
        """The binding method's results, None when none is named or it did not run."""
        name = self.proof_method_id
        return self.method(name) if name is not None else None

    @property
    def phi5_assumed(self) -> float:
        return self.crane.design.phi5_assumed

    @property
    def case_count(self) -> int:
        return len(self.configurations) * len(self.drives)

    def margin(self, required: float | None) -> float | None:
        """assumed Φ5 / required − 1, as the engine's verdicts define it."""
        if required is None or required <= 0:
            return None
        return self.phi5_assumed / required - 1

    def case_code(self, result: CaseResult) -> str:
        """'C3/D5' for a result."""
        return f"{self.config_code.get(result.configuration, '?')}/" \
               f"{self.drive_code.get(result.drive, '?')}"

    def method(self, method_id: str) -> MethodView | None:
        return next((m for m in self.methods if m.id == method_id), None)

    def plugin(self, name: str) -> PluginInfo | None:
        return next((p for p in self.summary.provenance.plugins if p.name == name), None)

    def plugin_label(self, info: MethodInfo) -> str:
        """'rigid_body (loadcheck 0.1.0)' for the plugin that registered a method."""
        plugin = self.plugin(info.plugin)
        if plugin is not None and plugin.distribution:
            return f"{info.plugin} ({plugin.distribution} {plugin.version or '?'})"
        if info.plugin_version:
            return f"{info.plugin} ({info.plugin_version})"
        return f"{info.plugin} (not from an installed distribution)"

    def anchor(self, *parts: object) -> str:
        """A bookmark key for a place in the document."""
        return "lc-" + "-".join(str(p) for p in parts)


def _group_identical(methods: list[MethodView]) -> list[MethodGroup]:
    """Methods in run order, those with identical numbers in every case together; each
    group gets the next line style."""
    groups: list[MethodGroup] = []
    keys: list[tuple] = []
    for method in methods:
        key = tuple((r.configuration, r.drive, numbers_of(r)) for r in method.results)
        for group, existing in zip(groups, keys, strict=True):
            if existing == key and method.results:
                group.methods.append(method)
                break
        else:
            groups.append(MethodGroup([method], len(groups)))
            keys.append(key)
    return groups


def created_time(summary: LoadSummary, source_date_epoch: str | None) -> datetime:
    """The report's date: ``SOURCE_DATE_EPOCH`` when set, else the summary's creation."""
    if source_date_epoch and source_date_epoch.strip().isdigit():
        return datetime.fromtimestamp(int(source_date_epoch.strip()), tz=UTC)
    created = summary.provenance.created
    return created if created.tzinfo else created.replace(tzinfo=UTC)


def distinct(values: Iterable[float]) -> list[float]:
    """Values in first-seen order, without repeats."""
    return list(dict.fromkeys(values))
