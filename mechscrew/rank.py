"""Numerical rank by SVD with a margin, for single or stacked matrices."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "DEFAULT_GAP_TOL",
    "DEFAULT_RANK_TOL",
    "Rank",
    "null_space",
    "rank",
    "rank_and_null_space",
    "ranks",
]

#: Singular values below this fraction of the largest are zero.
DEFAULT_RANK_TOL = 1e-8
#: A result is ambiguous when largest dropped / smallest kept exceeds this ratio.
DEFAULT_GAP_TOL = 1e-6


@dataclass(frozen=True)
class Rank:
    """Rank of a matrix with its margin.

    Attributes:
        rank: Number of singular values kept.
        smallest_kept: Smallest kept singular value relative to the largest (1 when none).
        largest_dropped: Largest dropped singular value relative to the largest (0 when none).
        ambiguous: The gap between kept and dropped values is too small to trust.
    """

    rank: int
    smallest_kept: float
    largest_dropped: float
    ambiguous: bool


def _from_sigma(sigma: np.ndarray, rank_tol: float, gap_tol: float) -> Rank:
    if sigma.size == 0 or sigma[0] <= 0.0:
        return Rank(0, 1.0, 0.0, False)
    relative = sigma / sigma[0]
    r = int(np.sum(relative > rank_tol))
    kept = float(relative[r - 1]) if r > 0 else 1.0
    dropped = float(relative[r]) if r < relative.size else 0.0
    return Rank(r, kept, dropped, dropped > gap_tol * kept)


def rank(
    matrix: np.ndarray, rank_tol: float = DEFAULT_RANK_TOL, gap_tol: float = DEFAULT_GAP_TOL
) -> Rank:
    """Rank of one matrix, decided on its singular values."""
    if matrix.size == 0:
        return Rank(0, 1.0, 0.0, False)
    return _from_sigma(np.linalg.svd(matrix, compute_uv=False), rank_tol, gap_tol)


def ranks(
    stack: np.ndarray, rank_tol: float = DEFAULT_RANK_TOL, gap_tol: float = DEFAULT_GAP_TOL
) -> list[Rank]:
    """Ranks of stacked matrices (N, rows, cols) in one batched SVD."""
    if stack.shape[0] == 0:
        return []
    if stack.shape[1] == 0 or stack.shape[2] == 0:
        return [Rank(0, 1.0, 0.0, False) for _ in range(stack.shape[0])]
    sigma = np.linalg.svd(stack, compute_uv=False)
    return [_from_sigma(s, rank_tol, gap_tol) for s in sigma]


def null_space(matrix: np.ndarray, rank_value: int) -> np.ndarray:
    """Orthonormal basis (cols, cols − rank) of the right null space, given the rank."""
    cols = matrix.shape[1]
    if matrix.shape[0] == 0:
        return np.eye(cols)
    _, _, vt = np.linalg.svd(matrix)
    return np.ascontiguousarray(vt[rank_value:].T)


def rank_and_null_space(
    matrix: np.ndarray, rank_tol: float = DEFAULT_RANK_TOL, gap_tol: float = DEFAULT_GAP_TOL
) -> tuple[Rank, np.ndarray]:
    """Rank of a matrix and an orthonormal basis of its right null space, from one SVD."""
    cols = matrix.shape[1]
    if matrix.size == 0:
        return Rank(0, 1.0, 0.0, False), np.eye(cols)
    _, sigma, vt = np.linalg.svd(matrix)
    result = _from_sigma(sigma, rank_tol, gap_tol)
    return result, np.ascontiguousarray(vt[result.rank :].T)

