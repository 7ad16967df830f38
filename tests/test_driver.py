"""The one analysis driver (mechscrew.analysis.driver): the pipeline of a setup, and evaluate's columns."""

from __future__ import annotations

import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis import driver
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.analysis.results import COUNTS
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.closure.pose import CLOSURE_TOL
from mechscrew.utils import DEFAULT

from .conftest import MODELS


@pytest.fixture(scope="module")
def four_bar() -> urdf_ext.ClosedLoopModel:
    return urdf_ext.load(MODELS / "four_bar.urdf")


def _turned(model: urdf_ext.ClosedLoopModel, angles: np.ndarray) -> np.ndarray:
    """The reference pose with the crank O turned alone (its loop open but at 0)."""
    return np.stack([kinematics.set_joint_values(model, model.q_ref, {"O": float(a)}) for a in angles])


def test_the_setup_locks_the_actuated_joints_freedoms(four_bar: urdf_ext.ClosedLoopModel) -> None:
    free = driver.Setup(four_bar).pipeline()
    locked = driver.Setup(four_bar, 6, DEFAULT, ("O",)).pipeline()
    assert free is pipeline_for(four_bar, 6, DEFAULT, ())  # made once, cached
    assert locked is driver.Setup(four_bar, actuated=("O",)).pipeline()
    assert free.actuated.size == 0 and locked.actuated.size == 1
    q = four_bar.q_ref[None]
    # A four-bar driven by its crank: one motion free, none left once the crank is locked.
    assert int(free.evaluate(q).locked_remaining[0]) == 1 and int(locked.evaluate(q).locked_remaining[0]) == 0


def test_what_is_not_closed_gets_minus_one_and_nan(four_bar: urdf_ext.ClosedLoopModel) -> None:
    pipeline = driver.Setup(four_bar).pipeline()
    q = np.repeat(four_bar.q_ref[None], 3, axis=0)
    closed = np.array([True, False, True])
    found = driver.evaluate(pipeline, q, closed)
    direct = pipeline.evaluate(q[[0]])
    for key in COUNTS:
        column = getattr(found, key)
        assert column[1] == -1 and column[0] == column[2] == int(getattr(direct, key)[0]), key
        assert not column.flags.writeable
    assert found.mobility.tolist() == [1, -1, 1] and found.rank[1] == -1 and found.rank[0] == 3
    assert np.isnan(found.margin[1]) and np.isnan(found.residual[1]) and found.residual[0] < CLOSURE_TOL
    assert found.closed.tolist() == [True, False, True]
    assert np.isnan(found.kept).all() and not found.change.any()  # no tolerance: no distances


def test_open_as_given_is_not_closed_and_keeps_its_counts_only_when_asked(four_bar: urdf_ext.ClosedLoopModel) -> None:
    pipeline = driver.Setup(four_bar).pipeline()
    q = _turned(four_bar, np.array([0.0, 0.2]))
    closed = np.ones(2, dtype=bool)
    dropped = driver.evaluate(pipeline, q, closed, as_given=True)
    kept = driver.evaluate(pipeline, q, closed, as_given=True, open_counts=True)
    for found in (dropped, kept):
        assert found.closed.tolist() == [True, False] and found.residual[1] > 0.05 > CLOSURE_TOL > found.residual[0]
    as_is = pipeline.evaluate(q[[1]])
    assert dropped.net_freedom[1] == -1 and np.isnan(dropped.margin[1])
    assert kept.net_freedom[1] == int(as_is.net_freedom[0]) and kept.margin[1] == float(as_is.margin[0])
    taken = driver.evaluate(pipeline, q, closed)  # not as given: both analysed, both closed
    assert taken.closed.all() and taken.net_freedom[1] == int(as_is.net_freedom[0])


def test_the_stack_size_changes_nothing(four_bar: urdf_ext.ClosedLoopModel, monkeypatch: pytest.MonkeyPatch) -> None:
    pipeline = driver.Setup(four_bar, actuated=("O",)).pipeline()
    q = _turned(four_bar, np.linspace(-0.3, 0.3, 7))
    closed = np.array([True, True, False, True, True, True, False])
    tolerance = DesignTolerance()
    whole = driver.evaluate(pipeline, q, closed, tolerance=tolerance, as_given=True)
    monkeypatch.setattr(driver, "CHUNK", 2)
    done: list[int] = []
    pieces = driver.evaluate(pipeline, q, closed, tolerance=tolerance, as_given=True, progress=done.append)
    assert done == [2, 4, 6, 7]
    for key in (*COUNTS, "closed", "rank", "margin", "locked_margin", "residual", "ambiguous", "kept", "dropped",
                "change"):
        assert np.array_equal(getattr(whole, key), getattr(pieces, key), equal_nan=True), key
    assert np.isfinite(whole.residual[[0, 1, 3, 4, 5]]).all() and np.isnan(whole.residual[[2, 6]]).all()
