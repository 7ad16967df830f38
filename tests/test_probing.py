"""Nothing is learnt of the files outside the allowed folders (issue 25).

An SDFormat include, a mesh URI (``package://x//abs``) or a xacro include pattern that
reaches outside the allowed folders gets one answer whether the file there exists or not,
and no message names where a path outside resolves or what a pattern matched there.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext.visuals import read_visuals

from ._hostile import XACRO_NS, one_error_line, write, xacro_robot

_LINK = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'


def _outside(tmp_path: Path) -> Path:
    """A folder outside the model's, holding ``zqyes.sdf``, ``zqyes.stl`` and ``zqyes.xacro``."""
    folder = tmp_path / "secret"
    folder.mkdir()
    (folder / "zqyes.sdf").write_text("<sdf version='1.8'><model name='m'><link name='l'/></model></sdf>")
    trimesh.creation.icosphere(subdivisions=1).export(folder / "zqyes.stl")
    (folder / "zqyes.xacro").write_text(f'<robot {XACRO_NS}><link name="x"/></robot>')
    return folder


def _error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    return one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize("how", ["absolute", "relative", "link"])
def test_an_sdformat_include_outside_answers_as_a_missing_file(how: str, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str],
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SDF_PATH", raising=False)
    monkeypatch.delenv("GZ_SIM_RESOURCE_PATH", raising=False)
    secret = _outside(tmp_path)
    robot = tmp_path / "robot"
    robot.mkdir()
    lines = []
    for name in ("zqyes", "zqnot"):
        uri = {"absolute": f"{secret}/{name}.sdf", "relative": f"../secret/{name}.sdf", "link": f"{name}.sdf"}[how]
        if how == "link":
            (robot / f"{name}.sdf").symlink_to(secret / f"{name}.sdf")
        path = write(robot / "r.sdf", f"<sdf version='1.8'><model name='r'><link name='b'/><include><uri>{uri}"
                     "</uri></include></model></sdf>")
        lines.append(_error(["check", str(path)], capsys).replace(name, "NAME"))
    assert lines[0] == lines[1], lines  # the same answer: whether the file outside exists is not told
    assert "outside the allowed folders" in lines[0]
    if how == "link":
        assert str(secret) not in lines[0]  # where the link leads is never named


@pytest.mark.parametrize("uri", ["package://pkg/{secret}/{name}.stl", "package://pkg/../secret/{name}.stl",
                                 "{secret}/{name}.stl", "file://{secret}/{name}.stl"])
def test_a_mesh_outside_answers_as_a_missing_file(uri: str, tmp_path: Path) -> None:
    secret = _outside(tmp_path)
    package = tmp_path / "pkg"
    package.mkdir()
    remarks = []
    for name in ("zqyes", "zqnot"):
        mesh = uri.format(secret=str(secret).lstrip("/") if uri.startswith("package") else secret, name=name)
        mesh = mesh.replace("pkg/tmp", "pkg//tmp")  # package://pkg//abs: an absolute path after the package
        text = (f'<robot name="arm"><link name="base">{_LINK}</link><link name="arm">{_LINK}<visual><geometry>'
                f'<mesh filename="{mesh}"/></geometry></visual></link><joint name="pin" type="revolute">'
                '<parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>'
                '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
        model = urdf_ext.load(write(package / "arm.urdf", text))
        found = read_visuals(model, urdf_ext.InputPolicy(package_paths={"pkg": str(package)}))
        assert found.items == ()
        (remark,) = found.remarks
        remarks.append(remark.replace(name, "NAME"))
    assert remarks[0] == remarks[1], remarks
    assert "not found in the allowed folders" in remarks[0]


@pytest.mark.parametrize("pattern", ["s*/../../secret/*.xacro", "s*/../../secret/zqyes.xacro",
                                     "links*/*.xacro"])
def test_a_xacro_pattern_reaching_outside_is_refused_by_its_own_text(pattern: str, tmp_path: Path,
                                                                     capsys: pytest.CaptureFixture[str]) -> None:
    secret = _outside(tmp_path)
    model = tmp_path / "robot" / "model"
    (model / "sub").mkdir(parents=True)
    (model / "links").mkdir()
    (model / "links" / "out.xacro").symlink_to(secret / "zqyes.xacro")
    path = write(model / "m.urdf.xacro", xacro_robot(f'<xacro:include filename="{pattern}"/>'))
    line = _error(["check", str(path)], capsys)
    assert "outside the allowed folders" in line and pattern in line
    assert str(secret) not in line and "zqyes.xacro" not in line.replace(pattern, "")  # no match named
    (secret / "zqyes.xacro").unlink()  # the same answer when nothing exists there
    if pattern.startswith("s*"):
        assert _error(["check", str(path)], capsys) == line
