"""Units at the reader boundary: a curated vocabulary, pint behind it, Hz a cycle frequency."""

from __future__ import annotations

import math

import pint
import pytest
from hypothesis import given
from hypothesis import strategies as st

from loadcheck import units
from loadcheck.units import (
    ANGULAR_ACCELERATION,
    ANGULAR_SPEED,
    LENGTH,
    MASS,
    MOMENT_OF_INERTIA,
    NATURAL_FREQUENCY,
    QUANTITY_KINDS,
    RATIO,
    TIME,
    TORQUE,
    UnitError,
    split_unit,
    to_si,
)


def test_one_hertz_natural_frequency_is_two_pi_radians_per_second():
    assert to_si(1.0, "Hz", NATURAL_FREQUENCY) == pytest.approx(6.2832, abs=5e-5)
    assert to_si(1.0, "Hz", NATURAL_FREQUENCY) == pytest.approx(2 * math.pi, rel=1e-15)


def test_plain_pint_would_not_add_the_two_pi():
    """Why loadcheck defines Hz itself: pint's default hertz → rad/s has factor 1."""
    plain = pint.UnitRegistry()
    assert plain.Quantity(1.0, "Hz").to("rad/s").magnitude == pytest.approx(1.0)


def test_angular_frequency_in_rad_s_is_kept():
    assert to_si(1.9729, "rad/s", NATURAL_FREQUENCY) == 1.9729


@pytest.mark.parametrize(
    ("value", "unit", "kind", "expected"),
    [
        (12.0, "t", MASS, 12000.0),
        (12.0, "to", MASS, 12000.0),  # German abbreviation of Tonne
        (12.0, "tonne", MASS, 12000.0),
        (12.0, "Tonnen", MASS, 12000.0),
        (12.0, "metric ton", MASS, 12000.0),
        (12.0, "mt", MASS, 12000.0),  # metric tonne, never millitonne
        (12.0, "MT", MASS, 12000.0),
        (12000.0, "kg", MASS, 12000.0),
        (750.0, "mm", LENGTH, 0.75),
        (75.0, "cm", LENGTH, 0.75),
        (75.0, "m", LENGTH, 75.0),
        (1.0, "rpm", ANGULAR_SPEED, 2 * math.pi / 60),
        (1.0, "U/min", ANGULAR_SPEED, 2 * math.pi / 60),  # Umdrehungen pro Minute
        (1.0, "1/min", ANGULAR_SPEED, 2 * math.pi / 60),
        (1.0, "min^-1", ANGULAR_SPEED, 2 * math.pi / 60),
        (1.0, "°/s", ANGULAR_SPEED, math.pi / 180),
        (1.0, "deg/s", ANGULAR_SPEED, math.pi / 180),
        (1.0, "º/s", ANGULAR_SPEED, math.pi / 180),  # the ordinal sign, typed for °
        (1.0, "deg/sec", ANGULAR_SPEED, math.pi / 180),
        (1.0, "Grad/s", ANGULAR_SPEED, math.pi / 180),  # German Grad = degree
        (0.0105, "rad/s", ANGULAR_SPEED, 0.0105),
        (0.0015, "rad/s²", ANGULAR_ACCELERATION, 0.0015),
        (0.0015, "rad/s^2", ANGULAR_ACCELERATION, 0.0015),
        (1.0, "°/s²", ANGULAR_ACCELERATION, math.pi / 180),
        (1.0, "Grad/s²", ANGULAR_ACCELERATION, math.pi / 180),
        (1.0, "rad/s**2", ANGULAR_ACCELERATION, 1.0),
        (450.0, "t·m²", MOMENT_OF_INERTIA, 450000.0),
        (1.0, "kg*m^2", MOMENT_OF_INERTIA, 1.0),
        (400.0, "kN·m", TORQUE, 400000.0),
        (400.0, "kNm", TORQUE, 400000.0),
        (400.0, "kN*m", TORQUE, 400000.0),
        (1.0, "N m", TORQUE, 1.0),
        (1.0, "Nm", TORQUE, 1.0),
        (0.4, "MN·m", TORQUE, 400000.0),
        (2.0, "min", TIME, 120.0),
        (5.0, "%", RATIO, 0.05),
        (1.5, "-", RATIO, 1.5),
        (1.5, "", RATIO, 1.5),
    ],
)
def test_accepted_units_convert_to_si(value, unit, kind, expected):
    assert to_si(value, unit, kind) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("kind", [ANGULAR_SPEED, NATURAL_FREQUENCY])
def test_a_frequency_without_an_angle_is_refused_as_ambiguous(kind):
    with pytest.raises(UnitError, match=r"no angle.*ambiguous"):
        to_si(1.0, "1/s", kind)


def test_angular_acceleration_needs_an_angle_too():
    with pytest.raises(UnitError, match="no angle"):
        to_si(1.0, "1/s²", ANGULAR_ACCELERATION)


@pytest.mark.parametrize(("unit", "kind", "reason"), [
    ("ton", MASS, "short ton is 907 kg"),
    ("tons", MASS, "long ton"),
    ("1/s", NATURAL_FREQUENCY, "cycles or radians per second"),
    ("1/s", ANGULAR_SPEED, "cycles or radians per second"),
    ("grad/s", ANGULAR_SPEED, "gon"),
    ("Hz", ANGULAR_SPEED, "revolutions per second"),
])
def test_ambiguous_spellings_are_refused_with_why(unit, kind, reason):
    with pytest.raises(UnitError, match="ambiguous") as caught:
        to_si(1.0, unit, kind)
    assert reason in str(caught.value)


@pytest.mark.parametrize(("unit", "kind"), [
    ("Mm", LENGTH),     # megametre: the case of mm matters
    ("mNm", TORQUE),    # millinewton metre
    ("kHz", NATURAL_FREQUENCY),
    ("lbs", MASS),
    ("Gs", TIME),
    ("grad", ANGULAR_SPEED),
])
def test_spellings_outside_the_vocabulary_are_refused_with_the_list(unit, kind):
    """pint would read these (and "mt" as millitonnes, "Grad/s" as gigaradians per
    second); the vocabulary does not."""
    with pytest.raises(UnitError, match="write one of: ") as caught:
        to_si(1.0, unit, kind)
    assert ", ".join(units.accepted_units(kind)) in str(caught.value)


def test_pint_alone_would_misread_the_spellings_the_vocabulary_fixes():
    ureg = units.registry()
    assert ureg.Quantity(1.0, "mt").to("kg").magnitude == pytest.approx(1.0)  # millitonne
    assert ureg.Quantity(1.0, "Grad/s").to("rad/s").magnitude == pytest.approx(1e9)
    assert to_si(1.0, "mt", MASS) == 1000.0
    assert to_si(1.0, "Grad/s", ANGULAR_SPEED) == pytest.approx(math.pi / 180)


def test_every_spelling_of_the_vocabulary_converts_through_pint():
    for kind in QUANTITY_KINDS:
        for spelling in units.accepted_units(kind):
            assert units.conversion(spelling, kind).factor > 0, (kind.name, spelling)


def test_a_unit_of_the_wrong_quantity_names_what_it_measures():
    with pytest.raises(UnitError, match=r"'m' is not a unit of mass \(it measures length\)"):
        to_si(1.0, "m", MASS)
    with pytest.raises(UnitError, match="not a unit of length"):
        to_si(1.0, "kg", LENGTH)


def test_an_unknown_unit_suggests_units_that_would_do():
    with pytest.raises(UnitError, match=r"unknown unit 'tonnes metric' for a mass; "
                       r"write one of: kg, t, to, tonne"):
        to_si(1.0, "tonnes metric", MASS)


def test_no_unit_for_a_dimensioned_quantity_is_an_error():
    with pytest.raises(UnitError, match="no unit given for a mass"):
        to_si(1.0, "", MASS)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Mass [t]", ("Mass", "t")),
        ("ω1 [Hz]", ("ω1", "Hz")),
        ("Speed (rpm)", ("Speed", "rpm")),
        ("  Drive inertia   [t·m²] ", ("Drive inertia", "t·m²")),
        ("Name", ("Name", None)),
        ("Damping ratio [-]", ("Damping ratio", "-")),
    ],
)
def test_split_unit(text, expected):
    assert split_unit(text) == expected


def test_every_kind_converts_its_own_si_unit_with_factor_one():
    for kind in QUANTITY_KINDS:
        assert units.conversion(kind.si_label, kind).factor == 1.0
        for example in kind.examples:
            assert units.conversion(example, kind).factor > 0


@given(st.floats(min_value=1e-6, max_value=1e6, allow_nan=False),
       st.sampled_from([("t", MASS), ("rpm", ANGULAR_SPEED), ("Hz", NATURAL_FREQUENCY),
                        ("°/s²", ANGULAR_ACCELERATION), ("mm", LENGTH), ("kN·m", TORQUE)]))
def test_from_si_undoes_to_si(value, unit_kind):
    unit, kind = unit_kind
    convert = units.conversion(unit, kind)
    assert convert.to_si(convert.from_si(value)) == pytest.approx(value, rel=1e-12)
