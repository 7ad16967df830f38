"""Closure of many configurations at once: Gauss–Newton on stacks, exact residuals checked."""

from __future__ import annotations

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.closure import CLOSURE_TOL, residual_norm
from mechscrew.pipeline import pipeline_for
from mechscrew.stack_closure import close_stack

from .conftest import MODELS


def _poses(model: urdf_ext.ClosedLoopModel, n: int, size: float) -> np.ndarray:
    rng = np.random.default_rng(7)
    return np.stack([kinematics.perturb(model, model.q_ref, rng, size) for _ in range(n)])


@pytest.mark.parametrize("name", ["four_bar", "gough_stewart_6ups", "delta", "bennett"])
def test_stacks_close_to_the_exact_tolerance(name: str) -> None:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    q, closed = close_stack(pipeline_for(model), _poses(model, 12, 0.05))
    assert closed.all()
    assert max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL


def test_other_loop_kinds_are_left_to_the_damped_solver() -> None:
    model = urdf_ext.load(MODELS / "tsai_3upu.urdf")  # universal loop joints
    poses = _poses(model, 4, 0.05)
    q, closed = close_stack(pipeline_for(model), poses)
    assert not closed.any() and np.array_equal(q, poses)
    result = mechscrew.sample(model, poses, close=True)  # closed one by one instead
    assert result.closed.all() and max(residual_norm(model, x)[0] for x in result.q) < CLOSURE_TOL
