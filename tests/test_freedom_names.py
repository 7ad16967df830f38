"""Freedom names designate one thing: a generated name (``S2:rx`` of the ball loop ``S2``)
that is also a joint's name is refused at load, in one line."""

from __future__ import annotations

from pathlib import Path

import pytest

import urdf_ext
from mechscrew.cli.main import main
from urdf_ext.exceptions import DescriptionError

from .conftest import MODELS

RSSR = (MODELS / "rssr.urdf").read_text()


def test_a_joint_named_like_a_loops_freedom_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The report listed 'S2:rx' twice, and --actuated S2:rx picked one of the two without a word."""
    path = tmp_path / "clash.urdf"
    path.write_text(RSSR.replace('name="R2"', 'name="S2:rx"'))
    with pytest.raises(DescriptionError, match=r"<loop name=\"S2\">: its freedom 'S2:rx' has the name of the joint "
                                               r"'S2:rx'; rename the joint 'S2:rx'"):
        urdf_ext.load(path)
    for argv in (["check", str(path)], ["check", str(path), "--actuated", "S2:rx"]):
        assert main(argv) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.count("\n") == 1 and "clash.urdf:14:" in captured.err


def test_a_joint_named_like_a_floating_joints_freedom_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "float.urdf"
    path.write_text("""<robot name="f">
  <link name="world"/><link name="body"/><link name="arm"/>
  <joint name="free" type="floating"><parent link="world"/><child link="body"/></joint>
  <joint name="free:tx" type="revolute"><parent link="body"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""")
    with pytest.raises(DescriptionError, match=r"its freedom 'free:tx' has the name of the joint 'free:tx'"):
        urdf_ext.load(path)


def test_distinct_names_still_load() -> None:
    model = urdf_ext.load(MODELS / "rssr.urdf")
    names = [f for tj in model.tree_joints for f in tj.freedom_names] + [f for lp in model.loops
                                                                         for f in lp.freedom_names]
    assert "S2:rx" in names and len(names) == len(set(names))
