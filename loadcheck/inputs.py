"""Choosing the reader for an input file and reading it."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from loadcheck.descriptors import LoadedInput
from loadcheck.errors import InputError, Problem
from loadcheck.plugin_manager import PluginRegistry, RegisteredReader

FORMAT_HINTS: dict[str, str] = {
    ".xls": "an Excel 97–2003 workbook is an older binary format: open it in Excel and save "
            "it as 'Excel Workbook (*.xlsx)'",
    ".xlsb": "an Excel binary workbook: open it in Excel and save it as 'Excel Workbook "
             "(*.xlsx)'",
    ".ods": "an OpenDocument spreadsheet: save it as 'Excel Workbook (*.xlsx)'",
    ".csv": "a CSV file holds one sheet without units or tables: write the loadcheck "
            "template with `loadcheck template crane.xlsx` and paste the values into it",
}
"""What to do with common files that no reader takes."""


def find_reader(
    path: Path, registry: PluginRegistry, options: Mapping[str, Any] | None = None
) -> RegisteredReader:
    """The registered reader for this file, by its ending and the readers' `accepts`."""
    options = options or {}
    suffix = path.suffix.lower()
    for registered in registry.readers.values():
        reader = registered.descriptor
        if suffix in reader.suffixes and (reader.accepts is None or reader.accepts(path, options)):
            return registered
    known = sorted({s for r in registry.readers.values() for s in r.descriptor.suffixes})
    message = (f"no reader takes {suffix or 'files without an ending'!s} files; "
               f"readers are registered for: {', '.join(known) or 'none'}")
    if suffix in FORMAT_HINTS:
        message += f" ({FORMAT_HINTS[suffix]})"
    raise InputError(str(path), [Problem("", message)])


def read_input(
    path: Path, registry: PluginRegistry, options: Mapping[str, Any] | None = None
) -> LoadedInput:
    """Read a crane definition with the reader that takes it (the file is only read)."""
    if not path.exists():
        raise InputError(str(path), [Problem("", "file not found")])
    if not path.is_file():
        raise InputError(str(path), [Problem("", "is not a file")])
    registered = find_reader(path, registry, options)
    return registered.descriptor.read(path, dict(options or {}))
