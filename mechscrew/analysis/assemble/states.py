"""Where the misfit goes: its split onto the self-stress states of the nominal pose.

The misfit of a best assembly lies (at first order exactly) in the left null space of ``M_N``,
the space of the self-stress states. That space is given a reduced basis, as ``check`` names
its redundancies: each state is relieved at one loop joint's constraint direction (its pivot:
1 there, 0 at the other states' pivots), searched loop by loop, translations first. A state
read as a wrench at each loop joint (the moment pairs with the rotation misfit, the force
with the translation misfit) is carried by the loop joints where it is not zero and by every
tree joint through which those wrenches do not cancel.

A build's misfit ``r`` is written ``r = Σ c_k b_k`` (least squares on the basis); the share of
state ``k`` is its part of ``Σ_k c_k² ‖b_k‖²`` over all builds (the shares add up to 1; for an
orthogonal basis they split the misfit variance exactly).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.analysis.assemble.chain import Chain
from mechscrew.davies.screws import ScrewAxis
from mechscrew.davies.stresses import pivoted_basis, readable_axis
from mechscrew.utils import readonly

__all__ = ["StateBasis", "state_basis"]

#: A state's entry below this fraction of its largest is zero [-].
_ZERO = 1e-8


@dataclass(frozen=True)
class StateBasis:
    """A reduced basis of the self-stress states, in the scaled residual coordinates.

    Attributes:
        vectors: (6L, C_N) the states, one column each, of unit norm.
        pivots: The loop each state is relieved at.
        joints: The joints carrying each state.
        kinds: ``force``, ``couple`` or ``wrench`` of each state's wrench at its pivot.
        axes: Its Poinsot axis there (world frame, at the nominal pose).
    """

    vectors: np.ndarray
    pivots: tuple[str, ...]
    joints: tuple[tuple[str, ...], ...]
    kinds: tuple[str, ...]
    axes: tuple[ScrewAxis, ...]

    def coefficients(self, residual: np.ndarray) -> np.ndarray:
        """(N, C_N) each build's misfit ``residual`` (N, 6L) on the states, times their norms (1)."""
        if self.vectors.shape[1] == 0:
            return np.zeros((residual.shape[0], 0))
        solution, *_ = np.linalg.lstsq(self.vectors, residual.T, rcond=None)
        return np.asarray(solution.T)


def state_basis(chain: Chain, stresses: np.ndarray, tree_names: dict[int, str]) -> StateBasis:
    """The reduced self-stress basis of a nominal mechanism.

    Args:
        chain: The nominal mechanism.
        stresses: (6L, C_N) orthonormal basis of the left null space of ``M_N``.
        tree_names: Pinocchio joint index → name of the tree joint it belongs to.
    """
    if stresses.shape[1] == 0:
        return StateBasis(np.zeros((stresses.shape[0], 0)), (), (), (), ())
    loops = stresses.shape[0] // 6  # pivots searched per loop, translations first
    basis, pivots = pivoted_basis(stresses, [6 * i + c for i in range(loops) for c in (3, 4, 5, 0, 1, 2)])
    basis = basis / np.linalg.norm(basis, axis=0)
    frames = chain.loop_frames()  # (L, 4, 4) loop-joint frames, nominal pose
    length = chain.length
    names, carried, kinds, axes = [], [], [], []
    for k in range(basis.shape[1]):
        block = basis[:, k].reshape(-1, 6)
        wrenches = np.zeros((chain.n_loops, 6))  # [f; m at the world origin] of each loop joint
        for i in range(chain.n_loops):
            rotation, origin = frames[i, :3, :3], frames[i, :3, 3]
            force = rotation @ (block[i, 3:] / length)
            wrenches[i] = np.concatenate([force, rotation @ block[i, :3] + np.cross(origin, force)])
        size = np.abs(block).max()
        joints = [chain.loop_names[i] for i in range(chain.n_loops) if np.abs(block[i]).max() > _ZERO * size]
        net = chain.signs.T @ wrenches  # (J, 6) the wrench through each Pinocchio joint
        scale = float(np.abs(wrenches[:, :3]).max() * length + np.abs(wrenches[:, 3:]).max()) or 1.0
        loads = np.abs(net[:, :3]).max(axis=1) * length + np.abs(net[:, 3:]).max(axis=1)
        through = [tree_names[j] for j in range(1, chain.n_joints) if j in tree_names and loads[j] > _ZERO * scale]
        ordered = list(dict.fromkeys(through + joints))
        pivot = pivots[k] // 6
        kind, axis = readable_axis(wrenches[pivot], length, chain.centre)
        names.append(chain.loop_names[pivot])
        carried.append(tuple(ordered))
        kinds.append(kind)
        axes.append(axis)
    return StateBasis(readonly(basis), tuple(names), tuple(carried), tuple(kinds), tuple(axes))
