"""Numerical rank by SVD with a margin, for single or stacked matrices.

Stacks of small matrices take their singular values (and vectors) from the eigendecomposition of
the Gram matrix where that is exact enough (:data:`GRAM_RATIO`), half an SVD's time, and from the
SVD everywhere else (:func:`singular_values`, :func:`svd_stack`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mechscrew.utils import DEFAULT, Tolerances

if TYPE_CHECKING:
    from mechscrew.davies.decompose import Decomposition

__all__ = [
    "BatchedRanks",
    "Rank",
    "null_space",
    "rank",
    "rank_and_null_space",
    "rank_blocks",
    "rank_blocks_batched",
    "rank_matrices",
    "rank_values",
    "singular_values",
    "spectra_batched",
    "svd_stack",
    "gram_ratio",
    "Spectrum",
]

#: A matrix whose smallest singular value is at least this fraction of its largest takes its
#: singular values from the eigenvalues of its Gram matrix: their error is about n·ε·(σ_max/σ)²
#: relative (under 1e-8 here, n ≤ 30), far from any rank threshold; any other goes through the SVD.
GRAM_RATIO = 1e-3


def _gram(stack: np.ndarray) -> np.ndarray:
    """(N, k, k) Gram matrices of an (N, R, C) stack, k = min(R, C): M Mᵀ or Mᵀ M."""
    t = np.swapaxes(stack, 1, 2)
    return stack @ t if stack.shape[1] <= stack.shape[2] else t @ stack


def _exact(eigenvalues: np.ndarray, ratio: float) -> np.ndarray:
    """(N,) whether ascending Gram eigenvalues (N, k) give singular values to the accuracy of GRAM_RATIO."""
    return (eigenvalues[:, 0] >= ratio * ratio * eigenvalues[:, -1]) & (eigenvalues[:, -1] > 0.0)


def singular_values(stack: np.ndarray, ratio: float = GRAM_RATIO, gram: np.ndarray | None = None) -> np.ndarray:
    """(N, min(R, C)) singular values of an (N, R, C) stack, descending: from the Gram matrix's
    eigenvalues where the smallest is at least ``ratio`` of the largest, by SVD elsewhere
    (``gram``: the stack's Gram matrices (N, k, k), M Mᵀ or Mᵀ M, when already made)."""
    n, r, c = stack.shape
    if min(r, c) == 0:
        return np.zeros((n, 0))
    eigenvalues = np.linalg.eigvalsh(_gram(stack) if gram is None else gram)
    sigma = np.sqrt(np.maximum(eigenvalues[:, ::-1], 0.0))
    other = ~_exact(eigenvalues, ratio)
    if other.any():
        sigma[other] = np.linalg.svd(stack[other], compute_uv=False)
    return sigma


def svd_stack(stack: np.ndarray, ratio: float = GRAM_RATIO) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SVD of an (N, R, C) stack: every left singular vector u (N, R, R), the singular values
    σ (N, k) and the right vectors vᵀ (N, k, C) of them, k = min(R, C), descending.

    Where R ≤ C and the smallest singular value is at least ``ratio`` of the largest, u and σ
    come from the eigendecomposition of M Mᵀ and vᵀ = uᵀ M / σ; elsewhere from the SVD.
    """
    n, r, c = stack.shape
    k = min(r, c)
    if r > c or k == 0:
        u, sigma, vt = np.linalg.svd(stack, full_matrices=True)
        return u, sigma, vt[:, :k]
    eigenvalues, vectors = np.linalg.eigh(stack @ np.swapaxes(stack, 1, 2))
    u = np.ascontiguousarray(vectors[:, :, ::-1])
    sigma = np.sqrt(np.maximum(eigenvalues[:, ::-1], 0.0))
    exact = _exact(eigenvalues, ratio)
    vt = np.einsum("nrk,nrc->nkc", u, stack) / np.where(exact, sigma.T, 1.0).T[:, :, None]
    other = np.flatnonzero(~exact)
    if other.size:
        u[other], sigma[other], full = np.linalg.svd(stack[other], full_matrices=True)
        vt[other] = full[:, :k]
    return u, sigma, vt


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


def rank(matrix: np.ndarray, tol: Tolerances = DEFAULT) -> Rank:
    """Rank of one matrix, decided on its singular values."""
    if matrix.size == 0:
        return Rank(0, 1.0, 0.0, False)
    return _from_sigma(np.linalg.svd(matrix, compute_uv=False), tol.rank, tol.gap)


def null_space(matrix: np.ndarray, rank_value: int) -> np.ndarray:
    """Orthonormal basis (cols, cols − rank) of the right null space, given the rank."""
    cols = matrix.shape[1]
    if matrix.shape[0] == 0:
        return np.eye(cols)
    _, _, vt = np.linalg.svd(matrix)
    return np.ascontiguousarray(vt[rank_value:].T)


def rank_and_null_space(matrix: np.ndarray, tol: Tolerances = DEFAULT) -> tuple[Rank, np.ndarray]:
    """Rank of a matrix and an orthonormal basis of its right null space, from one SVD."""
    cols = matrix.shape[1]
    if matrix.size == 0:
        return Rank(0, 1.0, 0.0, False), np.eye(cols)
    _, sigma, vt = np.linalg.svd(matrix)
    result = _from_sigma(sigma, tol.rank, tol.gap)
    return result, np.ascontiguousarray(vt[result.rank :].T)


def _decide(sigmas: list[np.ndarray], rank_tol: float, gap_tol: float) -> tuple[Rank, list[int]]:
    peak = max((float(s[0]) for s in sigmas if s.size), default=0.0)
    if peak <= 0.0:
        return Rank(0, 1.0, 0.0, False), [0] * len(sigmas)
    ranks = [int(np.sum(s / peak > rank_tol)) for s in sigmas]
    kept = [float(s[r - 1]) / peak for s, r in zip(sigmas, ranks, strict=True) if r > 0]
    dropped = [float(s[r]) / peak for s, r in zip(sigmas, ranks, strict=True) if r < s.size]
    smallest = min(kept, default=1.0)
    largest = max(dropped, default=0.0)
    return Rank(sum(ranks), smallest, largest, largest > gap_tol * smallest), ranks


def rank_blocks(
    m_n: np.ndarray, decomposition: Decomposition, tol: Tolerances
) -> tuple[Rank, np.ndarray, list[int]]:
    """Rank of ``M_N``, an orthonormal basis (F, F − m) of its null space, and each block's rank."""
    sigmas, bases = [], []
    for block in decomposition.blocks:
        sub = m_n[np.ix_(block.rows, block.freedoms)]
        if sub.size:
            _, sigma, vt = np.linalg.svd(sub)
        else:
            sigma, vt = np.zeros(0), np.eye(block.freedoms.size)
        sigmas.append(sigma)
        bases.append(vt)
    result, ranks = _decide(sigmas, tol.rank, tol.gap)
    null = np.zeros((decomposition.n_freedoms, decomposition.n_freedoms - result.rank))
    column = 0
    for block, vt, r in zip(decomposition.blocks, bases, ranks, strict=True):
        part = vt[r:].T
        null[block.freedoms, column:column + part.shape[1]] = part
        column += part.shape[1]
    null[decomposition.free, column:column + decomposition.free.size] = np.eye(decomposition.free.size)
    return result, null, ranks


@dataclass(frozen=True)
class BatchedRanks:
    """Ranks of stacked matrices with their margins, as arrays (one entry per matrix).

    Attributes:
        rank: Number of singular values kept.
        smallest_kept: Smallest kept singular value relative to the largest (1 when none).
        largest_dropped: Largest dropped one relative to the largest (0 when none).
        ambiguous: The gap between kept and dropped values is too small to trust.
        blocks: (N, B) rank of each block of the block-diagonal matrix.
    """

    rank: np.ndarray
    smallest_kept: np.ndarray
    largest_dropped: np.ndarray
    ambiguous: np.ndarray
    blocks: np.ndarray

    def at(self, k: int) -> Rank:
        """The rank decision of matrix ``k``."""
        return Rank(int(self.rank[k]), float(self.smallest_kept[k]), float(self.largest_dropped[k]),
                    bool(self.ambiguous[k]))


def gram_ratio(tol: Tolerances) -> float:
    """The conditioning from which the Gram route is taken at these thresholds: far above the rank threshold."""
    return max(GRAM_RATIO, 10.0 * tol.rank)


def rank_matrices(matrices: list[np.ndarray], n: int, tol: Tolerances, floor: float = 0.0) -> BatchedRanks:
    """Rank of block-diagonal matrices given by their stacked blocks (N, r_b, c_b), per matrix.

    Blocks of the same shape go through one call of :func:`singular_values`; the rank is decided
    as :func:`rank_values` decides it.
    """
    groups: dict[tuple[int, int], list[int]] = {}
    for b, m in enumerate(matrices):
        if m.shape[1] and m.shape[2]:
            groups.setdefault(m.shape[1:], []).append(b)
    values = [np.zeros((n, 0))] * len(matrices)
    for shape, members in groups.items():
        sigma = singular_values(np.stack([matrices[b] for b in members], axis=1).reshape(-1, *shape), gram_ratio(tol))
        sigma = sigma.reshape(n, len(members), -1)  # (N, m, k)
        for c, b in enumerate(members):
            values[b] = sigma[:, c]
    return rank_values(values, n, tol, floor)


def rank_values(values: list[np.ndarray], n: int, tol: Tolerances, floor: float = 0.0) -> BatchedRanks:
    """Rank of block-diagonal matrices from each block's singular values (N, k_b), per matrix.

    The rank is decided against the largest singular value of the whole matrix, as for the
    undecomposed matrix, or against ``floor`` when that is larger (the size of columns
    eliminated before ranking); blocks with as many values are decided together.
    """
    groups: dict[int, list[int]] = {}
    for b, v in enumerate(values):
        if v.shape[1]:
            groups.setdefault(v.shape[1], []).append(b)
    per_block = np.zeros((n, len(values)), dtype=int)
    if not groups:
        return BatchedRanks(np.zeros(n, dtype=int), np.ones(n), np.zeros(n), np.zeros(n, dtype=bool), per_block)
    sigmas = {k: np.stack([values[b] for b in members], axis=1) for k, members in groups.items()}  # (N, m, k)
    peak = np.maximum(np.max([s.max(axis=(1, 2)) for s in sigmas.values()], axis=0), floor)  # (N,)
    scale = np.where(peak > 0, peak, 1.0)
    smallest, largest = np.ones(n), np.zeros(n)
    for k, members in groups.items():
        relative = np.where(peak[:, None, None] > 0, sigmas[k] / scale[:, None, None], 0.0)
        kept = relative > tol.rank
        per_block[:, members] = kept.sum(axis=2)
        smallest = np.minimum(smallest, np.where(kept, relative, np.inf).min(axis=(1, 2)))
        largest = np.maximum(largest, np.where(kept, 0.0, relative).max(axis=(1, 2)))
    rank_ = per_block.sum(axis=1)
    return BatchedRanks(rank_, smallest, largest, largest > tol.gap * smallest, per_block)


@dataclass(frozen=True)
class Spectrum:
    """The SVD of one block of stacked matrices (:func:`svd_stack`).

    Attributes:
        u: (N, R, R) every left singular vector.
        sigma: (N, k) singular values, descending, k = min(R, C).
        vt: (N, k, C) their right singular vectors.
    """

    u: np.ndarray
    sigma: np.ndarray
    vt: np.ndarray

    def select(self, rows: slice) -> Spectrum:
        """The spectra of some of the matrices."""
        return Spectrum(self.u[rows], self.sigma[rows], self.vt[rows])


def _whole(index: np.ndarray, size: int) -> bool:
    """Whether ``index`` takes all of an axis of ``size``, in order."""
    return index.size == size and bool(np.all(index == np.arange(size)))


def _blocks(stack: np.ndarray, decomposition: Decomposition) -> list[np.ndarray]:
    """Each block (N, r_b, c_b) of stacked matrices (the stack itself when one block is all of it)."""
    return [stack if _whole(b.rows, stack.shape[1]) and _whole(b.freedoms, stack.shape[2])
            else stack[:, b.rows[:, None], b.freedoms[None, :]] for b in decomposition.blocks]


def rank_blocks_batched(
    stack: np.ndarray, decomposition: Decomposition, tol: Tolerances
) -> BatchedRanks:
    """Ranks of stacked ``M_N`` matrices (N, rows, F): one batched SVD per block shape."""
    return rank_matrices(_blocks(stack, decomposition), stack.shape[0], tol)


def spectra_batched(stack: np.ndarray, decomposition: Decomposition, tol: Tolerances
                    ) -> tuple[BatchedRanks, tuple[Spectrum | None, ...]]:
    """Ranks of stacked ``M_N`` matrices as :func:`rank_blocks_batched` decides them, from each
    block's whole SVD (:func:`svd_stack`), which is returned with them (``None`` for an empty block)."""
    n = stack.shape[0]
    spectra = tuple(Spectrum(*svd_stack(block, gram_ratio(tol))) if block.shape[1] and block.shape[2] else None
                    for block in _blocks(stack, decomposition))
    values = [s.sigma if s is not None else np.zeros((n, 0)) for s in spectra]
    return rank_values(values, n, tol), spectra
