"""Closure of a workspace map's grid by continuation, with the driven joints held.

On a grid, :func:`~mechscrew.closure.continuation.close_lines` steps whole grid lines together
along their axis; the lines' first points come from :func:`first_column` (in fixed pieces along
one line, or :func:`close_grid` by continuation along the other axes). Scattered samples, in
Morton order, are closed along chains (:func:`~mechscrew.closure.continuation.close_chains`).
The continuation itself, its :class:`~mechscrew.closure.continuation.Closer` and these two are
:mod:`mechscrew.closure.continuation`'s.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from mechscrew.closure.continuation import Closer, close_lines

__all__ = ["COLUMN_PIECE", "close_grid", "first_column", "grid_values"]


def grid_values(axes: Sequence[np.ndarray]) -> np.ndarray:
    """(N, d) grid points in C order (the last axis fastest)."""
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.reshape(-1) for m in mesh], axis=1)


def close_grid(closer: Closer, axes: list[np.ndarray], reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A whole (small) grid closed by continuation along its lines: (N, nq), (N,)."""
    long = [i for i, a in enumerate(axes) if a.size > 1]
    if not long:
        values = grid_values(axes)
        return closer.close(reference[None], reference[None], values)[:2]
    k = long[-1]
    first_axes = [*axes[:k], axes[k][:1], *axes[k + 1:]]
    first, first_closed = close_grid(closer, first_axes, reference)
    values = grid_values(axes).reshape(first.shape[0], axes[k].size, len(axes))
    q, closed, _ = close_lines(closer, first, first_closed, values)
    return q.reshape(-1, q.shape[-1]), closed.reshape(-1)


#: Points of a grid's first column closed at a time, when it is one line (continuation
#: restarts its secant predictor at each piece; fixed, so the map does not depend on the chunks).
COLUMN_PIECE = 64


def first_column(closer: Closer, axes: list[np.ndarray], reference: np.ndarray
                  ) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """The first points of a grid's lines (the grid ``axes`` with the lines' axis collapsed), in
    C order, a piece at a time: (m, nq) configurations and (m,) whether each closed.

    When they lie on one line (a 2-D map), the line is closed by continuation in pieces of
    :data:`COLUMN_PIECE`, so that the first chunks can start before the whole column is closed;
    otherwise the whole column at once (:func:`close_grid`).
    """
    long = [i for i, a in enumerate(axes) if a.size > 1]
    if len(long) != 1:
        yield close_grid(closer, axes, reference)
        return
    values = grid_values(axes)
    q, closed = closer.close(reference[None], reference[None], values[:1])[:2]
    yield q, closed
    for start in range(0, values.shape[0] - 1, COLUMN_PIECE):
        stop = min(values.shape[0], start + COLUMN_PIECE + 1)  # from the last point closed
        q3, closed3, _ = close_lines(closer, q[-1:], closed[-1:], values[start:stop][None])
        q, closed = q3[0, 1:], closed3[0, 1:]
        yield q, closed
