"""Pictures and the summary of a workspace map: a strip, a heat map, slices."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.map.workspace import workspace_map
from mechscrew.report import map as workspace_map_report

MODELS = Path(__file__).resolve().parent.parent / "models"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def tsai() -> urdf_ext.ClosedLoopModel:
    return urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")


def test_slices_of_a_three_axis_map_and_the_summary(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path) -> None:
    """3 × 2 × 2 (leg 0 swung and extended, leg 1 extended): in the middle row the platform is in the
    base plane, and no configuration there is generic; everywhere else all are."""
    grid = {"UA0_r0": np.array([-0.25, 0.0, 0.25]), "P0": np.array([0.0, 0.1]), "P1": np.array([0.0, 0.05])}
    result = workspace_map(tsai, grid)
    height = np.array([kinematics.link_placements(tsai, q, ["platform"])["platform"][2, 3] for q in result.q])
    in_plane = (np.abs(height) < 1e-9).reshape(3, 2, 2)
    code = result.code.reshape(3, 2, 2)
    assert np.all(in_plane[1]) and not np.any(in_plane[[0, 2]])
    assert np.all(code[1] != 0) and np.all(code[[0, 2]] == 0)
    assert result.counts()["generic"] == 8
    workspace_map_report.plot(result, tmp_path / "slices.png")
    assert (tmp_path / "slices.png").read_bytes()[:8] == PNG
    text = workspace_map_report.to_text(result)
    assert "12 configurations over UA0_r0, P0, P1 (grid 3 x 2 x 2)" in text
    assert "net_freedom=3" in text and text.splitlines()[2].split() == ["generic", "8"]


def test_a_strip_for_one_axis_and_no_picture_of_scattered_samples(tsai: urdf_ext.ClosedLoopModel,
                                                                  tmp_path: Path) -> None:
    line = workspace_map(tsai, {"UA0_r0": np.array([-0.25, 0.0, 0.25])})
    assert line.code.tolist() == [0, 2, 0]
    workspace_map_report.plot(line, tmp_path / "strip.svg")
    assert b"<svg" in (tmp_path / "strip.svg").read_bytes()[:400]
    scattered = workspace_map(tsai, samples={"UA0_r0": np.array([0.1, 0.0, -0.1])})
    assert scattered.scattered and scattered.code.tolist() == [0, 2, 0]
    with pytest.raises(ValueError, match="scattered"):
        workspace_map_report.plot(scattered, tmp_path / "no.png")
    with pytest.raises(ValueError, match="png or .svg"):
        workspace_map_report.plot(line, tmp_path / "no.pdf")


def test_a_map_lying_in_a_singular_set_says_so(tsai: urdf_ext.ClosedLoopModel) -> None:
    """Samples mostly in the 3-UPU's base plane (constraint singular): that state is the most
    common, so the map calls it generic, and the text says the map lies in a singular set."""
    samples = {"UA0_r0": np.array([0.0, 0.0, 0.0, 0.2]), "P0": np.array([-0.1, 0.0, 0.1, 0.0])}
    mostly = workspace_map(tsai, samples=samples)
    assert mostly.generic["net_freedom"] == 4 and list(mostly.code) == [0, 0, 0, 2]
    assert "1 configuration has fewer freedoms than the generic counts" in workspace_map_report.to_text(mostly)
    wide = workspace_map(tsai, samples={"UA0_r0": np.array([0.0, 0.1, 0.2, 0.3]), "P0": np.zeros(4)})
    assert wide.generic["net_freedom"] == 3 and "fewer freedoms" not in workspace_map_report.to_text(wide)


def test_the_summary_says_how_many_configurations_are_open_as_given(tmp_path: Path) -> None:
    """A four-bar mapped as given over its crank: the summary lists the open class (7 of 9 cells) after the
    others and says in one note how many are open, the largest residual (at the ends, turned furthest) and
    the fix; the picture's legend names the class. Closed, the summary has neither."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    grid = {"O": np.linspace(-1.5, 1.5, 9)}
    given = workspace_map(model, grid, close=False)
    assert given.closed.tolist() == [False] * 4 + [True] + [False] * 4
    lines = workspace_map_report.to_text(given).splitlines()
    assert [line.split()[-1] for line in lines[2:9]] == ["1", "0", "0", "0", "0", "0", "8"]
    assert lines[8].split()[:3] == ["open", "as", "given"]
    worst = float(np.max(given.residual))
    assert worst == given.residual[0] == pytest.approx(given.residual[-1])
    assert lines[9] == (f"note: 8 of 9 configurations are not closed: their loops are open as given (largest "
                        f"closure residual {worst:.3g}), so they have no counts; drop --no-close to close each by "
                        "continuation first")
    assert len(lines) == 10
    import matplotlib

    with matplotlib.rc_context({"svg.fonttype": "none"}):
        workspace_map_report.plot(given, tmp_path / "open.svg")
        workspace_map_report.plot(workspace_map(model, grid), tmp_path / "closed.svg")
    assert "open as given (8)" in (tmp_path / "open.svg").read_text()
    assert "open as given" not in (tmp_path / "closed.svg").read_text()
    assert "open" not in workspace_map_report.to_text(workspace_map(model, grid))


def test_axes_carry_their_units(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path) -> None:
    """A heat map over a turn and a slide: each axis names its joint and unit (from the joint's type);
    without units given, the axis says it is one or the other."""
    import matplotlib

    grid = {"UA0_r0": np.array([-0.25, 0.0, 0.25]), "P0": np.array([0.0, 0.1])}
    result = workspace_map(tsai, grid)
    units = {name: kinematics.coordinate_unit(tsai, name) for name in result.driven}
    assert units == {"UA0_r0": "rad", "P0": "m"}
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        workspace_map_report.plot(result, tmp_path / "map.svg", units)
        workspace_map_report.plot(result, tmp_path / "bare.svg")
    text = (tmp_path / "map.svg").read_text()
    assert "UA0_r0 [rad]" in text and "P0 [m]" in text
    assert "P0 [rad or m]" in (tmp_path / "bare.svg").read_text()
