"""Screw algebra on plain arrays: reciprocity, planar projection, Poinsot axes.

Twists are ``[ω; v]`` and wrenches ``[f; m]``, both at the world origin; their
reciprocal product is ``ω·m + v·f``. In the planar case (λ = 3) twists are
``[ω_n, v_u, v_w]`` and wrenches ``[f_u, f_w, m_n]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.utils import ROUNDING, TINY, UNIT_RANK, UNIT_ZERO

__all__ = [
    "ScrewAxis",
    "reciprocal_basis",
    "reciprocity",
    "screw_axis",
]

_P6 = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
_P3 = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def reciprocity(order: int) -> np.ndarray:
    """Matrix P with ``twistᵀ P wrench`` the reciprocal product (λ = 6 or 3)."""
    return _P6 if order == 6 else _P3


def reciprocal_basis(twists: np.ndarray, order: int, rank_threshold: float = UNIT_RANK) -> np.ndarray:
    """Orthonormal basis of the wrenches reciprocal to every column of ``twists``.

    Args:
        twists: (λ, f) twists of one joint's freedoms.
        order: λ, 6 or 3.
        rank_threshold: Relative tolerance for the rank of ``twists``.

    Returns:
        (λ, λ − rank) wrenches.
    """
    if twists.shape[1] == 0:
        return np.eye(order)
    product = twists.T @ reciprocity(order)
    _, sigma, vt = np.linalg.svd(product)
    rank = int(np.sum(sigma > rank_threshold * max(sigma.max(), TINY)))
    return np.ascontiguousarray(vt[rank:].T)


@dataclass(frozen=True)
class ScrewAxis:
    """Poinsot axis of a wrench (or screw axis of a twist).

    Attributes:
        direction: Unit direction.
        point: Point of the axis closest to the world origin [m]; ``None`` for a pure couple.
        pitch: Pitch [m/rad]; ``inf`` for a pure couple (or pure translation).
    """

    direction: tuple[float, float, float]
    point: tuple[float, float, float] | None
    pitch: float


def screw_axis(primary: np.ndarray, secondary: np.ndarray) -> ScrewAxis:
    """Axis of a screw given by its primary part (f or ω) and secondary part (m or v at the origin).

    For a wrench ``m = p × f + h f``; for a twist ``v = p × ω + h ω`` up to sign:
    both are handled as ``secondary = point × primary + pitch · primary``.
    """
    norm = float(np.linalg.norm(primary))
    scale = norm + float(np.linalg.norm(secondary))
    if norm <= UNIT_ZERO * max(scale, TINY):
        direction = secondary / max(float(np.linalg.norm(secondary)), TINY)
        return ScrewAxis(_tuple(direction), None, float("inf"))
    direction = primary / norm
    pitch = float(primary @ secondary) / norm**2
    point = np.cross(primary, secondary) / norm**2
    return ScrewAxis(_tuple(direction), _tuple(point), _clean(pitch))


def _clean(value: float) -> float:
    return 0.0 if abs(value) < ROUNDING else round(value, 12)


def _tuple(vector: np.ndarray) -> tuple[float, float, float]:
    return (_clean(float(vector[0])), _clean(float(vector[1])), _clean(float(vector[2])))
