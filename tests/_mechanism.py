"""A URDF+ mechanism as placed edges, for the idiom rewritings of :mod:`tests._idioms`.

Every URDF joint and every loop is an :class:`Edge` with its frame in the world at the
reference pose, so that a rewriting only rearranges edges and links; a :class:`Mechanism`
holds them with the links. The geometry helpers below place and print frames and axes.
:mod:`tests._mechanism_text` reads and writes URDF+ text, :mod:`tests._chains` groups
tree joints into the compound joints they make.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

import urdf_ext

__all__ = [
    "ONE_FREEDOM",
    "WORLD",
    "Edge",
    "Mechanism",
    "inverse",
    "number",
    "origin_element",
    "perpendicular",
    "quaternion",
    "unit",
    "world_axis",
    "xyz",
]

#: One-freedom URDF joints: the only ones a chain through massless links is made of.
ONE_FREEDOM = ("revolute", "continuous", "prismatic")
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


def origin_element(t: np.ndarray, tag: str = "origin") -> etree._Element:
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


