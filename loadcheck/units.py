"""Units at the reader boundary: a unit text such as ``t``, ``rpm`` or ``Hz`` → SI factor.

Readers convert once, when they read, into the SI fields of `CraneDefinition`
(``mass_kg``, ``speed_rad_s`` …); nothing inside loadcheck sees another unit.

**A vocabulary, not a parser.** Each quantity has a curated list of the spellings
engineers write, in English and German (`VOCABULARY`): ``t``, ``to``, ``tonne``,
``mt`` (metric tonne) for a mass; ``rpm``, ``U/min``, ``1/min``, ``°/s``, ``Grad/s``
for an angular speed … Anything else is refused with the list accepted for that
quantity, and spellings that mean different things to different readers are refused
with the reason (`AMBIGUOUS`: ``ton`` is a short, long or metric ton; a bare ``1/s`` for
a frequency is cycles or radians per second). pint is the converter behind the
vocabulary: every spelling maps to a pint expression, never the other way round, so
``mt`` cannot become millitonnes and ``Grad/s`` (German: degrees per second) cannot
become gigaradians per second.

pint's registry has two definitions made explicit, because its defaults would silently
give wrong results for slewing data:

- **Angle is a dimension of its own** (``radian = [angle]``), so no angular speed can
  be converted from a unit without an angle.
- **Hz is a cycle frequency**: 1 Hz = 1 cycle/s, so a natural frequency f given in Hz
  becomes ω = 2π·f in rad/s (1 Hz → 6.2832 rad/s).
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from importlib import resources

import pint

__all__ = [
    "AMBIGUOUS",
    "ANGULAR_ACCELERATION",
    "ANGULAR_SPEED",
    "LENGTH",
    "MASS",
    "MODAL_PARTICIPATION",
    "MODE_SHAPE",
    "MOMENT_OF_INERTIA",
    "NATURAL_FREQUENCY",
    "QUANTITY_KINDS",
    "RATIO",
    "STIFFNESS",
    "TIME",
    "TORQUE",
    "VOCABULARY",
    "QuantityKind",
    "UnitConversion",
    "UnitError",
    "accepted_units",
    "conversion",
    "split_unit",
    "to_si",
]


@dataclass(frozen=True)
class QuantityKind:
    """A physical quantity loadcheck reads, its SI unit, and units a user may write."""

    name: str
    si_unit: str
    """The unit of the `CraneDefinition` field, as pint reads it."""
    si_label: str
    """The SI unit as a person writes it (``kg·m²``)."""
    examples: tuple[str, ...]
    """Units to suggest in messages, the SI one first."""


MASS = QuantityKind("mass", "kg", "kg", ("kg", "t"))
LENGTH = QuantityKind("length", "m", "m", ("m", "mm"))
TIME = QuantityKind("time", "s", "s", ("s", "min"))
ANGULAR_SPEED = QuantityKind("angular speed", "rad/s", "rad/s", ("rad/s", "rpm", "°/s"))
ANGULAR_ACCELERATION = QuantityKind(
    "angular acceleration", "rad/s**2", "rad/s²", ("rad/s²", "°/s²")
)
NATURAL_FREQUENCY = QuantityKind("natural frequency", "rad/s", "rad/s", ("rad/s", "Hz"))
MOMENT_OF_INERTIA = QuantityKind("moment of inertia", "kg*m**2", "kg·m²", ("kg·m²", "t·m²"))
TORQUE = QuantityKind("torque", "N*m", "N·m", ("N·m", "kN·m"))
RATIO = QuantityKind("ratio", "dimensionless", "-", ("-", "%"))
STIFFNESS = QuantityKind("stiffness", "N/m", "N/m", ("N/m", "kN/m", "N/mm", "kN/mm"))
MODE_SHAPE = QuantityKind("mass-normalised mode shape", "kg**-0.5", "1/√kg", ("1/√kg", "1/√t"))
"""φ_i(s) of a mode normalised to φᵀ·M·φ = 1: a translation per √(mass), whatever the
length unit (an FE model in t, mm gives 1/√t)."""
MODAL_PARTICIPATION = QuantityKind("modal participation", "kg**0.5*m", "√kg·m",
                                   ("√kg·m", "√t·mm"))
"""Γ_i = φ_iᵀ·M·e of a mass-normalised mode: √(mass)·length."""

QUANTITY_KINDS: tuple[QuantityKind, ...] = (
    MASS, LENGTH, TIME, ANGULAR_SPEED, ANGULAR_ACCELERATION, NATURAL_FREQUENCY,
    MOMENT_OF_INERTIA, TORQUE, RATIO, STIFFNESS, MODE_SHAPE, MODAL_PARTICIPATION,
)

VOCABULARY: dict[str, dict[str, str]] = {
    MASS.name: {
        "kg": "kg",
        "t": "metric_ton", "to": "metric_ton", "tonne": "metric_ton",
        "tonnes": "metric_ton", "Tonnen": "metric_ton",
        "metric ton": "metric_ton", "metric tons": "metric_ton", "mt": "metric_ton",
    },
    LENGTH.name: {"m": "m", "mm": "mm", "cm": "cm"},
    TIME.name: {"s": "s", "sec": "s", "min": "min"},
    ANGULAR_SPEED.name: {
        "rad/s": "rad/s",
        "rpm": "revolution/minute", "U/min": "revolution/minute",
        "1/min": "revolution/minute", "min⁻¹": "revolution/minute",
        "UpM": "revolution/minute", "rev/min": "revolution/minute",
        "°/s": "degree/s", "deg/s": "degree/s", "Grad/s": "degree/s",
    },
    ANGULAR_ACCELERATION.name: {
        "rad/s²": "rad/s**2",
        "°/s²": "degree/s**2", "deg/s²": "degree/s**2", "Grad/s²": "degree/s**2",
    },
    NATURAL_FREQUENCY.name: {"rad/s": "rad/s", "Hz": "Hz"},
    MOMENT_OF_INERTIA.name: {"kg·m²": "kg*m**2", "t·m²": "metric_ton*m**2"},
    TORQUE.name: {
        "N·m": "N*m", "Nm": "N*m", "kN·m": "kN*m", "kNm": "kN*m",
        "MN·m": "MN*m", "MNm": "MN*m",
    },
    STIFFNESS.name: {"N/m": "N/m", "kN/m": "kN/m", "N/mm": "N/mm", "kN/mm": "kN/mm"},
    MODE_SHAPE.name: {"1/√kg": "kg**-0.5", "1/√t": "metric_ton**-0.5"},
    MODAL_PARTICIPATION.name: {
        "√kg·m": "kg**0.5*m", "m·√kg": "kg**0.5*m",
        "√t·mm": "metric_ton**0.5*mm", "mm·√t": "metric_ton**0.5*mm",
        "√t·m": "metric_ton**0.5*m", "m·√t": "metric_ton**0.5*m",
    },
}
"""Per quantity: every spelling accepted (in its canonical form, see `_canonical`) → the
pint expression it stands for."""

_AMBIGUOUS_TON = ("'{unit}' is ambiguous: a US short ton is 907 kg, a long ton 1016 kg, "
                  "a metric ton 1000 kg; write t (or kg)")
_NO_ANGLE = ("'{unit}' has no angle in it, so it is ambiguous for {a_kind}: cycles or "
             "radians per second? write {suggestion}")
AMBIGUOUS: dict[str, dict[str, str]] = {
    MASS.name: {"ton": _AMBIGUOUS_TON, "tons": _AMBIGUOUS_TON, "Ton": _AMBIGUOUS_TON},
    ANGULAR_SPEED.name: {
        "1/s": _NO_ANGLE, "s⁻¹": _NO_ANGLE,
        "Hz": "'Hz' for a slewing speed is ambiguous (revolutions per second, or rad/s "
              "mislabelled?); write {suggestion}",
        "grad/s": "'grad/s' is ambiguous: the German 'Grad' is a degree, the English "
                  "'grad' a gon (0.9°); write °/s (or Grad/s, capitalised, for degrees)",
    },
    ANGULAR_ACCELERATION.name: {
        "1/s²": _NO_ANGLE.replace("per second", "per second squared"),
        "grad/s²": "'grad/s²' is ambiguous: the German 'Grad' is a degree, the English "
                   "'grad' a gon (0.9°); write °/s² (or Grad/s², capitalised, for degrees)",
    },
    NATURAL_FREQUENCY.name: {"1/s": _NO_ANGLE, "s⁻¹": _NO_ANGLE},
}
"""Per quantity: spellings refused because readers take them for different values."""

_CASE_SENSITIVE = {"mm", "Mm", "MN·m", "mN·m", "MNm", "mNm", "Grad/s", "grad/s",
                   "Grad/s²", "grad/s²", "min⁻¹"}
"""Spellings whose case carries meaning (milli or mega; German Grad or English grad)."""

_DIMENSIONLESS_TEXTS = {"", "-", "–", "1"}
_UNIT_IN_TEXT = re.compile(r"^(?P<name>.*?)\s*[\[(](?P<unit>[^\[\]()]*)[\])]\s*$")
_POWERS = {"2": "²", "-1": "⁻¹"}


class UnitError(ValueError):
    """A unit text that is unknown, or that does not fit the quantity it is given for."""


@dataclass(frozen=True)
class UnitConversion:
    """How a value in `unit` becomes the SI value of `kind`: ``si = value · factor``."""

    unit: str
    kind: QuantityKind
    factor: float

    def to_si(self, value: float) -> float:
        """The value in the SI unit of the quantity."""
        return value * self.factor

    def from_si(self, value_si: float) -> float:
        """The SI value expressed in `unit` (for writing workbooks)."""
        return value_si / self.factor


def split_unit(text: str) -> tuple[str, str | None]:
    """``'Mass [t]'`` → ``('Mass', 't')``; ``'Speed (rpm)'`` → ``('Speed', 'rpm')``.

    A header or label without a bracket at its end gives ``(text, None)``.
    """
    match = _UNIT_IN_TEXT.match(text.strip())
    if match is None:
        return text.strip(), None
    return match.group("name").strip(), match.group("unit").strip()


@functools.cache
def registry() -> pint.UnitRegistry:
    """pint's default units, with the radian as a dimension and Hz as cycles per second."""
    package = resources.files("pint")
    lines: list[str] = []
    replaced = {"radian": False, "hertz": False}
    for line in package.joinpath("default_en.txt").read_text(encoding="utf-8").splitlines():
        stripped = line.strip()
        if stripped.startswith("@import"):
            included = package.joinpath(stripped.split()[1])
            lines.extend(included.read_text(encoding="utf-8").splitlines())
        elif stripped.startswith("radian ="):
            lines.append("radian = [angle] = rad")
            replaced["radian"] = True
        elif stripped.startswith("hertz ="):
            lines.append("hertz = cycle / second = Hz")
            replaced["hertz"] = True
        else:
            lines.append(line)
    missing = [name for name, done in replaced.items() if not done]
    if missing:  # pint changed its definitions file: refuse rather than convert wrongly
        raise RuntimeError(f"pint's default_en.txt defines no {', '.join(missing)}")
    ureg = pint.UnitRegistry(filename=None, cache_folder=None)
    ureg.load_definitions(lines)
    return ureg


def _canonical(unit: str) -> str:
    """One spelling per way of writing: ``kN*m``, ``kN m``, ``kN⋅m`` → ``kN·m``;
    ``rad/s^2``, ``rad/s**2``, ``rad/s2`` → ``rad/s²``; ``min^-1`` → ``min⁻¹``;
    ``deg/sec`` → ``deg/s``; ``º/s`` → ``°/s``; spaces around ``/`` do not count."""
    text = " ".join(unit.strip().split())
    text = re.sub(r"\s*/\s*", "/", text)
    text = text.replace("º", "°").replace("˚", "°")  # ordinal and ring signs typed for °
    for dot in ("⋅", "×", "∙", "*", "・", "."):
        text = text.replace(dot, "·")
    text = re.sub(r"\s*·\s*", "·", text)
    text = re.sub(r"(?<=[A-Za-z]) (?=[A-Za-z])", "·", text) if "metric" not in text else text
    text = re.sub(r"(?:\^|··)(-?\d)", lambda m: _POWERS.get(m.group(1), "^" + m.group(1)),
                  text)
    text = re.sub(r"(?<=[a-zA-Z])2$", "²", text)
    text = re.sub(r"/sec(?=$|²)", "/s", text)
    text = text.replace("grd", "grad").replace("Grd", "Grad")
    return text


def _lookup(table: dict[str, str], text: str) -> str | None:
    if text in table:
        return text
    if text in _CASE_SENSITIVE:
        return None
    folded = [key for key in table if key.casefold() == text.casefold()
              and key not in _CASE_SENSITIVE]
    return folded[0] if len(folded) == 1 else None


def accepted_units(kind: QuantityKind) -> tuple[str, ...]:
    """The spellings accepted for `kind`, as a message lists them."""
    if kind is RATIO:
        return ("-", "%")
    return tuple(VOCABULARY[kind.name])


@functools.cache
def conversion(unit: str, kind: QuantityKind) -> UnitConversion:
    """The conversion of `unit` to the SI unit of `kind`, from the vocabulary only.

    :raises UnitError: the unit is not in the vocabulary of that quantity, or is one of
        its ambiguous spellings (the message says what was found, why, and which units
        would do).
    """
    accepted = ", ".join(accepted_units(kind))
    suggestion = ", ".join(kind.examples)
    shown = unit.strip()
    if kind is RATIO:
        if shown in _DIMENSIONLESS_TEXTS:
            return UnitConversion(unit, kind, 1.0)
        if shown == "%":
            return UnitConversion(unit, kind, 0.01)
        raise UnitError(f"unit {shown!r} does not fit a ratio (a number without unit); "
                        "write - or %")
    if shown in _DIMENSIONLESS_TEXTS:
        raise UnitError(f"no unit given for {_a(kind.name)}; write one of: {accepted}")
    text = _canonical(shown)
    ambiguous = AMBIGUOUS.get(kind.name, {})
    refused = text if text in ambiguous else next(
        (k for k in ambiguous if k.casefold() == text.casefold() and k not in _CASE_SENSITIVE
         and text not in _CASE_SENSITIVE), None)
    if refused is not None and _lookup(VOCABULARY[kind.name], text) is None:
        reason = ambiguous[refused].format(unit=shown, a_kind=_a(kind.name),
                                           suggestion=suggestion)
        raise UnitError(f"unit {reason}")
    key = _lookup(VOCABULARY[kind.name], text)
    if key is None:
        other = _other_quantity(text)
        if other is not None:
            raise UnitError(f"unit {shown!r} is not a unit of {kind.name} (it measures "
                            f"{other}); write one of: {accepted}")
        raise UnitError(f"unknown unit {shown!r} for {_a(kind.name)}; write one of: "
                        f"{accepted}")
    ureg = registry()
    quantity = ureg.Quantity(1.0, VOCABULARY[kind.name][key])
    factor = float(quantity.to(ureg.Quantity(1.0, kind.si_unit).units).magnitude)
    if not math.isfinite(factor) or factor <= 0:  # pragma: no cover - vocabulary is fixed
        raise UnitError(f"unit {shown!r} cannot be used for {_a(kind.name)}")
    return UnitConversion(unit, kind, factor)


_OTHER_MEASURES = {"N": "force", "kN": "force", "MN": "force", "daN": "force",
                   "m/s": "speed", "m/s²": "acceleration", "km/h": "speed",
                   "W": "power", "kW": "power"}
"""Spellings of no quantity loadcheck reads, to say what they measure when misplaced."""


def _other_quantity(text: str) -> str | None:
    """The quantity whose vocabulary has this spelling (for 'm' given as a mass)."""
    if text in _OTHER_MEASURES:
        return _OTHER_MEASURES[text]
    for kind in QUANTITY_KINDS:
        if kind is not RATIO and _lookup(VOCABULARY[kind.name], text) is not None:
            return kind.name
    return None


def to_si(value: float, unit: str, kind: QuantityKind) -> float:
    """`value` given in `unit` as the SI value of `kind` (``to_si(1, 'Hz', …)`` = 2π)."""
    return conversion(unit, kind).to_si(value)


def _a(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"
