"""Tables that paginate: blocks with repeated headers, widths from the content."""

from __future__ import annotations

import io

from pypdf import PdfReader
from reportlab.lib.units import mm
from reportlab.platypus import SimpleDocTemplate, Table

from loadcheck.report import fonts
from loadcheck.report.styles import FRAME_WIDTH, SMALL_SIZE
from loadcheck.report.tables import (
    BLOCK_ROWS,
    HeaderText,
    auto_widths,
    chunks,
    data_table,
    header_cell,
    wrap_lines,
)


def test_header_breaks_after_underscores_not_inside_words():
    fonts.register_fonts()
    lines = wrap_lines("tangential_acceleration_m_s2", 25 * mm)
    assert "".join(lines) == "tangential_acceleration_m_s2"
    assert all(line.endswith("_") or line == lines[-1] for line in lines)
    assert len(lines) > 1
    assert wrap_lines("load_kg", 40 * mm) == ["load_kg"]
    assert wrap_lines("largest governing factor", 20 * mm)[0] == "largest"


def test_header_cell_is_plain_text_when_the_pieces_fit():
    fonts.register_fonts()
    assert header_cell("rope_length_m", 16 * mm, right=True) == "rope_\nlength_m"
    assert not isinstance(header_cell("x" * 60, 10 * mm, right=False), str)


def test_long_tables_come_in_blocks_with_the_header_on_every_page():
    fonts.register_fonts()
    rows = [[f"row {i}", f"{i * 1.5:.1f}"] for i in range(3 * BLOCK_ROWS + 7)]
    flowables = data_table([[HeaderText("name"), HeaderText("value_kg", right=True)]], rows,
                           [60 * mm, 30 * mm], numeric_from=1)
    assert len(flowables) == 4
    assert isinstance(flowables[0], Table)
    out = io.BytesIO()
    SimpleDocTemplate(out).build(flowables)
    pages = [p.extract_text() for p in PdfReader(out).pages]
    assert len(pages) > 2
    for page in pages:
        assert page.lstrip().startswith("name")  # the header repeats at the top of each page
        assert page.count("value_kg") == 1  # and only there, never in mid-page
    text = "\n".join(pages)
    assert all(f"row {i}\n" in text or f"row {i} " in text for i in range(len(rows)))


def test_auto_widths_fill_the_frame_and_keep_fixed_columns_readable():
    fonts.register_fonts()
    header = ["no.", "name", "load_kg", "source"]
    rows = [["C1", "a long configuration name " * 3, "12000", "'Configurations'!B5:G5"]]
    widths = auto_widths(header, rows, flexible=[1, 3])
    assert abs(sum(widths) - FRAME_WIDTH) < 1e-6
    assert widths[2] >= fonts.text_width("load_kg", SMALL_SIZE, True)
    assert widths[1] > widths[0]


def test_chunks():
    assert chunks([1, 2, 3, 4, 5], 2) == [[1, 2], [3, 4], [5]]
    assert chunks([], 3) == [[]]
