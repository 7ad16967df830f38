"""urdf_ext._joint_types: each loop type's freedoms as unit twists [ω; v] in the loop frame."""

from __future__ import annotations

import numpy as np
import pytest

from urdf_ext._joint_types import (
    LOOP_TYPES,
    freedom_labels,
    local_freedoms,
    orthonormal_pair,
    universal_axes_problem,
)

Z = np.array([0.0, 0.0, 1.0])
X = np.array([1.0, 0.0, 0.0])


@pytest.mark.parametrize("kind", sorted(LOOP_TYPES))
def test_every_type_has_its_number_of_independent_freedoms_and_labels(kind: str) -> None:
    twists = local_freedoms(kind, Z, X if kind == "universal" else None, 0.01)
    assert twists.shape == (6, LOOP_TYPES[kind])
    # (numpy 2.0's matrix_rank refuses the 6 × 0 twists of a fixed joint: their rank is 0)
    assert (np.linalg.matrix_rank(twists) if twists.size else 0) == LOOP_TYPES[kind]
    assert len(freedom_labels(kind)) == LOOP_TYPES[kind]


def test_one_freedom_twists_put_rotation_first_and_pitch_in_the_velocity() -> None:
    axis = np.array([0.0, 0.6, 0.8])
    np.testing.assert_array_equal(local_freedoms("revolute", axis)[:, 0], [0.0, 0.6, 0.8, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(local_freedoms("prismatic", axis)[:, 0], [0.0, 0.0, 0.0, 0.0, 0.6, 0.8])
    np.testing.assert_allclose(local_freedoms("helical", axis, pitch=-0.5)[:, 0], [0.0, 0.6, 0.8, 0.0, -0.3, -0.4])
    np.testing.assert_array_equal(local_freedoms("cylindrical", Z), [[0, 0], [0, 0], [1, 0], [0, 0], [0, 0], [0, 1]])
    np.testing.assert_array_equal(local_freedoms("universal", Z, X)[:3], [[0, 1], [0, 0], [1, 0]])


def test_planar_and_contact_translations_lie_in_the_plane_of_the_normal() -> None:
    normal = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)
    planar = local_freedoms("planar", normal)
    np.testing.assert_allclose(planar[:3, 0], normal)
    np.testing.assert_allclose(normal @ planar[3:, 1:], [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(planar[:3, 1:], 0.0)
    contact = local_freedoms("point_contact", Z)
    np.testing.assert_array_equal(contact[:3, :3], np.eye(3))
    np.testing.assert_allclose(contact[5, 3:], [0.0, 0.0])  # no motion along the normal
    np.testing.assert_array_equal(local_freedoms("sphere_cylinder", Z)[:, 3], [0, 0, 0, 0, 0, 1])
    assert local_freedoms("fixed", Z).shape == (6, 0)
    with pytest.raises(ValueError, match="unknown loop type 'hinge'"):
        local_freedoms("hinge", Z)


@pytest.mark.parametrize("normal", [Z, X, np.array([0.0, -1.0, 0.0]), np.array([0.6, 0.0, -0.8])])
def test_orthonormal_pair_completes_a_right_handed_frame(normal: np.ndarray) -> None:
    u, w = orthonormal_pair(normal)
    frame = np.column_stack([u, w, normal])
    np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-15)
    assert np.linalg.det(frame) == pytest.approx(1.0)


def test_universal_axes_may_be_skewed_but_not_parallel_or_zero() -> None:
    assert universal_axes_problem(Z, np.array([1.0, 0.0, 1.0])) is None  # a skewed cross
    assert universal_axes_problem(Z, -2 * Z) == "universal joint axes are parallel (sine of the angle between them " \
        "0.0e+00)"
    assert universal_axes_problem(np.zeros(3), X) == "universal joint axis has zero length"
    assert universal_axes_problem(Z, np.array([1e-7, 0.0, 1.0])) is not None
    assert universal_axes_problem(Z, np.array([1e-5, 0.0, 1.0])) is None
