"""Drake's URDF conventions (urdf_ext._drake): the implicit world, free bodies, ball
constraints to the world, force elements; and Drake's Strandbeest example as published.

Every count is derived by hand in the test's docstring or comments.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main
from urdf_ext import DescriptionError

from .conftest import SHARED

DRAKE = 'xmlns:drake="http://drake.mit.edu"'
STRANDBEEST = SHARED / "data" / "external" / "drake_strandbeest"
LINK = '<link name="{0}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>' \
       "</inertial></link>"


def _write(tmp_path: Path, body: str, name: str = "drake.urdf") -> Path:
    path = tmp_path / name
    path.write_text(f'<robot name="r" {DRAKE}>{body}</robot>')
    return path


def _revolute(name: str, parent: str, child: str, xyz: str = "0 0 0", axis: str = "0 0 1") -> str:
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/><axis xyz="{axis}"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>')


def _ball(a: str, p_ap: str, b: str, p_bq: str) -> str:
    return (f'<drake:ball_constraint><drake:ball_constraint_body_A name="{a}"/>'
            f'<drake:ball_constraint_p_AP value="{p_ap}"/><drake:ball_constraint_body_B name="{b}"/>'
            f'<drake:ball_constraint_p_BQ value="{p_bq}"/></drake:ball_constraint>')


def _counts(model: urdf_ext.ClosedLoopModel) -> tuple[int, int, int, int]:
    c = mechscrew.analyse(model).local.counts
    return c.gruebler_mobility, c.mobility, c.redundant_constraints, c.idle


def test_parent_world_needs_no_link(tmp_path: Path) -> None:
    """A 2R arm hung from Drake's implicit world: 2 freedoms, fixed base, as with an explicit world link."""
    body = LINK.format("a") + LINK.format("b") + _revolute("j1", "world", "a") + _revolute("j2", "a", "b", "1 0 0")
    implicit = urdf_ext.load(_write(tmp_path, body, "implicit.urdf"))
    explicit = urdf_ext.load(_write(tmp_path, '<link name="world"/>' + body, "explicit.urdf"))
    for model in (implicit, explicit):
        assert model.tree.nv == 2
        assert [tj.kind for tj in model.tree_joints] == ["revolute", "revolute"]  # no free-flyer
        assert "world" in model.bodies[0].links  # the world is the ground
        assert _counts(model) == (2, 2, 0, 0)
    assert not any("free" in w for w in implicit.warnings)


def test_link_named_world_as_child_is_still_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, LINK.format("a") + _revolute("j", "a", "world"))
    with pytest.raises(DescriptionError, match="is not a link of this robot"):
        urdf_ext.load(path)


def test_two_unconnected_roots_both_float(tmp_path: Path) -> None:
    """Two free bodies: 2 × 6 = 12 freedoms, mobility 12 (no loop); a third link hanging from one by a hinge: 13."""
    model = urdf_ext.load(_write(tmp_path, LINK.format("a") + LINK.format("b")))
    assert (model.tree.nq, model.tree.nv) == (14, 12)
    assert sorted(tj.kind for tj in model.tree_joints) == ["floating", "floating"]
    assert _counts(model) == (12, 12, 0, 0)
    assert any("2 links without a parent joint ('a', 'b')" in w for w in model.warnings)
    hinged = urdf_ext.load(_write(tmp_path, LINK.format("a") + LINK.format("b") + LINK.format("c")
                                  + _revolute("h", "a", "c", "1 0 0")))
    assert hinged.tree.nv == 6 + 6 + 1
    assert _counts(hinged) == (13, 13, 0, 0)


def test_free_body_beside_world_floats_and_a_single_root_stays_fixed(tmp_path: Path) -> None:
    """Drake's Strandbeest pattern: a floor welded to the world and a free frame; then the old single-tree rule."""
    body = (LINK.format("floor") + LINK.format("frame") + LINK.format("arm")
            + '<joint name="weld" type="fixed"><parent link="world"/><child link="floor"/></joint>'
            + _revolute("hinge", "frame", "arm"))
    model = urdf_ext.load(_write(tmp_path, body))
    assert model.tree.nv == 6 + 1  # the frame floats, the floor does not
    assert [tj.kind for tj in model.tree_joints] == ["floating", "revolute"]
    assert "floor" in model.bodies[0].links
    floated = urdf_ext.load(_write(tmp_path, body), floating=True)
    assert floated.tree.nv == 7  # --floating cannot float the world: the same tree, and a remark
    assert any("a floating base has no effect" in w for w in floated.warnings)
    single = _write(tmp_path, LINK.format("base") + LINK.format("arm") + _revolute("hinge", "base", "arm"), "one.urdf")
    assert urdf_ext.load(single).tree.nv == 1  # one root, no world: fixed, as before
    assert urdf_ext.load(single, floating=True).tree.nv == 7  # and floated on request


def _plain(tmp_path: Path, body: str, name: str = "plain.urdf") -> Path:
    """A URDF without Drake's namespace."""
    path = tmp_path / name
    path.write_text(f'<robot name="r">{body}</robot>')
    return path


@pytest.mark.parametrize(("body", "roots"), [
    (LINK.format("a") + LINK.format("b"), "'a', 'b'"),  # two free bodies
    # a floor welded to a declared world, and a free frame beside it
    ('<link name="world"/>' + LINK.format("floor") + LINK.format("frame")
     + '<joint name="weld" type="fixed"><parent link="world"/><child link="floor"/></joint>', "'world', 'frame'"),
    # the world only named by a <parent> (Drake's implicit world), and a free frame
    (LINK.format("floor") + LINK.format("frame")
     + '<joint name="weld" type="fixed"><parent link="world"/><child link="floor"/></joint>', "'world' (named by a "
     "<parent>, not declared), 'frame'"),
])
def test_plain_urdf_with_several_roots_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str,
                                                  roots: str) -> None:
    """urdfdom reads a URDF as one tree: without Drake's namespace, several root links are an error naming the
    file, the roots and the fix (exit 2, one line); with --floating each root floats, as asked."""
    path = _plain(tmp_path, body)
    with pytest.raises(DescriptionError, match="root links") as caught:
        urdf_ext.load(path)
    assert caught.value.path == str(path) and caught.value.element == "<robot>"
    assert f"(links without a parent joint: {roots})" in caught.value.problem
    assert "--floating" in caught.value.fix and "<joint>" in caught.value.fix
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"mechscrew: error: {path}:1: <robot>: has 2 root links")
    floated = urdf_ext.load(path, floating=True)
    assert floated.tree.nv == 6 * sum(tj.kind == "floating" for tj in floated.tree_joints) > 0
    assert any("as the floating base asked for" in w for w in floated.warnings)
    assert not any("has no effect" in w for w in floated.warnings)


def test_plain_urdf_roots_float_with_floating_as_drake_reads_them(tmp_path: Path) -> None:
    """Two free bodies and a third link hinged to one: refused plain, 6 + 6 + 1 with floating=True (the counts
    of the Drake file, test_two_unconnected_roots_both_float)."""
    body = LINK.format("a") + LINK.format("b") + LINK.format("c") + _revolute("h", "a", "c", "1 0 0")
    floated = urdf_ext.load(_plain(tmp_path, body), floating=True)
    drake = urdf_ext.load(_write(tmp_path, body))
    assert floated.tree.nv == drake.tree.nv == 13
    assert _counts(floated) == _counts(drake) == (13, 13, 0, 0)
    assert any("2 links without a parent joint ('a', 'b')" in w and "as Drake reads it" in w for w in drake.warnings)


def test_drake_dialect_is_seen_wherever_its_namespace_is(tmp_path: Path) -> None:
    """Drake's namespace declared on an element inside <robot>, not on it, still makes the file Drake's."""
    group = '<drake:collision_filter_group xmlns:drake="http://drake.mit.edu" name="g"/>'
    model = urdf_ext.load(_plain(tmp_path, LINK.format("a") + LINK.format("b") + group))
    assert sorted(tj.kind for tj in model.tree_joints) == ["floating", "floating"]


@pytest.mark.parametrize(("body", "expected"), [
    # A hinge about z at the origin whose tip (1, 0, 0) is balled to the world: the tip's only
    # velocity is along y, so the 3 ball rows have rank 1: Grübler 1 − 3 = −2, mobility 0, 2 redundant.
    (LINK.format("crank") + _revolute("j", "world", "crank") + _ball("world", "1 0 0", "crank", "1 0 0"),
     (1, -2, 0, 2)),
    # A free bob balled to the world at its own origin (a spherical pendulum): 6 − 3 = 3, none redundant.
    (LINK.format("bob") + _ball("bob", "0 0 0", "world", "0 0 0"), (6, 3, 3, 0)),
])
def test_ball_constraint_to_the_world(tmp_path: Path, body: str, expected: tuple[int, int, int, int]) -> None:
    model = urdf_ext.load(_write(tmp_path, body))
    assert len(model.loops) == 1 and model.loops[0].kind == "spherical"
    assert 0 in (model.loops[0].predecessor_body, model.loops[0].successor_body)  # the world is the ground
    gruebler, mobility, redundant, idle = _counts(model)
    assert (model.tree.nv, gruebler, mobility, redundant) == expected
    assert idle == 0


def test_bushing_is_ignored_with_one_warning(tmp_path: Path) -> None:
    """Two bushings (forces, not constraints) between a hinged arm and the world: the arm keeps its freedom."""
    bushing = ('<drake:linear_bushing_rpy><drake:bushing_frameA name="fa"/><drake:bushing_frameC name="fc"/>'
               '<drake:bushing_torque_stiffness value="1 1 1"/></drake:linear_bushing_rpy>')
    frames = '<frame name="fa" link="world" xyz="1 0 0" rpy="0 0 0"/><frame name="fc" link="arm" xyz="1 0 0"/>'
    body = LINK.format("arm") + _revolute("j", "world", "arm")
    model = urdf_ext.load(_write(tmp_path, body + frames + bushing + bushing))
    assert model.loops == () and model.tree.nv == 1
    assert _counts(model) == (1, 1, 0, 0)
    named = [w for w in model.warnings if "drake:linear_bushing_rpy" in w]
    assert len(named) == 1 and "×2" in named[0] and "<frame> ×2" in named[0]
    assert not any("unknown element" in w for w in model.warnings)


def test_drake_joint_is_refused_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    body = (LINK.format("a") + LINK.format("b") + _revolute("j", "world", "a")
            + '<drake:joint name="u" type="universal"><parent link="a"/><child link="b"/></drake:joint>')
    path = _write(tmp_path, body)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and '<drake:joint name="u">' in err[0] and f"{path}:1" in err[0]


def _strandbeest() -> Path:
    path = STRANDBEEST / "StrandbeestConstraints.urdf.xacro"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    return path


@pytest.mark.slow
def test_strandbeest_counts() -> None:
    """Drake's Strandbeest: 6 leg pairs on one crank, closed by 36 ball constraints, free over a welded floor.

    Links: floor, crossbar, crank_axle, and per pair bar_l, bar_a, bar_m and 2 legs of 10 bars
    (j k c g h i b d e f): 3 + 6 × 23 = 141 (and Drake's world). Rigid bodies, fixed joints
    merged: crossbar (+ all bar_l, bar_a), crank (+ all bar_m), and per leg j, k, c, g(+h, i),
    b(+d, e), f: 2 + 12 × 6 = 74 moving bodies. Tree: crossbar free (6), the crank (1), per leg
    m_j, j_k, k_c, k_g, j_b, b_f (6): nv = 6 + 1 + 72 = 79. Ball constraints: per leg f–g and
    b–c, per pair bar_a–leg1_c and bar_a–leg2_c: 6 × 6 = 36, 108 equations.
    Grübler–Kutzbach: 79 − 108 = −29 (6·74 − 5·73 − 3·36).
    Every hinge axis is y: relative to the crossbar the linkage is planar. Planar Grübler of the
    linkage: 73 moving bodies (crank + 72 bars), 1 + 12 × 9 hinges (a ball acts as a hinge in
    the plane): 3·73 − 2·109 = 1, the crank, plus the 6 of the free crossbar: mobility 7. Each
    ball's y equation holds for every planar velocity: 36 redundant constraints (−29 + 36 = 7),
    and 108 − 36 = 72 independent equations on 73 planar velocities. No body hangs by balls
    alone (each has a hinge of the tree), and the balls' x and z rotations are zero in every
    planar motion: no idle freedom.
    """
    model = urdf_ext.load(_strandbeest())
    links = [name for body in model.bodies for name in body.links]
    assert len(set(links)) == 141 + 1 and "world" in model.bodies[0].links and "floor" in model.bodies[0].links
    assert len(model.bodies) == 1 + 74
    assert len(model.loops) == 36 and {lp.kind for lp in model.loops} == {"spherical"}
    assert model.tree.nv == 79
    kinds = [tj.kind for tj in model.tree_joints]
    assert (kinds.count("floating"), kinds.count("revolute"), len(kinds)) == (1, 73, 74)
    assert dict(model.independent) == {"joint_crossbar_crank": True}  # its <transmission>
    c = mechscrew.analyse(model, close_reference=True).local.counts
    assert (c.links, c.joints, c.loops, c.gross_freedom) == (75, 110, 36, 79 + 3 * 36)
    assert (c.gruebler_mobility, c.mobility, c.redundant_constraints, c.idle) == (-29, 7, 36, 0)


@pytest.mark.slow
def test_strandbeest_check_close_cli(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--close", "--format", "json", str(_strandbeest())]) in (0, 1)
    out = capsys.readouterr().out
    assert '"mobility": 7' in out and '"redundant_constraints": 36' in out


def test_strandbeest_with_bushings(tmp_path: Path) -> None:
    """Drake's other entry point (with_constraints false): 36 bushings and 72 frames ignored, no constraint.

    The tree's 79 freedoms are all free (net freedom 79). In each of the 12 legs, bar j hangs
    from the crank by m_j and carries bar k by j_k at its own origin: two coaxial hinges. Bars
    j, b, d, e, f could turn about that axis with bar k counter-turning on its own hinge, but
    bar k hangs from them alone (an open tree): that is not an idle freedom (rule c), so idle
    0 and mobility 79.
    """
    source = _strandbeest().parent
    for file in source.glob("*.xacro"):
        shutil.copy(file, tmp_path / file.name)
    entry = tmp_path / "StrandbeestBushings.urdf.xacro"
    entry.write_text('<robot xmlns:xacro="http://ros.org/wiki/xacro" name="Strandbeest">'
                     '<xacro:include filename="Strandbeest.xacro"/><xacro:strandbeest with_constraints="false"/>'
                     "</robot>")
    model = urdf_ext.load(entry)
    assert model.loops == () and model.tree.nv == 79
    named = [w for w in model.warnings if "ignored Drake elements" in w]
    assert len(named) == 1
    assert "<drake:linear_bushing_rpy> ×36" in named[0] and "<frame> ×72" in named[0]
    c = mechscrew.analyse(model).local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == (79, 0, 0, 79)
