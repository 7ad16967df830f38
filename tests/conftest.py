"""Shared fixtures: paths of the bundled models and of the shared URDF+ corpus; every JSON output validated.

Each test runs with the JSON writers (``report``, ``sweep_report``, ``sample_report``,
``suggest_report`` ``to_dict`` and ``export.to_pinocchio``) wrapped so that whatever they
return is checked against the shipped JSON Schema (``mechscrew.report.schemas``): a field added
to an output without its schema, or a value of the wrong type, fails the test that made it.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Iterator
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import pytest

from mechscrew.design import export
from mechscrew.report import check as report
from mechscrew.report import sample as sample_report
from mechscrew.report import schemas
from mechscrew.report import suggest as suggest_report
from mechscrew.report import sweep as sweep_report

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SHARED = ROOT.parent / "shared"
URDFPLUS = SHARED / "data" / "urdfplus"


def plugin_installed() -> bool:
    """Whether mechscrew's pytest plugin is registered by its entry point (an installed mechscrew)."""
    return any(ep.value == "mechscrew.ci.pytest_plugin" for ep in entry_points(group="pytest11"))


# pytester runs the plugin on fake repositories; the plugin itself checks models/ (see
# [tool.mechscrew] in pyproject.toml), registered here when mechscrew is not installed with it.
pytest_plugins = ["pytester"] + ([] if plugin_installed() else ["mechscrew.ci.pytest_plugin"])


@pytest.fixture
def urdfplus_dir() -> Path:
    if not URDFPLUS.is_dir():
        pytest.skip(f"shared URDF+ corpus not found at {URDFPLUS}")
    return URDFPLUS


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--fuzz-budget N``: fuzz cases run by tests/fuzz (default 300, or MECHSCREW_FUZZ_BUDGET)."""
    parser.addoption("--fuzz-budget", type=int, default=None,
                     help="number of fuzz cases tests/fuzz runs (default 300; 10000 for the long run)")


def _validated(write: Callable[..., Any], text: bool) -> Callable[..., Any]:
    @functools.wraps(write)
    def checked(*args: Any, **kwargs: Any) -> Any:
        out = write(*args, **kwargs)
        # What a reader of the JSON text gets (tuples as arrays); NaN or infinity is no JSON.
        schemas.validate(json.loads(out if text else json.dumps(out, allow_nan=False)))
        return out

    return checked


@pytest.fixture(autouse=True)
def _json_outputs_follow_their_schemas(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    for module in (report, sweep_report, sample_report, suggest_report):
        monkeypatch.setattr(module, "to_dict", _validated(module.to_dict, text=False))
    monkeypatch.setattr(export, "to_pinocchio", _validated(export.to_pinocchio, text=True))
    yield
