"""Many configurations at once: stacked screws, stacked networks, batched ranks.

One Pinocchio kinematics call per configuration fills preallocated arrays; everything
after that (twists of the loop freedoms, ``M_N``, the locked network, the idle tests, the
closure residuals) is numpy on stacked arrays, and ranks come from one batched SVD per
independent block of ``M_N``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from urdf_ext import ClosedLoopModel

from . import kinematics
from .decompose import Decomposition, decompose, rank_blocks_batched
from .exceptions import PlanarityError
from .graph import CouplingGraph, coupling_graph
from .rank import Rank

__all__ = ["BatchResult", "Batcher"]


def _skew_vector(rotations: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3) [rad]."""
    cos = np.clip((np.trace(rotations, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([rotations[..., 2, 1] - rotations[..., 1, 2], rotations[..., 0, 2] - rotations[..., 2, 0],
                     rotations[..., 1, 0] - rotations[..., 0, 1]], axis=-1)
    sin = np.sin(angle)
    factor = np.where(sin > 1e-9, angle / np.maximum(2.0 * sin, 1e-300), 0.5)
    return axis * factor[..., None]


@dataclass(frozen=True)
class BatchResult:
    """Per-configuration results of a batch.

    Attributes:
        motion: Rank of ``M_N`` with its margin, per configuration.
        locked: Rank of ``M_N`` with the actuated freedoms locked, per configuration.
        net_freedom: F − m.
        redundant_constraints: λl + couplings − m.
        idle: Idle freedoms.
        locked_remaining: Non-idle motions left with the actuated freedoms locked.
        margin: Smallest kept singular value of ``M_N`` relative to the largest [-].
        locked_margin: Same for the locked network [-].
        residual: Largest loop-closure residual (scaled) [-].
    """

    motion: list[Rank]
    locked: list[Rank]
    net_freedom: np.ndarray
    redundant_constraints: np.ndarray
    idle: np.ndarray
    locked_remaining: np.ndarray
    margin: np.ndarray
    locked_margin: np.ndarray
    residual: np.ndarray


class Batcher:
    """Stacked Davies analysis of one model at many configurations.

    Args:
        model: The mechanism.
        order: λ, 6 or 3.
        actuated: Freedom indices locked for the actuation test.
        rank_tol: Relative singular-value threshold.
        gap_tol: Ambiguity threshold on the rank margin.
    """

    def __init__(
        self, model: ClosedLoopModel, order: int, actuated: Sequence[int], rank_tol: float, gap_tol: float
    ) -> None:
        self.model, self.order, self.rank_tol, self.gap_tol = model, order, rank_tol, gap_tol
        self.graph: CouplingGraph = coupling_graph(model)
        js = kinematics.screws(model, model.q_ref)
        self.freedom_edge = js.freedom_edge
        self.names = js.freedom_names
        self.length = js.length
        self.n_free = js.twists.shape[1]
        tree = model.tree
        self.tree_columns = np.array(
            [v for tj in model.tree_joints for j in tj.joints
             for v in range(tree.joints[j].idx_v, tree.joints[j].idx_v + tree.joints[j].nv)], dtype=int)
        self.loop_local = [lp.local_freedoms for lp in model.loops]
        self.loop_frames = [
            (tree.getFrameId(lp.predecessor, pin.FrameType.BODY) if lp.predecessor != "universe" else -1,
             np.asarray(lp.predecessor_frame),
             tree.getFrameId(lp.successor, pin.FrameType.BODY) if lp.successor != "universe" else -1,
             np.asarray(lp.successor_frame))
            for lp in model.loops
        ]
        self.projectors = [kinematics._constrained_rows(lp, 1.0) for lp in model.loops]
        self.couplings = kinematics.coupling_matrix(model)
        self.decomposition: Decomposition = decompose(self.graph, self.freedom_edge, self.couplings, order)
        keep = np.setdiff1d(np.arange(self.n_free), np.asarray(actuated, dtype=int))
        self.actuated = np.asarray(actuated, dtype=int)
        self.unlocked = keep
        self.locked_decomposition = decompose(
            self.graph, self.freedom_edge[keep], self.couplings[:, keep], order
        ) if self.actuated.size else self.decomposition
        self.weights = self.graph.circuit[:, self.freedom_edge]
        self.basis: np.ndarray | None = None
        self._idle_setup()

    # -- kinematics ---------------------------------------------------------------------
    def kinematics(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tree Jacobians (N, 6, nv) [v; ω] and loop frames (N, L, 4, 4) on both sides."""
        tree = self.model.tree
        data = tree.createData()
        n, n_loops = qs.shape[0], len(self.loop_frames)
        jac = np.empty((n, 6, tree.nv))
        pred = np.empty((n, n_loops, 4, 4))
        succ = np.empty((n, n_loops, 4, 4))
        ids = [(p, s) for p, _, s, _ in self.loop_frames]
        eye = np.eye(4)
        for k in range(n):
            jac[k] = np.asarray(pin.computeJointJacobians(tree, data, qs[k])).reshape(6, -1)
            pin.updateFramePlacements(tree, data)
            frames = data.oMf
            for i, (p, s) in enumerate(ids):
                pred[k, i] = frames[p].homogeneous if p >= 0 else eye
                succ[k, i] = frames[s].homogeneous if s >= 0 else eye
        if n_loops:
            pred = pred @ np.stack([f for _, f, _, _ in self.loop_frames])[None]
            succ = succ @ np.stack([f for _, _, _, f in self.loop_frames])[None]
        return jac, pred, succ

    def twists(self, jac: np.ndarray, pred: np.ndarray, succ: np.ndarray) -> np.ndarray:
        """(N, λ, F) unit twists, lengths divided by the characteristic length."""
        tree_tw = jac[:, :, self.tree_columns]
        parts = [np.concatenate([tree_tw[:, 3:], tree_tw[:, :3]], axis=1)]
        for i, local in enumerate(self.loop_local):
            if local.shape[1] == 0:
                continue
            rotation, position = pred[:, i, :3, :3], pred[:, i, :3, 3]
            omega = rotation @ local[:3]
            v = rotation @ local[3:] + np.cross(position[:, :, None], omega, axis=1)
            if self.model.loops[i].kind == "universal":  # the second axis is fixed in the successor
                omega[:, :, 1] = succ[:, i, :3, :3] @ local[:3, 1]
                v[:, :, 1] = np.cross(succ[:, i, :3, 3], omega[:, :, 1])
            parts.append(np.concatenate([omega, v], axis=1))
        spatial = np.concatenate(parts, axis=2)
        spatial[:, 3:] /= self.length
        if self.order == 6:
            return spatial
        if self.basis is None:
            self.basis = self._planar_basis(spatial[0])
        off = np.abs(spatial[:, :3] - self.basis[0, :3][None, :, None] * (
            self.basis[0, :3] @ spatial[:, :3])[:, None, :]).sum(axis=1)
        off += np.abs(np.einsum("i,nif->nf", self.basis[0, :3], spatial[:, 3:]))
        if np.any(off > 1e-7 * np.maximum(np.linalg.norm(spatial, axis=1), 1e-300)):
            raise PlanarityError(self.model.source, "sweep", "leaves the plane of motion")
        return np.einsum("ij,njf->nif", self.basis, spatial)

    def _planar_basis(self, spatial: np.ndarray) -> np.ndarray:
        from ._pose import _planar_basis  # the single-pose test, with its messages

        return _planar_basis(self.model, spatial, self.names)

    def residuals(self, pred: np.ndarray, succ: np.ndarray) -> np.ndarray:
        """(N,) largest loop residual (first order: position / L and rotation vector) [-]."""
        if not self.loop_frames:
            return np.zeros(pred.shape[0])
        rel = np.linalg.solve(pred, succ)  # (N, L, 4, 4)
        error = np.concatenate([rel[..., :3, 3] / self.length, _skew_vector(rel[..., :3, :3])], axis=-1)
        values = np.stack([np.linalg.norm(error[:, i] @ self.projectors[i].T, axis=-1)
                           for i in range(len(self.projectors))], axis=1)
        return values.max(axis=1)

    # -- networks ------------------------------------------------------------------------
    def motion_stack(self, twists: np.ndarray) -> np.ndarray:
        """(N, λl + c, F) stacked M_N."""
        n = twists.shape[0]
        blocks = self.weights[None, :, None, :] * twists[:, None, :, :]
        m_n = blocks.reshape(n, self.graph.n_loops * self.order, self.n_free)
        if self.couplings.shape[0]:
            m_n = np.concatenate([m_n, np.broadcast_to(self.couplings, (n, *self.couplings.shape))], axis=1)
        return m_n

    def _idle_setup(self) -> None:
        """Candidate bodies for idle freedoms and the columns of the joints around each."""
        graph, model = self.graph, self.model
        neighbours: dict[int, set[int]] = {}
        for tail, head in graph.edges:
            neighbours.setdefault(int(tail), set()).add(int(head))
            neighbours.setdefault(int(head), set()).add(int(tail))
        world = any(loop.role == "contact" for loop in model.loops) or any(
            tj.kind == "floating" and tj.parent == 0 for tj in model.tree_joints)
        paths = [np.zeros(self.n_free, dtype=bool) for _ in graph.nodes]
        for node in range(1, len(graph.nodes)):
            for e in graph.tree_path(node):
                paths[node] |= self.freedom_edge == e
        self.paths = paths
        self.candidates = []
        for node in range(1 if world else 0, len(graph.nodes)):
            others = neighbours.get(node, set()) - {node}
            if len(others) < 2:
                continue
            incident = np.flatnonzero([node in graph.edges[e] for e in self.freedom_edge])
            self.candidates.append((node, sorted(others), incident))

    def _body_map(self, twists: np.ndarray, node: int, cols: np.ndarray) -> np.ndarray:
        """(N, λ, len(cols)) absolute twist of a body as a function of the given freedoms."""
        mask = self.paths[node][cols]
        return twists[:, :, cols] * mask[None, None, :]

    def idle_counts(self, twists: np.ndarray, m_n: np.ndarray, free_columns: np.ndarray | None = None) -> np.ndarray:
        """(N,) idle freedoms: motions of one body alone, the rest (ground included) still.

        Such a motion uses only the freedoms of the joints around the body, and leaves its
        neighbours still; the count is the nullity of ``M_N`` restricted to those freedoms
        and stacked with the neighbours' twists, less the motions in which the body does
        not move either. ``free_columns`` restricts the motions to unlocked freedoms.
        """
        n = twists.shape[0]
        total = np.zeros(n, dtype=int)
        allowed = np.ones(self.n_free, dtype=bool) if free_columns is None else np.isin(
            np.arange(self.n_free), free_columns)
        scale = np.linalg.norm(twists.reshape(n, -1), axis=1)[:, None] + 1e-300
        for node, others, incident in self.candidates:
            cols = incident[allowed[incident]]
            if cols.size == 0:
                continue
            rows = [m_n[:, :, cols]]
            first = self._body_map(twists, others[0], cols)
            if node == 0:  # the rest moves as one rigid group over a still ground body
                rows += [self._body_map(twists, k, cols) - first for k in others[1:]]
            else:
                rows += [self._body_map(twists, k, cols) for k in others]
            stacked = np.concatenate(rows, axis=1)
            sigma = np.linalg.svd(stacked, compute_uv=False)
            nullity = cols.size - np.sum(sigma > self.rank_tol * scale, axis=1)
            if not np.any(nullity):
                continue
            body = self._body_map(twists, node, cols) if node else -first
            still = np.linalg.svd(np.concatenate([stacked, body], axis=1), compute_uv=False)
            total += nullity - (cols.size - np.sum(still > self.rank_tol * scale, axis=1))
        return total

    def evaluate(self, qs: np.ndarray, rank_tol: float | None = None) -> BatchResult:
        """Ranks, counts, margins and residuals at each configuration (N, nq).

        Args:
            qs: Configurations.
            rank_tol: Threshold for this call (default: the batcher's).
        """
        saved = self.rank_tol
        if rank_tol is not None:
            self.rank_tol = rank_tol
        try:
            return self._evaluate(np.atleast_2d(np.asarray(qs, dtype=float)))
        finally:
            self.rank_tol = saved

    def null_space(self, q: np.ndarray, rank_tol: float, locked: bool) -> np.ndarray:
        """Orthonormal null space (F, d) of ``M_N`` at one configuration (actuated freedoms locked)."""
        from .decompose import rank_blocks

        jac, pred, succ = self.kinematics(np.atleast_2d(q))
        m_n = self.motion_stack(self.twists(jac, pred, succ))[0]
        if not locked or not self.actuated.size:
            return rank_blocks(m_n, self.decomposition, rank_tol, self.gap_tol)[1]
        part = rank_blocks(m_n[:, self.unlocked], self.locked_decomposition, rank_tol, self.gap_tol)[1]
        out = np.zeros((self.n_free, part.shape[1]))
        out[self.unlocked] = part
        return out

    def _evaluate(self, qs: np.ndarray) -> BatchResult:
        jac, pred, succ = self.kinematics(qs)
        twists = self.twists(jac, pred, succ)
        m_n = self.motion_stack(twists)
        motion = rank_blocks_batched(m_n, self.decomposition, self.rank_tol, self.gap_tol)
        m = np.array([r.rank for r in motion])
        net = self.n_free - m
        redundant = self.order * self.graph.n_loops + self.couplings.shape[0] - m
        idle = self.idle_counts(twists, m_n)
        if self.actuated.size:
            locked = rank_blocks_batched(m_n[:, :, self.unlocked], self.locked_decomposition, self.rank_tol,
                                         self.gap_tol)
            remaining = self.unlocked.size - np.array([r.rank for r in locked])
            locked_idle = self.idle_counts(twists, m_n, self.unlocked)
            remaining = remaining - locked_idle
        else:
            locked, remaining = motion, net - idle
        return BatchResult(
            motion=motion, locked=locked, net_freedom=net, redundant_constraints=redundant, idle=idle,
            locked_remaining=remaining, margin=np.array([r.smallest_kept for r in motion]),
            locked_margin=np.array([r.smallest_kept for r in locked]), residual=self.residuals(pred, succ),
        )

