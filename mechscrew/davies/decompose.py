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

from mechscrew.davies.graph import CouplingGraph
from mechscrew.utils import components, readonly

__all__ = ["Block", "Decomposition", "decompose"]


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
    # Bipartite graph: nodes 0..groups-1 are row groups, then freedoms; label each component
    # by its smallest node, so blocks come in the order of their first loop or coupling.
    labels = components(groups + n_free, g_idx, groups + f_idx)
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
            block_loops, block_couplings, readonly(np.concatenate(rows) if rows else np.zeros(0, dtype=int), int),
            readonly(freedoms, int), readonly(np.array(sorted(edges), dtype=int), int),
        ))
    return Decomposition(tuple(blocks), readonly(np.flatnonzero(~used), int), n_free)
