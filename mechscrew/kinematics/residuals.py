"""How far the loops and couplings are from closing: residuals, their Jacobian, per-loop errors of a stack.

Lengths are divided by the model's characteristic length, so residuals are unitless.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.kinematics.context import SUBGROUP, context_of, pin
from mechscrew.kinematics.coordinates import difference
from mechscrew.kinematics.joint_screws import JointScrews, link_pose
from mechscrew.utils import TINY, cross
from urdf_ext import ClosedLoopModel, orthonormal_pair

__all__ = ["LoopResiduals", "coupling_errors", "coupling_matrix", "loop_errors", "loop_residual", "loop_residuals",
           "loop_velocities", "relative_placements", "rotation_vector"]

#: Below this sine of the rotation angle [-] the factor angle / (2 sin) takes its limit, 1/2.
_SMALL_SINE = 1e-9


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


def relative_placements(js: JointScrews) -> tuple[np.ndarray, np.ndarray]:
    """Each loop's successor frame in its predecessor frame: rotations (N, L, 3, 3) and
    positions divided by the characteristic length (N, L, 3) [-]."""
    pred, succ = js.predecessor_frames, js.successor_frames
    rotation_t = np.swapaxes(pred[..., :3, :3], -1, -2)  # rigid inverse of the predecessor side
    position = np.einsum("nlij,nlj->nli", rotation_t, succ[..., :3, 3] - pred[..., :3, 3]) / js.length
    return rotation_t @ succ[..., :3, :3], position


def rotation_vector(rotations: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3) [rad]."""
    cos = np.clip((np.trace(rotations, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([rotations[..., 2, 1] - rotations[..., 1, 2], rotations[..., 0, 2] - rotations[..., 2, 0],
                     rotations[..., 1, 0] - rotations[..., 0, 1]], axis=-1)
    sin = np.sin(angle)
    factor = np.where(sin > _SMALL_SINE, angle / np.maximum(2.0 * sin, TINY), 0.5)
    return axis * factor[..., None]


def loop_errors(model: ClosedLoopModel, js: JointScrews) -> np.ndarray:
    """(N, L) closure error of each loop [-]: for the subgroup kinds the constrained part of its
    frames' relative placement (position / L and rotation vector), for the others their own
    conditions (as :func:`loop_residuals`)."""
    if js.predecessor_frames.shape[1] == 0:
        return np.zeros((len(js), 0))
    rel_rotation, position = relative_placements(js)
    error = np.concatenate([position, rotation_vector(rel_rotation)], axis=-1)
    out = np.empty((len(js), len(model.loops)))
    for loops, rows in context_of(model).rows.subgroup_classes:  # loops with as many constrained rows at once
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


def coupling_matrix(model: ClosedLoopModel) -> np.ndarray:
    """(c, F) coupling equations ``q̇_s − ratio · q̇_p = 0`` on the freedom rates: the context's
    equations on the tree velocity (:attr:`LoopRows.couplings`) read at each tree freedom's column."""
    context = context_of(model)
    layout = context.layout
    rows = np.zeros((len(model.couplings), layout.freedom_edge.size))
    rows[:, :layout.tree_columns.size] = context.rows.couplings[:, layout.tree_columns]
    return rows


def coupling_errors(model: ClosedLoopModel, qs: np.ndarray) -> np.ndarray:
    """(N, K) how far each configuration of a stack breaks each coupling: |Δq_s − ratio · Δq_p|,
    Δq measured from the reference pose [rad or m] (the coupling rows of :func:`loop_residuals`)."""
    stack = np.asarray(qs, dtype=float).reshape(-1, model.tree.nq)
    if not model.couplings:
        return np.zeros((stack.shape[0], 0))
    rows = context_of(model).rows.couplings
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
    context = context_of(model)
    tree, data = context.tree, context.data
    context.kinematics(q)
    length = context.length
    projectors = context.rows.projectors
    rows, jac_rows, owner = [], [], []
    for k, loop in enumerate(model.loops):
        o_m_p = link_pose(tree, data, loop.predecessor) @ loop.predecessor_frame
        o_m_s = link_pose(tree, data, loop.successor) @ loop.successor_frame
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
        for coupling, row in zip(model.couplings, context.rows.couplings, strict=True):
            rows.append(np.array([row @ dq]))
            jac_rows.append(row[None, :])
            owner.append(coupling.name)
    if not rows:
        return LoopResiduals(np.zeros(0), np.zeros((0, tree.nv)), ())
    return LoopResiduals(np.concatenate(rows), np.vstack(jac_rows), tuple(owner))


def loop_velocities(model: ClosedLoopModel, q: np.ndarray) -> list[np.ndarray]:
    """Each loop's relative velocity of successor to predecessor, (6, nv) per loop, ``[v/L; ω]``
    in the loop frame at its origin (L the characteristic length)."""
    context = context_of(model)
    tree, data = context.tree, context.data
    context.kinematics(q)
    out = []
    for loop in model.loops:
        j_p = np.reshape(pin.getJointJacobian(tree, data, loop.predecessor_body, pin.ReferenceFrame.WORLD), (6, -1)) \
            if loop.predecessor_body else np.zeros((6, tree.nv))  # (6, nv) also when nv = 1
        j_s = np.reshape(pin.getJointJacobian(tree, data, loop.successor_body, pin.ReferenceFrame.WORLD), (6, -1)) \
            if loop.successor_body else np.zeros((6, tree.nv))
        frame = pin.SE3(link_pose(tree, data, loop.predecessor) @ loop.predecessor_frame)
        relative = frame.inverse().action @ (j_s - j_p)
        relative[:3] /= context.length
        out.append(relative)
    return out
