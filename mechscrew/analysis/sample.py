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

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis import driver
from mechscrew.analysis.driver import CHUNK
from mechscrew.analysis.results import COUNTS, ConfiguredColumns
from mechscrew.closure.continuation import Closer
from mechscrew.exceptions import TrajectoryError
from mechscrew.io.progress import progress_bar
from mechscrew.utils import DEFAULT, Tolerances, one_thread, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["CHUNK", "Samples", "sample"]


@dataclass(frozen=True)
class Samples(ConfiguredColumns):
    """Result of :func:`sample`: one entry per configuration.

    Counts of configurations that could not be closed are −1, their margins and residuals
    NaN. A configuration taken as given (``close=False``) whose loops are open is not closed
    either (:attr:`open`), but keeps its residual and the counts of the network as given at
    it (not a pose of the mechanism: the reports leave them out).

    Besides the columns of :class:`~mechscrew.analysis.results.ConfiguredColumns` (``q``,
    ``closed``, ``residual``; the counts ``net_freedom``, ``redundant_constraints``, ``idle``,
    ``mobility``, ``locked_remaining``):

    Attributes:
        model: Model name.
        source: File it was read from.
        margin: Smallest kept singular value of the ranked network, relative [-].
        ambiguous: A rank decision was too close to call.
    """

    model: str
    source: str
    margin: np.ndarray
    ambiguous: np.ndarray


def sample(
    model: ClosedLoopModel,
    qs: np.ndarray,
    *,
    close: bool = False,
    order: int = 6,
    actuated: Sequence[str] = (),
    thresholds: Tolerances = DEFAULT,
    progress: bool = False,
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
        progress: Draw a progress bar on stderr when it is a terminal
            (:func:`mechscrew.io.progress.progress_bar`).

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
    closes = close and bool(model.loops or model.couplings)
    with one_thread():
        pipeline = driver.Setup(model, order, thresholds, tuple(actuated)).pipeline()
        n = stack.shape[0]
        q = np.array(stack)
        closed = np.ones(n, dtype=bool)
        if closes:
            # All at once first; whatever that leaves open, one by one (damped).
            q, closed = Closer(model, pipeline, (), True).each(stack)
        with progress_bar(n, progress, "analysing", "configuration") as advance:
            found = driver.evaluate(pipeline, q, closed, as_given=not close, open_counts=True, progress=advance)
    return Samples(
        model=model.name, source=model.source, q=readonly(q), closed=found.closed,
        **{key: getattr(found, key) for key in COUNTS}, margin=found.margin, residual=found.residual,
        ambiguous=found.ambiguous,
    )
