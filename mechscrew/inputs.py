"""Independent inputs: a set of exactly ``mobility`` joint freedoms that drive the mechanism.

The chosen freedoms determine every non-idle motion: their rates fix the motion up to
idle spins. None of them takes part in an idle motion (an actuator on a rod's spin drives
nothing). Joints the file declares independent come first, then joints attached to the
ground, where actuators sit; among equals, the freedom that adds the most.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["independent_inputs"]


def _pivots(matrix: np.ndarray, count: int) -> list[int]:
    """Greedy column pivoting: ``count`` columns of ``matrix`` (d, m), the largest residual norm first."""
    residual = np.array(matrix, dtype=float)
    chosen: list[int] = []
    for _ in range(count):
        norms = np.linalg.norm(residual, axis=0)
        if chosen:
            norms[chosen] = -1.0
        best = int(np.argmax(norms))
        if norms[best] <= 1e-9:
            break
        chosen.append(best)
        direction = residual[:, best] / norms[best]
        residual -= np.outer(direction, direction @ residual)
    return chosen


def independent_inputs(
    motions: np.ndarray, idle: np.ndarray, preference: np.ndarray, names: Sequence[str]
) -> tuple[str, ...]:
    """Freedoms whose rates determine every non-idle motion.

    Args:
        motions: (F, F_N) orthonormal basis of the null space of ``M_N``.
        idle: (F, idle) orthonormal basis of the idle motions (inside that null space).
        preference: (F,) weight of each freedom (larger is chosen first).
        names: Name of each freedom.

    Returns:
        ``mobility = F_N − idle`` freedom names, in freedom order.
    """
    mobility = motions.shape[1] - idle.shape[1]
    if mobility <= 0:
        return ()
    # The non-idle motions: the part of the null space orthogonal to the idle span.
    rest = motions - idle @ (idle.T @ motions) if idle.size else motions
    u, sigma, _ = np.linalg.svd(rest, full_matrices=False)
    quotient = u[:, :mobility]  # (F, mobility)
    in_idle = np.linalg.norm(idle, axis=1) > 1e-6 if idle.size else np.zeros(motions.shape[0], dtype=bool)
    for allowed in (~in_idle, np.ones(motions.shape[0], dtype=bool)):
        candidates = np.flatnonzero(allowed)
        if candidates.size < mobility:
            continue
        weighted = (quotient[candidates] * preference[candidates, None]).T  # (mobility, candidates)
        picked = [int(candidates[i]) for i in _pivots(weighted, mobility)]
        if len(picked) == mobility and np.linalg.matrix_rank(quotient[picked], tol=1e-9) == mobility:
            return tuple(names[f] for f in sorted(picked))
    raise AssertionError("no set of freedoms drives the non-idle motions")  # the null space spans them
