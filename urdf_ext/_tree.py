"""The Pinocchio spanning tree, with a ``Data`` that stays linear in size on big trees.

Pinocchio 4.1's ``Model.createData`` allocates, whatever the tree's shape, four
second-order derivative tensors of nv × nv × nv doubles (``d2tau_dqdq``, ``d2tau_dvdv``,
``d2tau_dqdv``, ``d2tau_dadq``), a dozen nv × nv matrices (``M``, ``Minv``, ``C``,
``dtau_dq`` …) and an nv × 10·njoints torque regressor, and the Python binding copies
the result once more: 0.9 GB at nv = 200, 4 GB at nv = 400, 15 GB at nv = 768 (256
four-bars). Kinematics (placements, joint Jacobians, frame placements) needs none of
them. :class:`SpanningTree` is a ``pin.Model`` whose ``createData`` gives Pinocchio's
own ``Data`` on small trees and, above :data:`LEAN_DATA_NV` freedoms, a kinematics-only
``Data``: every per-joint and per-frame vector and every 6 × nv matrix sized, the nv²
and nv³ fields empty. Forward kinematics, joint and frame Jacobians and frame
placements work on it; dynamics algorithms (CRBA, ABA, RNEA and their derivatives,
regressors, constrained dynamics) must not be called with it.

Pinocchio's URDF builder recurses once per tree level on the calling thread's stack and
crashes (a segmentation fault) between 3,000 and 4,000 levels on an 8 MB stack; it runs
here on a thread with a larger stack, and trees deeper or bigger than the limits below
are refused before Pinocchio sees them.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from ._lazy import lazy_module

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["LEAN_DATA_NV", "MAX_TREE_DEPTH", "MAX_TREE_LINKS", "kinematics_data", "on_big_stack", "spanning_tree"]

#: Above this many freedoms ``SpanningTree.createData`` gives a kinematics-only Data.
LEAN_DATA_NV = 96
#: Deepest tree read (levels below the root). Pinocchio's model stores each joint's
#: supporting path (``supports``, ``subtrees``, ``span_indexes``): O(depth²) memory,
#: 0.35 GB at 5,000 levels.
MAX_TREE_DEPTH = 5_000
#: Most links read. Pinocchio keeps an njoints × nv sparsity pattern and resizes all of
#: it on every joint added: O(n²) memory and time.
MAX_TREE_LINKS = 10_000
#: Stack of the thread that runs Pinocchio's recursive builders [bytes]: about 2.5 kB per
#: tree level are used (8 MB crash between 3,000 and 4,000 levels), so :data:`MAX_TREE_DEPTH`
#: levels fit five times over. Only the pages used are committed.
BUILDER_STACK = 64 * 2**20

_T = TypeVar("_T")


@functools.cache
def _spanning_tree_class() -> type:
    """``SpanningTree``, made on first use: subclassing ``pin.Model`` imports Pinocchio."""

    class SpanningTree(pin.Model):  # type: ignore[misc, name-defined]
        """A ``pin.Model`` whose ``createData`` stays linear in size on big trees (see the module)."""

        def createData(self) -> pin.Data:  # noqa: N802 - Pinocchio's name
            """Pinocchio's Data up to :data:`LEAN_DATA_NV` freedoms, a kinematics-only Data above."""
            if self.nv <= LEAN_DATA_NV:
                return pin.Model.createData(self)
            return kinematics_data(self)

        def __reduce__(self) -> tuple[Any, tuple[Any]]:
            """Pickled as Pinocchio's own Model (its serialisation), made a SpanningTree again when read."""
            return spanning_tree, (pin.Model(self),)

    return SpanningTree


def spanning_tree(model: pin.Model | None = None) -> Any:
    """A new (empty, or a copy of ``model``) ``SpanningTree``."""
    cls = _spanning_tree_class()
    return cls() if model is None else cls(model)


def __getattr__(name: str) -> Any:
    if name == "SpanningTree":
        return _spanning_tree_class()
    raise AttributeError(name)


def adopt(model: pin.Model) -> Any:
    """The same tree as a ``SpanningTree`` (one copy of ``model``)."""
    if isinstance(model, _spanning_tree_class()):
        return model
    return spanning_tree(model)


def _filled(template: Any, value: Any, count: int) -> Any:
    """A Pinocchio std::vector of the type of ``template`` holding ``count`` copies of ``value``."""
    out = type(template)()
    out.extend([value] * count)
    return out


def kinematics_data(model: pin.Model) -> pin.Data:
    """A Pinocchio ``Data`` for kinematics only: O(njoints + nframes + nv) memory.

    Sized like ``model.createData()`` for the fields that forward kinematics, joint and
    frame Jacobians and frame placements read and write; the nv × nv and nv³ fields of
    dynamics are left empty.
    """
    data = pin.Data()
    njoints, nframes, nv = int(model.njoints), int(model.nframes), int(model.nv)
    joints = type(data.joints)()
    for joint in model.joints:
        joints.append(joint.createData())
    data.joints = joints
    identity = pin.SE3.Identity()
    for name in ("oMi", "liMi", "iMf"):
        setattr(data, name, _filled(data.oMi, identity, njoints))
    data.oMf = _filled(data.oMf, identity, nframes)
    for name in ("a", "oa", "a_gf", "oa_gf", "v", "ov"):
        setattr(data, name, _filled(data.v, pin.Motion.Zero(), njoints))
    gravity = data.a_gf
    gravity[0] = -model.gravity
    data.a_gf = gravity
    for name in ("f", "of", "h", "oh"):
        setattr(data, name, _filled(data.f, pin.Force.Zero(), njoints))
    for name in ("com", "vcom", "acom"):
        setattr(data, name, _filled(data.com, np.zeros(3), njoints))
    data.mass = _filled(data.mass, -1.0, njoints)
    for name in ("J", "dJ", "Ag", "dAg"):
        setattr(data, name, np.zeros((6, nv)))
    data.Jcom = np.zeros((3, nv))
    data.q_in = np.asarray(pin.neutral(model))
    for name in ("v_in", "a_in", "tau_in", "tau", "nle", "g", "ddq"):
        setattr(data, name, np.zeros(nv))
    last_child = list(range(njoints))
    nv_subtree = [0] * njoints
    parents = [int(p) for p in model.parents]
    for j in range(njoints - 1, -1, -1):  # 0 included, as Pinocchio does (it doubles nvSubtree[0])
        parent = parents[j]
        last_child[parent] = max(last_child[parent], last_child[j])
        nv_subtree[j] += int(model.joints[j].nv)
        nv_subtree[parent] += nv_subtree[j]
    # Row bookkeeping that Jacobian look-ups walk (Data::computeParents_fromRow, no mimic joints).
    n_ext = int(model.nvExtended)
    parents_row, subtree_row, mimic_row = [-1] * n_ext, [-1] * n_ext, [-1] * n_ext
    start_row, end_row, to_v = [-1] * n_ext, [-1] * n_ext, [-1] * n_ext
    idx_v, nv_ext, idx_ext = list(model.idx_vs), list(model.nvExtendeds), list(model.idx_vExtendeds)
    for j in range(1, njoints):
        parent, first, width = parents[j], int(idx_ext[j]), int(nv_ext[j])
        parents_row[first] = int(idx_ext[parent]) + int(nv_ext[parent]) - 1 if parent > 0 else -1
        subtree_row[first] = nv_subtree[j]
        start_row[int(idx_v[j])], end_row[int(idx_v[j])] = int(idx_v[j]), int(idx_v[j]) + width - 1
        to_v[first] = int(idx_v[j])
        for row in range(1, width):
            parents_row[first + row] = mimic_row[first + row] = first + row - 1
            subtree_row[first + row] = nv_subtree[j] - row
            start_row[first + row], end_row[first + row] = start_row[first], end_row[first]
            to_v[first + row] = to_v[first] + row
    for name, values in (
        ("lastChild", last_child), ("nvSubtree", nv_subtree), ("parents_fromRow", parents_row),
        ("non_mimic_parents_fromRow", parents_row), ("mimic_parents_fromRow", mimic_row),
        ("nvSubtree_fromRow", subtree_row), ("start_idx_v_fromRow", start_row), ("end_idx_v_fromRow", end_row),
        ("idx_vExtended_to_idx_v_fromRow", to_v),
    ):
        vector = type(getattr(data, name))()
        vector.extend(values)
        setattr(data, name, vector)
    return data


def on_big_stack(function: Callable[[], _T]) -> _T:
    """Run ``function`` on a thread with a :data:`BUILDER_STACK` stack; return or raise what it does."""
    result: list[_T] = []
    error: list[BaseException] = []

    def run() -> None:
        try:
            result.append(function())
        except BaseException as err:  # re-raised on the calling thread
            error.append(err)

    with _STACK_LOCK:  # the stack size is process-wide: set it for this thread only
        previous = threading.stack_size(BUILDER_STACK)
        try:
            thread = threading.Thread(target=run, name="pinocchio-builder")
            thread.start()
        finally:
            threading.stack_size(previous)
    thread.join()
    if error:
        raise error[0]
    return result[0]


_STACK_LOCK = threading.Lock()
