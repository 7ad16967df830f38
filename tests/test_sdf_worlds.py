"""SDFormat worlds, nested models and includes: ground planes, the model chosen in a world,
static and free bases, scoped names, includes by URI and path (split from tests/test_sdf.py).

Every count is derived by hand in the test's docstring or comment, as in tests/test_sdf.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew.cli.main import main

from ._sdf_models import LINK, _counts, _one_error, _twist, _write

# --- worlds -------------------------------------------------------------------------------

GROUND = """<model name="ground_plane"><static>true</static>
      <link name="link"><pose>0 0 -0.5 0 0 0</pose></link></model>"""


def _pendulum(name: str, joints: int = 1) -> str:
    """A model of ``joints`` revolutes in series from a base link (no joint to the world)."""
    links = "".join(LINK.format(name=f"l{k}", pose=f"{0.1 * k} 0 0 0 0 0") for k in range(joints + 1))
    chain = "".join(f"<joint name='j{k}' type='revolute'><parent>l{k - 1}</parent><child>l{k}</child>"
                    f"<axis><xyz>0 1 0</xyz></axis></joint>" for k in range(1, joints + 1))
    return f"<model name='{name}'>{links}{chain}</model>"


def test_world_with_a_ground_plane(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The static ground plane is part of the world; the robot (2 revolutes, no joint to the
    world) is analysed, floating: F = 6 + 2, no loop, F_N = 8."""
    path = _write(tmp_path, f"<sdf version='1.8'><world name='w'>{GROUND}{_pendulum('robot', 2)}</world></sdf>")
    model = urdf_ext.load(path)
    assert model.name == "robot" and "ground_plane::link" not in {link for b in model.bodies for link in b.links}
    assert model.base == "floating (SDFormat: no joint to world)"
    assert _counts(model) == (0, 8, 8, 0, 0)
    assert main(["check", str(path), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["model"] == "robot" and report["base"] == "floating (SDFormat: no joint to world)"
    assert report["net_freedom"] == 8
    # Text report: one line says why the base floats.
    assert main(["check", str(path)]) == 0
    assert "Base: floating (SDFormat: no joint to world)" in capsys.readouterr().out.splitlines()


def test_world_model_choice(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Two robots with joints: one line lists both; --model picks one (3 revolutes: F = 9 floating)."""
    path = _write(tmp_path, f"<sdf version='1.9'><world name='w'>{GROUND}{_pendulum('arm', 1)}"
                  f"{_pendulum('leg', 3)}</world></sdf>")
    line = _one_error(capsys, ["check", str(path)])
    assert "'arm', 'leg'" in line and "--model" in line and "ground_plane" not in line
    assert main(["check", str(path), "--model", "leg", "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["model"], report["gross_freedom"], report["net_freedom"]) == ("leg", 9, 9)
    assert _counts(urdf_ext.load(path, model="arm")) == (0, 7, 7, 0, 0)
    line = _one_error(capsys, ["check", str(path), "--model", "wing"])
    assert "'wing'" in line and "'arm'" in line and "'leg'" in line
    # --model on a file that is not SDFormat is one line too.
    urdf = _write(tmp_path, "<robot name='r'><link name='a'/></robot>", "r.urdf")
    assert "not SDFormat" in _one_error(capsys, ["check", str(urdf), "--model", "arm"])


def test_static_model_alone_is_fixed(tmp_path: Path) -> None:
    """A world of one static model: it is analysed with its canonical link fixed (F = 1)."""
    text = f"<sdf version='1.8'><world name='w'>{_pendulum('robot', 1).replace('<link', '<static>1</static><link', 1)}"
    model = urdf_ext.load(_write(tmp_path, text + "</world></sdf>"))
    assert model.base == "fixed (SDFormat: static model)"
    assert _counts(model) == (0, 1, 1, 0, 0)


def test_free_base_floats_unless_fixed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """No joint to the world: free in SDFormat (F = 6 + 1); --fixed keeps the canonical link on
    the ground (F = 1); a joint to the world fixes it and --floating is then one line."""
    path = _write(tmp_path, f"<sdf version='1.7'>{_pendulum('robot', 1)}</sdf>")
    assert urdf_ext.load(path).floating_base
    assert _counts(urdf_ext.load(path)) == (0, 7, 7, 0, 0)
    fixed = urdf_ext.load(path, floating=False)
    assert (fixed.base, _counts(fixed)) == ("fixed", (0, 1, 1, 0, 0))
    for flag, base, freedom in ((None, "floating (SDFormat: no joint to world)", 7), ("--fixed", "fixed", 1),
                                ("--floating", "floating", 7)):  # asked for: the caller's reason
        assert main(["check", str(path), "--format", "json", *([flag] if flag else [])]) == 0
        report = json.loads(capsys.readouterr().out)
        assert (report["base"], report["gross_freedom"]) == (base, freedom), flag
    assert main(["check", str(path), "--fixed"]) == 0
    assert "Base:" not in capsys.readouterr().out
    anchored = _write(tmp_path, f"<sdf version='1.7'>{_pendulum('robot', 1)}</sdf>".replace(
        "</model>", "<joint name='pin' type='revolute'><parent>world</parent><child>l0</child>"
        "<axis><xyz>0 0 1</xyz></axis></joint></model>"), "anchored.sdf")
    assert urdf_ext.load(anchored).base == "fixed"
    assert "pin" in _one_error(capsys, ["check", str(anchored), "--floating"])


# --- nested models and includes -----------------------------------------------------------

def _arm(name: str = "arm", pose: str = "0 0 0 0 0 0") -> str:
    """A two-link arm: upper → fore by a revolute about its own y, 0.4 m out along x."""
    return f"""<model name="{name}"><pose>{pose}</pose>
      <link name="upper"/>
      <link name="fore"><pose>0.4 0 0 0 0 0</pose></link>
      <joint name="elbow" type="revolute"><parent>upper</parent><child>fore</child>
        <axis><xyz>0 1 0</xyz></axis></joint></model>"""


def _check_arm(model: urdf_ext.ClosedLoopModel, prefix: str, origin: tuple[float, float, float]) -> None:
    """The nested arm's names are scoped, and its elbow sits at its model frame + 0.4 m (turned 90° about z)."""
    links = {link for body in model.bodies for link in body.links}
    assert {f"{prefix}upper", f"{prefix}fore"} <= links
    twist = _twist(model, f"{prefix}elbow")
    # The arm's model frame is turned 90° about z: its y axis is the world's −x, its x the world's y.
    assert np.allclose(twist[:3], [-1, 0, 0], atol=1e-12)
    elbow = np.array(origin) + [0.0, 0.4, 0.0]
    assert np.allclose(twist[3:], -np.cross(twist[:3], elbow), atol=1e-12)


def test_nested_models_have_scoped_names(tmp_path: Path) -> None:
    """robot ⊃ outer ⊃ inner (an arm): link names outer::inner::upper; the shoulder (robot →
    outer::inner::upper) and both elbows are revolutes, 3 freedoms on a fixed base, no loop."""
    inner = _arm("inner", "0 0 0.5 0 0 1.5707963267948966")
    text = f"""<sdf version="1.8"><model name="robot">
      <link name="torso"/>
      <model name="outer"><pose>1 0 0 0 0 0</pose>{inner}</model>
      {_arm("side", "0 2 0 0 0 1.5707963267948966")}
      <joint name="shoulder" type="revolute"><parent>world</parent><child>outer::inner::upper</child>
        <axis><xyz>0 0 1</xyz></axis></joint>
      <joint name="hip" type="revolute"><parent>torso</parent><child>side::upper</child>
        <axis><xyz>0 0 1</xyz></axis></joint>
      <joint name="base" type="fixed"><parent>world</parent><child>torso</child></joint>
    </model></sdf>"""
    model = urdf_ext.load(_write(tmp_path, text))
    _check_arm(model, "outer::inner::", (1.0, 0.0, 0.5))
    _check_arm(model, "side::", (0.0, 2.0, 0.0))
    assert model.base == "fixed"
    assert _counts(model) == (0, 4, 4, 0, 0)


def test_static_nested_model_is_part_of_the_world(tmp_path: Path) -> None:
    """A static nested model (a post) is welded to the world; the pendulum hinged on it
    (1 revolute) is then on a fixed base: F = 1, not 7."""
    text = f"""<sdf version="1.8"><model name="robot">
      <model name="post"><static>true</static><link name="top"><pose>0 0 1 0 0 0</pose></link></model>
      {LINK.format(name="bob", pose="0 0 0.5 0 0 0")}
      <joint name="hinge" type="revolute"><parent>post::top</parent><child>bob</child><pose>0 0 0.5 0 0 0</pose>
        <axis><xyz>0 1 0</xyz></axis></joint></model></sdf>"""
    model = urdf_ext.load(_write(tmp_path, text))
    assert model.base == "fixed"
    assert _counts(model) == (0, 1, 1, 0, 0)
    twist = _twist(model, "hinge")  # about y through (0, 0, 1): v = −ω × p = −(1, 0, 0)
    assert np.allclose(twist, [0, 1, 0, -1, 0, 0])


def test_include_by_model_uri_and_relative_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``model://arm`` from SDF_PATH (folder with model.config) and from GZ_SIM_RESOURCE_PATH
    (folder with model.sdf), and a relative file URI: each arm adds 2 links and 1 revolute,
    joined to the base by a revolute: F = 3 × 2 on a fixed base."""
    library = tmp_path / "library"
    _write(library / "arm", "<?xml version='1.0'?><model><sdf version='1.8'>arm.sdf</sdf></model>", "model.config")
    _write(library / "arm", f"<sdf version='1.8'>{_arm()}</sdf>", "arm.sdf")
    other = tmp_path / "other"
    _write(other / "limb", f"<sdf version='1.6'>{_arm('limb')}</sdf>", "model.sdf")
    robot_dir = tmp_path / "robot"
    _write(robot_dir / "parts", f"<sdf version='1.9'>{_arm('part')}</sdf>", "part.sdf")
    monkeypatch.setenv("SDF_PATH", str(library))
    monkeypatch.setenv("GZ_SIM_RESOURCE_PATH", str(other))
    includes = "".join(
        f"<include><uri>{uri}</uri><name>{name}</name><pose>{x} 0 0 0 0 1.5707963267948966</pose></include>"
        f"<joint name='{name}_root' type='revolute'><parent>base</parent><child>{name}::upper</child>"
        f"<axis><xyz>0 0 1</xyz></axis></joint>"
        for name, uri, x in (("left", "model://arm", 1.0), ("right", "model://limb", 2.0),
                             ("third", "parts/part.sdf", 3.0)))
    path = _write(robot_dir, f"<sdf version='1.9'><model name='robot'><link name='base'/>"
                  f"<joint name='anchor' type='fixed'><parent>world</parent><child>base</child></joint>"
                  f"{includes}</model></sdf>")
    model = urdf_ext.load(path)
    for name, x in (("left", 1.0), ("right", 2.0), ("third", 3.0)):
        _check_arm(model, f"{name}::", (x, 0.0, 0.0))
    assert _counts(model) == (0, 6, 6, 0, 0)


def test_include_is_confined_and_bounded(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SDF_PATH", raising=False)
    monkeypatch.delenv("GZ_SIM_RESOURCE_PATH", raising=False)
    outside = _write(tmp_path / "outside", f"<sdf version='1.8'>{_arm()}</sdf>", "arm.sdf")
    robot = tmp_path / "robot"

    def check(uri: str, name: str) -> str:
        path = _write(robot, f"<sdf version='1.8'><model name='r'><link name='b'/><include><uri>{uri}</uri>"
                      "</include></model></sdf>", name)
        return _one_error(capsys, ["check", str(path)])

    line = check("../outside/arm.sdf", "escape.sdf")  # answered as a missing file: nothing is learnt outside
    assert "outside the allowed folders" in line and str(outside.resolve()) not in line
    assert line == check("../outside/none.sdf", "escape.sdf").replace("none", "arm")
    line = check("model://missing_arm", "missing.sdf")
    assert "model://missing_arm" in line and "SDF_PATH" in line
    line = check("https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane", "network.sdf")
    assert "https://fuel.gazebosim.org" in line and "network" in line
    # A file that includes itself: each level is a new scope, so only the depth bound stops it.
    line = check("self.sdf", "self.sdf")
    assert "nest more than 8 deep" in line


def test_world_of_includes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A world that includes a static ground plane and a robot, renamed by its include: the
    robot (a 2-link arm, no joint to the world) is analysed as "bot", floating: F = 6 + 1."""
    library = tmp_path / "library"
    _write(library / "ground_plane", f"<sdf version='1.6'>{GROUND}</sdf>", "model.sdf")
    _write(library / "arm", f"<sdf version='1.8'>{_arm()}</sdf>", "model.sdf")
    monkeypatch.setenv("GZ_SIM_RESOURCE_PATH", str(library))
    monkeypatch.delenv("SDF_PATH", raising=False)
    path = _write(tmp_path / "worlds", "<sdf version='1.9'><world name='w'><include><uri>model://ground_plane</uri>"
                  "</include><include><uri>model://arm</uri><name>bot</name></include></world></sdf>")
    model = urdf_ext.load(path)
    assert (model.name, model.base) == ("bot", "floating (SDFormat: no joint to world)")
    assert {link for body in model.bodies for link in body.links} >= {"upper", "fore"}
    assert _counts(model) == (0, 7, 7, 0, 0)


def test_world_include_over_network(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A world that includes Fuel's ground plane: one line naming the URI; with --model naming
    the robot, the unread include is a warning and the robot (1 revolute, fixed) is analysed."""
    uri = "https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane"
    robot = _pendulum("robot", 1).replace("</model>", "<joint name='pin' type='fixed'><parent>world</parent>"
                                          "<child>l0</child></joint></model>")
    path = _write(tmp_path, f"<sdf version='1.9'><world name='w'><include><uri>{uri}</uri></include>{robot}"
                  "</world></sdf>")
    assert uri in _one_error(capsys, ["check", str(path)])
    model = urdf_ext.load(path, model="robot")
    assert any(uri in w for w in model.warnings)
    assert _counts(model) == (0, 1, 1, 0, 0)
