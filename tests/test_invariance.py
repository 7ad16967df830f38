"""Answers do not depend on units, world frame, names, element order or the tree's root."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mechscrew
import urdf_ext
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
import _generate  # noqa: E402

from ._variants import moved, renamed, rigid_motion, scaled, shuffled_text  # noqa: E402

SPECS = {s.name: s for s in _generate.all_specs()}


def _key(text: str, tmp_path: Path) -> tuple[int, int, int, int]:
    path = tmp_path / f"{abs(hash(text)) % 10**8}.urdf"
    path.write_text(text)
    analysis = mechscrew.analyse(urdf_ext.load(path))
    c = analysis.local.counts
    return c.net_freedom, c.redundant_constraints, c.idle, int(analysis.singular)




NAMES = ["four_bar", "rssr", "bennett", "delta", "gough_stewart_6ups", "tsai_3upu", "tsai_3upu_base_plane",
         "kelvin_six_contacts", "shaft_3r", "quadruped_point_feet", "parallelogram_flat", "watt_six_bar"]


@pytest.mark.parametrize("name", NAMES)
def test_invariance(name, tmp_path) -> None:
    spec = SPECS[name]
    reference = _key(to_urdfplus(spec), tmp_path)
    assert _key(to_urdfplus(scaled(spec, 1000.0)), tmp_path) == reference
    assert _key(to_urdfplus(moved(spec, rigid_motion(1))), tmp_path) == reference
    rename = {n: f"x_{i}" for i, n in enumerate([*spec.links, *(j.name for j in spec.joints)])}
    assert _key(shuffled_text(renamed(spec, rename), 7), tmp_path) == reference
    # Another root is another fixed link (a kinematic inversion): F_N and C_N do not change, but
    # idle can, because the ground is never in an idle group (the RSSR rooted at its coupler
    # has no idle freedom: crank, ground and rocker turn together about S1-S2 as an output;
    # tests/test_idle_models.py checks inversions with their own counts).
    for root in spec.links[1:3]:
        assert _key(shuffled_text(spec, 3, root=root), tmp_path)[:2] == reference[:2]


def _within(text: str, tmp_path: Path, angle: float) -> tuple[int, int]:
    path = tmp_path / f"w-{abs(hash(text)) % 10**8}.urdf"
    path.write_text(text)
    near = mechscrew.analyse(urdf_ext.load(path), tolerance=mechscrew.DesignTolerance(angle)).near
    assert near is not None
    w = near.within()
    return w["net_freedom"], w["redundant_constraints"]


@pytest.mark.parametrize("name", ["four_bar", "bennett", "tsai_3upu_base_plane", "watt_six_bar", "delta"])
@pytest.mark.parametrize("angle", [1e-9, 1e-3, 0.2])
def test_invariance_at_every_tolerance(name, angle, tmp_path) -> None:
    """The counts within a design tolerance do not depend on units, world frame, names or order either."""
    spec = SPECS[name]
    reference = _within(to_urdfplus(spec), tmp_path, angle)
    assert _within(to_urdfplus(scaled(spec, 1000.0)), tmp_path, angle) == reference
    assert _within(to_urdfplus(moved(spec, rigid_motion(2))), tmp_path, angle) == reference
    rename = {n: f"x_{i}" for i, n in enumerate([*spec.links, *(j.name for j in spec.joints)])}
    assert _within(shuffled_text(renamed(spec, rename), 5), tmp_path, angle) == reference


@st.composite
def random_mechanisms(draw) -> MechanismSpec:
    n_links = draw(st.integers(3, 6))
    links = tuple(f"b{i}" for i in range(n_links))
    joints = []
    kinds = ["revolute", "prismatic", "spherical", "universal", "cylindrical"]
    chord_kinds = [*kinds, "sphere_cylinder", "point_contact", "planar", "fixed"]

    def vec():
        return tuple(draw(st.floats(-1.0, 1.0, allow_nan=False)) for _ in range(3))

    def axis():
        v = np.array(vec()) + np.array([0.0, 0.0, 1.5])
        return tuple(v / np.linalg.norm(v))

    def joint(i, kind, a, b):
        ax = axis()
        ax2 = None
        if kind == "universal":
            perp = np.cross(ax, [1.0, 0.3, 0.1])
            ax2 = tuple(perp / np.linalg.norm(perp))
        return JointSpec(f"j{i}", kind, a, b, vec(), ax, ax2)

    for i in range(1, n_links):
        parent = links[draw(st.integers(0, i - 1))]
        joints.append(joint(len(joints), draw(st.sampled_from(kinds)), parent, links[i]))
    for _ in range(draw(st.integers(1, 3))):
        a, b = draw(st.lists(st.sampled_from(links), min_size=2, max_size=2, unique=True))
        joints.append(joint(len(joints), draw(st.sampled_from(chord_kinds)), a, b))
    return MechanismSpec("random", links, tuple(joints))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(spec=random_mechanisms(), seed=st.integers(0, 10**6))
@pytest.mark.slow
def test_random_mechanisms_invariant(spec, seed, tmp_path) -> None:
    chords = [j.name for j in spec.joints[len(spec.links) - 1 :]]
    reference = _key(to_urdfplus(spec, chords=chords), tmp_path)
    assert _key(to_urdfplus(scaled(spec, 1000.0), chords=chords), tmp_path) == reference
    assert _key(to_urdfplus(moved(spec, rigid_motion(seed)), chords=chords), tmp_path) == reference
    assert _key(shuffled_text(spec, seed, chords=chords), tmp_path) == reference


def test_the_variations_change_the_document_and_only_what_they_say() -> None:
    """The variations above are not the identity: millimetres multiply every joint position,
    a rigid motion keeps the distances between joints and the angles between axes, names are
    replaced everywhere, and another order keeps the elements but places them otherwise (and
    for some seeds picks another spanning tree)."""
    spec = SPECS["watt_six_bar"]
    text = to_urdfplus(spec)
    assert all(to_urdfplus(v) != text for v in (scaled(spec, 1000.0), moved(spec, rigid_motion(1))))
    big = scaled(spec, 1000.0)
    assert np.allclose([j.position for j in big.joints], [np.multiply(1000.0, j.position) for j in spec.joints])
    placed = moved(spec, rigid_motion(1))
    points = [np.array(j.position) for j in spec.joints]
    placed_points = [np.array(j.position) for j in placed.joints]
    assert np.allclose([np.linalg.norm(p - points[0]) for p in points],
                       [np.linalg.norm(p - placed_points[0]) for p in placed_points])
    assert np.allclose([np.dot(a.axis, spec.joints[0].axis) for a in spec.joints],
                       [np.dot(a.axis, placed.joints[0].axis) for a in placed.joints])
    assert not np.allclose(points, placed_points)
    rename = {n: f"x_{i}" for i, n in enumerate([*spec.links, *(j.name for j in spec.joints)])}
    renamed_text = to_urdfplus(renamed(spec, rename))
    assert not any(f'"{n}"' in renamed_text for n in rename) and all(f'"{n}"' in renamed_text for n in rename.values())
    shuffled = shuffled_text(spec, 7)
    lines, shuffled_lines = text.splitlines(), shuffled.splitlines()
    assert shuffled_lines != lines
    tags = [line.split()[0] for line in lines]
    assert [line.split()[0] for line in shuffled_lines] != tags
    assert sorted(line.split()[0] for line in shuffled_lines) == sorted(tags)
    assert any(sorted(shuffled_text(spec, seed).splitlines()) != sorted(lines) for seed in (3, 5, 7))  # another tree
