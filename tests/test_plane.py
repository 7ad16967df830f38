"""Tests of mechscrew.analysis.plane: the plane of a planar mechanism's motions."""

from __future__ import annotations

import numpy as np
import pytest

import urdf_ext
from mechscrew.analysis.plane import plane_basis
from mechscrew.exceptions import PlanarityError

from .conftest import MODELS


def test_the_normal_is_the_first_rotation_axis() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    twists = np.zeros((6, 2))
    twists[1, 0] = 2.0  # rotation about y
    twists[3:, 1] = (1.0, 0.0, 0.0)
    basis = plane_basis(model, twists, ["a", "b"])
    np.testing.assert_allclose(basis[0, :3], (0.0, 1.0, 0.0))
    assert np.allclose(basis[1:, 3:] @ (0.0, 1.0, 0.0), 0.0)  # the translations lie in the plane
    np.testing.assert_allclose(basis[1:, 3:] @ basis[1:, 3:].T, np.eye(2), atol=1e-15)


def test_two_translations_give_the_normal_and_one_does_not() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    twists = np.zeros((6, 2))
    twists[3:, 0] = (1.0, 0.0, 0.0)
    twists[3:, 1] = (0.0, 1.0, 0.0)
    assert abs(plane_basis(model, twists, ["a", "b"])[0, 2]) == pytest.approx(1.0)
    twists[3:, 1] = (2.0, 0.0, 0.0)
    with pytest.raises(PlanarityError, match="does not define a plane"):
        plane_basis(model, twists, ["a", "b"])
