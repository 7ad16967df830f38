"""An order of scattered samples in which neighbours follow each other: the Morton (Z) order.

Workspace maps close scattered samples by continuation along chains of neighbours
(:func:`mechscrew.analysis.map.workspace.workspace_map`); the chains are cut from this order. The
order depends only on the samples: each axis is scaled to its own range, quantised to
``2**bits`` cells, and the cells sorted by their interleaved bits (a stable sort, so equal
cells keep the samples' order).
"""

from __future__ import annotations

import numpy as np

__all__ = ["morton_order"]

#: Bits of the Morton key (a uint64).
_KEY_BITS = 63


def morton_order(values: np.ndarray) -> np.ndarray:
    """The indices of (N, d) samples [any unit, per axis] in Morton order.

    Args:
        values: (N, d) finite values; every axis is scaled to [0, 1] over its own range
            (an axis with a single value contributes nothing).

    Returns:
        (N,) a permutation of ``range(N)``.
    """
    points = np.asarray(values, dtype=float)
    if points.ndim != 2:
        raise ValueError("values must be an (N, d) array")
    n, d = points.shape
    if n < 2 or d == 0:
        return np.arange(n)
    bits = max(1, _KEY_BITS // d)
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    cells = np.minimum(((points - low) / span * (2 ** bits)).astype(np.uint64), np.uint64(2 ** bits - 1))
    key = np.zeros(n, dtype=np.uint64)
    for bit in range(bits):
        for axis in range(d):
            key |= ((cells[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(bit * d + axis)
    return np.argsort(key, kind="stable")
