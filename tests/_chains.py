"""Tree joints of a :class:`~tests._mechanism.Mechanism` grouped into the compound joints they
make, and the tree itself.

:func:`chains` groups tree joints through massless links into chains (:func:`classify`
names the joint a chain makes); :func:`collapse` replaces a chain by its loop joint and
:func:`expand` a loop joint by a chain; :func:`tree_paths` and :func:`cycle` walk the tree.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from lxml import etree

import urdf_ext
from urdf_ext._fold import massless_link

from ._mechanism import ONE_FREEDOM, Edge, Mechanism, perpendicular, unit, world_axis

__all__ = [
    "chain_ends",
    "chain_label",
    "chains",
    "classify",
    "collapse",
    "cycle",
    "expand",
    "fresh",
    "internal_links",
    "loop_edge",
    "tree_paths",
]

#: Tolerance of the geometric tests on unit directions and on lengths of about 1 m.
_TOL = 1e-9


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
            and len(degree.get(link, [])) == 2 and all(e.kind in ONE_FREEDOM for e in degree[link])}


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
