"""The library's errors name no flag; the command line words them with its flags (mechscrew.cli.hints)."""

from __future__ import annotations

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
