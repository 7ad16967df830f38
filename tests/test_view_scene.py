"""The 3D scene: what is drawn where, the same in any unit."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import mechscrew
import urdf_ext
from mechscrew.view.scene import scene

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
