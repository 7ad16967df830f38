"""The two routes a user would pick instead of mechscrew: MuJoCo's and Pinocchio's own.

Each route gives, per pose, the rank of the loop-closure constraint Jacobian of the same
mechanism (tree coordinates, every constrained row of every loop), hence

* net freedom ``F_N = nv − rank`` (the tree coordinates are minimal: a loop joint's own
  freedoms are not coordinates, and each loop's rows are exactly its constrained
  directions, so ``F − m`` of Davies equals ``nv − rank``), and
* redundant constraints ``C_N = rows − rank``, with ``rows`` the number of constraints
  the loops impose (λ − f per loop).

MuJoCo has no equality for every loop type: a spherical loop is one ``connect`` (3 rows),
a weld a ``weld`` (6), a revolute loop two ``connect`` on its axis, one loop-length apart
(6 rows that impose 5 constraints: the loop's rows count as 5, the sixth is the
representation's own, not the mechanism's). Pinocchio's route selects the constrained
rows of a 6D constraint in the loop frame. Other loop types are refused (no benchmark
model has them).

The MJCF is written here from the Pinocchio tree (``mechscrew.design.export.to_mjcf`` writes the
``<equality>`` block only, and only the minimal rows, which would hide the redundant
constraints): one body per Pinocchio joint, placed by ``jointPlacements``, so that a
MuJoCo ``qpos`` is the Pinocchio ``q`` (quaternions reordered); loops tie two sites, one
on each side's frame, so the anchors do not depend on ``qpos0``. No geometry, contacts
and limits disabled: the only constraint rows are the loops'.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
from lxml import etree

from urdf_ext import ClosedLoopModel

__all__ = ["MujocoRoute", "PinocchioRoute", "constrained_rows", "loop_anchors", "mjcf", "rank_of"]

#: Relative singular-value threshold shared by every route (mechscrew's default).
RANK_TOL = 1e-8

_HINGE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
_SLIDE = {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}
_CIRCLE = {"JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned"}


def rank_of(sigma: np.ndarray, tol: float = RANK_TOL) -> int:
    """Number of singular values above ``tol`` times the largest."""
    if sigma.size == 0 or sigma[0] <= 0.0:
        return 0
    return int(np.sum(sigma > tol * sigma[0]))


def loop_anchors(model: ClosedLoopModel) -> list[tuple[int, np.ndarray, int, np.ndarray]]:
    """Each loop's frames as (joint, 4×4 placement in that joint's frame), predecessor then successor."""
    tree = model.tree
    out = []
    for loop in model.loops:
        sides = []
        for link, frame in ((loop.predecessor, loop.predecessor_frame), (loop.successor, loop.successor_frame)):
            if link == "universe" or not tree.existFrame(link):
                sides.append((0, np.asarray(frame, dtype=float)))
            else:
                f = tree.frames[tree.getFrameId(link, pin.FrameType.BODY)]
                sides.append((int(f.parentJoint), np.asarray(f.placement.homogeneous) @ frame))
        out.append((sides[0][0], sides[0][1], sides[1][0], sides[1][1]))
    return out


def constrained_rows(model: ClosedLoopModel) -> list[np.ndarray]:
    """Each loop's constrained directions, orthonormal rows (c, 6) in Pinocchio's ``[v; ω]`` order."""
    out = []
    for loop in model.loops:
        local = np.asarray(loop.local_freedoms, dtype=float)
        free = np.vstack([local[3:], local[:3]])
        if free.shape[1] == 0:
            out.append(np.eye(6))
            continue
        u, sigma, _ = np.linalg.svd(free)
        out.append(u[:, int(np.sum(sigma > 1e-9)):].T)
    return out


def _check_kinds(model: ClosedLoopModel) -> None:
    if model.couplings:
        raise NotImplementedError(f"{model.name}: couplings are not benchmarked")
    for loop in model.loops:
        if loop.kind not in ("spherical", "revolute", "continuous", "fixed"):
            raise NotImplementedError(f"{model.name}: loop {loop.name} of type {loop.kind}")


def _quat_wxyz(rotation: np.ndarray) -> str:
    x, y, z, w = pin.Quaternion(np.asarray(rotation)).coeffs()
    return f"{w:.17g} {x:.17g} {y:.17g} {z:.17g}"


def _vec(v: np.ndarray) -> str:
    return " ".join(f"{float(x):.17g}" for x in v)


def mjcf(model: ClosedLoopModel) -> tuple[str, list[tuple[str, int, int]]]:
    """The mechanism as MJCF, and the (kind, Pinocchio idx_q, MuJoCo joint index) of each joint."""
    _check_kinds(model)
    tree = model.tree
    data = tree.createData()
    pin.forwardKinematics(tree, data, pin.neutral(tree))
    root = etree.Element("mujoco", model=model.name)
    etree.SubElement(root, "compiler", angle="radian", autolimits="true")
    option = etree.SubElement(root, "option", jacobian="dense", gravity="0 0 0")
    etree.SubElement(option, "flag", contact="disable", limit="disable", frictionloss="disable")
    world = etree.SubElement(root, "worldbody")
    bodies = {0: world}
    joints: list[tuple[str, int, int]] = []
    for j in range(1, tree.njoints):
        joint = tree.joints[j]
        placement = tree.jointPlacements[j]
        body = etree.SubElement(bodies[tree.parents[j]], "body", name=f"b{j}", pos=_vec(placement.translation),
                                quat=_quat_wxyz(placement.rotation))
        etree.SubElement(body, "inertial", pos="0 0 0", mass="1", diaginertia="0.01 0.01 0.01")
        kind = joint.shortname()
        subspace = np.asarray(data.joints[j].S).reshape(6, -1)  # [v; ω] in the joint frame
        if kind in _HINGE or kind in _CIRCLE:
            etree.SubElement(body, "joint", name=tree.names[j], type="hinge", axis=_vec(subspace[3:, 0]))
            joints.append(("circle" if kind in _CIRCLE else "scalar", joint.idx_q, len(joints)))
        elif kind in _SLIDE:
            etree.SubElement(body, "joint", name=tree.names[j], type="slide", axis=_vec(subspace[:3, 0]))
            joints.append(("scalar", joint.idx_q, len(joints)))
        elif kind == "JointModelSpherical":
            etree.SubElement(body, "joint", name=tree.names[j], type="ball")
            joints.append(("ball", joint.idx_q, len(joints)))
        elif kind == "JointModelFreeFlyer":
            etree.SubElement(body, "freejoint", name=tree.names[j])
            joints.append(("free", joint.idx_q, len(joints)))
        else:
            raise NotImplementedError(f"{model.name}: joint {tree.names[j]} of type {kind}")
        bodies[j] = body
    equality = etree.SubElement(root, "equality")
    length = _length(model)
    for loop, (jp, mp, js, ms) in zip(model.loops, loop_anchors(model), strict=True):
        points = [np.zeros(3)]
        if loop.kind in ("revolute", "continuous"):
            points.append(length * np.asarray(loop.axis, dtype=float))
        for k, point in enumerate(points):
            names = []
            for side, (joint, frame) in enumerate(((jp, mp), (js, ms))):
                name = f"{loop.name}_{side}_{k}"
                etree.SubElement(bodies[joint], "site", name=name, pos=_vec(frame[:3, :3] @ point + frame[:3, 3]),
                                 quat=_quat_wxyz(frame[:3, :3]))
                names.append(name)
            tag = "weld" if loop.kind == "fixed" else "connect"
            etree.SubElement(equality, tag, name=f"{loop.name}_{k}", site1=names[0], site2=names[1])
    return etree.tostring(root, pretty_print=True).decode(), joints


def _length(model: ClosedLoopModel) -> float:
    from mechscrew.kinematics import characteristic_length

    return characteristic_length(model)


@dataclass
class MujocoRoute:
    """MuJoCo the lean way: ``mj_kinematics``, ``mj_comPos``, ``mj_makeConstraint``, the equality
    rows of the dense ``efc_J``, one SVD (:meth:`ranks`).

    That is what a careful MuJoCo user calls for a constraint Jacobian: the body poses, the
    joint axes in the centre-of-mass frame (``cdof``, which the Jacobians read) and the
    constraint rows; no inertia, actuation or constraint solve. :meth:`ranks_forward` runs
    ``mj_forward`` instead (all of it), kept as a labelled second line.
"""

    model: ClosedLoopModel

    def __post_init__(self) -> None:
        xml, self.joints = mjcf(self.model)
        self.mj = mujoco.MjModel.from_xml_string(xml)
        self.mj.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
        self.data = mujoco.MjData(self.mj)
        if mujoco.mj_isSparse(self.mj):
            raise RuntimeError("MuJoCo Jacobian is sparse")
        self.nv = self.mj.nv
        self.rows = sum(c.shape[0] for c in constrained_rows(self.model))
        self.xml = xml
        # q → qpos: scalar joints by one index map, the rest one by one.
        scalar = [(iq, int(self.mj.jnt_qposadr[jm])) for kind, iq, jm in self.joints if kind == "scalar"]
        self._q_index = np.array([s[0] for s in scalar], dtype=int)
        self._qpos_index = np.array([s[1] for s in scalar], dtype=int)
        self._other = [(kind, iq, int(self.mj.jnt_qposadr[jm])) for kind, iq, jm in self.joints if kind != "scalar"]

    def qpos(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo ``qpos`` of the Pinocchio configuration ``q``."""
        out = np.zeros(self.mj.nq)
        out[self._qpos_index] = q[self._q_index]
        for kind, iq, adr in self._other:
            if kind == "circle":
                out[adr] = np.arctan2(q[iq + 1], q[iq])
            elif kind == "ball":
                out[adr:adr + 4] = q[iq + 3], q[iq], q[iq + 1], q[iq + 2]
            else:  # free: position, then quaternion w x y z
                out[adr:adr + 3] = q[iq:iq + 3]
                out[adr + 3:adr + 7] = q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]
        return out

    def prepare(self, qs: np.ndarray) -> np.ndarray:
        """The poses as MuJoCo ``qpos`` (N, nq): a MuJoCo user has them so; not part of the timed route."""
        return np.array([self.qpos(q) for q in qs]).reshape(len(qs), self.mj.nq)

    def ranks(self, qpos: np.ndarray) -> np.ndarray:
        """Rank of the equality-constraint Jacobian at each pose (N,), poses as ``qpos`` (see :meth:`prepare`)."""
        return self._ranks(qpos, (mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_makeConstraint))

    def ranks_forward(self, qpos: np.ndarray) -> np.ndarray:
        """:meth:`ranks` through ``mj_forward`` (inertia, actuation and the constraint solve included)."""
        return self._ranks(qpos, (mujoco.mj_forward,))

    def _ranks(self, qpos: np.ndarray, steps: tuple[Callable[[Any, Any], None], ...]) -> np.ndarray:
        """Rank of the equality rows of ``efc_J`` at each pose, after ``steps`` (MuJoCo functions) at it."""
        mj, data, nv = self.mj, self.data, self.nv
        equality = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        out = np.empty(len(qpos), dtype=int)
        for k, q in enumerate(qpos):
            data.qpos[:] = q
            for step in steps:
                step(mj, data)
            jac = data.efc_J.reshape(data.nefc, nv)[data.efc_type == equality]
            out[k] = rank_of(np.linalg.svd(jac, compute_uv=False))
        return out


@dataclass
class PinocchioRoute:
    """Pinocchio's own: ``RigidConstraintModel``s, ``getConstraintsJacobian``, one SVD.

    A spherical loop is a ``CONTACT_3D`` constraint; the others a ``CONTACT_6D`` one
    (``LOCAL``: rows in the loop frame) whose constrained rows are kept.
    """

    model: ClosedLoopModel

    def __post_init__(self) -> None:
        _check_kinds(self.model)
        tree = self.model.tree
        self.data = tree.createData()
        self.constraints = pin.StdVec_RigidConstraintModel()
        selections = []
        for loop, (jp, mp, js, ms), rows in zip(self.model.loops, loop_anchors(self.model),
                                                constrained_rows(self.model), strict=True):
            spherical = loop.kind == "spherical"
            kind = pin.ContactType.CONTACT_3D if spherical else pin.ContactType.CONTACT_6D
            constraint = pin.RigidConstraintModel(kind, tree, jp, pin.SE3(mp), js, pin.SE3(ms),
                                                  pin.ReferenceFrame.LOCAL)
            constraint.name = loop.name
            self.constraints.append(constraint)
            selections.append(np.eye(3) if spherical else rows)
        self.row_counts = [s.shape[0] for s in selections]
        self.datas = pin.StdVec_RigidConstraintData()
        for constraint in self.constraints:
            self.datas.append(constraint.createData())
        pin.initConstraintDynamics(tree, self.data, self.constraints, self.datas)
        # One constant block-diagonal selection of every loop's constrained rows.
        width = sum(s.shape[1] for s in selections)
        self.selection = np.zeros((sum(s.shape[0] for s in selections), width))
        r = c = 0
        for s in selections:
            self.selection[r:r + s.shape[0], c:c + s.shape[1]] = s
            r, c = r + s.shape[0], c + s.shape[1]
        self.identity = np.allclose(self.selection, np.eye(width)) if self.selection.shape[0] == width else False
        self.nv = tree.nv
        self.rows = self.selection.shape[0]

    def ranks(self, qs: np.ndarray) -> np.ndarray:
        """Rank of the loop-closure constraint Jacobian at each pose (N,)."""
        tree, data = self.model.tree, self.data
        out = np.empty(len(qs), dtype=int)
        for k, q in enumerate(qs):
            pin.computeJointJacobians(tree, data, q)
            jac = pin.getConstraintsJacobian(tree, data, self.constraints, self.datas)
            if not self.identity:
                jac = self.selection @ jac
            out[k] = rank_of(np.linalg.svd(jac, compute_uv=False))
        return out
