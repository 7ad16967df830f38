"""xacro errors name the file and line where the bad element is written (urdf_ext._xacro_origins)."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext._xacro_origins import SourceLines

NS = 'xmlns:xacro="http://ros.org/wiki/xacro"'

#: An included file; its elements' lines are counted below (line 1 is the <robot> tag).
INCLUDED = f"""<robot {NS} name="inc">
  <xacro:macro name="arm" params="n">
    <link name="${{n}}"/>
    <joint name="${{n}}_j" type="revolute">
      <origin xyz="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
      <parent link="nowhere"/>
      <child link="${{n}}"/>
    </joint>
  </xacro:macro>
  <xacro:macro name="refused" params="n">

    <link name="${{n}}_${{python.os}}"/>
  </xacro:macro>
  <xacro:macro name="odd" params="n">
    <link name="${{n}}"/>
    <widget/>
  </xacro:macro>
</robot>
"""


def _main(tmp_path: Path, body: str, name: str = "robot.urdf.xacro") -> Path:
    (tmp_path / "inc.xacro").write_text(INCLUDED)
    path = tmp_path / name
    path.write_text(f'<robot {NS} name="m">\n  <xacro:include filename="inc.xacro"/>\n  <link name="base"/>\n{body}'
                    "</robot>\n")
    return path


def _error(path: Path, capsys: pytest.CaptureFixture[str], *options: str) -> str:
    assert main(["check", *options, str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def test_reader_error_in_an_included_macro_names_its_file_and_line(tmp_path: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """The <parent link="nowhere"> is on line 8 of inc.xacro; the expansion has it elsewhere."""
    path = _main(tmp_path, '  <xacro:arm n="a"/>\n')
    line = _error(path, capsys)
    assert f"{tmp_path / 'inc.xacro'}:8: <joint name=\"a_j\">: <parent link='nowhere'>" in line
    assert "robot.urdf.xacro" not in line


def test_reader_error_in_the_main_file_names_its_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A loop naming an unknown link, written on line 5 of the main file."""
    body = ('\n  <loop name="L" type="spherical"><predecessor link="base"/>\n'
            '  <successor link="ghost"/></loop>\n')
    line = _error(_main(tmp_path, body), capsys)
    assert f"{tmp_path / 'robot.urdf.xacro'}:6: <loop name=\"L\">: names unknown link 'ghost'" in line


def test_sandbox_refusal_names_the_element_of_the_macro(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """${python.os} is refused in the <link> on line 14 of inc.xacro, expanded from line 4 of the main file."""
    line = _error(_main(tmp_path, '  <xacro:refused n="a"/>\n'), capsys)
    assert f"{tmp_path / 'inc.xacro'}:14: expression ${{python.os}}" in line


def test_xacro_failure_names_the_call(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An unknown macro called on line 5 of the main file."""
    line = _error(_main(tmp_path, '\n  <xacro:nothing n="a"/>\n'), capsys)
    assert f"{tmp_path / 'robot.urdf.xacro'}:5: xacro: xacro failed (unknown macro name: xacro:nothing)" in line


def test_remarks_name_the_source_line(tmp_path: Path) -> None:
    """The unknown <widget> of the macro (line 18 of inc.xacro) is ignored, aloud, at its own line."""
    model = urdf_ext.load(_main(tmp_path, '  <xacro:odd n="a"/>\n  <joint name="j" type="fixed">'
                                          '<parent link="base"/><child link="a"/></joint>\n'))
    assert f"{tmp_path / 'inc.xacro'}:18: ignored unknown element <widget>" in model.warnings


def test_trusted_expansion_names_the_element_without_a_line(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    path = _main(tmp_path, '  <xacro:arm n="a"/>\n')
    line = _error(path, capsys, "--trust-xacro")
    assert f"{path}: <joint name=\"a_j\">: <parent link='nowhere'>" in line


def test_source_lines_number_elements_and_refuse_a_mismatch() -> None:
    root = etree.fromstring("<robot><link/><joint><parent/></joint></robot>")
    lines = SourceLines.attach(root, "m.xacro", ["/x/m.xacro"], ["0:1", "0:3", "", "0:9"])
    assert [e.sourceline for e in root.iter()] == [1, 2, 3, 4]
    assert lines.where(2) == ("/x/m.xacro", 3) and lines.where(3) == ("m.xacro", None)
    assert lines.remark("m.xacro:4: odd") == "/x/m.xacro:9: odd" and lines.remark("other: x") == "other: x"
    short = SourceLines.attach(root, "m.xacro", ["/x/m.xacro"], ["0:1"])  # not one origin per element
    assert short.lines == {}
