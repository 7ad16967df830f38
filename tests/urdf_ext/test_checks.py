"""urdf_ext._checks: numbers and required elements refused before Pinocchio reads a file, and after."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

from urdf_ext._assemble import RawCoupling, RawLoop
from urdf_ext._checks import check_assembled, check_freedom_names, check_mjcf, check_urdf
from urdf_ext._model import LoopJoint, TreeJoint
from urdf_ext.exceptions import DescriptionError


def _urdf(body: str) -> etree._Element:
    return etree.fromstring(f'<robot name="r">\n{body}\n</robot>')


INERTIA = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def test_a_good_urdf_passes_and_limits_may_be_huge() -> None:
    check_urdf(_urdf(f'<link name="a"><inertial><mass value="2"/>{INERTIA}</inertial>'
                     '<visual><geometry><box size="1 2 3"/></geometry><material name="m"><color rgba="1 0 0 1"/>'
                     '</material></visual></link>'
                     '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                     '<limit lower="-1e16" upper="1e16" effort="1" velocity="1"/></joint>'), "r.urdf")


@pytest.mark.parametrize(("body", "element", "problem", "fix"), [
    ('<link name="a"><inertial><mass value="-1"/>' + INERTIA + "</inertial></link>",
     '<inertial> of <link name="a">', "mass -1 is negative", "give a mass ≥ 0 [kg]"),
    ('<link name="a"><inertial>' + INERTIA + "</inertial></link>", '<inertial> of <link name="a">', "has no <mass>",
     'add <mass value="KG"/>'),
    ('<link name="a"><inertial><mass value="1"/></inertial></link>', '<inertial> of <link name="a">',
     "has no <inertia>", "add <inertia"),
    ('<link name="a"><inertial><mass value="abc"/>' + INERTIA + "</inertial></link>", "<mass>",
     "value='abc' is not a number", "give value as decimal numbers"),
    ('<link name="a"><inertial><mass value="1 2"/>' + INERTIA + "</inertial></link>", "<mass>",
     "value='1 2' is not one number", 'write value="NUMBER"'),
    ('<link name="a"><inertial><mass value="1"/><inertia ixx="1"/></inertial></link>', "<inertia>",
     "has no ixy attribute", 'add ixy="NUMBER"'),
    ('<link name="a"><collision><geometry><cylinder radius="1"/></geometry></collision></link>',
     '<cylinder> in <link name="a">', "has no length", 'add length="..."'),
    ('<link name="a"><visual><origin xyz="0 nan 0"/><geometry><sphere radius="1"/></geometry></visual></link>',
     "<origin>", "xyz='0 nan 0' contains NaN or inf", "give finite numbers in xyz"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>', '<joint name="j">',
     "revolute joint has no <limit>", 'add <limit lower="..."'),
    ('<joint name="j" type="prismatic"><limit lower="0" upper="1" effort="1"/></joint>', '<joint name="j">',
     "<limit> has no velocity", 'add velocity="..." to <limit>'),
    ('<joint name="j" type="continuous"><mimic multiplier="2"/></joint>', '<joint name="j">',
     "<mimic> names no joint", 'add joint="LEADER"'),
    ('<joint name="j" type="continuous"><dynamics damping="1e7"/></joint>', "<dynamics>",
     "damping='1e7': 1e7 is not a physical value", "give damping within ±1e+06"),
    ('<joint name="j" type="continuous"><safety_controller soft_lower_limit="0"/></joint>', '<joint name="j">',
     "<safety_controller> has no k_velocity", 'add k_velocity="..."'),
])
def test_bad_urdf_elements_are_named_with_their_line(body: str, element: str, problem: str, fix: str) -> None:
    with pytest.raises(DescriptionError) as err:
        check_urdf(_urdf(body), "r.urdf")
    assert (err.value.path, err.value.element, err.value.problem) == ("r.urdf", element, problem)
    assert err.value.fix.startswith(fix) and err.value.line == 2


def test_a_robot_needs_a_name_and_namespaced_elements_are_left_alone() -> None:
    with pytest.raises(DescriptionError, match="has no name"):
        check_urdf(etree.fromstring("<robot/>"), "r.urdf")
    check_urdf(_urdf('<m:loop xmlns:m="urn:m" name="x"><m:mass value="abc"/></m:loop>'), "r.urdf")


@pytest.mark.parametrize(("body", "problem", "fix"), [
    ('<body pos="0 0"/>', "pos='0 0' has 2 numbers", "give pos 3 numbers"),
    ('<body><joint axis="0 0 0"/></body>', "axis='0 0 0' has zero length", "give a non-zero axis"),
    ('<body quat="0 0 0 0"/>', "quat='0 0 0 0' has zero length", "give a non-zero quat"),
    ('<body><geom size="1 2 3 4"/></body>', "size='1 2 3 4' has 4 numbers", "give size 1 or 2 or 3 numbers"),
    ('<body pos="inf 0 0"/>', "pos='inf 0 0' contains NaN or inf", "give finite numbers in pos"),
])
def test_bad_mjcf_numbers_are_refused(body: str, problem: str, fix: str) -> None:
    with pytest.raises(DescriptionError) as err:
        check_mjcf(etree.fromstring(f"<mujoco><worldbody>{body}</worldbody></mujoco>"), "m.xml")
    assert err.value.problem == problem and err.value.fix == fix


def test_mjcf_numbers_outside_placing_elements_and_weld_quats_are_left_to_mujoco() -> None:
    check_mjcf(etree.fromstring('<mujoco><visual><map znear="0 0"/></visual><worldbody><body name="a"/>'
                                '</worldbody><equality><weld body1="a" relpose="0 0 0 0 0 0 0"/></equality>'
                                '<asset><texture size="1 2 3 4"/></asset></mujoco>'), "m.xml")


def _tree() -> pin.Model:
    return pin.buildModelFromXML('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous">'
                                 '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>')


def _raw(**changes: object) -> RawLoop:
    fields: dict[str, object] = {"name": "L", "kind": "revolute", "predecessor": "a", "successor": "b",
                                 "predecessor_frame": np.eye(4), "successor_frame": None,
                                 "axis": np.array([0.0, 0.0, 1.0]), "element": '<loop name="L">', "line": 7}
    fields.update(changes)
    return RawLoop(**fields)  # type: ignore[arg-type]


@pytest.mark.parametrize(("raw", "problem"), [
    (_raw(name="j"), "loop 'j' has the name of a tree joint"),
    (_raw(axis=np.array([0.0, np.nan, 1.0])), "axis is non-finite or non-physical"),
    (_raw(predecessor_frame=np.eye(4) * 1e7), "predecessor frame is non-finite or non-physical"),
    (_raw(pitch=float("inf")), "pitch inf is not physical"),
])
def test_assembled_loops_are_finite_and_named_apart_from_joints(raw: RawLoop, problem: str) -> None:
    with pytest.raises(DescriptionError) as err:
        check_assembled(_tree(), "r.urdf", [raw], [])
    assert (err.value.element, err.value.line, err.value.problem) == ('<loop name="L">', 7, problem)


def test_assembled_placements_and_ratios_are_bounded() -> None:
    check_assembled(_tree(), "r.urdf", [_raw()], [RawCoupling("c", "a", "b", 2.0)])
    with pytest.raises(DescriptionError, match="ratio 1e\\+09 is not physical"):
        check_assembled(_tree(), "r.urdf", [], [RawCoupling("c", "a", "b", 1e9, element="<coupling>")])
    tree = _tree()
    placement = tree.jointPlacements[1]
    placement.translation = np.array([2e6, 0.0, 0.0])
    tree.jointPlacements[1] = placement
    with pytest.raises(DescriptionError, match="is placed at a non-finite or non-physical position") as err:
        check_assembled(tree, "r.urdf", [], [])
    assert err.value.element == '<joint name="j">'


def _loop(name: str, kind: str) -> LoopJoint:
    return LoopJoint(name, kind, "a", "b", 1, 2, np.eye(4), np.eye(4), np.array([0.0, 0.0, 1.0]), line=4)


def test_a_generated_freedom_name_may_not_be_another_joints_name() -> None:
    tree = [TreeJoint("S2:rx", "revolute", (1,), 0, 1, ("S2:rx",))]
    check_freedom_names(tree, [_loop("B", "revolute")], "r.urdf")
    with pytest.raises(DescriptionError) as err:
        check_freedom_names(tree, [_loop("S2", "spherical")], "r.urdf")
    assert err.value.element == '<loop name="S2">' and err.value.line == 4
    assert err.value.problem == "its freedom 'S2:rx' has the name of the joint 'S2:rx'"
    assert err.value.fix.startswith("rename the joint 'S2:rx'")
