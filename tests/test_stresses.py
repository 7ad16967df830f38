"""Self-stress states: one per redundant constraint, relieved at one joint, carried by a loop."""

from __future__ import annotations

import numpy as np

import mechscrew
import urdf_ext

from .conftest import MODELS


def _redundancies(name: str) -> tuple[mechscrew.Redundancy, ...]:
    return mechscrew.analyse(urdf_ext.load(MODELS / f"{name}.urdf")).local.redundancies


def test_slider_crank_out_of_plane_loads() -> None:
    """The planar RRRP in space: a force along the pin axes and couples about the two in-plane axes."""
    states = _redundancies("slider_crank_rrrp")
    assert len(states) == 3
    assert all(s.joint == "B" and set(s.joints) == {"O", "A", "P", "B"} for s in states)
    forces = [s for s in states if s.kind == "force"]
    couples = [s for s in states if s.kind == "couple"]
    assert len(forces) == 1 and len(couples) == 2
    assert np.allclose(np.abs(forces[0].axis.direction), [0, 0, 1])
    directions = sorted(tuple(np.round(np.abs(c.axis.direction), 9)) for c in couples)
    assert directions == [(0.0, 1.0, 0.0), (1.0, 0.0, 0.0)]


def test_exactly_constrained_mechanisms_have_no_states() -> None:
    for name in ("rssr", "gough_stewart_6sps", "shaft_s_sc"):
        assert _redundancies(name) == (), name


def test_table_on_four_points_sets_its_feet_against_each_other() -> None:
    """Four frictionless feet hold 3 freedoms (height, roll, pitch) with 4 normal forces: one vertical
    force state, carried by all four feet (described in words when the feet are sidecar contacts:
    tests/test_contacts.py)."""
    (state,) = _redundancies("table_point_feet")
    assert state.kind == "force" and np.allclose(np.abs(state.axis.direction), [0, 0, 1])
    assert set(state.joints) == {"foot0", "foot1", "foot2", "foot3"}


def _readable(analysis: mechscrew.Analysis, model: urdf_ext.ClosedLoopModel) -> None:
    from mechscrew import kinematics

    size = kinematics.characteristic_length(model)
    centre = kinematics.characteristic_centre(model)
    for state in analysis.local.redundancies:
        if state.axis.point is not None:
            assert np.linalg.norm(np.array(state.axis.point) - centre) <= 100 * size, (model.name, state)
        if np.isfinite(state.axis.pitch):
            assert abs(state.axis.pitch) <= 100 * size, (model.name, state)
        assert (state.kind == "couple") == (state.axis.point is None)


def test_descriptions_are_readable_for_bundled_models() -> None:
    """No pitch, and no axis point farther from the mechanism's centre, than 100 × its size."""
    for path in mechscrew.bundled_models().values():
        model = mechscrew.load(str(path))
        _readable(mechscrew.analyse(model), model)


def test_cassie_descriptions_are_readable() -> None:
    """cassie.sdf's near-degenerate knee-spring triangles: each triangle's three states are carried by its
    three joints alone (no Achilles rod), and none is a wrench 1e5 m off with a pitch of 1e5 m/rad."""
    if "cassie" not in mechscrew.installed_robots():
        import pytest

        pytest.skip("example-robot-data is not installed")
    model = mechscrew.load("cassie")
    analysis = mechscrew.analyse(model)
    _readable(analysis, model)
    for side in ("left", "right"):
        triangle = [s for s in analysis.local.redundancies if s.joint.startswith(side) and "plantar" not in s.joint]
        assert len(triangle) == 3
        assert all(set(s.joints) == {f"{side}-knee-shin-joint", f"{side}-knee-spring-joint",
                                     f"{side}-shin-spring-joint"} for s in triangle)


def test_mirrored_legs_get_mirrored_descriptions(tmp_path) -> None:
    """Two planar four-bars mirrored in the plane y = 0 (pins along y): the states come in pairs whose
    kinds, joints, directions (up to sign) and points mirror each other."""
    from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

    joints, links = [], ["ground"]
    pins = {"O": (0.0, 0.0), "A": (0.0, 1.0), "B": (2.0, 1.5), "D": (2.5, 0.0)}
    for side, y in (("l", 0.5), ("r", -0.5)):
        chain = [f"{side}_crank", f"{side}_coupler", f"{side}_rocker"]
        links += chain
        bodies = ["ground", *chain, "ground"]
        for k, (pin, (x, z)) in enumerate(pins.items()):
            joints.append(JointSpec(f"{side}_{pin}", "revolute", bodies[k], bodies[k + 1], (x, y, z),
                                    (0.0, 1.0, 0.0)))
    path = tmp_path / "mirrored.urdf"
    path.write_text(to_urdfplus(MechanismSpec("mirrored", tuple(links), tuple(joints)), chords=("l_B", "r_B")))
    states = mechscrew.analyse(urdf_ext.load(path)).local.redundancies
    left = [s for s in states if s.joint.startswith("l_")]
    right = [s for s in states if s.joint.startswith("r_")]
    assert len(left) == len(right) == 3
    mirror = np.diag([1.0, -1.0, 1.0])
    for a, b in zip(left, right, strict=True):
        assert a.kind == b.kind and a.joint[2:] == b.joint[2:]
        assert [j[2:] for j in a.joints] == [j[2:] for j in b.joints]
        da, db = mirror @ np.array(a.axis.direction), np.array(b.axis.direction)
        assert np.allclose(da, db, atol=1e-9) or np.allclose(da, -db, atol=1e-9)
        if a.axis.point is not None:
            assert b.axis.point is not None
            assert np.allclose(mirror @ np.array(a.axis.point), b.axis.point, atol=1e-9)
