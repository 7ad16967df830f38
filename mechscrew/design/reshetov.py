"""Reshetov's table method (the dissertation, section 3.1): a count that explains.

Per loop, count the rotations R and translations T the loop's joints allow about and
along each axis x, y, z. A loop closes without prestress when all six are present; a
missing translation can be supplied by an extra rotation about a perpendicular axis (the
links swing), but missing rotations cannot be supplied. What stays missing is the number
of redundant constraints; what stays extra is the loop's mobility. A joint shared by two
loops is counted in one of them only (the first whose circuit contains it).

The method only applies when every joint axis is parallel to a frame axis; for skew
axes (Bennett's linkage) it declines instead of guessing. It ignores where axes are, so
it is a cross-check of the Davies result, not a replacement.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.davies.graph import coupling_graph
from urdf_ext import ClosedLoopModel

__all__ = ["LoopTable", "ReshetovResult", "reshetov"]

_AXES = "xyz"


@dataclass(frozen=True)
class LoopTable:
    """One loop's row of the table.

    Attributes:
        joints: Joints counted in this loop.
        rotations: Rotations about x, y, z.
        translations: Translations along x, y, z.
        replaced: (rotation axis, missing translation axis) of each replacement.
        missing: Freedoms still missing (``Rx``, ``Tz``, ...): the redundant constraints.
        mobility: Extra freedoms left after the replacements.
    """

    joints: tuple[str, ...]
    rotations: tuple[int, int, int]
    translations: tuple[int, int, int]
    replaced: tuple[tuple[str, str], ...]
    missing: tuple[str, ...]
    mobility: int


@dataclass(frozen=True)
class ReshetovResult:
    """The table method's verdict and how it compares with the Davies analysis.

    Attributes:
        applies: Whether every axis is parallel to a frame axis.
        reason: Why the method declines, when it does.
        loops: One table per loop.
        redundant_constraints: Total missing freedoms.
        mobility: Total extra freedoms.
        davies: The Davies analysis at the same pose.
        agrees: Whether both give the same redundant constraints and net freedom.
    """

    applies: bool
    reason: str
    loops: tuple[LoopTable, ...]
    redundant_constraints: int
    mobility: int
    davies: Analysis
    agrees: bool | None


def _axis_index(direction: np.ndarray) -> int | None:
    d = direction / np.linalg.norm(direction)
    for i in range(3):
        if abs(abs(d[i]) - 1.0) < 1e-9:
            return i
    return None


def _solve(rotations: list[int], translations: list[int]) -> tuple[list[tuple[str, str]], list[str], int]:
    """Best replacement of missing translations by extra perpendicular rotations."""
    missing_t = [a for a in range(3) if translations[a] == 0]
    extras = [max(r - 1, 0) for r in rotations]
    best: tuple[int, list[tuple[int, int]]] = (-1, [])
    # At most three missing translations: try every assignment to a perpendicular axis.
    for choice in itertools.product(*[[None, *[b for b in range(3) if b != a]] for a in missing_t]):
        use = [0, 0, 0]
        pairs = []
        for a, b in zip(missing_t, choice, strict=True):
            if b is not None:
                use[b] += 1
                pairs.append((b, a))
        if all(use[b] <= extras[b] for b in range(3)) and len(pairs) > best[0]:
            best = (len(pairs), pairs)
    pairs = best[1]
    filled = {a for _, a in pairs}
    missing = [f"R{_AXES[a]}" for a in range(3) if rotations[a] == 0]
    missing += [f"T{_AXES[a]}" for a in missing_t if a not in filled]
    used = [sum(1 for b, _ in pairs if b == axis) for axis in range(3)]
    mobility = sum(extras[b] - used[b] for b in range(3)) + sum(max(t - 1, 0) for t in translations)
    return [(f"R{_AXES[b]}", f"T{_AXES[a]}") for b, a in pairs], missing, mobility


def reshetov(model: ClosedLoopModel, q: np.ndarray | None = None) -> ReshetovResult:
    """Reshetov's table for a mechanism whose axes are aligned with the world frame."""
    davies = analyse(model, q, close_reference=True)
    pose = kinematics.set_joint_values(model, model.q_ref, dict(davies.configuration))
    js = kinematics.screws(model, pose)
    graph = coupling_graph(model)
    n_edges = len(graph.edge_names)
    counts: list[tuple[list[int], list[int]]] = []
    for e in range(n_edges):
        rot, tra = [0, 0, 0], [0, 0, 0]
        for f in np.flatnonzero(js.freedom_edge == e):
            twist = js.twists[0][:, f]
            omega = twist[:3]
            if np.linalg.norm(omega) > 1e-9:
                axis = _axis_index(omega)
                target = rot
            else:
                axis = _axis_index(twist[3:])
                target = tra
            if axis is None:
                reason = (f"joint {graph.edge_names[e]} has an axis that is not parallel to x, y or z (skew axes): "
                          "the table method does not apply")
                return ReshetovResult(False, reason, (), 0, 0, davies, None)
            target[axis] += 1
        counts.append((rot, tra))
    taken: set[int] = set()
    tables = []
    for c in range(graph.n_loops):
        members = [e for e in np.flatnonzero(np.abs(graph.circuit[c]) > 0) if int(e) not in taken]
        taken |= {int(e) for e in members}
        rot = [sum(counts[e][0][a] for e in members) for a in range(3)]
        tra = [sum(counts[e][1][a] for e in members) for a in range(3)]
        replaced, missing, mobility = _solve(rot, tra)
        tables.append(LoopTable(tuple(graph.edge_names[e] for e in members), (rot[0], rot[1], rot[2]),
                                (tra[0], tra[1], tra[2]), tuple(replaced), tuple(missing), mobility))
    # Joints in no loop add their freedoms to the mobility (a chain hanging off the loops).
    free = sum(sum(counts[e][0]) + sum(counts[e][1]) for e in range(n_edges) if e not in taken)
    redundant = sum(len(t.missing) for t in tables)
    mobility = sum(t.mobility for t in tables) + free
    local = davies.local.counts
    agrees = redundant == local.redundant_constraints and mobility == local.net_freedom
    return ReshetovResult(True, "", tuple(tables), redundant, mobility, davies, agrees)
