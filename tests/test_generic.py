"""Generic configurations near a pose (mechscrew.analysis.generic)."""

from __future__ import annotations

import numpy as np

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.generic import GENERIC_SAMPLES, generic_configurations, nearby_configurations
from mechscrew.closure.pose import CLOSURE_TOL, residual_norm

from .conftest import MODELS


def test_generic_configurations_close_and_are_seeded() -> None:
    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    qs = generic_configurations(model)
    assert qs.shape == (GENERIC_SAMPLES, model.tree.nq) and not qs.flags.writeable
    for q in qs:
        assert residual_norm(model, q)[0] < CLOSURE_TOL
        assert np.linalg.norm(q - model.q_ref) > 1e-3  # a step away, not the reference itself
    again = generic_configurations(urdf_ext.load(MODELS / "gough_stewart_6sps.urdf"))
    assert np.array_equal(qs, again)  # seeded: a new load of the same file gets the same ones


def test_nearby_configurations_of_a_tree_are_the_steps() -> None:
    """An open tree has no loop to close: the random steps are the configurations, and a
    continuous joint's two coordinates stay on the unit circle (nq 2 per freedom)."""
    model = mechscrew.load("double_pendulum_continuous")
    rng = np.random.default_rng(3)
    qs = nearby_configurations(model, np.asarray(model.q_ref), 4, rng, 0.1)
    assert len(qs) == 4
    expected = kinematics.perturb(model, np.asarray(model.q_ref), np.random.default_rng(3), 0.1)
    assert np.allclose(qs[0], expected)
    assert model.tree.nq == 2 * model.tree.nv
    assert np.allclose(np.hypot(qs[0][0::2], qs[0][1::2]), 1.0)


def test_a_four_bar_near_its_fold_still_gets_generic_configurations() -> None:
    model = urdf_ext.load(MODELS / "parallelogram_flat.urdf")
    qs = generic_configurations(model)
    assert len(qs) >= 1
    pipeline = mechscrew.Pipeline(model)
    stack = pipeline.evaluate(np.asarray(qs))
    assert set(stack.net_freedom.tolist()) == {1}  # generic F_N 1 off the flat pose (F_N 2 there)
