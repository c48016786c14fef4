"""The JSON reader: located errors, duplicate keys, provenance of every value."""

from __future__ import annotations

import hashlib
import json

import pytest

from loadcheck.errors import InputError
from loadcheck.readers.json_reader import parse_json, read_json


def test_reads_with_sha256_and_locations(example_data, write_json):
    path = write_json(example_data)
    loaded = read_json(path)
    assert loaded.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert loaded.file_name == "crane.json" and loaded.reader == "json"
    assert loaded.locations["masses.items[0].mass_kg"] == "JSON masses.items[0].mass_kg"
    assert loaded.locations["configurations[7].rope_length_m"].endswith("rope_length_m")
    assert "analysis.coast_times_s" in loaded.locations


def test_duplicate_keys_are_errors(two_mass_data):
    text = json.dumps(two_mass_data).replace('"design": {', '"design": {"phi5_assumed": 2.0, ')
    with pytest.raises(InputError) as info:
        parse_json(text.encode(), "dup.json")
    assert "appears twice" in str(info.value) and "phi5_assumed" in str(info.value)


def test_not_utf8():
    with pytest.raises(InputError, match="not UTF-8"):
        parse_json(b"\xff\xfe{", "x.json")


def test_byte_order_mark_is_accepted(two_mass_data):
    loaded = parse_json(b"\xef\xbb\xbf" + json.dumps(two_mass_data).encode(), "bom.json")
    assert loaded.crane.crane.model == "two-mass"


def test_top_level_not_an_object():
    with pytest.raises(InputError) as info:
        parse_json(b"[1, 2]", "list.json")
    assert "(top level)" in str(info.value)


def test_missing_blocks_are_each_named():
    with pytest.raises(InputError) as info:
        parse_json(b'{"schema_version": "1"}', "empty.json")
    text = str(info.value)
    for block in ("crane", "masses", "drives", "configurations", "design"):
        assert f"  - {block}: required value is missing" in text
