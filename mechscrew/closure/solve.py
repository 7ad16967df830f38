"""The stacked loop-closure solver: damped minimum-norm steps in each configuration's trust region.

:func:`solve` closes a stack of configurations at once (:func:`mechscrew.closure.stack.close_stack`
gives it the stacked residuals). Each iteration linearises the loops at the configurations still
open, all in one kinematics call (a :class:`Residuals` model); judges the steps taken in the last
iteration on the residual norms read now (:class:`TrustRegion`: kept, or taken back to where
they were and linearised there again in the next iteration); and takes the damped step of
:mod:`mechscrew.closure.damped_step` from each configuration that is neither closed nor stuck.

One configuration is closed by :func:`mechscrew.closure.pose.close` with the same step rule
(:func:`~mechscrew.closure.damped_step.damped_step`, :func:`~mechscrew.closure.damped_step.kept`,
:func:`~mechscrew.closure.damped_step.gain_ratio`, :func:`~mechscrew.closure.damped_step.next_radius`)
on plain numbers: a stack of one here costs ~40 µs of bookkeeping an iteration, about a third
of a four-bar's whole iteration (and a sweep is nearly all closure).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from mechscrew import kinematics
from mechscrew.closure import damped_step

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["Linear", "Residuals", "TrustRegion", "advance", "solve"]


@dataclass(frozen=True)
class Linear:
    """What :meth:`Residuals.linearise` read at the n open configurations.

    Attributes:
        norm: (n,) residual norms [-].
        closed: (n,) whether each is within the closure tolerance there.
    """

    norm: np.ndarray
    closed: np.ndarray


class Residuals(Protocol):
    """The loops of a model as a solve sees them: linearised at a stack, and stepped from there.

    A model keeps what it linearised last: :meth:`step` and :meth:`settle` read it.
    """

    #: Whether a step is added to the coordinates (revolute and prismatic joints only).
    vector_space: bool

    def linearise(self, q: np.ndarray, iteration: int) -> Linear:
        """Linearise the loops at the (n, nq) open configurations ``q``, in the solve's ``iteration``."""

    def settle(self, rows: np.ndarray, done: np.ndarray, iteration: int) -> None:
        """The configurations ``rows`` (n,) last linearised; ``done`` (n,) those found closed there."""

    def step(self, keep: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Damped steps from the configurations last linearised where ``keep`` (n,), within ``radius``
        (k,): the (k, nv) velocity increments, the norms (k,) their linear model predicts [-] and
        their lengths (k,) [scaled units]."""


class TrustRegion:
    """Each configuration's trust region across the iterations of a closure.

    A configuration stepped in the last iteration is judged on the residual norm read at the
    start of this one (:func:`mechscrew.closure.damped_step.kept`): kept, or taken back to where it
    was (and linearised there again in the next iteration); the radius follows the step's gain.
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


def advance(model: ClosedLoopModel, q: np.ndarray, moving: np.ndarray, dv: np.ndarray, vector_space: bool) -> None:
    """Step the configurations ``q[moving]`` by the velocities ``dv`` (in place)."""
    if vector_space:  # revolute and prismatic coordinates: integrating is adding
        q[moving] += dv
    else:
        for k, index in enumerate(moving):
            q[index] = kinematics.integrate(model, q[index], dv[k])


def solve(model: ClosedLoopModel, residuals: Residuals, q: np.ndarray, max_iterations: int) -> np.ndarray:
    """Close the loops of the (N, nq) configurations ``q``, stepped in place, in ``max_iterations``
    iterations at most (the last one's steps are not judged); returns (N,) whether each closed.

    Configurations that do not close are left where their last step took them.
    """
    closed = np.zeros(q.shape[0], dtype=bool)
    open_ = np.arange(q.shape[0])
    trust = TrustRegion(q)
    for iteration in range(max_iterations + 1):
        if open_.size == 0:
            break
        linear = residuals.linearise(q[open_], iteration)
        back = trust.judge(open_, linear.norm)
        done = linear.closed & ~back
        closed[open_[done]] = True
        residuals.settle(open_, done, iteration)
        if np.all(done):
            break
        going = ~done & ~trust.exhausted(open_)
        keep = going & ~back
        moving = open_[keep]
        dv, predicted, length = residuals.step(keep, trust.radius[moving])
        trust.record(moving, linear.norm[keep], predicted, length)
        advance(model, q, moving, dv, residuals.vector_space)
        open_ = open_[going]
    return closed
