"""A mechanism described the Pinocchio way: a ``pin.Model`` and its closure constraint models.

Pinocchio users describe a closed loop by a spanning-tree ``pin.Model`` and one constraint
model per cut joint: ``pin.RigidConstraintModel`` (``CONTACT_3D`` keeps two points together,
a ball joint; ``CONTACT_6D`` two frames, a weld), or Pinocchio 4's
``PointAnchorConstraintModel`` / ``FrameAnchorConstraintModel``. Each becomes a loop joint
of a :class:`~urdf_ext.ClosedLoopModel` between the bodies of ``joint1_id`` and
``joint2_id``, its loop frame at ``joint1_placement``, so that :func:`mechscrew.analyse`,
``sweep``, ``suggest`` and ``export`` treat it as if it had been read from URDF+.

A constraint may come with the rows it imposes, as :func:`mechscrew.pinocchio_constraints`
returns them (``(constraint, [0, 1, 2, 3, 4])``: indices into Pinocchio's ``[v; ω]`` rows
in the loop frame); the loop is then the joint whose constraints are exactly those rows
(``tx ty tz rx ry`` kept is a revolute about the frame's z axis).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew.design.export import LABELS, _loop_type
from mechscrew.exceptions import ConfigurationError
from urdf_ext import ClosedLoopModel, lazy_module

# The raw records every reader of urdf_ext ends with: a Pinocchio model is one more reader.
from urdf_ext._assemble import GROUND, Collected, RawLoop, assemble

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["from_pinocchio"]

#: ``source`` of a model built here (it was read from no file).
SOURCE = "pinocchio"


def _kind(constraint: Any, rows: Sequence[int] | None, where: str) -> tuple[str, np.ndarray]:
    """Loop type and axis (in the loop frame) imposing the constraint's rows."""
    if isinstance(constraint, pin.RigidConstraintModel):
        full = {pin.ContactType.CONTACT_3D: 3, pin.ContactType.CONTACT_6D: 6}.get(constraint.type)
        if full is None:
            raise ConfigurationError(SOURCE, where, f"has contact type {constraint.type}", "use CONTACT_3D or "
                                     "CONTACT_6D", option="constraint_models")
    elif isinstance(constraint, pin.PointAnchorConstraintModel):
        full = 3
    elif isinstance(constraint, pin.FrameAnchorConstraintModel):
        full = 6
    else:
        raise ConfigurationError(SOURCE, where, f"is a {type(constraint).__name__}", "give RigidConstraintModel, "
                                 "PointAnchorConstraintModel or FrameAnchorConstraintModel", option="constraint_models")
    chosen = list(range(full)) if rows is None else [int(r) for r in rows]
    if not chosen or any(not 0 <= r < full for r in chosen) or len(set(chosen)) != len(chosen):
        raise ConfigurationError(SOURCE, where, f"rows {list(rows or [])} are not distinct rows 0–{full - 1}",
                                 "give the indices of the rows kept", option="constraint_models")
    kept = {LABELS[r] for r in chosen}
    translations = {a for a in "xyz" if f"t{a}" in kept}
    rotations = {a for a in "xyz" if f"r{a}" in kept}
    if len(translations) == 2 and len(rotations) == 3:  # the one the URDF+ writer never needs
        return "prismatic", np.eye(3)["xyz".index(next(iter(set("xyz") - translations)))]
    found = _loop_type(kept)
    if found is None:
        raise ConfigurationError(SOURCE, where, f"rows {', '.join(LABELS[r] for r in chosen)} are the constraints "
                                 "of no joint", "keep the rows of a joint (tx ty tz rx ry: a revolute about z)",
                                 option="constraint_models")
    kind, index = found
    axis = np.eye(3)[index if index is not None else 2]
    return kind, axis


def _with_body_frames(model: pin.Model) -> tuple[Any, dict[int, str]]:
    """A copy of ``model`` with a BODY frame on every joint that has none: joint → its link name."""
    tree = pin.Model(model)
    links: dict[int, str] = {}
    taken = {f.name for f in tree.frames}
    for frame in tree.frames:
        if frame.type == pin.FrameType.BODY and int(frame.parentJoint) not in links:
            links[int(frame.parentJoint)] = frame.name
    for j in range(1, tree.njoints):
        if j in links:
            continue
        name = f"{tree.names[j]}_body"
        while name in taken:
            name += "_"
        parent_frame = tree.getFrameId(tree.names[j], pin.FrameType.JOINT) if tree.existFrame(tree.names[j]) else 0
        tree.addFrame(pin.Frame(name, j, int(parent_frame), pin.SE3.Identity(), pin.FrameType.BODY))
        taken.add(name)
        links[j] = name
    return tree, links


def from_pinocchio(
    model: pin.Model,
    constraint_models: Sequence[Any] = (),
    *,
    q: np.ndarray | None = None,
    name: str | None = None,
) -> ClosedLoopModel:
    """A closed-loop model from a Pinocchio spanning tree and its closure constraints.

    Args:
        model: The spanning tree (Pinocchio ``Model``; copied, never changed). A floating
            base is whatever joint the model gives its root (``JointModelFreeFlyer``).
        constraint_models: One per loop: a ``RigidConstraintModel`` (``CONTACT_3D``: a
            ball joint; ``CONTACT_6D``: a weld), a ``PointAnchorConstraintModel`` or
            ``FrameAnchorConstraintModel``, or a ``(constraint, rows)`` pair naming the
            rows it imposes (as :func:`mechscrew.pinocchio_constraints` returns them).
        q: Reference configuration (Pinocchio ``nq`` vector) where the loops close
            [rad, m]; default ``pin.neutral(model)``.
        name: Mechanism name (default: ``model.name``, else ``pinocchio``).

    Returns:
        The model, ``source`` ``pinocchio``; loop names are the constraint names, or
        ``constraint1``, ``constraint2``, … for unnamed ones.

    Raises:
        ConfigurationError: A constraint of another kind, rows that are no joint's, or
            ``q`` of the wrong size.
        urdf_ext.DescriptionError: A constraint joins a body to itself, a non-finite
            placement, a loop named like a joint.
    """
    tree, links = _with_body_frames(model)
    if q is not None:
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.size != tree.nq or not np.all(np.isfinite(q)):
            raise ConfigurationError(SOURCE, "q", f"has {q.size} values", f"give the {tree.nq} finite values of "
                                     "the model's configuration", option="q")
    collected = Collected()
    used = set(tree.names)
    for k, item in enumerate(constraint_models, 1):
        constraint, rows = (item if isinstance(item, tuple) else (item, None))
        label = str(getattr(constraint, "name", "") or f"constraint{k}")
        while label in used:
            label += "_"
        used.add(label)
        kind, axis = _kind(constraint, rows, f"constraint {k} ({label})")
        sides = []
        for joint, placement in ((constraint.joint1_id, constraint.joint1_placement),
                                 (constraint.joint2_id, constraint.joint2_placement)):
            link = GROUND if int(joint) == 0 else links[int(joint)]
            body_frame = np.eye(4) if int(joint) == 0 else np.asarray(
                tree.frames[tree.getFrameId(link, pin.FrameType.BODY)].placement.homogeneous)
            sides.append((link, np.linalg.solve(body_frame, np.asarray(placement.homogeneous))))
        collected.loops.append(RawLoop(label, kind, sides[0][0], sides[1][0], sides[0][1], sides[1][1], axis,
                                       element=f"constraint {k} ({label})", source=SOURCE))
    every_link = {f.name: None for f in tree.frames if f.type == pin.FrameType.BODY}
    title = name or str(model.name) or SOURCE
    return assemble(tree, SOURCE, title, every_link, collected, lambda link: False, q)
