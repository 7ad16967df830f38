"""The one step rule of every loop closure: a damped minimum-norm step inside a trust region.

Closure solves r(x) = 0 for the velocity coordinates x of the free joints, in scaled units
(angles in rad, lengths divided by the model's characteristic length), so that one trust
radius fits every model. A step is Levenberg–Marquardt's in its minimum-norm (dual) form,

    dx = Jᵀ (J Jᵀ + μ I)⁻¹ r,

the smallest motion that removes the linearised error where the mechanism has mobility
(the held joints' columns are zero, so they stay held). Away from singular poses μ is a
tiny multiple of trace(J Jᵀ), which only regularises dependent rows (an over-constrained
loop's, whose errors are consistent): the step is Gauss–Newton's. Next to a singular pose
(a straight leg, a straight arm, a four-bar with collinear pins) that step grows like 1/σ
along the almost lost direction; there μ is raised until the step has the trust radius
(Moré's form of the method), and the radius follows how well the linear model predicted
the last step (:func:`next_radius`). A step is kept when it lowers the residual, or raises
it to less than :data:`NONMONOTONE` times the least reached (:func:`kept`; the radius then
shrinks, so this cannot cycle). Solvers of one configuration and of stacks share
:func:`damped_step`, :func:`kept`, :func:`gain_ratio` and :func:`next_radius`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.utils import TINY

__all__ = ["FLOOR", "MAX_RADIUS", "MIN_RADIUS", "NONMONOTONE", "RADIUS", "Step", "damped_step", "gain_ratio", "kept",
           "next_radius", "stages"]

#: The least damping, relative to trace(J Jᵀ) [-]: it regularises dependent rows, and damps only
#: singular values below about √FLOOR (3e-8) of the largest.
FLOOR = 1e-15
#: Starting trust radius of a closure [rad, or lengths / L]: a step beyond it leaves the
#: region where the loops' first-order model holds next to a singular pose.
RADIUS = 0.5
#: Largest trust radius [rad, or lengths / L].
MAX_RADIUS = 2.0
#: A trust radius below this has found no decrease: the loops are at a least-squares point
#: that does not close [rad, or lengths / L].
MIN_RADIUS = 1e-12
#: A step that raises the residual is kept while the residual stays below this many times the
#: least one reached [-] (and the radius shrinks): next to a singular pose Newton's step often
#: lands in the region where it converges fast through a higher residual, which a strictly
#: decreasing rule would refuse, and then crawl along the singular direction.
NONMONOTONE = 10.0
#: Newton iterations on the secular equation ‖dx(μ)‖ = radius at most, from μ = FLOOR, and the
#: relative error of the radius they stop at (Moré's choice: a step need not have the radius exactly).
_SECULAR = 30
_SECULAR_TOL = 0.1


@dataclass(frozen=True)
class Step:
    """Damped minimum-norm steps of a stack of linearised problems.

    Attributes:
        dx: (N, c) steps [scaled units].
        norm: (N,) their norms [scaled units].
        predicted: (N,) norm of the linearised residual left after each step, ‖r − J dx‖ [-].
        bounded: (N,) whether the trust radius bounded the step (μ raised above the floor).
    """

    dx: np.ndarray
    norm: np.ndarray
    predicted: np.ndarray
    bounded: np.ndarray


def damped_step(jac: np.ndarray, rhs: np.ndarray, radius: np.ndarray | float = np.inf) -> Step:
    """Damped minimum-norm steps dx = Jᵀ (J Jᵀ + μ I)⁻¹ r with ‖dx‖ ≤ radius, for a stack.

    Each problem first takes μ = :data:`FLOOR` · trace(J Jᵀ) (Gauss–Newton's step, with a
    regularisation of dependent rows); only the steps longer than their radius are solved
    again, on the eigendecomposition of J Jᵀ, with the μ that gives them the radius.

    Args:
        jac: (N, r, c) Jacobians of the residuals [scaled units].
        rhs: (N, r) residuals to remove [-].
        radius: Trust radius of each problem, (N,) or one for all [scaled units].

    Returns:
        The steps, their norms, the linearised residuals they leave and which were bounded.
    """
    jac_t = np.swapaxes(jac, 1, 2)
    gram = jac @ jac_t
    diagonal = np.einsum("nii->ni", gram)  # a writable view
    damping = FLOOR * diagonal.sum(axis=1) + TINY
    diagonal += damping[:, None]  # G + μ I, in place
    dual = np.linalg.solve(gram, rhs[..., None])
    diagonal -= damping[:, None]  # J Jᵀ again, for the bounded steps
    dx = (jac_t @ dual)[..., 0]
    norm = np.sqrt(np.einsum("nc,nc->n", dx, dx))
    predicted = damping * np.sqrt(np.einsum("nr,nr->n", dual[..., 0], dual[..., 0]))  # r − J dx = μ (G + μ I)⁻¹ r
    bounded = norm > radius
    if bounded.any():
        rows = np.flatnonzero(bounded)
        limit = np.broadcast_to(np.asarray(radius, dtype=float), norm.shape)[rows]
        dx[rows], predicted[rows] = _bounded(jac[rows], gram[rows], rhs[rows], limit, damping[rows])
        norm[rows] = np.linalg.norm(dx[rows], axis=1)
    return Step(dx, norm, predicted, bounded)


def _bounded(jac: np.ndarray, gram: np.ndarray, rhs: np.ndarray, radius: np.ndarray, floor: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Steps of norm ``radius`` (to :data:`_SECULAR_TOL`) and the linearised residuals they leave.

    With J Jᵀ = W Λ Wᵀ and b = Wᵀ r, dx(μ) = Jᵀ W (Λ + μ)⁻¹ b and ‖dx(μ)‖² = Σ λᵢ bᵢ² / (λᵢ + μ)²;
    μ is solved from ‖dx(μ)‖ = radius by Newton's method on 1/‖dx‖ (Hebden's form of the secular
    equation, concave in μ, so the iterates rise to the root from below)."""
    lam, w = np.linalg.eigh(gram)
    lam = np.maximum(lam, 0.0)
    b = np.einsum("nri,nr->ni", w, rhs)  # r in the eigenbasis of J Jᵀ
    weight = lam * b * b
    mu = np.array(floor)
    for _ in range(_SECULAR):
        denominator = lam + mu[:, None]
        length = np.sqrt(np.sum(weight / denominator**2, axis=1))
        going = np.abs(length - radius) > _SECULAR_TOL * radius  # each stops on its own: none depends on the stack
        if not going.any():
            break
        slope = -np.sum(weight / denominator**3, axis=1) / length  # d‖dx‖/dμ
        # Newton on φ(μ) = 1/‖dx(μ)‖ − 1/radius: Δμ = −φ/φ' = (‖dx‖ − radius)‖dx‖ / (−slope · radius)
        newton = np.maximum(mu + (length - radius) * length / (-slope * radius), floor)
        mu = np.where(going, newton, mu)
    coefficients = b / (lam + mu[:, None])
    dual = np.einsum("nri,ni->nr", w, coefficients)  # (J Jᵀ + μ I)⁻¹ r; held columns of J stay exactly 0 in Jᵀ
    dx = np.einsum("nrc,nr->nc", jac, dual)
    left = mu[:, None] * coefficients
    return dx, np.sqrt(np.einsum("ni,ni->n", left, left))


def kept(before: np.ndarray | float, after: np.ndarray | float, least: np.ndarray | float) -> np.ndarray:
    """Which steps are kept: those that lowered the residual norm, and those that raised it to less
    than :data:`NONMONOTONE` times the least norm reached so far (arrays of N, or scalars) [-].

    Args:
        before: Residual norms where the steps were taken [-].
        after: Residual norms reached [-].
        least: Least residual norms reached before the steps [-].
    """
    return np.logical_or(np.less(after, before), np.less(after, NONMONOTONE * least))


def gain_ratio(before: np.ndarray | float, after: np.ndarray | float, predicted: np.ndarray | float
               ) -> np.ndarray:
    """How much of the predicted decrease of the squared residual norm a step achieved [-]
    (−∞ where the linear model predicted none; arrays of N, or scalars).

    Args:
        before: Residual norms where the steps were taken [-].
        after: Residual norms reached [-].
        predicted: Norms the linear model predicted (:attr:`Step.predicted`) [-].
    """
    expected = np.subtract(before * before, predicted * predicted)
    positive = expected > 0.0
    return np.where(positive, (before * before - after * after) / np.where(positive, expected, 1.0), -np.inf)


def next_radius(radius: np.ndarray | float, ratio: np.ndarray | float, norm: np.ndarray | float,
                lowered: np.ndarray | bool) -> np.ndarray:
    """The trust radii after steps of ``norm`` with gain ``ratio`` [scaled units] (arrays of N, or scalars).

    A step that did not lower the residual (``lowered`` false) shrinks the radius to a quarter
    of the step; a poor one (ratio below 1/4) to half the step; a good one (above 3/4) that the
    radius bounded doubles it, up to :data:`MAX_RADIUS`. Steps well inside the radius leave it
    as it is, so that a solve away from singular poses never feels it.
    """
    out = np.where(lowered, np.where(ratio < 0.25, np.minimum(radius, 0.5 * norm), radius), 0.25 * norm)
    grow = np.logical_and(lowered, (ratio > 0.75) & (norm > 0.9 * out))
    return np.where(grow, np.minimum(2.0 * out, MAX_RADIUS), out)


def stages(jump: np.ndarray | float) -> np.ndarray:
    """Continuation stages for held joints that move by ``jump`` from where a closure starts [rad, or
    lengths / L]: one per :data:`RADIUS`, so that no stage asks the loops to follow a held joint
    further than one trust radius (a crank turned far from its start closes on the assembly of the
    start, not on whichever a long first step falls into)."""
    return np.maximum(np.ceil(np.asarray(jump, dtype=float) / RADIUS), 1.0).astype(int)
