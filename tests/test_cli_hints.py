"""The library's errors name no flag; the command line words them with its flags (mechscrew.cli.hints)."""

from __future__ import annotations

from pathlib import Path

import pytest

from mechscrew.ci.request import ClosureOutsideLimitsError, OutsideLimit
from mechscrew.cli.hints import message
from mechscrew.cli.main import main
from mechscrew.exceptions import ClosureError, ConfigurationError, PlanarityError

from .conftest import MODELS


def test_a_closure_error_gets_the_flag_that_fixes_it() -> None:
    at_reference = ClosureError("model:x", "B", 0.5, "fix the file's reference pose, or solve closure from it",
                                ClosureError.AT_REFERENCE)
    assert "--" not in str(at_reference)
    assert message(at_reference) == ("model:x: loop 'B' does not close (residual 0.5); fix the file's reference "
                                     "pose, or pass --close to solve closure from it")
    solve = ClosureError("model:x", "B", 0.25, "check the loop's frames and axes, or start from another "
                         "configuration", ClosureError.SOLVE)
    assert "--" not in str(solve) and message(solve).endswith("start from another configuration with --q")
    plain = ClosureError("model:x", "B", 0.25, "something else")
    assert message(plain) == str(plain)


def test_the_limits_note_and_planarity() -> None:
    error = ClosureError("m", "B", 0.5, "start elsewhere", ClosureError.SOLVE)
    outside = ClosureOutsideLimitsError(error, OutsideLimit("D", 20.0, -10.0, 10.0))
    assert str(outside).endswith("(note: D=20 is outside the joint's limits [-10, 10] [rad or m] in the file)")
    assert message(outside) == (f"{message(error)} (note: --q D=20 is outside the joint's limits [-10, 10] "
                                "[rad or m] in the file)")
    planar = PlanarityError("m", "J", "moves out of the plane")
    assert str(planar) == "m: joint 'J' moves out of the plane; analyse it at λ = 6"
    assert message(planar) == "m: joint 'J' moves out of the plane; analyse it with --lambda 6"


def test_a_configuration_error_names_its_option_once() -> None:
    joint = ConfigurationError("model:four_bar", "X", "is not a joint", "name one")
    assert str(joint) == "model:four_bar: q X: is not a joint; name one"
    assert message(joint) == "model:four_bar: --q X: is not a joint; name one"
    actuated = ConfigurationError("m", "elbow", "is not a joint", "name one", option="actuated")
    assert str(actuated) == "m: actuated elbow: is not a joint; name one"
    assert message(actuated) == "m: --actuated elbow: is not a joint; name one"
    workers = ConfigurationError("model:four_bar", "--workers", "needs dask.distributed", "install it",
                                 option="--workers")
    assert message(workers) == str(workers) == "model:four_bar: --workers: needs dask.distributed; install it"


@pytest.mark.parametrize(("argv", "line"), [
    (["check", str(MODELS / "four_bar.urdf"), "--q", "X=0.1"], ": --q X: is not a joint of the tree"),
    (["check", str(MODELS / "four_bar.urdf"), "--q", "D=20"], "with --q (note: --q D=20 is outside"),
    (["check", str(MODELS / "rssr.urdf"), "--lambda", "3"], "; analyse it with --lambda 6"),
    (["check", str(MODELS / "four_bar.urdf"), "--actuated", "O,elbow"], ": --actuated elbow: is not a joint"),
])
def test_the_printed_line_has_the_flags(argv: list[str], line: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and line in err


def test_library_errors_name_no_flag_and_the_command_line_adds_them(tmp_path: Path) -> None:
    """The writes, a sweep's drive, a map's grid and the file readers say what to do in the library's
    terms; the command line's line names the flag (and the rest of the line is the library's)."""
    import urdf_ext
    from mechscrew.analysis.map.grid import parse_grid
    from mechscrew.exceptions import OutputError, TrajectoryError
    from mechscrew.io.output import plan

    (tmp_path / "a.txt").write_text("x")
    with pytest.raises(OutputError) as exists:
        plan(tmp_path, ["a.txt"])
    assert "--" not in str(exists.value) and str(exists.value).endswith("pass force=True to overwrite, or write "
                                                                       "into another folder")
    assert message(exists.value) == f"{tmp_path / 'a.txt'}: exists; pass --force to overwrite, or write into " \
                                    "another folder"
    with pytest.raises(TrajectoryError) as grid:
        parse_grid("O=0:1")
    assert "--" not in str(grid.value)
    assert message(grid.value) == "grid: 'O=0:1' is not NAME=START:STOP:COUNT; give e.g. --grid O=0:3.14:50,D=-1:1:20"
    urdf = tmp_path / "one.urdf"
    urdf.write_text('<robot name="r"><link name="a"/></robot>')
    with pytest.raises(urdf_ext.DescriptionError) as chosen:
        urdf_ext.load(urdf, model="arm")
    assert "--" not in str(chosen.value) and chosen.value.hint == "model.not_sdf" and chosen.value.value == "arm"
    assert message(chosen.value) == (f"{urdf}: <robot>: --model arm chooses a model, but the file is not SDFormat; "
                                     "choose a model only in an SDFormat world")
