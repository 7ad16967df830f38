"""Closure of a map's configurations by continuation (mechscrew.closure.grid)."""

from __future__ import annotations

import importlib
from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew.analysis.map.workspace import workspace_map
from mechscrew.closure.pose import close

MODELS = Path(__file__).resolve().parent.parent / "models"


def test_the_first_column_closed_in_pieces_changes_nothing_but_rounding(monkeypatch: pytest.MonkeyPatch) -> None:
    """A 2-D map's first column is closed a piece at a time (so the first chunks start early):
    pieces of 2 points give the counts of one piece, configurations within the closure's
    tolerance, and bit for bit the same map whatever the chunk size."""
    module = importlib.import_module("mechscrew.closure.grid")
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    grid = {"UA0_r0": np.linspace(-0.25, 0.25, 9), "P0": np.linspace(-0.125, 0.125, 3)}
    whole = workspace_map(model, grid)
    monkeypatch.setattr(module, "COLUMN_PIECE", 2)
    pieces, lines = workspace_map(model, grid), workspace_map(model, grid, chunk=3)
    for key in ("closed", "net_freedom", "redundant_constraints", "locked_remaining", "rank", "code"):
        assert np.array_equal(getattr(whole, key), getattr(pieces, key)), key
    assert np.allclose(whole.q, pieces.q, atol=1e-9) and np.array_equal(whole.values, pieces.values)
    for key in ("q", "closed", "rank", "distance", "code"):
        assert np.array_equal(getattr(pieces, key), getattr(lines, key), equal_nan=True), key
    assert pieces.counts()["constraint singular"] == 3


def test_driven_joints_set_far_from_the_start_keep_its_assembly() -> None:
    """A four-bar map whose crank runs from -3 to 3 rad: its first point, 3 rad from the reference
    pose, is reached in stages (Closer.staged), so the whole line is the reference's assembly (the
    one the crank turned by small steps reaches), not the crossed one."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    result = workspace_map(model, {"O": np.linspace(-3.0, 3.0, 61)})
    assert result.closed.all()
    for row, crank in ((0, -3.0), (60, 3.0)):
        q = model.q_ref
        for v in np.linspace(0.0, crank, 121)[1:]:
            q = close(model, q, {"O": float(v)}, restarts=0).q
        assert np.allclose(np.angle(np.exp(1j * (np.asarray(result.q)[row] - q))), 0.0, atol=1e-6)
