"""Independent inputs: exactly `mobility` freedoms, never an idle spin, ground joints first."""

from __future__ import annotations

import numpy as np

import mechscrew
import urdf_ext
from mechscrew.davies.inputs import independent_inputs

from .conftest import MODELS


def _inputs(name: str) -> tuple[tuple[str, ...], int]:
    local = mechscrew.analyse(urdf_ext.load(MODELS / f"{name}.urdf")).local
    return local.independent_freedoms, local.counts.mobility


def test_rssr_is_driven_by_its_ground_crank() -> None:
    assert _inputs("rssr") == (("R1",), 1)


def test_delta_inputs_are_its_three_ground_joints_not_rod_spins() -> None:
    inputs, mobility = _inputs("delta")
    assert mobility == 3 and len(inputs) == 3 and all(not n.startswith(("S", "B")) for n in inputs)


def test_six_sps_is_driven_by_its_legs() -> None:
    assert _inputs("gough_stewart_6sps") == (tuple(f"P{k}" for k in range(6)), 6)


def test_a_structure_has_no_inputs() -> None:
    inputs, mobility = _inputs("kelvin_lumped")
    assert mobility == 0 and inputs == ()


def test_preference_and_idle_exclusion_on_plain_arrays() -> None:
    # Three freedoms, one motion x0 = x1 (x2 an idle spin): freedom 2 is never chosen, and
    # the preferred of the two others is.
    block = (np.array([0, 1]), np.array([[1.0], [1.0]]) / np.sqrt(2.0))
    idle = np.array([[0.0], [0.0], [1.0]])
    free = np.array([2])
    names = ("a", "b", "c")
    assert independent_inputs([block], free, idle, np.array([1.0, 10.0, 1e3]), names) == ("b",)
    assert independent_inputs([block], free, idle, np.array([10.0, 1.0, 1e3]), names) == ("a",)
    # Without the idle spin, freedom c is a free motion of its own: an input without any choice.
    assert independent_inputs([block], free, np.zeros((3, 0)), np.array([10.0, 1.0, 1.0]), names) == ("a", "c")
