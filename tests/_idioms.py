"""Equivalent rewritings of a URDF+ mechanism, for the idiom-invariance test.

Each public rewriting is a function on URDF+ text: it returns a :class:`~tests._mechanism_text.Rewritten`, the
new text (URDF+ or, for :func:`to_mjcf_text`, MJCF) with the map from every joint name
the analysis may report for it back to the joint of the original file. A rewriting
describes the same mechanism at the same pose in another way that robot descriptions use:

- a ball joint as a ``spherical`` (or ``ball``) loop, as three ``revolute`` or as three
  ``continuous`` joints through massless links;
- a universal joint as a loop or as two revolutes through a massless link; a planar pair
  and a point contact's slides as R–P–P through massless links; the massless links
  without ``<inertial>`` or with a zero mass;
- the loop cut at another joint of the loop (another chord of the same cycle);
- the tree hung from another link (the ground stays the ground: a new root link, the
  chosen link on a ``floating`` joint from it, the ground welded to it by a ``fixed``
  loop), joints on the way reversed; every joint and link keeps its place in the world;
- the mechanism as MJCF: bodies with MuJoCo's own joints (several joints in one body, a
  ``ball``), loops as the ``connect``/``weld`` equalities that :func:`mechscrew.design.export.to_mjcf`
  writes (a loop that is neither a ball nor a weld is moved into the tree and closed by
  welding two halves of one link).

Each rewriting works on the placed edges of :mod:`tests._mechanism`; the MJCF export is
:mod:`tests._idioms_mjcf`.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterable
from dataclasses import replace
from pathlib import Path

import numpy as np
from lxml import etree

import urdf_ext

from ._chains import (
    chains,
    classify,
    collapse,
    cycle,
    expand,
    fresh,
    internal_links,
)
from ._idioms_mjcf import to_mjcf_text
from ._mechanism import WORLD, Edge, Mechanism, perpendicular, unit
from ._mechanism_text import Rewritten, canonical, parse, write_urdfplus

__all__ = [
    "KINDS",
    "NotApplicableError",
    "apply",
    "ball_continuous",
    "ball_loop",
    "ball_revolutes",
    "contact_rpp",
    "cut_elsewhere",
    "parse_back",
    "reroot",
    "universal",
    "zero_mass",
]


# ---------------------------------------------------------------------------- rewritings


def _logical(mech: Mechanism) -> list[tuple[str, list[Edge]]]:
    """Every joint of the mechanism as (kind, elementary edges): loops and tree chains."""
    out: list[tuple[str, list[Edge]]] = [(e.kind, [e]) for e in mech.edges if e.loop]
    out += [(classify(mech, chain), chain) for chain in chains(mech)]
    return out


def _swap(mech: Mechanism, loop: Edge, tree: list[Edge], style: str = "revolute") -> Mechanism:
    """``loop`` into the tree (a chain of ``style`` revolutes when it has several freedoms), ``tree`` out as a loop."""
    collapsed = collapse(mech, tree)
    return expand(collapsed, collapsed.edge(loop.name), style)


def _chords(mech: Mechanism) -> list[Edge]:
    """Loop joints a rewriting may move into the tree: not helical (URDF has no such joint),
    and not the weld that holds the ground after :func:`reroot` (the tree hangs from one link)."""
    return [e for e in mech.edges if e.loop and e.kind != "helical" and not e.origin.startswith("idiom_")]


def _swappable(mech: Mechanism, loop: Edge) -> list[list[Edge]]:
    """Tree joints of a loop's cycle that can be loops (the chain's kind is a loop type)."""
    on_cycle = {e.name for e in cycle(mech, loop)}
    return [chain for chain in chains(mech) if chain[0].name in on_cycle
            and classify(mech, chain) in urdf_ext.LOOP_TYPES and chain[0].kind != "floating"]


def cut_elsewhere(mech: Mechanism, rng: random.Random) -> Mechanism:
    """Another chord of one loop: a loop joint into the tree, a tree joint of its cycle out as a loop."""
    loops = [e for e in _chords(mech) if _swappable(mech, e)]
    if not loops:
        raise NotApplicableError("no loop joint with another joint of its cycle that can be a loop")
    loop = rng.choice(loops)
    return _swap(mech, loop, rng.choice(_swappable(mech, loop)))


def ball_revolutes(mech: Mechanism, rng: random.Random, style: str = "revolute") -> Mechanism:
    """A spherical loop as three revolute (or continuous) joints through massless links, in the tree."""
    loops = [e for e in mech.edges if e.loop and e.kind in ("spherical", "ball") and _swappable(mech, e)]
    if not loops:
        raise NotApplicableError("no spherical loop")
    loop = rng.choice(loops)
    return _swap(mech, loop, rng.choice(_swappable(mech, loop)), style)


def ball_loop(mech: Mechanism, rng: random.Random) -> Mechanism:
    """A ball written as three revolutes in the tree becomes a ``spherical`` (or ``ball``) loop."""
    balls = [chain for kind, chain in _logical(mech) if kind == "spherical" and not chain[0].loop]
    movable = {e.name for e in _chords(mech)}
    candidates = []
    for chain in balls:
        names = {e.name for e in chain}
        for e in mech.edges:
            if e.name in movable and names & {c.name for c in cycle(mech, e)}:
                candidates.append((e, chain))
    if not candidates:
        raise NotApplicableError("no ball joint in the tree on a loop")
    loop, chain = rng.choice(candidates)
    out = _swap(mech, loop, chain)
    if rng.random() < 0.5:
        ball = next(e for e in out.edges if e.loop and e.origin == chain[0].origin)
        out = replace(out, edges=tuple(replace(e, kind="ball") if e is ball else e for e in out.edges))
    return out


def ball_continuous(mech: Mechanism, rng: random.Random) -> Mechanism:
    """Every ball in the tree written with ``continuous`` joints (a spherical loop moved into the tree first)."""
    balls = [chain for kind, chain in _logical(mech) if kind == "spherical" and not chain[0].loop]
    if not balls:
        mech = ball_revolutes(mech, rng)
        balls = [chain for kind, chain in _logical(mech) if kind == "spherical" and not chain[0].loop]
    names = {e.name for chain in balls for e in chain}
    return replace(mech, edges=tuple(replace(e, kind="continuous") if e.name in names else e for e in mech.edges))


def universal(mech: Mechanism, rng: random.Random) -> Mechanism:
    """A universal loop as two revolutes through a massless link in the tree, or a tree universal as a loop."""
    loops = [e for e in mech.edges if e.loop and e.kind == "universal" and _swappable(mech, e)]
    if loops:
        loop = rng.choice(loops)
        return _swap(mech, loop, rng.choice(_swappable(mech, loop)))
    chains_ = [chain for kind, chain in _logical(mech) if kind == "universal" and not chain[0].loop]
    candidates = [(e, chain) for chain in chains_ for e in _chords(mech)
                  if chain[0].name in {c.name for c in cycle(mech, e)}]
    if not candidates:
        raise NotApplicableError("no universal joint")
    loop, chain = rng.choice(candidates)
    return _swap(mech, loop, chain)


def contact_rpp(mech: Mechanism, rng: random.Random) -> Mechanism:
    """Planar pairs, and the slides of point contacts, written R–P–P through massless links.

    A planar pair becomes a revolute about its normal then two perpendicular prismatics;
    a point contact (sphere on plane) becomes that planar pair then a universal at the
    contact point (rotations about the two slide directions): the same five freedoms.
    Every such joint of the tree is rewritten; when there is none, a loop of either kind
    is moved into the tree first.
    """
    kinds = ("planar", "point_contact")
    out = mech
    targets = [(kind, chain) for kind, chain in _logical(out) if kind in kinds and not chain[0].loop]
    if not targets:
        loops = [e for e in mech.edges if e.loop and e.kind in kinds and _swappable(mech, e)]
        if not loops:
            raise NotApplicableError("no planar pair or point contact")
        loop = rng.choice(loops)
        out = _swap(out, loop, rng.choice(_swappable(out, loop)))
        targets = [(kind, chain) for kind, chain in _logical(out) if kind in kinds and not chain[0].loop]
    for kind, chain in targets:
        name = fresh(chain[0].origin, out.taken() - {e.name for e in chain})
        out = collapse(out, chain, name)
        loop = out.edge(name)
        u, w = perpendicular(loop.axis)
        parts = [("_rn", "revolute", loop.axis), ("_tu", "prismatic", u), ("_tw", "prismatic", w)]
        if kind == "point_contact":
            parts += [("_ru", "revolute", u), ("_rw", "revolute", w)]
        out = _chain_edges(out, loop, parts)
    return out


def _chain_edges(mech: Mechanism, joint: Edge, parts: list[tuple[str, str, np.ndarray]]) -> Mechanism:
    """A loop joint written as the given tree chain (suffix, URDF type, axis in its frame)."""
    taken = mech.taken() - {joint.name}
    links, link_frames = dict(mech.links), dict(mech.link_frames)
    new, previous = [], joint.parent
    for i, (suffix, kind, axis) in enumerate(parts):
        child = joint.child if i == len(parts) - 1 else fresh(f"{joint.name}__m{i}", taken)
        if child != joint.child:
            links[child] = etree.Element("link", name=child)
            link_frames[child] = joint.frame
        new.append(Edge(fresh(joint.name + suffix, taken), kind, previous, child, joint.frame, unit(axis),
                        origin=joint.origin))
        previous = child
    return replace(mech, links=links, link_frames=link_frames,
                   edges=tuple(e for e in mech.edges if e.name != joint.name) + tuple(new))


def zero_mass(mech: Mechanism, rng: random.Random) -> Mechanism:
    """Massless links written with an ``<inertial>`` of zero mass (still no geometry)."""
    del rng
    internal = internal_links(mech)
    if not internal:
        raise NotApplicableError("no massless link")
    links = dict(mech.links)
    for name in internal:
        element = etree.Element("link", name=name)
        inertial = etree.SubElement(element, "inertial")
        etree.SubElement(inertial, "mass", value="0")
        etree.SubElement(inertial, "inertia", ixx="0", ixy="0", ixz="0", iyy="0", iyz="0", izz="0")
        links[name] = element
    return replace(mech, links=links)


def reroot(mech: Mechanism, rng: random.Random) -> Mechanism:
    """The tree hung from another link; the ground stays the ground.

    A new root link carries the chosen link on a ``floating`` joint and the ground on a
    ``fixed`` loop, so the tree runs from the chosen link to the ground (the joints on
    the way reversed), and nothing moves in the world.
    """
    internal = internal_links(mech)
    current = next((e for e in mech.edges if e.kind == "floating" and e.parent == WORLD), None)
    choices = [x for x in mech.links if x not in internal and x not in (mech.ground, WORLD)
               and (current is None or x != current.child)]
    if not choices:
        raise NotApplicableError("no other link to hang the tree from")
    link = rng.choice(choices)
    frame = mech.link_frames[link]
    if current is not None:
        edges = tuple(replace(e, child=link, frame=frame) if e is current else e for e in mech.edges)
        return replace(mech, edges=edges)
    world = etree.Element("link", name=WORLD)  # massless: the mechanism's mass stays where it was
    taken = mech.taken()
    weld = Edge(fresh("idiom_ground_weld", taken), "fixed", WORLD, mech.ground, mech.link_frames[mech.ground],
                np.array([1.0, 0.0, 0.0]), loop=True, origin="idiom_ground_weld")
    float_ = Edge(fresh("idiom_float", taken), "floating", WORLD, link, frame, np.array([1.0, 0.0, 0.0]),
                  origin="idiom_float")
    # The tree joints on the way from the chosen link to the ground turn round in
    # write_urdfplus, which walks the tree breadth first from the new root.
    return replace(mech, root=WORLD, links={WORLD: world, **mech.links},
                   link_frames={WORLD: np.eye(4), **mech.link_frames}, edges=(float_, *mech.edges, weld))


class NotApplicableError(ValueError):
    """The rewriting has nothing to rewrite in this mechanism."""


# ---------------------------------------------------------------------------- composition

Rewriting = Callable[[Mechanism, random.Random], Mechanism]

#: Every structural rewriting, by kind (the MJCF export is applied last, separately).
KINDS: dict[str, Rewriting] = {
    "ball_loop": ball_loop,
    "ball_revolutes": ball_revolutes,
    "ball_continuous": ball_continuous,
    "universal": universal,
    "contact_rpp": contact_rpp,
    "zero_mass": zero_mass,
    "cut_elsewhere": cut_elsewhere,
    "reroot": reroot,
}


def apply(text: str, steps: Iterable[str], seed: int, workdir: Path, mjcf: bool = False) -> Rewritten:
    """Apply rewritings in order (``NotApplicableError`` ones are skipped), then optionally export to MJCF.

    Raises:
        NotApplicableError: None of the steps applies (nothing would be tested).
    """
    rng = random.Random(seed)
    mech = parse(text)
    done = []
    for step in steps:
        try:
            mech = KINDS[step](mech, rng)
        except NotApplicableError:
            continue
        done.append(step)
        mech = parse_back(mech)
    if mjcf:
        out = to_mjcf_text(mech, workdir)
        return replace(out, steps=(*done, "mjcf"))
    if not done:
        raise NotApplicableError(f"none of {list(steps)} applies")
    return Rewritten(write_urdfplus(mech), ".urdf", canonical(mech), tuple(done))


def parse_back(mech: Mechanism) -> Mechanism:
    """The mechanism written and read again, keeping each joint's original name (a check of the writer)."""
    again = parse(write_urdfplus(mech))
    origin = {e.name: e.origin for e in mech.edges}
    return replace(again, root=mech.root, ground=mech.ground,
                   edges=tuple(replace(e, origin=origin[e.name]) for e in again.edges))
