"""The sweep's plot: the driven coordinate's unit, legends, transitions labelled in full."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics, sweep
from mechscrew.report import sweep as sweep_report

from .conftest import MODELS


def _texts(svg: Path) -> str:
    return svg.read_text()


def test_plot_names_the_unit_and_each_transition_in_full(tmp_path: Path) -> None:
    """The parallelogram's two folds (at 2π/3 and 5π/3) are labelled with their kind, their
    motion and their position; the axis carries the crank's unit, rad; a slider's is m."""
    model = urdf_ext.load(MODELS / "parallelogram.urdf")
    result = sweep(model, {"O": np.linspace(0.0, 6.283, 121)})
    target = tmp_path / "fold.svg"
    with matplotlib.rc_context({"svg.fonttype": "none"}):  # text as text, to be read back
        sweep_report.plot(result, target, kinematics.coordinate_unit(model, "O"))
    text = _texts(target)
    assert "O [rad]" in text
    assert text.count("constraint singularity, instantaneous at") == 2
    assert "2.094" in text and "5.236" in text
    for name in ("F_N (net freedom)", "C_N (redundant constraints)", "tolerance"):
        assert name in text
    slider = urdf_ext.load(MODELS / "slider_crank_rrrp.urdf")
    prismatic = next(tj.name for tj in slider.tree_joints if tj.kind == "prismatic")
    assert kinematics.coordinate_unit(slider, prismatic) == "m"


def test_the_text_says_which_samples_are_open_as_given() -> None:
    """A four-bar's crank turned alone from the reference pose: the table gives sample 0's counts and calls
    samples 1-4 open as given (not 'closure fails'), and one sentence says how many are open, the largest
    residual (that of the last sample, turned furthest) and the fix; the CSV leaves their counts empty and
    keeps their residual."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    result = sweep(model, {"O": np.linspace(0.0, 1.0, 5)}, close=False)
    lines = sweep_report.to_text(result).splitlines()
    assert lines[0] == "four_bar: 5 samples along O (1 closed), 0 transitions"
    assert lines[4].split() == ["0", "1", "3", "0", "0", "yes"]
    assert lines[5].split() == ["1–4", "-", "-", "-", "-", "no", "(open", "as", "given)"]
    assert (f"4 of 5 samples are not closed: their loops are open as given (largest closure residual "
            f"{result.residual[4]:.3g}), so they have no counts; drop --no-close") in lines[7]
    assert lines[7].startswith("4 of 5") and result.residual[4] == np.max(result.residual)
    rows = [r.split(",") for r in sweep_report.to_csv(result).splitlines()[1:]]
    assert [r[1:6] for r in rows] == [["1", "1", "3", "0", "0"]] + [["0", "", "", "", ""]] * 4
    assert [float(r[7]) for r in rows[1:]] == pytest.approx(list(result.residual[1:]), rel=1e-2)


@pytest.mark.slow
def test_a_sweep_that_cannot_close_is_not_called_open() -> None:
    """four_bar's rocker D cannot turn round: closed by continuation, the samples out of reach are 'closure
    fails', have no residual, and no sentence calls them open."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    result = sweep(model, {"D": np.linspace(0.0, 6.28, 30)})
    assert (~result.closed).sum() == 18 and not result.open.any() and np.all(np.isnan(result.residual[~result.closed]))
    text = sweep_report.to_text(result)
    assert "no (closure fails)" in text and "open as given" not in text and sweep_report.open_note(result) == ""
