"""URDF+ text of a :class:`~tests._mechanism.Mechanism`, read and written, and a rewritten document.

:func:`parse` reads URDF+ text (URDF joints and ``<loop>`` elements) with the project's
safe parser (:mod:`urdf_ext._xml`) into a mechanism whose edges are placed in the world at
the reference pose. :func:`write_urdfplus` chooses the tree again (breadth first from the
root), the direction of each tree joint and the link frames. :func:`canonical` maps every
name the analysis may report back to the joint of the original file; a :class:`Rewritten`
is a document with that map.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
from lxml import etree

from urdf_ext import MECHSCREW_NS, _xml

from ._chains import chain_label, chains, tree_paths
from ._mechanism import ONE_FREEDOM, Edge, Mechanism, inverse, number, origin_element, xyz

__all__ = ["Rewritten", "canonical", "parse", "write_urdfplus"]


@dataclass(frozen=True)
class Rewritten:
    """A rewritten description.

    Attributes:
        text: The document.
        suffix: File suffix it must be read with (``.urdf`` or ``.xml``).
        names: Joint name the analysis may report → joint of the original file.
        steps: Rewritings applied, in order (for messages).
    """

    text: str
    suffix: str
    names: Mapping[str, str]
    steps: tuple[str, ...] = ()


# ---------------------------------------------------------------------------- parsing


def _child(element: etree._Element, tag: str) -> etree._Element | None:
    """First child element ``<tag>`` (no namespace)."""
    for sub in element:
        if _xml.local_name(sub) == tag and _xml.namespace(sub) is None:
            return sub
    return None


def _axis_of(element: etree._Element, tag: str = "axis") -> np.ndarray:
    """Unit ``<axis>`` (or ``<axis2>``) of a joint or loop; URDF's default x when absent."""
    sub = _child(element, tag)
    return np.array([1.0, 0.0, 0.0]) if sub is None else _xml.unit_axis(sub, "<idiom>")


def parse(text: str) -> Mechanism:
    """Read URDF+ text (URDF joints and ``<loop>`` elements) into a :class:`Mechanism`.

    Joints of the original file keep their own name as :attr:`Edge.origin`, except those
    inside a chain through massless links, which take the chain's name (see :func:`chains`).
    """
    robot = _xml.parse_bytes(text.encode(), "<idiom>")
    links: dict[str, etree._Element] = {}
    joints: list[etree._Element] = []
    loops: list[etree._Element] = []
    head: list[etree._Element] = []
    for element in robot:
        if not isinstance(element.tag, str):
            continue
        tag, ns = _xml.local_name(element), _xml.namespace(element)
        if ns is None and tag == "link":
            links[str(element.get("name"))] = copy.deepcopy(element)
        elif ns is None and tag == "joint":
            joints.append(element)
        elif ns is None and tag == "loop":
            loops.append(element)
        elif ns == MECHSCREW_NS:
            head.append(copy.deepcopy(element))
        else:
            raise ValueError(f"the idiom rewritings do not know <{tag}>")
    ends: dict[str, tuple[str, str, etree._Element]] = {}
    for joint in joints:
        parent, child = (str(_child(joint, t).get("link")) for t in ("parent", "child"))  # type: ignore[union-attr]
        ends[child] = (parent, str(joint.get("name")), joint)
    root = next(name for name in links if name not in ends)
    frames: dict[str, np.ndarray] = {root: np.eye(4)}

    def frame_of(link: str) -> np.ndarray:
        trail, node = [], link
        while node not in frames:
            trail.append(node)
            node = ends[node][0]
        for step in reversed(trail):
            parent, _, joint = ends[step]
            frames[step] = frames[parent] @ _xml.origin(_child(joint, "origin"), "<idiom>")
        return frames[link]

    edges = []
    for child, (parent, name, joint) in ends.items():
        edges.append(Edge(name, str(joint.get("type")), parent, child, frame_of(child), _axis_of(joint), origin=name))
    for loop in loops:
        pred, succ = (_child(loop, t) for t in ("predecessor", "successor"))
        assert pred is not None and succ is not None
        pred_link = str(pred.get("link"))
        frame = frame_of(pred_link) @ _xml.origin(_child(pred, "origin"), "<idiom>")
        kind = str(loop.get("type"))
        axis2 = _axis_of(loop, "axis2") if kind == "universal" else None
        name = str(loop.get("name"))
        edges.append(Edge(name, kind, pred_link, str(succ.get("link")), frame, _axis_of(loop), axis2,
                          float(loop.get("pitch") or 0.0), loop=True, origin=name))
    for link in links:
        frame_of(link)
    mech = Mechanism(str(robot.get("name")), root, root, links, dict(frames), tuple(edges), tuple(head))
    named = {e.name: chain_label([c.name for c in chain]) for chain in chains(mech) for e in chain}
    return replace(mech, edges=tuple(replace(e, origin=named.get(e.name, e.origin)) for e in mech.edges))


# ---------------------------------------------------------------------------- writing


def _transform_link(element: etree._Element, old: np.ndarray, new: np.ndarray) -> etree._Element:
    """A ``<link>`` whose inertial, visual and collision origins stay in place when its frame moves."""
    out = copy.deepcopy(element)
    change = inverse(new) @ old
    if np.allclose(change, np.eye(4), atol=1e-15):
        return out
    for sub in out:
        if isinstance(sub.tag, str) and sub.tag in ("inertial", "visual", "collision"):
            origin = sub.find("origin")
            placed = change @ _xml.origin(origin, "<idiom>")
            if origin is not None:
                sub.remove(origin)
            sub.insert(0, origin_element(placed))
    return out


def write_urdfplus(mech: Mechanism) -> str:
    """URDF+ text of a mechanism: its tree from the root, each tree joint written from its parent side.

    A tree joint reached from its child end is written reversed: parent and child swap,
    the joint frame stays where it is in the world and the axis turns round, so the
    coordinate keeps its sense. Every link's frame is its parent joint's frame, and its
    inertial, visual and collision origins are moved into that frame.
    """
    paths = tree_paths(mech)
    frames = {mech.root: mech.link_frames[mech.root]}
    order = [mech.root]
    for link in paths:  # insertion order is breadth first
        if link != mech.root:
            frames[link] = paths[link][1].frame  # type: ignore[union-attr]
            order.append(link)
    robot = etree.Element("robot", name=mech.name, nsmap={"mechscrew": MECHSCREW_NS})
    for element in mech.head:
        robot.append(copy.deepcopy(element))
    for link in order:
        robot.append(_transform_link(mech.links[link], mech.link_frames[link], frames[link]))
    for link in order[1:]:
        parent, e = paths[link]
        assert e is not None
        sign = 1.0 if e.parent == parent else -1.0
        joint = etree.SubElement(robot, "joint", name=e.name, type=e.kind)
        etree.SubElement(joint, "parent", link=parent)
        etree.SubElement(joint, "child", link=link)
        joint.append(origin_element(inverse(frames[parent]) @ e.frame))
        if e.kind in ONE_FREEDOM:
            etree.SubElement(joint, "axis", xyz=xyz(sign * e.axis))
        elif e.kind == "planar":  # Pinocchio's plane is the joint frame's xy, whichever way it is walked
            etree.SubElement(joint, "axis", xyz="0 0 1")
        if e.kind in ("revolute", "prismatic"):
            etree.SubElement(joint, "limit", lower="-10", upper="10", effort="1", velocity="1")
    for e in mech.edges:
        if not e.loop:
            continue
        loop = etree.SubElement(robot, "loop", name=e.name, type=e.kind)
        for tag, link in (("predecessor", e.parent), ("successor", e.child)):
            side = etree.SubElement(loop, tag, link=link)
            side.append(origin_element(inverse(frames[link]) @ e.frame))
        etree.SubElement(loop, "axis", xyz=xyz(e.axis))
        if e.axis2 is not None:
            etree.SubElement(loop, "axis2", xyz=xyz(e.axis2))
        if e.kind == "helical":
            loop.set("pitch", number(e.pitch))
    etree.indent(robot, space="  ")
    return etree.tostring(robot, encoding="unicode") + "\n"


def canonical(mech: Mechanism) -> dict[str, str]:
    """Every name the analysis may give a joint of ``mech`` → the original joint it belongs to.

    Elementary joints and loops by their own name; a chain folded into one joint by its
    common prefix (:mod:`urdf_ext._fold`'s name) or by its names joined with ``+``.
    """
    out = {e.name: e.origin for e in mech.edges}
    for chain in chains(mech):
        names = [e.name for e in chain]
        for label in (chain_label(names), "+".join(names), "+".join(reversed(names))):
            out.setdefault(label, chain[0].origin)
    return out
