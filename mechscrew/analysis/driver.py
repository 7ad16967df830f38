"""The one analysis driver: closed configurations in, one row of counts per configuration out.

``sample``, ``sweep`` and ``map`` each close their configurations their own way
(:mod:`mechscrew.closure`), then hand them here:

- :class:`Setup` resolves the actuated joints into the pipeline's freedoms and gives the
  pipeline (:func:`~mechscrew.analysis.pipeline.pipeline_for`, made once per model and cached);
- :func:`evaluate` analyses the closed configurations in stacks of :data:`CHUNK`, marks those
  taken as given whose loops or couplings are open as not closed
  (:func:`~mechscrew.closure.as_given.given_closure`), fills −1 counts and NaN margins for
  what is not analysed, and returns read-only columns (:class:`Evaluated`).

The evaluation of a configuration does not depend on the others of its stack, so the stacks'
size changes no result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.actuation import actuated_freedoms
from mechscrew.analysis.distances import stack_distances
from mechscrew.analysis.pipeline import Pipeline, pipeline_for
from mechscrew.analysis.results import COUNTS, CountColumns
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.closure.as_given import given_closure
from mechscrew.utils import DEFAULT, Tolerances, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["CHUNK", "Evaluated", "Setup", "evaluate"]

#: Configurations analysed per stack (bounds the memory of one evaluation).
CHUNK = 4096


@dataclass(frozen=True)
class Setup:
    """How configurations are counted: small and picklable (the model pickles as its text).

    Attributes:
        model: The mechanism.
        order: λ, 6 or 3.
        thresholds: Rank thresholds.
        actuated: Joints locked for the actuation count (``locked_remaining``).
    """

    model: ClosedLoopModel
    order: int = 6
    thresholds: Tolerances = DEFAULT
    actuated: tuple[str, ...] = ()

    def pipeline(self) -> Pipeline:
        """The pipeline with the actuated joints' freedoms locked (made once per process and model).

        Raises:
            ConfigurationError: An actuated joint is unknown.
            PlanarityError: ``order == 3`` for a mechanism that is not planar.
        """
        names = pipeline_for(self.model, self.order, self.thresholds).names  # made once, cached
        locked = actuated_freedoms(self.model, self.actuated, names) if self.actuated else []
        return pipeline_for(self.model, self.order, self.thresholds, tuple(locked))


@dataclass(frozen=True, kw_only=True)
class Evaluated(CountColumns):
    """The counts of N configurations (−1 where not analysed, or open as given unless kept) and
    the rest of what :func:`evaluate` measures, read-only.

    Attributes:
        closed: (N,) closed: analysed, and not open as given.
        rank: (N,) rank of ``M_N``.
        margin: (N,) smallest kept singular value of the ranked network, relative [-]; NaN
            where not counted.
        locked_margin: (N,) the same with the actuated freedoms locked [-].
        residual: (N,) largest loop-closure error (scaled) [-] or, taken as given, coupling
            error [rad or m], whichever is larger; NaN where not analysed.
        ambiguous: (N,) a rank decision was too close to call.
        kept: (N,) distance of the nearest kept decision [rad, lengths / L] (with a tolerance).
        dropped: (N,) distance of the farthest dropped decision.
        change: (N,) change of the rank of ``M_N`` at the design tolerance.
    """

    closed: np.ndarray
    rank: np.ndarray
    margin: np.ndarray
    locked_margin: np.ndarray
    residual: np.ndarray
    ambiguous: np.ndarray
    kept: np.ndarray
    dropped: np.ndarray
    change: np.ndarray


def evaluate(pipeline: Pipeline, q: np.ndarray, closed: np.ndarray, *,
             screws: kinematics.JointScrews | None = None, tolerance: DesignTolerance | None = None,
             as_given: bool = False, open_counts: bool = False,
             progress: Callable[[int], None] | None = None) -> Evaluated:
    """Analyse the closed ones of N configurations.

    Args:
        pipeline: The pipeline (:meth:`Setup.pipeline`).
        q: (N, nq) configurations.
        closed: (N,) the configurations to analyse (closed, or taken as given).
        screws: Their N screws, with centres, when already taken (else taken here).
        tolerance: Measure the distances to the nearest other state (``kept``, ``dropped``,
            ``change``) at this design tolerance; without it they stay NaN and 0.
        as_given: The configurations were not closed: those whose loops or couplings are open
            (:func:`~mechscrew.closure.as_given.given_closure`) are not closed either, their
            residual kept.
        open_counts: Keep the counts, margins and ambiguity of those open as given (instead
            of −1, NaN and false).
        progress: Called with the number of configurations done, after each stack.
    """
    model = pipeline.model
    n = q.shape[0]
    ints = {key: np.full(n, -1, dtype=int) for key in (*COUNTS, "rank")}
    margin, locked_margin, residual = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    kept, dropped, change = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, dtype=int)
    ambiguous = np.zeros(n, dtype=bool)
    ok = np.array(closed, dtype=bool)
    check_given = as_given and bool(model.loops or model.couplings)
    for start in range(0, n, CHUNK):
        rows = start + np.flatnonzero(ok[start:start + CHUNK])
        if rows.size:
            js = screws.select(rows) if screws is not None else \
                kinematics.screws(model, q[rows], centres=tolerance is not None)
            result = pipeline.evaluate(js, spectra=tolerance is not None)
            found = result.residual
            given = np.ones(rows.size, dtype=bool)
            if check_given:
                found, given = given_closure(model, q[rows], result.residual)
            residual[rows] = found
            keep: np.ndarray = np.ones(rows.size, dtype=bool) if open_counts else given
            counted = rows[keep]
            for key in COUNTS:
                ints[key][counted] = np.asarray(getattr(result, key))[keep]
            ints["rank"][counted] = np.asarray(result.motion.rank)[keep]
            margin[counted], locked_margin[counted] = result.margin[keep], result.locked_margin[keep]
            ambiguous[counted] = np.asarray(result.ambiguous)[keep]
            if tolerance is not None:
                measured = stack_distances(pipeline, js, np.asarray(result.motion.blocks), tolerance, result.spectra)
                kept[counted], dropped[counted], change[counted] = (np.asarray(d)[keep] for d in measured)
            ok[rows] = given
        if progress is not None:
            progress(min(n, start + CHUNK))
    return Evaluated(
        closed=readonly(ok, bool), **{key: readonly(ints[key], int) for key in COUNTS},
        rank=readonly(ints["rank"], int), margin=readonly(margin), locked_margin=readonly(locked_margin),
        residual=readonly(residual), ambiguous=readonly(ambiguous, bool), kept=readonly(kept),
        dropped=readonly(dropped), change=readonly(change, int))

