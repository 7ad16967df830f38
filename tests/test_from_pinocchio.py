"""A mechanism given the Pinocchio way (pin.Model + constraint models) against the same one read from URDF+."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import mechscrew
from mechscrew import analyse, from_pinocchio, installed_robots, load, minimal_constraints, pinocchio_constraints
from mechscrew.design.export import LABELS
from mechscrew.exceptions import ConfigurationError
from mechscrew.kinematics import anchor_constraint

from .conftest import MODELS

# models/four_bar.urdf: O at the origin, D at (4, 0, 0), A on the crank, loop B closing coupler and rocker.
_A = np.array([0.75, 1.299038105676658, 0.0])
_B_ON_COUPLER = np.array([3.631675632008827, 1.6765834616485056, 0.0])
_B_ON_ROCKER = np.array([0.38167563200882704, 2.9756215673251636, 0.0])


def _four_bar_tree() -> tuple[pin.Model, int, int]:
    """The four-bar's spanning tree built by hand, as a Pinocchio user would: (model, joint A, joint D)."""
    model = pin.Model()
    model.name = "four_bar"
    body = pin.Inertia(1.0, np.zeros(3), np.eye(3) * 0.01)
    o = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "O")
    d = model.addJoint(0, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([4.0, 0.0, 0.0])), "D")
    a = model.addJoint(o, pin.JointModelRZ(), pin.SE3(np.eye(3), _A), "A")
    for joint in (o, d, a):
        model.appendBodyToJoint(joint, body, pin.SE3.Identity())
    return model, a, d


def _closure(kind: pin.ContactType) -> tuple[pin.Model, pin.RigidConstraintModel]:
    model, a, d = _four_bar_tree()
    constraint = pin.RigidConstraintModel(kind, model, a, pin.SE3(np.eye(3), _B_ON_COUPLER), d,
                                          pin.SE3(np.eye(3), _B_ON_ROCKER), pin.ReferenceFrame.LOCAL)
    constraint.name = "B"
    return model, constraint


def _urdf_with_loop(tmp_path, kind: str) -> mechscrew.ClosedLoopModel:  # type: ignore[name-defined]
    text = (MODELS / "four_bar.urdf").read_text().replace('<loop name="B" type="revolute">',
                                                          f'<loop name="B" type="{kind}">')
    text = "\n".join(line for line in text.splitlines() if "mechscrew:expect" not in line)
    path = tmp_path / f"four_bar_{kind}.urdf"
    path.write_text(text)
    return load(path)


def test_revolute_closure_as_the_rows_of_a_6d_constraint_is_the_urdf_four_bar() -> None:
    model, constraint = _closure(pin.ContactType.CONTACT_6D)
    given = from_pinocchio(model, [(constraint, [0, 1, 2, 3, 4])])  # tx ty tz rx ry: a revolute about z
    assert given.loops[0].kind == "revolute" and given.loops[0].name == "B" and given.source == "pinocchio"
    ours, theirs = analyse(given), analyse(load("four_bar"))
    assert ours.local.counts == theirs.local.counts
    # Planar four-bar in space: F = 4, one loop of 6 rows, rank 3 → F_N = 1, C_N = 6 − 3 = 3.
    assert (ours.mobility, ours.redundant_constraints, ours.net_freedom, ours.idle) == (1, 3, 1, 0)
    assert ours.generic.counts.redundant_constraints == 3


def test_contact_3d_is_a_ball_joint(tmp_path) -> None:
    model, constraint = _closure(pin.ContactType.CONTACT_3D)
    given = from_pinocchio(model, [constraint])
    assert given.loops[0].kind == "spherical"
    ours, theirs = analyse(given), analyse(_urdf_with_loop(tmp_path, "spherical"))
    assert ours.local.counts == theirs.local.counts
    # Three parallel revolutes span ωz, vx, vy; the ball adds ωx, ωy (each with a vz): rank 5 of 6 rows.
    # F = 3 + 3 = 6 → F_N = 6 − 5 = 1; C_N = 6 − 5 = 1.
    assert (ours.net_freedom, ours.redundant_constraints, ours.mobility) == (1, 1, 1)


def test_contact_6d_is_a_weld(tmp_path) -> None:
    model, constraint = _closure(pin.ContactType.CONTACT_6D)
    given = from_pinocchio(model, [constraint])
    ours, theirs = analyse(given), analyse(_urdf_with_loop(tmp_path, "fixed"))
    assert given.loops[0].kind == "fixed" and ours.local.counts == theirs.local.counts
    # F = 3 revolutes, rank 3 → F_N = 0, C_N = 6 − 3 = 3: a rigid triangle.
    assert (ours.net_freedom, ours.redundant_constraints) == (0, 3)


def test_the_exported_minimal_constraints_read_back_exactly_constrained() -> None:
    """export --to pinocchio's constraint models, given back: the redundant rows are gone (C_N 0, M 1)."""
    model = load("four_bar")
    exported = pinocchio_constraints(model)
    assert [type(c).__name__ for c, _ in exported] == ["PointAnchorConstraintModel"]
    given = from_pinocchio(model.tree, exported)
    assert given.loops[0].kind == "sphere_cylinder"  # tx ty kept: the planar pin keeps only its in-plane rows
    result = analyse(given)
    assert (result.mobility, result.redundant_constraints) == (1, 0)


@pytest.mark.skipif(not installed_robots(), reason="example-robot-data is not installed")
def test_cassie_through_pinocchio_anchor_models_keeps_its_counts() -> None:
    """Every loop of cassie as a frame anchor with its constrained rows: free pelvis, couplings aside, same loops."""
    cassie = load("cassie")
    rows = minimal_constraints(cassie)
    given = from_pinocchio(cassie.tree, [(anchor_constraint(cassie, loop, point=False),
                                          [LABELS.index(label) for label in entry.rows])
                                         for loop, entry in zip(cassie.loops, rows, strict=True)],
                           q=cassie.q_ref, name="cassie")
    assert [lp.kind for lp in given.loops] == [lp.kind for lp in cassie.loops]
    ours = analyse(given)
    # Without the 10 gearbox couplings the motors and outputs turn apart: 10 more freedoms than cassie's 16.
    assert ours.redundant_constraints == analyse(cassie).redundant_constraints == 8
    assert ours.net_freedom == 16 + 10


def test_refusals_are_one_line() -> None:
    model, constraint = _closure(pin.ContactType.CONTACT_6D)
    with pytest.raises(ConfigurationError, match="rows tx, rx are the constraints of no joint"):
        from_pinocchio(model, [(constraint, [0, 3])])
    with pytest.raises(ConfigurationError, match="rows"):
        from_pinocchio(model, [(constraint, [7])])
    with pytest.raises(ConfigurationError, match="is a str"):
        from_pinocchio(model, ["B"])
    with pytest.raises(ConfigurationError, match="give the 3 finite values"):
        from_pinocchio(model, [constraint], q=np.zeros(5))


def test_the_users_model_is_not_changed() -> None:
    model, constraint = _closure(pin.ContactType.CONTACT_3D)
    frames = model.nframes
    from_pinocchio(model, [constraint])
    assert model.nframes == frames
