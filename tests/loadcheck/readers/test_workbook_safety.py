"""Safe reading: zip bombs and XML entity bombs are refused before they can expand."""

from __future__ import annotations

import io
import re
import tracemalloc
import zipfile
import zlib

import defusedxml
import openpyxl
import pytest

from loadcheck.errors import InputError
from loadcheck.readers import workbook_safety
from loadcheck.readers.workbook import open_workbook, read_workbook
from loadcheck.readers.workbook_safety import (
    MAX_MEMBERS,
    MAX_UNCOMPRESSED_BYTES,
    check_workbook_archive,
)

from .conftest import EXAMPLE_XLSX

BILLION_LAUGHS = b"""<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main">
<sheetData><row r="1"><c r="A1" t="inlineStr"><is><t>&lol9;</t></is></c></row></sheetData>
</worksheet>
"""
"""10⁹ × "lol" (3 GB) if an XML parser expanded it."""


def _with_part(raw: bytes, name: str, data: bytes) -> bytes:
    source = zipfile.ZipFile(io.BytesIO(raw))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as target:
        for info in source.infolist():
            target.writestr(info.filename, data if info.filename == name else
                            source.read(info.filename))
    return out.getvalue()


def _peak_memory(action) -> int:
    tracemalloc.start()
    try:
        action()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_defusedxml_is_installed_and_active_in_openpyxl():
    assert defusedxml.__version__
    assert openpyxl.DEFUSEDXML is True


def test_an_entity_expansion_bomb_is_refused_quickly_with_little_memory(tmp_path):
    path = tmp_path / "bomb.xlsx"
    path.write_bytes(_with_part(EXAMPLE_XLSX.read_bytes(), "xl/worksheets/sheet3.xml",
                                BILLION_LAUGHS))
    caught: list[InputError] = []

    def read() -> None:
        with pytest.raises(InputError) as error:
            read_workbook(path)
        caught.append(error.value)

    peak = _peak_memory(read)
    (problem,) = caught[0].problems
    assert "xl/worksheets/sheet3.xml" in problem.message
    assert "entity-expansion" in problem.message
    assert peak < 20 * 2**20, f"peak memory {peak / 2**20:.1f} MiB"


def test_openpyxl_itself_refuses_the_bomb_through_defusedxml(tmp_path):
    """The second line: without loadcheck's own check, defusedxml stops the parser."""
    raw = _with_part(EXAMPLE_XLSX.read_bytes(), "xl/worksheets/sheet3.xml", BILLION_LAUGHS)
    with pytest.raises(Exception) as caught:  # openpyxl wraps the cause in a ValueError
        openpyxl.load_workbook(io.BytesIO(raw))
    causes = [caught.value, caught.value.__cause__, caught.value.__context__]
    assert any(isinstance(c, defusedxml.EntitiesForbidden) for c in causes)

    def parse() -> None:
        with pytest.raises(InputError, match="entities or a document type"):
            open_workbook(raw, "bomb.xlsx", data_only=True)

    assert _peak_memory(parse) < 50 * 2**20


@pytest.mark.parametrize("part", ["xl/workbook.xml", "xl/styles.xml", "[Content_Types].xml"])
def test_an_entity_bomb_in_any_part_is_refused(tmp_path, part):
    path = tmp_path / "bomb.xlsx"
    path.write_bytes(_with_part(EXAMPLE_XLSX.read_bytes(), part, BILLION_LAUGHS))
    with pytest.raises(InputError, match=re.escape(part) + ".*entit"):
        read_workbook(path)
    raw = path.read_bytes()
    with pytest.raises(InputError, match="entities or a document type"):
        open_workbook(raw, "bomb.xlsx", data_only=True)


def test_a_zip_bomb_is_refused_from_its_directory_before_unpacking(tmp_path):
    """One part of zeros that would unpack to more than the limit (300 MiB)."""
    size = MAX_UNCOMPRESSED_BYTES + 44 * 2**20
    compressor = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = bytes(2**20)
    deflated = b"".join(compressor.compress(block) for _ in range(size // 2**20))
    deflated += compressor.flush()
    raw = EXAMPLE_XLSX.read_bytes()
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(raw)) as source, zipfile.ZipFile(out, "w") as target:
        for info in source.infolist():
            target.writestr(info, source.read(info.filename))
    bomb = _append_deflated_member(out.getvalue(), "xl/media/zeros.bin", deflated, size)
    path = tmp_path / "bomb.xlsx"
    path.write_bytes(bomb)
    assert len(bomb) < 2 * 2**20  # under 2 MB on disk
    caught: list[InputError] = []

    def read() -> None:
        with pytest.raises(InputError) as error:
            read_workbook(path)
        caught.append(error.value)

    peak = _peak_memory(read)
    (problem,) = caught[0].problems
    assert "would unpack to 300 MiB" in problem.message and "256 MiB" in problem.message
    assert peak < 3 * len(bomb) + 10 * 2**20


def _append_deflated_member(raw: bytes, name: str, deflated: bytes, size: int) -> bytes:
    """A zip with one more member, given as deflate data and its true sizes and CRC."""
    crc = 0
    block = bytes(2**20)
    for _ in range(size // 2**20):
        crc = zlib.crc32(block, crc)
    source = zipfile.ZipFile(io.BytesIO(raw))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as target:
        for info in source.infolist():
            target.writestr(info, source.read(info.filename))
        info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
        info.compress_type = zipfile.ZIP_DEFLATED
        info.CRC, info.compress_size, info.file_size = crc, len(deflated), size
        with target._lock:  # write the member raw: header, the deflate data, directory
            target.fp.seek(target.start_dir)
            info.header_offset = target.fp.tell()
            target.fp.write(info.FileHeader(zip64=False))
            target.fp.write(deflated)
            target.start_dir = target.fp.tell()
            target.filelist.append(info)
            target.NameToInfo[name] = info
            target._didModify = True
    return out.getvalue()


def test_too_many_parts_are_refused(tmp_path):
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(EXAMPLE_XLSX.read_bytes())) as source, \
            zipfile.ZipFile(out, "w") as target:
        for info in source.infolist():
            target.writestr(info, source.read(info.filename))
        for i in range(MAX_MEMBERS):
            target.writestr(f"xl/media/p{i}.bin", b"")
    path = tmp_path / "parts.xlsx"
    path.write_bytes(out.getvalue())
    with pytest.raises(InputError, match=f"more than the limit of {MAX_MEMBERS:,}"):
        read_workbook(path)


def test_the_limits_are_checked_against_the_archive_directory(monkeypatch):
    raw = EXAMPLE_XLSX.read_bytes()
    check = check_workbook_archive(raw, "example-crane.xlsx")
    assert 10 < check.members < 40
    assert check.uncompressed_bytes < 1 * 2**20
    assert not check.sheets_with_formulas and not check.has_macros
    monkeypatch.setattr(workbook_safety, "MAX_UNCOMPRESSED_BYTES", check.uncompressed_bytes - 1)
    with pytest.raises(InputError, match="would unpack to"):
        check_workbook_archive(raw, "example-crane.xlsx")
    monkeypatch.setattr(workbook_safety, "MAX_MEMBERS", check.members - 1)
    with pytest.raises(InputError, match="parts, more than the limit"):
        check_workbook_archive(raw, "example-crane.xlsx")


@pytest.mark.parametrize(("members", "words"), [
    ({"mimetype": b"application/vnd.oasis.opendocument.spreadsheet", "content.xml": b"<a/>"},
     "OpenDocument"),
    ({"word/document.xml": b"<a/>", "[Content_Types].xml": b"<a/>"}, "Word document"),
    ({"xl/workbook.bin": b"", "[Content_Types].xml": b"<a/>"}, ".xlsb"),
    ({"readme.txt": b"hello"}, "zip archive but not an Excel workbook"),
])
def test_other_zip_files_say_what_they_are(members, words):
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    with pytest.raises(InputError, match=words):
        check_workbook_archive(out.getvalue(), "x.xlsx")


def test_formulas_are_noticed_per_worksheet():
    raw = _with_part(EXAMPLE_XLSX.read_bytes(), "xl/worksheets/sheet3.xml",
                     zipfile.ZipFile(io.BytesIO(EXAMPLE_XLSX.read_bytes()))
                     .read("xl/worksheets/sheet3.xml")
                     .replace(b"<v>12</v>", b"<f>6*2</f><v>12</v>", 1))
    check = check_workbook_archive(raw, "x.xlsx")
    assert check.sheets_with_formulas == {"xl/worksheets/sheet3.xml"}


def test_a_file_too_large_is_refused_unread(tmp_path):
    path = tmp_path / "huge.xlsx"
    with path.open("wb") as handle:  # sparse: no disk used
        handle.truncate(workbook_safety.MAX_FILE_BYTES + 1)
    with pytest.raises(InputError, match=r"more than the limit of 256 MiB.*refused unread"):
        read_workbook(path)
