"""Writing mechanisms as URDF+: from joints placed in the world to a loop-closed file.

A :class:`MechanismSpec` lists links and joints with world positions and axes at an
assembled pose. :func:`to_urdfplus` picks a spanning tree from a chosen root link, writes
the tree as URDF joints (spherical, universal, cylindrical and contact joints as chains of
revolute and prismatic joints through massless links) and every other joint as a
``<loop>``. The same mechanism can be written scaled, moved, renamed, reordered or rooted
elsewhere, which the tests use to prove that answers do not depend on those choices.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from ._joint_types import LOOP_TYPES, orthonormal_pair
from ._urdfplus import MECHSCREW_NS

__all__ = ["JointSpec", "MechanismSpec", "to_urdfplus"]

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class JointSpec:
    """A joint at an assembled pose, in world coordinates.

    Attributes:
        name: Joint name.
        kind: A loop type (see :data:`urdf_ext.LOOP_TYPES`).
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
class MechanismSpec:
    """A mechanism: links (the ground first) and joints at an assembled pose."""

    name: str
    links: tuple[str, ...]
    joints: tuple[JointSpec, ...]
    expectations: tuple[Mapping[str, str], ...] = field(default=())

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
    scale: float = 1.0,
    transform: np.ndarray | None = None,
    rename: Mapping[str, str] | None = None,
    shuffle: int | None = None,
    chords: Sequence[str] = (),
) -> str:
    """Write a mechanism as URDF+ text.

    Args:
        spec: The mechanism.
        root: Link at the root of the URDF tree (default the ground). The root is fixed.
        scale: Factor applied to every length (positions and pitches).
        transform: 4×4 rigid transform applied to the whole mechanism in the world.
        rename: Old → new names of links and joints.
        shuffle: Seed to shuffle the spanning-tree search and the element order.
        chords: Joints that must be loops (not tree joints).

    Returns:
        The URDF+ document, written with lxml: every name is escaped, none can add an
        element.

    Raises:
        ValueError: A joint kind is unknown, the links are not connected, or a name
            holds characters XML cannot carry.
    """
    names = dict(rename or {})

    def n(x: str) -> str:
        return names.get(x, x)

    world = np.eye(4) if transform is None else np.asarray(transform, dtype=float)
    rot = world[:3, :3]
    rng = random.Random(shuffle) if shuffle is not None else None
    joints = list(spec.joints)
    if rng is not None:
        rng.shuffle(joints)
    root = root or spec.ground
    for joint in joints:
        if joint.kind not in LOOP_TYPES:
            raise ValueError(f"joint {joint.name}: unknown kind {joint.kind!r}")
    # Spanning tree by breadth-first search from the root.
    parent_of: dict[str, tuple[JointSpec, str]] = {}
    visited, frontier = {root}, [root]
    tree: set[str] = set()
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
            visited.add(other)
            frontier.append(other)
            tree.add(joint.name)
            parent_of[other] = (joint, link)
    missing = set(spec.links) - visited
    if missing:
        raise ValueError(f"links {sorted(missing)} are not connected to {root}")

    def frame(position: Sequence[float]) -> np.ndarray:
        out = np.eye(4)
        out[:3, :3] = rot
        out[:3, 3] = world[:3, :3] @ (np.asarray(position, dtype=float) * scale) + world[:3, 3]
        return out

    link_frame = {root: np.eye(4)}
    order: list[str] = [root]
    while len(order) < len(spec.links):
        for link, (joint, parent) in parent_of.items():
            if link not in link_frame and parent in link_frame:
                link_frame[link] = frame(joint.position)
                order.append(link)

    try:
        robot = etree.Element("robot", name=spec.name, nsmap={"mechscrew": MECHSCREW_NS})
    except ValueError as err:
        raise ValueError(f"<robot>: the name holds characters XML cannot carry ({err})") from err
    head: list[etree._Element] = []
    for expectation in spec.expectations:
        head.append(_element(f"{{{MECHSCREW_NS}}}expect", **{k: str(v) for k, v in expectation.items()}))
    body: list[etree._Element] = []
    link_order = list(spec.links)
    if rng is not None:
        rng.shuffle(link_order)
    for link in link_order:
        body.append(_element("link", _inertial(), name=n(link)))
    for link in order[1:]:
        joint, parent = parent_of[link]
        chain = _chain(joint)
        if joint.parent != parent:  # traversed from its child: the chain starts at the other end
            chain = chain[::-1]
        previous, previous_frame = parent, link_frame[parent]
        joint_frame = link_frame[link]
        if not chain:
            body.append(_element(
                "joint", _element("parent", link=n(parent)), _element("child", link=n(link)),
                _origin(np.linalg.solve(previous_frame, joint_frame)), name=n(joint.name), type="fixed",
            ))
            continue
        labels = "xyz"
        for i, (kind, axis) in enumerate(chain):
            last = i == len(chain) - 1
            suffix = "" if len(chain) == 1 else f"_{kind}{labels[i % 3] if joint.kind in ('spherical', 'ball') else i}"
            child = n(link) if last else f"{n(joint.name)}__{i}"
            if not last:
                body.append(_element("link", name=child))
            kind_name = "revolute" if kind == "r" else "prismatic"
            body.append(_element(
                "joint", _element("parent", link=previous if i else n(previous)), _element("child", link=child),
                _origin(np.linalg.solve(previous_frame, joint_frame)), _element("axis", xyz=_xyz(axis)), _limit(),
                name=n(joint.name) + suffix, type=kind_name,
            ))
            previous, previous_frame = child, joint_frame
    for joint in joints:
        if joint.name in tree:
            continue
        joint_frame = frame(joint.position)
        pred = np.linalg.solve(link_frame[joint.parent], joint_frame)
        succ = np.linalg.solve(link_frame[joint.child], joint_frame)
        loop = _element(
            "loop", _element("predecessor", _origin(pred), link=n(joint.parent)),
            _element("successor", _origin(succ), link=n(joint.child)), _element("axis", xyz=_xyz(_unit(joint.axis))),
            name=n(joint.name), type=joint.kind,
        )
        if joint.kind == "helical":
            loop.set("pitch", _num(joint.pitch * scale))
        if joint.axis2 is not None:
            loop.append(_element("axis2", xyz=_xyz(_unit(joint.axis2))))
        body.append(loop)
    if rng is not None:
        rng.shuffle(body)
    children = head + body
    robot.text = "\n  " if children else "\n"
    for k, child in enumerate(children):
        robot.append(child)
        child.tail = "\n  " if k < len(children) - 1 else "\n"
    return etree.tostring(robot, encoding="unicode") + "\n"
