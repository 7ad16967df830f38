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
from .decompose import BatchedRanks, Decomposition, decompose, rank_blocks_batched, rank_matrices
from .exceptions import PlanarityError
from .graph import CouplingGraph, coupling_graph

__all__ = ["BatchResult", "Batcher", "intersection_matrix"]


def _skew_vector(rotations: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3) [rad]."""
    cos = np.clip((np.trace(rotations, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([rotations[..., 2, 1] - rotations[..., 1, 2], rotations[..., 0, 2] - rotations[..., 2, 0],
                     rotations[..., 1, 0] - rotations[..., 0, 1]], axis=-1)
    sin = np.sin(angle)
    factor = np.where(sin > 1e-9, angle / np.maximum(2.0 * sin, 1e-300), 0.5)
    return axis * factor[..., None]


def intersection_matrix(spans: list[np.ndarray]) -> np.ndarray:
    """(N, λ(k − 1), Σ f_i) matrix of T_1 x_1 = T_2 x_2 = … = T_k x_k for stacked joint spaces.

    Its nullity is the dimension of the intersection of the k joints' twist spaces (less
    the joints' own dependent freedoms, when a joint is at a singular pose).
    """
    n, order = spans[0].shape[0], spans[0].shape[1]
    widths = [s.shape[2] for s in spans]
    matrix = np.zeros((n, order * (len(spans) - 1), sum(widths)))
    offset = widths[0]
    for r, other in enumerate(spans[1:]):
        rows = slice(r * order, (r + 1) * order)
        matrix[:, rows, :widths[0]] = spans[0]
        matrix[:, rows, offset:offset + other.shape[2]] = -other
        offset += other.shape[2]
    return matrix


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

    motion: BatchedRanks
    locked: BatchedRanks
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
        # Each loop frame as (joint, constant offset from the joint's frame) on both sides.
        self._loop_joints: list[tuple[int, int]] = []
        self._loop_offsets: list[tuple[np.ndarray, np.ndarray]] = []
        for (p, pf, s, sf) in self.loop_frames:
            sides = []
            for frame_id, offset in ((p, pf), (s, sf)):
                if frame_id < 0:
                    sides.append((0, offset))
                else:
                    frame = tree.frames[frame_id]
                    sides.append((int(frame.parentJoint), np.asarray(frame.placement.homogeneous) @ offset))
            self._loop_joints.append((sides[0][0], sides[1][0]))
            self._loop_offsets.append((sides[0][1], sides[1][1]))
        self.couplings = kinematics.coupling_matrix(model)
        keep = np.setdiff1d(np.arange(self.n_free), np.asarray(actuated, dtype=int))
        self.actuated = np.asarray(actuated, dtype=int)
        self.unlocked = keep
        self._decompositions: dict[str, Decomposition] = {}
        self.weights = self.graph.circuit[:, self.freedom_edge]
        self.basis: np.ndarray | None = None
        self._idle_setup()
        self._reduction_setup()

    @property
    def decomposition(self) -> Decomposition:
        """Blocks of ``M_N`` (made on first use)."""
        if "full" not in self._decompositions:
            self._decompositions["full"] = decompose(self.graph, self.freedom_edge, self.couplings, self.order)
        return self._decompositions["full"]

    @property
    def locked_decomposition(self) -> Decomposition:
        """Blocks of ``M_N`` with the actuated freedoms locked (made on first use)."""
        if not self.actuated.size:
            return self.decomposition
        if "locked" not in self._decompositions:
            keep = self.unlocked
            self._decompositions["locked"] = decompose(self.graph, self.freedom_edge[keep], self.couplings[:, keep],
                                                       self.order)
        return self._decompositions["locked"]

    def _reduction_setup(self) -> None:
        """The reduced network: each loop's rows projected off its own joint's freedoms.

        ``M_N`` = [tree columns | one diagonal block of loop-joint columns per loop], so its
        rank is Σ f_loop plus the rank of the tree columns projected, in each loop's frame,
        onto the complement of that loop joint's freedoms: the loop-closure constraint
        Jacobian, (Σ (λ − f_loop) + couplings) × F_tree, much smaller than ``M_N``.
        """
        n_tree = self.tree_columns.size
        self.reduced = self.order == 6 and bool(self.model.loops) and not np.any(self.actuated >= n_tree)
        if not self.reduced:
            return
        complements, ranks = [], []
        for local in self.loop_local:
            scaled = np.array(local)
            scaled[3:] /= self.length
            if scaled.shape[1]:
                u, sigma, _ = np.linalg.svd(scaled, full_matrices=True)
                r = int(np.sum(sigma > 1e-9 * sigma.max()))
            else:
                u, r = np.eye(6), 0
            complements.append(u[:, r:])
            ranks.append(r)
        self.complements, self.loop_ranks = complements, ranks
        self.tree_weights = self.weights[:, :n_tree]
        tree_edges = self.freedom_edge[:n_tree]
        couplings = self.couplings[:, :n_tree]
        rows = [c.shape[1] for c in complements]
        self.reduced_decomposition = decompose(self.graph, tree_edges, couplings, self.order, rows)
        keep = np.setdiff1d(np.arange(n_tree), self.actuated)
        self.reduced_unlocked = keep
        self.reduced_locked_decomposition = decompose(
            self.graph, tree_edges[keep], couplings[:, keep], self.order, rows) if self.actuated.size else \
            self.reduced_decomposition

    def reduced_blocks(self, twists: np.ndarray, pred: np.ndarray, decomposition: Decomposition,
                       columns: np.ndarray) -> list[np.ndarray]:
        """The reduced network block by block, (N, rows, freedoms) each: never the whole matrix.

        ``columns`` maps the decomposition's freedom indices to tree freedoms.
        """
        n = twists.shape[0]
        out = []
        for block in decomposition.blocks:
            cols = columns[block.freedoms]
            if cols.size == 0:
                continue
            tree = twists[:, :, cols]
            parts = []
            for i in block.loops:
                complement = self.complements[i]
                if complement.shape[1] == 0:
                    continue
                rows = tree * self.tree_weights[i][cols][None, None, :]
                rotation, position = pred[:, i, :3, :3], pred[:, i, :3, 3] / self.length
                rt = np.swapaxes(rotation, 1, 2)
                omega = rt @ rows[:, :3]
                v = rt @ (rows[:, 3:] - np.cross(position[:, :, None], rows[:, :3], axis=1))
                parts.append(complement.T @ np.concatenate([omega, v], axis=1))
            if block.couplings:
                chosen = self.couplings[list(block.couplings)][:, cols]
                parts.append(np.broadcast_to(chosen, (n, *chosen.shape)))
            if parts:
                out.append(np.concatenate(parts, axis=1))
        return out

    # -- kinematics ---------------------------------------------------------------------
    def kinematics(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tree Jacobians (N, 6, nv) [v; ω] and loop frames (N, L, 4, 4) on both sides."""
        tree = self.model.tree
        data = kinematics.workspace(self.model)
        n, n_loops = qs.shape[0], len(self.loop_frames)
        jac = np.empty((n, 6, tree.nv))
        pred = np.empty((n, n_loops, 4, 4))
        succ = np.empty((n, n_loops, 4, 4))
        # Loop frames ride on joints: read the joints' placements (computed with the
        # Jacobians) and apply the constant frame offsets afterwards, all samples at once.
        joints = sorted({j for pair in self._loop_joints for j in pair if j > 0})
        where = {j: i for i, j in enumerate(joints)}
        placements = np.empty((n, len(joints), 4, 4))
        flat = tree.nv == 1
        for k in range(n):
            j = pin.computeJointJacobians(tree, data, qs[k])
            jac[k] = j.reshape(6, 1) if flat else j
            o_mi = data.oMi
            for i, joint in enumerate(joints):
                placements[k, i] = o_mi[joint].homogeneous
        eye = np.broadcast_to(np.eye(4), (n, 4, 4))
        for i, ((jp, js), (cp, cs)) in enumerate(zip(self._loop_joints, self._loop_offsets, strict=True)):
            pred[:, i] = (placements[:, where[jp]] if jp > 0 else eye) @ cp
            succ[:, i] = (placements[:, where[js]] if js > 0 else eye) @ cs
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
        rotation_t = np.swapaxes(pred[..., :3, :3], -1, -2)  # rigid inverse of the predecessor side
        rel_rotation = rotation_t @ succ[..., :3, :3]
        rel_position = np.einsum("nlij,nlj->nli", rotation_t, succ[..., :3, 3] - pred[..., :3, 3])
        error = np.concatenate([rel_position / self.length, _skew_vector(rel_rotation)], axis=-1)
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
        """Candidate bodies for idle freedoms and the joints around each."""
        graph, model = self.graph, self.model
        around: dict[int, list[int]] = {}
        for e, (tail, head) in enumerate(graph.edges):
            if tail != head:
                around.setdefault(int(tail), []).append(e)
                around.setdefault(int(head), []).append(e)
        world = any(loop.role == "contact" for loop in model.loops) or any(
            tj.kind == "floating" and tj.parent == 0 for tj in model.tree_joints)
        self._jobs: dict[tuple[int, ...], tuple[list[list[np.ndarray]], list[tuple[bool, bool]]]] = {}
        self.candidates: list[tuple[int, list[int]]] = []
        for node in range(1 if world else 0, len(graph.nodes)):
            edges = around.get(node, [])
            neighbours = {int(graph.edges[e, 0]) if int(graph.edges[e, 1]) == node else int(graph.edges[e, 1])
                          for e in edges}
            if len(neighbours) >= 2:
                self.candidates.append((node, edges))

    def idle_counts(self, twists: np.ndarray, locked: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(N,) idle freedoms, and the same with the ``locked`` freedoms held.

        An idle freedom is a motion of one body alone, the rest (ground included) still.
        With every other body still, the body's twist must be one that each of its joints
        can produce on its own: the idle freedoms of a body are the dimension of the
        intersection of the twist spaces of the joints around it (a rod between two ball
        joints: rotations about the line through both centres). Any such twist closes
        every loop, so it is a motion of the mechanism (couplings permitting). Locking
        changes only the bodies next to a locked joint, so only those are computed twice.
        """
        n = twists.shape[0]
        scale = np.linalg.norm(twists.reshape(n, -1), axis=1) + 1e-300
        threshold = self.rank_tol * scale
        key = tuple(np.asarray(locked if locked is not None else [], dtype=int).tolist())
        if key not in self._jobs:
            self._jobs[key] = self._idle_jobs(np.asarray(key, dtype=int))
        jobs, owners = self._jobs[key]
        idle, idle_locked = np.zeros(n, dtype=int), np.zeros(n, dtype=int)
        for counts, (unlocked_side, locked_side) in zip(self._intersections(twists, jobs, threshold), owners,
                                                         strict=True):
            if unlocked_side:
                idle += counts
            if locked_side:
                idle_locked += counts
        return idle, idle_locked

    def _idle_jobs(self, locked: np.ndarray) -> tuple[list[list[np.ndarray]], list[tuple[bool, bool]]]:
        """Joint spaces to intersect for each candidate body, unlocked and locked."""
        free = np.ones(self.n_free, dtype=bool)
        held = np.zeros(self.n_free, dtype=bool)
        held[locked] = True
        by_edge = {int(e): np.flatnonzero(self.freedom_edge == e) for e in np.unique(self.freedom_edge)}
        jobs: list[list[np.ndarray]] = []
        owners: list[tuple[bool, bool]] = []  # whether a job counts for (unlocked, locked)
        for _node, edges in self.candidates:
            touched = any(bool(np.any(held[by_edge.get(e, np.zeros(0, dtype=int))])) for e in edges)
            for allowed, which in ((free, (True, not touched)), (~held, (False, True))):
                if which == (False, True) and not touched:
                    continue
                spans = sorted((by_edge.get(e, np.zeros(0, dtype=int)) for e in edges), key=len)
                spans = [span[allowed[span]] for span in spans]
                spans.sort(key=len)
                if spans[0].size:
                    jobs.append(spans)
                    owners.append(which)
        return jobs, owners

    def _intersections(self, twists: np.ndarray, jobs: list[list[np.ndarray]], threshold: np.ndarray
                       ) -> list[np.ndarray]:
        """Dimension of the intersection of each job's joint spaces, per configuration."""
        n, order = twists.shape[0], self.order
        out: list[np.ndarray] = [np.zeros(n, dtype=int) for _ in jobs]
        # Screen every body with its two smallest joints at once: the intersection of all
        # joint spaces lies in the intersection of any two, which is nearly always {0}.
        screened = [i for i, spans in enumerate(jobs)
                    if not (self.couplings.shape[0] and np.any(self.couplings[:, np.concatenate(spans)]))]
        # Bodies held by ball joints only (rods, platforms): the intersection of rotations about
        # several centres is known in closed form — every rotation if the centres coincide,
        # those about their line if they are collinear, none otherwise.
        balls = [i for i in screened if all(self._is_ball(span) for span in jobs[i])]
        for i in balls:
            out[i] = self._ball_intersection(twists, jobs[i])
        chosen = set(screened)
        full = [i for i in range(len(jobs)) if i not in chosen]  # coupled bodies
        screened = [i for i in screened if i not in set(balls)]
        by_width: dict[int, list[int]] = {}
        for i in screened:
            width = jobs[i][0].size + jobs[i][1].size
            if width > order:
                full.append(i)  # more freedoms than λ: the two joints always share a motion
            else:
                by_width.setdefault(width, []).append(i)
        for width, members in by_width.items():
            pairs = np.empty((n, len(members), order, width))
            for c, i in enumerate(members):
                a, b = jobs[i][0], jobs[i][1]
                pairs[:, c, :, :a.size] = twists[:, :, a]
                pairs[:, c, :, a.size:] = twists[:, :, b]
            # Cheap test first: σ_min² ≥ det(MᵀM) / ‖M‖_F^(2(w−1)); clearly full rank means {0}.
            gram = np.einsum("ncrw,ncrv->ncwv", pairs, pairs)
            det = np.linalg.det(gram)
            frobenius = np.einsum("ncww->nc", gram)
            bound = det / np.maximum(frobenius, 1e-300) ** (width - 1)
            doubtful = np.flatnonzero(np.any(bound <= (1e3 * threshold[:, None]) ** 2, axis=0))
            if doubtful.size == 0:
                continue
            sigma = np.linalg.svd(pairs[:, doubtful], compute_uv=False)
            shared = width - (sigma > threshold[:, None, None]).sum(axis=2)  # (N, doubtful)
            for c, d in enumerate(doubtful):
                i = members[int(d)]
                if not np.any(shared[:, c] > 0):
                    continue
                if len(jobs[i]) == 2:
                    out[i] = shared[:, c]
                else:
                    full.append(i)
        for i in full:
            out[i] = self._full_idle(twists, jobs[i], threshold)
        return out

    def _is_ball(self, span: np.ndarray) -> bool:
        """Whether these freedoms are a whole ball joint (three rotations about one centre)."""
        if span.size != 3:
            return False
        edge = int(self.freedom_edge[span[0]])
        n_tree = len(self.model.tree_joints)
        kind = self.model.tree_joints[edge].kind if edge < n_tree else self.model.loops[edge - n_tree].kind
        return kind == "spherical" and int(np.sum(self.freedom_edge == edge)) == 3

    def _ball_intersection(self, twists: np.ndarray, spans: list[np.ndarray]) -> np.ndarray:
        """Dimension of the rotations common to several ball joints, per configuration."""
        centres = []
        for span in spans:
            omega, v = twists[:, :3, span], twists[:, 3:, span]  # (N, 3, 3): axes through the centre
            # Feet of the first two axis lines; the centre is where the lines meet.
            d1, d2 = omega[:, :, 0], omega[:, :, 1]
            a1 = np.cross(d1, v[:, :, 0]) / np.einsum("ni,ni->n", d1, d1)[:, None]
            a2 = np.cross(d2, v[:, :, 1]) / np.einsum("ni,ni->n", d2, d2)[:, None]
            n12 = np.cross(d1, d2)
            t = np.einsum("ni,ni->n", np.cross(a2 - a1, d2), n12) / np.einsum("ni,ni->n", n12, n12)
            centres.append(a1 + t[:, None] * d1)
        points = np.stack(centres, axis=1)  # (N, k, 3), lengths scaled
        offsets = points[:, 1:] - points[:, :1]
        tol = 1e-9
        lengths = np.linalg.norm(offsets, axis=2)
        far = np.argmax(lengths, axis=1)
        reach = lengths[np.arange(points.shape[0]), far]
        direction = offsets[np.arange(points.shape[0]), far] / np.maximum(reach, 1e-300)[:, None]
        off_line = np.linalg.norm(np.cross(offsets, direction[:, None, :]), axis=2).max(axis=1)
        return np.where(reach <= tol, 3, np.where(off_line <= tol, 1, 0)).astype(int)

    def _full_idle(self, twists: np.ndarray, spans: list[np.ndarray], threshold: np.ndarray) -> np.ndarray:
        """Idle count of one body from its joints: T_1 x_1 = ... = T_k x_k (and C x = 0).

        Joints are added one at a time and the search stops as soon as the intersection
        is {0} everywhere: the intersection only shrinks as joints are added.
        """
        n = twists.shape[0]
        nullity = np.zeros(n, dtype=int)
        for k in range(2, len(spans) + 1):
            part = spans[:k]
            columns = np.concatenate(part)
            exact = k == len(spans)
            coupled = np.zeros((0, columns.size))
            if self.couplings.shape[0]:
                rows = np.any(self.couplings[:, columns] != 0, axis=1)
                if exact:
                    coupled = self.couplings[:, columns][rows]
            matrix = np.concatenate([intersection_matrix([twists[:, :, span] for span in part]),
                                     np.broadcast_to(coupled, (n, *coupled.shape))], axis=1)
            sigma = np.linalg.svd(matrix, compute_uv=False)
            nullity = columns.size - (sigma > threshold[:, None]).sum(axis=1)
            if not np.any(nullity):
                break
        return nullity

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
        n = qs.shape[0]
        if self.reduced:
            tree_all = np.arange(self.tree_columns.size)
            motion = rank_matrices(self.reduced_blocks(twists, pred, self.reduced_decomposition, tree_all), n,
                                   self.rank_tol, self.gap_tol)
            offset = sum(self.loop_ranks)
            motion = BatchedRanks(motion.rank + offset, motion.smallest_kept, motion.largest_dropped,
                                  motion.ambiguous)
        else:
            m_n = self.motion_stack(twists)
            motion = rank_blocks_batched(m_n, self.decomposition, self.rank_tol, self.gap_tol)
        net = self.n_free - motion.rank
        redundant = self.order * self.graph.n_loops + self.couplings.shape[0] - motion.rank
        idle, idle_locked = self.idle_counts(twists, self.actuated)
        if self.actuated.size and self.reduced:
            locked = rank_matrices(self.reduced_blocks(twists, pred, self.reduced_locked_decomposition,
                                                       self.reduced_unlocked), n, self.rank_tol, self.gap_tol)
            locked = BatchedRanks(locked.rank + offset, locked.smallest_kept, locked.largest_dropped,
                                  locked.ambiguous)
            remaining = self.unlocked.size - locked.rank - idle_locked
        elif self.actuated.size:
            locked = rank_blocks_batched(m_n[:, :, self.unlocked], self.locked_decomposition, self.rank_tol,
                                         self.gap_tol)
            remaining = self.unlocked.size - locked.rank - idle_locked
        else:
            locked, remaining = motion, net - idle
        return BatchResult(
            motion=motion, locked=locked, net_freedom=net, redundant_constraints=redundant, idle=idle,
            locked_remaining=remaining, margin=motion.smallest_kept, locked_margin=locked.smallest_kept,
            residual=self.residuals(pred, succ),
        )

