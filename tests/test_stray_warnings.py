"""Inputs that printed a library's warning on stderr before (or instead of) mechscrew's own line."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

import urdf_ext
from mechscrew.cli import main
from urdf_ext.exceptions import DescriptionError

_URDF_WITH_GAZEBO_LOOP = """<robot name="q">
 <link name="base"/><link name="a"/>
 <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
   <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
 <gazebo><joint name="g" type="revolute"><parent>a</parent><child>base</child>
   <pose rotation_format="quat_xyzw">0 0 0 {quat}</pose><axis><xyz>0 0 1</xyz></axis></joint></gazebo>
</robot>
"""


def test_a_zero_quaternion_is_refused_by_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Normalised, it was NaN: numpy's RuntimeWarning, then an error about 'nan' values."""
    path = tmp_path / "q.urdf"
    path.write_text(_URDF_WITH_GAZEBO_LOOP.format(quat="0 0 0 0"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(DescriptionError, match=r"q.urdf:6: <pose>: rotation_format=\"quat_xyzw\" quaternion "
                                                   r"0 0 0 0 is zero.*give a unit quaternion"):
            urdf_ext.load(path)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nan" not in err and "RuntimeWarning" not in err
    path.write_text(_URDF_WITH_GAZEBO_LOOP.format(quat="0 0 0 2"))  # any length but zero: normalised
    urdf_ext.load(path)
