"""Closure of one configuration: out of singular poses, to rounding, as near the start as it can."""

from __future__ import annotations

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.closure.pose import CLOSURE_TOL, close, residual_norm
from mechscrew.exceptions import ClosureError

from .conftest import MODELS

HUMANOID = MODELS / "humanoid_double_support.urdf"


@pytest.mark.parametrize(("joint", "value"), [("L_knee", 0.05), ("R_knee", 0.02)])
def test_humanoid_closes_from_its_singular_stance(joint: str, value: float) -> None:
    """Knees and hips coaxial in pairs at the reference pose (a singular pose): a knee bent a few
    hundredths closes to rounding, and the analysis there gives the counts of the generic poses
    nearby (F_N 6, C_N 0, no idle freedom: mobility 6)."""
    model = urdf_ext.load(HUMANOID)
    closed = close(model, model.q_ref, {joint: value})
    assert closed.residual <= 1e-12 and residual_norm(model, closed.q)[0] <= 1e-12
    assert kinematics.joint_values(model, closed.q)[joint] == value
    analysis = mechscrew.analyse(model, {joint: value})
    assert analysis.closure_residual <= 1e-12
    counts, generic = analysis.local.counts, analysis.generic.counts
    assert (counts.net_freedom, counts.redundant_constraints, counts.idle, counts.mobility) == (6, 0, 0, 6)
    assert (generic.net_freedom, generic.redundant_constraints, generic.idle, generic.mobility) == (6, 0, 0, 6)
    assert not analysis.singular


def test_humanoid_without_an_assembly_is_refused() -> None:
    """The left leg held straight with its hip yawed by 0.01 rad fixes the pelvis, which carries the
    right hip 2 mm forward; with the right knee held too, the right leg's hip-to-ankle distance
    falls short by a second-order 2.5 µm. No assembly exists: refused, in one line."""
    model = urdf_ext.load(HUMANOID)
    fixed = {name: 0.0 for name in ("L_hip_roll", "L_hip_pitch", "L_knee", "L_ankle_pitch", "L_ankle_roll", "R_knee")}
    fixed["L_hip_yaw"] = 0.01
    with pytest.raises(ClosureError) as info:
        close(model, model.q_ref, fixed)
    assert info.value.loop == "R_hip_yaw" and 1e-6 < info.value.residual < 1e-4
    assert "\n" not in str(info.value) and "does not close" in str(info.value)


def _tangent_share(model: urdf_ext.ClosedLoopModel, start: np.ndarray, q: np.ndarray, held: list[str]) -> float:
    """The part of the scaled motion start → q along the closed set at q (the null space of the
    loops' Jacobian in the free columns), relative to the whole motion: 0 for the nearest closed pose."""
    scale = kinematics.velocity_scale(model)
    motion = kinematics.difference(model, start, q) / scale
    jacobian = kinematics.loop_residuals(model, q).jacobian * scale
    free = np.setdiff1d(np.arange(jacobian.shape[1]), kinematics.velocity_indices(model, held))
    _, sigma, vt = np.linalg.svd(jacobian[:, free])
    tangent = vt[int(np.sum(sigma > 1e-8 * sigma[0])):]
    return float(np.linalg.norm(tangent @ motion[free]) / np.linalg.norm(motion[free]))


@pytest.mark.parametrize(("name", "fixed"), [("five_bar", {}), ("five_bar", {"O1": 0.03}),
                                             ("humanoid_double_support", {"L_knee": 0.05})])
def test_the_closed_pose_is_the_nearest_to_the_start(name: str, fixed: dict[str, float]) -> None:
    """Where the mechanism keeps mobility the held joints stay held and the others move as little
    as the loops need: the motion is normal to the closed set (to second order in its size)."""
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    rng = np.random.default_rng(11)
    starts = [kinematics.perturb(model, model.q_ref, rng, 0.05) for _ in range(6)] if not fixed else [model.q_ref]
    for start in starts:
        start = kinematics.set_joint_values(model, start, fixed)
        closed = close(model, start, fixed, restarts=0)
        assert closed.residual < CLOSURE_TOL
        assert all(kinematics.joint_values(model, closed.q)[j] == v for j, v in fixed.items())
        assert _tangent_share(model, start, closed.q, list(fixed)) < 0.05



def _by_small_steps(model: urdf_ext.ClosedLoopModel, joint: str, value: float) -> np.ndarray:
    """The closed pose reached by turning ``joint`` from the reference pose in steps of 0.025 rad."""
    q = model.q_ref
    for v in np.linspace(0.0, value, int(abs(value) / 0.025) + 1)[1:]:
        q = close(model, q, {joint: float(v)}, restarts=0).q
    return np.asarray(q)


@pytest.mark.parametrize("crank", [-3.0, -2.0, 3.0])
def test_a_crank_turned_far_keeps_the_assembly_of_the_start(crank: float) -> None:
    """The four-bar's crank set radians away from the reference pose: reached in stages of one
    trust radius, the pose is the reference's assembly (the one small steps follow), not the
    crossed one a long first step can fall into."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    closed = close(model, model.q_ref, {"O": crank}, restarts=0)
    expected = _by_small_steps(model, "O", crank)
    assert np.allclose(np.angle(np.exp(1j * (closed.q - expected))), 0.0, atol=1e-8)
