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
