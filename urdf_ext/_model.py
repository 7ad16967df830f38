"""The closed-loop model: a Pinocchio spanning tree plus loop joints and couplings."""

from __future__ import annotations

import copyreg
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from ._joint_types import freedom_labels, local_freedoms

__all__ = ["Body", "ClosedLoopModel", "Coupling", "LoopJoint", "TreeJoint"]


def read_only_mapping(items: dict[Any, Any]) -> MappingProxyType[Any, Any]:
    """``MappingProxyType(items)``: what a pickled read-only mapping is read back as."""
    return MappingProxyType(items)


def _pickle_mapping(mapping: MappingProxyType[Any, Any]) -> tuple[Any, tuple[dict[Any, Any]]]:
    return read_only_mapping, (dict(mapping),)


# Models and results hold read-only mappings: pickled as the mapping they show.
copyreg.pickle(MappingProxyType, _pickle_mapping)


def readonly(array: np.ndarray) -> np.ndarray:
    """A read-only float copy of ``array``."""
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class Body:
    """A node of the coupling graph: one rigid body of the spanning tree.

    Attributes:
        index: Pinocchio joint index whose body this is (0 is the ground).
        name: Name of the body's first URDF link.
        links: URDF links rigidly attached in it (fixed joints are merged).
    """

    index: int
    name: str
    links: tuple[str, ...]


@dataclass(frozen=True)
class TreeJoint:
    """An edge of the spanning tree, possibly a compound of several Pinocchio joints.

    Attributes:
        name: Joint name (the chain's name for a folded compound joint).
        kind: ``revolute``, ``prismatic``, ``helical``, ``floating``, ``planar``, ``spherical``,
            ``universal``, ``cylindrical`` or ``compound``.
        joints: Pinocchio joint indices of the chain, parent side first.
        parent: Body index of the parent node.
        child: Body index of the child node.
        freedom_names: One name per freedom, in Pinocchio's velocity order.
    """

    name: str
    kind: str
    joints: tuple[int, ...]
    parent: int
    child: int
    freedom_names: tuple[str, ...]


@dataclass(frozen=True)
class LoopJoint:
    """A loop-closure joint (a chord of the coupling graph).

    The loop-joint frame is the predecessor's origin frame; both origin frames coincide
    when the mechanism is assembled. Freedoms are the motion of the successor relative
    to the predecessor.

    Attributes:
        name: Loop name.
        kind: Loop type (see :data:`urdf_ext.LOOP_TYPES`).
        predecessor: Predecessor link name.
        successor: Successor link name.
        predecessor_body: Body index of the predecessor.
        successor_body: Body index of the successor.
        predecessor_frame: 4×4 placement of the loop frame in the predecessor link frame [m].
        successor_frame: 4×4 placement of the successor frame in the successor link frame [m].
        axis: Unit axis in the loop frame.
        axis2: Second unit axis (universal), else ``None``.
        pitch: Helical pitch [m/rad].
        line: Source line of the element, if known.
        role: ``loop`` for a loop joint, ``contact`` for a ground contact (its loop
            frame has z along the contact normal).
    """

    name: str
    kind: str
    predecessor: str
    successor: str
    predecessor_body: int
    successor_body: int
    predecessor_frame: np.ndarray
    successor_frame: np.ndarray
    axis: np.ndarray
    axis2: np.ndarray | None = None
    pitch: float = 0.0
    line: int | None = None
    role: str = "loop"

    @property
    def local_freedoms(self) -> np.ndarray:
        """Unit twists (6, f) of the freedoms in the loop frame, ``[ω; v]``."""
        return local_freedoms(self.kind, self.axis, self.axis2, self.pitch)

    @property
    def freedom_names(self) -> tuple[str, ...]:
        """One name per freedom: the loop name, or ``loop:label`` for several."""
        labels = freedom_labels(self.kind)
        if len(labels) == 1:
            return (self.name,)
        return tuple(f"{self.name}:{label}" for label in labels)


@dataclass(frozen=True)
class Coupling:
    """A velocity ratio between two one-freedom tree joints: ``q̇_successor = ratio · q̇_predecessor``.

    Attributes:
        name: Coupling name.
        predecessor_joint: Pinocchio joint index leading to the predecessor link.
        successor_joint: Pinocchio joint index leading to the successor link.
        ratio: Velocity ratio [-].
    """

    name: str
    predecessor_joint: int
    successor_joint: int
    ratio: float


@dataclass(frozen=True, eq=False)
class ClosedLoopModel:
    """A mechanism: Pinocchio spanning tree, loop joints, couplings, declared flags.

    Attributes:
        name: Robot name.
        source: File the model was read from, named as the caller gave it
            (:func:`mechscrew.load`: the path as given, ``model:NAME``, ``robot:NAME``).
        tree: Pinocchio model of the spanning tree (loops removed), a
            :class:`~urdf_ext.SpanningTree`: its ``createData`` is kinematics-only above
            :data:`~urdf_ext.LEAN_DATA_NV` freedoms (Pinocchio's own Data is nv³ in size).
        bodies: Nodes of the coupling graph; ``bodies[0]`` is the ground.
        tree_joints: Tree edges, compound joints folded.
        loops: Loop joints (chords).
        couplings: Coupling equations.
        independent: Declared independent (actuated) flag per joint name.
        q_ref: Reference configuration (Pinocchio ``nq`` vector, read-only).
        expectations: Expected results declared in the file (``mechscrew:expect``),
            one mapping of attribute → value per element.
        warnings: Non-fatal remarks made while reading.
        base_reason: Why the base is fixed or floating when the file's format decides it
            rather than the caller (``"SDFormat: no joint to world"``), else empty.
        file: The file read, when ``source`` names it another way (``robot:cassie``), else
            empty: ``source`` is the file.
    """

    name: str
    source: str
    tree: Any
    bodies: tuple[Body, ...]
    tree_joints: tuple[TreeJoint, ...]
    loops: tuple[LoopJoint, ...]
    couplings: tuple[Coupling, ...] = ()
    independent: Mapping[str, bool] = field(default_factory=lambda: MappingProxyType({}))
    q_ref: np.ndarray = field(default_factory=lambda: readonly(np.zeros(0)))
    expectations: tuple[Mapping[str, str], ...] = ()
    warnings: tuple[str, ...] = ()
    base_reason: str = ""
    file: str = ""

    @property
    def floating_base(self) -> bool:
        """Whether a free-flyer joint carries a body on the ground."""
        return any(tj.kind == "floating" and tj.parent == 0 for tj in self.tree_joints)

    @property
    def base(self) -> str:
        """``fixed`` or ``floating``, with the reason when the file decided it."""
        kind = "floating" if self.floating_base else "fixed"
        return f"{kind} ({self.base_reason})" if self.base_reason else kind

    def body_of_link(self, link: str) -> int:
        """Body index holding URDF link ``link``.

        Raises:
            KeyError: Unknown link.
        """
        for body in self.bodies:
            if link in body.links:
                return body.index
        raise KeyError(link)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of every edge: tree joints then loops."""
        return tuple(j.name for j in self.tree_joints) + tuple(lp.name for lp in self.loops)
