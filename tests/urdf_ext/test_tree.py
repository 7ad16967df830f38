"""urdf_ext._tree: the SpanningTree (lean Data above LEAN_DATA_NV), its pickling, the big-stack builder thread.

Placements and Jacobians of the lean Data against Pinocchio's on a random humanoid are in
tests/test_big_trees.py; here the unbounded revolute joint (nq = 2) and frame Jacobians.
"""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pinocchio as pin
import pytest

from urdf_ext import _tree

ARM = """<robot name="arm">
  <link name="base"/>
  <link name="a"/><link name="b"/><link name="tip"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="lift" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="end" type="fixed"><parent link="b"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>"""


def _arm() -> pin.Model:
    return pin.buildModelFromXML(ARM)


def test_adopt_copies_a_model_once_and_keeps_a_spanning_tree() -> None:
    model = _arm()
    tree = _tree.adopt(model)
    assert isinstance(tree, _tree.SpanningTree) and tree is not model
    assert _tree.adopt(tree) is tree
    assert (tree.nq, tree.nv, list(tree.names)) == (3, 2, ["universe", "spin", "lift"])  # continuous: nq = 2


def test_create_data_is_pinocchios_up_to_the_threshold_and_lean_above(monkeypatch: pytest.MonkeyPatch) -> None:
    tree = _tree.adopt(_arm())
    assert np.asarray(tree.createData().M).shape == (2, 2)
    monkeypatch.setattr(_tree, "LEAN_DATA_NV", 1)
    assert np.asarray(tree.createData().M).size == 0


def test_the_lean_data_gives_pinocchios_frame_placements_and_jacobians() -> None:
    tree = _tree.adopt(_arm())
    full, lean = tree.createData(), _tree.kinematics_data(tree)
    q = np.array([np.cos(0.7), np.sin(0.7), 0.3])
    tip = tree.getFrameId("tip")
    for data in (full, lean):
        pin.computeJointJacobians(tree, data, q)
        pin.updateFramePlacements(tree, data)
    np.testing.assert_array_equal(lean.oMf[tip].homogeneous, full.oMf[tip].homogeneous)
    # the tip at 1.5 m from the spin axis, turned by 0.7 rad, raised by 0.3 m
    np.testing.assert_allclose(lean.oMf[tip].translation, (1.5 * np.cos(0.7), 1.5 * np.sin(0.7), 0.3), atol=1e-12)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jacobian = pin.getFrameJacobian(tree, lean, tip, world)
    np.testing.assert_array_equal(jacobian, pin.getFrameJacobian(tree, full, tip, world))
    np.testing.assert_allclose(jacobian[:, 0], (-1.5 * np.sin(0.7), 1.5 * np.cos(0.7), 0, 0, 0, 1), atol=1e-12)
    np.testing.assert_allclose(jacobian[:, 1], (0, 0, 1, 0, 0, 0), atol=1e-12)


def test_a_spanning_tree_pickles_as_a_spanning_tree() -> None:
    tree = _tree.adopt(_arm())
    again = pickle.loads(pickle.dumps(tree))
    assert isinstance(again, _tree.SpanningTree)
    assert list(again.names) == list(tree.names) and again == tree


def test_on_big_stack_returns_or_raises_on_its_own_thread() -> None:
    before = threading.stack_size()
    assert _tree.on_big_stack(lambda: threading.current_thread().name) == "pinocchio-builder"
    assert threading.stack_size() == before

    def fail() -> None:
        raise ValueError("inside")

    with pytest.raises(ValueError, match="inside"):
        _tree.on_big_stack(fail)
    assert threading.stack_size() == before


def test_a_missing_attribute_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError):
        _tree.NoSuchThing  # noqa: B018 - the module's __getattr__
