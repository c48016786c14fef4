"""How numbers, units and names are printed in the report.

Values stay SI in the results; the report prints forces in kN, torques in kN·m and
stiffnesses in kN/m because engineers read those, and says so in every header. Each
printed unit has its fixed number of decimals (`DECIMALS`); dynamic factors get three,
as in Stölzner et al. (2020), Table 2. Value keys are printed as engineering symbols
by rule (`symbol`: ``psi_hoist`` → ψ_hoist, ``t_peak_s`` → t_peak).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from contextvars import ContextVar
from types import MappingProxyType

from loadcheck.report import fonts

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
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_s", "s"),
    ("_n", "N"),
)
"""Field-name endings of the input model and the SI unit each one stands for."""


DECIMALS: dict[str, int] = {
    "1": 3,
    "kN": 3,
    "kN·m": 1,
    "kN/m": 1,
    "m": 4,
    "s": 2,
    "rad/s": 4,
    "rad/s²": 5,
    "m/s²": 4,
    "kg": 0,
    "kg·m²": 0,
}
"""Printed unit → decimals of every value printed in it (one rule per quantity)."""

GREEK: dict[str, str] = {
    "phi": "Φ", "psi": "ψ", "omega": "ω", "mu": "μ", "zeta": "ζ", "beta": "β",
    "alpha": "α", "gamma": "γ", "delta": "δ", "eta": "η", "lambda": "λ", "sigma": "σ",
    "tau": "τ", "xi": "ξ", "rho": "ρ", "nu": "ν", "kappa": "κ", "theta": "θ",
    "epsilon": "ε", "chi": "χ",
}
"""Greek letters written out in result keys (Φ upper case, as the standards write Φ5)."""


SYMBOLS: ContextVar[Mapping[str, str]] = ContextVar("SYMBOLS", default=MappingProxyType({}))
"""The symbols the methods' columns give (`loadcheck.descriptors.Column.symbol`), by key,
set while one report is written."""


CORE_SYMBOLS: Mapping[str, str] = MappingProxyType({
    "slewing_torque_rigid_nm": "T_rig",
    "slewing_torque_design_nm": "T_des",
    "tangential_acceleration_m_s2": "a_t",
    "slewing_acceleration_max_rad_s2": "a_max",
    "slewing_acceleration_basis_rad_s2": "a_basis",
    "acceleration_time_s": "t_a",
    "structure_inertia_kg_m2": "J_s + J_drive",
    "load_inertia_kg_m2": "m1·r²",
    "x2_static_m": "x2,m",
    "suspension_point_deflection_m": "x2,des",
    "load_swing_angle_rad": "θ_load",
})
"""The symbols of the columns the core gives every method (`loadcheck.descriptors.
CORE_NAMES`), as the symbols section defines them."""

_DESCRIBED = re.compile(r"^([^\s=]{1,12}?(?:\([^\s()]{1,8}\))?)(?: = (?![\d.]+\b)|, )")


def described_symbol(description: str) -> str | None:
    """The symbol a column's description opens with ('k1 = m1·g/l' → k1; 'a_max, the
    largest …' → a_max), None when it opens with words."""
    match = _DESCRIBED.match(description)
    if match is None:
        return None
    found = match.group(1)
    return found if any(not c.isalpha() or c.isupper() or c in "_" for c in found) or \
        len(found) <= 2 or found.lower() in GREEK.values() else None


def column_symbols(columns) -> dict[str, str]:
    """Per column name, its printed symbol: the column's own `symbol`, the core's
    (`CORE_SYMBOLS`), or the one its description opens with; columns without one are
    left to `symbol`'s rule."""
    out: dict[str, str] = {}
    for column in columns:
        given = (getattr(column, "symbol", None) or CORE_SYMBOLS.get(column.name)
                 or described_symbol(getattr(column, "description", "") or ""))
        if given:
            out.setdefault(column.name, given)
    return out


INPUT_WORDS: Mapping[str, str] = MappingProxyType({
    "design.phi5_assumed": "assumed Φ5",
    "design.drive_torque_limit_nm": "drive torque limit",
    "design.proof_method": "binding method",
    "design.static_acceleration_basis": "stated basis",
    "analysis.duration_s": "time window of the analysis",
    "analysis.coast_times_s": "listed coast times",
    "analysis.coast_time_search": "coast-time search",
    "analysis.damping_ratio": "damping ratio ζ",
    "analysis.frequency_uncertainty": "frequency uncertainty",
    "masses.hook_block_mass_kg": "hook block's mass",
    "masses.drive_inertia_kg_m2": "drive inertia J_drive",
})
"""Input fields named in the core's and the methods' texts, as the document words them
(the Inputs section lists every field by its name, with its cell, for tracing)."""

_INPUT_PATH = re.compile(
    r"(?<![\w.\['-])(design|analysis|masses|crane|working_range)"
    r"\.(?!(?:xlsx|xlsm|json|csv|pdf)\b)([a-z][a-z0-9_]*)(?![\w'(])")
_METHOD_OPTION = re.compile(r"method_options\['([^']+)'\]\.([a-z][a-z0-9_]*)")


def plain_words(text: str) -> str:
    """A text with input field paths written as engineering words ('analysis.duration_s'
    → 'time window of the analysis', "method_options['m'].phi5" → "m's method option
    Φ5"); a field not known by name reads as its words."""
    def field(match: re.Match[str]) -> str:
        path = f"{match.group(1)}.{match.group(2)}"
        known = INPUT_WORDS.get(path)
        if known is not None:
            return known
        return f"{match.group(1).replace('_', ' ')} input's {symbol(match.group(2))}"

    text = _METHOD_OPTION.sub(lambda m: f"{m.group(1)}'s method option {symbol(m.group(2))}",
                              text)
    return _INPUT_PATH.sub(field, text)


def symbol(key: str) -> str:
    """The printed symbol of a result key: the one its column gives (`SYMBOLS`), else by
    rule (the report knows no key by name):
    the unit ending goes (it is in the header), a Greek letter written out becomes the
    letter, a one-letter or Greek base keeps up to two subscripts (``phi5_hoist`` → Φ5,hoist,
    ``psi_rope`` → ψ_rope, ``t_max_s`` → t_max), anything else reads as words
    (``mass_ratio`` → mass ratio)."""
    symbols = SYMBOLS.get()
    given = symbols.get(key) or CORE_SYMBOLS.get(key)
    if given:
        return given
    for end in range(key.rfind("_"), 0, -1):  # a derived value: its base's symbol
        if key[end] == "_" and symbols.get(key[:end]) and not _is_unit(key[end:]):
            return symbols[key[:end]] + "," + key[end + 1:].replace("_", " ")
    if " " in key:
        return key  # already a label ('coast time t_B')
    text = key
    for ending, _unit in FIELD_UNITS:
        if text.endswith(ending) and len(text) > len(ending):
            text = text[: -len(ending)]
            break
    tokens = [t for t in text.split("_") if t]
    if not tokens:
        return key
    head, rest = tokens[0], tokens[1:]
    letters = head.rstrip("0123456789")
    digits = head[len(letters):]
    if letters.lower() in GREEK:
        base = GREEK[letters.lower()] + digits
    elif len(letters) == 1:
        base = head
    else:
        return " ".join(tokens)
    if not rest:
        return base
    if rest == ["static"]:  # x1_static → x1,m (the quasi-static value, eqs. 7–8)
        return base + ",m"
    if len(rest) > 2:
        return base + " " + " ".join(rest)
    return base + ("," if digits else "_") + ",".join(rest)


def _is_unit(ending: str) -> bool:
    return any(ending == e for e, _unit in FIELD_UNITS)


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
    """A value of SI unit `unit` in the printed unit, with that unit's fixed decimals
    (`DECIMALS`; four significant digits for a unit not listed)."""
    if value is None:
        return "–"
    if unit == "1":
        return factor(value)
    shown = to_display(value, unit)
    decimals = DECIMALS.get(display_unit(unit))
    if decimals is None or not math.isfinite(shown) or abs(shown) >= 1e9:
        return number(shown)
    text = f"{shown:.{decimals}f}"
    if text.lstrip("-").strip("0.") == "":
        text = f"{0.0:.{decimals}f}"
    return text.replace("-", MINUS)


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
    """Text made safe for a reportlab Paragraph (the fallback font where needed)."""
    return fonts.markup(str(text))


def short_hash(sha256: str, length: int = 12) -> str:
    """The first `length` hex digits of a SHA-256."""
    return sha256[:length]


def column_texts(values: list[float | None], unit: str, significant: int = 4) -> list[str]:
    """A column of values in the printed unit with the same decimals throughout when
    their magnitudes are close (within a factor of 100), so the decimal points line up;
    otherwise each with `significant` digits. Factors: always three decimals."""
    if unit == "1":
        return [factor(v) for v in values]
    if display_unit(unit) in DECIMALS:
        return [quantity(v, unit) for v in values]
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
