"""Writing mechanisms as URDF+: from joints placed in the world to a loop-closed file.

A :class:`MechanismSpec` lists links and joints with world positions and axes at an
assembled pose, and couplings between joints. :func:`to_urdfplus` picks a spanning tree
from a chosen root link, writes the tree as URDF joints (planar and floating joints as
URDF's own ``planar`` and ``floating`` types; spherical, universal, cylindrical and
contact joints as chains of revolute and prismatic joints through massless links; on
request revolutes as URDF ``continuous`` joints and planar joints as chains too), every
other joint as a ``<loop>`` and every coupling as a ``<coupling>``. Floating and coupled
joints are always tree joints (a free joint constrains nothing, and a coupling relates
two tree coordinates). The same mechanism can be rooted elsewhere or given other loops
(``root``, ``chords``).

Documents are serialised by :func:`xml_text`: a name's line and paragraph separators
(U+0085, U+2028), controls and format characters (a bidirectional override) are written
as character references, so the same document, printed, has no line that a name made.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from ._joint_types import LOOP_TYPES, orthonormal_pair
from ._urdfplus import MECHSCREW_NS

__all__ = ["TREE_ONLY", "CouplingSpec", "JointSpec", "MechanismSpec", "to_urdfplus", "xml_text"]

Vector = tuple[float, float, float]

#: Joint kinds written only as tree joints (beside :data:`urdf_ext.LOOP_TYPES`): a free
#: joint (a floating base, 6 freedoms) constrains nothing and is no loop.
TREE_ONLY: dict[str, int] = {"floating": 6}


@dataclass(frozen=True)
class JointSpec:
    """A joint at an assembled pose, in world coordinates.

    Attributes:
        name: Joint name.
        kind: A loop type (see :data:`urdf_ext.LOOP_TYPES`), or ``floating`` (a free
            joint, written as a URDF ``floating`` tree joint).
        parent: One link it joins (the predecessor).
        child: The other link (the successor).
        position: Joint centre [m] (the contact point for contacts).
        axis: Axis (the normal for planar and point-contact joints).
        axis2: Second axis of a universal joint.
        pitch: Helical pitch [m/rad].
    """

    name: str
    kind: str
    parent: str
    child: str
    position: Vector
    axis: Vector = (0.0, 0.0, 1.0)
    axis2: Vector | None = None
    pitch: float = 0.0


@dataclass(frozen=True)
class CouplingSpec:
    """A velocity ratio between two one-freedom joints: ``q̇_successor = ratio · q̇_predecessor``.

    Each joint's coordinate is the one of its :class:`JointSpec`: the rotation about
    (translation along) its axis, moving ``child`` relative to ``parent``.

    Attributes:
        name: Coupling name.
        predecessor: Name of the leading joint.
        successor: Name of the following joint.
        ratio: Velocity ratio [-].
    """

    name: str
    predecessor: str
    successor: str
    ratio: float


@dataclass(frozen=True)
class MechanismSpec:
    """A mechanism: links (the ground first), joints at an assembled pose, couplings."""

    name: str
    links: tuple[str, ...]
    joints: tuple[JointSpec, ...]
    expectations: tuple[Mapping[str, str], ...] = field(default=())
    couplings: tuple[CouplingSpec, ...] = field(default=())

    @property
    def ground(self) -> str:
        """The fixed link."""
        return self.links[0]


def _unit(v: Sequence[float]) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a / np.linalg.norm(a)


def _chain(joint: JointSpec) -> list[tuple[str, np.ndarray]]:
    """Tree chain of one-freedom joints (kind ``r``/``p``, axis) equivalent to a joint."""
    a = _unit(joint.axis)
    u, w = orthonormal_pair(a)
    eye = np.eye(3)
    spherical = [("r", eye[0]), ("r", eye[1]), ("r", eye[2])]
    return {
        "fixed": [],
        "revolute": [("r", a)],
        "continuous": [("r", a)],
        "prismatic": [("p", a)],
        "cylindrical": [("r", a), ("p", a)],
        "universal": [("r", a), ("r", _unit(joint.axis2 or (1.0, 0.0, 0.0)))],
        "spherical": spherical,
        "ball": spherical,
        "planar": [("p", u), ("p", w), ("r", a)],
        "sphere_cylinder": [("p", a), *spherical],
        "point_contact": [("p", u), ("p", w), *spherical],
    }[joint.kind]


def _num(x: float) -> str:
    return repr(float(x)) if x != 0 else "0"


def _xyz(v: Sequence[float] | np.ndarray) -> str:
    return " ".join(_num(x) for x in v)


def _rpy(rotation: np.ndarray) -> str:
    pitch = float(np.arcsin(np.clip(-rotation[2, 0], -1.0, 1.0)))
    if abs(np.cos(pitch)) > 1e-9:
        roll = float(np.arctan2(rotation[2, 1], rotation[2, 2]))
        yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    else:
        roll, yaw = float(np.arctan2(-rotation[1, 2], rotation[1, 1])), 0.0
    return _xyz((roll, pitch, yaw))


def _origin(transform: np.ndarray) -> etree._Element:
    return etree.Element("origin", xyz=_xyz(transform[:3, 3]), rpy=_rpy(transform[:3, :3]))


def _element(tag: str, *children: etree._Element, **attributes: str) -> etree._Element:
    """An element with attributes and children (names are escaped by lxml, never formatted in)."""
    try:
        element = etree.Element(tag, {k.rstrip("_"): v for k, v in attributes.items()})
    except ValueError as err:
        raise ValueError(f"<{tag}>: a name holds characters XML cannot carry ({err})") from err
    element.extend(children)
    return element


def _inertial() -> etree._Element:
    inertia = dict(ixx="0.01", ixy="0", ixz="0", iyy="0.01", iyz="0", izz="0.01")
    return _element("inertial", _element("mass", value="1"), _element("inertia", **inertia))


def _limit() -> etree._Element:
    return _element("limit", lower="-10", upper="10", effort="1", velocity="1")


def to_urdfplus(
    spec: MechanismSpec,
    *,
    root: str | None = None,
    chords: Sequence[str] = (),
    continuous: bool = False,
    planar_chains: bool = False,
) -> str:
    """Write a mechanism as URDF+ text.

    Args:
        spec: The mechanism.
        root: Link at the root of the URDF tree (default the ground). The root is fixed.
        chords: Joints that must be loops (not tree joints).
        continuous: Write every revolute tree joint, alone or in a chain, as a URDF
            ``continuous`` joint (no ``<limit>``; Pinocchio's unbounded revolute, two
            coordinates for its one freedom) instead of ``revolute``.
        planar_chains: Write planar tree joints as chains P–P–R (two slides across the
            normal, then the turn about it) through massless links, instead of URDF's
            ``planar`` type.

    Returns:
        The URDF+ document, written with lxml: every name is escaped, none can add an
        element.

    Raises:
        ValueError: A joint kind is unknown, the links are not connected, a floating or
            coupled joint cannot be a tree joint, a coupling names an unknown joint or a
            joint of several freedoms, or a name holds characters XML cannot carry.
    """
    joints = spec.joints
    root = root or spec.ground
    for joint in joints:
        if joint.kind not in LOOP_TYPES and joint.kind not in TREE_ONLY:
            raise ValueError(f"joint {joint.name}: unknown kind {joint.kind!r}")
    by_name = {joint.name: joint for joint in joints}
    for coupling in spec.couplings:
        for side in (coupling.predecessor, coupling.successor):
            if side not in by_name or by_name[side].kind in TREE_ONLY or len(_chain(by_name[side])) != 1:
                raise ValueError(f"coupling {coupling.name}: {side!r} is not a one-freedom joint of the mechanism")
    coupled = {side for c in spec.couplings for side in (c.predecessor, c.successor)}
    # Joints that must be tree joints: a link reached by the search brings every link these
    # joints join to it at once, through them.
    required = [j for j in joints if (j.kind in TREE_ONLY or j.name in coupled) and j.name not in chords]
    # Spanning tree by breadth-first search from the root.
    parent_of: dict[str, tuple[JointSpec, str]] = {}
    visited: set[str] = set()
    frontier: list[str] = []
    tree: set[str] = set()

    def reach(link: str, joint: JointSpec | None, parent: str) -> None:
        stack = [(link, joint, parent)]
        while stack:
            link, joint, parent = stack.pop()
            visited.add(link)
            frontier.append(link)
            if joint is not None:
                tree.add(joint.name)
                parent_of[link] = (joint, parent)
            for other_joint in required:
                if other_joint.name in tree or link not in (other_joint.parent, other_joint.child):
                    continue
                other = other_joint.child if other_joint.parent == link else other_joint.parent
                if other not in visited and all(other != s[0] for s in stack):
                    stack.append((other, other_joint, link))

    reach(root, None, root)
    while frontier:
        link = frontier.pop(0)
        for joint in joints:
            if joint.name in tree or joint.kind == "helical" or joint.name in chords:
                continue
            if link not in (joint.parent, joint.child):
                continue
            other = joint.child if joint.parent == link else joint.parent
            if other in visited:
                continue
            reach(other, joint, link)
    missing = set(spec.links) - visited
    if missing:
        raise ValueError(f"links {sorted(missing)} are not connected to {root}")
    for joint in joints:
        if joint.name not in tree and (joint.kind in TREE_ONLY or joint.name in coupled):
            raise ValueError(f"joint {joint.name}: a {'coupled' if joint.name in coupled else joint.kind} joint "
                             "must be a tree joint")

    def frame(position: Sequence[float], normal: Sequence[float] | None = None) -> np.ndarray:
        """World frame at a position; with ``normal``, its z along it (Pinocchio's planar plane is xy)."""
        out = np.eye(4)
        if normal is not None:
            a = _unit(normal)
            u, w = orthonormal_pair(a)
            out[:3, :3] = np.column_stack([u, w, a])
        out[:3, 3] = position
        return out

    link_frame = {root: np.eye(4)}
    order: list[str] = [root]
    while len(order) < len(spec.links):
        for link, (joint, parent) in parent_of.items():
            if link not in link_frame and parent in link_frame:
                own_planar = joint.kind == "planar" and not planar_chains  # URDF's planar type: its plane is xy
                link_frame[link] = frame(joint.position, joint.axis if own_planar else None)
                order.append(link)

    try:
        robot = etree.Element("robot", name=spec.name, nsmap={"mechscrew": MECHSCREW_NS})
    except ValueError as err:
        raise ValueError(f"<robot>: the name holds characters XML cannot carry ({err})") from err
    head: list[etree._Element] = []
    for expectation in spec.expectations:
        head.append(_element(f"{{{MECHSCREW_NS}}}expect", **{k: str(v) for k, v in expectation.items()}))
    body: list[etree._Element] = []
    for link in spec.links:
        body.append(_element("link", _inertial(), name=link))
    for link in order[1:]:
        joint, parent = parent_of[link]
        previous, previous_frame = parent, link_frame[parent]
        joint_frame = link_frame[link]
        origin = _origin(np.linalg.solve(previous_frame, joint_frame))
        if joint.kind == "floating" or (joint.kind == "planar" and not planar_chains):
            # URDF's own types (a planar joint's plane: its frame's xy)
            extra = [_element("axis", xyz="0 0 1")] if joint.kind == "planar" else []
            body.append(_element("joint", _element("parent", link=parent), _element("child", link=link),
                                 origin, *extra, name=joint.name, type=joint.kind))
            continue
        chain = _chain(joint)
        if joint.parent != parent:  # traversed from its child: the chain starts at the other end
            chain = chain[::-1]
        if not chain:
            body.append(_element(
                "joint", _element("parent", link=parent), _element("child", link=link),
                origin, name=joint.name, type="fixed",
            ))
            continue
        labels = "xyz"
        for i, (kind, axis) in enumerate(chain):
            last = i == len(chain) - 1
            suffix = "" if len(chain) == 1 else f"_{kind}{labels[i % 3] if joint.kind in ('spherical', 'ball') else i}"
            child = link if last else f"{joint.name}__{i}"
            if not last:
                body.append(_element("link", name=child))
            kind_name = "prismatic" if kind == "p" else "continuous" if continuous else "revolute"
            limit = [] if kind_name == "continuous" else [_limit()]
            body.append(_element(
                "joint", _element("parent", link=previous), _element("child", link=child),
                _origin(np.linalg.solve(previous_frame, joint_frame)), _element("axis", xyz=_xyz(axis)), *limit,
                name=joint.name + suffix, type=kind_name,
            ))
            previous, previous_frame = child, joint_frame
    for joint in joints:
        if joint.name in tree:
            continue
        joint_frame = frame(joint.position)
        pred = np.linalg.solve(link_frame[joint.parent], joint_frame)
        succ = np.linalg.solve(link_frame[joint.child], joint_frame)
        loop = _element(
            "loop", _element("predecessor", _origin(pred), link=joint.parent),
            _element("successor", _origin(succ), link=joint.child), _element("axis", xyz=_xyz(_unit(joint.axis))),
            name=joint.name, type=joint.kind,
        )
        if joint.kind == "helical":
            loop.set("pitch", _num(joint.pitch))
        if joint.axis2 is not None:
            loop.append(_element("axis2", xyz=_xyz(_unit(joint.axis2))))
        body.append(loop)
    for coupling in spec.couplings:
        # A joint written from its child end turns the other way: its coordinate changes sign.
        ends = [(link, -1.0 if parent_of[link][0].parent != parent_of[link][1] else 1.0)
                for side in (coupling.predecessor, coupling.successor)
                for link, (joint, _) in parent_of.items() if joint.name == side]
        (pred_link, pred_sign), (succ_link, succ_sign) = ends
        body.append(_element(
            "coupling", _element("predecessor", link=pred_link), _element("successor", link=succ_link),
            _element("ratio", value=_num(coupling.ratio * pred_sign * succ_sign)), name=coupling.name,
        ))
    children = head + body
    robot.text = "\n  " if children else "\n"
    for k, child in enumerate(children):
        robot.append(child)
        child.tail = "\n  " if k < len(children) - 1 else "\n"
    return xml_text(robot) + "\n"


#: Candidates for :func:`_reference`: every character but printable ASCII and newline.
_NOT_ASCII = re.compile(r"[^\x20-\x7e\n]")


def _reference(match: re.Match[str]) -> str:
    """A control, format or separator character (but tab) as a reference; others as they are."""
    char = match.group()
    if unicodedata.category(char) in ("Cc", "Cf", "Zl", "Zp") and char not in "\n\t":
        return f"&#x{ord(char):x};"
    return char


def xml_text(element: etree._Element) -> str:
    """``element`` serialised (lxml), each control, format or separator character of its
    attribute values and text written as a character reference: the document means the
    same, and printed it has only the lines its elements make.

    Comments are written as they are: a writer puts no raw name in a comment.
    """
    return _NOT_ASCII.sub(_reference, etree.tostring(element, encoding="unicode"))
