"""Every loop dialect gives the same analysis as its URDF+ equivalent."""

from __future__ import annotations

from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main

from .conftest import MODELS

DIALECTS = MODELS / "dialects"


def _key(model: urdf_ext.ClosedLoopModel, order: int = 6) -> tuple[int, ...]:
    analysis = mechscrew.analyse(model, order=order)
    c, g = analysis.local.counts, analysis.generic.counts
    return (c.loops, c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle, g.net_freedom,
            g.redundant_constraints, int(analysis.singular))


@pytest.mark.parametrize("stem", ["four_bar_connect", "knee_connect"])
def test_mjcf_matches_urdfplus(stem: str) -> None:
    mjcf = urdf_ext.load(DIALECTS / f"{stem}.xml")
    urdf = urdf_ext.load(DIALECTS / f"{stem}.urdf")
    assert _key(mjcf) == _key(urdf)
    assert sorted(lp.name for lp in mjcf.loops) == sorted(lp.name for lp in urdf.loops)
    assert dict(mjcf.independent) == dict(urdf.independent)  # <actuator> ↔ independent="true"


def test_mjcf_four_bar_values() -> None:
    """RRR+S four-bar (1 freedom, 1 redundant force along the pin axes) and a spherical pendulum."""
    analysis = mechscrew.analyse(urdf_ext.load(DIALECTS / "four_bar_connect.xml"))
    c = analysis.local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle) == (1 + 3, 1, 0)
    assert analysis.actuation is not None and analysis.actuation.status == "under-actuated"
    assert analysis.actuation.remaining == 3  # the pendulum swings freely


def test_mjcf_knee_rod_is_idle() -> None:
    analysis = mechscrew.analyse(urdf_ext.load(DIALECTS / "knee_connect.xml"))
    c = analysis.local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == (3, 0, 1, 2)
    assert [i.link for i in analysis.local.idle_freedoms] == ["achilles_rod"]
    assert analysis.actuation is not None and analysis.actuation.status == "determinate"


def test_mjcf_keeps_every_top_level_body() -> None:
    """Pinocchio 4.1 alone drops all top-level bodies but the first; mechscrew must not."""
    model = urdf_ext.load(DIALECTS / "four_bar_connect.xml")
    links = {link for body in model.bodies for link in body.links}
    assert {"crank", "coupler", "rocker", "pendulum"} <= links
    assert model.tree.nv == 3 + 6


def test_mjcf_joint_equality_is_a_coupling(tmp_path: Path) -> None:
    text = (DIALECTS / "four_bar_connect.xml").read_text().replace(
        "</equality>", '<joint name="gear" joint1="rocker_pin" joint2="crank_pin" polycoef="0 0.5 0 0 0"/></equality>')
    path = tmp_path / "geared.xml"
    path.write_text(text)
    model = urdf_ext.load(path)
    assert [(c.name, c.ratio) for c in model.couplings] == [("gear", 0.5)]
    c = mechscrew.analyse(model).local.counts
    # The gear ratio is not the linkage's: it locks the four-bar (1 freedom less, no more redundancy).
    assert (c.net_freedom, c.redundant_constraints) == (3, 1)


def test_sdf_four_bar() -> None:
    """A four-bar as an SDFormat native loop: F_N = 1, C_N = 3 spatially, 0 in the plane."""
    model = urdf_ext.load(DIALECTS / "four_bar.sdf")
    assert [lp.name for lp in model.loops] == ["joint_D"]
    assert _key(model) == (1, 4, 1, 3, 0, 1, 3, 0)
    assert _key(model, order=3)[3] == 0


def _robots() -> Path:
    robots = mechscrew.robots_dir()
    if robots is None:
        pytest.skip("example-robot-data is not installed")
    return robots


def test_cassie_by_name(capsys) -> None:
    """``mechscrew check cassie`` is example-robot-data's cassie.sdf with a free-flyer pelvis.

    Per leg, cassie.sdf has three loops: the Achilles rod (ball at the hip, revolute at
    the heel spring), the plantar rod (revolute at the foot crank, ball at the foot) and
    a knee-spring triangle (knee → spring revolute, knee → shin revolute, shin → spring
    prismatic); five motor rotors ("-reference" links) turn on their own revolute joints
    and are geared to the leg joints (10 couplings). By hand, on one leg: the plantar loop
    R-R-S-R has three parallel revolutes, so it moves in a plane with 1 freedom and carries
    1 redundant force along the common axis. The spring triangle would move (1 freedom,
    4 redundant) if its prismatic axis were perpendicular to the line of its two pivots;
    the file's rounded angles (1.5708, 0.7854) leave it 4.2e-5 rad off, so at first order
    it is rigid: 3 redundant constraints and the knee-shin joint locked (the smallest kept
    singular value, 1.3e-7, says how close it is). The Achilles loop (5 R + S) keeps 2
    freedoms, of which the locked knee-shin joint takes 1. Leg: 3 hip + 1 + 1 = 5
    freedoms, 1 + 3 = 4 redundant. Robot: 6 (pelvis) + 2 × 5 = 16, C_N = 8.
    """
    _robots()
    assert main(["check", "cassie", "--format", "json", "--expect", "loops=6,net_freedom=16,redundant=8,idle=0"]) == 0
    model = urdf_ext.load(_robots() / "cassie_description/robots/cassie.sdf", floating=True)
    assert len(model.loops) == 6 and len(model.couplings) == 10
    kinds = sorted(lp.kind for lp in model.loops)
    assert kinds == ["prismatic", "prismatic", "spherical", "spherical", "spherical", "spherical"]
    analysis = mechscrew.analyse(model)
    carried = {joint for r in analysis.local.redundancies for joint in r.joints}
    assert {"left-shin-spring-joint", "right-shin-spring-joint", "left-plantar-foot-joint",
            "right-plantar-foot-joint"} <= carried
    assert {"left-knee-shin-joint", "right-knee-shin-joint"} <= set(analysis.local.locked_freedoms)
    # The triangle's near-singularity shows in the margin (the smallest kept singular value of
    # the ranked network, each leg's own columns eliminated first), far above the 1e-8 threshold.
    assert 1e-8 < analysis.local.motion_margin.smallest_kept < 1e-5
    # With a tolerance coarser than the file's rounding, the spring triangles move.
    loose = mechscrew.analyse(model, tol=mechscrew.Tolerances(rank=1e-5, gap=0.999)).local.counts
    assert (loose.net_freedom, loose.redundant_constraints) == (18, 10)


@pytest.mark.parametrize(("name", "f_n", "c_n"), [
    ("cassie_v2", 6 + 2 * 6, 2),  # free-flyer pelvis; per leg 3 hip + 2 Achilles loop + 1 foot, 1 redundant
    ("cassie_wo_gearbox_spring", 1 + 2 * 6, 2),  # the file slides the pelvis on a prismatic joint "static"
    ("cassie_simple", 1 + 2 * 5, 0),  # see below
])
def test_cassie_variants(name: str, f_n: int, c_n: int) -> None:
    """Files without the spring triangles: 4 loops.

    cassie_simple.sdf turns the plantar rod by 0.1 rad of yaw (rpy 1.5708 1.3639 0.1
    where cassie_v2.sdf has 1.5708 1.3439 0), which tilts the crank-rod axis 5.7° off the
    other plantar axes: the R-R-S-R foot loop is then a generic spatial loop with 6
    freedoms and 6 constraints, so the foot is locked and the loop carries no redundancy.
    """
    robot = mechscrew.ROBOTS[name]
    model = urdf_ext.load(robot.file(_robots()), floating=robot.floating)
    analysis = mechscrew.analyse(model)
    c = analysis.local.counts
    assert (c.loops, c.net_freedom, c.redundant_constraints, c.idle) == (4, f_n, c_n, 0)
    if name == "cassie_simple":
        assert {"left-foot-op", "right-foot-op"} <= set(analysis.local.locked_freedoms)


def _four_bar_with(tmp_path: Path, loop_xml: str, namespaces: str = "") -> Path:
    text = (MODELS / "four_bar.urdf").read_text()
    start = text.index("  <loop")
    end = text.index("</loop>") + len("</loop>")
    text = text[:start] + loop_xml + text[end:]
    if namespaces:
        text = text.replace('<robot name="four_bar"', f'<robot name="four_bar" {namespaces}', 1)
    path = tmp_path / "variant.urdf"
    path.write_text(text)
    return path


B_COUPLER = "3.631675632008827 1.6765834616485056 0"
B_ROCKER = "0.38167563200882704 2.9756215673251636 0"


def _four_bar_text() -> str:
    return (MODELS / "four_bar.urdf").read_text()


def test_four_bar_urdf_has_expected_head() -> None:
    assert '<robot name="four_bar"' in _four_bar_text()


@pytest.mark.parametrize("dialect", ["isaac", "gazebo"])
def test_urdf_revolute_dialects_match_loop(dialect: str, tmp_path: Path) -> None:
    if dialect == "isaac":
        loop = (f'<loop_joint name="B" type="revolute"><link1 link="coupler" xyz="{B_COUPLER}" rpy="0 0 0"/>'
                f'<link2 link="rocker" xyz="{B_ROCKER}" rpy="0 0 0"/><axis xyz="0 0 1"/></loop_joint>')
    else:
        loop = (f'<gazebo><joint name="B" type="revolute"><parent>coupler</parent><child>rocker</child>'
                f'<pose>{B_ROCKER} 0 0 0</pose><axis><xyz>0 0 1</xyz></axis></joint></gazebo>')
    variant = urdf_ext.load(_four_bar_with(tmp_path, loop))
    assert _key(variant) == _key(urdf_ext.load(MODELS / "four_bar.urdf"))
    assert _key(variant, 3) == _key(urdf_ext.load(MODELS / "four_bar.urdf"), 3)


def test_drake_ball_constraint_matches_spherical_loop(tmp_path: Path) -> None:
    drake = (f'<drake:ball_constraint><drake:ball_constraint_body_A name="coupler"/>'
             f'<drake:ball_constraint_body_B name="rocker"/><drake:ball_constraint_p_AP value="{B_COUPLER}"/>'
             f'<drake:ball_constraint_p_BQ value="{B_ROCKER}"/></drake:ball_constraint>')
    loop = (f'<loop name="B" type="spherical"><predecessor link="coupler"><origin xyz="{B_COUPLER}"/></predecessor>'
            f'<successor link="rocker"><origin xyz="{B_ROCKER}"/></successor></loop>')
    a = urdf_ext.load(_four_bar_with(tmp_path, drake, 'xmlns:drake="http://drake.mit.edu"'))
    b = urdf_ext.load(_four_bar_with(tmp_path, loop))
    assert len(a.loops) == 1 and a.loops[0].kind == "spherical"
    assert _key(a) == _key(b) == (1, 6, 1, 1, 0, 1, 1, 0)


def test_mimic_is_a_coupling(tmp_path: Path) -> None:
    text = _four_bar_text().replace(
        '<joint name="D" type="revolute"><parent link="ground"/><child link="rocker"/>',
        '<joint name="D" type="revolute"><parent link="ground"/><child link="rocker"/>'
        '<mimic joint="O" multiplier="2"/>',
    )
    path = tmp_path / "mimic.urdf"
    path.write_text(text)
    model = urdf_ext.load(path)
    assert [(c.name, c.ratio) for c in model.couplings] == [("D:mimic", 2.0)]
    c = mechscrew.analyse(model).local.counts
    assert (c.net_freedom, c.redundant_constraints) == (0, 3)  # the mimic's ratio is not the linkage's: it locks it


def test_transmissions_declare_actuated_joints(tmp_path: Path) -> None:
    text = _four_bar_text().replace(
        "</robot>", '<transmission name="t"><type>SimpleTransmission</type><joint name="O"/></transmission></robot>')
    path = tmp_path / "transmission.urdf"
    path.write_text(text)
    analysis = mechscrew.analyse(urdf_ext.load(path))
    assert analysis.actuation is not None and analysis.actuation.actuated == ("O",)
    assert analysis.actuation.status == "determinate"
