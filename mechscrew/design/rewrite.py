"""A model's joints as world geometry, and the model rewritten with joint changes.

:func:`joint_geometry` reads every joint's kind, bodies, centre and axes at a pose (tree
joints from their screws, compound revolute chains recognised as S, U or C pairs, a
floating base's free joint and planar (E) joints as such, loop joints from their frames);
:func:`rewritten_spec` writes the mechanism back as a
:class:`~urdf_ext.writer.MechanismSpec`, couplings included, with some joints changed
(``suggest``) or replaced by the pair that keeps only their independent rows
(``export``). A free joint is written as a free joint: it is never changed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.exceptions import ConfigurationError
from urdf_ext import ClosedLoopModel
from urdf_ext.writer import CouplingSpec, JointSpec, MechanismSpec

__all__ = ["FREEDOMS", "Change", "JointGeometry", "as_tuple", "joint_geometry", "rewritten_spec", "unit"]


#: Freedoms of each joint kind (``removed``: the joint's six constraints gone).
FREEDOMS = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "cylindrical": 2, "universal": 2,
            "spherical": 3, "planar": 3, "sphere_cylinder": 4, "point_contact": 5, "removed": 6}

#: Name given to the world when a floating model's ground (Pinocchio's ``universe``,
#: which has no link) is written as a link.
WORLD = "world"

@dataclass(frozen=True)
class Change:
    """One joint change.

    Attributes:
        joint: Joint name.
        before: Its kind now.
        after: The new kind (``removed`` for a support taken away).
        axis: Axis of the new pair, world frame at the analysed pose (``None`` if it
            needs none).
        axis2: Second axis (universal).
        point: Joint centre [m].
        order: λ of the analysis the change was searched at (a removed support frees λ motions).
    """

    joint: str
    before: str
    after: str
    axis: tuple[float, float, float] | None
    axis2: tuple[float, float, float] | None
    point: tuple[float, float, float]
    order: int = 6

    @property
    def added_freedoms(self) -> int:
        """Freedoms the change adds (for a removed support: the constraints it imposed)."""
        after = self.order if self.after == "removed" else FREEDOMS[self.after]
        return after - FREEDOMS[self.before]

@dataclass(frozen=True)
class JointGeometry:
    """One joint at a pose: kind, the bodies it joins, centre [m] and unit axes (world frame).

    The axis of a planar joint is its normal; a floating (free) joint has the base's
    origin as centre and no meaningful axis.
    """

    name: str
    kind: str
    parent: str
    child: str
    point: np.ndarray
    axis: np.ndarray
    axis2: np.ndarray | None


def unit(v: np.ndarray) -> np.ndarray:
    """``v`` scaled to unit length."""
    return v / np.linalg.norm(v)


def joint_geometry(model: ClosedLoopModel, q: np.ndarray, js: kinematics.JointScrews) -> list[JointGeometry]:
    """Every joint's kind, bodies and world geometry at ``q``."""
    out = []
    names = {b.index: b.name for b in model.bodies}
    for e, tj in enumerate(model.tree_joints):
        cols = np.flatnonzero(js.freedom_edge == e)
        twists = js.twists[0][:, cols]
        point = np.array(js.centres[0][e])
        kind = tj.kind
        if kind == "compound":
            kind, point, normal = _compound(twists, point)
            if kind != "compound":
                out.append(JointGeometry(tj.name, kind, names[tj.parent], names[tj.child], point, normal, None))
                continue
        if kind in ("compound", "helical"):
            raise ConfigurationError(model.source, tj.name, f"is a {kind} joint, which cannot be rewritten",
                                     "suggest and export --to urdfplus work on mechanisms of R, P, C, U, S, E "
                                     "(planar) and free joints, loops and contacts (export --to pinocchio or mjcf "
                                     "works on any)", option="joint")
        if kind == "floating":
            out.append(JointGeometry(tj.name, kind, names[tj.parent], names[tj.child], point,
                                     np.array([0.0, 0.0, 1.0]), None))
            continue
        if kind == "planar":  # the normal is the rotation's axis, which passes through the joint frame's origin
            rotation = twists[:3, int(np.argmax(np.linalg.norm(twists[:3], axis=0)))]
            out.append(JointGeometry(tj.name, kind, names[tj.parent], names[tj.child], point, unit(rotation), None))
            continue
        # The rotation column (a folded cylindrical pair may list its translation first).
        c = int(np.argmax(np.linalg.norm(twists[:3], axis=0))) if kind != "prismatic" else 0
        w = twists[:3, c]
        if kind == "prismatic":
            axis = unit(twists[3:, 0])
        else:
            axis = unit(w)
            if kind in ("revolute", "cylindrical"):
                point = np.cross(w, twists[3:, c]) / (w @ w)
        axis2 = unit(twists[:3, 1]) if kind == "universal" else None
        out.append(JointGeometry(tj.name, kind, names[tj.parent], names[tj.child], point, axis, axis2))
    for k, loop in enumerate(model.loops):
        if loop.kind == "helical":  # JointGeometry carries no pitch: refused, never written with pitch 0
            raise ConfigurationError(model.source, loop.name, "is a helical joint, which cannot be rewritten",
                                     "suggest and export --to urdfplus work on mechanisms of R, P, C, U, S joints, "
                                     "loops and contacts (export --to pinocchio or mjcf works on any)",
                                     option="joint")
        frame = js.predecessor_frames[0][k]
        rotation = frame[:3, :3]
        axis2 = rotation @ loop.axis2 if loop.axis2 is not None else None
        if loop.kind == "universal":
            cols = np.flatnonzero(js.freedom_edge == len(model.tree_joints) + k)
            axis2 = unit(js.twists[0][:3, cols[1]])
        out.append(JointGeometry(loop.name, loop.kind, names[loop.predecessor_body], names[loop.successor_body],
                         frame[:3, 3].copy(), rotation @ loop.axis, axis2))
    return out


def _compound(twists: np.ndarray, point: np.ndarray) -> tuple[str, np.ndarray, np.ndarray]:
    """A folded chain as a pair: 3 concurrent rotations with 1 or 2 translations."""
    omegas, vs = twists[:3], twists[3:]
    rotations = np.flatnonzero(np.linalg.norm(omegas, axis=0) > 1e-9)
    translations = np.flatnonzero(np.linalg.norm(omegas, axis=0) <= 1e-9)
    if rotations.size == 3 and np.linalg.matrix_rank(omegas[:, rotations], 1e-9) == 3:
        # The centre: the point where every rotation's moment vanishes.
        a = np.vstack([-_skew(omegas[:, r]) for r in rotations])
        b = np.concatenate([vs[:, r] for r in rotations])
        centre, *_ = np.linalg.lstsq(a, b, rcond=None)
        if np.linalg.norm(a @ centre - b) < 1e-9 * max(1.0, float(np.linalg.norm(b))):
            if translations.size == 1:
                return "sphere_cylinder", centre, unit(vs[:, translations[0]])
            if translations.size == 2:
                return "point_contact", centre, unit(np.cross(vs[:, translations[0]], vs[:, translations[1]]))
    return "compound", point, np.array([0.0, 0.0, 1.0])

def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])

def as_tuple(v: np.ndarray) -> tuple[float, float, float]:
    """A 3-vector as a tuple of floats."""
    return (float(v[0]), float(v[1]), float(v[2]))


def rewritten_spec(model: ClosedLoopModel, edges: list[JointGeometry], changes: Sequence[Change],
                   counts: tuple[int, int, int], order: int = 6) -> MechanismSpec:
    """The mechanism with ``changes`` applied, expecting ``counts`` (F_N, C_N, idle) at λ = ``order``.

    A floating model's ground (Pinocchio's ``universe``, which holds no link of the
    file) is written as a link named :data:`WORLD` (with a suffix if a link has that
    name); couplings are kept.

    Raises:
        ConfigurationError: A coupling relates a joint folded into a chain (it cannot be
            written as a one-freedom joint).
    """
    changed = {c.joint: c for c in changes}
    links = [b.name for b in model.bodies]
    ground = links[0]
    if not model.bodies[0].links:  # Pinocchio's universe: the world of a floating model, no link of the file
        world, taken = WORLD, set(links) | {name for b in model.bodies for name in b.links}
        while world in taken:
            world += "_"
        links[0] = world

    def link(name: str) -> str:
        return links[0] if name == ground else name

    joints = []
    for edge in edges:
        change = changed.get(edge.name)
        kind, axis, axis2 = edge.kind, edge.axis, edge.axis2
        if change is not None:
            if change.after == "removed":
                continue
            kind = change.after
            axis = np.array(change.axis) if change.axis is not None else axis
            axis2 = np.array(change.axis2) if change.axis2 is not None else None
        joints.append(JointSpec(edge.name, kind, link(edge.parent), link(edge.child), as_tuple(edge.point),
                                as_tuple(axis), None if axis2 is None else as_tuple(axis2)))
    single = {tj.joints[0]: tj.name for tj in model.tree_joints if len(tj.joints) == 1}
    couplings = []
    for c in model.couplings:
        ends = [single.get(j) for j in (c.predecessor_joint, c.successor_joint)]
        if ends[0] is None or ends[1] is None:
            raise ConfigurationError(model.source, c.name, "couples a joint folded into a chain of joints, which "
                                     "cannot be rewritten", "couple joints that are not part of a folded chain",
                                     option="coupling")
        couplings.append(CouplingSpec(c.name, ends[0], ends[1], c.ratio))
    note = "; ".join(f"{c.joint}: {c.before} -> {c.after}" for c in changes) or "unchanged"
    expectation = {"lambda": str(order), "net_freedom": str(counts[0]), "redundant_constraints": str(counts[1]),
                   "idle": str(counts[2]), "note": f"mechscrew suggest: {note}"}
    return MechanismSpec(model.name + ("_self_aligned" if changes else ""), tuple(links), tuple(joints),
                         (expectation,), tuple(couplings))
