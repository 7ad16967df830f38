"""urdf_ext._sdf_frames: SDFormat versions, scopes, relative_to chains and element poses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lxml import etree

from urdf_ext._sdf_frames import MODEL, WORLD, Frames, Scope, is_true, pose_of, sdf_version, text_of
from urdf_ext.exceptions import DescriptionError

SCOPE = Scope("", MODEL, (1, 9), "m.sdf", None)
INNER = Scope("inner::", "inner::__model__", (1, 9), "inner.sdf", None)


def _element(text: str) -> etree._Element:
    return etree.fromstring(text)


def _pose(x: float, y: float, z: float, yaw: float = 0.0) -> np.ndarray:
    pose = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    pose[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    pose[:3, 3] = (x, y, z)
    return pose


@pytest.mark.parametrize(("version", "expected"), [
    ('version="1.9"', (1, 9)), ('version="1.10.2"', (1, 10)), ('version=" 1.4 "', (1, 4)), ("", (1, 6)),
    ('version="one"', (1, 6)), ('version="2"', (1, 6)),
])
def test_the_version_is_read_and_an_unreadable_one_is_1_6(version: str, expected: tuple[int, int]) -> None:
    assert sdf_version(_element(f"<sdf {version}/>")) == expected


def test_scope_names_world_and_model_frame_and_prefixes_the_rest() -> None:
    assert [INNER.name(n) for n in (WORLD, MODEL, "link")] == [WORLD, "inner::__model__", "inner::link"]
    assert [SCOPE.name(n) for n in (WORLD, MODEL, "link")] == [WORLD, MODEL, "link"]


def test_a_relative_to_chain_composes_the_poses_in_order() -> None:
    frames = Frames("m.sdf")
    element = _element("<frame/>")
    frames.add("c", "b", _pose(1.0, 0.0, 0.0), element, "b")  # declared before its bases
    frames.add("b", "a", _pose(0.0, 1.0, 0.0, math.pi / 2), element, "a")
    frames.add("a", MODEL, _pose(1.0, 0.0, 0.0), element, "link")
    # a at (1,0,0); b at (1,1,0) turned 90° about z; c one along b's x, i.e. (1,2,0)
    np.testing.assert_allclose(frames.pose("c")[:3, 3], (1.0, 2.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(frames.pose("c")[:3, :3], _pose(0, 0, 0, math.pi / 2)[:3, :3], atol=1e-12)
    np.testing.assert_allclose(frames.pose("a"), _pose(1.0, 0.0, 0.0))
    assert frames.link_of("c") == "link"  # c → b → a → link


def test_a_long_chain_needs_no_recursion() -> None:
    frames = Frames("m.sdf")
    element = _element("<frame/>")
    for i in range(5000):
        frames.add(f"f{i}", f"f{i - 1}" if i else MODEL, _pose(0.001, 0.0, 0.0), element, MODEL)
    assert frames.pose("f4999")[0, 3] == pytest.approx(5.0)


def test_a_cycle_and_an_unknown_base_name_the_element_and_its_line() -> None:
    root = _element('<model>\n<frame name="a"/>\n<frame name="b"/>\n</model>')
    a, b = root
    frames = Frames("m.sdf")
    frames.add("a", "b", np.eye(4), a, "b")
    frames.add("b", "a", np.eye(4), b, "a")
    with pytest.raises(DescriptionError) as err:
        frames.pose("a")
    assert err.value.problem == "poses are relative to each other in a cycle" and err.value.path == "m.sdf"
    assert err.value.element == '<frame name="a">' and err.value.line == 2
    frames = Frames("m.sdf")
    frames.add("b", "nope", np.eye(4), b, "nope")
    with pytest.raises(DescriptionError, match="pose is relative to unknown frame 'nope'") as err:
        frames.pose("b")
    assert err.value.line == 3 and "name a link, joint or frame" in err.value.fix
    with pytest.raises(KeyError):
        frames.pose("missing")


def test_a_name_used_twice_is_refused_naming_the_second() -> None:
    root = _element('<model><link name="l"/><joint name="l"/></model>')
    frames = Frames("m.sdf")
    frames.add("l", MODEL, np.eye(4), root[0], "l")
    with pytest.raises(DescriptionError, match="name 'l' used twice") as err:
        frames.add("l", MODEL, np.eye(4), root[1], "l", "inner.sdf")
    assert err.value.path == "inner.sdf" and err.value.element.startswith("<joint")
    with pytest.raises(DescriptionError):
        frames.add(MODEL, MODEL, np.eye(4), root[1], "l")


def test_pose_of_reads_relative_to_in_the_elements_scope() -> None:
    element = _element('<link><pose relative_to="base">1 2 3 0 0 1.5707963267948966</pose></link>')
    base, pose = pose_of(element, INNER, "inner::__model__")
    assert base == "inner::base"
    np.testing.assert_allclose(pose, _pose(1.0, 2.0, 3.0, math.pi / 2), atol=1e-12)
    old_style = _element('<link><pose frame="__model__">0 0 1 0 0 0</pose></link>')
    assert pose_of(old_style, INNER, "x")[0] == "inner::__model__"
    assert pose_of(_element("<link><pose>0 0 1 0 0 0</pose></link>"), INNER, "default")[0] == "default"
    base, pose = pose_of(_element("<link/>"), INNER, "default")
    assert base == "default" and np.array_equal(pose, np.eye(4))


def test_text_and_truth_of_elements() -> None:
    element = _element("<a><b> True </b><c>0</c><d/></a>")
    assert [is_true(e) for e in element] == [True, False, False] and not is_true(None)
    assert text_of(element[0]) == "True" and text_of(None) == ""
