"""Closure of a workspace map's configurations by continuation, with the driven joints held.

On a grid, :func:`close_lines` steps whole grid lines together along their axis, each
configuration starting from its closed neighbour with a secant predictor; the lines' first
points come from :func:`first_column` (in fixed pieces along one line, or :func:`close_grid`
by continuation along the other axes). Scattered samples, in Morton order, are closed along
fixed chains of :data:`CHAIN` neighbours (:func:`close_chains`). Every step is the stacked
Gauss–Newton of :func:`mechscrew.closure.stack.close_stack` (driven joints set further than one
trust radius from the start reached in stages, :meth:`Closer.staged`); what it leaves open is
closed one by one by :func:`mechscrew.close`. Each function returns the screws (with centres) of the
configurations it closed, so that the analysis takes no other kinematics call.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.closure import damped_step
from mechscrew.closure.pose import close as close_loops
from mechscrew.closure.stack import close_stack
from mechscrew.exceptions import ClosureError
from urdf_ext import ClosedLoopModel

__all__ = ["CHAIN", "COLUMN_PIECE", "Closer", "close_chains", "close_grid", "close_lines", "first_column",
           "grid_values"]

#: Scattered samples in one continuation chain (their Morton order cut every CHAIN samples,
#: whatever the chunk size or the workers, so that the map does not depend on them). Measured
#: on 8,192 random 3-UPU samples: 16 closes and classifies them in ~375 µs a sample, 8 in ~400,
#: 64 in ~445 (the stacks are narrower) and each alone from the reference pose in ~430-490.
CHAIN = 16


class Closer:
    """Closure of stacks with the driven joints held (stacked Gauss–Newton, then one by one)."""

    def __init__(self, model: ClosedLoopModel, pipeline: Pipeline, driven: tuple[str, ...], do_close: bool) -> None:
        self.model, self.pipeline, self.driven, self.do_close = model, pipeline, driven, do_close
        self.held = kinematics.velocity_indices(model, list(driven))
        nq, nv = kinematics.sizes(model)
        self.vector_space = nq == nv
        self.needed = bool(model.loops or model.couplings)

    def set_values(self, q: np.ndarray, values: np.ndarray) -> np.ndarray:
        """(N, nq) configurations with the driven joints at (N, d) values."""
        return kinematics.set_joint_values(self.model, q, {name: values[:, i] for i, name in enumerate(self.driven)})

    def predict(self, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
        """Secant predictor from q1 (two steps back) and q2 (one step back): q2 + (q2 − q1)."""
        if self.vector_space:
            return 2.0 * q2 - q1
        return np.stack([kinematics.integrate(self.model, b, kinematics.difference(self.model, a, b))
                         for a, b in zip(q1, q2, strict=True)])

    def staged(self, guesses: np.ndarray, values: np.ndarray) -> np.ndarray:
        """(N, nq) guesses whose driven joints are further than one trust radius from their (N, d)
        values, brought there by continuation (:func:`mechscrew.closure.damped_step.stages`): each stage
        closed in a stack from the last, a stage that does not close leaving them where they were."""
        here, there, unit = kinematics.held_values(
            self.model, guesses, {name: values[:, i] for i, name in enumerate(self.driven)})
        count = damped_step.stages(np.max(np.abs(there - here) / unit, axis=1, initial=0.0))
        if count.max(initial=1) == 1:
            return guesses
        out = np.array(guesses, dtype=float)
        for stage in range(1, int(count.max(initial=1))):
            rows = np.flatnonzero(count > stage)
            share = (stage / count[rows])[:, None]
            middle = self.set_values(out[rows], here[rows] + share * (there - here)[rows])
            q, closed, _ = close_stack(self.pipeline, middle, held=self.held)
            out[rows[closed]] = q[closed]
        return out

    def close(self, guesses: np.ndarray, fallbacks: np.ndarray, values: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, kinematics.JointScrews]:
        """Close each of (N, nq) guesses with the driven values; failed ones are retried from the fallbacks.

        Returns the configurations (the fallback with the driven values where nothing closed),
        whether each closed, and the screws (with centres) at the configurations returned: the
        stacked closure's last ones where it closed them, a fresh call elsewhere.
        """
        if not self.do_close or not self.needed:
            start = self.set_values(guesses, values)
            return start, np.ones(start.shape[0], dtype=bool), kinematics.screws(self.model, start, centres=True)
        start = self.set_values(self.staged(guesses, values), values)
        q, closed, pieces = close_stack(self.pipeline, start, held=self.held, centres=True)
        rest = np.flatnonzero(~closed)
        for k in rest:
            fixed = dict(zip(self.driven, (float(v) for v in values[k]), strict=True))
            for guess in (start[k], kinematics.set_joint_values(self.model, fallbacks[k], fixed)):
                try:
                    q[k] = close_loops(self.model, guess, fixed, restarts=0, max_iterations=100).q
                    closed[k] = True
                    break
                except ClosureError:
                    continue
            if not closed[k]:
                q[k] = kinematics.set_joint_values(self.model, fallbacks[k], fixed)
        missing = np.ones(q.shape[0], dtype=bool)
        for rows, _ in pieces:
            missing[rows] = False
        if missing.any():  # closed by the fallback, not closed, or closed as guessed: screws afresh
            pieces.append((np.flatnonzero(missing), kinematics.screws(self.model, q[missing], centres=True)))
        return q, closed, kinematics.gather(pieces, q.shape[0])


def close_lines(closer: Closer, first: np.ndarray, first_closed: np.ndarray, values: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, kinematics.JointScrews | None]:
    """Continuation of M lines at once: (M, n, d) values, the first point of each closed already.

    Returns (M, n, nq) configurations, (M, n) whether each closed, and the screws (with centres)
    of the M·n configurations in C order (``None`` when n = 1: the first points' are not kept).
    """
    m, n = values.shape[:2]
    q = np.empty((m, n, first.shape[1]))
    closed = np.zeros((m, n), dtype=bool)
    q[:, 0], closed[:, 0] = first, first_closed
    last = np.array(first)  # the last closed configuration of each line
    rows = np.arange(m) * n
    pieces = [] if n == 1 else [(rows, kinematics.screws(closer.model, first, centres=True))]
    for j in range(1, n):
        guess = np.array(last)
        if j >= 2:
            both = closed[:, j - 1] & closed[:, j - 2]
            if both.any():
                guess[both] = closer.predict(q[both, j - 2], q[both, j - 1])
        q[:, j], closed[:, j], js = closer.close(guess, last, values[:, j])
        pieces.append((rows + j, js))
        last[closed[:, j]] = q[closed[:, j], j]
    return q, closed, kinematics.gather(pieces, m * n) if pieces else None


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


def close_chains(closer: Closer, values: np.ndarray, reference: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, kinematics.JointScrews]:
    """Scattered (N, d) values in chain order, cut into chains of :data:`CHAIN` from row 0, closed
    by continuation: each chain's first sample from the reference pose, each next one from the
    last closed sample of its chain (from the reference when that fails); all chains step together.

    Returns (N, nq) configurations, (N,) whether each closed, and the screws (with centres) of
    the N configurations.
    """
    n = values.shape[0]
    starts = np.arange(0, n, CHAIN)
    q = np.empty((n, reference.size))
    closed = np.zeros(n, dtype=bool)
    last = np.broadcast_to(reference, (starts.size, reference.size)).copy()
    pieces = []
    for j in range(min(CHAIN, n)):
        chains = np.flatnonzero(starts + j < n)
        rows = starts[chains] + j
        fallback = np.broadcast_to(reference, (rows.size, reference.size))
        q[rows], closed[rows], js = closer.close(last[chains], fallback, values[rows])
        pieces.append((rows, js))
        ok = closed[rows]
        last[chains[ok]] = q[rows[ok]]
    return q, closed, kinematics.gather(pieces, n)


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
