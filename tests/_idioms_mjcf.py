"""A mechanism as MJCF, for the idiom-invariance test: bodies with MuJoCo's own joints
(several joints in one body, a ``ball``), loops as the ``connect``/``weld`` equalities that
:func:`mechscrew.design.export.to_mjcf` writes (a loop that is neither a ball nor a weld is
moved into the tree and closed by welding two halves of one link).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from lxml import etree

import urdf_ext
from mechscrew.design.export import LoopRows, minimal_constraints, to_mjcf

from ._chains import chain_ends, chain_label, chains, classify, expand, fresh, internal_links, tree_paths
from ._mechanism import Edge, Mechanism, inverse, quaternion, world_axis, xyz
from ._mechanism_text import Rewritten, canonical, parse, write_urdfplus

__all__ = ["to_mjcf_text"]


def _split_loops(mech: Mechanism) -> Mechanism:
    """Loops that are neither balls nor welds moved into the tree, closed by welding two halves of a link."""
    out = mech
    for e in [e for e in mech.edges if e.loop and e.kind not in ("spherical", "ball", "fixed")]:
        taken = out.taken()
        half = fresh(f"{e.child}__half", taken)
        element = etree.Element("link", name=half)
        inertial = etree.SubElement(element, "inertial")
        etree.SubElement(inertial, "mass", value="1")
        etree.SubElement(inertial, "inertia", ixx="0.01", ixy="0", ixz="0", iyy="0.01", iyz="0", izz="0.01")
        weld = Edge(fresh(f"{e.name}__weld", taken), "fixed", half, e.child, out.link_frames[e.child],
                    np.array([1.0, 0.0, 0.0]), loop=True, origin=e.origin)
        moved = replace(e, child=half)
        out = replace(out, links={**out.links, half: element},
                      link_frames={**out.link_frames, half: out.link_frames[e.child]},
                      edges=tuple(moved if x is e else x for x in out.edges) + (weld,))
        out = expand(out, moved)
    return out


def _mjcf_joints(mech: Mechanism, chain: list[Edge], parent: str, body_frame: np.ndarray,
                 ) -> list[etree._Element]:
    """MuJoCo joints of one tree chain, in the child body's frame (a ball for three concurrent revolutes)."""
    kind = classify(mech, chain)
    if kind == "floating":
        return [etree.Element("freejoint", name=chain[0].name)]
    if kind == "fixed":
        return []
    to_body = inverse(body_frame)
    ordered = chain if chain_ends(mech, chain)[0] == parent else list(reversed(chain))
    if kind == "spherical":
        centre = to_body @ np.append(ordered[0].frame[:3, 3], 1.0)
        return [etree.Element("joint", name=chain_label([e.name for e in chain]), type="ball", pos=xyz(centre[:3]))]
    if kind == "planar" and len(chain) == 1:  # URDF's planar joint: slides along its frame's x, y, turn about z
        e = chain[0]
        anchor = xyz((to_body @ e.frame)[:3, 3])
        axes = (to_body @ e.frame)[:3, :3].T
        return [etree.Element("joint", name=e.name + suffix, type=kind_, pos=anchor, axis=xyz(axis), limited="false")
                for suffix, kind_, axis in (("_tu", "slide", axes[0]), ("_tw", "slide", axes[1]),
                                            ("_rn", "hinge", axes[2]))]
    out = []
    for e in ordered:
        anchor = to_body @ np.append(e.frame[:3, 3], 1.0)
        axis = to_body[:3, :3] @ world_axis(e)
        out.append(etree.Element("joint", name=e.name, type="slide" if e.kind == "prismatic" else "hinge",
                                 pos=xyz(anchor[:3]), axis=xyz(axis), limited="false"))
    return out


def _mjcf_document(mech: Mechanism, equality: str) -> tuple[str, dict[str, str]]:
    """MJCF of a mechanism whose loops are balls and welds: one body per link (internal links merged)."""
    internal = internal_links(mech)
    paths = tree_paths(mech)
    names = canonical(mech)
    by_chain = {e.name: chain for chain in chains(mech) for e in chain}
    root = etree.Element("mujoco", model=mech.name)
    etree.SubElement(root, "compiler", angle="radian")
    world = etree.SubElement(root, "worldbody")
    bodies: dict[str, etree._Element] = {}
    frames: dict[str, np.ndarray] = {}

    def inertial(body: etree._Element) -> None:
        etree.SubElement(body, "inertial", pos="0 0 0", mass="1", diaginertia="0.01 0.01 0.01")

    base = etree.SubElement(world, "body", name=mech.root)
    inertial(base)
    bodies[mech.root], frames[mech.root] = base, mech.link_frames[mech.root]
    for link in paths:
        if link == mech.root or link in internal:
            continue
        edge = paths[link][1]
        assert edge is not None
        chain = by_chain[edge.name]
        parent = next(x for x in chain_ends(mech, chain) if x != link)
        frame = mech.link_frames[link]
        container = world if edge.kind == "floating" else bodies[parent]
        relative = inverse(np.eye(4) if container is world else frames[parent]) @ frame
        body = etree.SubElement(container, "body", name=link, pos=xyz(relative[:3, 3]),
                                quat=xyz(quaternion(relative[:3, :3])))
        inertial(body)
        for joint in _mjcf_joints(mech, chain, parent, frame):
            body.append(joint)
        bodies[link], frames[link] = body, frame
    root.append(etree.fromstring(equality))
    for chain in chains(mech):
        if classify(mech, chain) == "spherical":
            names[chain_label([e.name for e in chain])] = chain[0].origin
    etree.indent(root, space="  ")
    return etree.tostring(root, encoding="unicode") + "\n", names


def to_mjcf_text(mech: Mechanism, workdir: Path, exact: bool = True) -> Rewritten:
    """The mechanism as MJCF, its loops written by :func:`mechscrew.design.export.to_mjcf`.

    ``to_mjcf`` writes ``connect`` for loops that keep only translations and ``weld``
    otherwise: exact for balls and welds only. With ``exact``, the other loops are first
    moved into the tree and closed by a weld between two halves of a link, and every
    constrained row is kept, so that every equality says exactly what the loop does.
    Without, the tree is the file's and the rows are ``to_mjcf``'s default (the independent
    ones, :func:`mechscrew.design.export.minimal_constraints`): the export as a user runs it.
    """
    split = _split_loops(mech) if exact else mech
    # Link frames as write_urdfplus places them, so that to_mjcf's anchors (in link frames) match.
    path = workdir / f"{mech.name}-for-mjcf.urdf"
    text = write_urdfplus(split)
    path.write_text(text)
    placed = parse(text)
    placed = replace(placed, edges=tuple(replace(e, origin=split.edge(e.name).origin) for e in placed.edges))
    model = urdf_ext.load(path)
    rows = minimal_constraints(model)
    if exact:
        rows = tuple(LoopRows(r.loop, r.kind, r.rows, r.rows, ()) for r in rows)
    document, names = _mjcf_document(placed, to_mjcf(model, rows))
    return Rewritten(document, ".xml", names)
