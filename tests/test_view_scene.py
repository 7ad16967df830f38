"""The 3D scene: what is drawn where, the same in any unit."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import mechscrew
import urdf_ext
from mechscrew.view.scene import MARGIN, bounds, clip, scene

from ._builders import four_bar
from .conftest import MODELS


def _drawn(model: urdf_ext.ClosedLoopModel) -> tuple[dict[str, np.ndarray], np.ndarray]:
    analysis = mechscrew.analyse(model)
    drawn = scene(model, np.asarray(model.q_ref), analysis.local)
    placements = {c["path"]: np.array(c["object"]["object"]["matrix"]).reshape(4, 4).T
                  for c in drawn.commands if c["type"] == "set_object"}
    (root,) = [np.array(c["matrix"]).reshape(4, 4).T for c in drawn.commands if c["type"] == "set_transform"]
    return placements, root


def test_layers_of_the_four_bar() -> None:
    """3 self-stresses (one force along z, two couples), 4 joints (one loop joint), 4 freedoms' axes."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    placements, _ = _drawn(model)
    paths = set(placements)
    assert {p for p in paths if p.startswith("/meshcat/joints/")} == {f"/meshcat/joints/{e}" for e in range(4)}
    assert {p for p in paths if p.startswith("/meshcat/axes/")} == {f"/meshcat/axes/{f}" for f in range(4)}
    stresses = {p.split("/")[3] for p in paths if p.startswith("/meshcat/redundancies/")}
    assert stresses == {"1", "2", "3"}
    kinds = [r.kind for r in mechscrew.analyse(model).local.redundancies]
    for k, kind in enumerate(kinds, start=1):  # a couple is drawn with two heads, a force with one
        assert (f"/meshcat/redundancies/{k}/head2" in paths) == (kind == "couple")
    force = kinds.index("force") + 1
    shaft = placements[f"/meshcat/redundancies/{force}/shaft"]
    assert np.allclose(np.abs(shaft[:3, 1]), [0.0, 0.0, 1.0])  # the out-of-plane force: along z


def test_idle_axes_lie_on_the_spinning_rods() -> None:
    """The Delta's 6 idle spins: each arrow lies along its rod's spin axis."""
    model = urdf_ext.load(MODELS / "delta.urdf")
    analysis = mechscrew.analyse(model)
    placements, _ = _drawn(model)
    for k, idle in enumerate(analysis.local.idle_freedoms, start=1):
        shaft = placements[f"/meshcat/idle/{k}/shaft"]
        assert abs(abs(float(shaft[:3, 1] @ np.asarray(idle.axis.direction))) - 1.0) < 1e-9
        offset = shaft[:3, 3] - np.asarray(idle.axis.point)
        assert np.linalg.norm(np.cross(offset, np.asarray(idle.axis.direction))) < 1e-9


def test_scene_is_the_same_in_millimetres(tmp_path: Path) -> None:
    """A four-bar in metres and the same in millimetres give the same scene once scaled."""
    metres = four_bar(tmp_path / "m.urdf", 1.0, 3.0, 2.5, 3.2, 0.7)
    millimetres = four_bar(tmp_path / "mm.urdf", 1000.0, 3000.0, 2500.0, 3200.0, 0.7)
    a, root_a = _drawn(metres)
    b, root_b = _drawn(millimetres)
    assert set(a) == set(b)
    for path in a:
        assert np.allclose((root_a @ a[path])[:3, 3], (root_b @ b[path])[:3, 3], atol=1e-9), path


def test_clip_keeps_the_part_inside_the_box() -> None:
    low, high = np.zeros(3), np.ones(3)
    start, end = clip(np.array([-1.0, 0.5, 0.5]), np.array([3.0, 0.5, 0.5]), low, high)
    assert np.allclose(start, [0.0, 0.5, 0.5]) and np.allclose(end, [1.0, 0.5, 0.5])
    assert clip(np.array([-1.0, 2.0, 0.5]), np.array([3.0, 2.0, 0.5]), low, high) is None  # passes above
    inside = (np.array([0.2, 0.2, 0.2]), np.array([0.8, 0.7, 0.6]))
    assert all(np.allclose(a, b) for a, b in zip(clip(*inside, low, high), inside, strict=True))


def _force_shafts(model: urdf_ext.ClosedLoopModel) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Each force line's two ends and its marked point, in the model's frame [m]."""
    analysis = mechscrew.analyse(model)
    drawn = scene(model, np.asarray(model.q_ref), analysis.local)
    objects = {c["path"]: c["object"] for c in drawn.commands if c["type"] == "set_object"}
    out = []
    for k, stress in enumerate(analysis.local.redundancies, start=1):
        if stress.kind == "couple":
            continue
        shaft = objects[f"/meshcat/redundancies/{k}/shaft"]
        frame = np.array(shaft["object"]["matrix"]).reshape(4, 4).T
        half = frame[:3, 1] * shaft["geometries"][0]["height"] / 2
        mark = np.array(objects[f"/meshcat/redundancies/{k}/through"]["object"]["matrix"]).reshape(4, 4).T[:3, 3]
        out.append((frame[:3, 3] - half, frame[:3, 3] + half, mark))
    return out


def test_force_lines_stay_within_the_bounds_and_pass_where_the_text_says() -> None:
    """Cassie's force lines end inside the joints' box grown by the margin; each passes through
    the point its text names, marked by a ball there."""
    from mechscrew.io.registry import load
    from mechscrew.kinematics import screws

    model = load("cassie")
    analysis = mechscrew.analyse(model)
    centres = np.asarray(screws(model, np.asarray(model.q_ref)[None], centres=True).centres[0])
    size = float(np.ptp(centres, axis=0).max())
    low, high = bounds(centres, size)
    assert np.allclose(low, centres.min(axis=0) - MARGIN * size)
    forces = [s for s in analysis.local.redundancies if s.kind != "couple"]
    shafts = _force_shafts(model)
    assert len(shafts) == len(forces) >= 2
    for (start, end, mark), stress in zip(shafts, forces, strict=True):
        for point in (start, end):
            assert np.all(point >= low - 1e-9) and np.all(point <= high + 1e-9)
        through = np.asarray(stress.axis.point)
        assert np.allclose(mark, through)
        line = (end - start) / np.linalg.norm(end - start)
        assert np.linalg.norm(np.cross(through - start, line)) < 1e-9 * size  # on the drawn line
