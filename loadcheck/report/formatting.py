"""How numbers, units and names are printed in the report.

Values stay SI in the results; the report prints forces in kN, torques in kN·m and
stiffnesses in kN/m because engineers read those, and says so in every header.
Dynamic factors get three decimals, as in Stölzner et al. (2020), Table 2.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape

MINUS = "\u2212"

DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "N": ("kN", 1e-3),
    "N·m": ("kN·m", 1e-3),
    "N/m": ("kN/m", 1e-3),
}
"""SI unit → (printed unit, multiplier)."""

FIELD_UNITS: tuple[tuple[str, str], ...] = (
    ("_kg_m2", "kg·m²"),
    ("_rad_s2", "rad/s²"),
    ("_rad_s", "rad/s"),
    ("_m_s2", "m/s²"),
    ("_n_per_m", "N/m"),
    ("_nm", "N·m"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_s", "s"),
    ("_n", "N"),
)
"""Field-name endings of the input model and the SI unit each one stands for."""


def unit_of_field(name: str) -> str:
    """The unit a field name carries (``load_kg`` → kg), '' when it carries none."""
    for ending, unit in FIELD_UNITS:
        if name.endswith(ending):
            return unit
    return ""


def display_unit(unit: str) -> str:
    """The unit the report prints a value of SI unit `unit` in."""
    return DISPLAY_UNITS.get(unit, (unit, 1.0))[0]


def to_display(value: float, unit: str) -> float:
    """`value` in SI unit `unit`, converted to the printed unit."""
    return value * DISPLAY_UNITS.get(unit, (unit, 1.0))[1]


def number(value: float | None, significant: int = 4) -> str:
    """A number with `significant` digits, without exponent between 1e-4 and 1e7."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if not math.isfinite(value):
        return "n/a" if math.isnan(value) else ("∞" if value > 0 else f"{MINUS}∞")
    if value == 0:
        return "0"
    exponent = math.floor(math.log10(abs(value)))
    if exponent >= 7 or exponent < -4:
        text = f"{value:.{significant - 1}e}"
        mantissa, power = text.split("e")
        text = f"{mantissa}e{int(power)}"
    else:
        decimals = max(0, significant - 1 - exponent)
        text = f"{value:.{decimals}f}"
    return text.replace("-", MINUS)


def factor(value: float | None) -> str:
    """A dynamic factor: three decimals (1.999)."""
    if value is None:
        return "–"
    if not math.isfinite(value):
        return number(value)
    return f"{value:.3f}".replace("-", MINUS)


def quantity(value: float | None, unit: str) -> str:
    """A value of SI unit `unit` in the printed unit (factors with three decimals)."""
    if value is None:
        return "–"
    if unit == "1":
        return factor(value)
    return number(to_display(value, unit))


def percent(value: float | None) -> str:
    """A relative margin with sign: +3.4 %, −25.0 %."""
    if value is None or not math.isfinite(value):
        return "–"
    return f"{value * 100:+.1f} %".replace("-", MINUS)


def unit_label(unit: str) -> str:
    """A unit for a table header: '–' for dimensionless."""
    shown = display_unit(unit)
    return "–" if shown in ("1", "") else shown


def axis_title(label: str, unit: str) -> str:
    """An axis title with its unit: 'x2 in m' (the form of the paper's figures)."""
    shown = display_unit(unit)
    return label if shown in ("1", "") else f"{label} in {shown}"


def xml(text: object) -> str:
    """Text made safe for a reportlab Paragraph."""
    return escape(str(text))


def short_hash(sha256: str, length: int = 12) -> str:
    """The first `length` hex digits of a SHA-256."""
    return sha256[:length]


def column_texts(values: list[float | None], unit: str, significant: int = 4) -> list[str]:
    """A column of values in the printed unit with the same decimals throughout when
    their magnitudes are close (within a factor of 100), so the decimal points line up;
    otherwise each with `significant` digits. Factors: always three decimals."""
    if unit == "1":
        return [factor(v) for v in values]
    shown = [to_display(v, unit) if v is not None and math.isfinite(v) else None
             for v in values]
    magnitudes = [abs(v) for v in shown if v is not None and v != 0]
    if not magnitudes or max(magnitudes) / min(magnitudes) >= 100:
        return [quantity(v, unit) for v in values]
    exponent = math.floor(math.log10(max(magnitudes)))
    if exponent >= 7 or exponent < -4:
        return [quantity(v, unit) for v in values]
    decimals = max(0, significant - 1 - exponent)
    return [number(v) if v is None else f"{v:.{decimals}f}".replace("-", MINUS)
            for v in shown]
