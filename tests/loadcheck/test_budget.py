"""The budget's picture of the engine stays the engine's."""

from loadcheck import budget, engine


def test_the_budget_counts_the_chunks_the_engine_hands_out():
    assert budget.CHUNK_CASES == engine.CHUNK_CASES
