"""Every hook is documented (when it runs, what it returns, firstresult) and exercised."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

from loadcheck import hookspecs
from loadcheck.plugin_manager import new_manager

HOOKS = sorted(name for name in dir(hookspecs) if name.startswith("loadcheck_"))
REPO = Path(__file__).resolve().parents[2]


def test_there_are_hooks():
    assert {"loadcheck_register_methods", "loadcheck_register_readers"} <= set(HOOKS)


@pytest.mark.parametrize("name", HOOKS)
def test_hook_is_a_documented_spec(name):
    spec = getattr(hookspecs, name)
    doc = inspect.getdoc(spec) or ""
    assert "Called" in doc, f"{name}: say when it is called"
    assert ":return:" in doc, f"{name}: say what it returns"
    assert "firstresult" in doc, f"{name}: say whether it is firstresult"
    opts = getattr(spec, f"{hookspecs.PROJECT_NAME}_spec")
    assert bool(opts.get("firstresult")) == ("(``firstresult``)" in doc
                                             and "not ``firstresult``" not in doc)


@pytest.mark.parametrize("name", HOOKS)
def test_hook_is_registered_with_pluggy(name):
    assert getattr(new_manager().hook, name).spec is not None


@pytest.mark.parametrize("name", HOOKS)
def test_hook_is_implemented_and_tested_somewhere(name):
    sources = [p.read_text(encoding="utf-8") for p in (REPO / "tests").rglob("*.py")]
    impls = [p.read_text(encoding="utf-8") for p in (REPO / "plugins").rglob("*.py")]
    impls += [p.read_text(encoding="utf-8") for p in (REPO / "loadcheck").rglob("*.py")
              if p.name != "hookspecs.py"]
    assert any(f"def {name}(" in text for text in impls + sources), f"{name}: no implementation"
    assert any(name in text for text in sources if "test_hookspecs" not in text), \
        f"{name}: no test mentions it"
