"""The sweep command: JSON, CSV and plots, trajectory files, and bad trajectories or drives."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from mechscrew.cli.main import main
from urdf_ext.writer import to_urdfplus

from ._builders import _generate
from .conftest import MODELS

LOCATION = 1e-6  # [rad]: transitions are located to 1e-7 in the driven coordinate


def test_cli_sweep_json_csv_and_plot(tmp_path: Path, capsys) -> None:
    plot = tmp_path / "fold.png"
    args = ["sweep", str(MODELS / "parallelogram.urdf"), "--drive", "O=0:6.283:120"]
    assert main([*args, "--format", "json", "--plot", str(plot)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["schema"] == "mechscrew.sweep/1" and len(data["samples"]) == 120
    assert {tr["kind"] for tr in data["transitions"]} == {"constraint singularity"}
    assert all(set(tr["at"]) == {"O"} and tr["finite"] is False for tr in data["transitions"])
    assert plot.stat().st_size > 10_000
    assert main([*args, "--format", "csv"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()
    assert rows[0].startswith("O,closed,net_freedom") and len(rows) == 121


def test_cli_trajectory_file(tmp_path: Path, capsys) -> None:
    trajectory = tmp_path / "traj.csv"
    trajectory.write_text("O\n" + "\n".join(f"{v:.6f}" for v in np.linspace(1.9, 2.3, 41)) + "\n")
    assert main(["sweep", str(MODELS / "parallelogram.urdf"), "--trajectory", str(trajectory)]) == 0
    assert "constraint singularity at O=2.0944" in capsys.readouterr().out


BAD_TRAJECTORIES = {
    "unknown_joint": ("elbow\n0.1\n0.2\n", "elbow"),
    "column_count": ("O,D\n0.1,0.2\n0.3\n", "3: has 1 cells for 2 columns"),
    "not_a_number": ("O\n0.1\nabc\n", "3: cell 'abc'"),
    "too_short": ("O\n0.1\n", "fewer than two samples"),
    "loop_joint": ("B\n0.1\n0.2\n", "'B' is not a joint"),
}


@pytest.mark.parametrize("case", sorted(BAD_TRAJECTORIES))
def test_bad_trajectory(case: str, tmp_path: Path, capsys) -> None:
    text, needle = BAD_TRAJECTORIES[case]
    trajectory = tmp_path / "traj.csv"
    trajectory.write_text(text)
    plot = tmp_path / "out.png"
    code = main(["sweep", str(MODELS / "four_bar.urdf"), "--trajectory", str(trajectory), "--plot", str(plot)])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == "" and not plot.exists()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and str(trajectory) in lines[0] and needle in lines[0], captured.err


@pytest.mark.parametrize(("drive", "needle"), [
    (["O=0:1:1"], "COUNT must be at least 2"),
    (["O=0:1"], "JOINT=START:STOP:COUNT"),
    (["O=0:x:5"], "numbers"),
    (["O=0:1:5", "D=0:1:6"], "same COUNT"),
    (["B=0:1:5"], "--drive B"),
])
def test_bad_drive(drive: list[str], needle: str, tmp_path: Path, capsys) -> None:
    plot = tmp_path / "out.svg"
    args = ["sweep", str(MODELS / "four_bar.urdf"), "--plot", str(plot)]
    for item in drive:
        args += ["--drive", item]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and not plot.exists()
    assert captured.err.count("\n") == 1 and needle in captured.err, captured.err


def test_bad_plot_suffix(capsys) -> None:
    assert main(["sweep", str(MODELS / "four_bar.urdf"), "--drive", "O=0:1:5", "--plot", "out.pdf"]) == 2
    assert ".png or .svg" in capsys.readouterr().err


@pytest.mark.slow
def test_unclosed_samples_are_null_in_json_and_empty_in_csv(capsys) -> None:
    """four_bar's rocker D cannot turn round: of 30 samples over a turn, 18 do not close (never -1)."""
    from mechscrew import load, sweep
    from mechscrew.report import sweep as sweep_report

    result = sweep(load("four_bar"), {"D": np.linspace(0.0, 6.28, 30)})
    data = sweep_report.to_dict(result)
    unclosed = [s for s in data["samples"] if not s["closed"]]
    assert len(unclosed) == 18
    assert all(s[k] is None for s in unclosed for k in ("net_freedom", "redundant_constraints", "idle",
                                                       "locked_remaining", "rank_margin", "closure_residual"))
    assert all(s["net_freedom"] == 1 and s["redundant_constraints"] == 3 for s in data["samples"] if s["closed"])
    lost = [t for t in data["transitions"] if t["kind"] == "closure lost"]
    assert all(v is None or v >= 0 for t in data["transitions"] for side in ("before", "after", "singular")
               for v in t[side].values())
    assert lost or any(t["limit"] for t in data["transitions"])
    rows = sweep_report.to_csv(result).splitlines()[1:]
    open_rows = [r.split(",") for r in rows if r.split(",")[1] == "0"]
    assert len(open_rows) == 18 and all(cells[2:8] == [""] * 6 for cells in open_rows)
    assert not re.search(r"(^|,)-1(,|$)", sweep_report.to_csv(result), re.M)


def test_drive_and_q_on_a_continuous_joint_inside_a_folded_ball(tmp_path: Path, capsys) -> None:
    """The RSSP's tree ball S1 written as three ``continuous`` joints (two coordinates each:
    cos, sin) or ``revolute`` ones (one each): ``--q S1_ry=0.2`` and ``--drive S1_rx`` set the
    same pose, so the closed configuration, the idle axis and every sample's counts and rank
    margin agree (a value written into the wrong coordinate would move another joint)."""
    spec = {s.name: s for s in _generate.all_specs()}["rssp"]
    checks, sweeps = [], []
    for continuous in (False, True):
        path = tmp_path / f"rssp_{continuous}.urdf"
        path.write_text(to_urdfplus(spec, continuous=continuous))
        assert main(["check", str(path), "--q", "S1_ry=0.2", "--format", "json"]) == 0
        checks.append(json.loads(capsys.readouterr().out))
        assert main(["sweep", str(path), "--drive", "S1_rx=0:0.3:4", "--format", "json"]) == 0
        sweeps.append(json.loads(capsys.readouterr().out)["samples"])
    revolute, continuous_ = checks
    assert revolute["configuration"]["S1_ry"] == continuous_["configuration"]["S1_ry"] == pytest.approx(0.2)
    assert abs(revolute["configuration"]["S1_rx"]) > 0.1  # the closure moved the ball's other joints
    for joint, value in revolute["configuration"].items():
        assert continuous_["configuration"][joint] == pytest.approx(value, abs=1e-9)
    assert (revolute["mobility"], revolute["idle"]) == (continuous_["mobility"], continuous_["idle"]) == (1, 1)
    (spin_r,), (spin_c,) = revolute["idle_freedoms"], continuous_["idle_freedoms"]
    assert np.allclose(spin_r["axis"]["direction"], spin_c["axis"]["direction"], atol=1e-9)
    assert [s["at"]["S1_rx"] for s in sweeps[1]] == pytest.approx([0.0, 0.1, 0.2, 0.3])
    for a, b in zip(*sweeps, strict=True):
        assert a["closed"] and b["closed"]
        assert (a["net_freedom"], a["idle"]) == (b["net_freedom"], b["idle"]) == (2, 1)
        assert a["rank_margin"] == pytest.approx(b["rank_margin"], rel=1e-9)


def _four_bar_gap(model, turns: np.ndarray) -> np.ndarray:
    """The four-bar's crank O turned alone by ``turns`` [rad] from the reference pose: the coupler turns
    with it about O, so its pin B (at |OB| from O) leaves the rocker's by the chord 2 |OB| sin(turn / 2);
    the loop residual is that gap over the model's characteristic length [-]."""
    from mechscrew import kinematics

    b = np.array([0.75 + 3.631675632008827, 1.299038105676658 + 1.6765834616485056])  # A + B in the coupler
    return 2.0 * np.linalg.norm(b) * np.abs(np.sin(turns / 2.0)) / kinematics.characteristic_length(model)


def test_a_four_bar_swept_as_given_far_from_assembly_is_open(capsys) -> None:
    """Without closure the crank turned alone from 0.5 to 1.5 rad leaves pin B apart at every sample: none
    is closed, each keeps its residual (the closed form of the gap), none has counts or a transition; closed
    by continuation, every sample closes and has the four-bar's counts."""
    from mechscrew import load, sweep
    from mechscrew.report import schemas
    from mechscrew.report import sweep as sweep_report

    model = load("four_bar")
    turns = np.linspace(0.5, 1.5, 5)
    result = sweep(model, {"O": turns}, close=False)
    assert not result.closed.any() and result.open.all() and result.transitions == ()
    assert result.residual == pytest.approx(_four_bar_gap(model, turns), rel=1e-9)
    assert np.all(result.net_freedom == -1) and np.all(np.isnan(result.margin)) and not result.singular.any()
    closed = sweep(model, {"O": turns})
    assert closed.closed.all() and not closed.open.any() and np.all(closed.residual < 1e-9)
    assert np.all(closed.net_freedom == 1) and np.all(closed.redundant_constraints == 3)

    assert main(["sweep", str(MODELS / "four_bar.urdf"), "--drive", "O=0.5:1.5:5", "--no-close",
                 "--format", "json"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    schemas.validate(data)
    assert [s["closed"] for s in data["samples"]] == [False] * 5
    assert all(s[k] is None for s in data["samples"] for k in ("net_freedom", "redundant_constraints", "idle",
                                                               "locked_remaining", "rank_margin"))
    assert [s["closure_residual"] for s in data["samples"]] == pytest.approx(list(result.residual), rel=1e-12)
    (note,) = captured.err.strip().splitlines()
    assert note == f"mechscrew: note: {sweep_report.open_note(result)}"
    assert note.startswith(f"mechscrew: note: 5 of 5 samples are not closed: their loops are open as given "
                           f"(largest closure residual {result.residual[-1]:.3g})") and "--no-close" in note


def test_a_four_bar_swept_as_given_from_its_reference_pose_closes_only_there() -> None:
    """From the reference pose (crank 0) the first sample is the assembled four-bar (F_N 1, C_N 3); the
    others are open. Between a closed and an open sample no end of range is searched: an open sample
    is no pose of the mechanism, so no transition at all."""
    from mechscrew import load, sweep

    model = load("four_bar")
    turns = np.linspace(0.0, 1.0, 5)
    result = sweep(model, {"O": turns}, close=False)
    assert result.closed.tolist() == [True, False, False, False, False]
    assert result.open.tolist() == [False, True, True, True, True]
    assert (result.net_freedom[0], result.redundant_constraints[0], result.idle[0]) == (1, 3, 0)
    assert np.all(result.net_freedom[1:] == -1) and result.transitions == ()
    assert result.residual[0] < 1e-12 and result.residual[1:] == pytest.approx(_four_bar_gap(model, turns[1:]))


def test_a_broken_coupling_is_open_along_a_sweep(tmp_path: Path) -> None:
    """A 2R tree whose j2 mimics j1 twice over: j1 driven alone as given breaks the coupling by 2 |j1| rad
    (the residual), closed only at 0; closed by continuation, j2 follows and every sample is counted."""
    from mechscrew import sweep

    from ._builders import mimic_pair

    model = mimic_pair(tmp_path / "mimic.urdf")
    values = np.linspace(-0.2, 0.2, 5)
    result = sweep(model, {"j1": values}, close=False)
    assert result.closed.tolist() == [False, False, True, False, False] and result.open.sum() == 4
    assert result.residual == pytest.approx(2.0 * np.abs(values), abs=1e-15)
    closed = sweep(model, {"j1": values})
    assert closed.closed.all() and np.all(closed.net_freedom == 1)


@pytest.mark.parametrize("build", ["tip", "tree"])
def test_assembled_sweeps_as_given_are_unchanged(build: str, tmp_path: Path) -> None:
    """Where the poses close as given (a joint outside the four-bar's loop driven, an open tree), a sweep
    without closure reports exactly what one with closure does: the same JSON, CSV and text, no sample
    open and no note."""
    from mechscrew import sweep
    from mechscrew.report import sweep as sweep_report

    from ._builders import four_bar_with_tip, mimic_pair

    model = four_bar_with_tip(tmp_path / "tip.urdf") if build == "tip" else mimic_pair(tmp_path / "t.urdf", None)
    drive = {"T" if build == "tip" else "j1": np.linspace(-1.0, 1.0, 9)}
    given, closed = sweep(model, drive, close=False), sweep(model, drive)
    assert given.closed.all() and not given.open.any() and np.all(given.residual < 1e-12)
    assert np.all(given.net_freedom == 2)  # the four-bar's 1 and the tip's turn; the tree's two joints
    assert sweep_report.open_note(given) == ""
    for write in (sweep_report.to_json, sweep_report.to_csv, sweep_report.to_text):
        assert write(given) == write(closed)


@pytest.mark.parametrize("extra", [[], ["--format", "json"]])
def test_on_a_terminal_each_phase_of_a_sweep_shows_a_bar(extra: list[str], capsys: pytest.CaptureFixture[str],
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """Text output on a terminal: one bar a phase (closing, analysing, transitions, stretches) on stderr;
    JSON on stdout: none."""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["sweep", str(MODELS / "four_bar.urdf"), "--drive", "O=0:1:20", *extra]) == 0
    err = capsys.readouterr().err
    for phase in ("closing", "analysing", "transitions", "stretches"):
        assert (f"{phase}:" in err) == (not extra), phase
    if not extra:
        assert "pose/s" in err
