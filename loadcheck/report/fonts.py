"""The report's fonts: DejaVu Sans Condensed, bundled and embedded (subset) in every PDF.

The PDF standard fonts cover Latin-1 only; the report needs Φ, ω, ω̇, ψ, μ, Σ, subscripts
and the like. The fonts ship with the package (``loadcheck/report/fonts``, Bitstream Vera
licence, see ``LICENSE-DejaVu.txt`` there), so every machine embeds the same glyphs and the
output is byte-identical.
"""

from __future__ import annotations

from importlib import resources

from reportlab.lib.fonts import addMapping
from reportlab.pdfbase import pdfmetrics
from reportlab.pdfbase.ttfonts import TTFont

REGULAR = "LoadcheckSans"
BOLD = "LoadcheckSans-Bold"

_FILES = {
    REGULAR: "DejaVuSansCondensed.ttf",
    BOLD: "DejaVuSansCondensed-Bold.ttf",
}


_registered = False


def register_fonts() -> None:
    """Register the bundled fonts with reportlab (once per process)."""
    global _registered
    if _registered:
        return
    registered = set(pdfmetrics.getRegisteredFontNames())
    folder = resources.files("loadcheck.report").joinpath("fonts")
    for name, file_name in _FILES.items():
        if name not in registered:
            with resources.as_file(folder.joinpath(file_name)) as path:
                pdfmetrics.registerFont(TTFont(name, str(path)))
    # <b> in paragraphs switches to the bold face; there is no italic face.
    addMapping(REGULAR, 0, 0, REGULAR)
    addMapping(REGULAR, 1, 0, BOLD)
    addMapping(REGULAR, 0, 1, REGULAR)
    addMapping(REGULAR, 1, 1, BOLD)
    _registered = True


def text_width(text: str, size: float, bold: bool = False) -> float:
    """Width of `text` in points in the report font."""
    register_fonts()
    return pdfmetrics.stringWidth(text, BOLD if bold else REGULAR, size)
