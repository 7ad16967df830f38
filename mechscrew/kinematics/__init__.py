"""The Pinocchio bridge: joint screws and loop residuals at a configuration.

This is the only module of :mod:`mechscrew` that imports Pinocchio. Pinocchio's
motions are ``[v; ω]``; everything returned here is ``[ω; v]`` at the world origin.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew.utils import cross, readonly
from urdf_ext import ClosedLoopModel, LoopJoint, lazy_module, orthonormal_pair

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = [
    "SUBGROUP",
    "JointScrews",
    "anchor_constraint",
    "LoopResiduals",
    "characteristic_centre",
    "characteristic_length",
    "coupling_errors",
    "coupling_matrix",
    "difference",
    "gather",
    "held_values",
    "integrate",
    "interpolate",
    "is_joint",
    "is_revolute",
    "joint_freedoms",
    "joint_name",
    "joint_values",
    "coordinate_unit",
    "link_placements",
    "loop_errors",
    "loop_residual",
    "loop_residuals",
    "loop_velocities",
    "outside_limits",
    "perturb",
    "relative_placements",
    "rotation_vector",
    "scaled_step",
    "screws",
    "set_joint_values",
    "sizes",
    "tree_columns",
    "velocity_indices",
    "velocity_scale",
    "workspace",
]

#: Loop kinds whose relative motions form a subgroup: closed exactly where log6 of the
#: relative placement lies in their freedoms.
SUBGROUP = frozenset({"fixed", "revolute", "continuous", "prismatic", "helical", "cylindrical", "spherical",
                      "planar"})


@dataclass(frozen=True)
class JointScrews:
    """Unit twists of every freedom at N configurations, world frame, ``[ω; v]``.

    A single configuration is N = 1; :meth:`at` takes one pose out of a stack.

    Attributes:
        twists: (N, 6, F) twists in physical units (v in [m/s] per unit rate, at the world origin).
        freedom_edge: (F,) edge position (tree joints then loops) of each freedom.
        freedom_names: Name of each freedom.
        length: Characteristic length of the model [m].
        predecessor_frames: (N, L, 4, 4) world placement of each loop's frame on its predecessor side [m].
        successor_frames: (N, L, 4, 4) the same on the successor side [m].
        centres: (N, E, 3) a point of each joint [m], when asked for (else (N, 0, 3)).
    """

    twists: np.ndarray
    freedom_edge: np.ndarray
    freedom_names: tuple[str, ...]
    length: float
    predecessor_frames: np.ndarray
    successor_frames: np.ndarray
    centres: np.ndarray

    def __len__(self) -> int:
        return int(self.twists.shape[0])

    def at(self, k: int) -> JointScrews:
        """The screws of pose ``k`` alone, as a stack of one."""
        return self.select(slice(k, k + 1))

    def select(self, rows: slice | np.ndarray) -> JointScrews:
        """The screws of some poses (a slice, indices or a mask), as a stack."""
        return JointScrews(
            self.twists[rows], self.freedom_edge, self.freedom_names, self.length,
            self.predecessor_frames[rows], self.successor_frames[rows], self.centres[rows],
        )


def gather(parts: Sequence[tuple[np.ndarray, JointScrews]], n: int) -> JointScrews:
    """One stack of ``n`` poses from pieces (row indices, the screws of those rows) that give every
    row once, all of one model and all with centres or all without."""
    first = parts[0][1]
    twists = np.empty((n, *first.twists.shape[1:]))
    pred = np.empty((n, *first.predecessor_frames.shape[1:]))
    succ = np.empty((n, *first.successor_frames.shape[1:]))
    centres = np.empty((n, *first.centres.shape[1:]))
    given = np.zeros(n, dtype=int)
    for rows, part in parts:
        twists[rows], pred[rows], succ[rows], centres[rows] = (part.twists, part.predecessor_frames,
                                                               part.successor_frames, part.centres)
        np.add.at(given, rows, 1)
    if not np.all(given == 1):
        raise AssertionError("gather: the pieces do not give every pose once")  # a bug, never bad input
    return JointScrews(readonly(twists), first.freedom_edge, first.freedom_names, first.length, readonly(pred),
                       readonly(succ), readonly(centres))


@dataclass(frozen=True, eq=False)
class _Layout:
    """Index maps of one model, computed once: where each freedom's column and each loop frame come from."""

    tree_columns: np.ndarray  # (F_tree,) velocity index of each tree freedom
    placement_joints: np.ndarray  # joints whose world placement is read per pose
    centre_joints: np.ndarray  # joint whose origin is each tree edge's centre
    predecessor_slot: np.ndarray  # (L,) position in placement_joints of each predecessor side (−1: the universe)
    successor_slot: np.ndarray  # (L,) the same for the successor sides
    predecessor_offset: np.ndarray  # (L, 4, 4) constant placement of each predecessor side in its joint [m]
    successor_offset: np.ndarray  # (L, 4, 4) the same for the successor sides [m]
    loop_widths: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]  # (loops, (m, w) columns, (m, 6, w) local)
    universal: tuple[tuple[int, int], ...]  # (loop, column of its cross's second axis) of universal loops
    freedom_edge: np.ndarray
    freedom_names: tuple[str, ...]
    loop_local: tuple[np.ndarray, ...]


def _layout_of(model: ClosedLoopModel) -> _Layout:
    tree = model.tree
    columns: list[int] = []
    edges: list[int] = []
    names: list[str] = []
    for e, tj in enumerate(model.tree_joints):
        for j in tj.joints:
            joint = tree.joints[j]
            columns.extend(range(joint.idx_v, joint.idx_v + joint.nv))
            edges.extend([e] * joint.nv)
        names.extend(tj.freedom_names)
    loop_joints, offsets = [], []
    widths: dict[int, list[tuple[int, int]]] = {}
    column = len(columns)
    first: list[int] = []  # first column of each loop's freedoms
    for i, loop in enumerate(model.loops):
        sides = []
        for link, offset in ((loop.predecessor, loop.predecessor_frame), (loop.successor, loop.successor_frame)):
            if link == "universe":
                sides.append((0, np.asarray(offset, dtype=float)))
            else:
                frame = tree.frames[tree.getFrameId(link, pin.FrameType.BODY)]
                sides.append((int(frame.parentJoint), np.asarray(frame.placement.homogeneous) @ offset))
        loop_joints.append((sides[0][0], sides[1][0]))
        offsets.append((sides[0][1], sides[1][1]))
        width = int(loop.local_freedoms.shape[1])
        first.append(column)
        if width:
            widths.setdefault(width, []).append((i, column))
        column += width
        edges.extend([len(model.tree_joints) + i] * width)
        names.extend(loop.freedom_names)
    centre = np.array([tj.joints[-1] for tj in model.tree_joints], dtype=int)
    placed = sorted({j for pair in loop_joints for j in pair if j > 0})
    slot = {j: k for k, j in enumerate(placed)}
    universe = -1  # the identity, read last (after the joints' placements and any centres)
    by_width = []
    for width, members in sorted(widths.items()):
        loops = np.array([i for i, _ in members], dtype=int)
        cols = np.array([[c + k for k in range(width)] for _, c in members], dtype=int)
        local = np.stack([np.asarray(model.loops[i].local_freedoms, dtype=float) for i in loops.tolist()])
        by_width.append((readonly(loops, int), readonly(cols, int), readonly(local)))
    return _Layout(
        tree_columns=readonly(np.array(columns, dtype=int), int),
        placement_joints=readonly(np.array(placed, dtype=int), int),
        centre_joints=readonly(centre, int),
        predecessor_slot=readonly(np.array([slot.get(jp, universe) for jp, _ in loop_joints], dtype=int), int),
        successor_slot=readonly(np.array([slot.get(js, universe) for _, js in loop_joints], dtype=int), int),
        predecessor_offset=readonly(np.array([o[0] for o in offsets]).reshape(-1, 4, 4)),
        successor_offset=readonly(np.array([o[1] for o in offsets]).reshape(-1, 4, 4)),
        loop_widths=tuple(by_width),
        universal=tuple((i, first[i] + 1) for i, lp in enumerate(model.loops) if lp.kind == "universal"),
        freedom_edge=readonly(np.array(edges, dtype=int), int),
        freedom_names=tuple(names),
        loop_local=tuple(readonly(lp.local_freedoms) for lp in model.loops),
    )


@lru_cache(maxsize=64)
def _layout(model: ClosedLoopModel) -> _Layout:
    return _layout_of(model)


@lru_cache(maxsize=64)
def workspace(model: ClosedLoopModel) -> pin.Data:
    """A Pinocchio ``Data`` of the model's tree, made once: ``createData`` costs O(n²) (0.2 s
    for 200 joints), far more than the kinematics themselves. Not for concurrent use."""
    return model.tree.createData()


def _kinematics(model: ClosedLoopModel, q: np.ndarray) -> tuple[pin.Data, np.ndarray]:
    data = workspace(model)
    jacobian = pin.computeJointJacobians(model.tree, data, np.asarray(q, dtype=float))
    pin.updateFramePlacements(model.tree, data)
    return data, np.array(jacobian).reshape(6, -1)


def _link_pose(tree: pin.Model, data: pin.Data, link: str) -> np.ndarray:
    if link == "universe":
        return np.eye(4)
    return np.asarray(data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous)


def link_placements(model: ClosedLoopModel, q: np.ndarray, links: Sequence[str]) -> dict[str, np.ndarray]:
    """World placement (4×4, [m]) of each of ``links`` at ``q``; unknown names are left out."""
    data, _ = _kinematics(model, q)
    tree = model.tree
    return {link: _link_pose(tree, data, link) for link in links
            if link == "universe" or tree.existFrame(link, pin.FrameType.BODY)}


def _loop_frames(model: ClosedLoopModel, data: pin.Data) -> list[tuple[np.ndarray, np.ndarray]]:
    tree = model.tree
    out = []
    for loop in model.loops:
        pred = _link_pose(tree, data, loop.predecessor)
        succ = _link_pose(tree, data, loop.successor)
        out.append((pred @ loop.predecessor_frame, succ @ loop.successor_frame))
    return out


@lru_cache(maxsize=256)
def _size(model: ClosedLoopModel) -> tuple[float, np.ndarray]:
    centres = _stack(model, np.asarray(model.q_ref, dtype=float)[None, :], True, 1.0).centres[0]
    if centres.shape[0] < 1:
        return 1.0, readonly(np.zeros(3))
    centroid = centres.mean(axis=0)
    rms = float(np.sqrt(np.mean(np.sum((centres - centroid) ** 2, axis=1))))
    return (rms if rms > 1e-12 else 1.0), readonly(centroid)


def characteristic_length(model: ClosedLoopModel) -> float:
    """RMS distance of the joint centres from their centroid at the reference pose [m]."""
    return _size(model)[0]


def characteristic_centre(model: ClosedLoopModel) -> np.ndarray:
    """Centroid of the joint centres at the reference pose [m]: the origin twists are ranked at,
    so that moving the world frame changes no decision."""
    return _size(model)[1]


#: Reading one joint placement by index from Pinocchio's ``data.oMi`` costs about as much as
#: copying this many of them out at once (``tolist``): the cheaper of the two is taken.
_READS_PER_COPY = 15


def _placements(model: ClosedLoopModel, qs: np.ndarray, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio's world Jacobian (N, 6, nv), ``[v; ω]``, and the world placements (N, P + 1, 4, 4)
    of ``joints`` [m] at each configuration, the identity (the universe's) last: one
    ``computeJointJacobians`` per pose.

    The placements are read as Python objects, the dearest part of a small model's analysis:
    all joints copied out at once when that is cheaper than indexing the few that are needed.
    """
    tree, data = model.tree, workspace(model)
    n = qs.shape[0]
    jac = np.empty((n, 6, tree.nv))
    flat = tree.nv == 1
    compute = pin.computeJointJacobians
    homogeneous = operator.attrgetter("homogeneous")
    read: list[np.ndarray] = []
    identity = np.eye(4)
    copy_all = len(joints) * _READS_PER_COPY >= tree.njoints
    for k in range(n):
        j = compute(tree, data, qs[k])
        jac[k] = j.reshape(6, 1) if flat else j
        if joints:
            o_mi = data.oMi.tolist() if copy_all else data.oMi
            read.extend(map(homogeneous, map(o_mi.__getitem__, joints)))
        read.append(identity)
    return jac, np.array(read).reshape(n, len(joints) + 1, 4, 4)


def _stack(model: ClosedLoopModel, qs: np.ndarray, with_centres: bool, length: float) -> JointScrews:
    """Twists, loop frames and (optionally) joint centres at each configuration: one Pinocchio call per pose,
    everything else on the whole stack at once."""
    layout = _layout(model)
    n = qs.shape[0]
    placed = layout.placement_joints
    centre_joints = layout.centre_joints if with_centres else np.zeros(0, dtype=int)
    # Each loop frame: its joint's placement (the identity for the universe, after the centres) times its
    # constant offset.
    jac, table = _placements(model, qs, [int(j) for j in placed] + [int(j) for j in centre_joints])
    pred = table[:, layout.predecessor_slot] @ layout.predecessor_offset
    succ = table[:, layout.successor_slot] @ layout.successor_offset
    n_tree = layout.tree_columns.size
    twists = np.empty((n, 6, layout.freedom_edge.size))
    twists[:, :3, :n_tree] = jac[:, 3:, layout.tree_columns]
    twists[:, 3:, :n_tree] = jac[:, :3, layout.tree_columns]
    for loops, columns, local in layout.loop_widths:  # loops of one width at once
        frames = pred[:, loops]
        rotation, position = frames[..., :3, :3], frames[..., :3, 3]  # (N, m, 3, 3), (N, m, 3)
        omega = rotation @ local[:, :3]  # (N, m, 3, w)
        v = rotation @ local[:, 3:] + cross(position[..., None], omega, axis=-2)
        flat_columns = columns.reshape(-1)
        twists[:, :3, flat_columns] = np.swapaxes(omega, 1, 2).reshape(n, 3, -1)
        twists[:, 3:, flat_columns] = np.swapaxes(v, 1, 2).reshape(n, 3, -1)
    for i, column in layout.universal:  # the cross's second axis is fixed in the successor, not in the loop frame
        omega2 = succ[:, i, :3, :3] @ layout.loop_local[i][:3, 1]
        twists[:, :3, column] = omega2
        twists[:, 3:, column] = cross(succ[:, i, :3, 3], omega2, axis=-1)
    centres = np.concatenate([table[:, placed.size:-1, :3, 3], pred[:, :, :3, 3]], axis=1) if with_centres \
        else np.zeros((n, 0, 3))
    return JointScrews(readonly(twists), layout.freedom_edge, layout.freedom_names, length, readonly(pred),
                       readonly(succ), readonly(centres))


def screws(model: ClosedLoopModel, qs: np.ndarray, *, centres: bool = False) -> JointScrews:
    """Unit twists of all freedoms at N configurations (tree joints from Pinocchio's Jacobian,
    loop joints from their frames), one Pinocchio call per configuration.

    Args:
        model: The mechanism.
        qs: (N, nq) configurations, or one (nq,) configuration (then N = 1).
        centres: Also return a point of every joint (for reports).
    """
    stack = np.atleast_2d(np.asarray(qs, dtype=float))
    if stack.shape[1] != model.tree.nq:
        raise ValueError(f"configurations have {stack.shape[1]} coordinates, the model {model.tree.nq}")
    return _stack(model, stack, centres, characteristic_length(model))


def relative_placements(js: JointScrews) -> tuple[np.ndarray, np.ndarray]:
    """Each loop's successor frame in its predecessor frame: rotations (N, L, 3, 3) and
    positions divided by the characteristic length (N, L, 3) [-]."""
    pred, succ = js.predecessor_frames, js.successor_frames
    rotation_t = np.swapaxes(pred[..., :3, :3], -1, -2)  # rigid inverse of the predecessor side
    position = np.einsum("nlij,nlj->nli", rotation_t, succ[..., :3, 3] - pred[..., :3, 3]) / js.length
    return rotation_t @ succ[..., :3, :3], position


def loop_errors(model: ClosedLoopModel, js: JointScrews) -> np.ndarray:
    """(N, L) closure error of each loop [-]: for the subgroup kinds the constrained part of its
    frames' relative placement (position / L and rotation vector), for the others their own
    conditions (as :func:`loop_residuals`)."""
    if js.predecessor_frames.shape[1] == 0:
        return np.zeros((len(js), 0))
    rel_rotation, position = relative_placements(js)
    error = np.concatenate([position, rotation_vector(rel_rotation)], axis=-1)
    out = np.empty((len(js), len(model.loops)))
    for loops, rows in _subgroup_classes(model):  # the subgroup kinds, loops with as many constrained rows at once
        out[:, loops] = np.linalg.norm(np.einsum("nmj,mcj->nmc", error[:, loops], rows), axis=-1)
    for i, loop in enumerate(model.loops):
        if loop.kind in SUBGROUP:
            continue
        if loop.kind == "universal":  # the centres meet and the cross keeps its angle
            assert loop.axis2 is not None
            angle = np.einsum("i,nij,j->n", loop.axis, rel_rotation[:, i], loop.axis2) - loop.axis @ loop.axis2
            out[:, i] = np.hypot(np.linalg.norm(position[:, i], axis=-1), angle)
        elif loop.kind == "sphere_cylinder":  # the centre stays on the axis
            u, w = orthonormal_pair(loop.axis)
            out[:, i] = np.linalg.norm(position[:, i] @ np.stack([u, w]).T, axis=-1)
        else:  # point_contact: the sphere centre stays on the plane
            out[:, i] = np.abs(position[:, i] @ loop.axis)
    return out


def loop_residual(model: ClosedLoopModel, js: JointScrews) -> np.ndarray:
    """(N,) largest closure error of any loop at each configuration [-] (:func:`loop_errors`; 0 without loops)."""
    errors = loop_errors(model, js)
    return errors.max(axis=1) if errors.shape[1] else np.zeros(len(js))


def rotation_vector(rotations: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3) [rad]."""
    cos = np.clip((np.trace(rotations, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([rotations[..., 2, 1] - rotations[..., 1, 2], rotations[..., 0, 2] - rotations[..., 2, 0],
                     rotations[..., 1, 0] - rotations[..., 0, 1]], axis=-1)
    sin = np.sin(angle)
    factor = np.where(sin > 1e-9, angle / np.maximum(2.0 * sin, 1e-300), 0.5)
    return axis * factor[..., None]


@lru_cache(maxsize=64)
def _unit_projectors(model: ClosedLoopModel) -> tuple[np.ndarray, ...]:
    """Each loop's constrained rows in ``[p; θ]`` order, made once per model."""
    out = []
    for loop in model.loops:
        rows = _constrained_rows(loop, 1.0)  # [v; ω] order, matching [p; θ]
        out.append(rows)
    return tuple(out)


@lru_cache(maxsize=64)
def _subgroup_classes(model: ClosedLoopModel) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """The loops of the subgroup kinds by number of constrained rows c: (loops (m,), their rows (m, c, 6))
    in ``[p; θ]`` order, made once per model."""
    rows = _unit_projectors(model)
    classes: dict[int, list[int]] = {}
    for i, loop in enumerate(model.loops):
        if loop.kind in SUBGROUP:
            classes.setdefault(rows[i].shape[0], []).append(i)
    return tuple((readonly(np.array(loops, dtype=int), int), readonly(np.stack([rows[i] for i in loops])))
                 for loops in classes.values())


def coupling_matrix(model: ClosedLoopModel) -> np.ndarray:
    """(c, F) coupling equations ``q̇_s − ratio · q̇_p = 0`` on the freedom rates."""
    column_of: dict[int, int] = {}
    f = 0
    for tj in model.tree_joints:
        for j in tj.joints:
            if model.tree.joints[j].nv == 1:
                column_of[j] = f
            f += model.tree.joints[j].nv
    f += sum(loop.local_freedoms.shape[1] for loop in model.loops)
    rows = np.zeros((len(model.couplings), f))
    for r, coupling in enumerate(model.couplings):
        rows[r, column_of[coupling.successor_joint]] += 1.0
        rows[r, column_of[coupling.predecessor_joint]] -= coupling.ratio
    return rows


@dataclass(frozen=True)
class LoopResiduals:
    """Loop-closure residuals and their Jacobian at one configuration.

    Attributes:
        residual: (R,) scaled residuals (lengths divided by the characteristic length).
        jacobian: (R, nv) derivative with respect to the tree velocity.
        owner: Name of the loop or coupling of each row.
    """

    residual: np.ndarray
    jacobian: np.ndarray
    owner: tuple[str, ...]

    def per_owner(self) -> dict[str, float]:
        """Residual norm of each loop and coupling."""
        out: dict[str, float] = {}
        for name, value in zip(self.owner, self.residual, strict=False):
            out[name] = float(np.hypot(out.get(name, 0.0), value))
        return out


def _constrained_rows(loop: LoopJoint, length: float) -> np.ndarray:
    """Orthonormal rows (in Pinocchio's [v/L; ω] order) spanning the loop's constrained motions."""
    local = np.array(loop.local_freedoms)
    local[3:] /= length
    free = np.vstack([local[3:], local[:3]])  # [v; ω]
    if free.shape[1] == 0:
        return np.eye(6)
    u, sigma, _ = np.linalg.svd(free)
    r = int(np.sum(sigma > 1e-9))
    return u[:, r:].T


@lru_cache(maxsize=64)
def _projectors(model: ClosedLoopModel) -> tuple[np.ndarray, ...]:
    """Each loop's constrained-row projector (scaled), made once per model."""
    length = characteristic_length(model)
    scale = np.diag([1 / length] * 3 + [1.0] * 3)
    return tuple(_constrained_rows(loop, length) @ scale for loop in model.loops)


def _coupling_rows(model: ClosedLoopModel) -> np.ndarray:
    """(K, nv) each coupling's equation on the tree velocity: successor − ratio · predecessor."""
    tree = model.tree
    out = np.zeros((len(model.couplings), tree.nv))
    for k, coupling in enumerate(model.couplings):
        out[k, tree.joints[coupling.successor_joint].idx_v] = 1.0
        out[k, tree.joints[coupling.predecessor_joint].idx_v] -= coupling.ratio
    return out


def coupling_errors(model: ClosedLoopModel, qs: np.ndarray) -> np.ndarray:
    """(N, K) how far each configuration of a stack breaks each coupling: |Δq_s − ratio · Δq_p|,
    Δq measured from the reference pose [rad or m] (the coupling rows of :func:`loop_residuals`)."""
    stack = np.asarray(qs, dtype=float).reshape(-1, model.tree.nq)
    if not model.couplings:
        return np.zeros((stack.shape[0], 0))
    rows = _coupling_rows(model)
    tree = model.tree
    joints = [tree.joints[j] for j in {c.successor_joint for c in model.couplings}
              | {c.predecessor_joint for c in model.couplings}]
    if all(joint.nq == 1 and joint.nv == 1 for joint in joints):  # vector-space joints: Δq = q − q_ref, all at once
        dq = np.zeros((stack.shape[0], tree.nv))
        for joint in joints:
            dq[:, joint.idx_v] = stack[:, joint.idx_q] - model.q_ref[joint.idx_q]
    else:
        dq = np.array([difference(model, model.q_ref, q) for q in stack]).reshape(-1, tree.nv)
    return np.abs(dq @ rows.T)


def loop_residuals(model: ClosedLoopModel, q: np.ndarray) -> LoopResiduals:
    """Residuals of every loop (relative placement of its two frames) and coupling."""
    tree = model.tree
    data, _ = _kinematics(model, q)
    length = characteristic_length(model)
    projectors = _projectors(model)
    rows, jac_rows, owner = [], [], []
    for k, (loop, (o_m_p, o_m_s)) in enumerate(zip(model.loops, _loop_frames(model, data), strict=False)):
        # (6, nv) also when nv = 1 (the binding then returns a vector)
        j_p = np.reshape(pin.getJointJacobian(tree, data, loop.predecessor_body, pin.ReferenceFrame.WORLD), (6, -1))
        j_s = np.reshape(pin.getJointJacobian(tree, data, loop.successor_body, pin.ReferenceFrame.WORLD), (6, -1))
        s_inv = pin.SE3(o_m_s).inverse()
        delta = s_inv.action @ (j_s - j_p)  # (6, nv) right perturbation of rel, [v; ω]
        # The predecessor frame's inverse is rigid: Rᵀ and −Rᵀp, no general 4×4 solve.
        r_p = o_m_p[:3, :3]
        rotation, position = r_p.T @ o_m_s[:3, :3], r_p.T @ (o_m_s[:3, 3] - o_m_p[:3, 3])
        if loop.kind in SUBGROUP:
            rel_se3 = pin.SE3(rotation, position)
            projector = projectors[k]
            rows.append(projector @ pin.log6(rel_se3).vector)
            jac_rows.append(projector @ pin.Jlog6(rel_se3) @ delta)
        else:
            d_pos = np.hstack([rotation, np.zeros((3, 3))]) @ delta / length  # d(p/L)
            if loop.kind == "universal":
                assert loop.axis2 is not None
                a1, a2 = loop.axis, loop.axis2
                rows.append(np.concatenate([position / length, [a1 @ rotation @ a2 - a1 @ a2]]))
                d_ang = cross(a2, rotation.T @ a1) @ delta[3:]
                jac_rows.append(np.vstack([d_pos, d_ang[None, :]]))
            elif loop.kind == "sphere_cylinder":
                u, w = orthonormal_pair(loop.axis)
                basis = np.vstack([u, w])
                rows.append(basis @ position / length)
                jac_rows.append(basis @ d_pos)
            else:  # point_contact: the sphere centre stays on the plane
                rows.append(np.array([loop.axis @ position / length]))
                jac_rows.append((loop.axis @ d_pos)[None, :])
        owner.extend([loop.name] * rows[-1].shape[0])
    if model.couplings:
        dq = pin.difference(tree, model.q_ref, np.asarray(q, dtype=float))
        for coupling, row in zip(model.couplings, _coupling_rows(model), strict=True):
            rows.append(np.array([row @ dq]))
            jac_rows.append(row[None, :])
            owner.append(coupling.name)
    if not rows:
        return LoopResiduals(np.zeros(0), np.zeros((0, tree.nv)), ())
    return LoopResiduals(np.concatenate(rows), np.vstack(jac_rows), tuple(owner))


def integrate(model: ClosedLoopModel, q: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """Configuration reached from ``q`` by the velocity increment ``dv`` (Pinocchio's integrate)."""
    return np.asarray(pin.integrate(model.tree, np.asarray(q, dtype=float), np.asarray(dv, dtype=float)))


def difference(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Velocity that takes ``q0`` to ``q1`` in unit time (Pinocchio's difference)."""
    return np.asarray(pin.difference(model.tree, np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)))


def interpolate(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    """Configuration a fraction ``s`` of the way from ``q0`` to ``q1`` (Pinocchio's interpolate)."""
    return np.asarray(pin.interpolate(model.tree, np.asarray(q0, dtype=float), np.asarray(q1, dtype=float), s))


def perturb(model: ClosedLoopModel, q: np.ndarray, rng: np.random.Generator, size: float) -> np.ndarray:
    """A random configuration near ``q``: rotations by ~``size`` rad, translations by ~``size``·L."""
    tree = model.tree
    length = characteristic_length(model)
    dv = rng.normal(0.0, size, tree.nv)
    dv[_translational(model)] *= length
    return integrate(model, q, dv)


def _coordinate(model: ClosedLoopModel, name: str) -> tuple[int, int, int]:
    tree = model.tree
    if not tree.existJointName(name):
        raise KeyError(name)
    joint = tree.joints[tree.getJointId(name)]
    return joint.idx_q, joint.nq, joint.idx_v


def set_joint_values(model: ClosedLoopModel, q: np.ndarray, values: Mapping[str, float | np.ndarray]) -> np.ndarray:
    """Copy of ``q`` (nq,), or of a stack (N, nq), with one-freedom tree joints set to ``values``
    [rad or m]: numbers, or (N,) arrays for a stack.

    Raises:
        KeyError: Unknown joint name.
        ValueError: The joint has more than one freedom.
    """
    out = np.array(q, dtype=float)
    for name, value in values.items():
        idx_q, nq, _ = _coordinate(model, name)
        if nq == 1:
            out[..., idx_q] = value
        elif nq == 2:
            out[..., idx_q], out[..., idx_q + 1] = np.cos(value), np.sin(value)
        else:
            raise ValueError(name)
    return out


def joint_values(model: ClosedLoopModel, q: np.ndarray) -> dict[str, float]:
    """Value of every one-freedom tree joint [rad or m] (continuous joints as angles)."""
    tree = model.tree
    out: dict[str, float] = {}
    for j in range(1, tree.njoints):
        joint = tree.joints[j]
        if joint.nq == 1:
            out[tree.names[j]] = float(q[joint.idx_q])
        elif joint.nq == 2 and joint.nv == 1:
            out[tree.names[j]] = float(np.arctan2(q[joint.idx_q + 1], q[joint.idx_q]))
    return out


def held_values(model: ClosedLoopModel, q: np.ndarray, values: Mapping[str, float | np.ndarray]
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the one-freedom joints named in ``values`` are in ``q`` (nq,) or a stack (N, nq), and
    where ``values`` takes them [rad or m], as (..., d) arrays, with each joint's unit (d,) [-, or m]:
    the characteristic length for a translation, 1 for a rotation. A continuous joint's target is
    the angle nearest its value in ``q``.

    Raises:
        KeyError: Unknown joint name.
        ValueError: The joint has more than one freedom.
    """
    qs = np.asarray(q, dtype=float)
    length = characteristic_length(model)
    here, there, unit = [], [], []
    for name, value in values.items():
        idx_q, nq, idx_v = _coordinate(model, name)
        target = np.broadcast_to(np.asarray(value, dtype=float), qs.shape[:-1])
        if nq == 1:
            here.append(qs[..., idx_q])
            there.append(target)
            unit.append(length if _translational(model)[idx_v] else 1.0)
        elif nq == 2:
            angle = np.arctan2(qs[..., idx_q + 1], qs[..., idx_q])
            here.append(angle)
            there.append(angle + np.angle(np.exp(1j * (target - angle))))
            unit.append(1.0)
        else:
            raise ValueError(name)
    shape = (*qs.shape[:-1], len(here))
    if not here:
        return np.zeros(shape), np.zeros(shape), np.ones(0)
    return np.stack(here, axis=-1), np.stack(there, axis=-1), np.array(unit)


def velocity_indices(model: ClosedLoopModel, names: list[str]) -> list[int]:
    """Velocity indices of the named tree joints."""
    out: list[int] = []
    for name in names:
        _, _, idx_v = _coordinate(model, name)
        nv = model.tree.joints[model.tree.getJointId(name)].nv
        out.extend(range(idx_v, idx_v + nv))
    return out


def sizes(model: ClosedLoopModel) -> tuple[int, int]:
    """(nq, nv): configuration and velocity sizes of the model's tree."""
    return int(model.tree.nq), int(model.tree.nv)


def is_joint(model: ClosedLoopModel, name: str) -> bool:
    """Whether ``name`` is a joint of the tree (the universe is not)."""
    return name != "universe" and bool(model.tree.existJointName(name))


def joint_freedoms(model: ClosedLoopModel, name: str) -> int:
    """Number of freedoms (nv) of the named tree joint.

    Raises:
        KeyError: Unknown joint name.
    """
    if not is_joint(model, name):
        raise KeyError(name)
    return int(model.tree.joints[model.tree.getJointId(name)].nv)


def joint_name(model: ClosedLoopModel, index: int) -> str:
    """Name of the tree's Pinocchio joint ``index`` (as couplings refer to joints)."""
    return str(model.tree.names[index])


def tree_columns(model: ClosedLoopModel) -> np.ndarray:
    """(F_tree,) velocity index of each tree freedom, in freedom order."""
    return _layout(model).tree_columns


def scaled_step(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray, length: float) -> float:
    """Size of the step from ``q0`` to ``q1``: the largest joint motion [rad], translations
    divided by ``length`` [m]."""
    dv = difference(model, q0, q1)
    scale = _translational(model) / length + ~_translational(model)
    return float(np.max(np.abs(dv) * scale)) if dv.size else 0.0


def velocity_scale(model: ClosedLoopModel) -> np.ndarray:
    """(nv,) the characteristic length [m] for each translation coordinate, 1 for the others: a
    velocity ``dv`` is ``velocity_scale · x`` for x in scaled units (rad, lengths / L)."""
    return np.where(_translational(model), characteristic_length(model), 1.0)


@lru_cache(maxsize=64)
def _translational(model: ClosedLoopModel) -> np.ndarray:
    """(nv,) whether each velocity coordinate is a translation (it turns nothing, at any pose)."""
    jacobian = _kinematics(model, model.q_ref)[1]
    return readonly(np.linalg.norm(jacobian[3:], axis=0) < 1e-12, bool)


def is_revolute(model: ClosedLoopModel, name: str) -> bool:
    """Whether the named one-freedom tree joint turns (its coordinate is an angle [rad])."""
    index = model.tree.getJointId(name)
    joint = model.tree.joints[index]
    return not bool(_translational(model)[joint.idx_v])


def coordinate_unit(model: ClosedLoopModel, name: str) -> str:
    """The unit of a one-freedom tree joint's coordinate: ``rad`` when it turns, else ``m``."""
    return "rad" if is_revolute(model, name) else "m"


def loop_velocities(model: ClosedLoopModel, q: np.ndarray) -> list[np.ndarray]:
    """Each loop's relative velocity of successor to predecessor, (6, nv) per loop, ``[v/L; ω]``
    in the loop frame at its origin (L the characteristic length)."""
    tree = model.tree
    data, _ = _kinematics(model, q)
    length = characteristic_length(model)
    out = []
    for loop in model.loops:
        j_p = np.reshape(pin.getJointJacobian(tree, data, loop.predecessor_body, pin.ReferenceFrame.WORLD), (6, -1)) \
            if loop.predecessor_body else np.zeros((6, tree.nv))  # (6, nv) also when nv = 1
        j_s = np.reshape(pin.getJointJacobian(tree, data, loop.successor_body, pin.ReferenceFrame.WORLD), (6, -1)) \
            if loop.successor_body else np.zeros((6, tree.nv))
        frame = pin.SE3(_link_pose(tree, data, loop.predecessor) @ loop.predecessor_frame)
        relative = frame.inverse().action @ (j_s - j_p)
        relative[:3] /= length
        out.append(relative)
    return out


def anchor_constraint(model: ClosedLoopModel, loop: LoopJoint, point: bool) -> Any:
    """Pinocchio's constraint model of one loop: a point anchor (translations only) or a frame anchor.

    Its rows are Pinocchio's ``[v; ω]`` of the successor frame relative to the predecessor's.
    """
    tree = model.tree

    def anchor(link: str, body: int, frame: np.ndarray) -> tuple[int, pin.SE3]:
        if link == "universe" or body == 0 and not tree.existFrame(link):
            return 0, pin.SE3(frame)
        f = tree.frames[tree.getFrameId(link, pin.FrameType.BODY)]
        return int(f.parentJoint), f.placement * pin.SE3(frame)

    j1, m1 = anchor(loop.predecessor, loop.predecessor_body, loop.predecessor_frame)
    j2, m2 = anchor(loop.successor, loop.successor_body, loop.successor_frame)
    kind = pin.PointAnchorConstraintModel if point else pin.FrameAnchorConstraintModel
    return kind(tree, j1, m1, j2, m2)


def outside_limits(model: ClosedLoopModel, values: Mapping[str, float]) -> list[tuple[str, float, float, float]]:
    """One-coordinate joints of ``values`` set outside the file's ``<limit>``: (joint, value, lower, upper) [rad or m].

    Joints without a coordinate of their own, unknown names and unlimited joints are
    left out (the caller reports unknown names).
    """
    tree = model.tree
    out = []
    for name, value in values.items():
        if not is_joint(model, name):
            continue
        joint = tree.joints[tree.getJointId(name)]
        if joint.nq != 1:
            continue
        lower, upper = float(tree.lowerPositionLimit[joint.idx_q]), float(tree.upperPositionLimit[joint.idx_q])
        if not (np.isfinite(lower) and np.isfinite(upper)) or lower > upper or max(-lower, upper) > 1e300:
            continue
        slack = 1e-9 * max(1.0, abs(lower), abs(upper))
        if value < lower - slack or value > upper + slack:
            out.append((name, float(value), lower, upper))
    return out
