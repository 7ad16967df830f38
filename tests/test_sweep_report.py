"""The sweep's plot: the driven coordinate's unit, legends, transitions labelled in full."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

import urdf_ext
from mechscrew import kinematics, sweep, sweep_report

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
