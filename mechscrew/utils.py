"""Shared helpers and the one home of numerical tolerances.

Three kinds of tolerance, each under one name in the public API:

- ``thresholds: Tolerances`` -- the rank decisions of the Davies count (relative, dimensionless);
- ``closure_tol: float`` -- the bound on a closed loop's scaled residual [-] (lengths divided by the
  model's characteristic length, rotations in rad), default :data:`CLOSURE_TOL`;
- ``tolerance: DesignTolerance`` -- a design or manufacturing tolerance [rad, m]
  (:class:`mechscrew.analysis.tolerance.DesignTolerance`, the command line's ``--tolerance``).

A sweep's ``location_tol`` [rad or m] is how finely a transition is located along it
(:data:`LOCATION_TOL`). Former keyword names (``tol``) still work, with a deprecation warning
(:func:`renamed`). The fixed thresholds of the smaller decisions are the constants below.

Every stage of the pipeline takes a :class:`Tolerances` value instead of loose keyword
arguments; it is frozen, so a caller that wants another threshold makes a new one
(``dataclasses.replace``) instead of swapping an attribute and restoring it.
"""

from __future__ import annotations

import contextlib
import functools
import sys
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar, cast

import numpy as np

if TYPE_CHECKING:
    from threadpoolctl import ThreadpoolController

__all__ = ["CLOSURE_AIM", "CLOSURE_TOL", "DEFAULT", "LOCATION_TOL", "OUT_OF_PLANE", "PART", "PLANE_NORMAL",
           "RANK_TIE", "ROUNDING", "SMALLEST_THRESHOLD", "SPAN_RANK", "TINY", "TRANSLATION", "Tolerances",
           "UNIT_RANK", "UNIT_ZERO", "components", "cross", "ground_node", "one_thread", "readonly", "renamed"]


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
            if not (isinstance(value, float | int) and SMALLEST_THRESHOLD <= float(value) < 1.0):
                raise ValueError(f"tolerance {name}={value!r} must lie in [{SMALLEST_THRESHOLD:g}, 1)")


#: Smallest rank threshold a :class:`Tolerances` takes [-]: about rounding of unit-sized values.
SMALLEST_THRESHOLD = 1e-15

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

#: Default location tolerance of a sweep's transitions in the driven coordinate [rad or m].
LOCATION_TOL = 1e-7

#: Rank threshold of a basis of unit-sized vectors (a joint's free directions, the twists of a
#: reciprocal basis, pivoted inputs, a null-space basis): singular values or pivots below this
#: (relative to the largest where they are not unit-sized) are zero [-].
UNIT_RANK = 1e-9
#: A norm of a unit-scaled vector (a twist part, a tree velocity, a basis row) below this is zero [-].
UNIT_ZERO = 1e-9
#: A unit vector adds to a span of unit vectors when the rank with it rises at this threshold [-].
SPAN_RANK = 1e-6
#: A component below this fraction of the largest (a freedom's rate in a motion, a part of a
#: reaction) takes no part in it [-].
PART = 1e-6
#: A unit twist whose rotational part's norm is below this is a translation [-].
TRANSLATION = 1e-12
#: Values reported to 12 decimals: a magnitude below this is reported as zero [m, rad, -].
ROUNDING = 1e-12
#: Two unit translation directions span a plane when their cross product's norm exceeds this [-].
PLANE_NORMAL = 1e-6
#: A planar freedom moves out of its plane when its twist's out-of-plane part exceeds this fraction
#: of the twist's norm [-].
OUT_OF_PLANE = 1e-7
#: Guard of a division by a norm or a largest value that may be zero (not a threshold: any positive
#: value far below every real magnitude leaves the quotients of nonzero values unchanged).
TINY = 1e-300

_F = TypeVar("_F", bound=Callable[..., Any])


def renamed(**former: str) -> Callable[[_F], _F]:
    """Let a function's keyword arguments still be given under their former names
    (``former``: old name → new name), with a :class:`DeprecationWarning`."""

    def wrap(function: _F) -> _F:
        @functools.wraps(function)
        def call(*args: Any, **kwargs: Any) -> Any:
            for old, new in former.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{function.__qualname__}() got both {old!r} and {new!r}")
                    warnings.warn(f"{function.__qualname__}({old}=...) is deprecated: pass {new}=",
                                  DeprecationWarning, stacklevel=2)
                    kwargs[new] = kwargs.pop(old)
            return function(*args, **kwargs)

        return cast(_F, call)

    return wrap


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
