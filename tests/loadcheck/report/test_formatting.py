"""Numbers, units and names as the report prints them."""

from __future__ import annotations

import math

import pytest

from loadcheck.report.formatting import (
    axis_title,
    column_texts,
    factor,
    number,
    percent,
    quantity,
    to_display,
    unit_label,
    unit_of_field,
    xml,
)


@pytest.mark.parametrize(("value", "text"), [
    (0.0, "0"),
    (1.0, "1.000"),
    (12.345678, "12.35"),
    (-0.0012345, "\u22120.001234"),
    (12345.0, "12345"),
    (1234567.0, "1234567"),
    (12345678.0, "1.235e7"),
    (0.00001234, "1.234e-5".replace("-", "\u2212")),
    (math.nan, "n/a"),
    (math.inf, "∞"),
    (None, "–"),
])
def test_number_keeps_four_significant_digits(value, text):
    assert number(value) == text


def test_factors_have_three_decimals_as_in_the_paper():
    assert factor(1.9994) == "1.999"
    assert factor(2.0175) in ("2.017", "2.018")  # binary rounding of the last digit
    assert factor(-0.5) == "\u22120.500"
    assert factor(None) == "–"


def test_forces_and_torques_print_in_kilo_units():
    assert quantity(337.5, "N") == "0.338"  # kN: three decimals
    assert quantity(82160.0, "N·m") == "82.2"  # kN·m: one decimal
    assert quantity(400000.0, "N·m") == "400.0"
    assert quantity(0.0003308, "N") == "0.000"  # never 3.308e−7
    assert unit_label("N·m") == "kN·m"
    assert unit_label("1") == "–"
    assert to_display(2000.0, "N/m") == 2.0
    assert quantity(1.23456, "1") == "1.235"
    assert axis_title("x2", "m") == "x2 in m"
    assert axis_title("Φ5", "1") == "Φ5"


def test_margins_carry_their_sign():
    assert percent(0.0345) == "+3.5 %"
    assert percent(-0.256) == "\u221225.6 %"
    assert percent(None) == "–"


@pytest.mark.parametrize(("field", "unit"), [
    ("load_kg", "kg"), ("radius_m", "m"), ("speed_rad_s", "rad/s"),
    ("acceleration_rad_s2", "rad/s²"), ("drive_inertia_kg_m2", "kg·m²"),
    ("duration_s", "s"), ("drive_torque_limit_nm", "N·m"), ("k2_n_per_m", "N/m"),
    ("tangential_acceleration_m_s2", "m/s²"), ("phi5_assumed", ""), ("name", ""),
])
def test_units_come_from_the_field_names(field, unit):
    assert unit_of_field(field) == unit


def test_text_is_escaped_for_paragraphs():
    assert xml("a < b & c") == "a &lt; b &amp; c"


def test_a_column_of_close_values_lines_up_its_decimals():
    assert column_texts([0.0, 2.0, 20.0], "s") == ["0.00", "2.00", "20.00"]
    assert column_texts([82160.0, 164300.0], "N·m") == ["82.2", "164.3"]
    # one number of decimals per quantity, whatever the magnitudes
    assert column_texts([0.0003308, 2.5], "m") == ["0.0003", "2.5000"]
    # a unit without a fixed rule keeps its significant digits
    assert column_texts([0.0003308, 2.5], "m³") == ["0.0003308", "2.500"]
    assert column_texts([1.23456, None], "1") == ["1.235", "–"]
    assert column_texts([None, None], "m") == ["–", "–"]


def test_result_keys_print_as_symbols_by_rule():
    from loadcheck.report.formatting import symbol
    assert symbol("phi5_load") == "Φ5,load"
    assert symbol("psi_load") == "ψ_load"
    assert symbol("t_max_s") == "t_max"
    assert symbol("k2_n_per_m") == "k2"
    assert symbol("omega_r_rad_s") == "ω_r"
    assert symbol("mass_ratio") == "mass ratio"
    assert symbol("x1_at_t_max_m") == "x1 at t max"
    assert "_" not in symbol("suspension_point_deflection_m")


def test_a_column_prints_the_symbol_its_description_opens_with():
    from loadcheck.report.formatting import described_symbol
    assert described_symbol("k1 = m1·g/l (eq. 1)") == "k1"
    assert described_symbol("Φ5,s = |x2(t_max)/x2,m| on the structure") == "Φ5,s"
    assert described_symbol("a_max, the largest angular acceleration") == "a_max"
    assert described_symbol("x1(t_max), the load's swing at the worst instant") == "x1(t_max)"
    # a value, not a definition; words, not a symbol
    assert described_symbol("Φ5 = 1 on the centrifugal forces") is None
    assert described_symbol("factor on the centrifugal forces, fixed") is None
    assert described_symbol("ψ on the hoist load's inertia force") is None
    assert described_symbol("max |k1·z| = ψ_load·m1·r·a_max") is None


def test_one_symbol_per_quantity_derived_values_keep_their_base_symbol():
    from types import MappingProxyType

    from loadcheck.descriptors import CORE_NAMES
    from loadcheck.report.formatting import CORE_SYMBOLS, SYMBOLS, symbol
    assert set(CORE_SYMBOLS) <= CORE_NAMES  # the report names only the core's columns
    token = SYMBOLS.set(MappingProxyType({"phi5_structure": "Φ5,s",
                                          "phi5_load_peak": "Φ5,p,peak"}))
    try:
        assert symbol("phi5_structure") == "Φ5,s"
        assert symbol("phi5_structure_checked") == "Φ5,s,checked"
        assert symbol("phi5_load_peak_checked") == "Φ5,p,peak,checked"
        assert symbol("phi5_structure_two_mass") == "Φ5,s,two mass"
    finally:
        SYMBOLS.reset(token)
    assert symbol("x1_static_m") == "x1,m"  # the quasi-static value of eqs. 7–8
    assert symbol("x2_static_m") == "x2,m"
    assert symbol("suspension_point_deflection_m") == "x2,des"
    assert symbol("load_swing_angle_rad") == "θ_load"  # the unit ending goes, too


def test_input_paths_read_as_engineering_words():
    from loadcheck.report.formatting import plain_words
    assert plain_words("analysis.duration_s = 60 s does not hold") == \
        "time window of the analysis = 60 s does not hold"
    assert plain_words("(design.static_acceleration_basis; ω̇ as stated)") == \
        "(stated basis; ω̇ as stated)"
    assert plain_words("the choice method_options['iso8686-1:2012'].phi5 if higher") == \
        "the choice iso8686-1:2012's method option Φ5 if higher"
    # file names are not input paths; an unknown field reads as its words
    assert plain_words("read example-crane.xlsx and crane.json") == \
        "read example-crane.xlsx and crane.json"
    assert "_" not in plain_words("see masses.counterweight_mass_kg")
