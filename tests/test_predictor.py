"""The secant predictor of every continuation (mechscrew.closure.predictor)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdf_ext
from mechscrew import kinematics
from mechscrew.closure.pose import close
from mechscrew.closure.predictor import secant

from .conftest import MODELS


def _continuous_four_bar(tmp_path: Path) -> urdf_ext.ClosedLoopModel:
    """The four-bar with its crank O a continuous joint: (cos, sin) coordinates, nq = nv + 1."""
    text = (MODELS / "four_bar.urdf").read_text()
    text = text.replace('<joint name="O" type="revolute">', '<joint name="O" type="continuous">', 1)
    path = tmp_path / "four_bar_continuous.urdf"
    path.write_text(text)
    return urdf_ext.load(path)


def _closed(model: urdf_ext.ClosedLoopModel, angles: list[float]) -> list[np.ndarray]:
    out, q = [], np.asarray(model.q_ref, dtype=float)
    for angle in angles:
        q = np.array(close(model, q, {"O": angle}, restarts=0).q)
        out.append(q)
    return out


def test_the_prediction_continues_the_last_step_in_a_vector_space() -> None:
    """Revolute coordinates: q₂ + (q₂ − q₁), and it lands nearer the next closed pose than q₂ does
    (the loops curve the path, so not on it)."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    q1, q2, q3 = _closed(model, [0.9, 1.0, 1.1])
    predicted = secant(model, q1, q2)
    assert np.allclose(predicted, q2 + (q2 - q1), rtol=0.0, atol=1e-15)
    assert np.linalg.norm(predicted - q3) < 0.1 * np.linalg.norm(q2 - q3)


def test_the_prediction_of_a_stack_is_each_row_s() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    q1, q2, q3 = _closed(model, [0.4, 0.5, 0.6])
    stacked = secant(model, np.stack([q1, q2]), np.stack([q2, q3]))
    assert np.array_equal(stacked[0], secant(model, q1, q2)) and np.array_equal(stacked[1], secant(model, q2, q3))


def test_the_prediction_turns_a_continuous_joint_on_its_circle(tmp_path: Path) -> None:
    """A continuous crank's (cos, sin) pair is turned on by the last step's angle, not extrapolated
    off the unit circle (which 2 q₂ − q₁ would do)."""
    model = _continuous_four_bar(tmp_path)
    nq, nv = kinematics.sizes(model)
    assert nq == nv + 1
    q1, q2, q3 = _closed(model, [0.5, 1.0, 1.5])
    predicted = secant(model, q1, q2)
    crank = kinematics.joint_values(model, predicted)["O"]
    assert abs(crank - 1.5) < 1e-9
    idx = model.tree.joints[model.tree.getJointId("O")].idx_q
    assert abs(np.hypot(predicted[idx], predicted[idx + 1]) - 1.0) < 1e-12
    stacked = secant(model, np.stack([q1, q2]), np.stack([q2, q3]))
    assert np.array_equal(stacked[0], predicted)
