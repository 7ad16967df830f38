"""urdf_ext._sdf_models: the model analysed (world choice), nested and included models flattened."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from urdf_ext._sdf_models import read_document
from urdf_ext.exceptions import DescriptionError

MECH = """<model name="{name}">
  <link name="base"/>
  <link name="arm"><pose>0 0 1 0 0 0</pose></link>
  <joint name="hinge" type="revolute"><parent>base</parent><child>arm</child><axis><xyz>0 0 1</xyz></axis></joint>
</model>"""


def _root(text: str) -> etree._Element:
    return etree.fromstring(text.strip())


def _read(text: str, tmp_path: Path | None = None, wanted: str | None = None):  # type: ignore[no-untyped-def]
    folder = tmp_path if tmp_path is not None else Path("/nonexistent")
    return read_document(_root(text), str(folder / "m.sdf"), tmp_path, [folder], wanted)


def _joint(read, name: str):  # type: ignore[no-untyped-def]
    (joint,) = [j for j in read.joints if j.name == name]
    return joint


def test_the_world_model_with_joints_is_chosen_over_static_and_jointless_ones() -> None:
    text = f"""<sdf version="1.9"><world name="w">
      <model name="ground"><static>true</static><link name="g"/></model>
      <model name="box"><link name="b"/></model>
      {MECH.format(name="mech")}
    </world></sdf>"""
    name, read, model, static = _read(text)
    assert (name, model.get("name"), static) == ("mech", "mech", False)
    assert sorted(read.links) == ["arm", "base"]


def test_two_candidate_models_ask_for_model_and_a_wrong_name_lists_them() -> None:
    text = f'<sdf version="1.9"><world name="w">{MECH.format(name="a")}{MECH.format(name="b")}</world></sdf>'
    with pytest.raises(DescriptionError) as err:
        _read(text)
    assert err.value.problem == "has 2 <model> elements that could be the mechanism ('a', 'b')"
    assert err.value.fix == "choose one as the model, by its name" and err.value.element == "<sdf>"
    assert err.value.hint == "model.choose"  # the front end words it (the CLI: --model NAME)
    assert _read(text, wanted="b")[0] == "b"
    with pytest.raises(DescriptionError, match=r"has no model named 'c' \(models: 'a', 'b'\)"):
        _read(text, wanted="c")


def test_world_joints_and_models_without_links_are_refused() -> None:
    with pytest.raises(DescriptionError, match="world-level joints are not read"):
        _read('<sdf version="1.9"><world name="w"><joint name="j" type="fixed"/></world></sdf>')
    with pytest.raises(DescriptionError, match="has no <link>"):
        _read('<sdf version="1.9"><model name="m"/></sdf>')
    with pytest.raises(DescriptionError, match="root element is not <sdf>"):
        _read('<robot name="r"/>')


def test_nested_models_are_scoped_and_placed_by_their_pose() -> None:
    text = """<sdf version="1.9"><model name="m">
      <link name="base"/>
      <model name="inner">
        <pose>1 0 0 0 0 1.5707963267948966</pose>
        <link name="l"><pose>0 2 0 0 0 0</pose></link>
        <link name="k"><pose relative_to="l">1 0 0 0 0 0</pose></link>
        <joint name="j" type="prismatic"><parent>l</parent><child>k</child><axis><xyz>1 0 0</xyz></axis></joint>
        <joint name="to_model" type="fixed"><parent>__model__</parent><child>l</child></joint>
      </model>
      <joint name="mount" type="revolute"><parent>base</parent><child>inner::l</child>
        <axis><xyz>0 0 1</xyz></axis></joint>
    </model></sdf>"""
    _, read, _, _ = _read(text)
    assert sorted(read.links) == ["base", "inner::k", "inner::l"]
    # inner's frame at (1,0,0) turned 90° about z: its (0,2,0) is (-1,0,0), k one along l's x: (-1,1,0)
    np.testing.assert_allclose(read.frames.pose("inner::l")[:3, 3], (-1.0, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(read.frames.pose("inner::k")[:3, 3], (-1.0, 1.0, 0.0), atol=1e-12)
    joint = _joint(read, "inner::j")
    assert (joint.parent, joint.child) == ("inner::l", "inner::k")
    np.testing.assert_allclose(joint.axes[0], (0.0, 1.0, 0.0), atol=1e-12)  # 1.9: the joint frame (k's)
    np.testing.assert_allclose(joint.pose[:3, 3], (-1.0, 1.0, 0.0), atol=1e-12)  # at its child by default
    assert _joint(read, "inner::to_model").parent == "inner::l"  # the nested model frame: its canonical link
    assert _joint(read, "mount").child == "inner::l"


def test_a_static_nested_model_is_welded_to_the_world() -> None:
    text = """<sdf version="1.9"><model name="m"><link name="base"/>
      <model name="post"><static>true</static><link name="p"/></model></model></sdf>"""
    _, read, _, _ = _read(text)
    weld = _joint(read, "post::p::static")
    assert (weld.kind, weld.parent, weld.child) == ("fixed", "world", "post::p")


@pytest.mark.parametrize(("version", "expected"), [("1.4", (1.0, 0.0, 0.0)), ("1.7", (0.0, 1.0, 0.0))])
def test_axes_follow_the_files_version(version: str, expected: tuple[float, float, float]) -> None:
    text = f"""<sdf version="{version}"><model name="m"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><pose>0 0 0 0 0 1.5707963267948966</pose><parent>a</parent><child>b</child>
        <axis><xyz>1 0 0</xyz></axis></joint></model></sdf>"""
    np.testing.assert_allclose(_joint(_read(text)[1], "j").axes[0], expected, atol=1e-12)


@pytest.mark.parametrize(("version", "pitch"), [("1.9", -1.0 / 4.0), ("1.10", 4.0 / (2 * math.pi))])
def test_screw_pitches_follow_the_files_version(version: str, pitch: float) -> None:
    tag = "thread_pitch" if version == "1.9" else "screw_thread_pitch"
    text = f"""<sdf version="{version}"><model name="m"><link name="a"/><link name="b"/>
      <joint name="s" type="screw"><parent>a</parent><child>b</child><axis><xyz>0 0 1</xyz></axis>
        <{tag}>4</{tag}></joint></model></sdf>"""
    assert _joint(_read(text)[1], "s").pitch == pytest.approx(pitch)


@pytest.mark.parametrize(("joint", "problem", "fix"), [
    ('<joint name="j" type="revolute"><parent>a</parent><child>nope</child><axis><xyz>0 0 1</xyz></axis></joint>',
     "<child> 'nope' is not a link", "name a <link> (or a frame attached to one) of this model"),
    ('<joint name="j" type="revolute"><parent>a</parent><child>b</child></joint>', "revolute joint lacks an axis",
     "add <axis><xyz>x y z</xyz></axis>"),
    ('<joint name="j" type="hinge"><parent>a</parent><child>b</child></joint>', "joint type 'hinge' is not supported",
     "use ball, continuous"),
    ('<joint name="j" type="fixed"><child>b</child></joint>', "has no <parent>", "add <parent>LINK</parent>"),
])
def test_bad_joints_name_the_file_the_joint_and_the_fix(tmp_path: Path, joint: str, problem: str, fix: str) -> None:
    text = f'<sdf version="1.9"><model name="m"><link name="a"/><link name="b"/>\n{joint}</model></sdf>'
    with pytest.raises(DescriptionError) as err:
        _read(text, tmp_path)
    assert err.value.path == str(tmp_path / "m.sdf") and err.value.element == '<joint name="j">'
    assert err.value.problem == problem and err.value.fix.startswith(fix) and err.value.line == 2


def test_an_included_model_is_scoped_by_the_include_name_and_placed_by_its_pose(tmp_path: Path) -> None:
    part = tmp_path / "parts" / "wheel" / "model.sdf"
    part.parent.mkdir(parents=True)
    part.write_text('<sdf version="1.4"><model name="wheel"><link name="rim"><pose>0 0 1 0 0 0</pose></link>'
                    '<link name="hub"/><joint name="spin" type="revolute"><pose>0 0 0 0 0 1.5707963267948966</pose>'
                    "<parent>hub</parent><child>rim</child><axis><xyz>1 0 0</xyz></axis></joint></model></sdf>")
    text = """<sdf version="1.9"><model name="m"><link name="base"/>
      <include><uri>model://wheel</uri><name>left</name><pose>2 0 0 0 0 0</pose></include>
    </model></sdf>"""
    _, read, _, _ = read_document(_root(text), str(tmp_path / "m.sdf"), tmp_path / "parts", [tmp_path], None)
    assert sorted(read.links) == ["base", "left::hub", "left::rim"]
    np.testing.assert_allclose(read.frames.pose("left::rim")[:3, 3], (2.0, 0.0, 1.0), atol=1e-12)
    spin = _joint(read, "left::spin")
    assert spin.scope.path == str(part) and spin.scope.version == (1, 4)
    np.testing.assert_allclose(spin.axes[0], (1.0, 0.0, 0.0), atol=1e-12)  # the 1.4 file's axis: model frame
    assert read.link_sources["left::rim"] == str(part)


def test_a_world_include_other_than_the_chosen_model_is_skipped_with_a_warning(tmp_path: Path) -> None:
    text = f"""<sdf version="1.9"><world name="w">{MECH.format(name="mech")}
      <include><uri>model://absent</uri><name>other</name></include></world></sdf>"""
    with pytest.raises(DescriptionError, match="'model://absent' resolves to no file"):
        _read(text, tmp_path)
    _, read, _, _ = _read(text, tmp_path, wanted="mech")
    assert read.collected.warnings == [f"{tmp_path / 'm.sdf'}:6: <include> 'other' not read (--model mech)"]
