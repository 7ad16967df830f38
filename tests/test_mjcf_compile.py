"""Compiling MJCF with MuJoCo: a safe, asset-free copy, and MuJoCo's errors as one line."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext import _xml
from urdf_ext._mjcf_compile import compile_mjcf
from urdf_ext._mjcf_include import expand_includes

from ._hostile import one_error_line

PENDULUM = """<mujoco model="pendulum">
  <compiler meshdir="meshes" texturedir="textures"/>
  <size memory="100G" nuser_body="100000000"/>
  <asset>
    <mesh name="arm" file="arm.stl" scale="0.001 0.001 0.001"/>
    <texture name="grid" type="2d" file="grid.png"/>
    <material name="m" texture="grid"/>
    <hfield name="terrain" file="terrain.png" size="1 1 1 1"/>
  </asset>
  <default><default class="visual"><geom type="mesh" contype="0"/></default></default>
  <worldbody>
    <geom type="hfield" hfield="terrain"/>
    <body name="arm">
      <joint name="pin" type="hinge" axis="0 1 0"/>
      <geom class="visual" mesh="arm" material="m"/>
    </body>
  </worldbody>
  {extra}
</mujoco>
"""


def _compile(tmp_path: Path, text: str, name: str = "m.xml") -> urdf_ext.ClosedLoopModel:
    path = tmp_path / name
    path.write_text(text)
    return urdf_ext.load(path)


def test_meshes_textures_and_height_fields_are_not_needed(tmp_path: Path) -> None:
    """None of arm.stl, grid.png, terrain.png exists: the model still loads, and the
    buffers the file asks for (100 GB, 10⁸ user numbers a body) are not allocated."""
    model = _compile(tmp_path, PENDULUM.format(extra=""))
    assert model.tree.nv == 1 and [b.name for b in model.bodies] == ["universe", "arm"]


def test_massless_bodies_compile(tmp_path: Path) -> None:
    """A moving body with no geometry and no inertial: MuJoCo would refuse it in a
    simulation; kinematics needs no mass."""
    text = '<mujoco><worldbody><body name="b"><joint name="j" axis="0 0 1"/></body></worldbody></mujoco>'
    assert _compile(tmp_path, text).tree.nv == 1


def test_the_document_is_not_changed(tmp_path: Path) -> None:
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra=""))
    root = _xml.parse_file(path)
    expand_includes(root, tmp_path, str(path), [tmp_path])
    before = etree.tostring(root)
    compiled = compile_mjcf(root, str(path))
    assert etree.tostring(root) == before
    assert compiled.model.nmesh == 0 and compiled.model.ntex == 0


def _one_line(capsys: pytest.CaptureFixture[str], path: Path) -> str:
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    return one_error_line(captured.err)


def test_mujoco_errors_name_the_source_file_element_and_line(tmp_path: Path, capsys) -> None:
    """An unknown attribute in an included file: MuJoCo's message, with the included
    file's name and the line of the element in it (not of mechscrew's compiled copy)."""
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "act.xml").write_text(
        '<mujoco>\n<actuator>\n\n<motor name="drive" joint="pin" gear="1" speed="3"/>\n</actuator>\n</mujoco>')
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra='<include file="parts/act.xml"/>'))
    line = _one_line(capsys, path)
    assert f"{tmp_path / 'parts' / 'act.xml'}:4" in line
    assert '<motor name="drive">' in line and "unrecognized attribute: 'speed'" in line


def test_a_bad_reference_is_named(tmp_path: Path, capsys) -> None:
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra='<equality><weld body1="arm" body2="hand"/></equality>'))
    line = _one_line(capsys, path)
    assert str(path) in line and "<weld>" in line and "hand" in line


@pytest.mark.parametrize(("extra", "needle"), [
    ('<asset><model name="other" file="other.xml"/></asset>', "reads a model from another file"),
    ('<extension><plugin plugin="mujoco.elasticity.cable"/></extension>', "plugin"),
    ('<deformable><flex name="f" dim="1" body="arm arm" vertex="0 0 0 1 0 0"/></deformable>', "flexible"),
])
def test_refused_elements(tmp_path: Path, capsys, extra: str, needle: str) -> None:
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra=extra))
    line = _one_line(capsys, path)
    assert str(path) in line and needle in line


def test_replicate_count_is_bounded(tmp_path: Path, capsys) -> None:
    """A 10⁶-fold <replicate> is refused before MuJoCo expands it."""
    text = PENDULUM.format(extra="").replace(
        '<body name="arm">', '<replicate count="1000"><replicate count="1000"><body name="x"><geom size="1"/></body>'
        '</replicate></replicate><body name="arm">')
    path = tmp_path / "m.xml"
    path.write_text(text)
    line = _one_line(capsys, path)
    assert "<replicate>" in line and "more than 200,000 elements" in line


def test_replicate_copies_are_counted_together(tmp_path: Path, capsys) -> None:
    """Twenty sibling replicates of 200 bodies each, each under the bound alone: 4,000 bodies
    in all, over the bound of 2,000 (MuJoCo's compile time grows as their square)."""
    one = '<replicate count="200" offset="0.01 0 0"><body><joint axis="0 0 1"/><geom size=".01"/></body></replicate>'
    path = tmp_path / "m.xml"
    path.write_text(f"<mujoco><worldbody>{one * 20}</worldbody></mujoco>")
    line = _one_line(capsys, path)
    assert "<replicate>" in line and "more than 2,000 bodies" in line


def test_sensors_are_not_compiled(tmp_path: Path) -> None:
    """A 4-line file whose sensor asks for 3·10⁸ numbers: kinematics needs no sensor, so the
    compiled copy has none (MjData would otherwise allocate 2.4 GB)."""
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra='<sensor><user name="big" dim="300000000" datatype="real" '
                                          'needstage="pos" objtype="body" objname="arm"/></sensor>'))
    root = _xml.parse_file(path)
    expand_includes(root, tmp_path, str(path), [tmp_path])
    assert compile_mjcf(root, str(path)).model.nsensor == 0


def test_small_replicate_compiles(tmp_path: Path) -> None:
    """Three replicated pendulums: three hinges."""
    text = PENDULUM.format(extra="").replace('<body name="arm">', '<replicate count="3" offset="1 0 0">'
                                             '<body name="arm">').replace("</body>\n  </worldbody>",
                                                                          "</body></replicate>\n  </worldbody>")
    assert _compile(tmp_path, text).tree.nv == 3


def test_user_attributes_are_not_compiled(tmp_path: Path) -> None:
    """MuJoCo sizes ``nuser_body`` by the longest ``user`` attribute, for every body: one
    body with 10⁵ numbers among 300 would cost 240 MB (1.1 GB peak measured). Kinematics
    reads no user data, so the compiled copy has none, defaults' included."""
    numbers = " ".join(["1"] * 100_000)
    text = PENDULUM.format(extra="").replace('<body name="arm">', f'<body name="arm" user="{numbers}">').replace(
        '<joint name="pin"', f'<joint name="pin" user="{numbers}"').replace(
        '<default class="visual">', '<default class="visual"><site user="1 2 3"/>')
    path = tmp_path / "m.xml"
    path.write_text(text)
    root = _xml.parse_file(path)
    expand_includes(root, tmp_path, str(path), [tmp_path])
    model = compile_mjcf(root, str(path)).model
    assert (model.nuser_body, model.nuser_jnt, model.nuser_site) == (0, 0, 0)


@pytest.mark.parametrize("value", ["100000000", "1e8", "2.5", "-7", "1 2"])
def test_actdim_is_bounded(tmp_path: Path, capsys, value: str) -> None:
    """``actdim="1e8"`` would make MuJoCo allocate gigabytes (1.7 GB peak measured): refused in
    one line naming the element and the attribute."""
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra=f'<actuator><general joint="pin" dyntype="user" actdim="{value}"/>'
                                          '</actuator>'))
    line = _one_line(capsys, path)
    assert str(path) in line and "<general>" in line and "actdim=" in line and "from -1 to 64" in line


def test_a_small_actdim_compiles(tmp_path: Path) -> None:
    path = tmp_path / "m.xml"
    path.write_text(PENDULUM.format(extra='<actuator><general joint="pin" dyntype="user" actdim="2"/></actuator>'))
    assert "pin" in urdf_ext.load(path).joint_names
