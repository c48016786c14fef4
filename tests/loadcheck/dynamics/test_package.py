"""`loadcheck.dynamics` loads its solver modules on first use, with the same names as before."""

from __future__ import annotations

import json
import subprocess
import sys
import types

import pytest

import loadcheck.dynamics as dynamics

PROBE = """
import json, sys
import loadcheck.dynamics as dynamics
before = sorted(m for m in sys.modules if m.startswith("loadcheck.dynamics."))
search = dynamics.peak_abs
after_peak_abs = "loadcheck.dynamics.peaks.search" in sys.modules
import loadcheck.dynamics.response
from loadcheck.dynamics import response
print(json.dumps({"before": before, "after_peak_abs": after_peak_abs,
                  "response": type(response).__name__,
                  "search": search.__module__}))
"""


def test_the_package_alone_loads_no_peak_search_and_a_name_loads_its_module():
    done = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          check=True)
    found = json.loads(done.stdout.strip().splitlines()[-1])
    assert not any(m.startswith(("loadcheck.dynamics.peaks", "loadcheck.dynamics.sweep",
                                 "loadcheck.dynamics.coast_time"))
                   for m in found["before"])
    assert found["after_peak_abs"]
    assert found["search"] == "loadcheck.dynamics.peaks.search"
    # the function `response` keeps its name although its module is called the same
    assert found["response"] == "function"


def test_every_public_name_and_submodule_is_there():
    for name in dynamics.__all__:
        assert getattr(dynamics, name) is not None
        assert name in dir(dynamics)
    assert isinstance(dynamics.response, types.FunctionType)
    assert isinstance(dynamics.peaks, types.ModuleType)
    assert dynamics.sweep.__name__ == "loadcheck.dynamics.sweep"
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        dynamics.no_such_name  # noqa: B018
