"""Workbook layouts: a declarative file that says where each crane field sits in a workbook.

A layout is a TOML file. It maps every field of `CraneDefinition` either to a single
cell (``[[cells]]``: sheet, cell, the label cell that carries the unit) or to a column of
a table (``[[tables]]``: an Excel Table by name, or a header row on a sheet, and for each
column the header text and the unit). The loadcheck template is itself described by
such a file (``templates/loadcheck-template-v1.layout.toml``), so a manufacturer's own
workbook is read by writing a layout file, without code:
``loadcheck run sheet.xlsx --layout acme.layout.toml``.

Units: a header or label that ends in a unit in brackets (``Mass [t]``, ``Speed (rpm)``)
gives the unit of its values; otherwise the layout's ``unit`` is used. Either way the
unit is checked against the field's quantity and converted by `loadcheck.units`.

A table says where it ends (its Excel Table, ``end_row``, ``end_marker``, else the used
range) and which rows it skips (``skip_blank_rows``, ``skip_headings``, ``skip_rows``);
whatever it leaves open, the reader refuses rather than guesses. Every key is described
in ``docs/workbook-layouts.md``.
"""

from __future__ import annotations

import hashlib
import re
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, StringConstraints, ValidationError

from loadcheck.errors import InputError, Problem
from loadcheck.readers.fields import (
    DERIVED_FIELDS,
    FieldSpec,
    UnknownFieldError,
    field_spec,
    is_number_list,
    leaf_paths,
    row_model,
)
from loadcheck.standards_data import read_regular_file
from loadcheck.units import RATIO, UnitError, conversion
from loadcheck.validation import json_path, problems_from

BUILTIN_LAYOUT = "loadcheck-template-v1.layout.toml"
"""The layout of the workbook that ``loadcheck template`` writes (package data)."""

LAYOUT_FORMAT = "loadcheck workbook layout"

CellRef = Annotated[str, StringConstraints(pattern=r"^[A-Z]{1,3}[1-9][0-9]{0,6}$")]
ColumnRef = Annotated[str, StringConstraints(pattern=r"^[A-Z]{1,3}$")]
SheetName = Annotated[str, StringConstraints(min_length=1, max_length=31)]
TableName = Annotated[str, StringConstraints(pattern=r"^[A-Za-z_\\][A-Za-z0-9_.]{0,254}$")]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class VersionSpec(_Spec):
    """The cell that holds the template version, and the versions this layout reads."""

    sheet: SheetName
    cell: CellRef
    label_cell: CellRef | None = None
    label: str = "Template version"
    value: str = Field(description="The version `loadcheck template` writes.")
    accepted: list[str] = Field(min_length=1)


class CellSpec(_Spec):
    """One field in one cell."""

    field: str = Field(description="Dotted path in the crane definition: 'crane.model'.")
    sheet: SheetName
    cell: CellRef
    label_cell: CellRef | None = Field(
        None, description="Cell with the label; a unit in brackets at its end is used."
    )
    label: str | list[str] | None = Field(
        None, description="Label text (or accepted spellings) the label cell must hold, "
        "without its unit; checked whenever 'label_cell' is given, so that a row inserted "
        "or deleted above is found instead of every value below being read from the wrong "
        "cell. The template writes the first spelling."
    )
    unit: str | None = Field(None, description="Unit when the label states none.")
    unit_in_header: bool = Field(
        True, description="Read a unit in brackets at the end of the label; false: always "
        "use 'unit' (for labels whose unit pint does not know, such as 'U/min')."
    )
    values: dict[str, str] = Field(
        default_factory=dict,
        description="Workbook texts and the model values they stand for: "
        "{ Obendreher = 'top_slewing' }.",
    )
    note: str = ""

    @property
    def labels(self) -> tuple[str, ...]:
        if self.label is None:
            return ()
        return (self.label,) if isinstance(self.label, str) else tuple(self.label)


class ColumnSpec(_Spec):
    """One column of a table: which field, found by its header text or column letter."""

    field: str = Field(
        description="Field of one row ('mass_kg'); 'value' for a list of numbers; "
        "'method', 'option', 'value' for method options."
    )
    header: str | list[str] = Field(
        description="Header text without the unit (or several accepted spellings)."
    )
    column: ColumnRef | None = Field(
        None, description="Fixed column letter; otherwise the header is looked up."
    )
    unit: str | None = Field(None, description="Unit when the header states none.")
    unit_in_header: bool = Field(
        True, description="Read a unit in brackets at the end of the header; false: "
        "always use 'unit'."
    )
    values: dict[str, str] = Field(
        default_factory=dict,
        description="Workbook texts and the model values they stand for.",
    )
    optional: bool = Field(False, description="The column may be left out of the table.")
    note: str = ""
    width: float | None = Field(None, gt=0, le=255)

    @property
    def headers(self) -> tuple[str, ...]:
        return (self.header,) if isinstance(self.header, str) else tuple(self.header)


class TableSpec(_Spec):
    """A list field as rows of a table."""

    field: str = Field(description="Dotted path of the list: 'masses.items', 'drives'.")
    shape: Literal["rows", "values", "options", "grouped"] = Field(
        "rows",
        description="'rows': one object per row; 'values': a list of numbers in one "
        "column; 'options': method options as method / option / value rows; 'grouped': "
        "a list inside the rows of another table (the structure modes of each "
        "configuration), each row naming its row there in the column 'key' and its "
        "place in the list in the column 'number' (1, 2, …).",
    )
    key: str | None = Field(
        None, description="For shape 'grouped': the field of the other table's rows that "
        "a row names its row by ('name' of a configuration, 'radius_m' of a structure "
        "row); the table has a column with this field."
    )
    sheet: SheetName
    table: TableName | None = Field(
        None, description="Name of the Excel Table; without it, the header row is read."
    )
    header_cell: CellRef = Field(
        description="Top-left header cell: where the template puts the table, and the "
        "header row that is read when there is no Excel Table."
    )
    title: str = ""
    columns: list[ColumnSpec] = Field(min_length=1)
    direction: Literal["down", "across"] = Field(
        "down",
        description="'down': headers in a row, one entry per row below; 'across': headers "
        "in a column, one entry per column to the right (a list laid out in a row).",
    )
    header_rows: Literal[1, 2] = Field(
        1, description="2: the unit of each column is in the row below its header "
        "(name above unit; for 'across', in the column to the right of the header)."
    )
    end_row: Annotated[int, Field(ge=1, le=1_048_576)] | None = Field(
        None, description="Last row of the table (direction 'down', no Excel Table)."
    )
    end_column: ColumnRef | None = Field(
        None, description="Last column of the table (direction 'across')."
    )
    end_marker: list[Annotated[str, StringConstraints(min_length=1)]] = Field(
        default_factory=list,
        description="Texts that end the table where a cell of its columns holds one (case "
        "and a trailing colon do not count), e.g. ['Summe', 'Total']. The marker row is "
        "not read; for the mass items its mass and centre of gravity are checked against "
        "the rows read.",
    )
    skip_blank_rows: bool = Field(
        False, description="Blank rows inside the table are skipped; without it, a blank "
        "row with values below it (before the table's end) is an error.",
    )
    skip_headings: list[str] = Field(
        default_factory=list,
        description="Regular expressions for block headings: a row whose only filled cell "
        "matches one is skipped (a heading row with other values is an error).",
    )
    skip_rows: list[str] = Field(
        default_factory=list,
        description="Regular expressions: a row whose first filled cell matches one is "
        "skipped whatever else it holds (e.g. subtotals: '^Zwischensumme').",
    )
    check_totals: bool = Field(
        True, description="For the mass items: compare the end-marker row's mass and "
        "centre of gravity with the rows read."
    )
    optional: bool = Field(
        False,
        description="The named Excel Table may be missing from the workbook (a workbook "
        "made before the table was added to the template); its field then keeps the "
        "model's default. Only for a field that is not required.",
    )


class SheetSpec(_Spec):
    """A sheet of the template: its title and notes (for the template writer)."""

    name: SheetName
    title: str
    notes: list[str] = Field(default_factory=list)


class LayoutSpec(_Spec):
    """A whole layout file."""

    format: Literal["loadcheck workbook layout"]
    format_version: Literal[1]
    id: Annotated[str, StringConstraints(min_length=1, max_length=100)]
    title: str
    description: str = ""
    units_in_headers: Literal["required", "optional"] = Field(
        "optional",
        description="'required': every label or header of a number must end in its unit "
        "([t]); 'optional': without one, the layout's 'unit' is used.",
    )
    numbers_stored_as_text: bool = Field(
        False, description="Read a number stored as text ('12.5' in a cell formatted as "
        "Text) as the number; otherwise it is an error."
    )
    decimal_comma: bool = Field(
        False, description="Read a text with a decimal comma ('12,5', '1.234,5') as the "
        "number; a text with a decimal point only is then refused as ambiguous."
    )
    template_version: VersionSpec | None = None
    instructions: list[str] = Field(default_factory=list)
    sheets: list[SheetSpec] = Field(default_factory=list)
    cells: list[CellSpec] = Field(default_factory=list)
    tables: list[TableSpec] = Field(default_factory=list)


@dataclass(frozen=True)
class Layout:
    """A checked layout, with where it came from."""

    spec: LayoutSpec
    source: str
    """File name, or ``built-in`` for the template's own layout."""
    sha256: str

    @property
    def id(self) -> str:
        return self.spec.id

    def sheet_names(self) -> list[str]:
        """Every sheet the layout reads from, in the order the layout names them."""
        names = [s.name for s in self.spec.sheets]
        version = self.spec.template_version
        for sheet in (
            *([version.sheet] if version else []),
            *(c.sheet for c in self.spec.cells),
            *(t.sheet for t in self.spec.tables),
        ):
            if sheet not in names:
                names.append(sheet)
        return names


    def sheet_names_for_writer(self) -> list[str]:
        """The sheets in template order: the template-version sheet first."""
        names = self.sheet_names()
        version = self.spec.template_version
        if version is not None:
            names.remove(version.sheet)
            names.insert(0, version.sheet)
        return names


OPTION_COLUMNS = ("method", "option", "value")
NUMBER_COLUMN = "number"
"""The column of a 'grouped' table that gives a row's place in its list (1, 2, …)."""


def _check(spec: LayoutSpec) -> list[Problem]:
    """Checks a schema cannot express: real field paths, fitting units, no duplicates."""
    problems: list[Problem] = []
    seen: dict[str, str] = {}

    def claim(path: str, where: str) -> None:
        if path in seen:
            problems.append(Problem(where, f"field {path!r} is already mapped at {seen[path]}"))
        else:
            seen[path] = where

    def check_unit(unit: str | None, path: tuple[str, ...], where: str) -> None:
        spec_ = field_spec(path)
        if unit is not None and spec_.quantity is None:
            problems.append(Problem(where, f"{'.'.join(path)!r} is not a number; it has no unit"))
        elif unit is not None and spec_.quantity is not None:
            try:
                conversion(unit, spec_.quantity)
            except UnitError as exc:
                problems.append(Problem(where, str(exc)))

    def check_values(values: dict[str, str], path: tuple[str, ...], where: str) -> None:
        spec_ = field_spec(path)
        if values and spec_.value != "choice":
            problems.append(Problem(where, f"{'.'.join(path)!r} is not a choice; "
                                    "'values' is for fields with a fixed list of values"))
            return
        for text, value in values.items():
            if value not in spec_.choices:
                problems.append(Problem(f"{where}.{text}", f"{value!r} is not one of "
                                        f"{', '.join(map(repr, spec_.choices))}"))

    for i, cell in enumerate(spec.cells):
        where = f"cells[{i}]"
        path = tuple(cell.field.split("."))
        try:
            fs = field_spec(path)
        except UnknownFieldError as exc:
            problems.append(Problem(f"{where}.field", str(exc)))
            continue
        if row_model(path) is not None or is_number_list(path) or fs.value == "any":
            problems.append(Problem(f"{where}.field", f"{cell.field!r} is a list or a "
                                    "mapping: map it in [[tables]]"))
            continue
        claim(cell.field, where)
        check_unit(cell.unit, path, f"{where}.unit")
        check_values(cell.values, path, f"{where}.values")
        if (fs.quantity is not None and fs.quantity is not RATIO and cell.unit is None
                and (cell.label_cell is None or not cell.unit_in_header)):
            problems.append(Problem(where, f"{cell.field!r} is a {fs.quantity.name}: give "
                                    "'unit', or a 'label_cell' whose text ends in [unit]"))

    for i, table in enumerate(spec.tables):
        where = f"tables[{i}]"
        path = tuple(table.field.split("."))
        try:
            field_spec(path)
        except UnknownFieldError as exc:
            problems.append(Problem(f"{where}.field", str(exc)))
            continue
        claim(table.field, where)
        problems.extend(_check_table_rules(table, where))
        if table.key is not None and table.shape != "grouped":
            problems.append(Problem(f"{where}.key", "'key' is for shape 'grouped'"))
        names = [c.field for c in table.columns]
        for name in {n for n in names if names.count(n) > 1}:
            problems.append(Problem(f"{where}.columns", f"field {name!r} has two columns"))
        if table.shape == "rows":
            model = row_model(path)
            if model is None:
                problems.append(Problem(f"{where}.field", f"{table.field!r} is not a list of "
                                        "rows; use shape 'values' or map it in [[cells]]"))
                continue
            for j, column in enumerate(table.columns):
                if (*path, column.field) in DERIVED_FIELDS:
                    target = DERIVED_FIELDS[(*path, column.field)]
                    if target in names:
                        problems.append(Problem(
                            f"{where}.columns[{j}].field",
                            f"give either {column.field!r} or {target!r}, not both"))
                    names = [target if n == column.field else n for n in names]
                    check_unit(column.unit, (*path, column.field),
                               f"{where}.columns[{j}].unit")
                    continue
                if column.field not in model.model_fields:
                    problems.append(Problem(
                        f"{where}.columns[{j}].field",
                        f"a row of {table.field!r} has no field {column.field!r} "
                        f"(fields: {', '.join(model.model_fields)})"))
                    continue
                check_unit(column.unit, (*path, column.field), f"{where}.columns[{j}].unit")
                quantity = field_spec((*path, column.field)).quantity
                if (not column.unit_in_header and column.unit is None and quantity
                        is not None and quantity is not RATIO):
                    problems.append(Problem(f"{where}.columns[{j}]", "unit_in_header = false "
                                            "needs a 'unit'"))
                check_values(column.values, (*path, column.field),
                             f"{where}.columns[{j}].values")
            for name, info in model.model_fields.items():
                if info.is_required() and name not in names:
                    problems.append(Problem(f"{where}.columns",
                                            f"no column for the required field {name!r}"))
                required_column = next((c for c in table.columns if c.field == name), None)
                if info.is_required() and required_column is not None and \
                        required_column.optional:
                    problems.append(Problem(f"{where}.columns",
                                            f"the column of required field {name!r} cannot "
                                            "be optional"))
        elif table.shape == "values":
            if not is_number_list(path):
                problems.append(Problem(f"{where}.field",
                                        f"{table.field!r} is not a list of numbers"))
            elif names != ["value"]:
                problems.append(Problem(f"{where}.columns", "shape 'values' takes exactly one "
                                        "column, with field 'value'"))
            else:
                check_unit(table.columns[0].unit, path, f"{where}.columns[0].unit")
        elif table.shape == "grouped":
            grouped_problems = _check_grouped(table, path, where, spec.tables[:i])
            problems.extend(grouped_problems)
            if not grouped_problems:
                for j, column in enumerate(table.columns):
                    if column.field != NUMBER_COLUMN:
                        owner = path[:-1] if column.field == table.key else path
                        check_unit(column.unit, (*owner, column.field),
                                   f"{where}.columns[{j}].unit")
        else:
            if path != ("method_options",):
                problems.append(Problem(f"{where}.shape",
                                        "shape 'options' is for the field 'method_options'"))
            elif sorted(names) != sorted(OPTION_COLUMNS):
                problems.append(Problem(f"{where}.columns", "shape 'options' takes the "
                                        "columns 'method', 'option' and 'value'"))
    for unit in _required_units():
        if ".".join(unit) not in seen:
            problems.append(Problem("(top level)", f"the required field {'.'.join(unit)!r} "
                                    "is mapped to no cell or table"))
    return problems


def _check_grouped(table: TableSpec, path: tuple[str, ...], where: str,
                   before: Sequence[TableSpec]) -> list[Problem]:
    """A 'grouped' table: a list of rows inside the rows of a table read before it, a
    key column naming the row, a number column, and a column for every required field."""
    problems: list[Problem] = []
    model, parent_model = row_model(path), row_model(path[:-1]) if len(path) > 1 else None
    if model is None or parent_model is None:
        return [Problem(f"{where}.field", f"{table.field!r} is not a list inside the rows "
                        "of another list; shape 'grouped' is for such a field "
                        "(configurations.structure_modes, working_range.structure.modes)")]
    parent = ".".join(path[:-1])
    if table.direction != "down":
        problems.append(Problem(f"{where}.direction", "a 'grouped' table is read down"))
    if not any(t.field == parent and t.shape == "rows" for t in before):
        problems.append(Problem(f"{where}.field", f"the rows of {parent!r} must be mapped "
                                "as a table (shape 'rows') before this one"))
    if table.key is None or table.key not in parent_model.model_fields:
        problems.append(Problem(f"{where}.key", f"give 'key': the field of a row of "
                                f"{parent!r} that names it (fields: "
                                f"{', '.join(parent_model.model_fields)})"))
    names = [c.field for c in table.columns]
    for required in (table.key, NUMBER_COLUMN):
        if required is not None and required not in names:
            problems.append(Problem(f"{where}.columns", f"no column with field {required!r}"))
    for j, column in enumerate(table.columns):
        if column.field in (table.key, NUMBER_COLUMN):
            if column.optional:
                problems.append(Problem(f"{where}.columns[{j}]", f"the column "
                                        f"{column.field!r} cannot be optional"))
        elif column.field not in model.model_fields:
            problems.append(Problem(f"{where}.columns[{j}].field", f"a row of "
                                    f"{table.field!r} has no field {column.field!r} (fields: "
                                    f"{', '.join(model.model_fields)})"))
    for name, info in model.model_fields.items():
        if info.is_required() and name not in names:
            problems.append(Problem(f"{where}.columns",
                                    f"no column for the required field {name!r}"))
    return problems


def _check_table_rules(table: TableSpec, where: str) -> list[Problem]:
    """End, skip and direction rules that contradict each other or cannot be compiled."""
    problems: list[Problem] = []
    if table.table is not None:
        for key in ("end_row", "end_column"):
            if getattr(table, key) is not None:
                problems.append(Problem(f"{where}.{key}", "an Excel Table ends at its own "
                                        "range; remove 'table' or this key"))
        if table.direction == "across":
            problems.append(Problem(f"{where}.direction", "an Excel Table lists its entries "
                                    "down; 'across' is for a plain range"))
    if table.direction == "down" and table.end_column is not None:
        problems.append(Problem(f"{where}.end_column", "'end_column' is for direction "
                                "'across'; a table read down ends at 'end_row'"))
    if table.direction == "across":
        if table.end_row is not None:
            problems.append(Problem(f"{where}.end_row", "'end_row' is for direction 'down'; "
                                    "a table read across ends at 'end_column'"))
        for j, column in enumerate(table.columns):
            if column.column is not None:
                problems.append(Problem(f"{where}.columns[{j}].column", "a table read across "
                                        "finds its fields by their header text"))
    for key in ("skip_headings", "skip_rows"):
        for j, pattern in enumerate(getattr(table, key)):
            try:
                re.compile(pattern)
            except re.error as exc:
                problems.append(Problem(f"{where}.{key}[{j}]",
                                        f"not a regular expression: {exc}"))
    return problems


def _required_units() -> list[tuple[str, ...]]:
    """Fields a layout must map: required scalars and required lists, outside any list."""
    out: list[tuple[str, ...]] = []
    for leaf in leaf_paths():
        unit = leaf
        for end in range(1, len(leaf) + 1):
            prefix = leaf[:end]
            if row_model(prefix) is not None or is_number_list(prefix):
                unit = prefix
                break
        if all(field_spec(unit[:end]).required for end in range(1, len(unit) + 1)) \
                and unit not in out:
            out.append(unit)
    return out


def parse_layout(raw: bytes, source: str) -> Layout:
    """Parse and check a layout file's bytes; every problem with its TOML key.

    :raises InputError: naming the layout file.
    """
    try:
        data = tomllib.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise InputError(source, [Problem("", "a layout file must be UTF-8 text")]) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, [Problem("", f"not valid TOML: {exc}")]) from None
    try:
        spec = LayoutSpec.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, [
            Problem(json_path(loc) or "(top level)", message)
            for loc, message in problems_from(exc, LayoutSpec)
        ]) from None
    problems = _check(spec)
    if problems:
        raise InputError(source, problems)
    return Layout(spec=spec, source=source, sha256=hashlib.sha256(raw).hexdigest())


MAX_LAYOUT_FILE_BYTES = 1_000_000
"""Largest layout file read (the template's own is about 20 kB)."""


def load_layout(path: Path) -> Layout:
    """Read a layout file (``--layout PATH``) as the edition files are read: a regular
    file of at most `MAX_LAYOUT_FILE_BYTES`, opened without blocking (a FIFO or a device
    such as ``/dev/zero`` is refused, never waited on or read without end)."""
    try:
        raw = read_regular_file(Path(path), MAX_LAYOUT_FILE_BYTES)
    except OSError as exc:
        raise InputError(str(path), [Problem("", f"layout file cannot be read: "
                                                 f"{exc.strerror or exc}")]) from None
    return parse_layout(raw, str(path))


def builtin_layout_bytes() -> bytes:
    """The bytes of the template's own layout file."""
    return resources.files("loadcheck.templates").joinpath(BUILTIN_LAYOUT).read_bytes()


def builtin_layout() -> Layout:
    """The layout of the loadcheck template."""
    return parse_layout(builtin_layout_bytes(), "built-in")


_NON_WORD = re.compile(r"\s+")


def normalise_header(text: str) -> str:
    """Header text for matching: case and runs of spaces do not count."""
    return _NON_WORD.sub(" ", text.strip()).casefold()


def split_path(dotted: str) -> tuple[str, ...]:
    return tuple(dotted.split("."))


def column_field(spec: TableSpec, column: ColumnSpec) -> FieldSpec | None:
    """The crane field a table's column reads and writes: a row's field ('rows' and
    'grouped' tables), the list itself ('values'), the group key's field; None for a
    grouped table's number column (a row's place in its list, no field of its own)."""
    path = split_path(spec.field)
    if spec.shape == "rows":
        return field_spec((*path, column.field))
    if spec.shape == "values":
        return field_spec(path)
    if spec.shape == "grouped":
        if column.field == spec.key:
            return field_spec((*path[:-1], column.field))
        if column.field == NUMBER_COLUMN:
            return None
        return field_spec((*path, column.field))
    return None


def describe_headers(headers: Sequence[str]) -> str:
    return " / ".join(repr(h) for h in headers)


def value_aliases(values: dict[str, str]) -> dict[str, str]:
    """A layout's ``values`` mapping, its workbook texts normalised for matching."""
    return {normalise_header(text): value for text, value in values.items()}
