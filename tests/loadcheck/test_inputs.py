"""Choosing a reader by the file's ending."""

from __future__ import annotations

import pytest

from loadcheck.errors import InputError
from loadcheck.inputs import find_reader, read_input
from loadcheck.plugin_manager import load_plugins


@pytest.fixture(scope="module")
def registry():
    return load_plugins()


def test_json_and_workbooks_have_readers(registry, tmp_path):
    assert find_reader(tmp_path / "c.json", registry).descriptor.id == "json"
    assert find_reader(tmp_path / "c.XLSX", registry).descriptor.id == "workbook"


def test_a_folder_is_not_an_input(registry, tmp_path):
    with pytest.raises(InputError, match="is not a file"):
        read_input(tmp_path, registry)


def test_csv_gets_advice(registry, tmp_path):
    path = tmp_path / "crane.csv"
    path.write_text("a,b\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        read_input(path, registry)
    assert "crane.csv" in str(info.value)
