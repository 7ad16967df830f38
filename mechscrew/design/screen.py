"""Screening joint changes: the counts of a mechanism with some joints' freedoms replaced, at one pose,
as the analysis pipeline counts them.

:class:`Screen` takes everything from the model's :class:`~mechscrew.analysis.pipeline.Pipeline`:
its λ (a planar screen keeps only the changes whose freedoms stay in the plane), its thresholds
(:class:`~mechscrew.utils.Tolerances`), its block structure of ``M_N``, and its twists at the pose,
centred on the model's centroid, lengths divided by its size, translation columns unit (a changed
joint's new twists are scaled the same way, :meth:`Screen.columns`). A change set lies in one
independent block of loops: only that block's rows of ``M_N`` are assembled and ranked, the other
blocks keep their singular values at the pose, and the rank is decided against the largest
singular value of the whole ``M_N`` (:func:`~mechscrew.davies.rank.rank_values`), as the pipeline
decides it. Idle freedoms are counted by :class:`~mechscrew.davies.idle.IdleSearch` at the
pipeline's thresholds and λ, on the block with every other joint held
(:func:`~mechscrew.davies.graph.contracted`), so a change set costs its block's size, not the
mechanism's. Change sets of one *layout* (the same joints changed to as many freedoms each) are
counted in one stack, and a layout's idle search is made once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.davies.graph import CouplingGraph, contracted
from mechscrew.davies.idle import IdleSearch
from mechscrew.davies.network import motion_stack
from mechscrew.davies.rank import gram_ratio, rank_values, singular_values
from mechscrew.utils import OUT_OF_PLANE, TRANSLATION

__all__ = ["Layout", "Screen"]


@dataclass(frozen=True)
class Layout:
    """Which joints of one block a change set replaces, and by how many freedoms each.

    Attributes:
        block: The block of ``M_N`` (position in the pipeline's decomposition).
        edges: The changed joints (edge positions), ascending.
        widths: The freedoms each of them has after the change.
    """

    block: int
    edges: tuple[int, ...]
    widths: tuple[int, ...]


@dataclass(frozen=True)
class _Frame:
    """The columns of one layout: the block's (and the freedoms in no loop) with the changed joints'
    new ones in their slots.

    Attributes:
        graph: The graph the idle search runs on (the block's, others held; or the whole graph).
        template: (λ, F') scaled twists, zero in the changed joints' slots.
        slots: The columns of each changed joint, in the layout's order.
        edge_sub: (F',) edge of each column in ``graph``.
        edge_whole: (F',) edge of each column in the model's graph.
        ranked: Columns that take part in the block's rows of ``M_N``.
        couplings: (c, F') coupling rows of every coupling (zero on the new columns).
        kinds: Kind of each edge of ``graph`` (``changed`` for the changed joints).
        block_couplings: The block's coupling rows (the idle search's).
    """

    graph: CouplingGraph
    template: np.ndarray
    slots: tuple[np.ndarray, ...]
    edge_sub: np.ndarray
    edge_whole: np.ndarray
    ranked: np.ndarray
    couplings: np.ndarray
    kinds: tuple[str, ...]
    block_couplings: np.ndarray


class Screen:
    """Counts of the mechanism with some joints' freedoms replaced, at one closed pose.

    Args:
        pipeline: The model's pipeline (its λ, thresholds, scaling and blocks are used).
        q: The closed configuration (nq,).
    """

    def __init__(self, pipeline: Pipeline, q: np.ndarray) -> None:
        self.pipeline = pipeline
        self.order, self.tol = pipeline.order, pipeline.thresholds
        self.decomposition = pipeline.decomposition
        self.twists = pipeline.scaled(kinematics.screws(pipeline.model, q))[0]  # (λ, F)
        self._values = [self._block_values(k, self.twists[None, :, b.freedoms], pipeline.freedom_edge[b.freedoms],
                                           pipeline.couplings[:, b.freedoms])
                        for k, b in enumerate(self.decomposition.blocks)]
        ranks = rank_values(self._values, 1, self.tol)
        self._base_rank = int(ranks.rank[0])
        self._block_rank = ranks.blocks[0].astype(int)
        graph = pipeline.graph
        self.net_freedom = pipeline.n_free - self._base_rank
        self.redundant = self.order * graph.n_loops + pipeline.couplings.shape[0] - self._base_rank
        whole = IdleSearch(graph, pipeline.freedom_edge, pipeline.couplings, pipeline.kinds, tol=self.tol,
                           order=self.order)
        self.idle = int(whole.counts(self.twists[None])[0])
        self._frames: dict[Layout, _Frame] = {}
        self._searches: dict[Layout, IdleSearch] = {}
        self._block_idle: dict[int, int] = {}
        self._sub: dict[int, tuple[CouplingGraph, list[int]]] = {}

    # -- blocks -------------------------------------------------------------------------
    def blocks(self) -> list[tuple[set[int], int]]:
        """Independent blocks of ``M_N`` (loops that share no freedom): their edges and C_N each.

        A changed joint keeps its loops, so its new freedoms stay in its block: F_N and C_N
        of the mechanism are sums over the blocks.
        """
        return [({int(e) for e in b.edges}, self.order * len(b.loops) + len(b.couplings) - int(r))
                for b, r in zip(self.decomposition.blocks, self._block_rank, strict=True)]

    def _block_values(self, k: int, twists: np.ndarray, freedom_edge: np.ndarray, couplings: np.ndarray
                      ) -> np.ndarray:
        """(N, s) singular values of block ``k``'s rows of ``M_N`` on the columns given."""
        block = self.decomposition.blocks[k]
        n = twists.shape[0]
        if not block.rows.size or not twists.shape[2]:
            return np.zeros((n, 0))
        m_n = motion_stack(self.pipeline.graph, twists, freedom_edge, couplings)[:, block.rows]
        return singular_values(m_n, gram_ratio(self.tol))

    # -- new twists ---------------------------------------------------------------------
    def columns(self, world: np.ndarray | None) -> np.ndarray | None:
        """(λ, f) twists of a changed joint scaled as the pipeline scales the model's (centred,
        lengths divided by the model's size, translations unit; projected on the plane when
        λ = 3), from its world twists (6, f) [ω; v] at the origin [rad, m]; ``None`` (a removed
        joint) gives every motion: λ unit columns. Returns ``None`` when λ = 3 and a freedom leaves
        the plane (no planar change)."""
        if world is None:
            return np.eye(self.order)
        p = self.pipeline
        out = np.array(world, dtype=float)
        out[3:] += np.cross(out[:3].T, p.centre).T
        out[3:] /= p.length
        out[:, np.linalg.norm(world[:3], axis=0) < TRANSLATION] *= p.length
        if p.basis is None:
            return out
        normal = p.basis[0, :3]
        off = np.linalg.norm(out[:3] - np.outer(normal, normal @ out[:3]), axis=0) + np.abs(normal @ out[3:])
        if np.any(off > OUT_OF_PLANE * np.linalg.norm(out, axis=0)):
            return None
        return p.basis @ out

    # -- counts -------------------------------------------------------------------------
    def counts(self, layout: Layout, new: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """(N,) F_N and C_N of N change sets of one layout.

        Args:
            layout: The changed joints and their widths.
            new: Per changed joint, (N, λ, w) its scaled twists in each set (:meth:`columns`).
        """
        frame = self._frame(layout)
        twists = self._fill(frame, new)
        n = twists.shape[0]
        ranked = frame.ranked
        values = [np.broadcast_to(v, (n, v.shape[1])) for v in self._values]  # the other blocks: as they are
        values[layout.block] = self._block_values(layout.block, twists[:, :, ranked], frame.edge_whole[ranked],
                                                  frame.couplings[:, ranked])
        m = rank_values(values, n, self.tol).rank
        p = self.pipeline
        replaced = sum(int(np.sum(p.freedom_edge == e)) for e in layout.edges)  # the changed joints' own freedoms
        f_n = p.n_free - replaced + sum(layout.widths) - m
        c_n = self.order * p.graph.n_loops + p.couplings.shape[0] - m
        return f_n.astype(int), c_n.astype(int)

    def idle_counts(self, layout: Layout, new: Sequence[np.ndarray]) -> np.ndarray:
        """(N,) idle freedoms of the mechanism with N change sets of one layout (as :meth:`counts`):
        the mechanism's own, plus what the change does to its block's."""
        k = layout.block
        if k not in self._block_idle:
            unchanged = Layout(k, (), ())
            self._block_idle[k] = int(self._search(unchanged).counts(self._frame(unchanged).template[None])[0])
        return self.idle + self._search(layout).counts(self._fill(self._frame(layout), new)) - self._block_idle[k]

    def _search(self, layout: Layout) -> IdleSearch:
        """The idle search of a layout, made on first use."""
        if layout not in self._searches:
            frame = self._frame(layout)
            self._searches[layout] = IdleSearch(frame.graph, frame.edge_sub, frame.block_couplings, frame.kinds,
                                                tol=self.tol, order=self.order)
        return self._searches[layout]

    # -- layouts ------------------------------------------------------------------------
    def _sub_graph(self, k: int) -> tuple[CouplingGraph, list[int]]:
        """Block ``k``'s graph (every other joint held) and its edges in the whole graph; the whole
        graph itself, every edge, when it cannot be contracted."""
        if k not in self._sub:
            p = self.pipeline
            block = self.decomposition.blocks[k]
            kept = sorted(set(block.edges.tolist()) | set(p.freedom_edge[self.decomposition.free].tolist()))
            try:
                self._sub[k] = (contracted(p.graph, np.array(kept, dtype=int)), kept)
            except ValueError:
                self._sub[k] = (p.graph, list(range(len(p.graph.edge_names))))
        return self._sub[k]

    def _frame(self, layout: Layout) -> _Frame:
        if layout in self._frames:
            return self._frames[layout]
        p = self.pipeline
        k = layout.block
        block = self.decomposition.blocks[k]
        graph, kept = self._sub_graph(k)
        inside = set(block.edges.tolist()) | set(p.freedom_edge[self.decomposition.free].tolist())
        in_block = set(block.edges.tolist())
        width = dict(zip(layout.edges, layout.widths, strict=True))
        columns, slots, sub, whole, ranked, couplings, kinds = [], {}, [], [], [], [], []
        position = 0
        for s, e in enumerate(kept):
            if e in width:
                w = width[e]
                columns.append(np.zeros((self.order, w)))
                couplings.append(np.zeros((p.couplings.shape[0], w)))
                kinds.append("changed")
                slots[e] = np.arange(position, position + w)
            else:
                cols = np.flatnonzero(p.freedom_edge == e) if e in inside else np.zeros(0, dtype=int)
                w = cols.size
                columns.append(self.twists[:, cols])
                couplings.append(p.couplings[:, cols])
                kinds.append(p.kinds[e])
            sub += [s] * w
            whole += [e] * w
            ranked += [e in in_block] * w
            position += w
        template = np.hstack(columns) if columns else np.zeros((self.order, 0))
        coupling_rows = np.hstack(couplings) if couplings else np.zeros((p.couplings.shape[0], 0))
        edge_sub = np.array(sub, dtype=int)
        mine = np.array(block.couplings, dtype=int)
        frame = _Frame(graph, template, tuple(slots[e] for e in layout.edges), edge_sub, np.array(whole, dtype=int),
                       np.array(ranked, dtype=bool), coupling_rows, tuple(kinds), coupling_rows[mine])
        self._frames[layout] = frame
        return frame

    @staticmethod
    def _fill(frame: _Frame, new: Sequence[np.ndarray]) -> np.ndarray:
        """(N, λ, F') the layout's twists with each set's new columns in their slots."""
        n = new[0].shape[0] if new else 1
        twists = np.repeat(frame.template[None], n, axis=0)
        for slot, columns in zip(frame.slots, new, strict=True):
            twists[:, :, slot] = columns
        return twists

