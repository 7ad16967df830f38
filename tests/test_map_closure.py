"""Closure of a map's configurations by continuation (mechscrew.map_closure)."""

from __future__ import annotations

import importlib
from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew.workspace_map import workspace_map

MODELS = Path(__file__).resolve().parent.parent / "models"


def test_the_first_column_closed_in_pieces_changes_nothing_but_rounding(monkeypatch: pytest.MonkeyPatch) -> None:
    """A 2-D map's first column is closed a piece at a time (so the first chunks start early):
    pieces of 2 points give the counts of one piece, configurations within the closure's
    tolerance, and bit for bit the same map whatever the chunk size."""
    module = importlib.import_module("mechscrew.map_closure")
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
