"""From a Pinocchio spanning tree and raw loop/coupling records to a ClosedLoopModel.

Every dialect (URDF+, SDFormat, MJCF, sidecar files) ends here: the parsers build the
tree and collect loops, contacts and couplings as raw records; this module resolves
their links and joints on the tree, derives missing frames from the reference pose, and
folds joint chains.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from ._checks import check_assembled, check_freedom_names
from ._fold import fold_tree
from ._joint_types import orthonormal_pair
from ._lazy import lazy_module
from ._model import Body, ClosedLoopModel, Coupling, LoopJoint, readonly
from ._tree import adopt, kinematics_data
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["CONTACT_TYPES", "GROUND", "RawCoupling", "RawLoop", "assemble"]

#: Name that designates the ground (Pinocchio's universe) in loops and contacts.
GROUND = "universe"

#: Contact type → loop type (constraints in brackets): ``point`` frictionless (1),
#: ``point_friction`` (3), ``line`` with friction, rolling about the edge (5),
#: ``plane`` / ``flat_foot`` a weld to the ground (6).
CONTACT_TYPES: dict[str, str] = {
    "point": "point_contact",
    "point_friction": "spherical",
    "line": "revolute",
    "plane": "fixed",
    "flat_foot": "fixed",
}


@dataclass(frozen=True)
class RawLoop:
    """A loop joint as read, before its links are resolved on the tree.

    At least one of the two frames is given; a missing one is derived so that both
    coincide at the reference configuration. Contacts give ``normal`` (world) and the
    contact point as the successor frame's origin.
    """

    name: str
    kind: str
    predecessor: str
    successor: str
    predecessor_frame: np.ndarray | None
    successor_frame: np.ndarray | None
    axis: np.ndarray
    axis2: np.ndarray | None = None
    pitch: float = 0.0
    element: str = ""
    line: int | None = None
    role: str = "loop"
    normal: np.ndarray | None = None
    source: str = ""


@dataclass(frozen=True)
class RawCoupling:
    """``q̇_successor = ratio · q̇_predecessor`` between two one-freedom joints.

    Each side names either a link (the joint leading to it) or a joint.
    """

    name: str
    predecessor: str
    successor: str
    ratio: float
    by_joint: bool = False
    element: str = ""
    line: int | None = None


@dataclass
class Collected:
    """What a parser collects besides the tree."""

    loops: list[RawLoop] = field(default_factory=list)
    couplings: list[RawCoupling] = field(default_factory=list)
    independent: dict[str, bool] = field(default_factory=dict)
    expectations: list[dict[str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    #: Tree joints built as revolute placeholders that are helical: name → (unit axis in
    #: the joint frame, pitch [m/rad]). URDF has no helical joint; :func:`assemble`
    #: replaces each placeholder by Pinocchio's helical joint about the same axis.
    helical: dict[str, tuple[np.ndarray, float]] = field(default_factory=dict)
    #: Why the base is fixed or floating, when the file's format decided it.
    base_reason: str = ""
    #: Links that are bodies whatever the tree document says of their mass and geometry,
    #: never joint internals: SDFormat links with a ``<visual>`` or ``<collision>`` (the
    #: URDF+ document written from SDFormat carries their mass, not their geometry).
    solid: set[str] = field(default_factory=set)

    def merge(self, extra: Collected | None) -> None:
        """Add what a sidecar file collected (loops, contacts, couplings, flags, remarks)."""
        if extra is None:
            return
        self.loops.extend(extra.loops)
        self.couplings.extend(extra.couplings)
        self.independent.update(extra.independent)
        self.warnings.extend(extra.warnings)
        self.helical.update(extra.helical)
        self.solid.update(extra.solid)
        self.base_reason = self.base_reason or extra.base_reason


def _body_frames(tree: pin.Model, links: Iterable[str]) -> tuple[dict[str, int], dict[int, list[str]]]:
    wanted = set(links)
    frame_body: dict[str, int] = {}
    body_links: dict[int, list[str]] = {}
    for frame in tree.frames:
        if frame.name in wanted and frame.name not in frame_body and (
            frame.type == pin.FrameType.BODY or frame.name == tree.frames[0].name
        ):
            frame_body[frame.name] = int(frame.parentJoint)
            body_links.setdefault(int(frame.parentJoint), []).append(frame.name)
    return frame_body, body_links


def _contact_frames(raw: RawLoop, link_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ground frame (z = normal, x = edge for line contacts) and the link's frame of a contact."""
    assert raw.successor_frame is not None and raw.normal is not None
    point = (link_pose @ raw.successor_frame)[:3, 3]
    normal = raw.normal
    if raw.kind == "revolute":  # line contact: x along the edge
        edge = raw.axis - (raw.axis @ normal) * normal
        edge /= np.linalg.norm(edge)
        side = np.cross(normal, edge)
        rotation = np.column_stack([edge, side, normal])
    else:
        u, w = orthonormal_pair(normal)
        rotation = np.column_stack([u, w, normal])
    ground = np.eye(4)
    ground[:3, :3], ground[:3, 3] = rotation, point
    return ground, np.linalg.solve(link_pose, ground)


def _make_helical(tree: pin.Model, path: str, helical: Mapping[str, tuple[np.ndarray, float]]) -> None:
    """Replace, in place, each named one-freedom placeholder joint by a helical joint.

    The placeholder's frame, indices and limits stay: at q = 0 both are the identity, so
    the reference pose is unchanged; the helical joint's twist is ``[v; ω] = [h·a; a]``
    about the axis ``a`` through the joint origin.
    """
    for name, (axis, pitch) in helical.items():
        index = tree.getJointId(name) if tree.existJointName(name) else 0
        old = tree.joints[index] if index else None
        if old is None or old.nq != 1 or old.nv != 1:
            raise DescriptionError(path, f'<joint name="{name}">', "screw joint did not reach the tree as one "
                                   "freedom", "report this file: its screw joint could not be built", None)
        joint = pin.JointModelHelicalUnaligned(np.asarray(axis, dtype=float), float(pitch))
        joint.setIndexes(old.id, old.idx_q, old.idx_v, old.idx_vExtended)
        tree.joints[index] = pin.JointModel(joint)


def assemble(
    tree: pin.Model,
    path: str,
    name: str,
    links: Mapping[str, int | None],
    collected: Collected,
    massless: Callable[[str], bool],
    q_ref: np.ndarray | None = None,
) -> ClosedLoopModel:
    """Resolve loops and couplings on the tree, fold joint chains, build the model.

    Args:
        tree: Pinocchio spanning tree, at its reference configuration ``neutral``.
        path: Source file (for messages).
        name: Robot name.
        links: Every link of the description → its source line (all must reach the tree).
        collected: Loops, contacts, couplings, flags and remarks read by the parser.
        massless: Whether a link is massless and geometry-free (a joint internal).
        q_ref: Reference configuration (default: Pinocchio's neutral one).

    Raises:
        DescriptionError: A link is lost, a loop joins a body to itself, a coupling
            names a joint with more than one freedom.
    """
    tree = adopt(tree)  # createData stays linear in size (see urdf_ext._tree)
    _make_helical(tree, path, collected.helical)
    check_assembled(tree, path, collected.loops, collected.couplings)
    frame_body, body_links = _body_frames(tree, links)
    missing = [link for link in links if link not in frame_body]
    if missing:
        raise DescriptionError(
            path, f'<link name="{missing[0]}">', "did not reach the Pinocchio model",
            "check the joint that attaches this link", links[missing[0]],
        )
    q_ref = np.asarray(pin.neutral(tree) if q_ref is None else q_ref, dtype=float)
    data = kinematics_data(tree)
    pin.forwardKinematics(tree, data, q_ref)
    pin.updateFramePlacements(tree, data)

    def body(link: str, raw: RawLoop) -> int:
        if link == GROUND:
            return 0
        if link not in frame_body:
            raise DescriptionError(
                raw.source or path, raw.element, f"names unknown link {link!r}",
                "use the name of a link of this robot (or universe for the ground)", raw.line,
            )
        return frame_body[link]

    def link_pose(link: str) -> np.ndarray:
        if link == GROUND:
            return np.eye(4)
        return np.asarray(data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous)

    loops: list[LoopJoint] = []
    names: set[str] = set()
    for raw in collected.loops:
        if raw.name in names:
            raise DescriptionError(
                raw.source or path, raw.element, "duplicate loop name", "give every loop and contact a unique name",
                raw.line,
            )
        names.add(raw.name)
        pred_body, succ_body = body(raw.predecessor, raw), body(raw.successor, raw)
        if pred_body == succ_body:
            raise DescriptionError(
                raw.source or path, raw.element,
                f"joins {raw.predecessor!r} and {raw.successor!r}, which are one rigid body",
                "join links that can move relative to each other", raw.line,
            )
        axis, axis2 = raw.axis, raw.axis2
        if raw.role == "contact":
            pred_frame, succ_frame = _contact_frames(raw, link_pose(raw.successor))
            axis = np.array([1.0, 0.0, 0.0]) if raw.kind == "revolute" else np.array([0.0, 0.0, 1.0])
        elif raw.predecessor_frame is None:
            assert raw.successor_frame is not None
            succ_frame = raw.successor_frame
            pred_frame = np.linalg.solve(link_pose(raw.predecessor), link_pose(raw.successor) @ succ_frame)
        else:
            pred_frame = raw.predecessor_frame
            if raw.successor_frame is None:
                succ_frame = np.linalg.solve(link_pose(raw.successor), link_pose(raw.predecessor) @ pred_frame)
            else:
                succ_frame = raw.successor_frame
        loops.append(LoopJoint(
            raw.name, "spherical" if raw.kind == "ball" else raw.kind, raw.predecessor, raw.successor,
            pred_body, succ_body, readonly(pred_frame), readonly(succ_frame), readonly(axis),
            None if axis2 is None else readonly(axis2), raw.pitch, raw.line, raw.role,
        ))

    couplings: list[Coupling] = []
    for rc in collected.couplings:
        joints = []
        for side, what in (("predecessor", rc.predecessor), ("successor", rc.successor)):
            if rc.by_joint:
                index = tree.getJointId(what) if tree.existJointName(what) else 0
                known = index != 0
            else:
                index = frame_body.get(what, 0)
                known = what in frame_body
            if not known or index == 0 or tree.joints[index].nv != 1:
                thing = "joint" if rc.by_joint else "link"
                problem = (f"{side} {thing} {what!r} does not exist" if not known
                           else f"{side} {thing} {what!r} is not moved by a one-freedom joint")
                raise DescriptionError(
                    path, rc.element, problem, "couple two revolute or prismatic joints of this robot", rc.line,
                )
            joints.append(index)
        if joints[0] == joints[1]:
            raise DescriptionError(path, rc.element, "couples a joint with itself", "couple two different joints",
                                   rc.line)
        couplings.append(Coupling(rc.name, joints[0], joints[1], rc.ratio))

    referenced = {lp.predecessor_body for lp in loops} | {lp.successor_body for lp in loops}
    referenced |= {c.predecessor_joint for c in couplings} | {c.successor_joint for c in couplings}
    tree_joints = fold_tree(tree, data, massless, body_links, referenced)
    check_freedom_names(tree_joints, loops, path)
    nodes = [0, *(tj.child for tj in tree_joints)]
    bodies = tuple(
        Body(index, body_links.get(index, [tree.names[index]])[0], tuple(body_links.get(index, ())))
        for index in nodes
    )
    return ClosedLoopModel(
        name=name,
        source=path,
        tree=tree,
        bodies=bodies,
        tree_joints=tree_joints,
        loops=tuple(loops),
        couplings=tuple(couplings),
        independent=MappingProxyType(dict(collected.independent)),
        q_ref=readonly(q_ref),
        expectations=tuple(MappingProxyType(e) for e in collected.expectations),
        warnings=tuple(collected.warnings),
        base_reason=collected.base_reason,
    )
