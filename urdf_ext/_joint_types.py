"""Loop-joint types: their freedoms as unit twists in the loop-joint frame.

Twists are ``[ω; v]`` (angular velocity first, then the velocity of the point at the
frame origin), the convention of the whole project.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LOOP_TYPES", "freedom_labels", "local_freedoms", "orthonormal_pair", "universal_axes_problem"]

#: Loop types and their number of freedoms.
LOOP_TYPES: dict[str, int] = {
    "fixed": 0,
    "revolute": 1,
    "continuous": 1,
    "prismatic": 1,
    "helical": 1,
    "cylindrical": 2,
    "universal": 2,
    "spherical": 3,
    "ball": 3,
    "planar": 3,
    "sphere_cylinder": 4,
    "point_contact": 5,
}

_EYE = np.eye(3)

#: Smallest sine of the angle between a universal joint's two axes.
_PARALLEL_SINE = 1e-6


def universal_axes_problem(axis: np.ndarray, axis2: np.ndarray) -> str | None:
    """What is wrong with the two axes of a universal (Hooke's) joint, or ``None``.

    The axes of a universal joint's cross meet at its centre and need not be perpendicular
    (a skewed cross is a real part); they must not be parallel, which would make the joint
    a revolute with a redundant second freedom.

    Args:
        axis: First axis (any length; zero is a fault).
        axis2: Second axis.
    """
    a, b = np.asarray(axis, dtype=float), np.asarray(axis2, dtype=float)
    na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if na < 1e-12 or nb < 1e-12:
        return "universal joint axis has zero length"
    sine = float(np.linalg.norm(np.cross(a / na, b / nb)))
    if sine < _PARALLEL_SINE:
        return f"universal joint axes are parallel (sine of the angle between them {sine:.1e})"
    return None


def orthonormal_pair(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``normal`` (unit) to a right-handed orthonormal frame."""
    helper = _EYE[int(np.argmin(np.abs(normal)))]
    first = np.cross(normal, helper)
    first /= np.linalg.norm(first)
    return first, np.cross(normal, first)


def _rot(axis: np.ndarray) -> np.ndarray:
    return np.concatenate([axis, np.zeros(3)])


def _tra(axis: np.ndarray) -> np.ndarray:
    return np.concatenate([np.zeros(3), axis])


def local_freedoms(
    kind: str, axis: np.ndarray, axis2: np.ndarray | None = None, pitch: float = 0.0
) -> np.ndarray:
    """Unit twists of a loop joint's freedoms in its own frame.

    Args:
        kind: One of :data:`LOOP_TYPES`.
        axis: Unit axis in the loop-joint frame (the normal for ``planar`` and
            ``point_contact``).
        axis2: Second unit axis (``universal`` only).
        pitch: Helical pitch [m/rad].

    Returns:
        Array of shape (6, f), one twist ``[ω; v]`` per freedom.
    """
    u, w = orthonormal_pair(axis)
    columns: list[np.ndarray]
    if kind == "fixed":
        columns = []
    elif kind in ("revolute", "continuous"):
        columns = [_rot(axis)]
    elif kind == "prismatic":
        columns = [_tra(axis)]
    elif kind == "helical":
        columns = [np.concatenate([axis, pitch * axis])]
    elif kind == "cylindrical":
        columns = [_rot(axis), _tra(axis)]
    elif kind == "universal":
        assert axis2 is not None
        columns = [_rot(axis), _rot(axis2)]
    elif kind in ("spherical", "ball"):
        columns = [_rot(e) for e in _EYE]
    elif kind == "planar":
        columns = [_rot(axis), _tra(u), _tra(w)]
    elif kind == "sphere_cylinder":
        columns = [*(_rot(e) for e in _EYE), _tra(axis)]
    elif kind == "point_contact":
        columns = [*(_rot(e) for e in _EYE), _tra(u), _tra(w)]
    else:
        raise ValueError(f"unknown loop type {kind!r}")
    if not columns:
        return np.zeros((6, 0))
    return np.stack(columns, axis=1)


def freedom_labels(kind: str) -> tuple[str, ...]:
    """Short labels of a loop joint's freedoms, in the order of :func:`local_freedoms`."""
    return {
        "fixed": (),
        "revolute": ("r",),
        "continuous": ("r",),
        "prismatic": ("t",),
        "helical": ("h",),
        "cylindrical": ("r", "t"),
        "universal": ("r1", "r2"),
        "spherical": ("rx", "ry", "rz"),
        "ball": ("rx", "ry", "rz"),
        "planar": ("rn", "tu", "tw"),
        "sphere_cylinder": ("rx", "ry", "rz", "t"),
        "point_contact": ("rx", "ry", "rz", "tu", "tw"),
    }[kind]
