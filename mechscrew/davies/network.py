"""Davies motion and action networks, assembled from joint screws and the graph.

Motion side: ``M_D`` (λ × F) holds one unit twist per freedom; ``M_N`` (λl × F) places
them by the circuit matrix B, and coupling equations add one row each.
Action side: ``A_D`` (λ × C) holds one unit wrench per joint constraint; ``A_N`` (λk × C)
places them by the cutset matrix Q, and each coupling adds one column (the generalized
force it transmits between its two joints). The reduced motion network, ranked in place of
``M_N`` where every loop freedom can be eliminated, is :mod:`mechscrew.davies.reduced`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.davies.graph import CouplingGraph
from mechscrew.davies.screws import reciprocal_basis, reciprocity
from mechscrew.utils import readonly

__all__ = ["ActionBlock", "ActionNetwork", "MotionNetwork", "action", "constraint_wrenches", "motion", "motion_stack"]


@dataclass(frozen=True)
class MotionNetwork:
    """Motion side.

    Attributes:
        M_D: (λ, F) unit twists, one column per freedom.
        M_N: (λl + couplings, F) network matrix.
        freedom_edge: (F,) edge position of each freedom.
    """

    M_D: np.ndarray
    M_N: np.ndarray
    freedom_edge: np.ndarray


@dataclass(frozen=True)
class ActionBlock:
    """One independent block of ``A_N``: the cutset rows of some tree joints and the columns
    that reach them.

    Attributes:
        tree_edges: Tree edges whose cutsets give the rows (λ rows each).
        columns: Columns of ``A_N`` (constraint columns, then C + coupling index).
        matrix: (λ · |tree_edges|, |columns|) the block.
    """

    tree_edges: np.ndarray
    columns: np.ndarray
    matrix: np.ndarray


@dataclass(frozen=True)
class ActionNetwork:
    """Action side, block by block.

    ``A_N`` is block diagonal after permutation: a joint on no loop and in no coupling has
    its constraint columns in its own cutset's rows alone (an orthonormal block, rank
    = its column count); the joints of each block of ``M_N`` form one block of ``A_N``.

    Attributes:
        A_D: (λ, C) unit constraint wrenches, one column per constraint (orthonormal per joint).
        constraint_edge: (C + couplings,) edge position of each column (−1 for coupling columns).
        blocks: The blocks that need ranking.
        alone: Number of columns in joints' own blocks (all independent).
        n_rows: Rows of the whole ``A_N`` (λk).
    """

    A_D: np.ndarray
    constraint_edge: np.ndarray
    blocks: tuple[ActionBlock, ...]
    alone: int
    n_rows: int

    @property
    def n_columns(self) -> int:
        """Columns of ``A_N``: C + couplings."""
        return int(self.constraint_edge.size)

    @property
    def A_N(self) -> np.ndarray:  # noqa: N802 - the dissertation's symbol
        """The whole (λk, C + couplings) matrix, assembled (for small models and tests)."""
        order = self.A_D.shape[0]
        out = np.zeros((self.n_rows, self.n_columns))
        edges = self.constraint_edge
        covered = np.zeros(self.n_columns, dtype=bool)
        for block in self.blocks:
            rows = (block.tree_edges[:, None] * order + np.arange(order)[None, :]).reshape(-1)
            out[np.ix_(rows, block.columns)] = block.matrix
            covered[block.columns] = True
        for c in np.flatnonzero(~covered):
            e = int(edges[c])
            out[e * order:(e + 1) * order, c] = self.A_D[:, c]
        return out


def motion(
    graph: CouplingGraph, twists: np.ndarray, freedom_edge: np.ndarray, couplings: np.ndarray
) -> MotionNetwork:
    """Assemble ``M_N``.

    Args:
        graph: Coupling graph.
        twists: (λ, F) unit twists (scaled units).
        freedom_edge: (F,) edge position of each freedom.
        couplings: (c, F) coupling equations on the freedom rates.
    """
    weights = graph.circuit[:, freedom_edge]  # (l, F)
    blocks = weights[:, None, :] * twists[None, :, :]  # (l, λ, F)
    order, n_free = twists.shape
    m_n = np.vstack([blocks.reshape(weights.shape[0] * order, n_free), couplings.reshape(couplings.shape[0], n_free)])
    return MotionNetwork(
        readonly(twists), readonly(m_n), readonly(freedom_edge, int)
    )


def constraint_wrenches(
    twists: np.ndarray, freedom_edge: np.ndarray, n_edges: int
) -> tuple[np.ndarray, np.ndarray]:
    """Unit constraint wrenches of every joint: the reciprocal of its freedoms.

    Returns:
        (λ, C) wrenches and (C,) the edge position of each.
    """
    order = twists.shape[0]
    columns, owners = [], []
    for e in range(n_edges):
        basis = reciprocal_basis(twists[:, freedom_edge == e], order)
        columns.append(basis)
        owners.extend([e] * basis.shape[1])
    wrenches = np.hstack(columns) if columns else np.zeros((order, 0))
    return wrenches, np.array(owners, dtype=int)


def action(
    graph: CouplingGraph,
    twists: np.ndarray,
    freedom_edge: np.ndarray,
    couplings: np.ndarray,
    groups: list[tuple[np.ndarray, tuple[int, ...]]] | None = None,
) -> ActionNetwork:
    """Assemble ``A_N`` block by block from the same twists the motion side uses.

    Args:
        graph: Coupling graph.
        twists: (λ, F) unit twists (scaled units).
        freedom_edge: (F,) edge position of each freedom.
        couplings: (c, F) coupling equations on the freedom rates.
        groups: (edges, couplings) of each block of ``M_N``; ``None`` makes one block of
            every joint in a loop or coupling.
    """
    order = twists.shape[0]
    n_edges, k = len(graph.edge_names), graph.n_tree
    wrenches, owners = constraint_wrenches(twists, freedom_edge, n_edges)
    n_wrench = wrenches.shape[1]
    forces = np.zeros((order, twists.shape[1]))
    if couplings.shape[0]:
        # Generalized force of each freedom as a wrench: G with twistᵀ P G = I per joint.
        p = reciprocity(order)
        for f in np.flatnonzero(np.any(couplings != 0.0, axis=0)):
            joint = np.flatnonzero(freedom_edge == freedom_edge[f])
            g = np.linalg.pinv(twists[:, joint].T @ p)
            forces[:, f] = g[:, list(joint).index(f)]
    if groups is None:
        in_loops = np.flatnonzero(np.any(np.abs(graph.circuit) > 0, axis=0))
        coupled = freedom_edge[np.any(couplings != 0, axis=0)] if couplings.size else np.zeros(0, dtype=int)
        edges = np.union1d(in_loops, coupled).astype(int)
        groups = [(edges, tuple(range(couplings.shape[0])))] if edges.size or couplings.shape[0] else []
    by_edge: dict[int, list[int]] = {}
    for c, e in enumerate(owners.tolist()):
        by_edge.setdefault(e, []).append(c)
    blocks = []
    covered = 0
    for edges, block_couplings in groups:
        edges = np.asarray(edges, dtype=int)
        tree = edges[edges < k]
        columns = np.array([c for e in edges.tolist() for c in by_edge.get(e, [])], dtype=int)
        weights = graph.cut_weights(tree, owners[columns])  # (|T|, cols)
        matrix = (weights[:, None, :] * wrenches[:, columns][None, :, :]).reshape(tree.size * order, columns.size)
        if block_couplings:
            coupled = couplings[list(block_couplings)]  # (b, F)
            per_cut = graph.cut_weights(tree, freedom_edge)  # (|T|, F)
            extra = np.einsum("kf,lf,cf->klc", per_cut, forces, coupled).reshape(tree.size * order, -1)
            matrix = np.hstack([matrix, extra])
            columns = np.concatenate([columns, n_wrench + np.array(block_couplings, dtype=int)])
        covered += columns.size
        blocks.append(ActionBlock(readonly(tree, int), readonly(columns, int), readonly(matrix)))
    owners_all = np.concatenate([owners, -np.ones(couplings.shape[0], dtype=int)])
    alone = n_wrench + couplings.shape[0] - covered
    return ActionNetwork(readonly(wrenches), readonly(owners_all, int), tuple(blocks), alone, order * k)


def motion_stack(graph: CouplingGraph, twists: np.ndarray, freedom_edge: np.ndarray, couplings: np.ndarray
                 ) -> np.ndarray:
    """(N, λl + c, F) stacked ``M_N`` of stacked twists (N, λ, F)."""
    n, order, n_free = twists.shape
    weights = graph.circuit[:, freedom_edge]
    m_n = (weights[None, :, None, :] * twists[:, None, :, :]).reshape(n, graph.n_loops * order, n_free)
    if couplings.shape[0]:
        m_n = np.concatenate([m_n, np.broadcast_to(couplings, (n, *couplings.shape))], axis=1)
    return m_n
