"""MJCF read through MuJoCo's compiler: equalities, couplings, actuators, third-party files.

Every count is checked twice: by hand (in the test's docstring) and against MuJoCo's own
constraint Jacobian (``tests._mujoco_reference``), which shares nothing with mechscrew's
tree, screws or ranks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from urdf_ext import _xml
from urdf_ext._mjcf_compile import compile_mjcf
from urdf_ext._mjcf_include import expand_includes

from ._mujoco_reference import mujoco_counts
from .conftest import SHARED

EXTERNAL = SHARED / "data" / "external"


def _write(tmp_path: Path, text: str, name: str = "m.xml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _counts(path: Path) -> tuple[int, int, int]:
    counts = mechscrew.analyse(urdf_ext.load(path)).local.counts
    return counts.net_freedom, counts.redundant_constraints, counts.idle


def _reference(path: Path) -> tuple[int, int]:
    root = _xml.parse_file(path)
    expand_includes(root, path.parent, str(path), [path.resolve().parent])
    return mujoco_counts(compile_mjcf(root, str(path)).model)


#: A planar four-bar (ground 0–2 m apart, crank 1 m, coupler 2 m, rocker 1 m) whose
#: rocker hinge takes its position from a default class, as in real grippers.
FOUR_BAR_DEFAULT_POS = """<mujoco model="four_bar_default">
  <default><default class="rocker"><joint type="hinge" axis="0 0 1" pos="0 -1 0"/></default></default>
  <worldbody>
    <body name="crank"><joint name="crank_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
      <body name="coupler" pos="0 1 0"><joint name="coupler_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
        <body name="rocker_end" pos="2 0 0"><geom size=".05"/></body>
      </body>
    </body>
    <body name="rocker" pos="2 1 0"><joint name="rocker_pin" class="rocker"/><geom size=".05"/></body>
  </worldbody>
  <equality><connect name="close" body1="rocker" body2="rocker_end" anchor="0 0 0"/></equality>
</mujoco>
"""


def test_joint_position_from_a_default_class(tmp_path: Path) -> None:
    """The rocker hinge sits at (2, 0, 0), from its default class, not at the body origin
    (2, 1, 0): a four-bar of 3 hinges closed by a connect (3 rows, the out-of-plane one
    redundant): F_N = 3 − 2 = 1, C_N = 1, no idle freedom. Pinocchio 4.1's MJCF parser put
    the hinge on the body origin (a 2-link arm hanging from a pinned coupler: F_N 1 but
    the loop no longer closes at the reference pose)."""
    path = _write(tmp_path, FOUR_BAR_DEFAULT_POS)
    model = urdf_ext.load(path)
    joint = model.tree.getJointId("rocker_pin")
    import pinocchio as pin

    data = model.tree.createData()
    pin.forwardKinematics(model.tree, data, np.asarray(model.q_ref))
    assert np.allclose(data.oMi[joint].translation, [2.0, 0.0, 0.0])
    assert _counts(path) == (1, 1, 0)
    assert _reference(path) == (1, 1)


SITES = """<mujoco model="sites">
  <worldbody>
    <site name="ground_pin" pos="2 0 0" euler="0 0 30"/>
    <body name="crank"><joint name="crank_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
      <body name="coupler" pos="0 1 0"><joint name="coupler_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
        <site name="coupler_end" pos="2 0 0"/>
        <body name="tail" pos="2 0 0"><joint name="tail_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
          <site name="tail_end" pos="0 -1 0" euler="0 0 30"/>
        </body>
      </body>
    </body>
    <body name="rocker" pos="2 0 0"><joint name="rocker_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
      <site name="rocker_end" pos="0 1 0"/>
    </body>
  </worldbody>
  <equality>
    {equality}
  </equality>
</mujoco>
"""


def test_site_connect(tmp_path: Path) -> None:
    """A connect between two sites that coincide at qpos0 (the rocker's end and the
    coupler's end): a planar four-bar and a free tail: F_N = 4 − 2 = 2, C_N = 1."""
    path = _write(tmp_path, SITES.format(equality='<connect site1="rocker_end" site2="coupler_end"/>'))
    model = urdf_ext.load(path)
    (loop,) = model.loops
    assert (loop.predecessor, loop.successor, loop.kind) == ("rocker", "coupler", "spherical")
    assert _counts(path) == (2, 1, 0)
    assert _reference(path) == (2, 1)


def test_site_weld_makes_the_site_frames_coincide(tmp_path: Path) -> None:
    """A weld between the tail's site (turned 30° about z in the tail) and a ground site at
    the same point and angle: the site frames are welded (MuJoCo ignores relpose with sites). Planar
    loop of 3 hinges (crank, coupler, tail) welded to the ground: 6 rows of rank 3 (in-plane
    x, y, θ), F_N = 4 − 3 = 1 (the rocker), C_N = 3."""
    path = _write(tmp_path, SITES.format(equality='<weld site1="tail_end" site2="ground_pin"/>'))
    model = urdf_ext.load(path)
    (loop,) = model.loops
    assert (loop.successor, loop.kind) == ("universe", "fixed")
    # the weld's frame on the tail is the site's: turned 30° about z
    assert np.allclose(loop.predecessor_frame[:2, 0], [np.cos(np.pi / 6), np.sin(np.pi / 6)])
    assert _counts(path) == (1, 3, 0)
    assert _reference(path) == (1, 3)


def test_connect_to_the_world(tmp_path: Path) -> None:
    """A connect with no body2 pins the rocker's end to the world where it is at qpos0:
    the rocker alone is then locked (1 hinge; the pinned point's velocity is ω × (0, 1, 0),
    so the 3 rows have rank 1: C_N 2), the crank–coupler–tail chain keeps its 3 freedoms:
    F_N 3."""
    path = _write(tmp_path, SITES.format(equality='<connect body1="rocker" anchor="0 1 0"/>'))
    (loop,) = urdf_ext.load(path).loops
    assert loop.successor == "universe"
    assert np.allclose(loop.successor_frame[:3, 3], [2.0, 1.0, 0.0])  # MuJoCo's anchor on the world at qpos0
    assert _counts(path) == (3, 2, 0)
    assert _reference(path) == (3, 2)


def test_polynomial_joint_equality_is_its_linear_term(tmp_path: Path) -> None:
    """joint1 = 0.3 + 2·joint2 + 0.5·joint2²: at qpos0 (joint2 = 0) the rate ratio is 2.
    Crank and tail coupled in the open chain: 4 hinges, 1 coupling row: F_N 3, C_N 0."""
    path = _write(tmp_path, SITES.format(
        equality='<joint joint1="tail_pin" joint2="crank_pin" polycoef="0.3 2 0.5 0 0"/>'))
    model = urdf_ext.load(path)
    (coupling,) = model.couplings
    assert coupling.ratio == pytest.approx(2.0)
    assert model.tree.names[coupling.successor_joint] == "tail_pin"
    assert _counts(path) == (3, 0, 0)
    assert _reference(path) == (3, 0)


def test_inactive_equality_is_ignored_with_a_warning(tmp_path: Path) -> None:
    path = _write(tmp_path, SITES.format(equality='<connect site1="rocker_end" site2="coupler_end" active="false"/>'))
    model = urdf_ext.load(path)
    assert model.loops == () and any("inactive" in w for w in model.warnings)


def test_actuators_on_joints_are_independent_others_ignored(tmp_path: Path) -> None:
    text = SITES.format(equality="").replace("</mujoco>", """<tendon><fixed name="t">
      <joint joint="tail_pin" coef="1"/></fixed></tendon>
      <actuator><motor joint="crank_pin"/><position tendon="t"/></actuator></mujoco>""")
    model = urdf_ext.load(_write(tmp_path, text))
    assert dict(model.independent) == {"crank_pin": True}
    assert any("drives no joint directly" in w for w in model.warnings)


@pytest.mark.parametrize(("relative", "stem", "expected"), [
    # 4 hinges a side, one planar connect a side (rank 2), drivers coupled: F_N 8 − 5 = 3, C_N 7 − 5 = 2
    ("mujoco_menagerie/robotiq_2f85/2f85.xml", "2f85", (3, 2, 0)),
    # free base 6 + 13 a leg (a ball at the achilles rod's hip end). A leg's achilles connect
    # closes a spatial loop (rank 3; the rod spins between its two balls: 1 idle), its plantar
    # connect a planar four-bar (rank 2, 1 redundant): F_N 32 − 10 = 22, C_N 2, idle 2
    ("mujoco_menagerie/agility_cassie/cassie.xml", "cassie", (22, 2, 2)),
    ("mujoco_menagerie/ufactory_xarm7/hand.xml", "hand", (1, 2, 0)),
    # planar four-bar, 3 hinges, connect: F_N 1, C_N 1
    ("genesis/four_bar_linkage.xml", "four_bar", (1, 1, 0)),
    # the same closed by a weld (6 rows, rank 3): F_N 0, C_N 3
    ("genesis/four_bar_linkage_weld.xml", "four_bar_weld", (0, 3, 0)),
    # two coaxial hinges in a loop closed by a connect: 3 rows of rank 1: F_N 1, C_N 2
    ("genesis/connect_loop.xml", "connect_loop", (1, 2, 0)),
])
def test_third_party_files(relative: str, stem: str, expected: tuple[int, int, int]) -> None:
    path = EXTERNAL / relative
    if not path.is_file():
        pytest.skip(f"{path} not found")
    assert _counts(path) == expected
    assert _reference(path) == expected[:2]


def test_mujoco_test_model_with_site_and_world_connects() -> None:
    """MuJoCo's connect test model: three free beams, one connected to the world, one to a
    static box, one by sites that are 0.42 m apart at qpos0 (MuJoCo pulls them together).
    The file's pose does not close, which is said in one line; closed, each connect
    removes 3 of a beam's 6 freedoms: F_N 18 − 9 = 9, C_N 0."""
    path = EXTERNAL / "mujoco" / "connect.xml"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    model = urdf_ext.load(path)
    assert [lp.successor for lp in model.loops] == ["universe", "beam2", "beam3"]
    assert [lp.predecessor for lp in model.loops] == ["beam1", "box2", "box3"]
    assert _reference(path) == (9, 0)
    counts = mechscrew.analyse(model, mechscrew.close(model, np.asarray(model.q_ref)).q).local.counts
    assert (counts.net_freedom, counts.redundant_constraints) == (9, 0)


def test_worldbody_sections_merge_across_an_include(tmp_path: Path) -> None:
    """A scene as the Menagerie writes it: the included robot file holds the crank and
    coupler in its ``<worldbody>``, the scene adds the rocker in its own and connects it to
    the coupler's end: the planar four-bar of ``FOUR_BAR_DEFAULT_POS`` (F_N 1, C_N 1), its
    bodies in MuJoCo's order (the included section first)."""
    _write(tmp_path, """<mujoco><worldbody>
      <body name="crank"><joint name="crank_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
        <body name="coupler" pos="0 1 0"><joint name="coupler_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
          <body name="rocker_end" pos="2 0 0"><geom size=".05"/></body>
        </body>
      </body></worldbody></mujoco>""", "robot.xml")
    path = _write(tmp_path, """<mujoco model="scene"><include file="robot.xml"/>
      <worldbody><light pos="0 0 3"/>
        <body name="rocker" pos="2 1 0"><joint name="rocker_pin" type="hinge" axis="0 0 1" pos="0 -1 0"/>
          <geom size=".05"/></body>
      </worldbody>
      <equality><connect name="close" body1="rocker" body2="rocker_end" anchor="0 0 0"/></equality></mujoco>""",
        "scene.xml")
    model = urdf_ext.load(path)
    import pinocchio as pin

    bodies = [f.name for f in model.tree.frames if f.type == pin.FrameType.BODY]
    assert bodies == ["crank", "coupler", "rocker_end", "rocker"]
    assert _counts(path) == (1, 1, 0)
    assert _reference(path) == (1, 1)
