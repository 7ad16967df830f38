"""Loop closure: Gauss–Newton (damped, minimum-norm) on the loop residuals."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from urdf_ext import ClosedLoopModel

from . import kinematics
from .exceptions import ClosureError, ConfigurationError

__all__ = ["CLOSURE_TOL", "Closure", "close", "residual_norm"]

#: A loop is closed when its scaled residual norm is below this [-].
CLOSURE_TOL = 1e-9


@dataclass(frozen=True)
class Closure:
    """A closed configuration.

    Attributes:
        q: Closed configuration (read-only).
        residual: Largest residual norm of any loop, scaled [-].
        iterations: Gauss–Newton iterations used.
    """

    q: np.ndarray
    residual: float
    iterations: int


def residual_norm(model: ClosedLoopModel, q: np.ndarray) -> tuple[float, str]:
    """Largest loop residual norm at ``q`` and the loop it belongs to (``""`` if none)."""
    per_owner = kinematics.loop_residuals(model, q).per_owner()
    if not per_owner:
        return 0.0, ""
    name = max(per_owner, key=lambda k: per_owner[k])
    return per_owner[name], name


def close(
    model: ClosedLoopModel,
    q_guess: np.ndarray,
    fixed: Mapping[str, float] | None = None,
    tol: float = CLOSURE_TOL,
    max_iterations: int = 60,
    restarts: int = 6,
) -> Closure:
    """Close every loop from ``q_guess``, holding the ``fixed`` joints at their values.

    Gauss–Newton stalls where the loops are at a fold (a four-bar with all pins
    collinear cannot lengthen to first order); it is then restarted from seeded random
    configurations near ``q_guess``.

    Args:
        model: The mechanism.
        q_guess: Starting configuration.
        fixed: Joint name → value [rad or m] of driven joints held fixed.
        tol: Residual tolerance (lengths scaled by the characteristic length) [-].
        max_iterations: Iteration limit of one attempt.
        restarts: Number of perturbed restarts after a failed attempt.

    Raises:
        ConfigurationError: ``fixed`` names an unknown joint.
        ClosureError: The loops cannot be closed; names the worst loop.
    """
    rng = np.random.default_rng(12345)
    try:
        return _close_once(model, q_guess, fixed, tol, max_iterations)
    except ClosureError as first:
        for attempt in range(restarts):
            start = kinematics.perturb(model, q_guess, rng, 0.2 * (attempt + 1))
            try:
                return _close_once(model, start, fixed, tol, max_iterations)
            except ClosureError:
                continue
        raise first


def _close_once(
    model: ClosedLoopModel,
    q_guess: np.ndarray,
    fixed: Mapping[str, float] | None = None,
    tol: float = CLOSURE_TOL,
    max_iterations: int = 60,
) -> Closure:
    fixed = dict(fixed or {})
    try:
        q = kinematics.set_joint_values(model, q_guess, fixed)
        held = set(kinematics.velocity_indices(model, list(fixed)))
    except (KeyError, ValueError) as err:
        raise ConfigurationError(
            model.source, str(err).strip("'"), "is not a one-freedom joint of the tree",
            "name a revolute or prismatic <joint> of the file",
        ) from err
    _, nv = kinematics.sizes(model)
    free = np.array([i for i in range(nv) if i not in held], dtype=int)
    result = kinematics.loop_residuals(model, q)
    norm = float(np.linalg.norm(result.residual)) if result.residual.size else 0.0
    for iteration in range(max_iterations + 1):
        if norm < tol or result.residual.size == 0:
            worst = max(result.per_owner().values(), default=0.0)
            q.setflags(write=False)
            return Closure(q, worst, iteration)
        if iteration == max_iterations or free.size == 0:
            break
        jacobian = result.jacobian[:, free]
        step, *_ = np.linalg.lstsq(jacobian, -result.residual, rcond=1e-12)
        dv = np.zeros(nv)
        accepted = False
        for _ in range(30):  # backtracking on the residual norm
            dv[free] = step
            candidate = kinematics.integrate(model, q, dv)
            trial = kinematics.loop_residuals(model, candidate)
            trial_norm = float(np.linalg.norm(trial.residual))
            if trial_norm < norm:
                q, result, norm, accepted = candidate, trial, trial_norm, True
                break
            step = step * 0.5
        if not accepted:
            break
    worst_name = max(result.per_owner().items(), key=lambda kv: kv[1])
    raise ClosureError(
        model.source, worst_name[0], worst_name[1],
        "check the loop's frames and axes, or start from another configuration with --q",
    )
