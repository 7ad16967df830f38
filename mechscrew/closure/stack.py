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
from typing import TYPE_CHECKING

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.closure import damped_step
from mechscrew.utils import CLOSURE_TOL, readonly

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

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


class _Trust:
    """Each configuration's trust region across the iterations of a stacked closure.

    A configuration stepped in the last iteration is judged on the residual norm read at the
    start of this one (:func:`mechscrew.closure.damped_step.kept`): kept, or taken back to where it was
    (and linearised there again in the next iteration); the radius follows the step's gain.
    """

    def __init__(self, q: np.ndarray) -> None:
        n = q.shape[0]
        self.q = q  # the stack's configurations, stepped in place
        self.previous = np.array(q)  # where each configuration was stepped from
        self.radius = np.full(n, damped_step.RADIUS)
        self.before = np.full(n, np.inf)  # residual norm where the last step was taken [-]
        self.least = np.full(n, np.inf)  # least residual norm reached [-]
        self.predicted = np.zeros(n)  # the norm its linear model predicted [-]
        self.length = np.zeros(n)  # its norm [scaled units]
        self.stepped = np.zeros(n, dtype=bool)  # whether q was stepped since its norm was last read

    def judge(self, open_: np.ndarray, norm: np.ndarray) -> np.ndarray:
        """Judge the steps of the open configurations on their residual norms ``norm`` (n,) read
        now; returns (n,) which were taken back (they take no step in this iteration)."""
        stepped = self.stepped[open_]
        if not stepped.any():
            return stepped
        rows = open_[stepped]
        after = norm[stepped]
        before = self.before[rows]
        accepted = damped_step.kept(before, after, self.least[rows])
        ratio = damped_step.gain_ratio(before, after, self.predicted[rows])
        self.radius[rows] = damped_step.next_radius(self.radius[rows], ratio, self.length[rows], after < before)
        back = rows[~accepted]
        self.q[back] = self.previous[back]
        self.least[rows[accepted]] = np.minimum(self.least[rows[accepted]], after[accepted])
        self.stepped[open_] = False
        rejected = np.zeros(open_.size, dtype=bool)
        rejected[np.flatnonzero(stepped)[~accepted]] = True
        return rejected

    def record(self, moving: np.ndarray, norm: np.ndarray, predicted: np.ndarray, length: np.ndarray) -> None:
        """Remember where the configurations ``moving`` are stepped from, before they are stepped."""
        self.previous[moving] = self.q[moving]
        self.before[moving], self.predicted[moving], self.length[moving] = norm, predicted, length
        self.least[moving] = np.minimum(self.least[moving], norm)
        self.stepped[moving] = True

    def exhausted(self, open_: np.ndarray) -> np.ndarray:
        """(n,) open configurations whose radius has collapsed: no step lowers their residual."""
        return self.radius[open_] < damped_step.MIN_RADIUS


def _close_points(pipeline: Pipeline, q: np.ndarray, tol: float, max_iterations: int, held: Sequence[int],
                  centres: bool) -> tuple[np.ndarray, np.ndarray, list[tuple[np.ndarray, kinematics.JointScrews]]]:
    """Gauss–Newton on stacks for universal and spherical loop joints, on the residuals of
    :func:`mechscrew.kinematics.loop_residuals` (centres apart / L, a1·R a2 − a1·a2)."""
    model = pipeline.model
    nq, nv = kinematics.sizes(model)
    closed = np.zeros(q.shape[0], dtype=bool)
    circuits = _circuits(pipeline)
    columns = pipeline.tree_columns
    free = np.ones(nv, dtype=bool)
    free[np.asarray(held, dtype=int)] = False
    open_ = np.arange(q.shape[0])
    found: list[tuple[np.ndarray, kinematics.JointScrews]] = []
    trust = _Trust(q)
    for iteration in range(max_iterations + 1):
        if open_.size == 0:
            break
        js = kinematics.screws(model, q[open_], centres=centres and iteration > 0)
        n = open_.size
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
        r = np.concatenate(residuals, axis=1)
        jac = np.concatenate(rows, axis=1) * free[None, None, :]
        norm = np.linalg.norm(r, axis=1)
        back = trust.judge(open_, norm)
        done = (norm < tol) & ~back
        _settle(closed, found, open_, done, js, iteration, centres)
        if np.all(done):
            break
        going = ~done & ~trust.exhausted(open_)
        keep = going & ~back
        step = damped_step.damped_step(jac[keep], -r[keep], trust.radius[open_[keep]])
        moving = open_[keep]
        trust.record(moving, norm[keep], step.predicted, step.norm)
        _advance(model, q, moving, step.dx, nq == nv)
        open_ = open_[going]
    return q, closed, found


def _settle(closed: np.ndarray, found: list[tuple[np.ndarray, kinematics.JointScrews]], open_: np.ndarray,
            done: np.ndarray, js: kinematics.JointScrews, iteration: int, centres: bool) -> None:
    """Mark the open configurations found closed, and keep their screws (taken at exactly them);
    with ``centres``, not from the first iteration, which read none."""
    closed[open_[done]] = True
    if iteration > 0 or not centres:
        found.append((open_[done], js.select(done)))


def _errors(pipeline: Pipeline, js: kinematics.JointScrews) -> list[np.ndarray]:
    """Each loop's constrained placement error (N, r_i), in the rows of the reduced network."""
    assert pipeline.reduced is not None
    relative, position = kinematics.relative_placements(js)
    angle = kinematics.rotation_vector(relative)
    error = np.concatenate([angle, position], axis=-1)  # [θ; p/L], the order of the twists' [ω; v/L]
    return [error[:, i] @ complement.T for i, complement in enumerate(pipeline.reduced.complements)]


def _advance(model: ClosedLoopModel, q: np.ndarray, moving: np.ndarray, dv: np.ndarray, vector_space: bool) -> None:
    """Step the configurations ``q[moving]`` by the velocities ``dv`` (in place)."""
    if vector_space:  # revolute and prismatic coordinates: integrating is adding
        q[moving] += dv
    else:
        for k, index in enumerate(moving):
            q[index] = kinematics.integrate(model, q[index], dv[k])


def close_stack(pipeline: Pipeline, qs: np.ndarray, tol: float = CLOSURE_TOL, max_iterations: int = 25,
                held: Sequence[int] = (), centres: bool = False
                ) -> tuple[np.ndarray, np.ndarray, list[tuple[np.ndarray, kinematics.JointScrews]]]:
    """Close the loops of every configuration of an (N, nq) stack from itself.

    Args:
        pipeline: The model's pipeline (spatial, no actuated loop freedom, no couplings,
            loop joints of the subgroup kinds; otherwise nothing is closed here).
        qs: Starting configurations.
        tol: Closure tolerance on the largest scaled loop error [-].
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
    closed = np.zeros(q.shape[0], dtype=bool)
    # The error read on the loop's constrained rows vanishes exactly when a subgroup joint
    # (R, P, C, S, planar, helical, weld) closes; the other kinds are left to mechscrew.close.
    if reduced is None and not model.couplings and model.loops and all(loop.kind in _POINT for loop in model.loops):
        return _close_points(pipeline, q, tol, max_iterations, held, centres)
    found: list[tuple[np.ndarray, kinematics.JointScrews]] = []
    if reduced is None or model.couplings or any(loop.kind not in kinematics.SUBGROUP for loop in model.loops):
        return q, closed, found
    open_ = np.arange(q.shape[0])
    nq, nv = kinematics.sizes(model)
    vector_space = nq == nv  # no quaternion or (cos, sin) coordinates
    scale = pipeline.column_scale[reduced.columns]
    free = ~np.isin(pipeline.tree_columns[reduced.columns], np.asarray(held, dtype=int))  # per reduced column
    trust = _Trust(q)
    for iteration in range(max_iterations + 1):
        if open_.size == 0:
            break
        js = kinematics.screws(model, q[open_], centres=centres and iteration > 0)
        errors = _errors(pipeline, js)
        worst = np.max([np.abs(e).max(axis=1) for e in errors], axis=0) if errors else np.zeros(open_.size)
        norm = np.sqrt(sum(np.einsum("ni,ni->n", e, e) for e in errors)) if errors else np.zeros(open_.size)
        back = trust.judge(open_, norm)
        done = (worst < 0.1 * tol) & ~back  # a first-order error: a margin below the exact residual's tolerance
        _settle(closed, found, open_, done, js, iteration, centres)
        if np.all(done):
            break
        going = ~done & ~trust.exhausted(open_)
        keep = going & ~back
        moving = open_[keep]
        twists = pipeline.scaled(js)[keep]
        blocks = reduced.blocks(twists, js.predecessor_frames[keep], pipeline.length, pipeline.centre)
        step = np.zeros((moving.size, reduced.columns.size))
        predicted, length = np.zeros(moving.size), np.zeros(moving.size)
        for block, rows in zip(reduced.decomposition.blocks, blocks, strict=True):
            if rows.size == 0:
                continue
            rows = rows * free[block.freedoms]  # held columns take no part in the step
            rhs = np.concatenate([errors[i][keep] for i in block.loops if reduced.complements[i].shape[0]], axis=1)
            # The rows are the tree's part of each circuit: minus the loop joint's relative velocity.
            taken = damped_step.damped_step(rows, rhs, trust.radius[moving])
            step[:, block.freedoms] = taken.dx
            predicted += taken.predicted**2
            length += taken.norm**2
        trust.record(moving, norm[keep], np.sqrt(predicted), np.sqrt(length))
        dv = np.zeros((step.shape[0], nv))
        dv[:, pipeline.tree_columns[reduced.columns]] = step * scale[None, :]
        _advance(model, q, moving, dv, vector_space)
        open_ = open_[going]
    return q, closed, found
