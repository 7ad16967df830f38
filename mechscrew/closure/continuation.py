"""Continuation: configurations closed one after another, each from its closed neighbour.

Every analysis that closes more than one configuration closes them with a :class:`Closer`, the
driven joints held at their values:

- a **path** (a sweep, :meth:`Closer.path`): each sample from the last one closed, or from the
  :func:`~mechscrew.closure.predictor.secant` prediction of the last two, one at a time;
- **grid lines** (a map, :func:`close_lines`): whole lines stepped together, each point from its
  closed predecessor or the secant prediction, in a stack;
- **chains** (scattered samples, :func:`close_chains`): fixed chains of :data:`CHAIN`
  neighbours stepped together, each sample from the last one closed in its chain;
- **independent** configurations (:meth:`Closer.each`): each from itself, in a stack.

A stack is closed by :func:`~mechscrew.closure.stack.close_stack` (driven joints set further
than one trust radius from the start reached in stages, :meth:`Closer.staged`); what it leaves
open is closed one at a time (:meth:`Closer.close_one`, :func:`mechscrew.close` without restarts).
Stacked closures return the screws (with centres) of the configurations they closed, so that
the analysis takes no other kinematics call.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.closure import damped_step
from mechscrew.closure.pose import close as close_loops
from mechscrew.closure.predictor import secant
from mechscrew.closure.stack import close_stack
from mechscrew.exceptions import ClosureError
from mechscrew.utils import CLOSURE_TOL
from urdf_ext import ClosedLoopModel

__all__ = ["CHAIN", "ONE_ITERATIONS", "Closer", "close_chains", "close_lines"]

#: Scattered samples in one continuation chain (their Morton order cut every CHAIN samples,
#: whatever the chunk size or the workers, so that the map does not depend on them). Measured
#: on 8,192 random 3-UPU samples: 16 closes and classifies them in ~375 µs a sample, 8 in ~400,
#: 64 in ~445 (the stacks are narrower) and each alone from the reference pose in ~430-490.
CHAIN = 16
#: Iteration limit of a configuration closed on its own after a neighbour's start (:meth:`Closer.close_one`).
ONE_ITERATIONS = 100


class Closer:
    """Closure of configurations with the driven joints held (stacked Gauss–Newton, then one at a time).

    Args:
        model: The mechanism.
        pipeline: Its pipeline (the stacked closure's loop-closure Jacobian).
        driven: The driven joints, held at the values each closure is given.
        do_close: Close the loops; without it the configurations are taken as given, with the
            driven values.
    """

    def __init__(self, model: ClosedLoopModel, pipeline: Pipeline, driven: tuple[str, ...], do_close: bool) -> None:
        self.model, self.pipeline, self.driven, self.do_close = model, pipeline, driven, do_close
        self.held = kinematics.velocity_indices(model, list(driven))
        self.needed = bool(model.loops or model.couplings)

    def set_values(self, q: np.ndarray, values: np.ndarray) -> np.ndarray:
        """(N, nq) configurations with the driven joints at (N, d) values."""
        return kinematics.set_joint_values(self.model, q, {name: values[:, i] for i, name in enumerate(self.driven)})

    def fixed(self, values: np.ndarray) -> dict[str, float]:
        """Driven joint → value [rad or m], from (d,) values."""
        return dict(zip(self.driven, (float(v) for v in values), strict=True))

    def predict(self, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
        """Secant predictor from q1 (two steps back) and q2 (one step back):
        :func:`~mechscrew.closure.predictor.secant`."""
        return secant(self.model, q1, q2)

    def close_one(self, guesses: Sequence[np.ndarray], values: np.ndarray | None, closure_tol: float = CLOSURE_TOL,
                  max_iterations: int = ONE_ITERATIONS) -> np.ndarray:
        """One configuration closed from the first of ``guesses`` (each (nq,)) that closes, with the
        driven joints at ``values`` (d,), or, without values, nothing held (each guess as it is).
        A guess equal to one tried already is not tried again. Without closure (``do_close``
        false), the first guess with the values.

        Raises:
            ClosureError: No guess closes (the first guess's error).
        """
        fixed = {} if values is None else self.fixed(values)
        starts = [kinematics.set_joint_values(self.model, g, fixed) if fixed else g for g in guesses]
        if not self.do_close:
            return starts[0]
        first: ClosureError | None = None
        for k, start in enumerate(starts):
            if any(np.array_equal(start, other) for other in starts[:k]):
                continue  # the same start closes the same way
            try:
                return np.array(close_loops(self.model, start, fixed or None, closure_tol=closure_tol, restarts=0,
                                            max_iterations=max_iterations).q)
            except ClosureError as err:
                first = first or err
        assert first is not None
        raise first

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
        for k in np.flatnonzero(~closed):
            try:
                q[k], closed[k] = self.close_one((start[k], fallbacks[k]), values[k]), True
            except ClosureError:
                q[k] = kinematics.set_joint_values(self.model, fallbacks[k], self.fixed(values[k]))
        missing = np.ones(q.shape[0], dtype=bool)
        for rows, _ in pieces:
            missing[rows] = False
        if missing.any():  # closed by the fallback, not closed, or closed as guessed: screws afresh
            pieces.append((np.flatnonzero(missing), kinematics.screws(self.model, q[missing], centres=True)))
        return q, closed, kinematics.gather(pieces, q.shape[0])

    def each(self, qs: np.ndarray, max_iterations: int = 60) -> tuple[np.ndarray, np.ndarray]:
        """Independent (N, nq) configurations, each closed from itself (nothing held): all in a stack
        first, what that leaves open one at a time (``max_iterations`` each). Returns the (N, nq)
        configurations (where nothing closed, where the stack left them) and (N,) whether each closed."""
        q, closed, _ = close_stack(self.pipeline, qs)
        for k in np.flatnonzero(~closed):
            try:
                q[k], closed[k] = self.close_one((qs[k],), None, max_iterations=max_iterations), True
            except ClosureError:
                continue
        return q, closed

    def path(self, values: np.ndarray, full: np.ndarray | None = None,
             progress: Callable[[int], None] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The samples of a path closed one after another, from the model's reference pose on.

        With driven joints, sample k has them at ``values[k]`` (N, d) and starts from the secant
        prediction of the last two samples when both closed (from the last one closed when that
        fails, or otherwise); with ``full`` (N, nq) given configurations, sample k is closed from
        ``full[k]`` (nothing held). Without closure (``do_close`` false) the samples are taken as
        given, with the driven values set on the last one.

        Returns:
            (N, nq) configurations (a sample that did not close: the last closed one with its
            driven values, or its given configuration) and (N,) whether each closed.
        """
        n = values.shape[0]
        q = np.empty((n, self.model.tree.nq))
        closed = np.zeros(n, dtype=bool)
        previous = np.array(self.model.q_ref)
        for k in range(n):
            guesses: tuple[np.ndarray, ...] = (previous,) if full is None else (full[k],)
            if self.do_close and self.driven and k >= 2 and closed[k - 1] and closed[k - 2]:
                # Secant predictor: continue the last step, so the closure starts on the curve.
                guesses = (self.predict(q[k - 2], q[k - 1]), previous)
            try:
                q[k] = self.close_one(guesses, values[k] if self.driven else None)
                closed[k] = True
                previous = q[k]
            except ClosureError:
                q[k] = kinematics.set_joint_values(self.model, previous, self.fixed(values[k])) if full is None \
                    else full[k]
            if progress is not None:
                progress(k + 1)
        return q, closed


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
