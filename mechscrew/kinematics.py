"""The Pinocchio bridge: joint screws and loop residuals at a configuration.

This is the only module of :mod:`mechscrew` that imports Pinocchio. Pinocchio's
motions are ``[v; ω]``; everything returned here is ``[ω; v]`` at the world origin.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin

from urdf_ext import ClosedLoopModel, LoopJoint
from urdf_ext._joint_types import orthonormal_pair

__all__ = [
    "JointScrews",
    "LoopResiduals",
    "characteristic_length",
    "coupling_matrix",
    "difference",
    "integrate",
    "interpolate",
    "joint_values",
    "loop_residuals",
    "perturb",
    "screws",
    "set_joint_values",
    "velocity_indices",
    "workspace",
]

_SUBGROUP = {"fixed", "revolute", "continuous", "prismatic", "helical", "cylindrical", "spherical", "planar"}


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class JointScrews:
    """Unit twists of every freedom at one configuration, world frame, ``[ω; v]``.

    Attributes:
        twists: (6, F) twists in physical units (v in [m/s] per unit rate).
        freedom_edge: (F,) edge position (tree joints then loops) of each freedom.
        freedom_names: Name of each freedom.
        centres: (E, 3) a point of each joint [m].
        length: Characteristic length of the model [m].
        frames: World placement (4×4) of each loop's frame on its predecessor side [m].
    """

    twists: np.ndarray
    freedom_edge: np.ndarray
    freedom_names: tuple[str, ...]
    centres: np.ndarray
    length: float
    frames: tuple[np.ndarray, ...] = ()


def _swap(motion_vw: np.ndarray) -> np.ndarray:
    return np.concatenate([motion_vw[3:], motion_vw[:3]], axis=0)


def _world_twists(placement: np.ndarray, local_wv: np.ndarray) -> np.ndarray:
    """Transform local ``[ω; v]`` twists at a frame to the world origin."""
    rotation, position = placement[:3, :3], placement[:3, 3]
    omega = rotation @ local_wv[:3]
    v = rotation @ local_wv[3:] + np.cross(position, omega, axis=0)
    return np.vstack([omega, v])


def _link_pose(tree: pin.Model, data: pin.Data, link: str) -> np.ndarray:
    if link == "universe":
        return np.eye(4)
    return np.asarray(data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous)


def _loop_frames(model: ClosedLoopModel, data: pin.Data) -> list[tuple[np.ndarray, np.ndarray]]:
    tree = model.tree
    out = []
    for loop in model.loops:
        pred = _link_pose(tree, data, loop.predecessor)
        succ = _link_pose(tree, data, loop.successor)
        out.append((pred @ loop.predecessor_frame, succ @ loop.successor_frame))
    return out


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


@lru_cache(maxsize=256)
def characteristic_length(model: ClosedLoopModel) -> float:
    """RMS distance of the joint centres from their centroid at the reference pose [m]."""
    data = model.tree.createData()  # its own: callers hold the shared workspace mid-computation
    pin.forwardKinematics(model.tree, data, np.asarray(model.q_ref, dtype=float))
    pin.updateFramePlacements(model.tree, data)
    centres = _centres(model, data)
    if centres.shape[0] < 2:
        return 1.0
    rms = float(np.sqrt(np.mean(np.sum((centres - centres.mean(axis=0)) ** 2, axis=1))))
    return rms if rms > 1e-12 else 1.0


def _centres(model: ClosedLoopModel, data: pin.Data) -> np.ndarray:
    points = [np.asarray(data.oMi[tj.joints[-1]].translation) for tj in model.tree_joints]
    points += [frames[0][:3, 3] for frames in _loop_frames(model, data)]
    return np.array(points).reshape(-1, 3)


def screws(model: ClosedLoopModel, q: np.ndarray) -> JointScrews:
    """Unit twists of all freedoms (tree joints from Pinocchio's Jacobian, loops from their frames).

    Args:
        model: The mechanism.
        q: Configuration (Pinocchio ``nq`` vector).
    """
    data, jacobian = _kinematics(model, q)
    tree = model.tree
    columns: list[np.ndarray] = []
    edges: list[int] = []
    names: list[str] = []
    for e, tj in enumerate(model.tree_joints):
        for j in tj.joints:
            joint = tree.joints[j]
            columns.append(_swap(jacobian[:, joint.idx_v : joint.idx_v + joint.nv]))
            edges.extend([e] * joint.nv)
        names.extend(tj.freedom_names)
    loop_frames = _loop_frames(model, data)
    for i, (loop, (frame, successor)) in enumerate(zip(model.loops, loop_frames, strict=False)):
        local = loop.local_freedoms
        world = _world_twists(frame, local)
        if loop.kind == "universal":
            # The cross's second axis is fixed in the successor, not in the loop frame.
            world[:, 1:] = _world_twists(successor, local[:, 1:])
        columns.append(world)
        edges.extend([len(model.tree_joints) + i] * local.shape[1])
        names.extend(loop.freedom_names)
    twists = np.hstack(columns) if columns else np.zeros((6, 0))
    return JointScrews(
        _readonly(twists), np.array(edges, dtype=int), tuple(names), _readonly(_centres(model, data)),
        characteristic_length(model), tuple(_readonly(f) for f, _ in loop_frames),
    )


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
        rel = np.linalg.solve(o_m_p, o_m_s)
        rotation, position = rel[:3, :3], rel[:3, 3]
        if loop.kind in _SUBGROUP:
            rel_se3 = pin.SE3(rotation, position)
            projector = projectors[k]
            rows.append(projector @ pin.log6(rel_se3).vector)
            jac_rows.append(projector @ pin.Jlog6(rel_se3) @ delta)
        else:
            d_pos = np.hstack([rotation, np.zeros((3, 3))]) @ delta / length  # d(p/L)
            if loop.kind == "universal":
                assert loop.axis2 is not None
                a1, a2 = loop.axis, loop.axis2
                rows.append(np.concatenate([position / length, [a1 @ rotation @ a2]]))
                d_ang = np.cross(a2, rotation.T @ a1) @ delta[3:]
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
        for coupling in model.couplings:
            s = tree.joints[coupling.successor_joint].idx_v
            p = tree.joints[coupling.predecessor_joint].idx_v
            row = np.zeros(tree.nv)
            row[s], row[p] = 1.0, -coupling.ratio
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
    jacobian = _kinematics(model, q)[1]
    translational = np.linalg.norm(jacobian[3:], axis=0) < 1e-12
    dv[translational] *= length
    return integrate(model, q, dv)


def _coordinate(model: ClosedLoopModel, name: str) -> tuple[int, int, int]:
    tree = model.tree
    if not tree.existJointName(name):
        raise KeyError(name)
    joint = tree.joints[tree.getJointId(name)]
    return joint.idx_q, joint.nq, joint.idx_v


def set_joint_values(model: ClosedLoopModel, q: np.ndarray, values: dict[str, float]) -> np.ndarray:
    """Copy of ``q`` with one-freedom tree joints set to ``values`` [rad or m].

    Raises:
        KeyError: Unknown joint name.
        ValueError: The joint has more than one freedom.
    """
    out = np.array(q, dtype=float)
    for name, value in values.items():
        idx_q, nq, _ = _coordinate(model, name)
        if nq == 1:
            out[idx_q] = value
        elif nq == 2:
            out[idx_q : idx_q + 2] = (np.cos(value), np.sin(value))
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


def velocity_indices(model: ClosedLoopModel, names: list[str]) -> list[int]:
    """Velocity indices of the named tree joints."""
    out: list[int] = []
    for name in names:
        _, _, idx_v = _coordinate(model, name)
        nv = model.tree.joints[model.tree.getJointId(name)].nv
        out.extend(range(idx_v, idx_v + nv))
    return out
