"""Make the worked example importable and its entry point findable without installing it.

``src/`` goes on ``sys.path`` at once: importing the plugin module registers nothing, so
the rest of a test session is not affected. The entry point (a temporary ``*.dist-info``
folder written from this project's pyproject.toml) is on ``sys.path`` only inside the
fixture `entry_point_on_path`: outside it, loadcheck does not see the plugin.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from loadcheck.testing import UninstalledDistribution, uninstalled_distribution

PROJECT = Path(__file__).resolve().parents[1]
SOURCE = PROJECT / "src"

if str(SOURCE) not in sys.path:
    sys.path.insert(0, str(SOURCE))


@pytest.fixture
def entry_point_on_path(tmp_path: Path) -> Iterator[UninstalledDistribution]:
    """The example distribution as pip would leave it, found through ``sys.path`` only."""
    dist = uninstalled_distribution(PROJECT, tmp_path / "site")
    with dist.on_sys_path():
        yield dist
