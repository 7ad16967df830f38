"""Minimal closure constraints for simulators: the independent rows of every loop.

A loop joint constrains λ − f components of the relative motion of its two frames
(expressed in the loop frame: ``tx ty tz rx ry rz``). The redundant constraints of the
mechanism make some of those rows dependent on the others, and a simulator then faces a
rank-deficient constraint Jacobian. :func:`minimal_constraints` keeps, loop by loop, the
rows that add rank at a generic closed pose and drops the others. The result is written
as Pinocchio constraint models (a 3D point anchor, a 6D frame anchor, and the rows to
keep), as MJCF ``<equality>`` elements, or as URDF+ loops of the type whose constraints
are exactly the kept rows (a planar four-bar's closing pin becomes a sphere-in-cylinder).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from lxml import etree

from mechscrew import kinematics
from mechscrew.closure.pose import close
from mechscrew.design.rewrite import Change, joint_geometry, rewritten_spec
from mechscrew.exceptions import ClosureError, OutputError
from urdf_ext import ClosedLoopModel, LoopJoint
from urdf_ext.writer import to_urdfplus, xml_text

__all__ = ["LoopRows", "minimal_constraints", "pinocchio_constraints", "to_mjcf", "to_pinocchio", "to_urdfplus_text"]

LABELS = ("tx", "ty", "tz", "rx", "ry", "rz")


@dataclass(frozen=True)
class LoopRows:
    """The constraint rows of one loop.

    Attributes:
        loop: Loop name.
        kind: Its loop type.
        rows: Every constrained component (labels in the loop frame).
        kept: The independent ones, kept.
        dropped: The redundant ones, dropped.
    """

    loop: str
    kind: str
    rows: tuple[str, ...]
    kept: tuple[str, ...]
    dropped: tuple[str, ...]


def _rows_of(local: np.ndarray, length: float) -> tuple[list[str], np.ndarray]:
    """Constrained components of a loop joint: frame-axis labels when they fit, else a basis."""
    scaled = np.vstack([local[3:] / length, local[:3]]) if local.size else np.zeros((6, 0))  # [v; ω]
    labels, basis = [], []
    for i, label in enumerate(LABELS):
        e = np.zeros(6)
        e[i] = 1.0
        if scaled.shape[1] == 0 or np.linalg.norm(scaled.T @ e) < 1e-9:
            labels.append(label)
            basis.append(e)
    needed = 6 - (np.linalg.matrix_rank(scaled) if scaled.size else 0)
    if len(labels) != needed:
        u, _, _ = np.linalg.svd(scaled, full_matrices=True)
        complement = u[:, 6 - needed:]
        return [f"c{k + 1}" for k in range(needed)], complement.T
    return labels, np.array(basis).reshape(-1, 6)


def _jacobian(model: ClosedLoopModel, q: np.ndarray, bases: list[np.ndarray]) -> list[np.ndarray]:
    """Each loop's constrained relative velocity (rows × nv), loop frame, lengths scaled."""
    return [basis @ relative for basis, relative in zip(bases, kinematics.loop_velocities(model, q), strict=True)]


def _generic_pose(model: ClosedLoopModel, q: np.ndarray | None, seed: int) -> np.ndarray:
    """A closed pose near ``q`` (the reference pose by default), a few hundredths off it, or ``q`` itself."""
    q0 = np.array(model.q_ref if q is None else q, dtype=float)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        try:
            return np.array(close(model, kinematics.perturb(model, q0, rng, 0.05)).q)
        except ClosureError:
            continue
    return q0


def minimal_constraints(model: ClosedLoopModel, q: np.ndarray | None = None, seed: int = 0) -> tuple[LoopRows, ...]:
    """Independent constraint rows of every loop, chosen at a generic closed pose near ``q``.

    Rows are kept in loop order, translations before rotations: a row is kept when it
    adds rank to the rows kept before it.
    """
    pose = _generic_pose(model, q, seed)
    length = kinematics.characteristic_length(model)
    labelled = [_rows_of(loop.local_freedoms, length) for loop in model.loops]
    blocks = _jacobian(model, pose, [basis for _, basis in labelled])
    kept_rows: list[np.ndarray] = []
    out = []
    scale = max((float(np.abs(b).max()) for b in blocks if b.size), default=1.0)
    for loop, (labels, _), block in zip(model.loops, labelled, blocks, strict=True):
        kept, dropped = [], []
        for label, row in zip(labels, block, strict=True):
            trial = np.vstack([*kept_rows, row])
            sigma = np.linalg.svd(trial, compute_uv=False)
            if int(np.sum(sigma > 1e-8 * scale)) == trial.shape[0]:
                kept_rows.append(row)
                kept.append(label)
            else:
                dropped.append(label)
        out.append(LoopRows(loop.name, loop.kind, tuple(labels), tuple(kept), tuple(dropped)))
    return tuple(out)


def pinocchio_constraints(model: ClosedLoopModel, rows: tuple[LoopRows, ...] | None = None
                          ) -> list[tuple[Any, list[int]]]:
    """Pinocchio constraint models with the rows to keep of each.

    Returns:
        (Pinocchio's ``PointAnchorConstraintModel`` or ``FrameAnchorConstraintModel``, row
        indices) per loop with kept rows: a point anchor when only translations are
        kept, a frame anchor otherwise (rows in Pinocchio's ``[v; ω]`` order).

    Raises:
        OutputError: A loop's independent rows are not along its frame axes.
    """
    rows = rows if rows is not None else minimal_constraints(model)
    out = []
    for loop, entry in zip(model.loops, rows, strict=True):
        if not entry.kept:
            continue
        if any(label.startswith("c") for label in entry.kept):
            raise OutputError(model.source, f"loop {loop.name!r}: its independent constraint rows are not along the "
                              "loop frame axes, which Pinocchio's anchor constraints need",
                              "export it --to mjcf or --to urdfplus")

        constraint = kinematics.anchor_constraint(model, loop, point=set(entry.kept) <= {"tx", "ty", "tz"})
        indices = [LABELS.index(label) for label in entry.kept]
        constraint.name = loop.name
        out.append((constraint, indices))
    return out


def to_pinocchio(model: ClosedLoopModel, rows: tuple[LoopRows, ...] | None = None) -> str:
    """The Pinocchio constraint models as JSON: type, joints, placements, rows to keep."""
    rows = rows if rows is not None else minimal_constraints(model)
    items = []
    for (constraint, indices), entry in zip(pinocchio_constraints(model, rows), (r for r in rows if r.kept),
                                           strict=True):
        items.append({
            "loop": entry.loop, "type": type(constraint).__name__,
            "joint1": kinematics.joint_name(model, constraint.joint1_id),
            "joint1_placement": constraint.joint1_placement.homogeneous.tolist(),
            "joint2": kinematics.joint_name(model, constraint.joint2_id),
            "joint2_placement": constraint.joint2_placement.homogeneous.tolist(), "rows": indices,
            "kept": list(entry.kept), "dropped": list(entry.dropped),
        })
    couplings = [{"name": c.name, "joint": kinematics.joint_name(model, c.successor_joint),
                  "follows": kinematics.joint_name(model, c.predecessor_joint), "ratio": c.ratio}
                 for c in model.couplings]
    return json.dumps({"schema": "mechscrew.export/1", "format": "pinocchio", "model": model.name,
                       "constraints": items, "couplings": couplings}, indent=2)


def _comment_name(name: str) -> str:
    """A loop name as it may appear inside an XML comment: quoted when it is not plain.

    Comments cannot hold ``--`` nor end with ``-``; a name with a dash, a space or any
    character outside ``[A-Za-z0-9_.]`` is shown as a Python string literal with dashes
    as ``\\x2d``, so no name can close the comment or add an element.
    """
    if re.fullmatch(r"[A-Za-z0-9_.]+", name):
        return name
    literal = name.encode("unicode_escape").decode("ascii").replace("-", "\\x2d").replace("'", "\\'")
    return f"'{literal}'"


def _is_pin(loop: LoopJoint) -> bool:
    """Whether the loop's one freedom is a rotation about its frame's origin (a revolute loop)."""
    freedoms = np.asarray(loop.local_freedoms, dtype=float)  # (6, f): [ω; v] at the loop frame's origin
    return freedoms.shape[1] == 1 and float(np.abs(freedoms[3:]).max()) < 1e-12


def _locking(model: ClosedLoopModel, rows: tuple[LoopRows, ...]) -> set[str]:
    """Loops whose ``connect`` (only translations kept) or ``weld`` would lock a motion.

    MuJoCo imposes every row of the equality: the three translations of a connect's
    anchor, all six rows of a weld. A row the loop does not constrain (one of its own
    freedoms: a pin's turn, a slide, a contact's slides) is harmless only when the rows
    kept from all loops impose it already; decided at the generic pose of
    :func:`minimal_constraints`.
    """
    if not model.loops:
        return set()
    length = kinematics.characteristic_length(model)
    relative = kinematics.loop_velocities(model, _generic_pose(model, None, 0))  # [v/L; ω], loop frames
    kept_rows = [basis_row @ rel for loop, entry, rel in zip(model.loops, rows, relative, strict=True)
                 for label, basis_row in zip(*_rows_of(loop.local_freedoms, length), strict=True)
                 if label in entry.kept]
    nv = relative[0].shape[1]
    kept = np.array(kept_rows).reshape(-1, nv)
    scale = max((float(np.abs(rel).max()) for rel in relative if rel.size), default=1.0) or 1.0

    def rank(matrix: np.ndarray) -> int:
        return int(np.sum(np.linalg.svd(matrix, compute_uv=False) > 1e-8 * scale)) if matrix.size else 0

    base = rank(kept)
    out = set()
    for loop, entry, rel in zip(model.loops, rows, relative, strict=True):
        imposed = rel[:3] if set(entry.kept) <= {"tx", "ty", "tz"} else rel
        if entry.kept and rank(np.vstack([kept, imposed])) > base:
            out.add(loop.name)
    return out


def to_mjcf(model: ClosedLoopModel, rows: tuple[LoopRows, ...] | None = None) -> str:
    """MJCF ``<equality>`` elements: ``connect`` when only translations are kept, else ``weld``.

    MuJoCo imposes every row of an equality; where it must impose more rows than the
    independent ones, a comment says which are redundant. A connect or weld that would
    also lock a motion of the mechanism (a row that is one of the loop's own freedoms and
    that no kept row imposes, see :func:`_locking`) is not written: a pin (revolute loop)
    becomes two connects on its axis, one characteristic length apart; any other loop is
    refused. The document is built with lxml: names are attribute values, escaped, and
    shown in comments only quoted.

    Raises:
        OutputError: A loop whose freedoms no MuJoCo equality keeps (a universal, a slide
            or a contact that a connect or weld would lock), or a name holds characters
            XML cannot carry.
    """
    rows = rows if rows is not None else minimal_constraints(model)
    locking = _locking(model, rows)
    refused = [f"{loop.name!r} ({loop.kind})" for loop in model.loops if loop.name in locking and not _is_pin(loop)]
    if refused:
        raise OutputError(model.name, f"MuJoCo has no equality that keeps the freedoms of loop {', '.join(refused)} "
                          "(a connect or weld would lock them)",
                          "make that joint a tree joint (a hinge, slide or ball in the MJCF) and close the loop at a "
                          "ball or a weld, or export --to pinocchio or --to urdfplus")
    length = kinematics.characteristic_length(model)
    equality = etree.Element("equality")
    items: list[etree._Element] = []
    try:
        for loop, entry in zip(model.loops, rows, strict=True):
            shown = _comment_name(loop.name)
            if not entry.kept:
                items.append(etree.Comment(f" {shown}: every row is redundant; no equality needed "))
                continue
            attributes = {"name": loop.name, "body1": loop.predecessor}
            if loop.successor != "universe":
                attributes["body2"] = loop.successor
            translations = set(entry.kept) <= {"tx", "ty", "tz"}
            kind = "connect2" if loop.name in locking else "connect" if translations else "weld"
            origin = loop.predecessor_frame[:3, 3]
            if kind == "connect":
                attributes["anchor"] = " ".join(f"{x:.9g}" for x in origin)
                items.append(etree.Element("connect", attributes))
                extra = sorted({"tx", "ty", "tz"} - set(entry.kept))
            elif kind == "connect2":  # the pin's axis through two anchors
                axis = loop.predecessor_frame[:3, :3] @ np.asarray(loop.local_freedoms, dtype=float)[:3, 0]
                for suffix, point in (("", origin), (":axis", origin + length * axis)):
                    items.append(etree.Element("connect", {**attributes, "name": loop.name + suffix,
                                                           "anchor": " ".join(f"{x:.9g}" for x in point)}))
                items.append(etree.Comment(
                    f" {shown}: a pin as two connects on its axis, {length:.6g} m apart: six rows for its five "
                    "constraints (the distance between the anchors is imposed twice) "))
                extra = sorted(set(entry.rows) - set(entry.kept))
            else:
                items.append(etree.Element("weld", attributes))
                extra = sorted(set(LABELS) - set(entry.kept))
            if extra:
                items.append(etree.Comment(
                    f" {shown}: independent rows {', '.join(entry.kept)}; MuJoCo also imposes {', '.join(extra)}, "
                    "which repeat what the other constraints impose (redundant) "))
    except ValueError as err:
        raise OutputError(model.name, f"a loop or body name cannot be written as XML ({err})",
                          "rename it with printable characters") from err
    equality.text = "\n  " if items else None
    for k, item in enumerate(items):
        equality.append(item)
        item.tail = "\n  " if k < len(items) - 1 else "\n"
    return xml_text(equality)  # U+0085, U+2028 in a name written as references: no line made by a name


def _loop_type(kept: set[str]) -> tuple[str, int | None] | None:
    """URDF+ loop type (and the loop-frame axis it needs) whose constraints are exactly ``kept``."""
    t = {a for a in "xyz" if f"t{a}" in kept}
    r = {a for a in "xyz" if f"r{a}" in kept}
    axes = "xyz"
    if len(t) == 3 and len(r) == 3:
        return "fixed", None
    if len(t) == 3 and not r:
        return "spherical", None
    if len(t) == 3 and len(r) == 2:
        return "revolute", axes.index(next(iter(set(axes) - r)))
    if len(t) == 2 and len(r) == 2 and set(axes) - t == set(axes) - r:
        return "cylindrical", axes.index(next(iter(set(axes) - t)))
    if len(t) == 2 and not r:
        return "sphere_cylinder", axes.index(next(iter(set(axes) - t)))
    if len(t) == 1 and not r:
        return "point_contact", axes.index(next(iter(t)))
    if len(t) == 1 and len(r) == 2 and t.isdisjoint(set(axes) - r) is False:
        normal = next(iter(t))
        if set(axes) - r == {normal}:
            return "planar", axes.index(normal)
    return None


def to_urdfplus_text(model: ClosedLoopModel, rows: tuple[LoopRows, ...] | None = None) -> str:
    """The mechanism as URDF+ with each loop replaced by the type that keeps only its independent rows.

    Raises:
        ValueError: A loop's kept rows match no loop type (its joint keeps its own type).
    """
    rows = rows if rows is not None else minimal_constraints(model)
    pose = np.array(model.q_ref)
    js = kinematics.screws(model, pose, centres=True)
    edges = joint_geometry(model, pose, js)
    changes = []
    for k, (loop, entry) in enumerate(zip(model.loops, rows, strict=True)):
        if not entry.dropped:
            continue
        found = _loop_type(set(entry.kept)) if entry.kept else ("removed", None)
        if found is None:
            continue
        kind, axis_index = found
        frame = js.predecessor_frames[0][k]
        axis = frame[:3, :3][:, axis_index] if axis_index is not None else frame[:3, 0]
        point = frame[:3, 3]
        changes.append(Change(loop.name, loop.kind, kind, (float(axis[0]), float(axis[1]), float(axis[2])), None,
                              (float(point[0]), float(point[1]), float(point[2]))))
    counts = (-1, 0, -1)
    spec = rewritten_spec(model, edges, changes, counts)
    expectation = {k: v for k, v in spec.expectations[0].items() if k in ("lambda", "redundant_constraints", "note")}
    spec = replace(spec, name=spec.name.replace("_self_aligned", "_minimal"), expectations=(expectation,))
    try:
        return to_urdfplus(spec)
    except ValueError as err:
        raise OutputError(model.name, f"the mechanism cannot be written as URDF+ ({err})",
                          "rename links and joints with printable characters") from err
