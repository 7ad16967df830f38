"""Shared fixtures: paths of the bundled models and of the shared URDF+ corpus."""

from __future__ import annotations

from importlib.metadata import entry_points
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SHARED = ROOT.parent / "shared"
URDFPLUS = SHARED / "data" / "urdfplus"


def plugin_installed() -> bool:
    """Whether mechscrew's pytest plugin is registered by its entry point (an installed mechscrew)."""
    return any(ep.value == "mechscrew.pytest_plugin" for ep in entry_points(group="pytest11"))


# pytester runs the plugin on fake repositories; the plugin itself checks models/ (see
# [tool.mechscrew] in pyproject.toml), registered here when mechscrew is not installed with it.
pytest_plugins = ["pytester"] + ([] if plugin_installed() else ["mechscrew.pytest_plugin"])


@pytest.fixture
def urdfplus_dir() -> Path:
    if not URDFPLUS.is_dir():
        pytest.skip(f"shared URDF+ corpus not found at {URDFPLUS}")
    return URDFPLUS


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--fuzz-budget N``: fuzz cases run by tests/fuzz (default 300, or MECHSCREW_FUZZ_BUDGET)."""
    parser.addoption("--fuzz-budget", type=int, default=None,
                     help="number of fuzz cases tests/fuzz runs (default 300; 10000 for the long run)")
