"""The plugin manager: entry points of other distributions, broken plugins, duplicates."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from loadcheck import hookimpl
from loadcheck.descriptors import MethodDescriptor
from loadcheck.errors import PluginError
from loadcheck.plugin_manager import load_plugins
from loadcheck.results import CaseResult

THIRD_PARTY_PLUGIN = '''
from loadcheck import hookimpl
from loadcheck.descriptors import MethodDescriptor
from loadcheck.results import CaseResult, Factor


def evaluate(case):
    phi = Factor(value=1.25, description="a third party's factor",
                 source_document="Third Party Rules 2026", clause="§1")
    return CaseResult(configuration=case.configuration.name, drive=case.drive.name,
                      method="thirdparty:2026", factors={"phi5_inertia": phi},
                      governing_factors=["phi5_inertia"], clauses=["§1"])


@hookimpl
def loadcheck_register_methods(register):
    register(MethodDescriptor(id="thirdparty:2026", standard="Third Party Rules",
                              edition="2026", title="A method from outside the package",
                              clauses=("§1",), evaluate=evaluate))
'''


def make_distribution(site: Path, dist: str, version: str, entry_points: dict[str, str],
                      modules: dict[str, str]) -> Path:
    """A distribution as pip would leave it: modules plus a dist-info with entry points."""
    site.mkdir(parents=True, exist_ok=True)
    for name, source in modules.items():
        (site / f"{name}.py").write_text(textwrap.dedent(source), encoding="utf-8")
    info = site / f"{dist.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n", encoding="utf-8")
    lines = ["[loadcheck]", *(f"{k} = {v}" for k, v in entry_points.items())]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return site


@pytest.fixture
def third_party_site(tmp_path, monkeypatch) -> Path:
    site = make_distribution(
        tmp_path / "site", "loadcheck-thirdparty", "1.2.3",
        {"thirdparty": "thirdparty_plugin"}, {"thirdparty_plugin": THIRD_PARTY_PLUGIN})
    monkeypatch.syspath_prepend(str(site))
    return site


def test_builtin_plugins_come_through_the_entry_point_group():
    registry = load_plugins()
    assert {"rigid_body", "json_reader"} <= set(registry.plugins)
    origin = registry.plugins["rigid_body"]
    assert origin.distribution == "loadcheck" and origin.version
    assert registry.readers["json"].origin.name == "json_reader"
    assert registry.errors == []


def test_external_distribution_is_picked_up(third_party_site):
    registry = load_plugins()
    method = registry.methods["thirdparty:2026"]
    assert method.origin.name == "thirdparty"
    assert (method.origin.distribution, method.origin.version) == ("loadcheck-thirdparty",
                                                                   "1.2.3")
    assert "iso8686-3:2018" in registry.methods  # the built-ins are still there
    info = {p.name: p for p in registry.plugin_infos()}["thirdparty"]
    assert info.methods == ["thirdparty:2026"] and info.version == "1.2.3"


def test_plugin_failing_at_import_is_reported_and_skipped(tmp_path, monkeypatch):
    site = make_distribution(tmp_path / "site", "broken-plugin", "0.1",
                             {"broken": "broken_plugin"},
                             {"broken_plugin": "raise RuntimeError('cannot find licence')"})
    monkeypatch.syspath_prepend(str(site))
    registry = load_plugins(strict=False)
    assert "iso8686-3:2018" in registry.methods
    assert "broken" not in registry.plugins
    (message,) = registry.errors
    assert "'broken'" in message and "broken-plugin 0.1" in message
    assert "RuntimeError: cannot find licence" in message


def test_strict_mode_makes_a_failing_plugin_fatal(tmp_path, monkeypatch):
    site = make_distribution(tmp_path / "site", "broken-plugin", "0.1",
                             {"broken": "broken_plugin"},
                             {"broken_plugin": "import does_not_exist_anywhere"})
    monkeypatch.syspath_prepend(str(site))
    with pytest.raises(PluginError, match=r"'broken'.*ModuleNotFoundError"):
        load_plugins(strict=True)
    monkeypatch.setenv("LOADCHECK_STRICT_PLUGINS", "1")
    with pytest.raises(PluginError):
        load_plugins()


class _RaisesInRegistration:
    @hookimpl
    def loadcheck_register_methods(self, register):
        raise KeyError("missing table")


def test_plugin_failing_in_registration_is_skipped():
    registry = load_plugins(extra_plugins=[("flaky", _RaisesInRegistration())])
    assert "flaky" not in registry.plugins
    assert any("'flaky' failed to register" in e and "KeyError" in e for e in registry.errors)
    assert registry.manager.get_plugin("flaky") is None


def _method_plugin(method_id: str):
    class Plugin:
        @hookimpl
        def loadcheck_register_methods(self, register):
            register(MethodDescriptor(id=method_id, standard="S", edition="1", title="t",
                                      clauses=(), evaluate=lambda case: CaseResult(
                                          configuration="", drive="", method=method_id)))

    return Plugin()


def test_duplicate_method_id_names_both_plugins():
    with pytest.raises(PluginError) as info:
        load_plugins(extra_plugins=[("copycat", _method_plugin("iso8686-3:2018"))])
    assert "'rigid_body'" in str(info.value) and "'copycat'" in str(info.value)


def test_register_refuses_what_is_not_a_descriptor():
    class Wrong:
        @hookimpl
        def loadcheck_register_methods(self, register):
            register({"id": "x:1"})

    registry = load_plugins(extra_plugins=[("wrong", Wrong())])
    assert any("expects a MethodDescriptor" in e for e in registry.errors)


def _cli(*args: str, env_extra: dict[str, str] | None = None, cwd: Path | None = None):
    env = {**os.environ, **(env_extra or {})}
    return subprocess.run([sys.executable, "-m", "loadcheck.cli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=120)


def test_cli_lists_and_runs_the_external_plugin(third_party_site, tmp_path):
    env = {"PYTHONPATH": os.pathsep.join([str(third_party_site), *sys.path])}
    listing = _cli("plugins", env_extra=env)
    assert listing.returncode == 0, listing.stderr
    line = [row for row in listing.stdout.splitlines() if row.startswith("thirdparty:2026")]
    assert line and "loadcheck-thirdparty 1.2.3" in line[0]
    out = tmp_path / "r.json"
    example = Path(__file__).resolve().parents[2] / "templates" / "example-crane.json"
    run = _cli("run", str(example), "--method", "thirdparty:2026", "--json", str(out),
               env_extra=env)
    assert run.returncode == 0, run.stderr
    assert '"method": "thirdparty:2026"' in out.read_text(encoding="utf-8")


def test_cli_reports_a_broken_plugin_and_goes_on(tmp_path):
    site = make_distribution(tmp_path / "site", "broken-plugin", "0.1",
                             {"broken": "broken_plugin"}, {"broken_plugin": "1/0"})
    env = {"PYTHONPATH": os.pathsep.join([str(site), *sys.path])}
    listing = _cli("plugins", env_extra=env)
    assert listing.returncode == 0
    assert "warning: plugin 'broken'" in listing.stderr and "ZeroDivisionError" in listing.stderr
    assert "iso8686-3:2018" in listing.stdout
    strict = _cli("plugins", "--strict-plugins", env_extra=env)
    assert strict.returncode == 3 and "Traceback" not in strict.stderr


def test_readers_are_registered_through_loadcheck_register_readers(tmp_path):
    from loadcheck.descriptors import ReaderDescriptor
    from loadcheck.inputs import find_reader

    class CsvPlugin:
        @hookimpl
        def loadcheck_register_readers(self, register):
            register(ReaderDescriptor(id="acme-csv", title="ACME crane sheet",
                                      suffixes=(".acme",), read=lambda path, options: None))

    registry = load_plugins(extra_plugins=[("acme", CsvPlugin())])
    assert registry.readers["acme-csv"].origin.name == "acme"
    assert find_reader(tmp_path / "crane.acme", registry).descriptor.id == "acme-csv"
    info = {p.name: p for p in registry.plugin_infos()}["acme"]
    assert info.readers == ["acme-csv"]
