"""``$(find PKG)`` under --trust-xacro: real xacro is given the package paths (--package-path, ROS_PACKAGE_PATH,
the ament index of AMENT_PREFIX_PATH) instead of failing on ``ament_index_python``, and a package found nowhere
is one line naming it and the option that gives it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import xacro.substitution_args

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext import _xacro_find

from ._hostile import FOUR_BAR, XACRO_NS, one_error_line, write


def _robot(tmp_path: Path, find: str = "$(find my_pkg)") -> Path:
    """The bundled four-bar whose crank joint's name comes from a file of package ``my_pkg``."""
    text = FOUR_BAR.replace('<robot name="four_bar"', f'<robot name="four_bar" {XACRO_NS}').replace(
        '<link name="ground">', f'<xacro:include filename="{find}/urdf/names.xacro"/><link name="ground">', 1,
    ).replace('<joint name="O" type="revolute">', '<joint name="${crank}" type="revolute">')
    return write(tmp_path / "robot" / "four_bar.urdf.xacro", text)


def _package(folder: Path) -> Path:
    write(folder / "urdf" / "names.xacro", f'<robot {XACRO_NS}><xacro:property name="crank" value="Crank"/></robot>')
    return folder


def _crank(capsys: pytest.CaptureFixture[str]) -> list[str]:
    report = json.loads(capsys.readouterr().out)
    return list(report["independent_freedoms"])


@pytest.fixture(autouse=True)
def _no_ros(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)


def test_trusted_xacro_finds_a_package_given(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The four-bar's crank named from the package: the same report as in safe mode, and xacro's hook restored."""
    path = _robot(tmp_path)
    package = _package(tmp_path / "elsewhere" / "my_pkg")
    original = xacro.substitution_args._eval_find
    reports = []
    for extra in ([], ["--trust-xacro"]):
        assert main(["check", str(path), "--package-path", f"my_pkg={package}", "--format", "json", *extra]) == 0
        reports.append(json.loads(capsys.readouterr().out))
    assert reports[0]["independent_freedoms"] == reports[1]["independent_freedoms"] == ["Crank"]
    assert xacro.substitution_args._eval_find is original
    assert xacro.substitution_args._eval_dict["find"] is original


def test_trusted_xacro_finds_a_package_in_ros_package_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    path = _robot(tmp_path)
    _package(tmp_path / "ws" / "src" / "my_pkg")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws" / "src"))
    assert main(["check", str(path), "--trust-xacro", "--format", "json"]) == 0
    assert _crank(capsys) == ["Crank"]


def test_trusted_xacro_reads_the_ament_index(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    """An installed ROS 2 package: PREFIX/share/my_pkg, registered in PREFIX/share/ament_index."""
    prefix = tmp_path / "install"
    _package(prefix / "share" / "my_pkg")
    write(prefix / "share" / "ament_index" / "resource_index" / "packages" / "my_pkg", "")
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"{tmp_path / 'nothing'}:{prefix}")
    assert main(["check", str(path := _robot(tmp_path)), "--trust-xacro", "--format", "json"]) == 0
    assert _crank(capsys) == ["Crank"]
    # The share folder alone is no package: without its index entry it is not found.
    (prefix / "share" / "ament_index" / "resource_index" / "packages" / "my_pkg").unlink()
    assert main(["check", str(path), "--trust-xacro"]) == 2
    assert "the ament index of AMENT_PREFIX_PATH" in one_error_line(capsys.readouterr().err)


def test_a_package_found_nowhere_is_named_with_the_fix(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _robot(tmp_path)
    assert main(["check", str(path), "--trust-xacro"]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert line.startswith(f"mechscrew: error: {path}: $(find my_pkg): names a package found in none of ")
    assert "pass --package-path my_pkg=DIR" in line
    assert "ament_index_python" not in line and "fix the macro" not in line


def test_find_package_order(tmp_path: Path) -> None:
    """Given first, then the search path (a folder holding the package, or the package folder itself)."""
    given = str(tmp_path / "given")
    (tmp_path / "root" / "p").mkdir(parents=True)
    assert _xacro_find.find_package("p", {"p": given}, [str(tmp_path / "root")]) == given
    assert _xacro_find.find_package("p", {}, [str(tmp_path / "root")]) == str(tmp_path / "root" / "p")
    assert _xacro_find.find_package("p", {}, [str(tmp_path / "root" / "p")]) == str(tmp_path / "root" / "p")
    with pytest.raises(_xacro_find.PackageNotFoundError, match=r"ROS_PACKAGE_PATH \(not set\)"):
        _xacro_find.find_package("q", {}, [])


def test_the_library_names_no_flag_and_the_command_line_does(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    """Where the package was looked for and what to do, in the library's terms; the command line's line says the
    same with its flags."""
    from mechscrew.cli.hints import message

    path = _robot(tmp_path)
    with pytest.raises(urdf_ext.DescriptionError) as caught:
        urdf_ext.load(path, policy=urdf_ext.InputPolicy(trust_xacro=True))
    assert "--" not in str(caught.value)
    assert "none of the package paths given, ROS_PACKAGE_PATH" in caught.value.problem
    assert caught.value.fix.startswith("give the folder of package my_pkg as a package path")
    assert main(["check", str(path), "--trust-xacro"]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert line == f"mechscrew: error: {message(caught.value)}"
    assert "none of the packages given with --package-path, ROS_PACKAGE_PATH" in line
    assert line.endswith("pass --package-path my_pkg=DIR (the folder of package my_pkg), or set ROS_PACKAGE_PATH")
