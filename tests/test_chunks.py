"""Tests of mechscrew.analysis.chunks: runs of a long stack and their results end to end."""

from __future__ import annotations

import numpy as np

import urdf_ext
from mechscrew.analysis.chunks import joined, runs
from mechscrew.analysis.pipeline import Pipeline

from .conftest import MODELS


def test_runs_cover_the_stack_in_near_equal_parts() -> None:
    parts = runs(13, 4)
    assert parts == [(0, 3), (3, 6), (6, 10), (10, 13)]
    assert runs(4, 4) == [(0, 4)]
    sizes = [b - a for a, b in runs(1000, 256)]
    assert sum(sizes) == 1000 and max(sizes) <= 256 and max(sizes) - min(sizes) <= 1


def test_joined_results_are_the_parts_end_to_end() -> None:
    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    pipeline = Pipeline(model)
    rng = np.random.default_rng(3)
    qs = np.stack([model.q_ref + 0.05 * rng.standard_normal(model.q_ref.shape) for _ in range(3)])
    both = joined([pipeline.evaluate(qs[:1]), pipeline.evaluate(qs[1:])])
    whole = pipeline.evaluate(qs)
    assert len(both) == 3
    for name in ("net_freedom", "mobility", "margin", "residual", "locked_rank"):
        np.testing.assert_array_equal(getattr(both, name), getattr(whole, name))
