"""The kinematics context of one model: everything computed once per model, and one Pinocchio ``Data``.

A :class:`Context` holds the model's ``pin.Model`` and a ``pin.Data`` of its own, the joint
layout (:func:`~mechscrew.kinematics.layout.joint_slots`), the screw layout, the
characteristic length and centre, which velocity coordinates translate, and each loop's
constrained rows. Pinocchio writes its results into the ``Data``, so a context is used by
one thread at a time: :func:`context_of` keeps one context per model *and thread* (the
model-wide tables are computed once and shared, each thread gets its own ``Data``), and a
context pickled to another process (a Dask worker) arrives as a fresh one built there.
"""

from __future__ import annotations

import ctypes
import operator
import threading
from collections import OrderedDict
from dataclasses import dataclass, replace
from functools import lru_cache
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew.kinematics.layout import JointSlot, ScrewLayout, joint_slots, screw_layout
from mechscrew.utils import TRANSLATION, UNIT_RANK, readonly
from urdf_ext import ClosedLoopModel, LoopJoint, lazy_module

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["CACHED_MODELS", "READS_PER_COPY", "SUBGROUP", "Context", "LoopRows", "characteristic_centre",
           "characteristic_length", "context_of", "pin", "workspace"]

#: Joint centres spread less than this [m] give no characteristic length (1 m is taken instead).
_NO_SIZE = 1e-12

#: Loop kinds whose relative motions form a subgroup: closed exactly where log6 of the
#: relative placement lies in their freedoms.
SUBGROUP = frozenset({"fixed", "revolute", "continuous", "prismatic", "helical", "cylindrical", "spherical",
                      "planar"})

#: Reading one joint placement by index from Pinocchio's ``data.oMi`` costs about as much as
#: copying this many of them out at once (``tolist``): the cheaper of the two is taken.
READS_PER_COPY = 15

#: Doubles of one ``pin.SE3`` in Pinocchio's ``data.oMi``: its rotation (column-major), then its translation.
SE3_DOUBLES = 12

#: Contexts kept per thread (the least recently used beyond this are dropped).
CACHED_MODELS = 64


@dataclass(frozen=True, eq=False)
class LoopRows:
    """Each loop's constrained rows, made once per model.

    Attributes:
        projectors: Per loop, orthonormal rows on Pinocchio's ``[v; ω]`` spanning its
            constrained motions, lengths scaled by the characteristic length (``[v/L; ω]``).
        subgroup_classes: The loops of the subgroup kinds by number of constrained rows c:
            (loops (m,), their rows unscaled (m, c, 6), in ``[p; θ]`` order).
        couplings: (K, nv) each coupling's equation on the tree velocity: successor − ratio · predecessor.
    """

    projectors: tuple[np.ndarray, ...]
    subgroup_classes: tuple[tuple[np.ndarray, np.ndarray], ...]
    couplings: np.ndarray


def _constrained_rows(loop: LoopJoint, length: float) -> np.ndarray:
    """Orthonormal rows (in Pinocchio's [v/L; ω] order) spanning the loop's constrained motions."""
    local = np.array(loop.local_freedoms)
    local[3:] /= length
    free = np.vstack([local[3:], local[:3]])  # [v; ω]
    if free.shape[1] == 0:
        return np.eye(6)
    u, sigma, _ = np.linalg.svd(free)
    r = int(np.sum(sigma > UNIT_RANK))
    return u[:, r:].T


def _loop_rows(model: ClosedLoopModel, length: float) -> LoopRows:
    scale = np.diag([1 / length] * 3 + [1.0] * 3)
    projectors = tuple(_constrained_rows(loop, length) @ scale for loop in model.loops)
    unit = {i: _constrained_rows(loop, 1.0) for i, loop in enumerate(model.loops)  # [v; ω] order, matching [p; θ]
            if loop.kind in SUBGROUP}
    classes: dict[int, list[int]] = {}
    for i, rows in unit.items():
        classes.setdefault(rows.shape[0], []).append(i)
    subgroup = tuple((readonly(np.array(loops, dtype=int), int), readonly(np.stack([unit[i] for i in loops])))
                     for loops in classes.values())
    tree = model.tree
    couplings = np.zeros((len(model.couplings), tree.nv))
    for k, coupling in enumerate(model.couplings):
        couplings[k, tree.joints[coupling.successor_joint].idx_v] = 1.0
        couplings[k, tree.joints[coupling.predecessor_joint].idx_v] -= coupling.ratio
    return LoopRows(projectors, subgroup, readonly(couplings))


@dataclass(frozen=True, eq=False)
class Context:
    """One model's kinematics tables and a Pinocchio ``Data`` of its own (see the module).

    Made by :func:`context_of`; :meth:`copy` gives another with the same tables and a new ``Data``.

    Attributes:
        model: The mechanism.
        data: Pinocchio's workspace for the tree. ``createData`` costs O(n²) (0.2 s for 200
            joints), far more than the kinematics themselves: made once per context.
        joints: Every tree joint's slot by name (the universe included).
        layout: Where each freedom's twist column and each loop frame come from.
        length: Characteristic length: RMS distance of the joint centres from their centroid
            at the reference pose [m] (1 when they coincide).
        centre: Centroid of the joint centres at the reference pose [m].
        translational: (nv,) whether each velocity coordinate is a translation (it turns nothing).
        rows: Each loop's constrained rows and the couplings' equations.
        placement_view: (njoints, 12) a live view of ``data.oMi``'s memory (each joint's rotation,
            column-major, then its translation), or None where Pinocchio's layout is not the one
            checked for (:func:`placement_view`; the placements are then read joint by joint).
    """

    model: ClosedLoopModel
    data: Any
    joints: MappingProxyType[str, JointSlot]
    layout: ScrewLayout
    length: float
    centre: np.ndarray
    translational: np.ndarray
    rows: LoopRows
    placement_view: np.ndarray | None

    @classmethod
    def build(cls, model: ClosedLoopModel) -> Context:
        """A new context: the tables computed, a new ``Data``."""
        tree = model.tree
        data = tree.createData()
        layout = screw_layout(model)
        q_ref = np.asarray(model.q_ref, dtype=float)
        jacobian = np.array(pin.computeJointJacobians(tree, data, q_ref)).reshape(6, -1)
        translational = readonly(np.linalg.norm(jacobian[3:], axis=0) < TRANSLATION, bool)
        view = placement_view(tree, data, q_ref)
        length, centre = _size(tree, data, view, layout, q_ref)
        return cls(model, data, joint_slots(tree), layout, length, centre, translational,
                   _loop_rows(model, length), view)

    def copy(self) -> Context:
        """The same tables with a new Pinocchio ``Data`` (for another thread)."""
        data = self.model.tree.createData()
        return replace(self, data=data, placement_view=placement_view(self.tree, data, np.asarray(self.model.q_ref)))

    def __reduce__(self) -> tuple[Any, tuple[ClosedLoopModel]]:
        """Pickled as its model: read back (in a Dask worker, say) as that process's own context."""
        return context_of, (self.model,)

    @property
    def tree(self) -> Any:
        """The model's spanning tree (Pinocchio ``Model``)."""
        return self.model.tree

    def slot(self, name: str) -> JointSlot:
        """The named tree joint's slot.

        Raises:
            KeyError: Unknown joint name.
        """
        return self.joints[name]

    def kinematics(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's joint Jacobians and frame placements at ``q`` (left in :attr:`data`);
        returns the (6, nv) world Jacobian, ``[v; ω]``."""
        jacobian = pin.computeJointJacobians(self.tree, self.data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.tree, self.data)
        return np.array(jacobian).reshape(6, -1)

    def placements(self, qs: np.ndarray, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio's world Jacobian (N, 6, nv), ``[v; ω]``, and the world placements (N, P + 1, 4, 4)
        of ``joints`` [m] at each configuration, the identity (the universe's) last: one
        ``computeJointJacobians`` per pose.

        The placements are read as Python objects, the dearest part of a small model's analysis:
        all joints copied out at once when that is cheaper than indexing the few that are needed
        (:data:`READS_PER_COPY`), or, through :attr:`placement_view`, copied out of Pinocchio's
        memory in one step per pose.
        """
        return _placements(self.tree, self.data, self.placement_view, qs, joints)


def placement_view(tree: Any, data: Any, q: np.ndarray) -> np.ndarray | None:
    """(njoints, 12) a view of the memory of ``data.oMi`` (Pinocchio's joint placements, stored
    one after the other: each rotation column-major, then its translation), or None.

    Pinocchio's bindings give each placement's rotation as a view into that memory. The view is
    taken only where that layout is found (12 doubles per joint, the rotation column-major) and
    checked live: after ``computeJointJacobians`` at ``q`` and at a configuration moved from it, it
    holds exactly each joint's ``homogeneous``. It stays valid while ``data`` lives (Pinocchio never
    resizes it), so the context that holds the Data holds the view.
    """
    n = int(tree.njoints)
    if n < 2:
        return None
    first, second = data.oMi[0].rotation, data.oMi[1].rotation
    if first.dtype != np.float64 or first.shape != (3, 3) or first.strides != (8, 24):
        return None
    address = int(first.__array_interface__["data"][0])
    if int(second.__array_interface__["data"][0]) - address != 8 * SE3_DOUBLES:
        return None
    view = np.ctypeslib.as_array((ctypes.c_double * (SE3_DOUBLES * n)).from_address(address)).reshape(n, SE3_DOUBLES)
    moved = pin.integrate(tree, q, np.full(tree.nv, 0.1))
    states = []
    for config in (moved, q):
        pin.computeJointJacobians(tree, data, np.asarray(config, dtype=float))
        expected = np.array([placement.homogeneous for placement in data.oMi.tolist()])
        if _homogeneous(view[None])[0].tobytes() != expected.tobytes():
            return None
        states.append(expected)
    return view if not np.array_equal(states[0], states[1]) else None


#: The identity placement as a row of :func:`placement_view`.
_IDENTITY = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


def _homogeneous(raw: np.ndarray) -> np.ndarray:
    """(N, P, 4, 4) placements of (N, P, 12) rows of :func:`placement_view`."""
    out = np.zeros((*raw.shape[:2], 4, 4))
    out[..., :3, :3] = np.swapaxes(raw[..., :9].reshape(*raw.shape[:2], 3, 3), -1, -2)
    out[..., :3, 3] = raw[..., 9:]
    out[..., 3, 3] = 1.0
    return out


def _placements(tree: Any, data: Any, view: np.ndarray | None, qs: np.ndarray, joints: list[int]
                ) -> tuple[np.ndarray, np.ndarray]:
    n = qs.shape[0]
    if view is not None:
        return _viewed(tree, data, view, qs, joints)
    jac = np.empty((n, 6, tree.nv))
    flat = tree.nv == 1
    compute = pin.computeJointJacobians
    homogeneous = operator.attrgetter("homogeneous")
    read: list[np.ndarray] = []
    identity = np.eye(4)
    copy_all = len(joints) * READS_PER_COPY >= tree.njoints
    for k in range(n):
        j = compute(tree, data, qs[k])
        jac[k] = j.reshape(6, 1) if flat else j
        if joints:
            o_mi = data.oMi.tolist() if copy_all else data.oMi
            read.extend(map(homogeneous, map(o_mi.__getitem__, joints)))
        read.append(identity)
    return jac, np.array(read).reshape(n, len(joints) + 1, 4, 4)


def _viewed(tree: Any, data: Any, view: np.ndarray, qs: np.ndarray, joints: list[int]
            ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_placements` through the view: each pose's placements copied out in one ``take``."""
    n = qs.shape[0]
    jac = np.empty((n, 6, tree.nv))
    flat = tree.nv == 1
    compute = pin.computeJointJacobians
    index = np.array(joints, dtype=np.intp)
    raw = np.empty((n, index.size + 1, SE3_DOUBLES))
    raw[:, -1] = _IDENTITY  # the universe's
    take = view.take
    for q, jac_k, raw_k in zip(qs, jac, raw[:, :-1], strict=True):
        j = compute(tree, data, q)
        jac_k[...] = j.reshape(6, 1) if flat else j
        take(index, 0, raw_k)
    return jac, _homogeneous(raw)


def loop_frames(layout: ScrewLayout, table: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each loop's frames (N, L, 4, 4) on its predecessor and successor sides [m], from the placements
    :meth:`Context.placements` read of ``layout.placement_joints`` (first) and the identity (last):
    each side's joint placement times its constant offset."""
    return (table[:, layout.predecessor_slot] @ layout.predecessor_offset,
            table[:, layout.successor_slot] @ layout.successor_offset)


def joint_centres(layout: ScrewLayout, table: np.ndarray, predecessor: np.ndarray) -> np.ndarray:
    """(N, E, 3) a point of each joint [m]: each tree joint's origin, from the placements
    :meth:`Context.placements` read of ``layout.placement_joints``, then ``layout.centre_joints``
    (and the identity, last), and each loop's predecessor frame origin (``predecessor``, :func:`loop_frames`)."""
    return np.concatenate([table[:, layout.placement_joints.size:-1, :3, 3], predecessor[:, :, :3, 3]], axis=1)


def _size(tree: Any, data: Any, view: np.ndarray | None, layout: ScrewLayout, q_ref: np.ndarray
          ) -> tuple[float, np.ndarray]:
    """The characteristic length [m] and centre [m]: the RMS distance of the joint centres (each tree
    joint's origin, each loop's predecessor frame) from their centroid, at the reference pose."""
    placed = layout.placement_joints
    joints = [int(j) for j in placed] + [int(j) for j in layout.centre_joints]
    _, table = _placements(tree, data, view, q_ref[None, :], joints)
    pred, _ = loop_frames(layout, table)
    centres = joint_centres(layout, table, pred)[0]
    if centres.shape[0] < 1:
        return 1.0, readonly(np.zeros(3))
    centroid = centres.mean(axis=0)
    rms = float(np.sqrt(np.mean(np.sum((centres - centroid) ** 2, axis=1))))
    return (rms if rms > _NO_SIZE else 1.0), readonly(centroid)


class _Entry:
    """A model's first context, handed to the first thread that asks; the others get copies."""

    def __init__(self, model: ClosedLoopModel) -> None:
        self.context = Context.build(model)
        self.taken = False


_LOCK = threading.Lock()
_THREADS = threading.local()


@lru_cache(maxsize=CACHED_MODELS)
def _entry(model: ClosedLoopModel) -> _Entry:
    return _Entry(model)


def context_of(model: ClosedLoopModel) -> Context:
    """This thread's context of ``model``: its tables computed once per model, its ``Data`` its own."""
    cache: OrderedDict[ClosedLoopModel, Context] | None = getattr(_THREADS, "contexts", None)
    if cache is None:
        cache = _THREADS.contexts = OrderedDict()
    found = cache.get(model)
    if found is not None:
        cache.move_to_end(model)
        return found
    with _LOCK:
        entry = _entry(model)
        first, entry.taken = not entry.taken, True
    found = entry.context if first else entry.context.copy()
    cache[model] = found
    if len(cache) > CACHED_MODELS:
        cache.popitem(last=False)
    return found


def workspace(model: ClosedLoopModel) -> Any:
    """This thread's Pinocchio ``Data`` of the model's tree (:attr:`Context.data`)."""
    return context_of(model).data


def characteristic_length(model: ClosedLoopModel) -> float:
    """RMS distance of the joint centres from their centroid at the reference pose [m]."""
    return context_of(model).length


def characteristic_centre(model: ClosedLoopModel) -> np.ndarray:
    """Centroid of the joint centres at the reference pose [m]: the origin twists are ranked at,
    so that moving the world frame changes no decision."""
    return context_of(model).centre
