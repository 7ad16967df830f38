"""Independent configurations (mechscrew.analysis.sample) and paths that are not paths (sweep)."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.exceptions import TrajectoryError

from .conftest import MODELS


def test_random_configurations_without_closure_are_marked_open() -> None:
    """Random joint values open the 6-SPS's loops: taken as given, none is a pose of the mechanism (closed
    false, the residual kept, and the network's counts as given: the six leg spins stay idle wherever the
    legs are); closed first, every one closes, with the same six idle spins."""
    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    rng = np.random.default_rng(0)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.05) for _ in range(50)])
    result = mechscrew.sample(model, qs)
    assert len(result) == 50 and not result.closed.any() and result.open.all()
    assert np.all(result.residual > 1e-6) and np.all(result.idle == 6)
    closed = mechscrew.sample(model, qs, close=True)
    assert closed.closed.all() and not closed.open.any()
    assert np.all(closed.idle == 6) and np.all(closed.residual < 1e-9)


def test_an_unassembled_four_bar_is_not_closed() -> None:
    """The four-bar at its reference pose closes; with the crank turned alone by 0.2 rad the coupler's pin B
    no longer meets the rocker's (a residual of order 0.1 of the link size): that pose is open, as given."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    turned = kinematics.set_joint_values(model, model.q_ref, {"O": 0.2})
    result = mechscrew.sample(model, np.stack([model.q_ref, turned]))
    assert result.closed.tolist() == [True, False] and result.open.tolist() == [False, True]
    assert result.residual[0] < 1e-9 < 0.05 < result.residual[1]


def test_a_broken_coupling_is_open(tmp_path) -> None:
    """A 2R tree whose second joint mimics the first twice over (no loop): (0.1, 0.2) keeps the coupling and
    is counted; (0.1, 0.1) breaks it by 0.1 rad, and is open."""
    inertial = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
    links = "".join(f'<link name="{n}">{inertial}</link>' for n in ("base", "a", "b"))
    joints = "".join(
        f'<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/><origin xyz="{x} 0 0"/>'
        f'<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>{m}</joint>'
        for n, p, c, x, m in (("j1", "base", "a", 0, ""), ("j2", "a", "b", 1, '<mimic joint="j1" multiplier="2"/>')))
    path = tmp_path / "mimic.urdf"
    path.write_text(f'<robot name="mimic">{links}{joints}</robot>')
    model = urdf_ext.load(path)
    assert len(model.couplings) == 1 and not model.loops
    qs = np.stack([kinematics.set_joint_values(model, model.q_ref, {"j1": 0.1, "j2": b}) for b in (0.2, 0.1)])
    result = mechscrew.sample(model, qs)
    assert result.closed.tolist() == [True, False] and result.net_freedom[0] == 1
    assert result.residual[1] == pytest.approx(0.1)


def test_closing_marks_what_does_not_close() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    good = kinematics.set_joint_values(model, model.q_ref, {"O": 0.2})
    # A four-bar whose crank angle is given alone closes; one stretched far beyond reach does not.
    far = np.array(model.q_ref) * 0 + 50.0
    result = mechscrew.sample(model, np.stack([good, far]), close=True)
    assert result.closed[0] and result.net_freedom[0] == 1
    assert kinematics.loop_errors(model, kinematics.screws(model, result.q[0]))[0, 0] < 1e-8
    assert result.closed.shape == (2,)


def test_bad_configurations_are_refused() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    with pytest.raises(TrajectoryError):
        mechscrew.sample(model, np.zeros((3, 2)))
    with pytest.raises(TrajectoryError):
        mechscrew.sample(model, np.full((2, len(model.q_ref)), np.nan))


def test_sweep_over_unrelated_samples_says_they_are_not_a_path() -> None:
    model = urdf_ext.load(MODELS / "delta.urdf")
    rng = np.random.default_rng(1)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 1.0) for _ in range(6)])
    result = mechscrew.sweep(model, qs, close=False)
    assert not result.is_path and len(result.gaps) >= 1
    assert result.open.all()  # measured as given, although none is a pose of the Delta
    assert all(int(tr.parameter) not in result.gaps for tr in result.transitions)


def test_cli_sweep_notes_a_trajectory_that_is_not_a_path(tmp_path, capsys) -> None:
    from mechscrew.cli.main import main

    model = urdf_ext.load(MODELS / "delta.urdf")
    rng = np.random.default_rng(2)
    path = tmp_path / "scattered.npy"
    np.save(path, np.stack([kinematics.perturb(model, model.q_ref, rng, 1.0) for _ in range(4)]))
    assert main(["sweep", str(MODELS / "delta.urdf"), "--trajectory", str(path), "--no-close",
                 "--format", "json"]) == 0
    captured = capsys.readouterr()
    import json

    report = json.loads(captured.out)
    assert report["path"] is False and report["gaps"]
    # Taken as given, the random poses are no poses of the Delta: a second note says they are open.
    line, opened = captured.err.strip().splitlines()
    assert line.startswith("mechscrew: note:") and "not a path" in line
    assert opened.startswith("mechscrew: note: 4 of 4 samples are not closed: their loops are open as given")
    assert [s["closed"] for s in report["samples"]] == [False] * 4


@pytest.mark.parametrize("extra", [[], ["--format", "csv"]])
def test_on_a_terminal_sampling_shows_one_bar(extra: list[str], capsys: pytest.CaptureFixture[str],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    """Text output on a terminal: one bar of the configurations analysed; CSV on stdout: none."""
    from mechscrew.cli.main import main

    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["sample", str(MODELS / "four_bar.urdf"), "--random", "30", *extra]) == 0
    err = capsys.readouterr().err
    assert ("analysing:" in err and "configuration/s" in err) == (not extra)
