"""The Pinocchio tree built from MuJoCo's compiled model agrees with MuJoCo everywhere."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

import mechscrew
import urdf_ext
from urdf_ext import _mjcf_tree
from urdf_ext._mjcf_compile import compile_mjcf, massless_bodies
from urdf_ext.exceptions import DescriptionError

from ._builders import _generate

#: What a hand-written reader gets wrong: compiler angle and euler sequence, childclass,
#: <frame>, a hinge with ref, two joints in one body, slide, ball and free joints.
VARIED = """<mujoco model="varied">
  <compiler angle="radian" eulerseq="zyx"/>
  <default>
    <default class="arm"><joint type="hinge" axis="0 1 0" pos="0 0 0.1"/></default>
  </default>
  <worldbody>
    <frame pos="0.3 0 0" euler="0.2 0 0">
      <body name="a" pos="0 0 1" euler="0.1 0.2 0.3" childclass="arm">
        <joint name="ja" ref="0.4"/>
        <geom size=".05"/>
        <body name="b" pos="0.5 0 0">
          <joint name="jb1" axis="1 0 0"/>
          <joint name="jb2" axis="0 0 1" pos="0.1 0.2 0"/>
          <geom size=".05"/>
          <body name="c" pos="0 0.4 0" quat="0.9 0.1 0.3 0.2">
            <joint name="jc" type="slide" axis="1 1 0" ref="0.05"/>
            <geom size=".05"/>
            <body name="d" pos="0 0 0.3"><joint name="jd" type="ball" pos="0 0 0.05"/><geom size=".05"/></body>
          </body>
        </body>
      </body>
    </frame>
    <body name="free" pos="1 2 3" euler="0.3 0.2 0.1"><freejoint name="fly"/><geom size=".05"/></body>
  </worldbody>
</mujoco>
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "m.xml"
    path.write_text(text)
    return path


def _poses_agree(model: urdf_ext.ClosedLoopModel, path: Path, q: np.ndarray, qpos: np.ndarray) -> None:
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    data = model.tree.createData()
    pin.forwardKinematics(model.tree, data, q)
    pin.updateFramePlacements(model.tree, data)
    for b in range(1, m.nbody):
        placement = data.oMf[model.tree.getFrameId(m.body(b).name, pin.FrameType.BODY)]
        assert np.allclose(placement.translation, d.xpos[b], atol=1e-12)
        assert np.allclose(placement.rotation.ravel(), d.xmat[b], atol=1e-12)


def test_reference_pose_is_mujocos(tmp_path: Path) -> None:
    """At qpos0, every body frame is where MuJoCo puts it (and q_ref keeps the hinge's and
    slide's ref values, in MuJoCo's units)."""
    path = _write(tmp_path, VARIED)
    model = urdf_ext.load(path)
    m = mujoco.MjModel.from_xml_path(str(path))
    _poses_agree(model, path, np.asarray(model.q_ref), m.qpos0)
    values = mechscrew.kinematics.joint_values(model, np.asarray(model.q_ref))
    assert values["ja"] == pytest.approx(0.4) and values["jc"] == pytest.approx(0.05)


def test_moved_pose_is_mujocos(tmp_path: Path) -> None:
    """Away from qpos0 too: MuJoCo's qpos maps to Pinocchio's q joint by joint (a hinge's
    angle is its qpos, a quaternion is reordered from (w, x, y, z) to (x, y, z, w))."""
    path = _write(tmp_path, VARIED)
    model = urdf_ext.load(path)
    m = mujoco.MjModel.from_xml_path(str(path))
    rng = np.random.default_rng(3)
    qpos = m.qpos0.copy()
    q = np.asarray(model.q_ref).copy()
    for j in range(m.njnt):
        adr = m.jnt_qposadr[j]
        joint = model.tree.joints[model.tree.getJointId(m.joint(j).name)]
        kind = int(m.jnt_type[j])  # (MuJoCo's enums compare equal to ints, not to NumPy's)
        if kind in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            qpos[adr] += rng.uniform(-0.5, 0.5)
            q[joint.idx_q] = qpos[adr]
        else:
            n = 3 if kind == mujoco.mjtJoint.mjJNT_FREE else 0
            qpos[adr:adr + n] += rng.uniform(-0.5, 0.5, n)
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)
            qpos[adr + n:adr + n + 4] = quat
            q[joint.idx_q:joint.idx_q + n] = qpos[adr:adr + n]
            q[joint.idx_q + n:joint.idx_q + n + 4] = [*quat[1:], quat[0]]
    _poses_agree(model, path, q, qpos)


def test_two_joints_in_one_body_fold_into_one_compound_joint(tmp_path: Path) -> None:
    """jb1 (about x through (0, 0, 0.1), its class's pos) and jb2 (about z through
    (0.1, 0.2, 0)): one joint between bodies a and b with two freedoms. The axes are skew,
    so it is a compound joint, not a universal one."""
    model = urdf_ext.load(_write(tmp_path, VARIED))
    (joint,) = [tj for tj in model.tree_joints if tj.freedom_names == ("jb1", "jb2")]
    assert len(joint.joints) == 2 and joint.kind == "compound"


def test_a_disagreement_with_mujoco_is_raised(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A bug in the tree (here: a hinge's ref ignored) is raised, naming the body and both
    placements, never analysed."""
    monkeypatch.setattr(_mjcf_tree, "_axis_rotation", lambda axis, angle: np.eye(3))
    with pytest.raises(DescriptionError) as caught:
        urdf_ext.load(_write(tmp_path, VARIED))
    message = str(caught.value)
    assert '<body name="a">' in message and "by MuJoCo" in message and "bug" in message


def test_unnamed_bodies_and_joints_get_unique_names(tmp_path: Path) -> None:
    text = """<mujoco><worldbody>
      <body pos="0 0 1"><joint axis="0 1 0"/><geom size=".1"/>
        <body name="body2" pos="0 0 1"><joint axis="0 1 0"/><joint axis="1 0 0"/><geom size=".1"/></body>
      </body></worldbody></mujoco>"""
    model = urdf_ext.load(_write(tmp_path, text))
    names = list(model.tree.names)[1:]
    assert len(set(names)) == 3
    assert {b.name for b in model.bodies[1:]} == {"body1", "body2"}


def _rssp_mjcf(gimbal: str) -> str:
    """The bundled RSSP (``models/_generate.py``) in MJCF: crank hinge R about z at the origin,
    the coupler on the crank by S1, a slider on a slide P along x, S2 an ``<equality><connect>``.

    ``gimbal`` writes S1: ``ball`` (a ball joint), ``massless`` (hinges about x, y, z through
    two bodies with neither geometry nor mass; one carries a site, which is no geometry) or
    ``massive`` (the same two bodies with a geom each).
    """
    spec = {s.name: s for s in _generate.all_specs()}["rssp"]
    a, b = (np.array(j.position) for j in spec.joints if j.name in ("S1", "S2"))

    def xyz(v: np.ndarray) -> str:
        return " ".join(repr(float(x)) for x in v)

    coupler = f'<geom size="0.05" pos="{xyz(b - a)}"/>'
    inside = '<geom size="0.01"/>' if gimbal == "massive" else ""
    s1 = (f'<body name="coupler" pos="{xyz(a)}"><joint name="S1" type="ball"/>{coupler}</body>' if gimbal == "ball"
          else f'<body name="S1x" pos="{xyz(a)}"><joint name="S1_rx" axis="1 0 0"/><site name="mark"/>{inside}'
               f'<body name="S1y"><joint name="S1_ry" axis="0 1 0"/>{inside}'
               f'<body name="coupler"><joint name="S1_rz" axis="0 0 1"/>{coupler}</body></body></body>')
    return f"""<mujoco model="rssp">
  <worldbody>
    <body name="crank"><joint name="R" axis="0 0 1"/><geom size="0.05" pos="{xyz(a)}"/>{s1}</body>
    <body name="slider" pos="{xyz(b)}"><joint name="P" type="slide" axis="1 0 0"/><geom size="0.05"/></body>
  </worldbody>
  <equality><connect body1="coupler" body2="slider" anchor="{xyz(b - a)}"/></equality>
</mujoco>
"""


def test_hinges_through_massless_bodies_fold_into_a_ball(tmp_path: Path) -> None:
    """Three hinges through bodies with neither geometry nor mass are a ball, as three URDF
    revolutes through massless links are: the RSSP gives what its URDF file gives (F_N 2,
    C_N 0, idle 1: the coupler's spin about S1–S2; mobility 1), as with MuJoCo's ball joint.
    With geoms in those bodies they are bodies: three revolute edges, F_N 2 and C_N 0 still."""
    counts = {}
    kinds = {}
    for gimbal in ("ball", "massless", "massive"):
        model = urdf_ext.load(_write(tmp_path, _rssp_mjcf(gimbal)))
        c = mechscrew.analyse(model).local.counts
        counts[gimbal] = (c.net_freedom, c.redundant_constraints, c.idle, c.mobility)
        kinds[gimbal] = [tj.kind for tj in model.tree_joints]
    assert kinds["ball"] == kinds["massless"] == ["revolute", "spherical", "prismatic"]
    assert kinds["massive"] == ["revolute", "revolute", "revolute", "revolute", "prismatic"]
    assert counts["ball"] == counts["massless"] == (2, 0, 1, 1)
    assert counts["massive"][:2] == (2, 0)


def test_massless_bodies_are_those_without_geometry_or_mass(tmp_path: Path) -> None:
    """A body with only a site, or with an ``<inertial>`` at most the compiler's bound, is
    massless; a geom (even of zero mass) or an inertial mass makes it a body."""
    text = """<mujoco><worldbody>
      <body name="bare"><joint axis="1 0 0"/><site name="s"/>
        <body name="light"><joint axis="0 1 0"/><inertial pos="0 0 0" mass="1e-7" diaginertia="1e-9 1e-9 1e-9"/>
          <body name="visual"><joint axis="0 0 1"/><geom size="0.1" mass="0" contype="0" conaffinity="0"/>
            <body name="heavy"><joint axis="1 0 0"/><inertial pos="0 0 0" mass="0.5" diaginertia="1 1 1"/></body>
          </body>
        </body>
      </body></worldbody></mujoco>"""
    compiled = compile_mjcf(etree.fromstring(text), "m.xml")
    names = _mjcf_tree.body_names(compiled.model)
    assert sorted(names[b] for b in massless_bodies(compiled.model)) == ["bare", "light"]
