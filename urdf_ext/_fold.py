"""Folding of revolute/prismatic chains through massless, geometry-free links.

Real URDFs build spherical, universal, cylindrical and planar joints from chains of
one-freedom joints through dummy links. Those links are joint internals: the chain becomes
one edge of the coupling graph, with all the chain's freedoms.

A one-freedom joint is one freedom, not one coordinate: URDF's ``continuous`` joint is
Pinocchio's unbounded revolute, with two coordinates (cos, sin) for its one freedom, and
it folds like a ``revolute`` one.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from ._lazy import lazy_module
from ._model import TreeJoint

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

_PINOCCHIO_FLOATING_LABELS = ("tx", "ty", "tz", "rx", "ry", "rz")
_PINOCCHIO_PLANAR_LABELS = ("tx", "ty", "rz")

#: Pinocchio joint models a chain folds through: revolute (bounded: nq 1; unbounded, URDF's
#: ``continuous``: nq 2) and prismatic, one freedom (nv 1) each. Helical joints never fold.
_CHAINABLE = re.compile(
    r"JointModel(?:R[XYZ]|RUB[XYZ]|P[XYZ]|RevoluteUnaligned|RevoluteUnboundedUnaligned|PrismaticUnaligned)"
)

#: Tolerance [-] on unit directions (cosines of angles, a turn's rate), and on the lines'
#: common point relative to the model's size.
_TOL = 1e-9


def chainable(joint: pin.JointModel) -> bool:
    """Whether a Pinocchio joint is a revolute (bounded or not) or prismatic joint of one freedom."""
    return joint.nv == 1 and _CHAINABLE.fullmatch(joint.shortname()) is not None


def massless_link(element: etree._Element) -> bool:
    """Whether a URDF ``<link>`` has neither mass nor visual/collision geometry."""
    for sub in element:
        tag = sub.tag if isinstance(sub.tag, str) else ""
        if tag in ("visual", "collision"):
            return False
        if tag == "inertial":
            mass = sub.find("mass")
            if mass is not None and float(mass.get("value", "0") or 0.0) > 0.0:
                return False
    return True


def _axis_line(twist_vw: np.ndarray) -> tuple[str, np.ndarray, np.ndarray]:
    """Kind (``r`` or ``p``), direction and a point of a one-freedom Pinocchio column [v; ω]."""
    v, w = twist_vw[:3], twist_vw[3:]
    if np.linalg.norm(w) > _TOL:
        return "r", w / np.linalg.norm(w), np.cross(w, v) / (w @ w)
    return "p", v / np.linalg.norm(v), np.zeros(3)


def _perpendicular(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two unit directions are at right angles."""
    return abs(float(a @ b)) < _TOL


def _concurrent(lines: list[tuple[np.ndarray, np.ndarray]], scale: float) -> bool:
    """Whether the lines (direction, point) pass through one common point."""
    rows, rhs = [], []
    for direction, point in lines:
        projector = np.eye(3) - np.outer(direction, direction)
        rows.append(projector)
        rhs.append(projector @ point)
    a, b = np.vstack(rows), np.concatenate(rhs)
    x, *_ = np.linalg.lstsq(a, b, rcond=None)
    return bool(np.linalg.norm(a @ x - b) <= _TOL * max(scale, 1.0))


def classify(columns: list[np.ndarray], scale: float) -> str:
    """Name of the joint formed by a chain of one-freedom columns ([v; ω], world frame).

    Three concurrent independent revolutes are ``spherical``, two ``universal``; a
    revolute and a prismatic along its axis (either order) ``cylindrical``; a revolute and
    two prismatics (any order) sliding at right angles to each other and to the revolute's
    axis ``planar`` (the axis is the plane's normal). Anything else is ``compound``.

    Args:
        columns: The chain's one-freedom twists, Pinocchio's ``[v; ω]`` [m/s; rad/s].
        scale: Size of the model [m], for the concurrency test.
    """
    lines = [_axis_line(c) for c in columns]
    kinds = "".join(k for k, _, _ in lines)
    dirs = np.array([d for _, d, _ in lines])
    independent = np.linalg.matrix_rank(dirs, tol=_TOL) == len(lines)
    revolute_lines = [(d, p) for k, d, p in lines if k == "r"]
    if kinds in ("rr", "rrr") and independent and _concurrent(revolute_lines, scale):
        return "universal" if kinds == "rr" else "spherical"
    rotations = [d for k, d, _ in lines if k == "r"]
    slides = [d for k, d, _ in lines if k == "p"]
    if len(rotations) == 1 and len(slides) == 1 and abs(abs(float(rotations[0] @ slides[0])) - 1.0) < _TOL:
        return "cylindrical"
    if len(rotations) == 1 and len(slides) == 2 and all(
            _perpendicular(a, b) for a, b in ((slides[0], slides[1]), (rotations[0], slides[0]),
                                              (rotations[0], slides[1]))):
        return "planar"
    return "compound"


_SEPARATORS = "_-.:/ "


def chain_name(names: list[str], taken: set[str]) -> str:
    """The folded joint's name: the words its joints' names share (``S1`` of ``S1_rx``,
    ``S1_ry``, ``S1_rz``; never a word cut short, such as ``S1_r``), or their names joined by +."""
    prefix = os.path.commonprefix(names)
    if any(len(n) > len(prefix) and prefix and prefix[-1] not in _SEPARATORS and n[len(prefix)] not in _SEPARATORS
           for n in names):
        cut = max(prefix.rfind(c) for c in _SEPARATORS)
        prefix = prefix[:cut] if cut > 0 else ""
    prefix = prefix.rstrip(_SEPARATORS)
    if prefix and prefix not in taken:
        return prefix
    return "+".join(names)


def fold_tree(
    tree: pin.Model,
    data: pin.Data,
    massless: Callable[[str], bool],
    body_links: dict[int, list[str]],
    referenced: set[int],
) -> tuple[TreeJoint, ...]:
    """Tree edges with compound joints folded.

    A body is a joint internal, and its joint and its only child's joint one chain, when
    every link of it is massless, no loop or coupling holds it, and both joints are
    revolute (``revolute`` or ``continuous``) or prismatic (:func:`chainable`).

    Args:
        tree: Pinocchio model of the spanning tree.
        data: Its data after forward kinematics at the reference configuration.
        massless: Whether a link (by name) is massless and geometry-free.
        body_links: URDF links of each body (by Pinocchio joint index).
        referenced: Bodies that loops or couplings attach to (never folded away).
    """
    children: dict[int, list[int]] = {}
    for j in range(1, tree.njoints):
        children.setdefault(int(tree.parents[j]), []).append(j)

    def internal(body: int) -> bool:
        if body == 0 or body in referenced or len(children.get(body, [])) != 1:
            return False
        if not chainable(tree.joints[body]) or not chainable(tree.joints[children[body][0]]):
            return False
        return all(massless(link) for link in body_links.get(body, []))

    q = pin.neutral(tree)
    jacobian = np.asarray(pin.computeJointJacobians(tree, data, q)).reshape(6, -1)
    centres = np.array([data.oMi[j].translation for j in range(tree.njoints)])
    scale = float(np.sqrt(np.mean(np.sum((centres - centres.mean(0)) ** 2, axis=1)))) or 1.0
    taken = set(tree.names)
    edges: list[TreeJoint] = []
    for j in range(1, tree.njoints):
        if internal(j):
            continue
        chain = [j]
        parent = int(tree.parents[j])
        while parent != 0 and internal(parent):
            chain.insert(0, parent)
            parent = int(tree.parents[parent])
        names = [tree.names[c] for c in chain]
        if len(chain) == 1:
            joint = tree.joints[j]
            short = joint.shortname()
            if "FreeFlyer" in short:
                kind, labels = "floating", tuple(f"{names[0]}:{lab}" for lab in _PINOCCHIO_FLOATING_LABELS)
            elif "Planar" in short:
                kind, labels = "planar", tuple(f"{names[0]}:{lab}" for lab in _PINOCCHIO_PLANAR_LABELS)
            elif "Helical" in short:
                kind, labels = "helical", (names[0],)
            elif "Spherical" in short:
                kind, labels = "spherical", tuple(f"{names[0]}:{lab}" for lab in ("rx", "ry", "rz"))
            elif joint.nv == 1:
                column = np.asarray(jacobian[:, joint.idx_v])
                kind = "revolute" if _axis_line(column)[0] == "r" else "prismatic"
                labels = (names[0],)
            else:
                parts = names[0].split("+")
                kind = "compound"
                labels = tuple(parts) if len(parts) == joint.nv else tuple(
                    f"{names[0]}:{k + 1}" for k in range(joint.nv))
            edges.append(TreeJoint(names[0], kind, (j,), parent, j, labels))
            continue
        columns = [np.asarray(jacobian[:, tree.joints[c].idx_v]) for c in chain]
        kind = classify(columns, scale)
        edges.append(TreeJoint(chain_name(names, taken), kind, tuple(chain), parent, j, tuple(names)))
    return tuple(edges)
