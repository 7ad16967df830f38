"""Screening joint changes: the counts of a mechanism with some joints' freedoms replaced, at one pose.

:class:`Screen` counts (F_N, C_N, idle) as the analysis does (``M_N`` ranked by SVD, idle
freedoms by :class:`~mechscrew.davies.idle.IdleSearch`), for the whole mechanism
(:meth:`Screen.counts`) or for one independent block of loops (:meth:`Screen.block_counts`):
loops that share no freedom with the block's are held, and their joints contracted
(:func:`~mechscrew.davies.graph.contracted`), so a change set costs its block's size, not the
mechanism's (20 independent four-bars: 130 s to suggest, 19 s so).
"""

from __future__ import annotations

import numpy as np

from mechscrew import kinematics
from mechscrew.davies.decompose import decompose
from mechscrew.davies.graph import CouplingGraph, contracted, coupling_graph
from mechscrew.davies.idle import IdleSearch
from mechscrew.davies.network import motion
from mechscrew.davies.rank import rank, rank_blocks
from mechscrew.utils import DEFAULT
from urdf_ext import ClosedLoopModel

__all__ = ["Screen"]


class Screen:
    """Counts of the mechanism with some joints' freedoms replaced, at the same pose.

    The same definitions as the analysis itself: ``M_N`` ranked by SVD, and idle freedoms
    by :class:`~mechscrew.davies.idle.IdleSearch` on the modified joints.
    """

    def __init__(self, model: ClosedLoopModel, js: kinematics.JointScrews, order: int) -> None:
        self.model, self.js, self.order = model, js, order
        self.graph = coupling_graph(model)
        self.length = js.length
        self.couplings = kinematics.coupling_matrix(model)
        self.kinds = [tj.kind for tj in model.tree_joints] + [lp.kind for lp in model.loops]

    def blocks(self) -> list[tuple[set[int], int]]:
        """Independent blocks of ``M_N`` (loops that share no freedom): their edges and C_N each.

        A changed joint keeps its loops, so its new freedoms stay in its block: F_N and
        C_N of the mechanism are sums over the blocks.
        """
        twists = self.js.twists[0]
        scaled = np.vstack([twists[:3], twists[3:] / self.length])
        self.decomposition = decompose(self.graph, self.js.freedom_edge, self.couplings, 6)
        m_n = motion(self.graph, scaled, self.js.freedom_edge, self.couplings).M_N
        _, _, ranks = rank_blocks(m_n, self.decomposition, DEFAULT)
        self._peaks = [float(np.linalg.norm(m_n[np.ix_(b.rows, b.freedoms)], 2)) if b.rows.size and b.freedoms.size
                       else 0.0 for b in self.decomposition.blocks]
        self._block_base: dict[int, tuple[int, int, int]] = {}
        self._whole: tuple[int, int, int] | None = None
        self._sub_graphs: dict[int, tuple[CouplingGraph, list[int]]] = {}
        return [({int(e) for e in b.edges}, int(b.rows.size) - r) for b, r in zip(self.decomposition.blocks, ranks,
                                                                                    strict=True)]

    def block_counts(self, k: int, replaced: dict[int, np.ndarray], idle_at: int | None = None
                     ) -> tuple[int, int, int]:
        """(F_N, C_N, idle) of the mechanism with joints of block ``k`` (of :meth:`blocks`) changed,
        counted on that block alone: its loops' rows of ``M_N`` and its freedoms (the freedoms in
        no loop too, for the idle search), every other joint held. The other blocks are unchanged,
        so the mechanism's counts are its own (:meth:`counts` of nothing) plus the block's change.
        The rank is decided against the largest singular value of the whole ``M_N``, as
        :func:`~mechscrew.davies.rank.rank_blocks` does.

        Args:
            k: The block.
            replaced: New world twists of the changed joints (all in block ``k``).
            idle_at: Count idle freedoms only when C_N is this (else idle is -1).
        """
        if k not in self._block_base:
            self._block_base[k] = self._block(k, {}, True)
        if self._whole is None:
            self._whole = self.counts({})
        base, whole = self._block_base[k], self._whole
        f_n, c_n, _ = self._block(k, replaced, False)
        f_n, c_n = whole[0] + f_n - base[0], whole[1] + c_n - base[1]
        if idle_at is not None and c_n != idle_at:
            return f_n, c_n, -1
        idle = whole[2] + self._block(k, replaced, True)[2] - base[2]
        return f_n, c_n, idle

    def _sub_graph(self, k: int) -> tuple[CouplingGraph, list[int]]:
        """Block ``k``'s graph (:func:`~mechscrew.davies.graph.contracted`: every other joint held) and its
        edges in the whole graph; the whole graph itself when it cannot be contracted."""
        if k not in self._sub_graphs:
            block = self.decomposition.blocks[k]
            kept = sorted(set(block.edges.tolist()) | set(self.js.freedom_edge[self.decomposition.free].tolist()))
            try:
                self._sub_graphs[k] = (contracted(self.graph, np.array(kept, dtype=int)), kept)
            except ValueError:
                self._sub_graphs[k] = (self.graph, list(range(len(self.graph.edge_names))))
        return self._sub_graphs[k]

    def _block(self, k: int, replaced: dict[int, np.ndarray], with_idle: bool) -> tuple[int, int, int]:
        """(F_N, C_N, idle) of block ``k`` alone (idle 0 unless ``with_idle``)."""
        block = self.decomposition.blocks[k]
        graph, kept = self._sub_graph(k)
        whole = graph is self.graph
        inside = set(block.edges.tolist()) | set(self.js.freedom_edge[self.decomposition.free].tolist())
        rows = np.array(block.couplings, dtype=int)
        columns, edges, coupling_cols, kinds = [], [], [], []
        for position, e in enumerate(kept):
            if e in replaced:
                twists = replaced[e]
                coupling_cols.append(np.zeros((rows.size, twists.shape[1])))
                kinds.append("changed")
            else:
                cols = np.flatnonzero(self.js.freedom_edge == e) if e in inside else np.zeros(0, dtype=int)
                twists = self.js.twists[0][:, cols]
                coupling_cols.append(self.couplings[np.ix_(rows, cols)])
                kinds.append(self.kinds[e])
            columns.append(twists)
            edges += [position] * twists.shape[1]
        twists = np.hstack(columns) if columns else np.zeros((6, 0))
        twists = np.vstack([twists[:3], twists[3:] / self.length])
        couplings = np.hstack(coupling_cols) if coupling_cols else np.zeros((rows.size, 0))
        freedom_edge = np.array(edges, dtype=int)
        m_n = motion(graph, twists, freedom_edge, couplings).M_N
        if whole:  # not contracted: the block's loops' rows, and its couplings'
            loop_rows = block.rows[block.rows < 6 * graph.n_loops]
            m_n = m_n[np.concatenate([loop_rows, 6 * graph.n_loops + np.arange(rows.size)])]
        sigma = np.linalg.svd(m_n, compute_uv=False) if m_n.size else np.zeros(0)
        others = max((p for i, p in enumerate(self._peaks) if i != k), default=0.0)
        peak = max(float(sigma[0]) if sigma.size else 0.0, others)
        m = int(np.sum(sigma / peak > DEFAULT.rank)) if peak > 0 else 0
        f_n, c_n = twists.shape[1] - m, int(block.rows.size) - m
        if not with_idle:
            return f_n, c_n, 0
        idle = int(IdleSearch(graph, freedom_edge, couplings, kinds).counts(twists[None])[0])
        return f_n, c_n, idle

    def counts(self, replaced: dict[int, np.ndarray], idle_at: int | None = None) -> tuple[int, int, int]:
        """(F_N, C_N, idle) with edge → (6, f) world twists replaced.

        Args:
            replaced: New world twists of the changed joints.
            idle_at: Count idle freedoms only when C_N is this (else idle is -1).
        """
        columns, edges, coupling_cols = [], [], []
        kinds = list(self.kinds)
        for e in range(len(self.graph.edge_names)):
            if e in replaced:
                twists = replaced[e]
                coupling_cols.append(np.zeros((self.couplings.shape[0], twists.shape[1])))
                kinds[e] = "changed"
            else:
                cols = np.flatnonzero(self.js.freedom_edge == e)
                twists = self.js.twists[0][:, cols]
                coupling_cols.append(self.couplings[:, cols])
            columns.append(twists)
            edges += [e] * twists.shape[1]
        twists = np.hstack(columns) if columns else np.zeros((6, 0))
        twists = np.vstack([twists[:3], twists[3:] / self.length])
        couplings = np.hstack(coupling_cols) if coupling_cols else np.zeros((0, 0))
        freedom_edge = np.array(edges, dtype=int)
        m_n = motion(self.graph, twists, freedom_edge, couplings).M_N
        m = rank(m_n).rank
        f_n = twists.shape[1] - m
        c_n = 6 * self.graph.n_loops + self.couplings.shape[0] - m
        if idle_at is not None and c_n != idle_at:
            return f_n, c_n, -1
        idle = int(IdleSearch(self.graph, freedom_edge, couplings, kinds).counts(twists[None])[0])
        return f_n, c_n, idle
