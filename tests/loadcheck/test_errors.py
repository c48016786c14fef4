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


def test_terminal_text_escapes_control_and_bidi_characters():
    from loadcheck.errors import terminal_text

    shown = terminal_text("ACME\x1b[31m red\u202eevil\x07\nnext line, Φ5 = 1.5 ü")
    assert shown == "ACME\\x1b[31m red\\u202eevil\\x07\nnext line, Φ5 = 1.5 ü"
    assert terminal_text("plain Φ5") == "plain Φ5"


def test_the_time_limit_is_not_an_exception_a_case_handler_would_catch():
    from loadcheck.errors import TimeLimitExceeded

    try:
        try:
            raise TimeLimitExceeded(5)
        except Exception:  # what a per-case handler does
            raise AssertionError("caught as a case failure") from None
    except TimeLimitExceeded as exc:
        assert exc.exit_code == 7 and "5 s" in str(exc)
