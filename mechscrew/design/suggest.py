"""Self-aligning design suggestions: joint changes that remove every redundant constraint.

Reshetov's rule: add a freedom where it removes a redundant constraint, never where it
gives local mobility. :func:`suggest` searches joint upgrades (each joint to a pair
with more freedoms that contains its own: R → C, U, S, E (planar, normal along the axis);
P → C, E (normal across the axis); C → sphere-in-cylinder; U → S; S → sphere-in-cylinder;
E → point contact (the same normal); a weld → R, P, S, E; any support removed altogether) for
the smallest sets of changes (fewest added freedoms, then fewest joints) that bring C_N
to 0 while keeping the mobility (F_N − idle) and adding no idle freedom. Only joints
that carry a self-stress can relieve one, so only they are changed, and new axes are
taken from the wrenches they carry. Candidates are screened on the joint screws at the
pose (ranks only), then the best are rebuilt as mechanisms and checked by the full
analysis, locally and at generic nearby poses.

A floating base is the world of the mechanism: its free joint constrains nothing, so it
carries no self-stress and is never changed; its six freedoms are part of the mobility
that every suggestion keeps (fixing the base leaves C_N as it is and takes 6 from the
mobility, unless contacts or loops reach the world).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.davies.result import PoseResult
from mechscrew.design.rewrite import Change, JointGeometry, as_tuple, joint_geometry, rewritten_spec, unit
from mechscrew.design.screen import Screen
from mechscrew.io.output import plan, safe_stem, write_all
from urdf_ext import ClosedLoopModel
from urdf_ext.writer import to_urdfplus

__all__ = ["Change", "Suggestion", "Suggestions", "suggest"]

#: Upgrades of each joint kind (kinds of :data:`urdf_ext.LOOP_TYPES`, plus ``removed``).
UPGRADES: dict[str, tuple[str, ...]] = {
    "revolute": ("cylindrical", "universal", "spherical", "planar", "sphere_cylinder"),
    "continuous": ("cylindrical", "universal", "spherical", "planar", "sphere_cylinder"),
    "prismatic": ("cylindrical", "planar"),
    "cylindrical": ("sphere_cylinder",),
    "universal": ("spherical",),
    "spherical": ("sphere_cylinder",),
    "fixed": ("revolute", "prismatic", "spherical", "planar"),
    "sphere_cylinder": ("point_contact",),
    "point_contact": (),
    "planar": ("point_contact",),
    "floating": (),
}


@dataclass(frozen=True)
class Suggestion:
    """A set of changes with the analysis of the changed mechanism.

    Attributes:
        changes: The joint changes.
        after: Full analysis of the changed mechanism (local and generic).
        self_aligning: C_N = 0 with the mobility unchanged and no new idle freedom.
        added_motion: For a compromise, the freedoms of the motion it adds.
        document: The changed mechanism as URDF+ text.
        file: Where it was written, when it was.
    """

    changes: tuple[Change, ...]
    after: Analysis
    self_aligning: bool
    added_motion: tuple[str, ...]
    document: str
    file: str | None = None

    @property
    def added_freedoms(self) -> int:
        """Total freedoms added."""
        return sum(c.added_freedoms for c in self.changes)


@dataclass(frozen=True)
class Suggestions:
    """Result of :func:`suggest`.

    Attributes:
        before: Analysis of the mechanism as it is.
        suggestions: Self-aligning alternatives, best first.
        idle_adding: Sets that remove the redundancy and keep the mobility but add idle
            freedoms (a rod that can spin), offered only as such.
        compromises: When there are no alternatives: the best sets that remove the
            redundancy but add mobility (the motion they add is named).
        searched: Number of change sets screened.
        free_joints: Free joints of a floating base: never changed, their six freedoms
            each are part of the mobility kept.
    """

    before: Analysis
    suggestions: tuple[Suggestion, ...]
    idle_adding: tuple[Suggestion, ...]
    compromises: tuple[Suggestion, ...]
    searched: int
    free_joints: tuple[str, ...] = ()


def _rot(a: np.ndarray, p: np.ndarray) -> np.ndarray:
    return np.concatenate([a, np.cross(p, a)])


def _tra(d: np.ndarray) -> np.ndarray:
    return np.concatenate([np.zeros(3), d])


def _freedoms(kind: str, point: np.ndarray, axis: np.ndarray | None, axis2: np.ndarray | None) -> np.ndarray:
    """(6, f) world twists [ω; v] of a pair."""
    eye = np.eye(3)
    if kind == "removed":
        return np.eye(6)
    assert axis is not None
    cols = {
        "revolute": [_rot(axis, point)],
        "prismatic": [_tra(axis)],
        "cylindrical": [_rot(axis, point), _tra(axis)],
        "universal": [_rot(axis, point), _rot(axis2 if axis2 is not None else axis, point)],
        "spherical": [_rot(e, point) for e in eye],
        "planar": [_rot(axis, point), *(_tra(d) for d in _perpendicular(axis))],
        "sphere_cylinder": [*(_rot(e, point) for e in eye), _tra(axis)],
        "point_contact": [*(_rot(e, point) for e in eye), *(_tra(d) for d in _perpendicular(axis))],
    }[kind]
    return np.stack(cols, axis=1)


def _perpendicular(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.eye(3)[int(np.argmin(np.abs(a)))]
    u = unit(np.cross(a, helper))
    return u, np.cross(a, u)


def _directions(result: PoseResult, joint: str) -> list[np.ndarray]:
    """Directions of the wrenches a joint carries (couple axes and force lines), then x, y, z."""
    out: list[np.ndarray] = []
    for r in result.redundancies:
        if joint in r.joints:
            out.append(np.asarray(r.axis.direction, dtype=float))
    out += list(np.eye(3))
    unique: list[np.ndarray] = []
    for d in out:
        d = unit(d)
        if all(abs(abs(float(d @ u)) - 1.0) > 1e-6 for u in unique):
            unique.append(d)
    return unique


def _across(axis: np.ndarray, directions: list[np.ndarray], count: int) -> list[np.ndarray]:
    """Up to ``count`` distinct unit directions perpendicular to ``axis``, from ``directions`` in order."""
    out: list[np.ndarray] = []
    for d in directions:
        across = d - (d @ axis) * axis
        if np.linalg.norm(across) > 1e-6:
            across = unit(across)
            if all(abs(abs(float(across @ u)) - 1.0) > 1e-6 for u in out):
                out.append(across)
        if len(out) == count:
            break
    return out


def _options(edge: JointGeometry, result: PoseResult, allow_removal: bool) -> list[Change]:
    if edge.kind == "floating":
        return []  # a floating base's free joint: the mechanism's world, never changed
    out = []
    directions = _directions(result, edge.name)
    point = as_tuple(edge.point)
    for kind in UPGRADES.get(edge.kind, ()):
        if kind == "universal":
            out += [Change(edge.name, edge.kind, kind, as_tuple(edge.axis), as_tuple(second), point)
                    for second in _across(edge.axis, directions, 1)]
        elif (kind == "planar" and edge.kind == "prismatic") or (
                kind == "point_contact" and edge.kind == "sphere_cylinder"):
            # The plane holds the slide: its normal is across the axis (taken from the wrenches carried).
            out += [Change(edge.name, edge.kind, kind, as_tuple(normal), None, point)
                    for normal in _across(edge.axis, directions, 2)]
        elif (kind == "sphere_cylinder" and edge.kind == "spherical") or (
                kind in ("revolute", "prismatic", "planar") and edge.kind == "fixed"):
            out += [Change(edge.name, edge.kind, kind, as_tuple(d), None, point) for d in directions[:3]]
        else:  # the new pair's axis (a planar pair's or a point contact's normal) is the joint's own
            out.append(Change(edge.name, edge.kind, kind, as_tuple(edge.axis), None, point))
    if allow_removal:
        out.append(Change(edge.name, edge.kind, "removed", None, None, as_tuple(edge.point)))
    return out


_Entry = tuple[int, int, tuple[Change, ...], tuple[int, int, int]]
"""A change set as screened: (freedoms added, joints changed, changes, (F_N, C_N, idle))."""


@functools.lru_cache(maxsize=65_536)
def _change_twists(change: Change) -> np.ndarray:
    """(6, f) world twists of a changed joint (read-only: the same change recurs in many sets)."""
    twists = _freedoms(change.after, np.array(change.point), None if change.axis is None else np.array(change.axis),
                       None if change.axis2 is None else np.array(change.axis2))
    twists.setflags(write=False)
    return twists


def _replaced(index: dict[str, int], combo: Sequence[Change]) -> dict[int, np.ndarray]:
    """Edge → (6, f) world twists of the changed joints."""
    return {index[c.joint]: _change_twists(c) for c in combo}


def _order(entry: _Entry) -> tuple[int, int, int, list[str]]:
    """Fewest freedoms added, then fewest joints changed, then fewest supports removed."""
    return entry[0], entry[1], sum(c.after == "removed" for c in entry[2]), [c.joint for c in entry[2]]


#: Most combinations of the blocks' answers looked at (per list), when several blocks are redundant.
_COMBINED = 10_000


def _combine(parts: Sequence[Sequence[tuple[_Entry, bool]]], base: tuple[int, int, int], fresh_only: bool
             ) -> list[_Entry]:
    """Change sets of several independent blocks joined: the union of one set per block.

    F_N, C_N and idle add up block by block (each entry counts the mechanism with only its
    own block changed). Each entry comes with a flag, set when it is not self-aligning;
    with ``fresh_only``, a join of self-aligning entries only is left out.
    """
    if not parts or any(not p for p in parts):
        return []
    each = max(1, int(_COMBINED ** (1.0 / len(parts))))
    out: list[_Entry] = []
    for chosen in itertools.product(*(p[:each] for p in parts)):
        if fresh_only and not any(fresh for _, fresh in chosen):
            continue
        entries = [e for e, _ in chosen]
        f_n, c_n, idle = (base[i] + sum(e[3][i] - base[i] for e in entries) for i in range(3))
        out.append((sum(e[0] for e in entries), sum(e[1] for e in entries),
                    tuple(c for e in entries for c in e[2]), (f_n, c_n, idle)))
    return out


def suggest(
    model: ClosedLoopModel,
    q: np.ndarray | None = None,
    *,
    max_changes: int = 3,
    allowed: Sequence[str] | None = None,
    accept_idle: bool = False,
    limit: int = 10,
    write: str | Path | None = None,
    force: bool = False,
) -> Suggestions:
    """Search the smallest joint changes that make a mechanism self-aligning.

    Loops that share no freedom (the independent blocks of ``M_N``, such as the two legs
    of a biped) are searched apart and their answers joined: F_N and C_N are sums over
    the blocks, so the best joined set is the union of each block's best.

    Args:
        model: The mechanism (R, P, C, U, S, E joints, loops and contacts; a floating base
            is kept as the world of the mechanism).
        q: A closed configuration (default: the reference pose).
        max_changes: Most joints changed in one independent block of loops.
        allowed: Kinds the joints may become (default: every upgrade and removal).
        accept_idle: Accept suggestions that add idle freedoms.
        limit: Most alternatives returned.
        write: Directory where each alternative is written as URDF+ (created if needed),
            under a sanitised file name; nothing is written outside it or through a link.
        force: Overwrite files that already exist in ``write``.

    Raises:
        ConfigurationError: The model has joints suggestions cannot rewrite (compound
            tree joints, or a coupling of a joint folded into a chain).
        OutputError: A file to write exists (without ``force``), is a link or cannot be
            written; then nothing is written.
    """
    before = analyse(model, q, close_reference=True)
    q_pose = kinematics.set_joint_values(model, model.q_ref, dict(before.configuration))
    js = kinematics.screws(model, q_pose, centres=True)
    edges = joint_geometry(model, q_pose, js)
    screen = Screen(model, js, 6)
    base = screen.counts({})
    local = before.local.counts
    target_mobility = local.mobility
    allow_removal = allowed is None or "removed" in allowed
    carriers = {j for r in before.local.redundancies for j in r.joints}
    coupled = {kinematics.joint_name(model, j) for c in model.couplings
               for j in (c.predecessor_joint, c.successor_joint)}
    index = {edge.name: e for e, edge in enumerate(edges)}
    c_n0 = base[1]
    searched = 0
    per_block: list[tuple[list[_Entry], list[_Entry], list[_Entry]]] = []
    blocks = screen.blocks()
    if sum(c for _, c in blocks) != c_n0:  # ranked apart, a block near a singularity decided otherwise
        blocks = [(set(range(len(edges))), c_n0)]
    apart = len(blocks) > 1  # each block screened on its own (the cost of one candidate: its block's)
    for k, (block_edges, c_block) in enumerate(blocks):
        if c_block == 0:
            continue
        options: list[list[Change]] = []
        for e, edge in enumerate(edges):
            if e not in block_edges or edge.name not in carriers or edge.name in coupled:
                continue
            choices = [c for c in _options(edge, before.local, allow_removal) if allowed is None or c.after in allowed]
            if choices:
                options.append(choices)
        found: list[_Entry] = []
        with_idle: list[_Entry] = []
        compromises: list[_Entry] = []
        target = c_n0 - c_block  # this block's redundancy removed, the other blocks' left
        for size in range(1, max_changes + 1):
            for joints in itertools.combinations(range(len(options)), size):
                for combo in itertools.product(*(options[j] for j in joints)):
                    added = sum(c.added_freedoms for c in combo)
                    if added < c_block:
                        continue
                    searched += 1
                    replaced = _replaced(index, combo)
                    f_n, c_n, idle = screen.block_counts(k, replaced, idle_at=target) if apart else \
                        screen.counts(replaced, idle_at=target)
                    if c_n != target:
                        continue
                    entry = (added, size, combo, (f_n, c_n, idle))
                    if f_n - idle == target_mobility and (accept_idle or idle <= local.idle):
                        found.append(entry)
                    elif f_n - idle == target_mobility:
                        with_idle.append(entry)
                    else:
                        compromises.append(entry)
        found.sort(key=_order)
        with_idle.sort(key=_order)
        compromises.sort(key=lambda e: (e[3][0] - e[3][2] - target_mobility, e[3][2], e[0], e[1]))
        per_block.append((found, with_idle, compromises))
    if len(per_block) == 1:
        found, with_idle, compromises = per_block[0]
    else:  # several redundant blocks: each needs its own changes
        found = sorted(_combine([[(e, False) for e in b[0]] for b in per_block], base, False), key=_order)
        either = [sorted([(e, False) for e in b[0]] + [(e, True) for e in b[1]], key=lambda x: _order(x[0]))
                  for b in per_block]
        with_idle = sorted(_combine(either, base, True), key=_order)
        anything = [[(e, False) for e in b[0]] + [(e, True) for e in b[1] + b[2]] for b in per_block]
        compromises = sorted(_combine(anything, base, True),
                             key=lambda e: (e[3][0] - e[3][2] - target_mobility, e[3][2], e[0], e[1]))
    out_dir = Path(write) if write is not None else None
    stem = safe_stem(model.name)

    def verify(entry: _Entry, k: int, good: bool, kind: str = "suggestion") -> Suggestion | None:
        _, _, combo, counts = entry
        if len(per_block) > 1:  # the blocks' sums, counted once more on the whole changed mechanism
            counts = screen.counts(_replaced(index, combo))
        try:
            document = to_urdfplus(rewritten_spec(model, edges, combo, counts))
        except (KeyError, ValueError):
            return None  # a removal that disconnects a body
        from urdf_ext._urdfplus import parse_urdfplus
        from urdf_ext._xml import parse_bytes

        changed = parse_urdfplus(parse_bytes(document.encode(), f"{model.name} suggestion"),
                                 f"{model.name} suggestion {k}", model.name)
        after = analyse(changed, close_reference=True)
        c = after.local.counts
        g = after.generic.counts
        aligned = (c.redundant_constraints == 0 and g.redundant_constraints == 0 and c.mobility == target_mobility
                   and (accept_idle or c.idle <= local.idle))
        if good and not aligned:
            return None
        if kind == "idle" and not (c.redundant_constraints == 0 and c.mobility == target_mobility):
            return None
        motion_names: tuple[str, ...] = ()
        if not aligned:
            motion_names = tuple(after.local.independent_freedoms)
        file = None
        if out_dir is not None:
            file = f"{stem}_{kind}_{k}.urdf"  # a sanitised name, placed in out_dir when all are known
        return Suggestion(combo, after, aligned, motion_names, document, file)

    suggestions: list[Suggestion] = []
    for entry in found:
        if len(suggestions) >= limit:
            break
        result = verify(entry, len(suggestions) + 1, True)
        if result is not None:
            suggestions.append(result)
    idle_adding: list[Suggestion] = []
    for entry in with_idle[:limit]:
        result = verify(entry, len(idle_adding) + 1, False, "idle")
        if result is not None:
            idle_adding.append(result)
    best_compromises: list[Suggestion] = []
    if not suggestions:
        for entry in compromises[:limit]:
            result = verify(entry, len(best_compromises) + 1, False, "compromise")
            if result is not None:
                best_compromises.append(result)
    groups = [suggestions, idle_adding, best_compromises]
    if out_dir is not None:
        names = [str(item.file) for group in groups for item in group]
        targets = iter(plan(out_dir, names, force))  # every target checked before anything is written
        groups = [[replace(item, file=str(next(targets))) for item in group] for group in groups]
        write_all([(Path(str(item.file)), item.document) for group in groups for item in group], force)
    free = tuple(edge.name for edge in edges if edge.kind == "floating")
    return Suggestions(before, tuple(groups[0]), tuple(groups[1]), tuple(groups[2]), searched, free)
