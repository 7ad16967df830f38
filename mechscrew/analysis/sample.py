"""Independent configurations: a workspace grid, random poses, a data set of postures.

:func:`sample` analyses each configuration on its own through the one pipeline, in
stacks, with no transition search between them (that is :func:`mechscrew.analysis.sweep`, for
paths). With ``close=True`` each configuration is first closed on its own (Gauss–Newton
from it), and those that cannot be closed are marked. Without it the configurations are
analysed as given, and those whose loops or couplings are open (a scaled residual above
:data:`~mechscrew.closure.pose.CLOSURE_TOL`, the tolerance ``check`` holds a pose to:
:func:`mechscrew.closure.as_given.given_closure`, as sweeps and maps without closure) are marked
not closed (:attr:`Samples.open`), with their residual: they are no poses of the mechanism,
and the reports (:mod:`mechscrew.report.sample`) neither count them nor give their counts.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.actuation import actuated_freedoms
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.closure.as_given import given_closure, open_poses
from mechscrew.closure.pose import close as close_loops
from mechscrew.closure.stack import close_stack
from mechscrew.exceptions import ClosureError, TrajectoryError
from mechscrew.utils import DEFAULT, Tolerances, one_thread, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["CHUNK", "Samples", "sample"]

#: Configurations analysed per stack (bounds the memory of one call).
CHUNK = 4096


@dataclass(frozen=True)
class Samples:
    """Result of :func:`sample`: one entry per configuration.

    Counts of configurations that could not be closed are −1, their margins and residuals
    NaN. A configuration taken as given (``close=False``) whose loops are open is not closed
    either (:attr:`open`), but keeps its residual and the counts of the network as given at
    it (not a pose of the mechanism: the reports leave them out).

    Attributes:
        model: Model name.
        source: File it was read from.
        q: (N, nq) configurations analysed (closed when asked).
        closed: (N,) whether each closed (was closed, or is closed as given).
        net_freedom: F_N.
        redundant_constraints: C_N.
        idle: Idle freedoms.
        mobility: F_N − idle.
        locked_remaining: Non-idle motions left with the actuated joints locked.
        margin: Smallest kept singular value of the ranked network, relative [-].
        residual: Largest first-order loop-closure error (scaled) [-], or coupling error
            [rad or m], whichever is larger.
        ambiguous: A rank decision was too close to call.
    """

    model: str
    source: str
    q: np.ndarray
    closed: np.ndarray
    net_freedom: np.ndarray
    redundant_constraints: np.ndarray
    idle: np.ndarray
    mobility: np.ndarray
    locked_remaining: np.ndarray
    margin: np.ndarray
    residual: np.ndarray
    ambiguous: np.ndarray

    def __len__(self) -> int:
        return int(self.q.shape[0])

    @property
    def open(self) -> np.ndarray:
        """(N,) configurations analysed as given whose loops or couplings are open (a finite
        residual above the closure tolerance); those that could not be closed are not among them."""
        return open_poses(self.closed, self.residual)


def sample(
    model: ClosedLoopModel,
    qs: np.ndarray,
    *,
    close: bool = False,
    order: int = 6,
    actuated: Sequence[str] = (),
    thresholds: Tolerances = DEFAULT,
    progress: Callable[[int], None] | None = None,
) -> Samples:
    """Analyse independent configurations.

    Args:
        model: The mechanism.
        qs: (N, nq) configurations.
        close: Close each configuration's loops first (from itself); otherwise they are
            taken as given, and those that do not close are marked (``closed`` false,
            their residual and counts as given kept).
        order: λ, 6 or 3.
        actuated: Joints locked for the actuation count (``locked_remaining``).
        thresholds: Rank thresholds.
        progress: Called with the number of configurations done, when given.

    Raises:
        TrajectoryError: ``qs`` is not an (N, nq) array of finite values.
        PlanarityError: ``order == 3`` for a mechanism that is not planar.
    """
    nq, _ = kinematics.sizes(model)
    stack = np.asarray(qs, dtype=float)
    if stack.ndim != 2 or stack.shape[1] != nq:
        raise TrajectoryError("configurations", None, f"have shape {stack.shape}", f"give an (N, {nq}) array")
    if not np.all(np.isfinite(stack)):
        raise TrajectoryError("configurations", None, "contain NaN or inf", "give finite configurations")
    with one_thread():
        names = pipeline_for(model, order, thresholds).names  # made once, cached
        locked = actuated_freedoms(model, actuated, names) if actuated else []
        pipeline = pipeline_for(model, order, thresholds, tuple(locked))
        n = stack.shape[0]
        q = np.array(stack)
        closed = np.ones(n, dtype=bool)
        if close and (model.loops or model.couplings):
            # All at once first; whatever that leaves open, one by one (damped).
            q, closed, _ = close_stack(pipeline, stack)
            for k in np.flatnonzero(~closed):
                try:
                    q[k] = close_loops(model, stack[k], restarts=0).q
                    closed[k] = True
                except ClosureError:
                    closed[k] = False
        ints = {key: np.full(n, -1, dtype=int) for key in
                ("net_freedom", "redundant_constraints", "idle", "mobility", "locked_remaining")}
        margin, residual = np.full(n, np.nan), np.full(n, np.nan)
        ambiguous = np.zeros(n, dtype=bool)
        rows = np.flatnonzero(closed)
        for start in range(0, rows.size, CHUNK):
            chunk = rows[start:start + CHUNK]
            result = pipeline.evaluate(q[chunk])
            for key, array in ints.items():
                array[chunk] = getattr(result, key)
            margin[chunk], residual[chunk], ambiguous[chunk] = result.margin, result.residual, result.ambiguous
            if progress is not None:
                progress(int(min(start + CHUNK, rows.size)))
        if not close and (model.loops or model.couplings):
            residual, given = given_closure(model, q, residual)
            closed &= given
    return Samples(
        model=model.name, source=model.source, q=readonly(q), closed=readonly(closed, bool),
        net_freedom=readonly(ints["net_freedom"], int),
        redundant_constraints=readonly(ints["redundant_constraints"], int),
        idle=readonly(ints["idle"], int), mobility=readonly(ints["mobility"], int),
        locked_remaining=readonly(ints["locked_remaining"], int), margin=readonly(margin),
        residual=readonly(residual), ambiguous=readonly(ambiguous, bool),
    )

