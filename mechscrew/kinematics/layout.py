"""Index maps of one model, computed once: where each joint's coordinates sit in ``q`` and
``v``, and where each freedom's twist column and each loop frame come from.

Pinocchio's unbounded revolute has nq = 2 and nv = 1: a joint's coordinates are
``q[idx_q : idx_q + nq]`` and its rates ``v[idx_v : idx_v + nv]``, never one of each.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from mechscrew.utils import readonly
from urdf_ext import ClosedLoopModel, lazy_module

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["JointSlot", "ScrewLayout", "joint_slots", "screw_layout"]


@dataclass(frozen=True)
class JointSlot:
    """Where one Pinocchio joint of the tree sits in the configuration and velocity vectors.

    Attributes:
        index: Pinocchio's joint index (0: the universe).
        idx_q: First configuration coordinate.
        nq: Number of configuration coordinates.
        idx_v: First velocity coordinate.
        nv: Number of velocity coordinates (freedoms).
    """

    index: int
    idx_q: int
    nq: int
    idx_v: int
    nv: int


def joint_slots(tree: pin.Model) -> MappingProxyType[str, JointSlot]:
    """Every joint of the tree by name (the universe included, as Pinocchio names it)."""
    out = {}
    for j in range(tree.njoints):
        joint = tree.joints[j]
        out[str(tree.names[j])] = JointSlot(j, int(joint.idx_q), int(joint.nq), int(joint.idx_v), int(joint.nv))
    return MappingProxyType(out)


@dataclass(frozen=True, eq=False)
class ScrewLayout:
    """Where each freedom's column and each loop frame come from.

    Attributes:
        tree_columns: (F_tree,) velocity index of each tree freedom.
        placement_joints: Joints whose world placement is read per pose.
        centre_joints: The joint whose origin is each tree edge's centre.
        predecessor_slot: (L,) position in ``placement_joints`` of each predecessor side (−1: the universe).
        successor_slot: (L,) the same for the successor sides.
        predecessor_offset: (L, 4, 4) constant placement of each predecessor side in its joint [m].
        successor_offset: (L, 4, 4) the same for the successor sides [m].
        loop_widths: Loops with as many freedoms, by width: (loops (m,), their (m, w) columns,
            their (m, 6, w) local twists).
        universal: (loop, column of its cross's second axis) of each universal loop.
        freedom_edge: (F,) edge position (tree joints then loops) of each freedom.
        freedom_names: Name of each freedom.
        loop_local: Each loop joint's local unit twists (6, f), ``[ω; v]`` in its frame.
        tree_columns_in_order: Whether ``tree_columns`` is every velocity index in order (0, 1, …, nv − 1).
    """

    tree_columns: np.ndarray
    placement_joints: np.ndarray
    centre_joints: np.ndarray
    predecessor_slot: np.ndarray
    successor_slot: np.ndarray
    predecessor_offset: np.ndarray
    successor_offset: np.ndarray
    loop_widths: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]
    universal: tuple[tuple[int, int], ...]
    freedom_edge: np.ndarray
    freedom_names: tuple[str, ...]
    loop_local: tuple[np.ndarray, ...]
    tree_columns_in_order: bool


def screw_layout(model: ClosedLoopModel) -> ScrewLayout:
    """The screw layout of a model (built by :class:`~mechscrew.kinematics.context.Context`, once)."""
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
    return ScrewLayout(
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
        tree_columns_in_order=columns == list(range(int(tree.nv))),
    )
