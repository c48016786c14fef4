"""Error messages: every problem on its own line, with its location; exit codes."""

from __future__ import annotations

from loadcheck.errors import InputError, OutputError, PluginError, Problem, UsageError


def test_input_error_lists_every_problem():
    error = InputError("crane.xlsx", [Problem("'Masses'!C7", "must be greater than 0"),
                                      Problem("", "the file is damaged")])
    assert str(error).splitlines() == [
        "crane.xlsx: 2 problems found",
        "  - 'Masses'!C7: must be greater than 0",
        "  - the file is damaged",
    ]


def test_exit_codes_are_distinct():
    codes = [InputError("f", []).exit_code, UsageError("u").exit_code,
             PluginError("p").exit_code, OutputError("o").exit_code]
    assert codes == [2, 2, 3, 5]
