"""Units at the reader boundary: a unit text such as ``t``, ``rpm`` or ``Hz`` → SI factor.

Readers convert once, when they read, into the SI fields of `CraneDefinition`
(``mass_kg``, ``speed_rad_s`` …); nothing inside loadcheck sees another unit.

The conversions are pint's, with two definitions made explicit, because pint's defaults
would silently give wrong results for slewing data:

- **Angle is a dimension of its own** (``radian = [angle]``). Plain pint treats the
  radian as dimensionless, so ``1/s`` would pass as an angular speed and ``Hz`` would
  convert to ``rad/s`` with a factor of 1. Here an angular speed needs an angle in its
  unit (``rad/s``, ``rpm``, ``°/s``); a bare ``1/s`` is refused as ambiguous.
- **Hz is a cycle frequency**: 1 Hz = 1 cycle/s, so a natural frequency f given in Hz
  becomes ω = 2π·f in rad/s (1 Hz → 6.2832 rad/s). The same holds for a speed given in
  Hz (revolutions per second), which is physically right.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from importlib import resources

import pint

__all__ = [
    "ANGULAR_ACCELERATION",
    "ANGULAR_SPEED",
    "LENGTH",
    "MASS",
    "MOMENT_OF_INERTIA",
    "NATURAL_FREQUENCY",
    "QUANTITY_KINDS",
    "RATIO",
    "STIFFNESS",
    "TIME",
    "TORQUE",
    "QuantityKind",
    "UnitConversion",
    "UnitError",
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

QUANTITY_KINDS: tuple[QuantityKind, ...] = (
    MASS, LENGTH, TIME, ANGULAR_SPEED, ANGULAR_ACCELERATION, NATURAL_FREQUENCY,
    MOMENT_OF_INERTIA, TORQUE, RATIO, STIFFNESS,
)

_DIMENSIONLESS_TEXTS = {"", "-", "–", "1"}
_UNIT_IN_TEXT = re.compile(r"^(?P<name>.*?)\s*[\[(](?P<unit>[^\[\]()]*)[\])]\s*$")
_SUPERSCRIPTS = {"⁻": "-", "¹": "1", "²": "2", "³": "3", "⁴": "4"}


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


def _pint_text(unit: str) -> str:
    text = unit.strip()
    for dot in ("·", "⋅", "×", "∙"):
        text = text.replace(dot, "*")
    text = re.sub(
        r"[⁻¹²³⁴]+", lambda m: "**" + "".join(_SUPERSCRIPTS[c] for c in m.group()), text
    )
    # ``kNm`` and ``Nm`` as engineers write torque (pint would read a prefix soup)
    return re.sub(r"^([kM]?)Nm$", r"\1N*m", text)


@functools.cache
def conversion(unit: str, kind: QuantityKind) -> UnitConversion:
    """The conversion of `unit` to the SI unit of `kind`.

    :raises UnitError: the unit is unknown, or is not a unit of that quantity (the
        message says what was found and which units would do).
    """
    suggestion = ", ".join(kind.examples)
    shown = unit.strip()
    if kind is RATIO and shown in _DIMENSIONLESS_TEXTS:
        return UnitConversion(unit, kind, 1.0)
    if shown in _DIMENSIONLESS_TEXTS:
        raise UnitError(f"no unit given for {_a(kind.name)}; write one of: {suggestion}")
    ureg = registry()
    try:
        quantity = ureg.Quantity(1.0, _pint_text(shown))
        target = ureg.Quantity(1.0, kind.si_unit)
    except Exception:  # pint raises several kinds of parse errors
        raise UnitError(
            f"unknown unit {shown!r}; for {_a(kind.name)} write one of: {suggestion}"
        ) from None
    if quantity.dimensionality != target.dimensionality:
        found = quantity.dimensionality
        angle = ureg.Quantity(1.0, "rad").dimensionality
        if target.dimensionality == found * angle:
            raise UnitError(
                f"unit {shown!r} has no angle in it, so it is ambiguous for {_a(kind.name)}; "
                f"write one of: {suggestion}"
            )
        raise UnitError(
            f"unit {shown!r} is not a unit of {kind.name} (it measures "
            f"{_dimension_words(str(found))}); write one of: {suggestion}"
        )
    factor = float(quantity.to(target.units).magnitude)
    if not math.isfinite(factor) or factor <= 0:
        raise UnitError(f"unit {shown!r} cannot be used for {_a(kind.name)}")
    return UnitConversion(unit, kind, factor)


def to_si(value: float, unit: str, kind: QuantityKind) -> float:
    """`value` given in `unit` as the SI value of `kind` (``to_si(1, 'Hz', …)`` = 2π)."""
    return conversion(unit, kind).to_si(value)


def _dimension_words(dimensionality: str) -> str:
    return dimensionality.replace("[", "").replace("]", "") or "nothing (dimensionless)"


def _a(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"
