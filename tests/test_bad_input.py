"""Bad input: one line naming file, element and fix; exit code 2; no traceback; no output."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext.exceptions import DescriptionError

from .conftest import MODELS

GOOD = (MODELS / "four_bar.urdf").read_text()
LOOP = GOOD[GOOD.index("  <loop"):GOOD.index("</loop>") + len("</loop>")]


def _variant(tmp_path: Path, text: str, name: str = "bad.urdf") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _loop_with(**replacements: str) -> str:
    loop = LOOP
    for old, new in replacements.items():
        loop = loop.replace(old, new)
    return GOOD.replace(LOOP, loop)


CASES = {
    "malformed": (GOOD[:-20], "malformed XML"),
    "unknown_loop_link": (_loop_with(**{'successor link="rocker"': 'successor link="nowhere"'}), "unknown link"),
    "self_loop": (_loop_with(**{'successor link="rocker"': 'successor link="coupler"'}), "to itself"),
    "unknown_type": (_loop_with(**{'type="revolute"': 'type="hinge"'}), "does not exist"),
    "zero_axis": (_loop_with(**{'<axis xyz="0 0 1.0"/>': '<axis xyz="0 0 0"/>'}), "zero length"),
    "nan_origin": (_loop_with(**{'<origin xyz="3.6': '<origin xyz="nan 3.6'}).replace(
        "nan 3.631675632008827 1.6765834616485056", "nan 1.6765834616485056"), "NaN"),
    "inf_origin": (_loop_with(**{'rpy="0 0 0"/></predecessor>': 'rpy="0 inf 0"/></predecessor>'}), "NaN or inf"),
    "universal_without_axis2": (_loop_with(**{'type="revolute"': 'type="universal"'}), "axis2"),
    "universal_parallel_axes": (_loop_with(**{'type="revolute"': 'type="universal"',
                                              '<axis xyz="0 0 1.0"/>': '<axis xyz="0 0 1.0"/><axis2 xyz="0 0 -2"/>'}),
                                "parallel"),
    "universal_zero_axis2": (_loop_with(**{'type="revolute"': 'type="universal"',
                                           '<axis xyz="0 0 1.0"/>': '<axis xyz="0 0 1.0"/><axis2 xyz="0 0 0"/>'}),
                             "zero length"),
    "cycle": (GOOD.replace("</robot>", '<link name="x"/><link name="y"/>'
                                       '<joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>'
                                       '<joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint>'
                                       "</robot>"), "joints form a cycle"),
    "unknown_mechscrew_element": (GOOD.replace("</robot>", "<mechscrew:widget/></robot>"), "mechscrew namespace"),
    "entity_expansion": ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>'
                         "<robot name='x'>&b;</robot>", "DTD"),
    "external_entity": ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
                        "<robot name='x'>&x;</robot>", "DTD"),
    "not_closing": (_loop_with(**{'<successor link="rocker"><origin': '<successor link="rocker"><origin xyz="9 9 9" '
                                  'rpy="0 0 0"/><dummy'}), "does not close"),
}


def test_cases_really_differ_from_the_good_file() -> None:
    for name, (text, _) in CASES.items():
        assert text != GOOD, name


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_file_one_line_exit_2(case, tmp_path, capsys) -> None:
    text, needle = CASES[case]
    path = _variant(tmp_path, text)
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert str(path) in lines[0] and needle in lines[0], lines[0]
    assert "Traceback" not in captured.err


def test_unknown_configuration_joint(capsys) -> None:
    assert main(["check", str(MODELS / "four_bar.urdf"), "--q", "elbow=0.3"]) == 2
    err = capsys.readouterr().err
    assert "elbow" in err and err.count("\n") == 1


def test_configuration_naming_a_loop_joint(capsys) -> None:
    assert main(["check", str(MODELS / "four_bar.urdf"), "--q", "B=0.3"]) == 2
    assert "loop joint" in capsys.readouterr().err


def test_missing_file_and_unknown_model(capsys) -> None:
    assert main(["check", "no/such/file.urdf"]) == 2
    assert "no such file, bundled model or robot" in capsys.readouterr().err


def test_billion_laughs_refused_fast(tmp_path) -> None:
    entities = "".join(f'<!ENTITY l{i} "{f"&l{i - 1};" * 10 if i else "lol"}">' for i in range(10))
    path = _variant(tmp_path, f'<?xml version="1.0"?><!DOCTYPE r [{entities}]><robot name="x">&l9;</robot>')
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "mechscrew.cli", "check", str(path)], capture_output=True,
                            text=True, check=False)
    assert result.returncode == 2
    assert time.perf_counter() - start < 60
    assert result.stdout == "" and "DTD" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize(("axis2", "needle"), [("[0.0, 0.0, -3.0]", "parallel"), ("[0.0, 0.0, 0.0]", "zero length")])
def test_sidecar_universal_axes_refused(axis2: str, needle: str, tmp_path: Path) -> None:
    """A sidecar universal loop: parallel or zero axes are refused in one line; a skewed cross reads."""
    text = GOOD.replace(LOOP, "")
    tree = _variant(tmp_path, text, "open_four_bar.urdf")
    loop = ('[[loop]]\nname = "B"\ntype = "universal"\npredecessor = "coupler"\nsuccessor = "rocker"\n'
            "xyz = [3.631675632008827, 1.6765834616485056, 0.0]\naxis = [0.0, 0.0, 1.0]\n")
    sidecar = tmp_path / "loop.toml"
    sidecar.write_text(loop + f"axis2 = {axis2}\n")
    with pytest.raises(DescriptionError) as err:
        urdf_ext.load(tree, sidecar=sidecar)
    assert needle in str(err.value) and "\n" not in str(err.value)
    sidecar.write_text(loop + "axis2 = [0.9659258262890683, 0.0, 0.25881904510252074]\n")  # 75° from axis
    (universal,) = urdf_ext.load(tree, sidecar=sidecar).loops
    assert universal.kind == "universal"


def test_planar_joint_with_another_axis_is_refused_not_misread(tmp_path: Path, capsys) -> None:
    """URDF's planar joint moves in the plane normal to its axis, but Pinocchio's reader always
    uses its frame's xy plane: an axis other than z would be read in the wrong plane, so it is
    refused in one line (z itself, or -z, is read)."""
    joint = ('<joint name="e" type="planar"><parent link="a"/><child link="b"/><axis xyz="{axis}"/></joint>')
    body = ('<robot name="p"><link name="a"/><link name="b"><inertial><mass value="1"/>'
            '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{joint}</robot>')
    bad = tmp_path / "bad.urdf"
    bad.write_text(body.format(joint=joint.format(axis="1 0 0")))
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and '<joint name="e">' in err[0] and "xy plane" in err[0]
    for axis in ("0 0 1", "0 0 -1"):
        good = tmp_path / "good.urdf"
        good.write_text(body.format(joint=joint.format(axis=axis)))
        assert main(["check", str(good)]) == 0
        capsys.readouterr()


def test_too_many_elements_are_refused_before_parsing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """Elements are counted on the bytes before lxml builds them (600,000 boxes, a 34 MB file
    under the byte limit, took 1 GB and 10 s to parse): one line, exit 2 (the bound lowered
    here to 1,000)."""
    from urdf_ext import _xml

    monkeypatch.setattr(_xml, "MAX_DOCUMENT_ELEMENTS", 1000)
    boxes = '<visual><geometry><box size="1 1 1"/></geometry></visual>' * 400
    path = _variant(tmp_path, GOOD.replace('<link name="coupler">', f'<link name="coupler">{boxes}', 1))
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and len(captured.err.strip().splitlines()) == 1
    assert str(path) in captured.err and "more than the limit of 1,000" in captured.err
    monkeypatch.setattr(_xml, "MAX_DOCUMENT_ELEMENTS", 2000)
    assert main(["check", str(path)]) == 0
