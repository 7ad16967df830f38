"""The secant predictor of every continuation: the next configuration guessed from the last two.

A continuation closes configurations one after another along a path (a sweep, the points of a
grid line), each from its closed predecessor. Guessing the next one by continuing the last step,
q₂ + (q₂ − q₁), starts the closure on the curve instead of a step behind it, so that it needs
fewer iterations and keeps to the assembly it follows.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mechscrew import kinematics

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["secant"]


def secant(model: ClosedLoopModel, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """The configuration one more step on from ``q1`` (two steps back) and ``q2`` (one step back):
    q₂ + (q₂ − q₁), on the configuration manifold (Pinocchio's difference and integrate) where the
    model has quaternion or (cos, sin) coordinates, 2 q₂ − q₁ where its coordinates are a vector space.

    Args:
        model: The mechanism.
        q1: (nq,) configuration, or an (N, nq) stack of them.
        q2: The configurations one step later, of the same shape.

    Returns:
        The predicted configurations, of the same shape.
    """
    nq, nv = kinematics.sizes(model)
    if nq == nv:
        return 2.0 * q2 - q1
    if np.ndim(q2) == 1:
        return kinematics.integrate(model, q2, kinematics.difference(model, q1, q2))
    return np.stack([kinematics.integrate(model, b, kinematics.difference(model, a, b))
                     for a, b in zip(q1, q2, strict=True)]).reshape(np.shape(q2))
