"""Self-aligning design suggestions: joint changes that remove every redundant constraint.

Reshetov's rule: add a freedom where it removes a redundant constraint, never where it
gives local mobility. :func:`suggest` searches joint upgrades (each joint to a pair
with more freedoms that contains its own: R → C, U, S, E (planar, normal along the axis),
sphere-in-cylinder, point contact; P → C, E (normal across the axis); C → sphere-in-cylinder;
U → S; S → sphere-in-cylinder, point contact; E → point contact (the same normal); a weld →
R, P, S, E; any support removed altogether) for the sets of changes that bring C_N to 0
while keeping the mobility (F_N − idle) and adding no idle freedom, best first
(:mod:`mechscrew.design.rank`: those that keep every support before removals, then the
fewest freedoms added and joints changed, each with the reason of its place). Only joints
that carry a self-stress can relieve one, so only they are changed, and new axes are
taken from the wrenches they carry. Candidates are screened on the joint screws at the
pose as the analysis pipeline counts them, at its λ and thresholds
(:class:`~mechscrew.design.screen.Screen`; a planar screen keeps the changes that stay in
the plane), then the best are rebuilt as mechanisms, read back and checked by the full
analysis, locally and at generic nearby poses.

A floating base is the world of the mechanism: its free joint constrains nothing, so it
carries no self-stress and is never changed; its six freedoms are part of the mobility
that every suggestion keeps (fixing the base leaves C_N as it is and takes 6 from the
mobility, unless contacts or loops reach the world).
"""

from __future__ import annotations

import itertools
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.davies.result import PoseResult
from mechscrew.design.candidates import BlockSearch, Entry, Option, Target
from mechscrew.design.rank import constraints, reason, sort_key, standing
from mechscrew.design.rewrite import Change, JointGeometry, as_tuple, joint_geometry, rewritten_spec, unit
from mechscrew.design.screen import Screen
from mechscrew.io.output import plan, safe_stem, write_all
from mechscrew.utils import DEFAULT, Tolerances, renamed
from urdf_ext import ClosedLoopModel
from urdf_ext.writer import to_urdfplus

__all__ = ["Change", "Suggestion", "Suggestions", "suggest"]

#: Upgrades of each joint kind (kinds of :data:`urdf_ext.LOOP_TYPES`, plus ``removed``).
UPGRADES: dict[str, tuple[str, ...]] = {
    "revolute": ("cylindrical", "universal", "spherical", "planar", "sphere_cylinder", "point_contact"),
    "continuous": ("cylindrical", "universal", "spherical", "planar", "sphere_cylinder", "point_contact"),
    "prismatic": ("cylindrical", "planar"),
    "cylindrical": ("sphere_cylinder",),
    "universal": ("spherical",),
    "spherical": ("sphere_cylinder", "point_contact"),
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
        reason: Why it stands where it does in its list (:func:`mechscrew.design.rank.reason`).
    """

    changes: tuple[Change, ...]
    after: Analysis
    self_aligning: bool
    added_motion: tuple[str, ...]
    document: str
    file: str | None = None
    reason: str = ""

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
        searched: Number of change sets considered (listed in rank order; they are counted in
            that order only as far as the answers need).
        free_joints: Free joints of a floating base: never changed, their six freedoms
            each are part of the mobility kept.
    """

    before: Analysis
    suggestions: tuple[Suggestion, ...]
    idle_adding: tuple[Suggestion, ...]
    compromises: tuple[Suggestion, ...]
    searched: int
    free_joints: tuple[str, ...] = ()


def _freedoms(kind: str, point: np.ndarray, axis: np.ndarray | None, axis2: np.ndarray | None) -> np.ndarray:
    """(6, f) world twists [ω; v] of a pair centred at ``point`` [m]: its freedoms
    (:func:`urdf_ext.local_freedoms`) with each rotation's line moved to ``point`` (v = point × ω)."""
    if kind == "removed":
        return np.eye(6)
    assert axis is not None
    twists = urdf_ext.local_freedoms(kind, axis, axis2 if axis2 is not None else axis)
    turning = np.linalg.norm(twists[:3], axis=0) > 0
    twists[3:, turning] = np.cross(point, twists[:3, turning].T).T
    return twists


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
        elif (kind in ("sphere_cylinder", "point_contact") and edge.kind == "spherical") or (
                kind in ("revolute", "prismatic", "planar") and edge.kind == "fixed") or (
                kind == "point_contact" and edge.kind in ("revolute", "continuous")):
            # A slide's axis, a contact's normal or a new pin's axis: along the wrenches carried.
            out += [Change(edge.name, edge.kind, kind, as_tuple(d), None, point) for d in directions[:3]]
        else:  # the new pair's axis (a planar pair's or a point contact's normal) is the joint's own
            out.append(Change(edge.name, edge.kind, kind, as_tuple(edge.axis), None, point))
    if allow_removal:
        out.append(Change(edge.name, edge.kind, "removed", None, None, as_tuple(edge.point)))
    return out


def _change_twists(change: Change) -> np.ndarray | None:
    """(6, f) world twists of a changed joint (``None`` for a removed support: every motion)."""
    if change.after == "removed":
        return None
    return _freedoms(change.after, np.array(change.point), None if change.axis is None else np.array(change.axis),
                     None if change.axis2 is None else np.array(change.axis2))


#: Most combinations of the blocks' answers looked at (per list), when several blocks are redundant.
_COMBINED = 10_000


def _combine(parts: Sequence[Sequence[tuple[Entry, bool]]], base: tuple[int, int, int], fresh_only: bool
             ) -> list[Entry]:
    """Change sets of several independent blocks joined: the union of one set per block.

    F_N, C_N and idle add up block by block (each entry counts the mechanism with only its
    own block changed). Each entry comes with a flag, set when it is not self-aligning;
    with ``fresh_only``, a join of self-aligning entries only is left out.
    """
    if not parts or any(not p for p in parts):
        return []
    each = max(1, int(_COMBINED ** (1.0 / len(parts))))
    out: list[Entry] = []
    for chosen in itertools.product(*(p[:each] for p in parts)):
        if fresh_only and not any(fresh for _, fresh in chosen):
            continue
        entries = [e for e, _ in chosen]
        f_n, c_n, idle = (base[i] + sum(e[3][i] - base[i] for e in entries) for i in range(3))
        out.append((sum(e[0] for e in entries), sum(e[1] for e in entries),
                    tuple(c for e in entries for c in e[2]), (f_n, c_n, idle)))
    return out


@renamed(tol="thresholds")
def suggest(
    model: ClosedLoopModel,
    q: Mapping[str, float] | np.ndarray | None = None,
    *,
    order: int = 6,
    thresholds: Tolerances = DEFAULT,
    max_changes: int = 3,
    allowed: Sequence[str] | None = None,
    accept_idle: bool = False,
    limit: int = 10,
    write: str | Path | None = None,
    force: bool = False,
    on_step: Callable[[int, int], None] | None = None,
) -> Suggestions:
    """Search the joint changes that make a mechanism self-aligning, best first.

    Loops that share no freedom (the independent blocks of ``M_N``, such as the two legs
    of a biped) are searched apart and their answers joined: F_N and C_N are sums over
    the blocks, so the best joined set is the union of each block's best.

    Args:
        model: The mechanism (R, P, C, U, S, E joints, loops and contacts; a floating base
            is kept as the world of the mechanism).
        q: The configuration, as :func:`~mechscrew.analysis.check.analyse` takes it: a full
            configuration, or joint → value overrides of the reference pose [rad or m] (the
            loops are closed holding them), or ``None`` for the reference pose.
        order: λ, 6 (spatial) or 3 (planar: only changes whose freedoms stay in the plane).
        thresholds: Rank thresholds, of the screen and of the analyses.
        max_changes: Most joints changed in one independent block of loops.
        allowed: Kinds the joints may become (default: every upgrade and removal).
        accept_idle: Accept suggestions that add idle freedoms.
        limit: Most alternatives returned.
        write: Directory where each alternative is written as URDF+ (created if needed),
            under a sanitised file name; nothing is written outside it or through a link.
        force: Overwrite files that already exist in ``write``.
        on_step: Called as the change sets are counted, with (sets done, sets considered); the
            search stops counting once it has its answers, and its last call has done = total.

    Raises:
        ConfigurationError: The model has joints suggestions cannot rewrite (compound
            tree joints, or a coupling of a joint folded into a chain), or ``q`` names an
            unknown joint.
        ClosureError: The configuration does not close and cannot be closed.
        PlanarityError: ``order == 3`` for a mechanism whose joints do not share a plane.
        OutputError: A file to write exists (without ``force``), is a link or cannot be
            written; then nothing is written.
    """
    before = analyse(model, q, order=order, thresholds=thresholds, close_reference=True)
    q_pose = kinematics.set_joint_values(model, model.q_ref, dict(before.configuration))
    js = kinematics.screws(model, q_pose, centres=True)
    edges = joint_geometry(model, q_pose, js)
    screen = Screen(pipeline_for(model, order, thresholds), q_pose)
    base = (screen.net_freedom, screen.redundant, screen.idle)
    local = before.local.counts
    allow_removal = allowed is None or "removed" in allowed
    carriers = {j for r in before.local.redundancies for j in r.joints}
    coupled = {kinematics.joint_name(model, j) for c in model.couplings
               for j in (c.predecessor_joint, c.successor_joint)}
    now = {edge.name: constraints(edge.kind, order) for edge in edges}
    histogram = [sum(v == h for v in now.values()) for h in range(7)]

    def order_of(combo: Sequence[Change]) -> tuple[object, ...]:
        return sort_key(combo, histogram, now, order)

    c_n0 = base[1]
    blocks = screen.blocks()  # their C_N add up to the mechanism's: one rank decision over the blocks
    searches: list[BlockSearch] = []
    for k, (block_edges, c_block) in enumerate(blocks):
        if c_block == 0:
            continue
        joints: list[int] = []
        options: list[list[Option]] = []
        for e, edge in enumerate(edges):
            if e not in block_edges or edge.name not in carriers or edge.name in coupled:
                continue
            choices = []
            for c in _options(edge, before.local, allow_removal):
                twists = screen.columns(_change_twists(c)) if allowed is None or c.after in allowed else None
                if twists is not None:  # (at λ = 3, the changes that stay in the plane)
                    choices.append(Option(replace(c, order=order), twists))
            if choices:
                joints.append(e)
                options.append(choices)
        target = Target(c_n0 - c_block, c_block, local.mobility, local.idle, accept_idle)
        searches.append(BlockSearch(screen, k, joints, options, target, max_changes, order_of))
    total = sum(b.considered for b in searches)

    def step() -> None:
        if on_step is not None:
            on_step(sum(b.counted for b in searches), total)

    out_dir = Path(write) if write is not None else None
    stem = safe_stem(model.name)
    target_mobility = local.mobility
    with tempfile.TemporaryDirectory(prefix="mechscrew-suggest-") as scratch:

        def verify(entry: Entry, k: int, good: bool, kind: str = "suggestion") -> Suggestion | None:
            _, _, combo, counts = entry
            try:
                document = to_urdfplus(rewritten_spec(model, edges, combo, counts, order))
            except (KeyError, ValueError):
                return None  # a removal that disconnects a body
            path = Path(scratch) / f"{kind}_{k}.urdf"
            path.write_text(document, encoding="utf-8")
            changed = replace(urdf_ext.load(path), source=f"{model.name} suggestion {k}")
            after = analyse(changed, order=order, thresholds=thresholds, close_reference=True)
            c = after.local.counts
            g = after.generic.counts
            aligned = (c.redundant_constraints == 0 and g.redundant_constraints == 0
                       and c.mobility == target_mobility and (accept_idle or c.idle <= local.idle))
            if good and not aligned:
                return None
            if kind == "idle" and not (c.redundant_constraints == 0 and c.mobility == target_mobility):
                return None
            if (c.net_freedom, c.redundant_constraints, c.idle) != counts:  # the file expects what it gives
                document = to_urdfplus(rewritten_spec(model, edges, combo,
                                                      (c.net_freedom, c.redundant_constraints, c.idle), order))
            motion_names: tuple[str, ...] = ()
            if not aligned:
                motion_names = tuple(after.local.independent_freedoms)
            file = None
            if out_dir is not None:
                file = f"{stem}_{kind}_{k}.urdf"  # a sanitised name, placed in out_dir when all are known
            return Suggestion(combo, after, aligned, motion_names, document, file)

        def verified(entries: Iterator[Entry], kind: str, good: bool) -> list[Suggestion]:
            out: list[Suggestion] = []
            for entry in entries:
                if len(out) >= limit:
                    break
                result = verify(entry, len(out) + 1, good, kind)
                if result is not None:
                    out.append(result)
            return _explained(out, now, order)

        if len(searches) == 1:
            only = searches[0]
            suggestions = verified(_lazy(only, "found", step), "suggestion", True)
            idle_adding = verified(iter(only.take("with_idle", limit, step)), "idle", False)
            best_compromises: list[Suggestion] = []
            if not suggestions:
                entries = sorted(only.take("compromises", None, step),
                                 key=lambda e: (e[3][0] - e[3][2] - target_mobility, e[3][2], e[0], e[1]))
                best_compromises = verified(iter(entries[:limit]), "compromise", False)
        else:  # several redundant blocks: each needs its own changes
            each = max(1, int(_COMBINED ** (1.0 / max(1, len(searches)))))
            firsts = [b.take("found", each, step) for b in searches]
            idles = [b.take("with_idle", each, step) for b in searches]
            found = sorted(_combine([[(e, False) for e in f] for f in firsts], base, False),
                           key=lambda e: order_of(e[2]))
            either = [sorted([(e, False) for e in f] + [(e, True) for e in w], key=lambda x: order_of(x[0][2]))
                      for f, w in zip(firsts, idles, strict=True)]
            with_idle = sorted(_combine(either, base, True), key=lambda e: order_of(e[2]))
            suggestions = verified(iter(found), "suggestion", True)
            idle_adding = verified(iter(with_idle[:limit]), "idle", False)
            best_compromises = []
            if not suggestions:
                anything = []
                for b, f in zip(searches, firsts, strict=True):
                    rest = b.take("compromises", None, step) if len(f) < each else []
                    anything.append([(e, False) for e in f] + [(e, True) for e in b.with_idle + rest])
                compromises = sorted(_combine(anything, base, True),
                                     key=lambda e: (e[3][0] - e[3][2] - target_mobility, e[3][2], e[0], e[1]))
                best_compromises = verified(iter(compromises[:limit]), "compromise", False)
    if on_step is not None:
        on_step(total, total)
    groups = [suggestions, idle_adding, best_compromises]
    if out_dir is not None:
        names = [str(item.file) for group in groups for item in group]
        targets = iter(plan(out_dir, names, force))  # every target checked before anything is written
        groups = [[replace(item, file=str(next(targets))) for item in group] for group in groups]
        write_all([(Path(str(item.file)), item.document) for group in groups for item in group], force)
    free = tuple(edge.name for edge in edges if edge.kind == "floating")
    return Suggestions(before, tuple(groups[0]), tuple(groups[1]), tuple(groups[2]), total, free)


def _lazy(search: BlockSearch, which: str, step: Callable[[], None]) -> Iterator[Entry]:
    """A block's entries of one class in rank order, counted as they are asked for."""
    n = 0
    while True:
        entries = search.take(which, n + 1, step)
        if len(entries) <= n:
            return
        yield entries[n]
        n += 1


def _explained(items: list[Suggestion], now: Mapping[str, int], order: int) -> list[Suggestion]:
    """The suggestions with the reason of each one's place in its list."""
    out: list[Suggestion] = []
    previous = None
    for place, item in enumerate(items, 1):
        this = standing(item.changes, now, order)
        out.append(replace(item, reason=reason(this, previous, place)))
        previous = this
    return out
