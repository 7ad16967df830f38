"""SDFormat as its specification says: screws, axes, every joint type, real files (worlds, nested
models, includes and free bases: tests/test_sdf_worlds.py).

Every count is derived by hand in the test's docstring or comment (joints, loops,
Grübler–Kutzbach, and the geometry of each loop); pitches are checked on the joint screws
mechscrew computes, as the ratio of the translation along the axis to the rotation.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext

from ._sdf_models import LINK, _counts, _one_error, _twist, _write
from .conftest import SHARED

EXTERNAL = SHARED / "data" / "external"
PR2 = EXTERNAL / "sdformat" / "pr2.sdf"
DEMO = EXTERNAL / "gz_sim" / "demo_joint_types.sdf"


def _pitch_of(twist: np.ndarray) -> float:
    """Translation along the axis per radian turned: ω·v / ω·ω [m/rad]."""
    omega, v = twist[:3], twist[3:]
    return float(omega @ v / (omega @ omega))


# --- screw joints -------------------------------------------------------------------------

def _screw_model(version: str, pitch_xml: str, axis: str = "0 0 1") -> str:
    return f"""<?xml version="1.0"?>
<sdf version="{version}">
  <model name="screw">
    <link name="nut"><pose>0.3 0.2 0.1 0 0 0</pose></link>
    <joint name="lead" type="screw">
      <parent>world</parent><child>nut</child>{pitch_xml}
      <axis><xyz>{axis}</xyz></axis>
    </joint>
  </model>
</sdf>"""


# SDFormat ≤ 1.9: thread_pitch [rad/m], positive = left-handed: h = −1/p [m/rad].
# SDFormat ≥ 1.10: screw_thread_pitch [m/rev], positive = right-handed: h = L/2π.
SCREWS = {
    "1.6 thread_pitch 20 rad/m (left-handed)": ("1.6", "<thread_pitch>20</thread_pitch>", -1 / 20),
    "1.6 thread_pitch -20 rad/m (right-handed)": ("1.6", "<thread_pitch>-20</thread_pitch>", 1 / 20),
    "1.10 screw_thread_pitch 0.002 m/rev (right-handed)": (
        "1.10", "<screw_thread_pitch>0.002</screw_thread_pitch>", 0.002 / (2 * math.pi)),
    "1.10 screw_thread_pitch -0.002 m/rev (left-handed)": (
        "1.10", "<screw_thread_pitch>-0.002</screw_thread_pitch>", -0.002 / (2 * math.pi)),
    "1.10 both: screw_thread_pitch wins": (
        "1.10", "<screw_thread_pitch>0.5</screw_thread_pitch><thread_pitch>99</thread_pitch>", 0.5 / (2 * math.pi)),
    "1.11 thread_pitch only (deprecated, still read)": ("1.11", "<thread_pitch>-12.566</thread_pitch>", 1 / 12.566),
    "1.9 screw_thread_pitch is not 1.9's: thread_pitch default 1 rad/m": (
        "1.9", "<screw_thread_pitch>0.5</screw_thread_pitch>", -1.0),
    "1.10 default 1 m/rev": ("1.10", "", 1 / (2 * math.pi)),
}


@pytest.mark.parametrize("case", sorted(SCREWS))
def test_screw_joint_pitch(case: str, tmp_path: Path) -> None:
    """A screw joint is Pinocchio's helical joint: its twist advances h metres per radian along the axis."""
    version, pitch_xml, expected = SCREWS[case]
    model = urdf_ext.load(_write(tmp_path, _screw_model(version, pitch_xml)))
    (edge,) = model.tree_joints
    assert edge.kind == "helical" and model.loops == ()
    assert "Helical" in model.tree.joints[edge.joints[0]].shortname()
    twist = _twist(model, "lead")
    assert np.allclose(twist[:3], [0, 0, 1])
    assert _pitch_of(twist) == pytest.approx(expected, rel=1e-12)
    # The axis passes through the nut's origin (0.3, 0.2, ·): v = −ω × p + h ω.
    assert np.allclose(twist[3:5], [0.2, -0.3])
    # Turned by 0.7 rad, the nut has advanced 0.7 h along the axis (finite motion, not only velocity).
    import pinocchio as pin

    q = np.array(model.q_ref)
    q[model.tree.joints[edge.joints[0]].idx_q] = 0.7
    data = model.tree.createData()
    pin.framesForwardKinematics(model.tree, data, q)
    nut = data.oMf[model.tree.getFrameId("nut", pin.FrameType.BODY)]
    assert nut.translation[2] - 0.1 == pytest.approx(0.7 * expected, rel=1e-9, abs=1e-15)
    assert np.allclose(nut.translation[:2], [0.3, 0.2])
    # The same thread written in the other version's convention is the same joint.
    if version == "1.6":
        lead = -2 * math.pi / float(pitch_xml.split(">")[1].split("<")[0])
        other = urdf_ext.load(_write(tmp_path, _screw_model(
            "1.10", f"<screw_thread_pitch>{lead!r}</screw_thread_pitch>"), "other.sdf"))
        assert np.allclose(_twist(other, "lead"), twist)


def test_screw_pitch_warnings(tmp_path: Path) -> None:
    ignored = urdf_ext.load(_write(tmp_path, _screw_model("1.9", "<screw_thread_pitch>0.5</screw_thread_pitch>")))
    assert any("SDFormat 1.10 and later" in w and "thread_pitch" in w for w in ignored.warnings)
    default = urdf_ext.load(_write(tmp_path, _screw_model("1.10", ""), "default.sdf"))
    assert any("1 m per revolution" in w for w in default.warnings)


@pytest.mark.parametrize("value", ["0", "1e-300"])
def test_vanishing_thread_pitch_is_one_line(value: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, _screw_model("1.6", f"<thread_pitch>{value}</thread_pitch>"))
    line = _one_error(capsys, ["check", str(path)])
    assert str(path) in line and "thread_pitch" in line and "lead" in line


@pytest.mark.parametrize("command", [["suggest"], ["export", "--to", "urdfplus"]])
def test_rewriting_a_screw_is_one_line(command: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The rewriters carry no pitch: a screw is refused, never written as a zero-pitch helical."""
    for name, text in (("tree.sdf", _screw_model("1.6", "<thread_pitch>20</thread_pitch>")),
                       ("loop.sdf", _lift(0.0))):
        path = _write(tmp_path, text, name)
        line = _one_error(capsys, [command[0], str(path), *command[1:]])
        assert "helical" in line and ("lead" in line or "thread" in line)


def _lift(offset: float, version: str = "1.6", pitch: str = "<thread_pitch>3141.6</thread_pitch>") -> str:
    """PR2's torso: the column slides (P z), a motor screw turns on the base (R z) and drives the
    column through a screw joint (H z) whose axis is ``offset`` metres from the motor's."""
    return f"""<?xml version="1.0"?>
<sdf version="{version}">
  <model name="lift">
    <link name="base"/>
    <link name="column"><pose>0.2 0 0.5 0 0 0</pose></link>
    <link name="screw"><pose>-0.15 0 0.4 0 0 0</pose></link>
    <joint name="fix" type="fixed"><parent>world</parent><child>base</child></joint>
    <joint name="slide" type="prismatic"><parent>base</parent><child>column</child>
      <axis><xyz>0 0 1</xyz></axis></joint>
    <joint name="motor" type="revolute"><parent>base</parent><child>screw</child>
      <axis><xyz>0 0 1</xyz></axis></joint>
    <joint name="thread" type="screw"><parent>column</parent><child>screw</child>{pitch}
      <pose>{offset} 0 0 0 0 0</pose><axis><xyz>0 0 1</xyz></axis></joint>
  </model>
</sdf>"""


def test_screw_as_loop_joint(tmp_path: Path) -> None:
    """The screw closes the loop P–R–H (it is the chord: the tree takes the fixed, prismatic
    and revolute joints first).

    Coaxial R and H: their twists differ by h·(0; z), the prismatic's: the 3 columns have
    rank 2, so F_N = 3 − 2 = 1 (turning the motor lifts the column) and C_N = 6 − 2 = 4.
    H offset from R (parallel axes 0.05 m apart): the three columns are independent, the
    loop is rigid, F_N = 0 and C_N = 6 − 3 = 3.
    """
    model = urdf_ext.load(_write(tmp_path, _lift(0.0)))
    (loop,) = model.loops
    assert (loop.name, loop.kind) == ("thread", "helical")
    assert loop.pitch == pytest.approx(-1 / 3141.6, rel=1e-12)
    assert _counts(model) == (1, 3, 1, 4, 0)
    assert _counts(urdf_ext.load(_write(tmp_path, _lift(0.05), "offset.sdf"))) == (1, 3, 0, 3, 0)


# --- SDFormat 1.4 axes --------------------------------------------------------------------

@pytest.mark.parametrize(("version", "upm", "expected"), [
    ("1.4", "", (1, 0, 0)),  # SDFormat 1.4: axes are the model's
    ("1.5", "", (0, 1, 0)),  # 1.5 and 1.6: the joint frame (the child link's, turned 90° about z) ...
    ("1.6", "<use_parent_model_frame>true</use_parent_model_frame>", (1, 0, 0)),  # ... unless told
    ("1.7", "<use_parent_model_frame>true</use_parent_model_frame>", (0, 1, 0)),  # 1.7: expressed_in instead
])
def test_axis_frame_follows_the_version(version: str, upm: str, expected: tuple[int, ...], tmp_path: Path) -> None:
    text = f"""<sdf version="{version}"><model name="m">
      <link name="arm"><pose>0 0 0 0 0 1.5707963267948966</pose></link>
      <joint name="hinge" type="revolute"><parent>world</parent><child>arm</child>
        <axis><xyz>1 0 0</xyz>{upm}</axis></joint></model></sdf>"""
    model = urdf_ext.load(_write(tmp_path, text))
    assert np.allclose(_twist(model, "hinge")[:3], expected, atol=1e-12)


# --- every joint type ---------------------------------------------------------------------

def _four_bar(kind: str, extra: str = "") -> str:
    """A planar four-bar in the x-z plane (hinges about y); joint C of type ``kind``."""
    return f"""<sdf version="1.8"><model name="fb">
      <link name="crank"/><link name="coupler"><pose>0 0 1 0 0 0</pose></link>
      <link name="rocker"><pose>2 0 0 0 0 0</pose></link>
      <joint name="A" type="revolute"><parent>world</parent><child>crank</child><axis><xyz>0 1 0</xyz></axis></joint>
      <joint name="B" type="revolute"><parent>crank</parent><child>coupler</child><axis><xyz>0 1 0</xyz></axis>
        </joint>
      <joint name="D" type="revolute"><parent>world</parent><child>rocker</child><axis><xyz>0 1 0</xyz></axis>
        </joint>
      <joint name="C" type="{kind}"><parent>coupler</parent><child>rocker</child><pose>0 0 1.2 0 0 0</pose>
        <axis><xyz>0 1 0</xyz></axis>{extra}</joint>
    </model></sdf>"""


@pytest.mark.parametrize("kind", ["universal", "revolute2"])
def test_two_axis_joints(kind: str, tmp_path: Path) -> None:
    """A four-bar whose joint C has a second axis along x (in the plane): the chord is C (two
    freedoms weigh more). In-plane the four y-rotations have rank 3 (1 freedom); C's x-rotation
    is the only column with ω_x, so nothing balances it and it stays locked: rank 4,
    F = 5, F_N = 5 − 4 = 1, C_N = 6 − 4 = 2 (a 4R four-bar has C_N = 3)."""
    model = urdf_ext.load(_write(tmp_path, _four_bar(kind, "<axis2><xyz>1 0 0</xyz></axis2>")))
    (loop,) = model.loops
    assert (loop.name, loop.kind) == ("C", "universal")
    analysis = mechscrew.analyse(model)
    c = analysis.local.counts
    assert (c.loops, c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle) == (1, 5, 1, 2, 0)
    assert analysis.local.locked_freedoms == ("C:r2",)
    # In the tree (a pendulum on it): two freedoms, a universal edge.
    text = f"""<sdf version="1.8"><model name="u">{LINK.format(name="arm", pose="0 0 -1 0 0 0")}
      <joint name="U" type="{kind}"><parent>world</parent><child>arm</child><axis><xyz>1 0 0</xyz></axis>
      <axis2><xyz>0 1 0</xyz></axis2></joint></model></sdf>"""
    tree = urdf_ext.load(_write(tmp_path, text, "tree.sdf"))
    assert [tj.kind for tj in tree.tree_joints] == ["universal"]
    assert _counts(tree) == (0, 2, 2, 0, 0)


def test_gearbox_is_a_coupling(tmp_path: Path) -> None:
    """Two revolutes on a fixed base geared (θ_child = −ratio θ_parent, SDFormat's sign): one
    coupling row, F = 2, F_N = 1. The gearbox's second axis reversed flips the ratio's sign."""
    def text(axis2: str) -> str:
        return f"""<sdf version="1.7"><model name="g">
      <link name="frame"/><link name="in"><pose>0 0 1 0 0 0</pose></link><link name="out"><pose>1 0 1 0 0 0</pose>
      </link>
      <joint name="fix" type="fixed"><parent>world</parent><child>frame</child></joint>
      <joint name="j_in" type="revolute"><parent>frame</parent><child>in</child><axis><xyz>0 1 0</xyz></axis></joint>
      <joint name="j_out" type="revolute"><parent>frame</parent><child>out</child><axis><xyz>0 1 0</xyz></axis>
      </joint>
      <joint name="gear" type="gearbox"><parent>in</parent><child>out</child>
        <gearbox_reference_body>frame</gearbox_reference_body><gearbox_ratio>3</gearbox_ratio>
        <axis><xyz>0 1 0</xyz></axis><axis2><xyz>{axis2}</xyz></axis2></joint></model></sdf>"""
    model = urdf_ext.load(_write(tmp_path, text("0 1 0")))
    assert [(c.name, c.ratio) for c in model.couplings] == [("gear", -3.0)]
    assert _counts(model) == (0, 2, 1, 0, 0)
    flipped = urdf_ext.load(_write(tmp_path, text("0 -1 0"), "flipped.sdf"))
    assert [c.ratio for c in flipped.couplings] == [3.0]


def _mimic_model(version: str, reversed_follower: bool) -> str:
    ends = "<parent>b</parent><child>base</child>" if reversed_follower else "<parent>base</parent><child>b</child>"
    return f"""<sdf version="{version}"><model name="m">
      <link name="base"/><link name="a"><pose>1 0 0 0 0 0</pose></link><link name="b"><pose>-1 0 0 0 0 0</pose></link>
      <joint name="fix" type="fixed"><parent>world</parent><child>base</child></joint>
      <joint name="lead" type="revolute"><parent>base</parent><child>a</child><axis><xyz>0 0 1</xyz></axis></joint>
      <joint name="follow" type="revolute">{ends}<axis><xyz>0 0 1</xyz>
        <mimic joint="lead" axis="axis"><multiplier>2</multiplier><offset>0.1</offset><reference>0</reference></mimic>
      </axis></joint></model></sdf>"""


@pytest.mark.parametrize(("reversed_follower", "ratio"), [(False, 2.0), (True, -2.0)])
def test_mimic_is_a_coupling(reversed_follower: bool, ratio: float, tmp_path: Path) -> None:
    """SDFormat 1.11 ``<mimic>``: follower = 2 · leader + offset, one coupling row: F = 2, F_N = 1.
    When the tree runs the follower backwards (its child is the base), its coordinate is the
    SDFormat angle's opposite, so the tree's ratio is −2."""
    model = urdf_ext.load(_write(tmp_path, _mimic_model("1.11", reversed_follower)))
    assert [(c.name, c.ratio) for c in model.couplings] == [("follow:mimic", ratio)]
    assert _counts(model) == (0, 2, 1, 0, 0)
    older = urdf_ext.load(_write(tmp_path, _mimic_model("1.10", reversed_follower), "older.sdf"))
    assert older.couplings == () and any("1.11 and later" in w for w in older.warnings)
    assert _counts(older) == (0, 2, 2, 0, 0)


def test_every_joint_type_is_read_and_others_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, _four_bar("hinge"))
    line = _one_error(capsys, ["check", str(path)])
    assert "'hinge'" in line and "screw" in line and "gearbox" in line and "revolute2" in line


# --- real files -----------------------------------------------------------------------------

def _external(path: Path) -> Path:
    if not path.is_file():
        pytest.skip(f"{path} not found")
    return path


def test_gz_sim_demo_joint_types() -> None:
    """gz-sim's demo world: a static ground plane beside demo_joint_types, which has no joint
    to the world (free). Its fixed joints weld eight stands and one arm to heavy_base; what
    moves on it: revolute 1, gearbox input and output revolutes 1 + 1, revolute2 2,
    prismatic 1, ball 3, screw 1, universal 2, with the free base 6: F = 18 over 10 bodies
    and 9 joints, no loop. The gearbox (ratio 5; both gearbox axes are the world's x, as are
    the geared joints' axes, the output's turned there by its link's pitch of 90°) is one
    coupling row θ_out = −5 θ_in: F_N = 17, C_N = 0. Grübler 6 (10 − 9 − 1) + 18 − 1 = 17.
    The screw's thread_pitch 20 rad/m (SDFormat 1.6, left-handed) is h = −0.05 m/rad."""
    model = urdf_ext.load(_external(DEMO))
    assert model.name == "demo_joint_types" and model.base == "floating (SDFormat: no joint to world)"
    assert sorted(tj.kind for tj in model.tree_joints) == [
        "floating", "helical", "prismatic", "revolute", "revolute", "revolute", "spherical", "universal",
        "universal"]
    assert [(c.name, c.ratio) for c in model.couplings] == [("gearbox_demo", -5.0)]
    assert _pitch_of(_twist(model, "screw_demo")) == pytest.approx(-0.05, rel=1e-12)
    c = mechscrew.analyse(model).local.counts
    assert (c.links, c.joints, c.loops, c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle,
            c.gruebler_mobility) == (10, 9, 0, 18, 17, 0, 0, 17)


def test_pr2_sdformat_1_4() -> None:
    """Gazebo's PR2 (SDFormat 1.4, no joint to the world: free). 48 links, 58 joints, none
    fixed: F = 6 + 58 = 64, loops 58 − 48 + 1 = 11; every link frame is unrotated, so the 1.4
    model-frame axes are the joint frames' too.

    * Torso (1 loop): the column slides (P z); a motor screw turns on the base (R z) and
      drives the column through a screw joint (H z, thread_pitch 3141.6 rad/m:
      h = −3.18e-4 m/rad) on the same line x = −0.15, y = 0. H − R = h·P: rank 2, F_N 1, C_N 4.
    * Each gripper (5 loops, 13 joints, 8 links on the wrist): the two fingers are
      parallelograms (pivots 0.0914 m × 0.0277 m), so both tips translate in the plane; the
      prismatic between the tips keeps their x equal, which makes the fingers turn together
      (in-plane rank 8 of 9 freedoms, the tips' equal rotation being redundant, plus 3
      out-of-plane constraints per loop). The slider (P x) and the motor screw (R y) reach
      both tips through screws along y of opposite hand (±3.18e-4 m/rad): the screw link
      turns a = 0.0914 θ̇ / 3.18e-4 and the slider follows the tips' x. One freedom in all:
      rank 13 − 1 = 12, C_N = 30 − 12 = 18.
    * The rest is a tree: 4 casters × 3, head 2, two arms × 7, laser tilt 1, base 6: 35.

    F_N = 35 + 1 + 2 × 1 = 38, C_N = 4 + 2 × 18 = 40. At the file's pose both arms are
    straight: upper-arm roll, forearm roll and wrist roll share one line, but the arms are open
    chains (each part hangs from the rest through one joint) and the line-up is the pose's: no
    idle freedom, mobility 38.
    """
    model = urdf_ext.load(_external(PR2))
    assert model.base == "floating (SDFormat: no joint to world)"
    helical = sorted(lp.name for lp in model.loops if lp.kind == "helical")
    assert len(model.loops) == 11 and len(helical) == 3
    tree_helical = [tj.name for tj in model.tree_joints if tj.kind == "helical"]
    assert len(tree_helical) == 2  # the five screw joints (torso, 2 per gripper): three chords, two in the tree
    pitches = sorted(round(lp.pitch * 3141.6, 12) for lp in model.loops if lp.kind == "helical")
    assert all(abs(abs(p) - 1.0) < 1e-9 for p in pitches)
    torso = next(lp for lp in model.loops if lp.name == "torso_lift_screw_torso_lift_joint")
    assert torso.pitch == pytest.approx(-1 / 3141.6, rel=1e-12)
    c = mechscrew.analyse(model).local.counts
    assert (c.links, c.joints, c.loops, c.gross_freedom) == (49, 59, 11, 64)
    assert (c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == (38, 40, 0, 38)
    fixed = mechscrew.analyse(urdf_ext.load(PR2, floating=False)).local.counts
    assert (fixed.gross_freedom, fixed.net_freedom, fixed.redundant_constraints) == (58, 32, 40)


def _gimbal(geometry: str) -> str:
    """A pendulum on a ball at the origin written as three hinges (``revolute``, ``continuous``,
    ``revolute``: SDFormat's unbounded hinge too) through two links of zero mass; ``geometry``
    goes in the first of them."""
    zero = "<inertial><mass>0</mass></inertial>"
    return f"""<sdf version="1.8"><model name="b">
  <link name="g1">{zero}{geometry}</link><link name="g2">{zero}</link><link name="arm"><pose>0 0 -1 0 0 0</pose></link>
  <joint name="S_rx" type="revolute"><parent>world</parent><child>g1</child><axis><xyz>1 0 0</xyz></axis></joint>
  <joint name="S_ry" type="continuous"><parent>g1</parent><child>g2</child><axis><xyz>0 1 0</xyz></axis></joint>
  <joint name="S_rz" type="revolute"><parent>g2</parent><child>arm</child><pose>0 0 1 0 0 0</pose>
    <axis><xyz>0 0 1</xyz></axis></joint>
</model></sdf>"""


@pytest.mark.parametrize("geometry", ["", "<visual name='v'><geometry><sphere><radius>0.01</radius></sphere></geometry>"
                                      "</visual>", "<collision name='c'><geometry><box><size>1 1 1</size></box>"
                                      "</geometry></collision>"], ids=["none", "visual", "collision"])
def test_hinges_through_massless_links_fold_into_a_ball(geometry: str, tmp_path: Path) -> None:
    """Links of zero mass and no geometry between concurrent hinges are joint internals: one
    spherical joint (n 2, F 3). A visual or a collision makes the link a body, even at zero
    mass: a revolute to it, then the other two hinges folded (a universal joint), n 3."""
    model = urdf_ext.load(_write(tmp_path, _gimbal(geometry)))
    kinds = [tj.kind for tj in model.tree_joints]
    assert kinds == (["spherical"] if not geometry else ["revolute", "universal"])
    assert len(model.bodies) == (2 if not geometry else 3)
