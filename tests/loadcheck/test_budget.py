"""The budget's picture of the engine stays the engine's."""

import numpy as np

from loadcheck import budget, engine
from loadcheck.configurations import configurations_of
from loadcheck.crane import CraneDefinition


def test_the_budget_counts_the_chunks_the_engine_hands_out():
    assert budget.CHUNK_CASES == engine.CHUNK_CASES


def _continuous_example(example_data, radii):
    """The example with a working range of `radii` radii only and continuous t_B."""
    import json as _json

    data = _json.loads(_json.dumps(example_data))
    data["configurations"] = []
    data["working_range"]["radii_m"] = [5.0 + 70.0 * k / (radii - 1) for k in range(radii)]
    data["analysis"].pop("coast_time_search", None)
    return CraneDefinition.model_validate(data)


def test_a_continuous_search_gets_chunks_that_bound_its_grid(example_data):
    """The engine's chunks keep the continuous search's grid rows in flight within
    `RUN_ROWS_IN_FLIGHT`; a few listed t_B keep the full chunk."""
    crane = _continuous_example(example_data, 80)
    chunk = budget.run_chunk_cases(crane)
    grid = budget._run_cost(crane, configurations_of(crane)).grid
    assert 64 <= chunk < budget.CHUNK_CASES
    assert chunk * float(np.mean(grid)) <= budget.RUN_ROWS_IN_FLIGHT
    assert (chunk + 1) * float(np.mean(grid)) > budget.RUN_ROWS_IN_FLIGHT
    discrete = {**example_data, "analysis": {**example_data["analysis"],
                                             "coast_time_search": "discrete"}}
    listed = CraneDefinition.model_validate(discrete)  # the 11 listed t_B alone
    assert budget.run_chunk_cases(listed) == budget.CHUNK_CASES


def test_the_engine_hands_out_the_budgets_chunks(example_data, monkeypatch):
    """Every case is evaluated once, in chunks of `budget.run_chunk_cases` cases."""
    import json as _json

    from loadcheck.readers.json_reader import parse_json
    from loadcheck.testing import load_registry

    data = _json.loads(_json.dumps(example_data))
    data["drives"] = data["drives"][:1]
    monkeypatch.setattr(budget, "run_chunk_cases", lambda crane, configurations=None: 50)
    seen: list[int] = []
    original = engine.evaluate_cases

    def counting(method, cases):
        if method.id == "iso8686-3:2018":
            seen.append(len(cases))
        return original(method, cases)

    monkeypatch.setattr(engine, "evaluate_cases", counting)
    loaded = parse_json(_json.dumps(data).encode(), "crane.json")
    summary = engine.run(loaded, load_registry(), ["iso8686-3:2018"])
    cases = len(summary.cases.configuration)
    assert cases > 100
    assert seen == [50] * (cases // 50) + ([cases % 50] if cases % 50 else [])
    assert all(s == "ok" for s in summary.results[0].status)


def test_methods_that_search_no_coast_times_cost_a_record_only(example_data):
    crane = _continuous_example(example_data, 15)
    ids = ["iso8686-3:2018", "stoelzner2020"]
    every = budget.estimate(crane, ids)  # not told: both counted as searching
    told = budget.estimate(crane, ids, searching=["stoelzner2020"])
    alone = budget.estimate(crane, ["stoelzner2020"], searching=["stoelzner2020"])
    none = budget.estimate(crane, ids, searching=[])
    assert every.work > told.work > alone.work > none.work
    # the rigid method adds its records only, far less than a search
    assert told.work - alone.work < 0.05 * (alone.work - none.work)


def test_the_searching_methods_are_those_honouring_coast_times():
    from loadcheck.testing import load_registry

    registry = load_registry()
    selected = engine.select_methods(registry, None)
    found = engine.searching_methods(selected)
    assert "stoelzner2020" in found and "fem1001:1998" in found
    assert "iso8686-3:2018" not in found and "iso8686-1:2012" not in found


def test_the_estimated_evaluations_are_those_the_searches_count(example_data, monkeypatch):
    """The estimate's t_B evaluations (grid, listed t_B and refinement of each search:
    the vibration model's four, FEM 1.001's one) against those the run's methods count in
    their provenance, on a continuous working range: within 20 %."""
    import json as _json

    from loadcheck.readers.json_reader import parse_json
    from loadcheck.testing import load_registry

    monkeypatch.setenv("LOADCHECK_SOLVER", "numpy")
    crane = _continuous_example(example_data, 2)
    registry = load_registry()
    selected = engine.select_methods(registry)
    estimated = budget.estimate(crane, [r.descriptor.id for r in selected],
                                searching=engine.searching_methods(selected)).evaluations
    loaded = parse_json(_json.dumps(crane.model_dump(mode="json")).encode(), "crane.json")
    summary = engine.run(loaded, registry)
    counted = sum(n for m in summary.methods for n in m.peak_search.values())
    assert counted > 10_000
    assert 0.8 < counted / estimated < 1.25


def test_a_run_estimated_above_the_threshold_takes_the_compiled_search(example_data,
                                                                       monkeypatch):
    """The engine's choice of the solver by the run's estimated evaluations: the bundled
    example (the demo) stays below `budget.RUN_COMPILED_FROM_EVALUATIONS`, a large
    working range is above it and prefers the compiled search for every search."""
    from loadcheck.dynamics import solver
    from loadcheck.testing import load_registry

    monkeypatch.delenv("LOADCHECK_SOLVER", raising=False)
    selected = engine.select_methods(load_registry())
    example = CraneDefinition.model_validate(example_data)
    large = _continuous_example(example_data, 60)
    ids = [r.descriptor.id for r in selected]
    searching = engine.searching_methods(selected)
    assert (budget.estimate(example, ids, searching=searching).evaluations
            < budget.RUN_COMPILED_FROM_EVALUATIONS
            <= budget.estimate(large, ids, searching=searching).evaluations)
    with engine._solver_for(example, selected):
        assert solver.choose(1000) == "numpy"
    with engine._solver_for(large, selected):
        assert solver.choose(1000) == "compiled"
    assert solver.choose(1000) == "numpy"


def test_a_run_on_the_compiled_path_is_estimated_at_that_paths_cost(example_data,
                                                                   monkeypatch):
    """Above the threshold (or with ``LOADCHECK_SOLVER=compiled``) the t_B searches cost
    `budget.COMPILED_EVALUATION_S` each and numba's start once; forced to numpy, the numpy
    path's `budget.EVALUATION_S`; the evaluations and the memory are the same."""
    from loadcheck.testing import load_registry

    selected = engine.select_methods(load_registry())
    ids = [r.descriptor.id for r in selected]
    searching = engine.searching_methods(selected)
    large = _continuous_example(example_data, 60)
    found = {}
    for path in (None, "numpy", "compiled"):
        if path is None:
            monkeypatch.delenv("LOADCHECK_SOLVER", raising=False)
        else:
            monkeypatch.setenv("LOADCHECK_SOLVER", path)
        found[path] = budget.estimate(large, ids, searching=searching)
    assert found[None].compiled and found["compiled"].compiled and not found["numpy"].compiled
    assert found[None].work == found["compiled"].work
    assert found[None].evaluations == found["numpy"].evaluations
    assert found[None].memory_bytes == found["numpy"].memory_bytes
    saved = (found["numpy"].seconds - found[None].seconds) / found[None].evaluations
    # each evaluation cheaper by the difference of the two costs (at least: longer windows
    # cost both more), less numba's start
    assert saved >= (budget.EVALUATION_S - budget.COMPILED_EVALUATION_S
                     - budget.COMPILED_START_S / found[None].evaluations) * (1 - 1e-9)
    assert "compiled search" in found[None].describe()
    example = CraneDefinition.model_validate(example_data)
    monkeypatch.delenv("LOADCHECK_SOLVER", raising=False)
    assert not budget.estimate(example, ids, searching=searching).compiled
