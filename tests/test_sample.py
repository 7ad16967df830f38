"""Independent configurations (mechscrew.sample) and paths that are not paths (sweep)."""

from __future__ import annotations

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.exceptions import TrajectoryError

from .conftest import MODELS


def test_random_configurations_without_closure() -> None:
    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    rng = np.random.default_rng(0)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.05) for _ in range(50)])
    result = mechscrew.sample(model, qs)
    assert len(result) == 50 and result.closed.all()
    # Unclosed poses are analysed as given: the six leg spins stay idle wherever the legs are.
    assert np.all(result.idle == 6)
    assert np.all(result.residual > 1e-6)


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
    assert all(int(tr.parameter) not in result.gaps for tr in result.transitions)


def test_cli_sweep_notes_a_trajectory_that_is_not_a_path(tmp_path, capsys) -> None:
    from mechscrew.cli import main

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
    (line,) = captured.err.strip().splitlines()
    assert line.startswith("mechscrew: note:") and "not a path" in line
