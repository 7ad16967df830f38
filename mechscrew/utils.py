"""Shared helpers and the one home of numerical tolerances.

Every stage of the pipeline takes a :class:`Tolerances` value instead of loose keyword
arguments; it is frozen, so a caller that wants another threshold makes a new one
(``dataclasses.replace``) instead of swapping an attribute and restoring it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT", "Tolerances", "ground_node", "one_thread", "readonly"]


@dataclass(frozen=True)
class Tolerances:
    """Thresholds of every rank decision (all relative, dimensionless).

    Attributes:
        rank: Singular values below this fraction of the largest are zero.
        gap: A rank is ambiguous when largest dropped / smallest kept exceeds this.
        joint: Rank threshold of one joint's own freedoms (its twists are unit-sized).
        support: A freedom rate below this fraction of a motion's largest takes no part in it.
    """

    rank: float = 1e-8
    gap: float = 1e-6
    joint: float = 1e-9
    support: float = 1e-6

    def __post_init__(self) -> None:
        for name in ("rank", "gap", "joint", "support"):
            value = getattr(self, name)
            if not (isinstance(value, float | int) and 1e-15 <= float(value) < 1.0):
                raise ValueError(f"tolerance {name}={value!r} must lie in [1e-15, 1)")


#: The default thresholds.
DEFAULT = Tolerances()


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


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """Limit BLAS to one thread: on matrices this small threads only add noise and waits."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield
