"""`Column`: one mapped column of a layout's table, shared by the table readers."""

from __future__ import annotations

from dataclasses import dataclass

from loadcheck.readers.fields import FieldSpec
from loadcheck.readers.layout import ColumnSpec
from loadcheck.units import UnitConversion


@dataclass(frozen=True)
class Column:
    """One mapped column of a table: its layout entry, position, unit and field."""

    spec: ColumnSpec
    index: int
    unit: UnitConversion | None
    fs: FieldSpec | None
