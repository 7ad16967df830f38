"""Folding of one-freedom chains through massless links (``urdf_ext._fold``).

A chain of revolute (URDF ``revolute`` or ``continuous``: Pinocchio's bounded revolute, one
coordinate, or unbounded revolute, two coordinates (cos, sin) for its one freedom) and
prismatic joints through massless links is one joint of the coupling graph. Its kind comes
from the geometry of its freedoms: concurrent revolutes are S or U, a revolute with a slide
along its axis is C, a revolute with two slides at right angles to each other and to its
axis is E (planar), in any order.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pytest

from urdf_ext._fold import chainable, classify, fold_tree

#: A point off the origin [m], so that revolute lines do not pass through the world origin.
POINT = np.array([0.3, -0.2, 0.5])
#: A tilted unit normal and two unit directions across it, at right angles to each other.
NORMAL = np.array([0.0, 0.6, 0.8])
ACROSS = (np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.8, -0.6]))


def _turn(axis: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Pinocchio's [v; ω] of a unit turn about the line (axis, point): v = point × axis."""
    return np.concatenate([np.cross(point, axis), axis])


def _slide(direction: np.ndarray) -> np.ndarray:
    return np.concatenate([direction, np.zeros(3)])


@pytest.mark.parametrize("order", list(itertools.permutations(range(3))), ids=str)
def test_a_turn_and_two_slides_across_it_are_a_planar_pair_in_any_order(order: tuple[int, ...]) -> None:
    columns = [_turn(NORMAL, POINT), _slide(ACROSS[0]), _slide(ACROSS[1])]
    assert classify([columns[k] for k in order], 1.0) == "planar"


def test_slides_not_across_the_axis_or_not_at_right_angles_are_no_planar_pair() -> None:
    """A slide tilted out of the plane by 1e-3 rad, or two slides in the plane at 60° to each
    other (the brief's pair is the one of perpendicular slides), stay compound joints."""
    turn = _turn(NORMAL, POINT)
    tilted = np.cos(1e-3) * ACROSS[1] + np.sin(1e-3) * NORMAL
    oblique = np.cos(np.pi / 3) * ACROSS[0] + np.sin(np.pi / 3) * ACROSS[1]
    assert classify([turn, _slide(ACROSS[0]), _slide(tilted)], 1.0) == "compound"
    assert classify([turn, _slide(ACROSS[0]), _slide(oblique)], 1.0) == "compound"
    assert classify([turn, _slide(ACROSS[0]), _slide(NORMAL)], 1.0) == "compound"
    # Two turns and a slide, and a turn with its coaxial slide (C), are not planar either.
    assert classify([turn, _turn(ACROSS[0], POINT), _slide(ACROSS[1])], 1.0) == "compound"
    assert classify([_slide(NORMAL), turn], 1.0) == "cylindrical"


def test_chainable_joints_are_one_freedom_revolutes_and_prismatics() -> None:
    """Bounded and unbounded revolutes (nq 1 and 2, nv 1) and prismatics chain; helical,
    spherical and planar joints do not."""
    axis = np.array([0.0, 0.6, 0.8])
    chain = [pin.JointModelRX(), pin.JointModelRUBY(), pin.JointModelRevoluteUnaligned(*axis),
             pin.JointModelRevoluteUnboundedUnaligned(), pin.JointModelPZ(), pin.JointModelPrismaticUnaligned(axis)]
    assert [(j.nq, j.nv) for j in chain[:4]] == [(1, 1), (2, 1), (1, 1), (2, 1)]
    assert all(chainable(pin.JointModel(j)) for j in chain)
    others = [pin.JointModelHX(0.1), pin.JointModelHelicalUnaligned(axis, 0.1), pin.JointModelSpherical(),
              pin.JointModelPlanar(), pin.JointModelFreeFlyer()]
    assert not any(chainable(pin.JointModel(j)) for j in others)


def _chain(joints: list[pin.JointModel], at: np.ndarray) -> tuple[pin.Model, pin.Data]:
    """A serial tree: the first joint placed at ``at`` [m], the others on top of it."""
    tree = pin.Model()
    parent = 0
    for k, joint in enumerate(joints):
        placement = pin.SE3(np.eye(3), at) if k == 0 else pin.SE3.Identity()
        parent = tree.addJoint(parent, joint, placement, f"j{k}")
    data = tree.createData()
    pin.forwardKinematics(tree, data, pin.neutral(tree))
    return tree, data


def _fold(joints: list[pin.JointModel], massless: Callable[[str], bool] = lambda _link: True):  # noqa: ANN202
    tree, data = _chain(joints, POINT)
    bodies = {j: [f"body{j}"] for j in range(1, tree.njoints)}
    return fold_tree(tree, data, lambda link: link == f"body{tree.njoints - 1}" or massless(link), bodies, set())


@pytest.mark.parametrize("unbounded", [False, True], ids=["revolute", "continuous"])
def test_three_revolutes_through_massless_links_fold_into_a_ball(unbounded: bool) -> None:
    """URDF's ``continuous`` joints (two coordinates each) fold as ``revolute`` ones do: one
    spherical edge from the ground to the last body, its freedoms the three joints."""
    joints = [pin.JointModelRUBX(), pin.JointModelRUBY(), pin.JointModelRUBZ()] if unbounded else [
        pin.JointModelRX(), pin.JointModelRY(), pin.JointModelRZ()]
    (edge,) = _fold(joints)
    assert (edge.kind, edge.joints, edge.parent, edge.child) == ("spherical", (1, 2, 3), 0, 3)
    assert edge.freedom_names == ("j0", "j1", "j2")


def test_a_massive_link_inside_the_chain_is_a_body() -> None:
    """The same three continuous joints with the middle link massive: two edges (a folded
    universal joint up to it, a revolute after it)."""
    edges = _fold([pin.JointModelRUBX(), pin.JointModelRUBY(), pin.JointModelRUBZ()],
                  massless=lambda link: link != "body2")
    assert [(e.kind, e.joints) for e in edges] == [("universal", (1, 2)), ("revolute", (3,))]


@pytest.mark.parametrize("order", list(itertools.permutations(range(3))), ids=str)
def test_a_turn_and_two_slides_fold_into_a_planar_pair(order: tuple[int, ...]) -> None:
    """R–P–P in any order (the turn continuous, two coordinates) is one planar edge (E)."""
    joints = [pin.JointModelRUBZ(), pin.JointModelPX(), pin.JointModelPY()]
    (edge,) = _fold([joints[k] for k in order])
    assert (edge.kind, edge.joints) == ("planar", (1, 2, 3))


def test_a_helical_joint_never_folds() -> None:
    edges = _fold([pin.JointModelRX(), pin.JointModelHY(0.01), pin.JointModelRZ()])
    assert len(edges) == 3 and edges[1].kind == "revolute"  # one freedom: named by its screw's rotation
