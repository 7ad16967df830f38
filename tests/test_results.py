"""The columns every per-configuration result shares (mechscrew.analysis.results)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew.analysis import driver
from mechscrew.analysis.results import COUNTS, ConfiguredColumns, CountColumns, mobility_of

from .conftest import MODELS


def _columns(**extra: np.ndarray) -> dict[str, np.ndarray]:
    return {"net_freedom": np.array([2, 1, -1, 3]), "redundant_constraints": np.array([0, 3, -1, 1]),
            "idle": np.array([1, 0, -1, 3]), "locked_remaining": np.array([0, 0, -1, 0]), **extra}


def test_mobility_is_net_freedom_less_idle_and_minus_one_where_the_counts_are() -> None:
    counts = CountColumns(**_columns())
    assert counts.mobility.tolist() == [1, 1, -1, 0] and not counts.mobility.flags.writeable
    assert counts.mobility is counts.mobility  # computed once
    assert mobility_of(np.array([4]), np.array([1])).tolist() == [3]


def test_open_is_not_closed_with_a_finite_residual() -> None:
    result = ConfiguredColumns(**_columns(), q=np.zeros((4, 2)), closed=np.array([True, False, False, True]),
                               residual=np.array([1e-12, 0.3, np.nan, 1e-13]))
    assert len(result) == 4 and result.open.tolist() == [False, True, False, False]


def test_every_per_configuration_result_has_the_count_columns() -> None:
    for kind in (mechscrew.StackResult, mechscrew.Samples, mechscrew.Sweep, mechscrew.WorkspaceMap):
        assert issubclass(kind, CountColumns), kind
    assert all(issubclass(kind, ConfiguredColumns) for kind in (mechscrew.Samples, mechscrew.Sweep,
                                                                 mechscrew.WorkspaceMap))
    assert COUNTS == ("net_freedom", "redundant_constraints", "idle", "locked_remaining")


def test_sample_sweep_and_map_agree_on_the_four_bar_counts(tmp_path: Path) -> None:
    """The same configurations through the three drivers: the same counts, mobility included."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    crank = np.linspace(0.0, 0.6, 4)
    swept = mechscrew.sweep(model, {"O": crank})
    sampled = mechscrew.sample(model, np.asarray(swept.q), close=True, actuated=("O",))  # as the sweep drives it
    mapped = mechscrew.workspace_map(model, {"O": crank})
    for key in (*COUNTS, "mobility"):
        assert np.array_equal(getattr(swept, key), getattr(sampled, key)), key
        assert np.array_equal(getattr(swept, key), getattr(mapped, key)), key
    assert swept.mobility.tolist() == [1, 1, 1, 1]
    stack = driver.Setup(model, actuated=("O",)).pipeline().evaluate(np.asarray(swept.q))
    assert stack.counts(0) == {key: int(getattr(swept, key)[0]) for key in COUNTS}
    assert np.array_equal(stack.mobility, swept.mobility)
    if importlib.util.find_spec("dask") is None:
        pytest.skip("dask is not installed")
    lazy = mapped.to_dask(2)
    assert np.asarray(lazy.mobility.compute()).tolist() == mapped.mobility.tolist()
