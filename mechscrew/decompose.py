"""Block structure of the motion network: loops that share no freedom are independent.

Row groups of ``M_N`` (λ rows per loop, one row per coupling) that share no joint
freedom give a block-diagonal ``M_N`` after permuting rows and columns: the connected
components of the loop–freedom incidence. Ranking the blocks separately costs
Σ O(block³) instead of O(size³), so a chain of loosely coupled loops costs linearly in
their number; freedoms in no loop are free and need no ranking at all. The singular
values of the whole matrix are the union of the blocks' singular values, so the rank
decided blockwise against the largest of them is the rank of the whole matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .graph import CouplingGraph
from .rank import Rank

__all__ = ["BatchedRanks", "Block", "Decomposition", "decompose", "rank_blocks", "rank_blocks_batched",
           "rank_matrices"]


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Block:
    """One independent block of ``M_N``.

    Attributes:
        loops: Loop (circuit) indices.
        couplings: Coupling indices.
        rows: Rows of ``M_N``.
        freedoms: Columns of ``M_N`` (freedoms).
        edges: Edges (joints) in the block's circuits and couplings.
    """

    loops: tuple[int, ...]
    couplings: tuple[int, ...]
    rows: np.ndarray
    freedoms: np.ndarray
    edges: np.ndarray


@dataclass(frozen=True)
class Decomposition:
    """Blocks of ``M_N`` and the freedoms that take part in no loop or coupling."""

    blocks: tuple[Block, ...]
    free: np.ndarray
    n_freedoms: int

    @property
    def largest(self) -> int:
        """Number of freedoms in the largest block."""
        return max((b.freedoms.size for b in self.blocks), default=0)


def decompose(
    graph: CouplingGraph, freedom_edge: np.ndarray, couplings: np.ndarray, order: int,
    loop_rows: list[int] | None = None,
) -> Decomposition:
    """Connected components of the loop/coupling–freedom incidence.

    Args:
        graph: Coupling graph (its circuit matrix gives the loops' edges).
        freedom_edge: (F,) edge of each freedom.
        couplings: (c, F) coupling equations.
        order: λ.
        loop_rows: Rows of each loop when they are not λ (a reduced network).
    """
    n_free = int(freedom_edge.size)
    loops, n_c = graph.n_loops, couplings.shape[0]
    groups = loops + n_c
    # Group × freedom incidence.
    in_loop = np.abs(graph.circuit[:, freedom_edge]) > 0  # (l, F)
    in_coupling = np.abs(couplings) > 0  # (c, F)
    incidence = np.vstack([in_loop, in_coupling]) if groups else np.zeros((0, n_free), dtype=bool)
    g_idx, f_idx = np.nonzero(incidence)
    # Bipartite graph: nodes 0..groups-1 are row groups, then freedoms.
    size = groups + n_free
    adjacency = coo_matrix((np.ones(g_idx.size), (g_idx, groups + f_idx)), shape=(size, size))
    _, labels = connected_components(adjacency, directed=False)
    used = np.zeros(n_free, dtype=bool)
    blocks = []
    for label in sorted(set(labels[:groups].tolist())):
        members = np.flatnonzero(labels[:groups] == label)
        block_loops = tuple(int(g) for g in members if g < loops)
        block_couplings = tuple(int(g - loops) for g in members if g >= loops)
        freedoms = np.flatnonzero(labels[groups:] == label)
        used[freedoms] = True
        counts = loop_rows if loop_rows is not None else [order] * loops
        starts = np.concatenate([[0], np.cumsum(counts)]).astype(int)
        rows = [np.arange(starts[k], starts[k + 1]) for k in block_loops]
        rows += [np.array([starts[-1] + c]) for c in block_couplings]
        edges = set(np.flatnonzero(np.any(np.abs(graph.circuit[list(block_loops)]) > 0, axis=0)).tolist()) \
            if block_loops else set()
        edges |= set(freedom_edge[freedoms].tolist())
        blocks.append(Block(
            block_loops, block_couplings, _readonly(np.concatenate(rows) if rows else np.zeros(0, dtype=int)),
            _readonly(freedoms), _readonly(np.array(sorted(edges), dtype=int)),
        ))
    return Decomposition(tuple(blocks), _readonly(np.flatnonzero(~used)), n_free)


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
    m_n: np.ndarray, decomposition: Decomposition, rank_tol: float, gap_tol: float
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
    result, ranks = _decide(sigmas, rank_tol, gap_tol)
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
    """

    rank: np.ndarray
    smallest_kept: np.ndarray
    largest_dropped: np.ndarray
    ambiguous: np.ndarray


def rank_matrices(matrices: list[np.ndarray], n: int, rank_tol: float, gap_tol: float) -> BatchedRanks:
    """Rank of block-diagonal matrices given by their stacked blocks (N, r_b, c_b), per matrix.

    Blocks of the same shape go through one SVD call; the rank is decided against the
    largest singular value of the whole matrix, as for the undecomposed matrix.
    """
    groups: dict[tuple[int, int], list[np.ndarray]] = {}
    for m in matrices:
        if m.shape[1] and m.shape[2]:
            groups.setdefault(m.shape[1:], []).append(m)
    sigmas = [np.linalg.svd(np.stack(ms, axis=1), compute_uv=False).reshape(n, -1) for ms in groups.values()]
    if not sigmas:
        return BatchedRanks(np.zeros(n, dtype=int), np.ones(n), np.zeros(n), np.zeros(n, dtype=bool))
    sigma = np.concatenate(sigmas, axis=1)  # (N, all singular values)
    peak = sigma.max(axis=1, keepdims=True)
    relative = np.where(peak > 0, sigma / np.where(peak > 0, peak, 1.0), 0.0)
    kept = relative > rank_tol
    rank_ = kept.sum(axis=1)
    smallest = np.where(kept, relative, np.inf).min(axis=1)
    smallest = np.where(np.isfinite(smallest), smallest, 1.0)
    largest = np.where(kept, 0.0, relative).max(axis=1)
    return BatchedRanks(rank_, smallest, largest, largest > gap_tol * smallest)


def rank_blocks_batched(
    stack: np.ndarray, decomposition: Decomposition, rank_tol: float, gap_tol: float
) -> BatchedRanks:
    """Ranks of stacked ``M_N`` matrices (N, rows, F): one batched SVD per block shape."""
    blocks = [stack[:, b.rows][:, :, b.freedoms] for b in decomposition.blocks if b.rows.size and b.freedoms.size]
    return rank_matrices(blocks, stack.shape[0], rank_tol, gap_tol)
