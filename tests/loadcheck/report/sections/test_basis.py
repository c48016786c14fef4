"""The design basis's assumptions: what the coast-time search covered, in words."""

from __future__ import annotations

from loadcheck.report.sections.basis import _coast_times


def test_the_continuous_search_names_the_interval_it_covers():
    text = _coast_times([0.0, 2.0, 20.0], "continuous")
    assert "the worst anywhere from 0 to 20 s" in text
    assert "listed 0, 2, 20 s" in text


def test_the_discrete_search_says_only_the_listed_values_count():
    text = _coast_times([0.0, 2.0, 20.0], "discrete")
    assert "the listed 0, 2, 20 s only" in text and "anywhere" not in text


def test_one_listed_value_leaves_nothing_between_to_search():
    assert "anywhere" not in _coast_times([4.0], "continuous")
    assert "(continuous search)" in _coast_times([4.0], "continuous")
