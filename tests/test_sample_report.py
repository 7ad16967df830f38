"""`mechscrew sample`: random or given configurations, reported by state of constraint."""

from __future__ import annotations

import json

import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.cli.main import main

from .conftest import MODELS


def test_random_sample_of_the_6sps_is_one_state(capsys) -> None:
    assert main(["sample", str(MODELS / "gough_stewart_6sps.urdf"), "--random", "30", "--close",
                 "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["schema"] == "mechscrew.sample/1" and report["configurations"] == 30
    assert report["states"] == [{"net_freedom": 12, "redundant_constraints": 0, "idle": 6, "mobility": 6,
                                 "count": 30}]


def test_given_configurations_split_into_states(tmp_path, capsys) -> None:
    """The planar four-bar, closed: generic poses have F_N 1; the flat (collinear) pose of the
    parallelogram-like fold is not reached here, so every closed pose is one state."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    qs = np.stack([kinematics.set_joint_values(model, model.q_ref, {"O": a}) for a in (0.1, 0.4, 0.8)])
    path = tmp_path / "poses.npy"
    np.save(path, qs)
    assert main(["sample", str(MODELS / "four_bar.urdf"), "--configurations", str(path), "--close",
                 "--format", "csv"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()
    assert rows[0].startswith("closed,net_freedom") and len(rows) == 4
    assert all(r.split(",")[:5] == ["1", "1", "3", "0", "1"] for r in rows[1:])


def test_bad_counts_are_one_line(capsys) -> None:
    assert main(["sample", str(MODELS / "four_bar.urdf"), "--random", "0"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("mechscrew: error: --random 0")


def test_unclosed_configurations_are_null_and_empty(tmp_path) -> None:
    """A four-bar whose coupler is 10 m too short for its rocker closes nowhere: every count null, every cell empty."""
    import numpy as np

    from mechscrew import load, sample
    from mechscrew.report import sample as sample_report

    text = (MODELS / "four_bar.urdf").read_text().replace(
        '<successor link="rocker"><origin xyz="0.38167563200882704', '<successor link="rocker"><origin xyz="10.38')
    path = tmp_path / "four_bar_apart.urdf"
    path.write_text(text)
    model = load(path)
    result = sample(model, np.stack([model.q_ref] * 3), close=True)
    rows = sample_report.to_dict(result)["samples"]
    assert [r["closed"] for r in rows] == [False] * 3
    assert all(r[k] is None for r in rows for k in ("net_freedom", "redundant_constraints", "idle", "mobility"))
    csv_rows = [line.split(",") for line in sample_report.to_csv(result).splitlines()[1:]]
    assert [cells[:7] for cells in csv_rows] == [["0", "", "", "", "", "", ""]] * 3


def test_open_poses_are_marked_and_said(tmp_path, capsys) -> None:
    """Without --close, a four-bar's crank turned alone leaves pin B apart: closed 0 with its residual in the
    CSV and the JSON (valid against mechscrew.sample/1), and the text says how many are open and how far."""
    from mechscrew.report import schemas

    model = urdf_ext.load(MODELS / "four_bar.urdf")
    qs = np.stack([model.q_ref] + [kinematics.set_joint_values(model, model.q_ref, {"O": a}) for a in (0.1, 0.4)])
    path = tmp_path / "poses.npy"
    np.save(path, qs)
    expected = [float(kinematics.loop_errors(model, kinematics.screws(model, q)).max()) for q in qs]
    assert expected[0] < 1e-12 and expected[1] > 0.01 and expected[2] > expected[1]

    assert main(["sample", str(MODELS / "four_bar.urdf"), "--configurations", str(path), "--format", "csv"]) == 0
    captured = capsys.readouterr()
    rows = [line.split(",") for line in captured.out.strip().splitlines()[1:]]
    assert [r[:5] for r in rows] == [["1", "1", "3", "0", "1"], ["0", "", "", "", ""], ["0", "", "", "", ""]]
    assert [float(r[6]) for r in rows[1:]] == pytest.approx(expected[1:])
    (note,) = captured.err.strip().splitlines()
    assert note.startswith("mechscrew: note: 2 of 3 configurations are not closed")

    assert main(["sample", str(MODELS / "four_bar.urdf"), "--configurations", str(path), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    schemas.validate(report)
    assert report["closed"] == 1 and [r["closed"] for r in report["samples"]] == [True, False, False]
    assert [r["rank_margin"] is None for r in report["samples"]] == [False, True, True]
    assert [r["closure_residual"] for r in report["samples"][1:]] == pytest.approx(expected[1:])
    assert report["states"] == [{"net_freedom": 1, "redundant_constraints": 3, "idle": 0, "mobility": 1, "count": 1}]

    assert main(["sample", str(MODELS / "four_bar.urdf"), "--configurations", str(path)]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("four_bar: 3 configurations, 1 closed")
    assert (f"2 of 3 configurations are not closed: their loops are open as given (largest closure residual "
            f"{expected[2]:.3g})") in captured.out and "--close" in captured.out
    assert captured.err == ""


def test_the_open_note_says_the_fix_in_the_library_s_terms_and_the_cli_s() -> None:
    """Configurations open as given: the library's note names ``close=True``, the command line's (given its
    wording) names ``--close``; the rest of the line is the same."""
    from mechscrew.analysis.sample import sample
    from mechscrew.cli.hints import FIXES
    from mechscrew.report import sample as sample_report

    model = urdf_ext.load(MODELS / "four_bar.urdf")
    q = kinematics.set_joint_values(model, model.q_ref, {"O": 0.7})  # the crank alone: the loop is open
    result = sample(model, np.stack([model.q_ref, q]), close=False)
    library, cli = sample_report.open_note(result), sample_report.open_note(result, FIXES)
    assert library.startswith("1 of 2 configurations") and "--" not in library
    assert library.endswith("; sample them with close=True to close each from itself first")
    assert cli == library.replace("sample them with close=True", "give --close")
    assert "give --close to close each" in sample_report.to_text(result, FIXES)
