"""urdf_ext._assemble: raw loops, contacts and couplings resolved on a Pinocchio tree."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from urdf_ext._assemble import GROUND, Collected, RawCoupling, RawLoop, assemble
from urdf_ext.exceptions import DescriptionError

#: A planar four-bar opened at the coupler–rocker pin: crank at the origin, coupler pinned
#: to the crank at x = 1, rocker pinned to the ground at x = 3 (all revolute about z).
MASS = '<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'

FOUR_BAR = f"""<robot name="fourbar">
  <link name="base"/>
  <link name="crank">{MASS}</link>
  <link name="coupler">{MASS}</link>
  <link name="rocker">{MASS}</link>
  <joint name="j_crank" type="continuous"><parent link="base"/><child link="crank"/><axis xyz="0 0 1"/></joint>
  <joint name="j_coupler" type="revolute"><parent link="crank"/><child link="coupler"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j_rocker" type="revolute"><parent link="base"/><child link="rocker"/>
    <origin xyz="3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""

LINKS = {"base": 2, "crank": 3, "coupler": 4, "rocker": 5}


def _tree() -> pin.Model:
    return pin.buildModelFromXML(FOUR_BAR)


def _translation(x: float, y: float, z: float) -> np.ndarray:
    frame = np.eye(4)
    frame[:3, 3] = (x, y, z)
    return frame


def _loop(**changes: object) -> RawLoop:
    fields: dict[str, object] = {
        "name": "B", "kind": "revolute", "predecessor": "coupler", "successor": "rocker",
        "predecessor_frame": _translation(2.0, 1.0, 0.0), "successor_frame": None,
        "axis": np.array([0.0, 0.0, 1.0]), "element": '<loop name="B">', "line": 12,
    }
    fields.update(changes)
    return RawLoop(**fields)  # type: ignore[arg-type]


def _assemble(collected: Collected, links: dict[str, int | None] | None = None, q_ref: np.ndarray | None = None,
              tree: pin.Model | None = None):  # type: ignore[no-untyped-def]
    return assemble(tree if tree is not None else _tree(), "fourbar.urdf", "fourbar",
                    LINKS if links is None else links, collected, lambda link: False, q_ref)


def test_a_missing_successor_frame_is_derived_from_the_reference_pose() -> None:
    model = _assemble(Collected(loops=[_loop()]))
    (loop,) = model.loops
    # the loop point is (1,0,0) + (2,1,0) = (3,1,0) in the world, (0,1,0) in the rocker at (3,0,0)
    np.testing.assert_allclose(loop.predecessor_frame, _translation(2.0, 1.0, 0.0))
    np.testing.assert_allclose(loop.successor_frame, _translation(0.0, 1.0, 0.0), atol=1e-12)
    assert loop.predecessor == "coupler" and loop.successor == "rocker"
    assert loop.predecessor_body == model.tree.getJointId("j_coupler")
    assert loop.successor_body == model.tree.getJointId("j_rocker")
    assert loop.line == 12 and loop.role == "loop"
    assert not loop.successor_frame.flags.writeable


def test_a_missing_predecessor_frame_is_derived_from_the_reference_pose() -> None:
    model = _assemble(Collected(loops=[_loop(predecessor_frame=None, successor_frame=_translation(0.0, 1.0, 0.0))]))
    np.testing.assert_allclose(model.loops[0].predecessor_frame, _translation(2.0, 1.0, 0.0), atol=1e-12)


def test_frames_are_derived_at_the_given_reference_configuration() -> None:
    tree = _tree()
    q_ref = pin.neutral(tree)
    q_ref[:2] = (0.0, 1.0)  # the crank (an unbounded revolute: cos, sin) turned by 90°
    model = _assemble(Collected(loops=[_loop()]), q_ref=q_ref, tree=tree)
    # the coupler sits at (0,1,0) turned by 90°: its point (2,1,0) is (-1,3,0) in the world
    np.testing.assert_allclose(model.loops[0].successor_frame[:3, 3], (-4.0, 3.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(model.loops[0].successor_frame[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
                               atol=1e-12)
    np.testing.assert_array_equal(model.q_ref, q_ref)


def test_both_frames_given_are_kept_and_ball_is_spherical() -> None:
    given = _translation(0.0, 7.0, 0.0)
    model = _assemble(Collected(loops=[_loop(kind="ball", successor_frame=given)]))
    np.testing.assert_array_equal(model.loops[0].successor_frame, given)
    assert model.loops[0].kind == "spherical"


def test_a_point_contact_has_its_ground_frame_along_the_normal_at_the_contact_point() -> None:
    normal = np.array([0.0, 0.6, 0.8])
    contact = RawLoop("toe", "point_contact", GROUND, "rocker", None, _translation(0.0, 0.5, 0.0),
                      np.zeros(3), role="contact", normal=normal, element='<contact name="toe">')
    (loop,) = _assemble(Collected(loops=[contact])).loops
    ground = loop.predecessor_frame
    np.testing.assert_allclose(ground[:3, 3], (3.0, 0.5, 0.0), atol=1e-12)
    np.testing.assert_allclose(ground[:3, 2], normal, atol=1e-12)
    np.testing.assert_allclose(ground[:3, :3].T @ ground[:3, :3], np.eye(3), atol=1e-12)
    assert np.linalg.det(ground[:3, :3]) == pytest.approx(1.0)
    # the rocker's frame of the contact is the same frame seen from the rocker at (3,0,0)
    np.testing.assert_allclose(loop.successor_frame, np.linalg.solve(_translation(3, 0, 0), ground), atol=1e-12)
    np.testing.assert_array_equal(loop.axis, (0.0, 0.0, 1.0))
    assert loop.predecessor_body == 0 and loop.role == "contact"


def test_a_line_contact_has_x_along_the_edge_projected_on_the_ground_plane() -> None:
    contact = RawLoop("edge", "revolute", GROUND, "rocker", None, _translation(0.0, 0.0, 0.0),
                      np.array([1.0, 1.0, 1.0]), role="contact", normal=np.array([0.0, 0.0, 1.0]))
    (loop,) = _assemble(Collected(loops=[contact])).loops
    rotation = loop.predecessor_frame[:3, :3]
    np.testing.assert_allclose(rotation[:, 0], np.array([1.0, 1.0, 0.0]) / np.sqrt(2), atol=1e-12)
    np.testing.assert_allclose(rotation[:, 1], np.array([-1.0, 1.0, 0.0]) / np.sqrt(2), atol=1e-12)
    np.testing.assert_array_equal(loop.axis, (1.0, 0.0, 0.0))


def test_couplings_resolve_links_and_joints_to_their_one_freedom_joints() -> None:
    by_link = RawCoupling("gear", "crank", "rocker", -2.5)
    by_joint = RawCoupling("belt", "j_coupler", "j_rocker", 0.5, by_joint=True)
    model = _assemble(Collected(couplings=[by_link, by_joint]))
    tree = model.tree
    first, second = model.couplings
    assert (first.name, first.predecessor_joint, first.successor_joint, first.ratio) == (
        "gear", tree.getJointId("j_crank"), tree.getJointId("j_rocker"), -2.5)
    assert (second.predecessor_joint, second.successor_joint, second.ratio) == (
        tree.getJointId("j_coupler"), tree.getJointId("j_rocker"), 0.5)


def test_a_helical_placeholder_becomes_a_helical_joint_about_its_axis() -> None:
    collected = Collected(helical={"j_rocker": (np.array([0.0, 0.0, 1.0]), 0.01)})
    model = _assemble(collected)
    tree = model.tree
    index = tree.getJointId("j_rocker")
    assert "Helical" in tree.joints[index].shortname()
    assert (tree.joints[index].nq, tree.joints[index].nv) == (1, 1)
    data = tree.createData()
    q = pin.neutral(tree)
    q[tree.joints[index].idx_q] = 0.5
    pin.forwardKinematics(tree, data, q)
    placement = data.oMi[index]
    np.testing.assert_allclose(placement.translation, (3.0, 0.0, 0.005), atol=1e-12)
    np.testing.assert_allclose(placement.rotation, pin.utils.rotate("z", 0.5), atol=1e-12)
    assert [tj.kind for tj in model.tree_joints if tj.name == "j_rocker"] == ["helical"]


def test_a_helical_joint_not_in_the_tree_names_the_joint() -> None:
    with pytest.raises(DescriptionError) as err:
        _assemble(Collected(helical={"screw": (np.array([0.0, 0.0, 1.0]), 0.01)}))
    assert err.value.path == "fourbar.urdf" and err.value.element == '<joint name="screw">'
    assert "did not reach the tree" in err.value.problem


def test_a_lost_link_is_named_with_its_line() -> None:
    with pytest.raises(DescriptionError) as err:
        _assemble(Collected(), links={**LINKS, "ghost": 9})
    assert (err.value.element, err.value.line) == ('<link name="ghost">', 9)
    assert "did not reach the Pinocchio model" in err.value.problem and "joint that attaches" in err.value.fix


@pytest.mark.parametrize(("loops", "problem", "fix"), [
    ([_loop(successor="nowhere")], "names unknown link 'nowhere'", "universe"),
    ([_loop(successor="coupler")], "joins 'coupler' and 'coupler', which are one rigid body", "move relative"),
    ([_loop(), _loop(predecessor="crank")], "duplicate loop name", "unique name"),
])
def test_bad_loops_name_file_element_and_line(loops: list[RawLoop], problem: str, fix: str) -> None:
    with pytest.raises(DescriptionError) as err:
        _assemble(Collected(loops=loops))
    assert (err.value.path, err.value.element, err.value.line) == ("fourbar.urdf", '<loop name="B">', 12)
    assert err.value.problem == problem and fix in err.value.fix
    assert str(err.value).startswith('fourbar.urdf:12: <loop name="B">: ')


def test_a_loop_read_from_a_sidecar_file_names_that_file() -> None:
    with pytest.raises(DescriptionError) as err:
        _assemble(Collected(loops=[_loop(successor="nowhere", source="loops.yaml")]))
    assert err.value.path == "loops.yaml"


@pytest.mark.parametrize(("coupling", "problem"), [
    (RawCoupling("c", "crank", "nowhere", 1.0, element="<coupling>"), "successor link 'nowhere' does not exist"),
    (RawCoupling("c", "base", "crank", 1.0, element="<coupling>"),
     "predecessor link 'base' is not moved by a one-freedom joint"),
    (RawCoupling("c", "j_crank", "j_nope", 1.0, by_joint=True, element="<coupling>"),
     "successor joint 'j_nope' does not exist"),
    (RawCoupling("c", "crank", "crank", 1.0, element="<coupling>"), "couples a joint with itself"),
])
def test_bad_couplings_name_the_element(coupling: RawCoupling, problem: str) -> None:
    with pytest.raises(DescriptionError) as err:
        _assemble(Collected(couplings=[coupling]))
    assert err.value.element == "<coupling>" and err.value.problem == problem
