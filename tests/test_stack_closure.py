"""Closure of many configurations at once: Gauss–Newton on stacks, exact residuals checked."""

from __future__ import annotations

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.closure.pose import CLOSURE_TOL, residual_norm
from mechscrew.closure.stack import close_stack

from .conftest import MODELS


def _poses(model: urdf_ext.ClosedLoopModel, n: int, size: float) -> np.ndarray:
    rng = np.random.default_rng(7)
    return np.stack([kinematics.perturb(model, model.q_ref, rng, size) for _ in range(n)])


@pytest.mark.parametrize("name", ["four_bar", "gough_stewart_6ups", "delta", "bennett"])
def test_stacks_close_to_the_exact_tolerance(name: str) -> None:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    q, closed, _ = close_stack(pipeline_for(model), _poses(model, 12, 0.05))
    assert closed.all()
    assert max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL


@pytest.mark.parametrize("name", ["tsai_3upu", "tsai_3upu_base_plane"])
def test_universal_loops_close_on_their_exact_residuals(name: str) -> None:
    """No reduced network (a universal loop joint's constrained rows turn with it): the stack is
    closed on the residuals of loop_residuals with a Jacobian stacked from the tree's twists."""
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    assert pipeline_for(model).reduced is None
    poses = _poses(model, 8, 0.05)
    q, closed, _ = close_stack(pipeline_for(model), poses)
    assert closed.all() and max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL
    held = kinematics.velocity_indices(model, ["P0", "UA1_r0"])
    q_held, closed, _ = close_stack(pipeline_for(model), poses, held=held)
    assert closed.all() and max(residual_norm(model, x)[0] for x in q_held) < CLOSURE_TOL
    assert np.array_equal(q_held[:, held], poses[:, held])  # revolute and prismatic: q and v indices agree


def test_other_loop_kinds_are_left_to_the_damped_solver() -> None:
    model = urdf_ext.load(MODELS / "shaft_s_sc.urdf")  # a sphere-in-cylinder loop joint
    poses = _poses(model, 4, 0.05)
    q, closed, _ = close_stack(pipeline_for(model), poses)
    assert not closed.any() and np.array_equal(q, poses)
    result = mechscrew.sample(model, poses, close=True)  # closed one by one instead
    assert result.closed.all() and max(residual_norm(model, x)[0] for x in result.q) < CLOSURE_TOL




@pytest.mark.parametrize("name", ["four_bar", "tsai_3upu"])
def test_the_screws_returned_are_those_at_the_closed_configurations(name: str) -> None:
    """The last iteration's screws (with centres) gathered are bit for bit a fresh call at the result."""
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    q, closed, pieces = close_stack(pipeline_for(model), _poses(model, 9, 0.05), centres=True)
    assert closed.all() and sorted(int(r) for rows, _ in pieces for r in rows) == list(range(9))
    gathered = kinematics.gather(pieces, 9)
    fresh = kinematics.screws(model, q, centres=True)
    for field in ("twists", "predecessor_frames", "successor_frames", "centres"):
        assert np.array_equal(getattr(gathered, field), getattr(fresh, field)), field
    assert gathered.centres.shape[1] > 0
    with pytest.raises(AssertionError):
        kinematics.gather([next(p for p in pieces if p[0].size), *pieces], 9)  # a row given twice
    # Configurations closed as given are not among the pieces (the first iteration reads no centres).
    again, closed, pieces = close_stack(pipeline_for(model), q, centres=True)
    assert closed.all() and np.array_equal(again, q) and not any(rows.size for rows, _ in pieces)


def test_steps_out_of_a_singular_pose_are_bounded() -> None:
    """3-UPU with its platform in the base plane (a constraint singularity), starts a few hundredths
    off it with leg 0's driven joints anywhere in the map's range: every start closes to a pose near
    it (the undamped step wound joints by up to 33 rad on these starts)."""
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    rng = np.random.default_rng(3)
    n = 128
    values = {"UA0_r0": rng.uniform(-0.5, 0.5, n), "P0": rng.uniform(-0.25, 0.25, n)}
    starts = kinematics.set_joint_values(model, np.stack([kinematics.perturb(model, model.q_ref, rng, 0.05)
                                                          for _ in range(n)]), values)
    held = kinematics.velocity_indices(model, list(values))
    q, closed, _ = close_stack(pipeline_for(model), starts, held=held)
    assert closed.all() and max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL
    assert np.array_equal(q[:, held], starts[:, held])
    length = kinematics.characteristic_length(model)
    assert max(kinematics.scaled_step(model, a, b, length) for a, b in zip(starts, q, strict=True)) < 1.0


def test_humanoid_stack_closes_from_its_singular_stance() -> None:
    """The humanoid's coaxial knees and hips at the reference pose: knees bent from it close in a
    stack (the reduced network's rows), the knee held."""
    model = urdf_ext.load(MODELS / "humanoid_double_support.urdf")
    bends = np.array([0.02, 0.05, -0.05, 0.1])
    starts = kinematics.set_joint_values(model, np.broadcast_to(model.q_ref, (4, model.q_ref.size)),
                                         {"L_knee": bends})
    held = kinematics.velocity_indices(model, ["L_knee"])
    q, closed, _ = close_stack(pipeline_for(model), starts, held=held)
    assert pipeline_for(model).reduced is not None
    assert closed.all() and max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL
    assert np.array_equal(q[:, held[0]], bends)
