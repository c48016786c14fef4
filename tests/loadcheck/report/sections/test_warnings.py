"""The verdict's warnings: one statement once, with every governing case it concerns."""

from __future__ import annotations

from types import SimpleNamespace

from loadcheck.report.sections.warnings import _statement

VIEW = SimpleNamespace(code_of=lambda i: f"C{i + 1}/D1")


def test_statements_that_differ_in_numbers_are_given_once_with_the_numbers_that_differ():
    variants = [("utilisation 3.709 spreads by 12.8% when ω moves by ± 2%", [0]),
                ("utilisation 4.632 spreads by 12.7% when ω moves by ± 2%", [5, 6])]
    text = _statement(VIEW, variants)
    assert text.count("spreads by") == 1
    assert text.endswith("(C1/D1; C6/D1, C7/D1 with 4.632, 12.7)")  # the 2 % is the same


def test_a_single_statement_keeps_its_own_numbers_and_cases():
    text = _statement(VIEW, [("swing angle 12° exceeds 10°", [2, 3])])
    assert text == "swing angle 12° exceeds 10° (C3/D1, C4/D1)"
