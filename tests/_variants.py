"""The same mechanism written otherwise, for the invariance tests: in other units, moved in
the world, under other names, in another order.

Each variation is a pure function on :class:`~urdf_ext.writer.MechanismSpec` values (the
writer knows none of them), but the element order, which :func:`shuffled_text` draws for a
whole document.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np
from lxml import etree

from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus, xml_text

Vector = tuple[float, float, float]


def rigid_motion(seed: int) -> np.ndarray:
    """A random rigid placement (4 × 4): a proper rotation and a translation of a few metres."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = q, rng.normal(scale=3.0, size=3)
    return out


def _vector(v: np.ndarray) -> Vector:
    return (float(v[0]), float(v[1]), float(v[2]))


def scaled(spec: MechanismSpec, factor: float) -> MechanismSpec:
    """``spec`` with every length multiplied by ``factor`` [-]: joint positions and helical pitches."""
    return replace(spec, joints=tuple(
        replace(j, position=_vector(np.asarray(j.position, dtype=float) * factor), pitch=j.pitch * factor)
        for j in spec.joints))


def moved(spec: MechanismSpec, transform: np.ndarray) -> MechanismSpec:
    """``spec`` moved as one rigid body by the 4 × 4 rigid ``transform`` (rotation, translation [m]):
    positions placed, axes turned."""
    rotation, translation = np.asarray(transform, dtype=float)[:3, :3], np.asarray(transform, dtype=float)[:3, 3]

    def turned(axis: Vector) -> Vector:
        return _vector(rotation @ np.asarray(axis, dtype=float))

    return replace(spec, joints=tuple(
        replace(j, position=_vector(rotation @ np.asarray(j.position, dtype=float) + translation),
                axis=turned(j.axis), axis2=None if j.axis2 is None else turned(j.axis2))
        for j in spec.joints))


def renamed(spec: MechanismSpec, names: Mapping[str, str]) -> MechanismSpec:
    """``spec`` with its links, joints and couplings renamed (old → new; others keep their
    names) wherever they are named. The mechanism's own name and its expectations stay."""

    def n(name: str) -> str:
        return names.get(name, name)

    def joint(j: JointSpec) -> JointSpec:
        return replace(j, name=n(j.name), parent=n(j.parent), child=n(j.child))

    return replace(
        spec, links=tuple(n(link) for link in spec.links), joints=tuple(joint(j) for j in spec.joints),
        couplings=tuple(replace(c, name=n(c.name), predecessor=n(c.predecessor), successor=n(c.successor))
                        for c in spec.couplings))


def shuffled_text(spec: MechanismSpec, seed: int, *, root: str | None = None, chords: Sequence[str] = ()) -> str:
    """``spec`` written by :func:`~urdf_ext.writer.to_urdfplus` in an order drawn from ``seed``.

    The joints are listed in another order (the writer's spanning-tree search meets them in
    it, so the tree and the loops can change), so are the links, and then every element of
    the document but the expectations is placed anywhere: a joint can come before its links,
    a loop before the tree.

    Args:
        spec: The mechanism.
        seed: Seed of the permutations.
        root: Link at the root of the tree (default the ground, ``spec.links[0]``).
        chords: Joints that must be loops.

    Returns:
        The URDF+ document.
    """
    rng = random.Random(seed)
    joints, links = list(spec.joints), list(spec.links)
    rng.shuffle(joints)
    rng.shuffle(links)
    text = to_urdfplus(replace(spec, links=tuple(links), joints=tuple(joints)), root=root or spec.ground,
                       chords=chords)
    robot = etree.fromstring(text)
    children = list(robot)
    body = children[len(spec.expectations):]
    rng.shuffle(body)
    for child in body:
        robot.remove(child)
    for k, child in enumerate(body):
        robot.append(child)
        child.tail = "\n  " if k < len(body) - 1 else "\n"
    return xml_text(robot) + "\n"
