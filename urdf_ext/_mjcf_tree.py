"""The Pinocchio spanning tree of a model compiled by MuJoCo, checked against MuJoCo.

Each MuJoCo body becomes a Pinocchio ``BODY`` frame; each of its joints a Pinocchio joint,
in MuJoCo's order: ``hinge`` → revolute about the joint's axis, ``slide`` → prismatic,
``ball`` → spherical, ``free`` → free flyer. Several joints in one body are chained
through joints that carry no body (the folding in :mod:`urdf_ext._fold` then makes them
one compound joint). Body poses and joint anchors and axes are MuJoCo's, at ``qpos0``.

Configurations keep MuJoCo's meaning: a hinge's or slide's coordinate is its ``qpos``
(a joint with ``ref`` is at ``ref`` in the file's pose), a ball's and a free joint's
quaternion is MuJoCo's reordered to Pinocchio's (x, y, z, w).

After building, every body pose and every joint anchor and axis is compared with
MuJoCo's ``xpos``/``xmat``/``xanchor``/``xaxis`` at ``qpos0``: a mismatch is a bug of
this reader and is raised, never analysed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ._assemble import GROUND
from ._lazy import lazy_module
from ._tree import kinematics_data, spanning_tree
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import mujoco
    import pinocchio as pin
else:
    mujoco = lazy_module("mujoco")
    pin = lazy_module("pinocchio")

__all__ = ["MujocoTree", "body_names", "build_tree", "quaternion_matrix"]

#: Largest disagreement with MuJoCo's kinematics, relative to the model's size (1) or in
#: radians on unit axes.
_AGREEMENT = 1e-9


@dataclass(frozen=True)
class MujocoTree:
    """A Pinocchio tree built from an ``MjModel``, with MuJoCo's names.

    Attributes:
        tree: The Pinocchio model.
        q_ref: MuJoCo's ``qpos0`` in Pinocchio's coordinates.
        bodies: MuJoCo body id → link name (``universe`` for the world).
        joints: MuJoCo joint id → Pinocchio joint name.
    """

    tree: pin.Model
    q_ref: np.ndarray
    bodies: tuple[str, ...]
    joints: tuple[str, ...]


def quaternion_matrix(wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a MuJoCo quaternion (w, x, y, z), normalised."""
    w, x, y, z = np.asarray(wxyz, dtype=float) / float(np.linalg.norm(wxyz))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    k = np.asarray(axis, dtype=float) / float(np.linalg.norm(axis))
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * cross + (1.0 - np.cos(angle)) * cross @ cross


def _se3(rotation: np.ndarray, translation: np.ndarray) -> pin.SE3:
    return pin.SE3(np.asarray(rotation, dtype=float), np.asarray(translation, dtype=float))


def _names(m: mujoco.MjModel, kind: mujoco.mjtObj, count: int, fallback: str) -> list[str]:
    names = [mujoco.mj_id2name(m, kind, k) or "" for k in range(count)]
    taken = set(names)
    for k, name in enumerate(names):
        if not name:
            candidate = fallback.format(k=k)
            while candidate in taken:
                candidate += "_"
            names[k] = candidate
            taken.add(candidate)
    return names


def body_names(m: mujoco.MjModel) -> list[str]:
    """MuJoCo body id → link name: its name, ``body{k}`` when unnamed, ``universe`` for the world."""
    names = _names(m, mujoco.mjtObj.mjOBJ_BODY, m.nbody, "body{k}")
    names[0] = GROUND
    return names


def build_tree(m: mujoco.MjModel, path: str, name: str) -> MujocoTree:
    """Build the Pinocchio tree of a compiled MuJoCo model and check it against MuJoCo.

    Raises:
        DescriptionError: A joint type is unknown, or the tree disagrees with MuJoCo's
            kinematics at ``qpos0`` (naming the body or joint and both values).
    """
    links = body_names(m)
    raw_joint_names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or "" for j in range(m.njnt)]
    joint_names: list[str] = []
    taken = set(raw_joint_names) | set(links)
    tree = spanning_tree()
    tree.name = name
    q_ref = np.zeros(0)
    parts: list[np.ndarray] = []
    joint_of = [0] * m.nbody
    placement_of = [pin.SE3.Identity()] * m.nbody
    frame_of = [0] * m.nbody
    pin_joint: list[int] = []
    types = mujoco.mjtJoint
    for b in range(1, m.nbody):
        parent = int(m.body_parentid[b])
        pose = placement_of[parent] * _se3(quaternion_matrix(m.body_quat[b]), m.body_pos[b])
        joint, previous = joint_of[parent], frame_of[parent]
        first = int(m.body_jntadr[b])
        for k, j in enumerate(range(first, first + int(m.body_jntnum[b]))):
            kind = int(m.jnt_type[j])
            anchor, axis = np.array(m.jnt_pos[j], dtype=float), np.array(m.jnt_axis[j], dtype=float)
            adr = int(m.jnt_qposadr[j])
            label = raw_joint_names[j]
            if not label:
                label = f"{links[b]}:joint{k}"
                while label in taken:
                    label += "_"
                taken.add(label)
            to_anchor = _se3(np.eye(3), anchor)
            if kind == types.mjJNT_FREE:
                model_joint = pin.JointModelFreeFlyer()
                placement, after = pin.SE3.Identity(), pin.SE3.Identity()
                position, quat = m.qpos0[adr:adr + 3], m.qpos0[adr + 3:adr + 7]
                parts.append(np.concatenate([position, quat[1:], quat[:1]]))
            elif kind == types.mjJNT_BALL:
                model_joint = pin.JointModelSpherical()
                placement, after = pose * to_anchor, to_anchor.inverse()
                quat = m.qpos0[adr:adr + 4]
                parts.append(np.concatenate([quat[1:], quat[:1]]))
            elif kind == types.mjJNT_HINGE:
                model_joint = pin.JointModelRevoluteUnaligned(*axis)
                ref = float(m.qpos0[adr])
                placement = pose * to_anchor * _se3(_axis_rotation(axis, -ref), np.zeros(3))
                after = to_anchor.inverse()
                parts.append(np.array([ref]))
            elif kind == types.mjJNT_SLIDE:
                model_joint = pin.JointModelPrismaticUnaligned(*axis)
                ref = float(m.qpos0[adr])
                placement = pose * to_anchor * _se3(np.eye(3), -ref * axis / float(np.linalg.norm(axis)))
                after = to_anchor.inverse()
                parts.append(np.array([ref]))
            else:  # pragma: no cover - MuJoCo has no other joint type
                raise DescriptionError(path, f'<joint name="{label}">', f"has MuJoCo joint type {kind}",
                                       "use hinge, slide, ball or free")
            joint = tree.addJoint(joint, model_joint, placement, label)
            if m.jnt_limited[j] and kind in (types.mjJNT_HINGE, types.mjJNT_SLIDE):
                low, high = (float(v) for v in m.jnt_range[j])
                tree.lowerPositionLimit[tree.joints[joint].idx_q] = low
                tree.upperPositionLimit[tree.joints[joint].idx_q] = high
            previous = tree.addJointFrame(joint, previous)
            joint_names.append(label)
            pin_joint.append(joint)
            pose = after
        joint_of[b], placement_of[b] = joint, pose
        frame_of[b] = tree.addBodyFrame(links[b], joint, pose, previous)
    q_ref = np.concatenate(parts) if parts else np.zeros(0)
    _check(m, tree, q_ref, links, joint_names, pin_joint, path)
    return MujocoTree(tree, q_ref, tuple(links), tuple(joint_names))


def _check(m: mujoco.MjModel, tree: pin.Model, q_ref: np.ndarray, body_names: list[str], joint_names: list[str],
           pin_joint: list[int], path: str) -> None:
    """Compare the tree's body poses and joint anchors and axes with MuJoCo's at ``qpos0``."""
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    mujoco.mj_kinematics(m, d)
    data = kinematics_data(tree)
    pin.forwardKinematics(tree, data, q_ref)
    pin.updateFramePlacements(tree, data)
    size = 1.0 + float(np.max(np.abs(d.xpos))) if m.nbody else 1.0

    def mismatch(what: str, ours: np.ndarray, theirs: np.ndarray, scale: float) -> None:
        if float(np.max(np.abs(ours - theirs))) > _AGREEMENT * scale:
            raise DescriptionError(
                path, what, f"is placed at {np.round(ours, 9).tolist()} by mechscrew's tree but at "
                f"{np.round(theirs, 9).tolist()} by MuJoCo", "report this file: it is a bug of mechscrew's MJCF reader",
            )

    for b in range(1, m.nbody):
        placement = data.oMf[tree.getFrameId(body_names[b], pin.FrameType.BODY)]
        where = f'<body name="{body_names[b]}">'
        mismatch(where, np.asarray(placement.translation), np.asarray(d.xpos[b]), size)
        mismatch(where, np.asarray(placement.rotation).ravel(), np.asarray(d.xmat[b]), 1.0)
    for j, joint in enumerate(pin_joint):
        if int(m.jnt_type[j]) == mujoco.mjtJoint.mjJNT_FREE:
            continue
        frame = data.oMi[joint]
        where = f'<joint name="{joint_names[j]}">'
        mismatch(where, np.asarray(frame.translation), np.asarray(d.xanchor[j]), size)
        if int(m.jnt_type[j]) != mujoco.mjtJoint.mjJNT_BALL:
            axis = np.asarray(m.jnt_axis[j], dtype=float)
            mismatch(where, np.asarray(frame.rotation) @ (axis / float(np.linalg.norm(axis))), np.asarray(d.xaxis[j]),
                     1.0)
