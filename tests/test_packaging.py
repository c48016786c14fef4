"""Packaging: nothing generic in site-packages, data files installed, README commands."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def test_only_the_loadcheck_name_is_installed():
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    packages = project["tool"]["setuptools"]["packages"]
    assert all(p == "loadcheck" or p.startswith("loadcheck.") for p in packages)
    top_level = importlib.metadata.distribution("loadcheck").read_text("top_level.txt")
    if top_level is not None:
        assert top_level.split() == ["loadcheck"]


def test_every_source_package_is_listed():
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(project["tool"]["setuptools"]["packages"])
    for init in (REPO / "loadcheck").rglob("__init__.py"):
        name = ".".join(init.parent.relative_to(REPO).parts)
        assert name in listed, f"{name} is missing from [tool.setuptools] packages"


def test_data_folders_are_installed_under_loadcheck():
    assert resources.files("loadcheck.standards").joinpath("iso8686-3_2018.toml").is_file()
    assert resources.files("loadcheck.templates").joinpath("example-crane.json").is_file()


def test_console_script():
    (script,) = [ep for ep in importlib.metadata.entry_points(group="console_scripts")
                 if ep.name == "loadcheck"]
    assert script.value == "loadcheck.cli:main"


def test_readme_starts_with_two_commands():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = text.split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [line for line in block.splitlines() if line.strip()]
    assert len(commands) == 2
    assert "loadcheck demo" in commands[0] and "pytest" in commands[1]
    assert text.index("```sh") < text.index("\n## ") if "\n## " in text else True


def test_ruff_is_clean():
    result = subprocess.run([sys.executable, "-m", "ruff", "check", str(REPO)],
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stdout + result.stderr
