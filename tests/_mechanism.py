"""A URDF+ mechanism as placed edges, for the idiom rewritings of :mod:`tests._idioms`.

:func:`parse` reads URDF+ text (URDF joints and ``<loop>`` elements) with the project's
safe parser (:mod:`urdf_ext._xml`) into a :class:`Mechanism`: every URDF joint and every
loop is an :class:`Edge` with its frame in the world at the reference pose, so that a
rewriting only rearranges edges and links. :func:`write_urdfplus` chooses the tree again
(breadth first from the root), the direction of each tree joint and the link frames.
:func:`chains` groups tree joints through massless links into the compound joints they
make (:func:`classify` names the kind) and :func:`canonical` maps every name the
analysis may report back to the joint of the original file.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np
from lxml import etree

import urdf_ext
from urdf_ext import _xml
from urdf_ext._fold import massless_link
from urdf_ext._urdfplus import MECHSCREW_NS

__all__ = [
    "WORLD",
    "Edge",
    "Mechanism",
    "canonical",
    "chain_ends",
    "chain_label",
    "chains",
    "classify",
    "collapse",
    "cycle",
    "expand",
    "fresh",
    "internal_links",
    "inverse",
    "loop_edge",
    "parse",
    "perpendicular",
    "quaternion",
    "tree_paths",
    "unit",
    "world_axis",
    "write_urdfplus",
    "xyz",
]

#: One-freedom URDF joints: the only ones a chain through massless links is made of.
_ONE_FREEDOM = ("revolute", "continuous", "prismatic")
#: Tolerance of the geometric tests on unit directions and on lengths of about 1 m.
_TOL = 1e-9
#: Name of the root link added by :func:`reroot`.
WORLD = "idiom_world"


@dataclass(frozen=True, eq=False)  # compared by identity: the frames are arrays
class Edge:
    """One URDF joint or one loop, placed in the world at the reference pose.

    Attributes:
        name: Name in the file.
        kind: URDF joint type (tree) or loop type (loop).
        parent: Parent link (a loop's predecessor).
        child: Child link (a loop's successor).
        frame: Joint frame in the world at the reference pose (4 × 4) [m].
        axis: Unit axis in the joint frame (the normal of planar joints and contacts).
        axis2: Second unit axis of a universal loop, in the joint frame.
        pitch: Helical pitch [m/rad].
        loop: Written as a ``<loop>`` (a chord), not as a URDF ``<joint>``.
        origin: Name of the joint of the original file it belongs to.
    """

    name: str
    kind: str
    parent: str
    child: str
    frame: np.ndarray
    axis: np.ndarray
    axis2: np.ndarray | None = None
    pitch: float = 0.0
    loop: bool = False
    origin: str = ""

    def other(self, link: str) -> str:
        """The link at the other end from ``link``."""
        return self.child if link == self.parent else self.parent


@dataclass(frozen=True)
class Mechanism:
    """A URDF+ mechanism as links and placed edges.

    Attributes:
        name: Robot name.
        root: Root link of the URDF tree (fixed: the ground or :data:`WORLD`).
        ground: The link that is the ground of the original file.
        links: Link name → ``<link>`` element (its children's origins in ``link_frames``).
        link_frames: Link name → the frame its element's origins are expressed in (world).
        edges: Every joint and loop.
        head: Other children of ``<robot>`` kept as they are (``<mechscrew:expect>``).
    """

    name: str
    root: str
    ground: str
    links: Mapping[str, etree._Element]
    link_frames: Mapping[str, np.ndarray]
    edges: tuple[Edge, ...]
    head: tuple[etree._Element, ...] = field(default=())

    def edge(self, name: str) -> Edge:
        """The edge named ``name``."""
        return next(e for e in self.edges if e.name == name)

    def taken(self) -> set[str]:
        """Every link and edge name."""
        return set(self.links) | {e.name for e in self.edges}


# ---------------------------------------------------------------------------- geometry


def unit(v: Iterable[float]) -> np.ndarray:
    """``v`` divided by its length."""
    a = np.asarray(list(v), dtype=float)
    return a / np.linalg.norm(a)


def inverse(t: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform (4 × 4)."""
    out = np.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return out


def perpendicular(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``a`` to a right-handed orthonormal frame (urdf_ext's choice)."""
    return urdf_ext.orthonormal_pair(unit(a))


def number(x: float) -> str:
    """A float as text that reads back exactly."""
    return "0" if x == 0 else repr(float(x))


def xyz(v: Iterable[float]) -> str:
    """Numbers as an XML attribute value (``xyz``, ``axis``, ``pos``)."""
    return " ".join(number(x) for x in v)


def _rpy(r: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw [rad] of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = float(np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)))
    if abs(np.cos(pitch)) > 1e-9:
        return float(np.arctan2(r[2, 1], r[2, 2])), pitch, float(np.arctan2(r[1, 0], r[0, 0]))
    return float(np.arctan2(-r[1, 2], r[1, 1])), pitch, 0.0


def _origin(t: np.ndarray, tag: str = "origin") -> etree._Element:
    """``<origin xyz rpy>`` of a rigid transform."""
    return etree.Element(tag, xyz=xyz(t[:3, 3]), rpy=xyz(_rpy(t[:3, :3])))


def quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a rotation matrix (MuJoCo's order)."""
    w = np.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = np.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2
    y = np.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2
    z = np.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2
    x = float(np.copysign(x, r[2, 1] - r[1, 2]))
    y = float(np.copysign(y, r[0, 2] - r[2, 0]))
    z = float(np.copysign(z, r[1, 0] - r[0, 1]))
    return float(w), x, y, z


def world_axis(e: Edge) -> np.ndarray:
    """An edge's axis in the world."""
    return e.frame[:3, :3] @ e.axis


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


def chain_label(names: list[str]) -> str:
    """Name of a chain of joints, as the reader names the joint it folds them into."""
    return urdf_ext.chain_name(names, set()) if len(names) > 1 else names[0]


# ---------------------------------------------------------------------------- chains


def internal_links(mech: Mechanism) -> set[str]:
    """Massless, geometry-free links between two one-freedom tree joints, no loop on them."""
    on_loops = {x for e in mech.edges if e.loop for x in (e.parent, e.child)}
    degree: dict[str, list[Edge]] = {}
    for e in mech.edges:
        if not e.loop:
            for x in (e.parent, e.child):
                degree.setdefault(x, []).append(e)
    return {link for link, element in mech.links.items()
            if link != mech.root and link not in on_loops and massless_link(element)
            and len(degree.get(link, [])) == 2 and all(e.kind in _ONE_FREEDOM for e in degree[link])}


def chains(mech: Mechanism) -> list[list[Edge]]:
    """Tree joints grouped into compound joints: chains through internal links, in order."""
    internal = internal_links(mech)
    tree = [e for e in mech.edges if not e.loop]
    seen: set[str] = set()
    out = []
    for start in tree:
        if start.name in seen or (start.parent in internal and start.child in internal):
            continue
        chain = [start]
        link = start.child if start.child in internal else start.parent if start.parent in internal else None
        while link is not None:
            nxt = next(e for e in tree if link in (e.parent, e.child) and e.name != chain[-1].name)
            chain.append(nxt)
            link = nxt.other(link)
            link = link if link in internal else None
        seen.update(e.name for e in chain)
        out.append(chain)
    return out


def chain_ends(mech: Mechanism, chain: list[Edge]) -> tuple[str, str]:
    """Outer links of a chain, in its order."""
    internal = internal_links(mech)
    first, last = chain[0], chain[-1]
    start = first.parent if first.child in internal or len(chain) == 1 else first.child
    if len(chain) == 1:
        return first.parent, first.child
    end = last.child if last.parent in internal else last.parent
    return start, end


def _lines(chain: list[Edge]) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(``r`` or ``p``, world direction, world point) of each joint of a chain."""
    return [("p" if e.kind == "prismatic" else "r", world_axis(e), e.frame[:3, 3]) for e in chain]


def _concurrent(lines: list[tuple[str, np.ndarray, np.ndarray]]) -> bool:
    """Whether revolute lines all pass through the first one's point."""
    return all(k == "r" for k, _, _ in lines) and all(
        np.linalg.norm(np.cross(d, p - lines[0][2])) < _TOL * 10 for _, d, p in lines)


def classify(mech: Mechanism, chain: list[Edge]) -> str:
    """Kind of joint a tree chain makes (``compound`` when it is no single loop type)."""
    if len(chain) == 1:
        return chain[0].kind
    lines = _lines(chain)
    rot = [x for x in lines if x[0] == "r"]
    tra = [x for x in lines if x[0] == "p"]
    rank = np.linalg.matrix_rank(np.array([d for _, d, _ in lines]), tol=1e-6)
    if not tra and len(rot) in (2, 3) and rank == len(rot) and _concurrent(rot):
        return "universal" if len(rot) == 2 else "spherical"
    if len(rot) == 1 and len(tra) == 1 and abs(abs(rot[0][1] @ tra[0][1]) - 1) < _TOL:
        return "cylindrical"
    if len(rot) == 1 and len(tra) == 2 and all(abs(rot[0][1] @ t[1]) < _TOL for t in tra) \
            and abs(tra[0][1] @ tra[1][1]) < 1 - 1e-6:
        return "planar"
    rot_rank = np.linalg.matrix_rank(np.array([d for _, d, _ in rot]), tol=1e-6) if rot else 0
    if len(rot) == 3 and rot_rank == 3 and _concurrent(rot) and len(tra) in (1, 2):
        tra_rank = np.linalg.matrix_rank(np.array([d for _, d, _ in tra]), tol=1e-6)
        if tra_rank == len(tra):
            return "sphere_cylinder" if len(tra) == 1 else "point_contact"
    return "compound"


def loop_edge(mech: Mechanism, chain: list[Edge], name: str) -> Edge:
    """The loop joint equivalent to a tree chain, predecessor at the chain's first end."""
    if len(chain) == 1:  # one URDF joint (a planar one too: its axis is the normal)
        e = chain[0]
        return Edge(name, e.kind, e.parent, e.child, e.frame, e.axis, loop=True, origin=e.origin)
    kind = classify(mech, chain)
    pred, succ = chain_ends(mech, chain)
    lines = _lines(chain)
    rot = [x for x in lines if x[0] == "r"]
    tra = [x for x in lines if x[0] == "p"]
    frame = np.eye(4)
    frame[:3, :3] = chain[0].frame[:3, :3]
    frame[:3, 3] = (rot[0][2] if rot else chain[0].frame[:3, 3])
    local = frame[:3, :3].T
    axis2 = None
    if kind == "universal":  # the first axis turns with the predecessor, the second with the successor
        axis, axis2 = local @ rot[0][1], local @ rot[1][1]
    elif kind == "spherical":
        axis = np.array([0.0, 0.0, 1.0])
    elif kind == "cylindrical" or kind == "planar":
        axis = local @ rot[0][1]
    elif kind == "sphere_cylinder":
        axis = local @ tra[0][1]
    elif kind == "point_contact":
        axis = local @ unit(np.cross(tra[0][1], tra[1][1]))
    else:
        raise ValueError(f"chain {[e.name for e in chain]} is no loop type")
    return Edge(name, kind, pred, succ, frame, unit(axis), None if axis2 is None else unit(axis2),
                loop=True, origin=chain[0].origin)


def _chain_of(joint: Edge, style: str = "revolute") -> list[tuple[str, str, np.ndarray]]:
    """(suffix, URDF type, axis in the joint frame) of the tree chain equivalent to a joint."""
    r = "continuous" if style == "continuous" else "revolute"
    eye = np.eye(3)
    a = joint.axis
    u, w = perpendicular(a)
    ball = [("_rx", r, eye[0]), ("_ry", r, eye[1]), ("_rz", r, eye[2])]
    return {
        "fixed": [("", "fixed", eye[0])],
        "revolute": [("", "revolute", a)],
        "continuous": [("", "continuous", a)],
        "prismatic": [("", "prismatic", a)],
        "cylindrical": [("_r", "revolute", a), ("_t", "prismatic", a)],
        "universal": [("_r1", r, a), ("_r2", r, joint.axis2 if joint.axis2 is not None else u)],
        "spherical": ball,
        "ball": ball,
        "planar": [("_rn", "revolute", a), ("_tu", "prismatic", u), ("_tw", "prismatic", w)],
        "sphere_cylinder": [("_t", "prismatic", a), *ball],
        "point_contact": [("_tu", "prismatic", u), ("_tw", "prismatic", w), *ball],
    }[joint.kind]


def expand(mech: Mechanism, joint: Edge, style: str = "revolute") -> Mechanism:
    """A loop joint written as a tree chain through new massless links (``style``: its revolutes' type)."""
    parts = _chain_of(joint, style)
    taken = mech.taken() - {joint.name}
    links = dict(mech.links)
    link_frames = dict(mech.link_frames)
    new: list[Edge] = []
    previous = joint.parent
    for i, (suffix, kind, axis) in enumerate(parts):
        name = fresh(joint.name + suffix, taken)
        if i == len(parts) - 1:
            child = joint.child
        else:
            child = fresh(f"{joint.name}__m{i}", taken)
            links[child] = etree.Element("link", name=child)
            link_frames[child] = joint.frame
        new.append(Edge(name, kind, previous, child, joint.frame, unit(axis), origin=joint.origin))
        previous = child
    edges = tuple(e for e in mech.edges if e.name != joint.name) + tuple(new)
    return replace(mech, links=links, link_frames=link_frames, edges=edges)


def fresh(name: str, taken: set[str]) -> str:
    """``name``, or ``name`` with a number when it is taken; added to ``taken``."""
    out, k = name, 1
    while out in taken:
        k += 1
        out = f"{name}{k}"
    taken.add(out)
    return out


def collapse(mech: Mechanism, chain: list[Edge], name: str | None = None) -> Mechanism:
    """A tree chain replaced by its loop joint (its internal links removed)."""
    loop = loop_edge(mech, chain, name or fresh(chain[0].origin, mech.taken() - {e.name for e in chain}))
    internal = internal_links(mech)
    dropped = {x for e in chain for x in (e.parent, e.child) if x in internal}
    names = {e.name for e in chain}
    return replace(mech, links={k: v for k, v in mech.links.items() if k not in dropped},
                   link_frames={k: v for k, v in mech.link_frames.items() if k not in dropped},
                   edges=tuple(e for e in mech.edges if e.name not in names) + (loop,))


# ---------------------------------------------------------------------------- the tree


def tree_paths(mech: Mechanism) -> dict[str, tuple[str, Edge | None]]:
    """Breadth-first tree from the root: link → (parent link, edge), checked to span."""
    adjacent: dict[str, list[Edge]] = {}
    for e in mech.edges:
        if not e.loop:
            adjacent.setdefault(e.parent, []).append(e)
            adjacent.setdefault(e.child, []).append(e)
    out: dict[str, tuple[str, Edge | None]] = {mech.root: (mech.root, None)}
    frontier = [mech.root]
    while frontier:
        link = frontier.pop(0)
        for e in adjacent.get(link, []):
            other = e.other(link)
            if other in out:
                parent_edge = out[link][1]
                if parent_edge is None or parent_edge.name != e.name:
                    raise ValueError(f"tree joints close a cycle at {e.name}")
                continue
            out[other] = (link, e)
            frontier.append(other)
    if set(out) != set(mech.links):
        raise ValueError(f"links {sorted(set(mech.links) - set(out))} are not in the tree")
    return out


def cycle(mech: Mechanism, loop: Edge) -> list[Edge]:
    """Tree edges of the fundamental cycle of a loop joint."""
    paths = tree_paths(mech)

    def up(link: str) -> list[tuple[str, Edge]]:
        out = []
        while paths[link][1] is not None:
            parent, e = paths[link]
            assert e is not None
            out.append((link, e))
            link = parent
        return out

    a, b = up(loop.parent), up(loop.child)
    common = {x for x, _ in a} & {x for x, _ in b}
    return [e for x, e in a if x not in common] + [e for x, e in b if x not in common]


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
            sub.insert(0, _origin(placed))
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
        joint.append(_origin(inverse(frames[parent]) @ e.frame))
        if e.kind in _ONE_FREEDOM:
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
            side.append(_origin(inverse(frames[link]) @ e.frame))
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
