"""The result model: a columnar `LoadSummary`, one table of cases per method.

Per method, one column per factor and quantity, each column's unit, description, source
document and clause stored once (`ColumnInfo`); the rigid-body forces and torque, which
every method shares, once for the run. The same content
as one `CaseResult` per case (every value with its unit and source) is built on demand
by `loadcheck.records`, for readers that want records, such as the report.
"""

from __future__ import annotations

from collections.abc import Iterator
from datetime import datetime
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, computed_field, model_validator

from loadcheck.crane import CraneDefinition

if TYPE_CHECKING:
    import pandas

CASE_COLUMNS = ("configuration", "drive", "status")
"""The text columns that open every row of a method's table (then its inputs and results)."""
REASON_COLUMN = "reason"
"""The text column that closes every row: why a case errored or does not apply."""


class _Record(BaseModel):
    # built on first use: a run that writes no JSON never needs the summary's schema
    model_config = ConfigDict(extra="forbid", defer_build=True)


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
    utilisation: float | None = Field(
        None, description="η = demand / capacity; above 1 the check fails.")
    kind: Literal["strength", "validity"] = "strength"



Status = Literal["ok", "error", "not_applicable"]
Role = Literal["structure_inertia", "load_inertia", "load_inertia_simultaneous", "centrifugal"]
"""Which rigid-body forces a factor multiplies: the structure's inertia forces, the hoist
load's inertia force (its own peak), the hoist load's factor at the structure's peak (the
simultaneous combination), or the centrifugal forces of both."""

ROLES: tuple[Role, ...] = ("structure_inertia", "load_inertia", "centrifugal")
"""The roles every method gives a factor for."""
OPTIONAL_ROLES: dict[Role, Role] = {"load_inertia_simultaneous": "load_inertia"}
"""Optional roles and the role whose factor they default to."""


class CaseResult(_Record):
    """One method's results for one configuration × drive, as a record (a view of the
    columnar summary, `LoadSummary.for_method`)."""

    configuration: str
    drive: str
    method: str = Field(description="Method id, e.g. 'iso8686-3:2018'.")
    status: Status = "ok"
    reason: str | None = Field(
        None, description="Why the method failed on this case (status 'error', with the file "
                          "and line that raised) or why it does not apply ('not_applicable').")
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
    def error(self) -> str | None:
        """Why the method failed on this case; None unless the status is 'error' (a
        `NotApplicable`'s reason is `reason`, never an error)."""
        return self.reason if self.status == "error" else None

    @property
    def governing_value(self) -> float | None:
        """The largest magnitude of the governing factors: what the assumed Φ5 must cover.

        A negative factor (a force reversed against the rigid-body direction, e.g. the
        vibration model's Φ5,p when the load pulls against the structure) counts by its
        magnitude. The governing case of a method is the case with the largest value.
        """
        values = [abs(self.factors[n].value) for n in self.governing_factors
                  if n in self.factors]
        return max(values) if values else None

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


class DataVerification(_Record):
    """Who checked a standards data file against the licensed text, when, against what."""

    by: str
    on: str
    against: str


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
    data_verification: DataVerification | None = Field(
        None, description="The data file's record of the check against the licensed text.")
    analysis: list[str] = Field(
        default_factory=list,
        description="The analysis settings the method honours (coast_times, "
                    "coast_time_search, damping_ratio, duration); none: its factors do not "
                    "depend on them.")
    peak_search: dict[str, int] = Field(
        default_factory=dict,
        description=("Peak-search evaluations of this method by solver path: 'numpy' (the "
                     "reference) or 'compiled' (numba); empty for a method that needs none."))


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
    notices: list[str] = Field(
        default_factory=list,
        description="What the reader noticed about the file (hidden sheets read, macros "
                    "present and not run).")


class DistributionInfo(_Record):
    """An installed distribution whose code the run loaded as a plugin."""

    name: str
    version: str | None
    files_sha256: str | None = Field(
        description="SHA-256 over its installed files (each file's path and SHA-256, in path "
                    "order; RECORD entries); None for loadcheck's own outside a "
                    "'--plugins builtin' run (named by its version).")
    files: int = Field(description="How many of its files were hashed.")
    builtin: bool = Field(description="True for loadcheck's own distribution.")


class PluginFileInfo(_Record):
    """A one-file plugin loaded with --plugin-file."""

    name: str
    path: str
    sha256: str


class CodeInfo(_Record):
    """Which code ran besides the Python standard library and loadcheck's dependencies:
    what a certification run must be able to state."""

    selection: str = Field(description="Which plugins were asked for: 'installed' (every "
                                       "entry point), 'builtin', or the names given "
                                       "(--plugins, LOADCHECK_PLUGINS).")
    third_party: bool = Field(description="True when any plugin code outside loadcheck's own "
                                          "distribution was loaded (a distribution or a file).")
    distributions: list[DistributionInfo] = Field(default_factory=list)
    plugin_files: list[PluginFileInfo] = Field(default_factory=list)
    startup_hooks: list[str] = Field(
        default_factory=list,
        description="Code Python runs at start-up that could change any result: .pth files "
                    "with an import line and sitecustomize/usercustomize modules found.")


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
    plugin_warnings: list[str] = Field(
        default_factory=list,
        description="Plugins loaded with a warning (a method written for an older plugin "
                    "contract).")
    code: CodeInfo | None = Field(None, description="Which plugin code was loaded.")
    run_id: str = Field("", description="Shared by every output file of one run.")


# --------------------------------------------------------------------------- columnar

SUMMARY_SCHEMA_VERSION = "2"
"""Version of the LoadSummary JSON (`loadcheck schema --summary`)."""

Number = float | None
"""A cell of a numeric column: None where the case has no value (error, not applicable)."""


class ColumnInfo(_Record):
    """Unit, description, source and clause of one column, stored once."""

    name: str = Field(description="Column name, with its unit in the name (SI).")
    unit: str = Field(description="SI unit, '1' for a dimensionless number.")
    description: str
    source_document: str | None = None
    clause: str | None = None
    kind: Literal["input", "factor", "quantity"] = "quantity"
    role: Role | None = Field(
        None, description="For factors: which rigid-body forces the factor multiplies.")
    checked_against_licensed_text: bool | None = None
    symbol: str | None = Field(
        None, description="How the report prints the value; None: derived from its name.")


class ColumnTable(_Record):
    """Columns of equal length, one row per entry, with their metadata once."""

    columns: list[ColumnInfo]
    values: dict[str, list[Number]]

    def column(self, name: str) -> ColumnInfo:
        for column in self.columns:
            if column.name == name:
                return column
        raise KeyError(name)


class Cases(_Record):
    """The cases of the run: every configuration × drive, configuration-major."""

    configuration: list[int] = Field(description="Index into `LoadSummary.configurations`.")
    drive: list[int] = Field(description="Index into `crane.drives`.")


class RigidBody(_Record):
    """Rigid-body kinetics of every case, the same for every method (ISO 8686-1 model:
    the hoist load fixed at the load radius). Forces signed: + in the slewing sense while
    accelerating (inertia), + away from the slewing axis (centrifugal)."""

    items: list[str] = Field(description="Mass item names, then 'hoist load'.")
    inertia_n: list[list[float]] = Field(
        description="Per case, per item: tangential inertia force m·r·ω̇, N.")
    centrifugal_n: list[list[float]] = Field(
        description="Per case, per item: centrifugal force m·r·ω², N.")
    quantities: ColumnTable = Field(description="Rigid-body torque and kinematics per case.")


class DesignForces(_Record):
    """A method's design forces: rigid-body force × max(|factor|, 1), per case and item
    (a factor below 1 never lowers a force below the rigid-body force)."""

    inertia_n: list[list[Number]]
    centrifugal_n: list[list[Number]]


class VerdictColumn(_Record):
    """One check over every case of a method."""

    check: str = Field(description="e.g. 'phi5_assumed ≥ phi5_structure_checked'.")
    subject: str = Field(description="The factor or quantity column checked.")
    limit: float = Field(description="The capacity: the assumed Φ5, or the drive torque limit "
                                     "in N·m.")
    status: list[Literal["pass", "fail"] | None]
    margin: list[Number] = Field(
        description="Relative margin (limit / value − 1); negative when failed.")
    kind: Literal["strength", "validity"] = Field(
        "strength", description="'strength': a check of the proof (demand against capacity); "
        "'validity': can the drive impose the motion the model assumes (not strength).")
    utilisation: list[Number] = Field(
        default_factory=list,
        description="η = demand / capacity per case (the checked factor / assumed Φ5; the "
                    "torque / its limit); above 1 the check fails.")


class CaseWarning(_Record):
    """A warning and the cases (row indices) it concerns."""

    message: str
    cases: list[int]


class CaseTables(_Record):
    """The tables a method gave for one case (kept for governing cases unless all asked)."""

    case: int
    tables: list[Table]


class EnvelopePoint(_Record):
    """The largest governing value over the rope lengths at one radius (per drive and
    load fraction): the envelope of a working range."""

    drive: str
    load_fraction: float | None
    radius_m: float
    rope_length_m: float = Field(description="The rope length that governs there.")
    case: int
    value: float


class LoadEffect(_Record):
    """The largest factored load of one quantity over every case of a method, and the case
    that produces it: the governing case of that quantity (`loadcheck.load_effects`)."""

    quantity: str = Field(description="e.g. 'jib section 50-75 m, tangential', "
                                      "'slewing torque', 'jib-root lateral moment'.")
    column: str = Field(description="Where the per-case values are: a column of the "
                                    "method's table, or 'design_forces.inertia_n[k]'.")
    unit: str
    value: float = Field(description="Signed value at the governing case; its magnitude is "
                                     "the largest.")
    case: int = Field(description="The governing case (row); of tied cases the first row, "
                                  "the tie named in tied_cases and tie_count.")
    tied_cases: list[int] = Field(description="Rows within 1e-9 (relative) of the largest, "
                                              "the governing one among them; at most 10.")
    tie_count: int = Field(description="How many cases tie (1: none).")
    coast_time_s: float | None = Field(None, description="t_B of the governing case for "
                                                         "this quantity, if the method has one.")
    time_s: float | None = Field(None, description="Time of the peak in that cycle, if known.")
    factors: list[str] = Field(default_factory=list, description="The method's factor "
                               "columns the load is computed with (none: the method's own "
                               "computed quantity, e.g. the slewing-ring torque).")


class FrequencySensitivity(_Record):
    """How one method's governing utilisation of a configuration given by ω1, ω2 moves
    when ω1 and ω2 are each moved by ± the frequency uncertainty (eqs. 5–6 again)."""

    method: str
    configuration: str
    uncertainty: float = Field(description="Relative move of ω1 and ω2, e.g. 0.02.")
    utilisation: float = Field(description="Governing utilisation at the given frequencies: "
                                           "largest governing factor over the drives / "
                                           "assumed Φ5.")
    utilisation_low: float
    utilisation_high: float
    spread: float = Field(description="(high − low) / utilisation.")
    left_out: list[str] = Field(default_factory=list,
                                description="Moves that would cross √(g/l), left out.")


class MethodResults(_Record):
    """One method's results: one row per case of `LoadSummary.cases`."""

    method: str
    roles: dict[Role, str] = Field(description="Factor column per role.")
    governing_factors: list[str]
    table: ColumnTable = Field(description="Factors, the method's quantities, then the "
                                           "core's (design torque, boom-tip deflection).")
    status: list[Status]
    reason: list[str | None] = Field(description="Why a case errored or does not apply.")
    governing_value: list[Number] = Field(
        description="Largest magnitude of the governing factors per case.")
    governing_case: int | None = Field(description=(
        "The governing case by load effect: the row of the largest design slewing torque "
        "(the largest factor's row is that of the largest governing_value)."))
    governing_by_drive: dict[str, int] = Field(
        default_factory=dict, description="Per drive, the row of its governing configuration.")
    envelope: list[EnvelopePoint] = Field(
        default_factory=list,
        description="Per drive, load fraction and radius of the working range: the worst "
                    "rope length (explicit configurations have no place in it).")
    design_forces: DesignForces
    load_effects: list[LoadEffect] = Field(
        default_factory=list,
        description="Per quantity (every item's factored tangential and radial force, the "
                    "hoist load's, the slewing torque, the jib-root and counter-jib-root "
                    "lateral moments, the suspension-point deflection) the largest value "
                    "and its case: governing by load effect.")
    verdicts: list[VerdictColumn]
    warnings: list[CaseWarning]
    tables: list[CaseTables]
    clauses: list[str]


class LoadSummary(_Record):
    """The whole run: the input as read, the methods, and per method a table of cases."""

    summary_schema_version: Literal["2"] = SUMMARY_SCHEMA_VERSION
    provenance: Provenance
    crane: CraneDefinition
    methods: list[MethodInfo]
    configurations: ColumnTable = Field(
        description="Every configuration run (explicit and generated), with its inputs; "
                    "names in `configuration_names`.")
    configuration_names: list[str]
    cases: Cases
    rigid_body: RigidBody
    results: list[MethodResults]
    warnings: list[str] = Field(default_factory=list,
                                description="Plausibility warnings on the input itself.")
    frequency_sensitivity: list[FrequencySensitivity] = Field(
        default_factory=list,
        description="Per method and configuration given by ω1, ω2: the governing "
                    "utilisation's spread under the frequency uncertainty.")

    @property
    def case_count(self) -> int:
        return len(self.cases.configuration)

    @property
    def binding_results(self) -> MethodResults | None:
        """The results of ``design.proof_method``, None for a comparison (or if it did not
        run)."""
        proof = self.crane.design.proof_method
        return next((m for m in self.results if m.method == proof), None)

    @property
    def proof_outcome(self) -> Literal["comparison", "holds", "fails", "invalid"]:
        """The binding verdict: 'comparison' without a binding method; 'fails' when a
        strength check of the binding method fails in any case; 'invalid' when it holds
        but a governing case (`MethodResults.load_effects`) carries a validity flag (the
        drive cannot impose the motion); else 'holds'."""
        binding = self.binding_results
        if binding is None:
            return "comparison"
        strength = [v for v in binding.verdicts if v.kind == "strength"]
        if any(s == "fail" for v in strength for s in v.status):
            return "fails"
        governing = {e.case for e in binding.load_effects}
        if any(v.status[i] == "fail" for v in binding.verdicts if v.kind == "validity"
               for i in governing):
            return "invalid"
        return "holds"

    @computed_field(description=(  # type: ignore[prop-decorator]
        "True when the document can serve as a proof of strength: a binding method "
        "(design.proof_method) ran, none of its normative factor values is unverified "
        "against the licensed text, and no governing case of it carries a validity flag "
        "(the drive cannot impose the motion). Derived; ignored when a summary is read."))
    @property
    def valid_as_proof(self) -> bool:
        binding = self.binding_results
        if binding is None:
            return False
        table = binding.table
        if any(c.kind == "factor" and c.checked_against_licensed_text is False
               and any(v is not None for v in table.values[c.name]) for c in table.columns):
            return False
        governing = {e.case for e in binding.load_effects}
        return not any(v.status[i] == "fail" for v in binding.verdicts
                       if v.kind == "validity" for i in governing)

    @model_validator(mode="before")
    @classmethod
    def _derived_not_read(cls, data: Any) -> Any:
        """`valid_as_proof` is derived from the rest: a summary read back drops it."""
        if isinstance(data, dict) and "valid_as_proof" in data:
            data = {k: v for k, v in data.items() if k != "valid_as_proof"}
        return data

    @property
    def failed(self) -> bool:
        """True when any case errored, or the binding verdict fails or a governing case is
        invalid (`proof_outcome`)."""
        return any(s == "error" for m in self.results for s in m.status) or (
            self.proof_outcome in ("fails", "invalid"))

    def method_results(self, method_id: str) -> MethodResults:
        """The results of one method of the run.

        :raises KeyError: naming the methods the run has, when it has not this one.
        """
        for results in self.results:
            if results.method == method_id:
                return results
        ran = ", ".join(r.method for r in self.results) or "none"
        raise KeyError(f"no results of method {method_id!r} in this summary; it has: {ran}")

    # ---- one method's cases as a table: the CSV's columns ---------------------------------

    def columns(self, method_id: str) -> tuple[list[str], list[str]]:
        """The names and units of a method's table, in the order of its CSV: the case, the
        configuration's inputs, the method's factors and quantities, the rigid-body
        kinematics, the reason."""
        results = self.method_results(method_id)
        names, units = list(CASE_COLUMNS), [""] * len(CASE_COLUMNS)
        for table in (self.configurations, results.table, self.rigid_body.quantities):
            for column in table.columns:
                names.append(column.name)
                units.append(column.unit)
        return [*names, REASON_COLUMN], [*units, ""]

    def column_values(self, method_id: str) -> list[list[object]]:
        """A method's table column by column in the order of `columns`: str for text,
        float for numbers, None where empty (the rigid-body values of a case that did not
        run). The values `rows` gives, without building a row per case."""
        results = self.method_results(method_id)
        rigid = self.rigid_body.quantities
        configuration, drive = self.cases.configuration, self.cases.drive
        drives = [d.name for d in self.crane.drives]
        names = self.configuration_names
        out: list[list[object]] = [[names[c] for c in configuration],
                                   [drives[d] for d in drive], list(results.status)]
        for column in self.configurations.columns:
            values = self.configurations.values[column.name]
            out.append([values[c] for c in configuration])
        out += [list(results.table.values[c.name]) for c in results.table.columns]
        ok = [s == "ok" for s in results.status]
        every = all(ok)
        for column in rigid.columns:
            values = rigid.values[column.name]
            out.append(list(values) if every else
                       [v if k else None for v, k in zip(values, ok, strict=True)])
        out.append(list(results.reason))
        return out

    def rows(self, method_id: str) -> Iterator[list[object]]:
        """A method's rows in the order of `columns` (`column_values` row by row)."""
        for row in zip(*self.column_values(method_id), strict=True):
            yield list(row)

    def table(self, method_id: str) -> dict[str, np.ndarray[Any, Any]]:
        """A method's cases as columns, one numpy array per CSV column in the CSV's order:
        numbers as float64 (NaN where the CSV cell is empty), text as plain ``str`` objects
        ("" where empty). The numbers are those the CSV holds, bit for bit."""
        names, _ = self.columns(method_id)
        text = {*CASE_COLUMNS, REASON_COLUMN}
        out: dict[str, np.ndarray[Any, Any]] = {}
        for name, values in zip(names, self.column_values(method_id), strict=True):
            if name in text:
                out[name] = np.array(["" if v is None else str(v) for v in values],
                                     dtype=object)
            else:
                out[name] = np.array([np.nan if v is None else v for v in values],
                                     dtype=np.float64)
        return out

    def to_pandas(self, method_id: str) -> pandas.DataFrame:
        """`table` as a pandas DataFrame (pandas is an optional extra:
        ``pip install "loadcheck[pandas]"``)."""
        try:
            import pandas
        except ImportError:
            raise ImportError("LoadSummary.to_pandas needs pandas: pip install "
                              '"loadcheck[pandas]" (or use LoadSummary.table)') from None
        return pandas.DataFrame(self.table(method_id))

