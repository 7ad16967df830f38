"""urdf_ext._sdf_joints: axes in the frame each SDFormat version puts them, screw pitches, mimic, gearboxes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lxml import etree

from urdf_ext._sdf_frames import MODEL, Frames, Scope
from urdf_ext._sdf_joints import Joint, axis_of, gearbox_of, mimic_of, pitch_of
from urdf_ext.exceptions import DescriptionError

Z90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90° about z
X90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # 90° about x


def _scope(version: tuple[int, int], prefix: str = "") -> Scope:
    return Scope(prefix, prefix + MODEL, version, "m.sdf", None)


def _frames(**rotations: np.ndarray) -> Frames:
    frames = Frames("m.sdf")
    for name, rotation in rotations.items():
        pose = np.eye(4)
        pose[:3, :3] = rotation
        frames.add(name, MODEL, pose, etree.Element("frame"), MODEL)
    return frames


def _joint(xml: str, version: tuple[int, int], kind: str = "revolute", rotation: np.ndarray = Z90,
           name: str = "j", parent: str = "a", child: str = "b", prefix: str = "") -> Joint:
    pose = np.eye(4)
    pose[:3, :3] = rotation
    element = etree.fromstring(f'<joint name="{name}" type="{kind}">{xml}</joint>')
    return Joint(name, kind, parent, child, element, _scope(version, prefix), pose=pose)


@pytest.mark.parametrize(("version", "xml", "expected"), [
    ((1, 7), "<axis><xyz>2 0 0</xyz></axis>", (0.0, 1.0, 0.0)),  # the joint frame, normalised
    ((1, 6), "<axis><xyz>1 0 0</xyz></axis>", (0.0, 1.0, 0.0)),
    ((1, 6), "<axis><xyz>1 0 0</xyz><use_parent_model_frame>true</use_parent_model_frame></axis>", (1.0, 0.0, 0.0)),
    ((1, 7), "<axis><xyz>1 0 0</xyz><use_parent_model_frame>true</use_parent_model_frame></axis>", (0.0, 1.0, 0.0)),
    ((1, 4), "<axis><xyz>1 0 0</xyz></axis>", (1.0, 0.0, 0.0)),  # 1.4: the model frame
    ((1, 7), '<axis><xyz expressed_in="tilted">0 1 0</xyz></axis>', (0.0, 0.0, 1.0)),
    ((1, 7), '<axis><xyz expressed_in="__model__">1 0 0</xyz></axis>', (1.0, 0.0, 0.0)),
    ((1, 6), '<axis><xyz expressed_in="tilted">1 0 0</xyz></axis>', (0.0, 1.0, 0.0)),  # before 1.7: not read
])
def test_axes_are_in_the_frame_of_their_version(version: tuple[int, int], xml: str,
                                                expected: tuple[float, float, float]) -> None:
    axis = axis_of(_joint(xml, version), "axis", _frames(tilted=X90))
    assert axis is not None
    np.testing.assert_allclose(axis, expected, atol=1e-12)


def test_a_1_4_axis_of_a_nested_model_is_in_the_nested_model_frame() -> None:
    joint = _joint("<axis><xyz>1 0 0</xyz></axis>", (1, 4), prefix="inner::")
    frames = Frames("m.sdf")
    pose = np.eye(4)
    pose[:3, :3] = X90 @ Z90
    frames.add("inner::__model__", MODEL, pose, etree.Element("model"), MODEL)
    np.testing.assert_allclose(axis_of(joint, "axis", frames), X90 @ Z90 @ (1.0, 0.0, 0.0), atol=1e-12)


def test_no_axis_is_none_and_bad_axes_name_the_joint() -> None:
    assert axis_of(_joint("", (1, 9)), "axis", _frames()) is None
    assert axis_of(_joint("<axis/>", (1, 9)), "axis2", _frames()) is None
    with pytest.raises(DescriptionError, match="<axis> has zero length") as err:
        axis_of(_joint("<axis><xyz>0 0 0</xyz></axis>", (1, 9)), "axis", _frames())
    assert err.value.element == '<joint name="j">' and err.value.fix == "give a non-zero <xyz>"
    with pytest.raises(DescriptionError, match="axis expressed in unknown frame 'nope'"):
        axis_of(_joint('<axis><xyz expressed_in="nope">1 0 0</xyz></axis>', (1, 9)), "axis", _frames())


@pytest.mark.parametrize(("version", "xml", "pitch", "warned"), [
    ((1, 10), "<screw_thread_pitch>0.01</screw_thread_pitch>", 0.01 / (2 * math.pi), ""),  # m/rev, right-handed
    ((1, 10), "<screw_thread_pitch>-0.01</screw_thread_pitch><thread_pitch>5</thread_pitch>",
     -0.01 / (2 * math.pi), ""),
    ((1, 9), "<thread_pitch>628.3185307179587</thread_pitch>", -1.0 / 628.3185307179587, ""),  # rad/m, left-handed
    ((1, 9), "<thread_pitch>2</thread_pitch><screw_thread_pitch>0.5</screw_thread_pitch>", -0.5,
     "<screw_thread_pitch> is SDFormat 1.10 and later; this file is SDFormat 1.9, whose <thread_pitch> is read"),
    ((1, 10), "<thread_pitch>2</thread_pitch>", -0.5, ""),  # the deprecated element still read
    ((1, 10), "", 1.0 / (2 * math.pi), "SDFormat's default, 1 m per revolution"),
    ((1, 6), "", -1.0, "SDFormat 1.6's default, 1 rad/m (left-handed)"),
])
def test_screw_pitches_follow_the_version(version: tuple[int, int], xml: str, pitch: float, warned: str) -> None:
    warnings: list[str] = []
    assert pitch_of(_joint(xml, version, "screw"), warnings) == pytest.approx(pitch, rel=1e-12)
    if warned:
        (warning,) = warnings
        assert warning.startswith('m.sdf:1: <joint name="j">: ') and warned in warning
    else:
        assert warnings == []


def test_a_vanishing_thread_pitch_is_refused() -> None:
    with pytest.raises(DescriptionError, match="thread_pitch 1e-12 rad/m is a lead beyond") as err:
        pitch_of(_joint("<thread_pitch>1e-12</thread_pitch>", (1, 9), "screw"), [])
    assert "prismatic" in err.value.fix


def _chain(version: tuple[int, int], mimic: str, backwards: bool = False):  # type: ignore[no-untyped-def]
    """base –j1→ a –j2→ b, j2 mimicking j1; the tree runs j1 from a to base when ``backwards``."""
    j1 = _joint("<axis><xyz>0 0 1</xyz></axis>", version, name="j1", parent="base", child="a")
    j2 = _joint(f"<axis><xyz>0 0 1</xyz>{mimic}</axis>", version, name="j2", parent="a", child="b")
    parent_of = {"b": ("a", j2)}
    parent_of.update({"base": ("a", j1)} if backwards else {"a": ("base", j1)})
    return j2, {"j1": j1, "j2": j2}, parent_of


def test_mimic_couples_the_tree_coordinates_with_the_multiplier() -> None:
    mimic = '<mimic joint="j1"><multiplier>2.5</multiplier><offset>1</offset></mimic>'
    (coupling,) = mimic_of(*_chain((1, 11), mimic), [])
    assert (coupling.name, coupling.predecessor, coupling.successor, coupling.ratio, coupling.by_joint) == (
        "j2:mimic", "j1", "j2", 2.5, True)
    (coupling,) = mimic_of(*_chain((1, 11), mimic, backwards=True), [])
    assert coupling.ratio == -2.5  # the leader's coordinate runs the other way in the tree
    (coupling,) = mimic_of(*_chain((1, 11), '<mimic joint="j1"/>'), [])
    assert coupling.ratio == 1.0


def test_mimic_before_1_11_is_ignored_with_a_warning() -> None:
    warnings: list[str] = []
    assert mimic_of(*_chain((1, 10), '<mimic joint="j1"/>'), warnings) == []
    assert warnings == ['m.sdf:1: <joint name="j2">: <mimic> is SDFormat 1.11 and later; this file '
                        "is SDFormat 1.10: ignored"]


def test_bad_mimics_name_the_joint_and_the_fix() -> None:
    with pytest.raises(DescriptionError, match="<mimic joint='nope'> names no joint of this model"):
        mimic_of(*_chain((1, 11), '<mimic joint="nope"/>'), [])
    joint, by_name, parent_of = _chain((1, 11), '<mimic joint="j1"/>')
    del parent_of["a"]  # j1 closes a loop
    with pytest.raises(DescriptionError, match="couples joint 'j1', which closes a loop") as err:
        mimic_of(joint, by_name, parent_of, [])
    assert err.value.fix == "couple joints of the spanning tree (not loop-closing ones)"


def _gearbox(axis2: str, ratio: str = "<gearbox_ratio>3</gearbox_ratio>"):  # type: ignore[no-untyped-def]
    z = np.array([0.0, 0.0, 1.0])
    j1 = _joint("", (1, 9), name="j1", parent="base", child="a")
    j2 = _joint("", (1, 9), name="j2", parent="base", child="b")
    j1.axes = j2.axes = (z, None)
    gear = _joint(f"<gearbox_reference_body>base</gearbox_reference_body>{ratio}", (1, 9), "gearbox", name="g")
    gear.axes = (z, np.array([float(v) for v in axis2.split()]))
    return gear, {"a": ("base", j1), "b": ("base", j2)}, Frames("m.sdf")


def test_a_gearbox_is_a_coupling_of_opposite_turns() -> None:
    assert gearbox_of(*_gearbox("0 0 1")) == ('<coupling name="g"><predecessor link="a"/><successor link="b"/>'
                                               '<ratio value="-3"/></coupling>')
    assert 'ratio value="3"' in gearbox_of(*_gearbox("0 0 -1"))  # an axis against its joint flips the sign
    assert 'ratio value="-1"' in gearbox_of(*_gearbox("0 0 1", ratio=""))


def test_a_gearbox_axis_across_its_joint_is_refused() -> None:
    with pytest.raises(DescriptionError, match="gearbox axis at 'b' is perpendicular to its joint"):
        gearbox_of(*_gearbox("1 0 0"))
    gear, parent_of, frames = _gearbox("0 0 1")
    parent_of["b"] = ("a", parent_of["b"][1])
    with pytest.raises(DescriptionError, match="link 'b' does not turn on a revolute joint from reference body 'base'"):
        gearbox_of(gear, parent_of, frames)
