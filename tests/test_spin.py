"""The spins among rigid-body twists (mechscrew.davies.spin): rotations about one line."""

from __future__ import annotations

import numpy as np

from mechscrew.davies.spin import spin_basis

X, Z = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def _twist(direction: tuple[float, float, float], point: tuple[float, float, float], pitch: float) -> np.ndarray:
    """Unit screw (ω; v) about the line through ``point`` along ``direction`` with ``pitch``."""
    w = np.array(direction, dtype=float) / np.linalg.norm(direction)
    return np.concatenate([w, np.cross(np.array(point, dtype=float), w) + pitch * w])


def test_spins_are_rotations_about_one_line() -> None:
    """Rule (e): a rotation about a line is a spin; a translation and a screw are not; rotations
    about one point are all spins (3); a cylindrical pair's space {turn, slide along} holds one."""
    turn = _twist((0.2, 0.3, 1.0), (0.1, -0.4, 0.2), 0.0)
    screw = _twist((0.2, 0.3, 1.0), (0.1, -0.4, 0.2), 0.05)
    slide = np.concatenate([np.zeros(3), [0.0, 0.6, 0.8]])
    along = np.concatenate([np.zeros(3), turn[:3]])
    point = np.column_stack([_twist(d, (0.3, 0.1, -0.2), 0.0) for d in (X, (0.0, 1.0, 0.0), Z)])
    tol = 1e-6
    assert spin_basis(turn[:, None], 6, tol).shape[1] == 1
    assert spin_basis(screw[:, None], 6, tol).shape[1] == 0
    assert spin_basis(slide[:, None], 6, tol).shape[1] == 0
    assert spin_basis(point, 6, tol).shape[1] == 3
    cylinder = spin_basis(np.column_stack([turn, along]), 6, tol)
    assert cylinder.shape[1] == 1
    assert abs(abs(float(cylinder[:, 0] @ turn)) / np.linalg.norm(turn) - 1.0) < 1e-9  # the turn itself
    # A pitch of 1e-3 (in lengths over the model's size) is a screw; 1e-9 is rounding.
    assert spin_basis(_twist(Z, (0.0, 0.0, 0.0), 1e-3)[:, None], 6, tol).shape[1] == 0
    assert spin_basis(_twist(Z, (0.0, 0.0, 0.0), 1e-9)[:, None], 6, tol).shape[1] == 1
    # In the plane (ω_z, v_x, v_y) every turn is one, about a point; a slide is not.
    assert spin_basis(np.array([[1.0], [0.3], [-0.2]]), 3, tol).shape[1] == 1
    assert spin_basis(np.array([[0.0], [0.3], [-0.2]]), 3, tol).shape[1] == 0


def test_a_slide_along_the_turns_axis_is_no_part_of_a_spin() -> None:
    """{turn about z, slide along x, slide along z}: ω·v = (turn)(slide z), a form of rank 2
    whose zero set is the two planes {turn, slide x} (spins about lines parallel to z) and
    {slide x, slide z} (translations only): the spins span 2, not 3."""
    turn = _twist(Z, (0.0, 0.0, 0.0), 0.0)
    slide_x = np.concatenate([np.zeros(3), X])
    slide_z = np.concatenate([np.zeros(3), Z])
    slide_y = np.concatenate([np.zeros(3), (0.0, 1.0, 0.0)])
    assert spin_basis(np.column_stack([turn, slide_x, slide_z]), 6, 1e-6).shape[1] == 2
    assert spin_basis(np.column_stack([turn, slide_x, slide_y, slide_z]), 6, 1e-6).shape[1] == 3
