"""Independent inputs: a set of exactly ``mobility`` joint freedoms that drive the mechanism.

The chosen freedoms determine every non-idle motion: their rates fix the motion up to
idle spins. None of them takes part in an idle motion (an actuator on a rod's spin drives
nothing). Joints the file declares independent come first, then joints attached to the
ground, where actuators sit; among equals, the freedom that adds the most.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mechscrew.utils import PART, TINY, UNIT_RANK

__all__ = ["independent_inputs"]


def _pivots(matrix: np.ndarray, count: int) -> list[int]:
    """``count`` columns of ``matrix`` (d, m) by column-pivoted QR: the largest residual norm first."""
    if count == 0 or matrix.size == 0:
        return []
    from scipy.linalg import qr  # imported on first use: a plain tree never needs it

    _, r, perm = qr(matrix, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(r))
    kept = int(np.sum(diagonal > UNIT_RANK * max(float(diagonal.max(initial=0.0)), TINY)))
    return [int(p) for p in perm[: min(count, kept)]]


def independent_inputs(
    blocks: Sequence[tuple[np.ndarray, np.ndarray]],
    free: np.ndarray,
    idle: np.ndarray,
    preference: np.ndarray,
    names: Sequence[str],
) -> tuple[str, ...]:
    """Freedoms whose rates determine every non-idle motion.

    Args:
        blocks: The null space of ``M_N`` block by block: (freedom indices, orthonormal basis
            (f_b, d_b)) of each block of loops sharing freedoms.
        free: Freedoms in no loop or coupling (each a motion of its own).
        idle: (F, idle) orthonormal basis of the idle motions (inside that null space).
        preference: (F,) weight of each freedom (larger is chosen first).
        names: Name of each freedom.

    Returns:
        ``mobility = F_N − idle`` freedom names, in freedom order.
    """
    in_idle = np.linalg.norm(idle, axis=1) > PART if idle.size else np.zeros(len(names), dtype=bool)
    free = np.asarray(free, dtype=int)
    # A free freedom outside every idle motion drives its own motion: an input, nothing to decide.
    chosen = [int(f) for f in free if not in_idle[f]]
    rows = np.unique(np.concatenate([*(np.asarray(f, dtype=int) for f, _ in blocks), free[in_idle[free]]])) \
        if blocks or np.any(in_idle[free]) else np.zeros(0, dtype=int)
    where = {int(f): i for i, f in enumerate(rows)}
    columns = [np.zeros((rows.size, 0))]
    for freedoms, basis in blocks:
        part = np.zeros((rows.size, basis.shape[1]))
        part[[where[int(f)] for f in freedoms]] = basis
        columns.append(part)
    for f in free[in_idle[free]]:
        unit = np.zeros((rows.size, 1))
        unit[where[int(f)], 0] = 1.0
        columns.append(unit)
    motions = np.hstack(columns)
    picked = _reduced(motions, idle[rows] if idle.size else np.zeros((rows.size, 0)), preference[rows])
    chosen += [int(rows[i]) for i in picked]
    return tuple(names[f] for f in sorted(chosen))


def _reduced(motions: np.ndarray, idle: np.ndarray, preference: np.ndarray) -> list[int]:
    """Rows of ``motions`` (F, d) that determine it modulo ``idle`` (F, i)."""
    mobility = motions.shape[1] - idle.shape[1]
    if mobility <= 0:
        return []
    # The non-idle motions: the part of the null space orthogonal to the idle span.
    rest = motions - idle @ (idle.T @ motions) if idle.size else motions
    u, _, _ = np.linalg.svd(rest, full_matrices=False)
    quotient = u[:, :mobility]  # (F, mobility)
    in_idle = np.linalg.norm(idle, axis=1) > PART if idle.size else np.zeros(motions.shape[0], dtype=bool)
    for allowed in (~in_idle, np.ones(motions.shape[0], dtype=bool)):
        candidates = np.flatnonzero(allowed)
        if candidates.size < mobility:
            continue
        weighted = (quotient[candidates] * preference[candidates, None]).T  # (mobility, candidates)
        picked = [int(candidates[i]) for i in _pivots(weighted, mobility)]
        if len(picked) == mobility and np.linalg.matrix_rank(quotient[picked], tol=UNIT_RANK) == mobility:
            return picked
    raise AssertionError("no set of freedoms drives the non-idle motions")  # the null space spans them
