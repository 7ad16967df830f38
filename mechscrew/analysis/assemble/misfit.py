"""The best assembly of made parts: least-squares loop closure over every joint coordinate.

For each sample the loops of the made mechanism are closed by Gauss–Newton on the sum of
squares of the scaled residuals ``[θ; p / L]`` of every loop (the metric: rotations in rad,
translations divided by the characteristic length L, the closure's metric everywhere), over
every joint coordinate, tree and loop joints alike. The coordinates that move the nominal
mechanism without error (its mobility and idle freedoms, the null space of the nominal
closure Jacobian, i.e. of ``M_N``) are held at the analysed pose: the misfit is that of the
mechanism assembled there. What remains is the misfit, per loop a rotation [rad] and a
translation [m] in the loop-joint frame, at the joint: the deformation or clearance the parts
must take up.

Every sample is solved on its own (its steps and its stop depend on nothing else in the
stack), so a stack split into chunks gives the same numbers, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.analysis.assemble import rigid
from mechscrew.analysis.assemble.chain import Chain
from mechscrew.utils import DEFAULT, Tolerances, readonly

__all__ = ["MAX_ITERATIONS", "REACH", "SETTLE", "STEP_TOL", "Misfit", "Nominal", "assemble_stack", "nominal"]

#: Gauss–Newton iterations at most [-]; an error of 1e-3 L closes to rounding in three or four.
MAX_ITERATIONS = 30
#: A sample is assembled when its last scaled step is below this [-].
STEP_TOL = 1e-13
#: A Gauss–Newton step below this leaves the next one below rounding [-]: read once more and stop.
SETTLE = 1e-7
#: Largest scaled coordinate change from the pose for a sample still counted in reach [-]: a
#: build that only closes this far from the pose is another assembly (or none).
REACH = 0.5


@dataclass(frozen=True)
class Nominal:
    """The nominal closure Jacobian's split at the pose.

    Attributes:
        rank: ``m``, the rank of ``M_N`` [-].
        moving: (n, m) orthonormal scaled coordinate directions the least squares use (those the
            nominal mechanism cannot move without error; the rest, its mobility, are held).
        stresses: (6L, C_N) orthonormal basis of the left null space of ``M_N`` in the scaled
            residual metric: the constraint directions no joint motion absorbs.
        singular_values: Singular values of the nominal Jacobian [-].
        chord: (m, 6L) the nominal least-squares step per residual: ``dz = −chord · r``.
    """

    rank: int
    moving: np.ndarray
    stresses: np.ndarray
    singular_values: np.ndarray
    chord: np.ndarray


@dataclass(frozen=True)
class Misfit:
    """The best assemblies of a stack of N builds.

    Attributes:
        residual: (N, 6L) scaled residuals ``[θ; p / L]`` per loop [rad, -].
        reached: (N,) whether the least squares converged within reach of the pose.
        iterations: (N,) Gauss–Newton iterations taken.
    """

    residual: np.ndarray
    reached: np.ndarray
    iterations: np.ndarray


def nominal(chain: Chain, tol: Tolerances = DEFAULT) -> Nominal:
    """The nominal closure Jacobian's ranges at the pose (ranked as the pipeline ranks)."""
    state = chain.start(1)
    parts = chain.made(np.zeros((1, len(chain.features), 6)))
    joint, a, error, remainder = chain.frames(parts, state)
    jac = chain.jacobian(joint, a, error, remainder)[0]
    u, s, vt = np.linalg.svd(jac)
    top = float(s.max(initial=0.0))
    rank = int(np.sum(s > tol.rank * max(top, 1e-300))) if top > 0 else 0
    # J V = U_m Σ_m on the moving directions: its least-squares inverse is Σ_m⁻¹ U_mᵀ.
    chord = u[:, :rank].T / s[:rank, None]
    return Nominal(rank, readonly(vt[:rank].T), readonly(u[:, rank:]), readonly(s), readonly(chord))


def assemble_stack(chain: Chain, split: Nominal, errors: np.ndarray) -> Misfit:
    """The best assembly of each build of a stack.

    The first step is the nominal Jacobian's (the same for every build: the errors move the
    joint frames by the order of the tolerance only); the next ones are Gauss–Newton's on the
    made mechanism's own Jacobian. A build whose last such step was below :data:`SETTLE` is
    read once more and kept (Gauss–Newton converges quadratically: its next step would be
    below rounding).

    Args:
        chain: The nominal mechanism.
        split: Its nominal Jacobian's ranges (:func:`nominal`).
        errors: (N, features, 6) feature errors ``[θ; t]`` [rad, m], features in ``chain.features`` order.

    Returns:
        The misfits, the samples reached and the iterations taken.
    """
    n = errors.shape[0]
    parts = chain.made(errors)
    state = chain.start(n)
    residual = np.zeros((n, 6 * chain.n_loops))
    iterations = np.zeros(n, dtype=int)
    travelled = np.zeros((n, split.rank))
    done = np.zeros(n, dtype=bool)
    settled = np.zeros(n, dtype=bool)
    open_ = np.arange(n)
    basis = split.moving
    for iteration in range(MAX_ITERATIONS + 1):
        if open_.size == 0:
            break
        mine = (parts[0][open_], parts[1][open_], parts[2][open_])
        joint, a, error, remainder = chain.frames(mine, state.select(open_))
        r = chain.residual(error)
        residual[open_] = r
        if split.rank == 0:
            done[open_] = True
            break
        final = settled[open_]
        done[open_[final]] = True
        if iteration == MAX_ITERATIONS:
            break
        keep = ~final
        open_, r = open_[keep], r[keep]
        if open_.size == 0:
            break
        if iteration == 0:
            dz = -rigid.per_row(r, split.chord.T)
        else:
            jac = chain.jacobian(joint[keep], a[keep], error[keep], remainder[keep]) @ basis  # (n, 6L, m)
            jac_t = np.swapaxes(jac, 1, 2)
            dz = -np.linalg.solve(jac_t @ jac, (jac_t @ r[..., None]))[..., 0]
        size = np.max(np.abs(dz), axis=1)
        small = size < STEP_TOL
        done[open_[small]] = True
        going = open_[~small]
        dz = dz[~small]
        travelled[going] += dz
        chain.step(state, going, rigid.per_row(dz, basis.T))
        iterations[going] += 1
        if iteration > 0:
            settled[going] = size[~small] < SETTLE
        far = np.max(np.abs(travelled[going]), axis=1) > REACH
        open_ = going[~far]
    return Misfit(readonly(residual), readonly(done, bool), readonly(iterations, int))
