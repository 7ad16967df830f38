"""Shared helpers and the one home of numerical tolerances.

Every stage of the pipeline takes a :class:`Tolerances` value instead of loose keyword
arguments; it is frozen, so a caller that wants another threshold makes a new one
(``dataclasses.replace``) instead of swapping an attribute and restoring it.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from threadpoolctl import ThreadpoolController

__all__ = ["CLOSURE_AIM", "CLOSURE_TOL", "DEFAULT", "RANK_TIE", "Tolerances", "components", "cross", "ground_node",
           "one_thread", "readonly"]


@dataclass(frozen=True)
class Tolerances:
    """Thresholds of every rank decision (all relative, dimensionless).

    Attributes:
        rank: Singular values below this fraction of the largest are zero.
        gap: A rank is ambiguous when largest dropped / smallest kept exceeds this.
        joint: Rank threshold of one joint's own freedoms (its twists are unit-sized).
        support: A freedom rate below this fraction of a motion's largest takes no part in it.
        pitch: A motion of an idle group whose pitch, in lengths divided by the model's size,
            is below this is a spin (a rotation about a line); above it, a screw motion.
    """

    rank: float = 1e-8
    gap: float = 1e-6
    joint: float = 1e-9
    support: float = 1e-6
    pitch: float = 1e-6

    def __post_init__(self) -> None:
        for name in ("rank", "gap", "joint", "support", "pitch"):
            value = getattr(self, name)
            if not (isinstance(value, float | int) and 1e-15 <= float(value) < 1.0):
                raise ValueError(f"tolerance {name}={value!r} must lie in [1e-15, 1)")


#: The default thresholds.
DEFAULT = Tolerances()

#: A rank decision whose singular value lies within this factor of its threshold is a numerical
#: tie: the motion and action networks, two different matrices, may decide it differently.
RANK_TIE = 100.0

#: A loop is closed when its scaled residual norm is below this [-] (lengths divided by the
#: model's characteristic length; rotations in rad).
CLOSURE_TOL = 1e-9
#: Where a closure of one configuration stops once it is below its tolerance, as long as each
#: step still lowers the residual [-]: about rounding. Newton's next step costs one kinematics
#: call and takes a residual of 1e-9 to rounding; next to a singular pose a residual r leaves
#: the pose about √r off its branch, which would shift a located transition (1e-12: 1e-6 rad).
CLOSURE_AIM = 1e-15


def readonly(array: np.ndarray, dtype: type | None = float) -> np.ndarray:
    """A contiguous copy-free (when possible) read-only view of ``array``."""
    out = np.ascontiguousarray(array, dtype=dtype) if dtype is not None else np.ascontiguousarray(array)
    out.setflags(write=False)
    return out


def ground_node() -> int:
    """Position of the ground in the coupling graph: node 0, Pinocchio's universe.

    With a fixed base the universe carries the root link; with a floating base or
    ground contacts it is the world the robot moves over. Either way it never moves,
    it is never part of an idle group, and the robot moving rigidly over it is
    mobility, not an idle freedom.
    """
    return 0


#: The BLAS libraries seen by the last scan, keyed by which BLAS-bundling packages were loaded then.
_CONTROLLERS: dict[bool, ThreadpoolController] = {}


def _controller() -> ThreadpoolController | None:
    """A ``threadpoolctl.ThreadpoolController``, made once per set of loaded BLAS packages.

    Making one scans every loaded shared library (about 1 ms with Pinocchio and NumPy
    loaded, more than the whole analysis of a small stack); SciPy brings its own BLAS, so
    the scan is made again once it has been imported.
    """
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        return None
    key = "scipy.linalg" in sys.modules
    if key not in _CONTROLLERS:
        _CONTROLLERS[key] = ThreadpoolController()
    return _CONTROLLERS[key]


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """Limit BLAS to one thread: on matrices this small threads only add noise and waits."""
    controller = _controller()
    if controller is None:  # pragma: no cover - threadpoolctl is a dependency
        yield
        return
    with controller.limit(limits=1, user_api="blas"):
        yield


def cross(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """Cross products of 3-vectors along ``axis`` of broadcastable arrays (the same arithmetic as
    ``np.cross``, without its axis moving, which costs more than the products on small stacks)."""
    a0, a1, a2 = np.moveaxis(a, axis, 0)
    b0, b1, b2 = np.moveaxis(b, axis, 0)
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=axis)


def components(size: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(size,) connected component of each of ``size`` nodes joined by the edges (a_i, b_i):
    union–find, each component labelled by its smallest node (so node 0, the ground, always
    labels its own)."""
    parent = list(range(size))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for x, y in zip(np.asarray(a, dtype=int).tolist(), np.asarray(b, dtype=int).tolist(), strict=True):
        rx, ry = find(x), find(y)
        if rx != ry:
            parent[max(rx, ry)] = min(rx, ry)
    return np.array([find(x) for x in range(size)], dtype=int)
