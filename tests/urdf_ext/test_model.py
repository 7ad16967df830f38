"""urdf_ext._model: the closed-loop model's bodies, names, base and pickling; loop-joint freedoms."""

from __future__ import annotations

import pickle
from types import MappingProxyType

import numpy as np
import pinocchio as pin
import pytest

from urdf_ext._assemble import Collected, RawLoop, assemble
from urdf_ext._model import LoopJoint, readonly

MASS = '<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'
ROBOT = f"""<robot name="r">
  <link name="base"/><link name="a">{MASS}</link><link name="tip"/><link name="b">{MASS}</link>
  <joint name="ja" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="weld" type="fixed"><parent link="a"/><child link="tip"/><origin xyz="1 0 0"/></joint>
  <joint name="jb" type="continuous"><parent link="base"/><child link="b"/><origin xyz="2 0 0"/>
    <axis xyz="0 0 1"/></joint>
</robot>"""


def _model(floating: bool = False, reason: str = ""):  # type: ignore[no-untyped-def]
    tree = pin.buildModelFromXML(ROBOT, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromXML(ROBOT)
    loop = RawLoop("B", "spherical", "tip", "b", np.eye(4), None, np.array([0.0, 0.0, 1.0]), line=9)
    collected = Collected(loops=[loop], independent={"ja": True}, base_reason=reason)
    links: dict[str, int | None] = {"base": 2, "a": 2, "tip": 2, "b": 2}
    return assemble(tree, "r.urdf", "r", links, collected, lambda link: False)


def test_bodies_merge_welded_links_and_name_every_edge() -> None:
    model = _model()
    ja, jb = model.tree.getJointId("ja"), model.tree.getJointId("jb")
    assert model.body_of_link("tip") == model.body_of_link("a") == ja and model.body_of_link("b") == jb
    assert model.body_of_link("base") == 0
    with pytest.raises(KeyError):
        model.body_of_link("nowhere")
    assert model.joint_names == ("ja", "jb", "B")
    assert model.loops[0].freedom_names == ("B:rx", "B:ry", "B:rz")
    assert (model.floating_base, model.base) == (False, "fixed")


def test_a_free_flyer_root_is_a_floating_base_with_its_reason() -> None:
    model = _model(floating=True, reason="SDFormat: no joint to world")
    assert model.floating_base and model.base == "floating (SDFormat: no joint to world)"
    assert model.joint_names[0] == "root_joint"


def test_the_model_pickles_with_its_read_only_mappings_and_arrays() -> None:
    model = _model()
    again = pickle.loads(pickle.dumps(model))
    assert isinstance(again.independent, MappingProxyType) and dict(again.independent) == {"ja": True}
    assert again.joint_names == model.joint_names
    np.testing.assert_array_equal(again.loops[0].successor_frame, model.loops[0].successor_frame)
    with pytest.raises(TypeError):
        again.independent["jb"] = True  # type: ignore[index]


def test_readonly_copies_as_float_and_a_loops_freedoms_follow_its_kind() -> None:
    source = np.array([1, 2, 3])
    out = readonly(source)
    assert out.dtype == float and not out.flags.writeable and out is not source
    source[0] = 9
    assert out[0] == 1.0
    loop = LoopJoint("P", "prismatic", "a", "b", 1, 2, np.eye(4), np.eye(4), np.array([0.0, 1.0, 0.0]))
    np.testing.assert_array_equal(loop.local_freedoms[:, 0], (0, 0, 0, 0, 1, 0))
    assert loop.freedom_names == ("P",)
