"""Joint screws at configurations: every freedom's unit twist, the loop frames, the joint centres.

Pinocchio's motions are ``[v; ω]``; everything returned here is ``[ω; v]`` at the world origin.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew.kinematics.context import Context, context_of, joint_centres, loop_frames, pin
from mechscrew.utils import cross, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["JointScrews", "gather", "link_placements", "screws", "tree_columns"]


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


def _stack(context: Context, qs: np.ndarray, with_centres: bool) -> JointScrews:
    """Twists, loop frames and (optionally) joint centres at each configuration: one Pinocchio call per pose,
    everything else on the whole stack at once."""
    layout = context.layout
    n = qs.shape[0]
    placed = layout.placement_joints
    centre_joints = layout.centre_joints if with_centres else np.zeros(0, dtype=int)
    # Each loop frame: its joint's placement (the identity for the universe, after the centres) times its
    # constant offset.
    jac, table = context.placements(qs, [int(j) for j in placed] + [int(j) for j in centre_joints])
    pred, succ = loop_frames(layout, table)
    n_tree = layout.tree_columns.size
    twists = np.empty((n, 6, layout.freedom_edge.size))
    if layout.tree_columns_in_order:  # every velocity coordinate a tree freedom, in order: no gather
        twists[:, :3, :n_tree] = jac[:, 3:]
        twists[:, 3:, :n_tree] = jac[:, :3]
    else:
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
    centres = joint_centres(layout, table, pred) if with_centres else np.zeros((n, 0, 3))
    return JointScrews(readonly(twists), layout.freedom_edge, layout.freedom_names, context.length, readonly(pred),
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
    return _stack(context_of(model), stack, centres)


def link_placements(model: ClosedLoopModel, q: np.ndarray, links: Sequence[str]) -> dict[str, np.ndarray]:
    """World placement (4×4, [m]) of each of ``links`` at ``q``; unknown names are left out."""
    context = context_of(model)
    context.kinematics(q)
    tree, data = context.tree, context.data
    return {link: link_pose(tree, data, link) for link in links
            if link == "universe" or tree.existFrame(link, pin.FrameType.BODY)}


def link_pose(tree: pin.Model, data: pin.Data, link: str) -> np.ndarray:
    """World placement (4×4, [m]) of a link's BODY frame, as last computed in ``data`` (the universe: I)."""
    if link == "universe":
        return np.eye(4)
    return np.asarray(data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous)


def tree_columns(model: ClosedLoopModel) -> np.ndarray:
    """(F_tree,) velocity index of each tree freedom, in freedom order."""
    return context_of(model).layout.tree_columns
