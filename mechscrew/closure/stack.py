"""Loop closure of many independent configurations at once: Gauss–Newton on stacks.

Each iteration takes the screws of every configuration still open in one stack, and solves
the linearised closure equations block by block of loops that share joints, with the rows
the pipeline ranks (each loop's constrained relative velocity in its own frame): the
reduced network is the loop-closure Jacobian. The step is the damped minimum-norm step of
:mod:`mechscrew.closure.damped_step` in each configuration's trust region (:class:`_Trust`): away
from singular poses plain Gauss–Newton, next to them bounded, and a step that does not
lower the residual is taken back. Configurations that do not converge here are left to
:func:`mechscrew.close` (the same step rule, with restarts), one by one.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.closure import damped_step
from mechscrew.closure.solve import Linear, solve
from mechscrew.utils import CLOSURE_TOL, readonly, renamed

__all__ = ["close_stack"]

#: Loop kinds whose centres meet (and, for universal joints, whose cross keeps its angle): closed
#: on their exact residuals with a Jacobian stacked from the tree's twists, when the pipeline has
#: no reduced network (a universal loop joint's constrained rows turn with it).
_POINT = frozenset({"universal", "spherical"})


#: Each pipeline's circuits, made once and dropped with it.
_CIRCUITS: weakref.WeakKeyDictionary[Pipeline, np.ndarray] = weakref.WeakKeyDictionary()


def _circuits(pipeline: Pipeline) -> np.ndarray:
    """(L, nv) +1 for the velocities moving each loop's successor side, −1 for its predecessor's
    (read-only, made once per pipeline)."""
    if pipeline not in _CIRCUITS:
        _CIRCUITS[pipeline] = _circuits_of(pipeline)
    return _CIRCUITS[pipeline]


def _circuits_of(pipeline: Pipeline) -> np.ndarray:
    tree = pipeline.model.tree
    out = np.zeros((len(pipeline.model.loops), tree.nv))
    for i, loop in enumerate(pipeline.model.loops):
        for body, sign in ((loop.successor_body, 1.0), (loop.predecessor_body, -1.0)):
            for joint in list(tree.supports[body])[1:]:  # the universe moves nothing
                start = tree.joints[joint].idx_v
                out[i, start:start + tree.joints[joint].nv] += sign
    return readonly(out)


class _Points:
    """Universal and spherical loop joints on the residuals of :func:`mechscrew.kinematics.loop_residuals`
    (centres apart / L, a1·R a2 − a1·a2), with a Jacobian stacked from the tree's twists: the
    :class:`~mechscrew.closure.solve.Residuals` of :func:`close_stack` when the pipeline has no
    reduced network (a universal loop joint's constrained rows turn with it)."""

    def __init__(self, pipeline: Pipeline, closure_tol: float, held: Sequence[int], centres: bool,
                 found: list[tuple[np.ndarray, kinematics.JointScrews]]) -> None:
        self.pipeline, self.closure_tol, self.centres, self.found = pipeline, closure_tol, centres, found
        nq, self.nv = kinematics.sizes(pipeline.model)
        self.vector_space = nq == self.nv
        self.free = np.ones(self.nv, dtype=bool)
        self.free[np.asarray(held, dtype=int)] = False
        self.js: kinematics.JointScrews | None = None
        self.r, self.jac = np.zeros((0, 0)), np.zeros((0, 0, 0))

    def linearise(self, q: np.ndarray, iteration: int) -> Linear:
        model, nv = self.pipeline.model, self.nv
        circuits = _circuits(self.pipeline)
        columns = self.pipeline.tree_columns
        self.js = js = kinematics.screws(model, q, centres=self.centres and iteration > 0)
        n = q.shape[0]
        twists = np.zeros((n, 6, nv))
        twists[:, :, columns] = js.twists[:, :, :columns.size]
        residuals, rows = [], []
        for i, loop in enumerate(model.loops):
            pred, succ = js.predecessor_frames[:, i], js.successor_frames[:, i]
            relative = twists * circuits[i][None, None, :]  # (n, 6, nv) of the successor side against the other
            omega, velocity = relative[:, :3], relative[:, 3:]
            x = succ[:, :3, 3]
            # The point's velocity v + ω × x, per column: v − x × ω.
            point = velocity - np.stack([x[:, 1, None] * omega[:, 2] - x[:, 2, None] * omega[:, 1],
                                         x[:, 2, None] * omega[:, 0] - x[:, 0, None] * omega[:, 2],
                                         x[:, 0, None] * omega[:, 1] - x[:, 1, None] * omega[:, 0]], axis=1)
            residuals.append((succ[:, :3, 3] - pred[:, :3, 3]) / js.length)
            rows.append(point / js.length)
            if loop.kind == "universal":
                assert loop.axis2 is not None
                a1 = pred[:, :3, :3] @ np.asarray(loop.axis, dtype=float)
                a2 = succ[:, :3, :3] @ np.asarray(loop.axis2, dtype=float)
                residuals.append((np.einsum("ni,ni->n", a1, a2) - float(loop.axis @ loop.axis2))[:, None])
                # d(a1·a2) = (ω_s − ω_p)·(a2 × a1)
                normal = np.cross(a2, a1)
                rows.append(np.einsum("ni,nij->nj", normal, omega)[:, None, :])
        self.r = np.concatenate(residuals, axis=1)
        self.jac = np.concatenate(rows, axis=1) * self.free[None, None, :]
        norm = np.linalg.norm(self.r, axis=1)
        return Linear(norm, norm < self.closure_tol)

    def settle(self, rows: np.ndarray, done: np.ndarray, iteration: int) -> None:
        assert self.js is not None
        _settle(self.found, rows, done, self.js, iteration, self.centres)

    def step(self, keep: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        step = damped_step.damped_step(self.jac[keep], -self.r[keep], radius)
        return step.dx, step.predicted, step.norm


class _Reduced:
    """Subgroup loop joints (R, P, C, S, planar, helical, weld) on each loop's constrained placement
    error, in the rows of the pipeline's reduced network (the loop-closure Jacobian), solved block
    by block of loops that share joints: the :class:`~mechscrew.closure.solve.Residuals` of
    :func:`close_stack` when the pipeline has a reduced network."""

    def __init__(self, pipeline: Pipeline, closure_tol: float, held: Sequence[int], centres: bool,
                 found: list[tuple[np.ndarray, kinematics.JointScrews]]) -> None:
        self.pipeline, self.closure_tol, self.centres, self.found = pipeline, closure_tol, centres, found
        assert pipeline.reduced is not None
        self.reduced = reduced = pipeline.reduced
        nq, self.nv = kinematics.sizes(pipeline.model)
        self.vector_space = nq == self.nv  # no quaternion or (cos, sin) coordinates
        self.scale = pipeline.column_scale[reduced.columns]
        # per reduced column: whether it moves (held columns take no part in the step)
        self.free = ~np.isin(pipeline.tree_columns[reduced.columns], np.asarray(held, dtype=int))
        self.js: kinematics.JointScrews | None = None
        self.errors: list[np.ndarray] = []

    def linearise(self, q: np.ndarray, iteration: int) -> Linear:
        self.js = js = kinematics.screws(self.pipeline.model, q, centres=self.centres and iteration > 0)
        self.errors = errors = _errors(self.pipeline, js)
        n = q.shape[0]
        worst = np.max([np.abs(e).max(axis=1) for e in errors], axis=0) if errors else np.zeros(n)
        norm = np.sqrt(sum(np.einsum("ni,ni->n", e, e) for e in errors)) if errors else np.zeros(n)
        # A first-order error: a margin below the exact residual's tolerance.
        return Linear(norm, worst < 0.1 * self.closure_tol)

    def settle(self, rows: np.ndarray, done: np.ndarray, iteration: int) -> None:
        assert self.js is not None
        _settle(self.found, rows, done, self.js, iteration, self.centres)

    def step(self, keep: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pipeline, reduced, js, errors = self.pipeline, self.reduced, self.js, self.errors
        assert js is not None
        twists = pipeline.scaled(js)[keep]
        blocks = reduced.blocks(twists, js.predecessor_frames[keep], pipeline.length, pipeline.centre)
        k = int(np.count_nonzero(keep))
        step = np.zeros((k, reduced.columns.size))
        predicted, length = np.zeros(k), np.zeros(k)
        for block, rows in zip(reduced.decomposition.blocks, blocks, strict=True):
            if rows.size == 0:
                continue
            rows = rows * self.free[block.freedoms]  # held columns take no part in the step
            rhs = np.concatenate([errors[i][keep] for i in block.loops if reduced.complements[i].shape[0]], axis=1)
            # The rows are the tree's part of each circuit: minus the loop joint's relative velocity.
            taken = damped_step.damped_step(rows, rhs, radius)
            step[:, block.freedoms] = taken.dx
            predicted += taken.predicted**2
            length += taken.norm**2
        dv = np.zeros((k, self.nv))
        dv[:, pipeline.tree_columns[reduced.columns]] = step * self.scale[None, :]
        return dv, np.sqrt(predicted), np.sqrt(length)


def _settle(found: list[tuple[np.ndarray, kinematics.JointScrews]], open_: np.ndarray, done: np.ndarray,
            js: kinematics.JointScrews, iteration: int, centres: bool) -> None:
    """Keep the screws of the open configurations found closed (taken at exactly them); with
    ``centres``, not from the first iteration, which read none."""
    if iteration > 0 or not centres:
        found.append((open_[done], js.select(done)))


def _errors(pipeline: Pipeline, js: kinematics.JointScrews) -> list[np.ndarray]:
    """Each loop's constrained placement error (N, r_i), in the rows of the reduced network."""
    assert pipeline.reduced is not None
    relative, position = kinematics.relative_placements(js)
    angle = kinematics.rotation_vector(relative)
    error = np.concatenate([angle, position], axis=-1)  # [θ; p/L], the order of the twists' [ω; v/L]
    return [error[:, i] @ complement.T for i, complement in enumerate(pipeline.reduced.complements)]


@renamed(tol="closure_tol")
def close_stack(pipeline: Pipeline, qs: np.ndarray, closure_tol: float = CLOSURE_TOL, max_iterations: int = 25,
                held: Sequence[int] = (), centres: bool = False
                ) -> tuple[np.ndarray, np.ndarray, list[tuple[np.ndarray, kinematics.JointScrews]]]:
    """Close the loops of every configuration of an (N, nq) stack from itself.

    Args:
        pipeline: The model's pipeline (spatial, no actuated loop freedom, no couplings,
            loop joints of the subgroup kinds; otherwise nothing is closed here).
        qs: Starting configurations.
        closure_tol: Closure tolerance on the largest scaled loop error [-].
        max_iterations: Gauss–Newton iterations at most.
        held: Velocity indices held at their starting values (driven joints): their
            columns are left out of every step.
        centres: Take the joint centres with the screws, from the second iteration on (a
            starting guess is rarely closed already: the first reads no centres).

    Returns:
        The configurations reached (N, nq), whether each closed (N,), and the screws taken at
        the closed ones (the last iteration's, at exactly those configurations) as pieces (row
        indices, screws) for :func:`mechscrew.kinematics.gather`: the analysis needs no other
        kinematics call there. With ``centres``, the configurations closed as given are not
        among the pieces.
    """
    model, reduced = pipeline.model, pipeline.reduced
    q = np.array(qs, dtype=float)
    found: list[tuple[np.ndarray, kinematics.JointScrews]] = []
    residuals: _Points | _Reduced
    # The error read on the loop's constrained rows vanishes exactly when a subgroup joint
    # (R, P, C, S, planar, helical, weld) closes; the other kinds are left to mechscrew.close.
    if reduced is None and not model.couplings and model.loops and all(loop.kind in _POINT for loop in model.loops):
        residuals = _Points(pipeline, closure_tol, held, centres, found)
    elif reduced is None or model.couplings or any(loop.kind not in kinematics.SUBGROUP for loop in model.loops):
        return q, np.zeros(q.shape[0], dtype=bool), found
    else:
        residuals = _Reduced(pipeline, closure_tol, held, centres, found)
    return q, solve(model, residuals, q, max_iterations), found
