"""Loop closure of one configuration: damped minimum-norm steps in a trust region.

The step rule is :mod:`mechscrew.closure.damped_step`'s, the one the stacked closure takes: in
scaled units (rad, lengths divided by the characteristic length), Gauss–Newton's minimum-
norm step away from singular poses, a Levenberg–Marquardt step bounded by a trust radius
next to them, each step kept only if it lowers the residual.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.closure import damped_step
from mechscrew.exceptions import ClosureError, ConfigurationError
from mechscrew.utils import CLOSURE_AIM, CLOSURE_TOL, renamed
from urdf_ext import ClosedLoopModel

__all__ = ["CLOSURE_TOL", "Closure", "close", "residual_norm"]


@dataclass(frozen=True)
class Closure:
    """A closed configuration.

    Attributes:
        q: Closed configuration (read-only).
        residual: Largest residual norm of any loop, scaled [-].
        iterations: Steps tried (each one kinematics call).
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


@renamed(tol="closure_tol")
def close(
    model: ClosedLoopModel,
    q_guess: np.ndarray,
    fixed: Mapping[str, float] | None = None,
    closure_tol: float = CLOSURE_TOL,
    max_iterations: int = 60,
    restarts: int = 6,
) -> Closure:
    """Close every loop from ``q_guess``, holding the ``fixed`` joints at their values.

    Each step is the damped minimum-norm step of :mod:`mechscrew.closure.damped_step` (the
    held joints held, the others moved as little as the linearised loops need), inside
    a trust radius that gets the solve out of singular poses. Once below ``closure_tol`` it goes
    on while the steps lower the residual, down to :data:`~mechscrew.utils.CLOSURE_AIM`. Where the loops
    are exactly at a fold (a four-bar with all pins collinear cannot lengthen to first
    order, and the residual's gradient vanishes there) no local step helps: the solve is
    then restarted from seeded random configurations near ``q_guess``. Held joints set
    further than one trust radius from ``q_guess`` are reached by continuation, in
    :func:`~mechscrew.closure.damped_step.stages` (the assembly of the start is kept).

    Args:
        model: The mechanism.
        q_guess: Starting configuration.
        fixed: Joint name → value [rad or m] of driven joints held fixed.
        closure_tol: Residual tolerance (lengths scaled by the characteristic length) [-].
        max_iterations: Iteration limit of one attempt.
        restarts: Number of perturbed restarts after a failed attempt.

    Raises:
        ConfigurationError: ``fixed`` names an unknown joint.
        ClosureError: The loops cannot be closed; names the worst loop.
    """
    rng = np.random.default_rng(12345)
    try:
        return _close_continued(model, q_guess, fixed, closure_tol, max_iterations)
    except ClosureError as first:
        for attempt in range(restarts):
            start = kinematics.perturb(model, q_guess, rng, 0.2 * (attempt + 1))
            try:
                return _close_once(model, start, fixed, closure_tol, max_iterations)
            except ClosureError:
                continue
        raise first


def _close_continued(model: ClosedLoopModel, q_guess: np.ndarray, fixed: Mapping[str, float] | None, closure_tol: float,
                     max_iterations: int) -> Closure:
    """:func:`_close_once`, with held joints far from ``q_guess`` moved there in stages, each closed
    from the last; if a stage fails, straight from ``q_guess``."""
    try:
        here, there, unit = kinematics.held_values(model, q_guess, dict(fixed or {}))
    except (KeyError, ValueError):
        return _close_once(model, q_guess, fixed, closure_tol, max_iterations)  # raises the configuration error
    count = int(damped_step.stages(np.max(np.abs(there - here) / unit, initial=0.0)))
    names = list(fixed or {})
    q = np.asarray(q_guess, dtype=float)
    for stage in range(1, count):
        values = here + (stage / count) * (there - here)
        try:
            q = _close_once(model, q, dict(zip(names, (float(v) for v in values), strict=True)), closure_tol,
                            max_iterations).q
        except ClosureError:
            count = 1  # straight from q_guess instead
            q = np.asarray(q_guess, dtype=float)
            break
    try:
        return _close_once(model, q, fixed, closure_tol, max_iterations)
    except ClosureError:
        if count == 1:
            raise
        return _close_once(model, q_guess, fixed, closure_tol, max_iterations)


def _close_once(model: ClosedLoopModel, q_guess: np.ndarray, fixed: Mapping[str, float] | None, closure_tol: float,
                max_iterations: int) -> Closure:
    """One damped solve from ``q_guess`` (:func:`close` without stages or restarts; its arguments)."""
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
    scale = kinematics.velocity_scale(model)[free]  # scaled units (rad, lengths / L) to velocities
    result = kinematics.loop_residuals(model, q)
    norm = float(np.linalg.norm(result.residual)) if result.residual.size else 0.0
    radius, least = damped_step.RADIUS, norm
    iteration = 0
    for iteration in range(max_iterations + 1):
        if norm < min(closure_tol, CLOSURE_AIM) or result.residual.size == 0:
            break
        if iteration == max_iterations or free.size == 0 or radius < damped_step.MIN_RADIUS:
            break
        step = damped_step.damped_step(result.jacobian[None, :, free] * scale, -result.residual[None], radius)
        dv = np.zeros(nv)
        dv[free] = step.dx[0] * scale
        candidate = kinematics.integrate(model, q, dv)
        trial = kinematics.loop_residuals(model, candidate)
        trial_norm = float(np.linalg.norm(trial.residual))
        if norm < closure_tol and not trial_norm < norm:  # closed, and no step lowers the residual further
            break
        ratio = damped_step.gain_ratio(norm, trial_norm, float(step.predicted[0]))
        radius = float(damped_step.next_radius(radius, ratio, float(step.norm[0]), trial_norm < norm))
        if damped_step.kept(norm, trial_norm, least):
            q, result, norm = candidate, trial, trial_norm
            least = min(least, norm)
    if norm < closure_tol or result.residual.size == 0:
        worst = max(result.per_owner().values(), default=0.0)
        q.setflags(write=False)
        return Closure(q, worst, iteration)
    worst_name = max(result.per_owner().items(), key=lambda kv: kv[1])
    raise ClosureError(
        model.source, worst_name[0], worst_name[1],
        "check the loop's frames and axes, or start from another configuration", ClosureError.SOLVE,
    )
