"""The result model: `LoadSummary`, one `CaseResult` per configuration × drive × method.

Every computed number carries where it comes from: the `source_document` (a standard
edition or the paper) and the clause or equation label. The report renders any method
from these generic fields alone, so it never needs to know a method by name.
"""

from __future__ import annotations

from datetime import datetime
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from loadcheck.crane import CraneDefinition


class _Record(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Quantity(_Record):
    """A computed or chosen value with its unit and its source."""

    value: float
    unit: str = Field(description="SI unit, '1' for a dimensionless number.")
    description: str
    source_document: str = Field(description="Standard edition or paper the value rests on.")
    clause: str | None = Field(None, description="Clause, equation or table label.")


class Factor(Quantity):
    """A dynamic factor (Φ5, Φ5,s, Φ5,p, ψ …), dimensionless."""

    unit: str = "1"
    checked_against_licensed_text: bool | None = Field(
        None,
        description=(
            "For values taken from a standard: whether they were checked against its "
            "licensed text. None for values computed by a model."
        ),
    )


class Force(_Record):
    """A horizontal force on one mass item or the hoist load, rigid-body and factored."""

    item: str = Field(description="Mass item name, or 'hoist load'.")
    kind: Literal["inertia", "centrifugal"]
    rigid_body_n: float = Field(description="Rigid-body force, N (signed: + in slewing sense).")
    factor_name: str = Field(description="Key of the factor in `factors` applied to it.")
    factor: float
    design_n: float = Field(description="factor × rigid_body_n, N.")
    clause: str | None = None


class Table(_Record):
    """A small table a method wants in the report (e.g. factors over the t_B sweep)."""

    title: str
    columns: list[str]
    units: list[str]
    rows: list[list[float]]
    plot_columns: list[str] = Field(
        default_factory=list,
        description="Columns the report also plots against the first column.",
    )


class Series(_Record):
    """One line of a figure."""

    label: str
    x: list[float]
    y: list[float]


class Marker(_Record):
    """A vertical line in a figure at `x` (e.g. t_max)."""

    label: str
    x: float


class Span(_Record):
    """A shaded band in a figure from `x_start` to `x_end` (e.g. the acceleration phase)."""

    label: str
    x_start: float
    x_end: float


class Figure(_Record):
    """Data of a plot a method wants in the report; the report draws it as vector graphics."""

    title: str
    x_label: str
    x_unit: str
    y_label: str
    y_unit: str
    series: list[Series]
    markers: list[Marker] = Field(default_factory=list)
    spans: list[Span] = Field(default_factory=list)
    caption: str = ""


class Verdict(_Record):
    """A check of a design assumption or an applicability limit."""

    check: str = Field(description="Short name of the check, e.g. 'phi5_assumed ≥ phi5_load'.")
    status: Literal["pass", "fail", "not_applicable"]
    message: str
    margin: float | None = Field(
        None, description="Relative margin (assumed / required − 1); negative when failed."
    )


class CaseResult(_Record):
    """What one method gives for one configuration × drive."""

    configuration: str
    drive: str
    method: str = Field(description="Method id, e.g. 'iso8686-3:2018'.")
    status: Literal["ok", "error"] = "ok"
    error: str | None = Field(None, description="Why the method failed on this case.")
    factors: dict[str, Factor] = Field(default_factory=dict)
    governing_factors: list[str] = Field(
        default_factory=list,
        description="Keys of `factors` that the assumed Φ5 is checked against.",
    )
    forces: list[Force] = Field(default_factory=list)
    slewing_torque_rigid_nm: Quantity | None = None
    slewing_torque_design_nm: Quantity | None = None
    quantities: dict[str, Quantity] = Field(
        default_factory=dict, description="Intermediate quantities, keyed by name."
    )
    tables: list[Table] = Field(default_factory=list)
    clauses: list[str] = Field(default_factory=list, description="Clauses the method applied.")
    verdicts: list[Verdict] = Field(default_factory=list)
    warnings: list[str] = Field(default_factory=list)

    @property
    def governing_value(self) -> float | None:
        """The largest magnitude of the governing factors: what the assumed Φ5 must cover.

        A negative factor (a force reversed against the rigid-body direction, e.g. the
        vibration model's Φ5,p when the load pulls against the structure) counts by its
        magnitude.

        The report's governing case of a method is the case with the largest such value;
        a method's own figures use the same rule, so both name one worst case.
        """
        values = [abs(self.factors[n].value) for n in self.governing_factors
                  if n in self.factors]
        return max(values) if values else None

    @model_validator(mode="after")
    def _governing_factors_exist(self) -> CaseResult:
        missing = [n for n in self.governing_factors if n not in self.factors]
        if missing:
            raise ValueError(f"governing_factors {missing} are not among the factors "
                             f"{sorted(self.factors)}")
        return self

    @property
    def failed(self) -> bool:
        """True when the case errored or any verdict failed."""
        return self.status == "error" or any(v.status == "fail" for v in self.verdicts)


class PluginInfo(_Record):
    """A loaded plugin and what it registered."""

    name: str
    distribution: str | None
    version: str | None
    methods: list[str] = Field(default_factory=list)
    readers: list[str] = Field(default_factory=list)


class MethodInfo(_Record):
    """A method as the run used it."""

    id: str
    standard: str
    edition: str
    title: str
    clauses: list[str]
    plugin: str
    plugin_version: str | None
    data_file: str | None = Field(None, description="Data file the method's values came from.")
    data_sha256: str | None = None


class InputInfo(_Record):
    """Which input the run read."""

    file_name: str
    sha256: str
    reader: str
    locations: dict[str, str] = Field(
        default_factory=dict,
        description=(
            "Where each input value came from, keyed by its JSON path in the crane definition "
            "(e.g. 'masses.items[0].mass_kg' → \"'Masses'!C7\")."
        ),
    )


class Provenance(_Record):
    """What produced the summary: software, plugins, input and time."""

    loadcheck_version: str
    python_version: str
    created: datetime
    input: InputInfo
    plugins: list[PluginInfo]
    plugin_errors: list[str] = Field(
        default_factory=list, description="Plugins that failed to load and were skipped."
    )
    run_id: str = Field("", description="Shared by every output file of one run.")


class LoadSummary(_Record):
    """The whole run: the input, the methods, one record per case, and the provenance."""

    provenance: Provenance
    crane: CraneDefinition
    methods: list[MethodInfo]
    results: list[CaseResult]

    @property
    def failed(self) -> bool:
        """True when any case errored or any verdict failed."""
        return any(r.failed for r in self.results)

    def for_method(self, method_id: str) -> list[CaseResult]:
        """The records of one method, in run order."""
        return [r for r in self.results if r.method == method_id]
