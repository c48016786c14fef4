"""One cell's value: numbers, texts, choices, and the messages for what is not."""

from __future__ import annotations

import datetime as dt

import pytest

from loadcheck.readers.cells import (
    CellValueError,
    excel_error,
    is_empty,
    read_choice,
    read_number,
    read_option_value,
    read_text,
)


@pytest.mark.parametrize("value", [12, 12.5, -3.0, 0])
def test_numbers_are_numbers(value):
    assert read_number(value) == float(value)


@pytest.mark.parametrize(("text", "suggestion"), [
    ("12,5", "12.5"), ("-0,75", "-0.75"), ("1.234,5", "1234.5"), ("1 234,5", "1234.5"),
])
def test_a_decimal_comma_says_what_to_type(text, suggestion):
    with pytest.raises(CellValueError, match="decimal comma") as caught:
        read_number(text)
    assert f"Type the number {suggestion}" in str(caught.value)


def test_a_comma_that_may_separate_thousands_gives_both_readings():
    with pytest.raises(CellValueError) as caught:
        read_number("1,500")
    assert "Type 1.500 if the comma is a decimal comma, or 1500 if it separates thousands" \
        in str(caught.value)


@pytest.mark.parametrize(("value", "words"), [
    ("twelve", "found the text 'twelve' where a number is expected"),
    ("12.5", "stored as text"),
    (True, "found TRUE"),
    (dt.datetime(2024, 1, 1), "formatted as a date"),
    (float("inf"), "not a finite number"),
])
def test_what_is_not_a_number(value, words):
    with pytest.raises(CellValueError, match=words):
        read_number(value)


@pytest.mark.parametrize("code", ["#DIV/0!", "#REF!", "#VALUE!", "#NAME?", "#N/A", "#NUM!"])
def test_excel_error_values_are_named(code):
    message = excel_error(code, "e")
    assert message is not None and code in message and "fix the formula" in message
    with pytest.raises(CellValueError, match="Excel error"):
        read_number(code, "e")
    with pytest.raises(CellValueError, match="Excel error"):
        read_text(code, "e")


def test_texts_and_choices():
    assert read_text(" TC 12/75 ") == "TC 12/75"
    assert read_text(280) == "280" and read_text(280.0) == "280" and read_text(0.7) == "0.7"
    assert read_choice("Jerk-limited", ("rectangular", "jerk_limited")) == "jerk_limited"
    assert read_choice("trapezoid", ("rectangular", "jerk_limited")) == "trapezoid"
    assert is_empty(None) and is_empty("   ") and not is_empty(0)


def test_option_values_keep_their_type():
    assert read_option_value(1.6) == 1.6
    assert read_option_value(True) is True
    assert read_option_value(" fast ") == "fast"
