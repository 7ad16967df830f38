"""Inputs that printed a library's warning on stderr before (or instead of) mechscrew's own line."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

import urdf_ext
from mechscrew.cli.main import main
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


def test_a_numerical_warning_is_one_line_of_mechscrews(monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """numpy's RuntimeWarning printed its file, its source line and the message around the result;
    now it is one 'mechscrew: warning:' line before the result, and none with an error line."""
    import numpy as np

    from mechscrew.cli import check as check_command

    from .conftest import MODELS

    real = check_command.main

    def noisy(args: object) -> int:
        with warnings.catch_warnings():
            warnings.simplefilter("always")
            np.log(np.zeros(1))  # divide by zero encountered in log
        return real(args)  # type: ignore[arg-type]

    monkeypatch.setattr(check_command, "main", noisy)  # what the command line runs for check
    assert main(["check", str(MODELS / "four_bar.urdf")]) == 0
    captured = capsys.readouterr()
    (line,) = captured.err.splitlines()
    assert line.startswith("mechscrew: warning: a numerical step gave 'divide by zero encountered in log'")
    assert "please report the input" in line and "np.log" not in captured.err
    assert captured.out.startswith("four_bar:")
    assert main(["check", str(MODELS / "missing.urdf")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("mechscrew: error:")


def test_ball_centres_stay_finite_without_a_warning_for_a_degenerate_axis() -> None:
    """idle's ball centres divided by an axis' squared length unguarded: a zero axis warned
    'invalid value encountered in divide' on stderr. The centre is then marked invalid."""
    import numpy as np

    from mechscrew.davies.common_motion import ball_centres

    twists = np.zeros((1, 6, 3))
    twists[0, 0, 0] = 1.0  # one rotation about x through the origin; the other two axes are zero
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        centres, valid = ball_centres(twists, np.array([[0, 1, 2]]))
    assert np.all(np.isfinite(centres)) and not valid.any()
