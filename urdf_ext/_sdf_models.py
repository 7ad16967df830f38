"""SDFormat models and worlds: the model analysed, its nested and included models flattened.

* :func:`_choose`: the model of the file or its ``<world>`` (the one named by
  ``--model``, else the one non-static model with joints), world includes read to learn
  their names;
* :func:`_read_model` and :func:`_read_nested` (mutually recursive): links, frames,
  joints, nested ``<model>`` and ``<include>`` elements read into one :class:`_Read`
  with scoped names (``inner::link``), static nested models welded to the world, at most
  :data:`MAX_ELEMENTS` elements;
* :func:`read_document`: all of it, joint ends resolved to links, joint poses, axes and pitches
  resolved to the model frame.

Part of the SDFormat reader (:mod:`urdf_ext._sdf`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from . import _xml
from ._assemble import Collected
from ._dialects import DRAKE_NS, drake_ball_constraint, sdf_pose
from ._sdf_frames import MODEL, WORLD, Frames, Scope, child_of, is_true, pose_of, sdf_version, text_of
from ._sdf_include import load_include
from ._sdf_joints import AXES, JOINT_WEIGHT, Joint, axis_of, pitch_of
from .exceptions import DescriptionError

__all__ = ["MAX_ELEMENTS", "read_document"]

#: Most elements read, the included files' included [-].
MAX_ELEMENTS = 200_000
#: Elements of a model that carry no kinematics (read silently).
_QUIET = {"static", "self_collide", "allow_auto_disable", "enable_wind", "pose", "plugin", "gripper", "", "link",
          "joint", "frame", "model", "include"}

@dataclass
class _Read:
    """What was read of the analysed model, its nested and included models flattened."""

    path: str
    roots: Sequence[str | Path]
    frames: Frames
    links: dict[str, etree._Element] = field(default_factory=dict)
    link_sources: dict[str, str] = field(default_factory=dict)
    joints: list[Joint] = field(default_factory=list)
    collected: Collected = field(default_factory=Collected)
    elements: int = 0

def _read_model(model: etree._Element, scope: Scope, read: _Read, depth: int, count: list[int]) -> str:
    """Read a model's links, frames, joints and nested models into ``read``; return its canonical link."""
    path, frames = scope.path, read.frames
    first_link = ""
    read.elements += sum(1 for _ in model.iter())
    if read.elements > MAX_ELEMENTS:
        raise DescriptionError(path, _xml.describe(model), f"brings the model over {MAX_ELEMENTS:,} elements",
                               "include less", model.sourceline)
    for element in model:
        tag = _xml.local_name(element)
        if tag in ("link", "joint", "frame", "model") and not element.get("name"):
            raise DescriptionError(path, f"<{tag}>", "has no name", 'add name="..."', element.sourceline)
        name = scope.prefix + str(element.get("name"))
        if tag == "link":
            base, pose = pose_of(element, scope, scope.model_frame)
            frames.add(name, base, pose, element, name, path)
            read.links[name] = element
            read.link_sources[name] = path
            first_link = first_link or name
        elif tag == "frame":
            attached = scope.name(element.get("attached_to") or MODEL)
            base, pose = pose_of(element, scope, attached)
            frames.add(name, base, pose, element, attached, path)
        elif tag == "joint":
            kind = element.get("type", "")
            ends = []
            for end in ("parent", "child"):
                sub = child_of(element, end)
                if not text_of(sub):
                    raise DescriptionError(path, _xml.describe(element), f"has no <{end}>", f"add <{end}>LINK</{end}>",
                                           element.sourceline)
                ends.append(scope.name(text_of(sub)))
            if kind not in JOINT_WEIGHT and kind != "gearbox":
                raise DescriptionError(
                    path, _xml.describe(element), f"joint type {kind!r} is not supported",
                    "use " + ", ".join(sorted([*JOINT_WEIGHT, "gearbox"])), element.sourceline,
                )
            base, pose = pose_of(element, scope, ends[1])
            frames.add(name, base, pose, element, ends[1], path)
            read.joints.append(Joint(name, kind, ends[0], ends[1], element, scope))
        elif tag in ("model", "include"):
            nested = _read_nested(element, scope, read, depth, count)
            first_link = first_link or nested
        elif _xml.namespace(element) == DRAKE_NS and tag == "ball_constraint":
            if scope.prefix:
                raise DescriptionError(path, _xml.describe(element), "drake:ball_constraint in a nested or included "
                                       "model is not read", "move it into the top-level model, naming the bodies "
                                       "with their scoped names", element.sourceline)
            read.collected.loops.append(drake_ball_constraint(element, path, len(read.collected.loops)))
        elif tag not in _QUIET and _xml.namespace(element) is None:
            read.collected.warnings.append(f"{path}:{element.sourceline}: ignored <{tag}>")
    canonical = model.get("canonical_link")
    if canonical:
        if scope.prefix + canonical not in read.links:
            raise DescriptionError(path, _xml.describe(model), f"canonical_link {canonical!r} is not a link of it",
                                   "name one of its links", model.sourceline)
        return scope.prefix + canonical
    return first_link


def _read_nested(element: etree._Element, scope: Scope, read: _Read, depth: int, count: list[int]) -> str:
    """Read a nested ``<model>`` or an ``<include>`` as a scope of its own; return its canonical link."""
    if _xml.local_name(element) == "include":
        model, inner = load_include(element, scope, read.roots, depth, count)
        name = text_of(child_of(element, "name")) or str(model.get("name") or "")
        pose_holder, static = element if child_of(element, "pose") is not None else model, child_of(element, "static")
        static = static if static is not None else child_of(model, "static")
        depth += 1
    else:
        model, inner, name = element, scope, str(element.get("name"))
        pose_holder, static = element, child_of(element, "static")
    if not name:
        raise DescriptionError(scope.path, _xml.describe(element), "included model has no name",
                               "give the include a <name>", element.sourceline)
    if model.get("placement_frame"):
        raise DescriptionError(inner.path, _xml.describe(model), "placement_frame is not supported",
                               "give the model's <pose> for its model frame", model.sourceline)
    prefix = scope.prefix + name + "::"
    nested = Scope(prefix, prefix + MODEL, inner.version, inner.path, inner.directory)
    if pose_holder is element:  # the pose is written in the including scope
        base, pose = pose_of(pose_holder, scope, scope.model_frame)
    else:  # the included model's own pose is relative to the including model's frame
        pose_el = child_of(model, "pose")
        base, pose = scope.model_frame, sdf_pose(pose_el.text if pose_el is not None else None, inner.path,
                                                 pose_el if pose_el is not None else model)
    placeholder = len(read.links)
    frames = read.frames
    frames.add(nested.model_frame, base, pose, element, scope.model_frame, scope.path)
    frames.add(scope.prefix + name, nested.model_frame, np.eye(4), element, nested.model_frame, scope.path)
    canonical = _read_model(model, nested, read, depth, count)
    if not canonical:
        raise DescriptionError(inner.path, _xml.describe(model), "nested model has no link",
                               "give it at least one <link>", model.sourceline)
    frames.attached[nested.model_frame] = canonical
    if is_true(static):  # a static nested model is part of the world: weld its links to it
        for link in list(read.links)[placeholder:]:
            weld = etree.Element("joint", name=f"{link}::static", type="fixed")
            read.joints.append(Joint(weld.get("name", ""), "fixed", WORLD, link, weld, nested, pose=None))
            frames.add(weld.get("name", ""), link, np.eye(4), element, link, scope.path)
    return canonical


def _candidates(root: etree._Element, path: str) -> tuple[list[etree._Element], list[etree._Element]]:
    """The file's models (top level and in the ``<world>``) and the world's includes."""
    if _xml.local_name(root) != "sdf":
        raise DescriptionError(path, f"<{_xml.local_name(root)}>", "root element is not <sdf>",
                               "an SDFormat file starts with <sdf version=...>", root.sourceline)
    models = [e for e in root if _xml.local_name(e) == "model"]
    includes: list[etree._Element] = []
    for world in (e for e in root if _xml.local_name(e) == "world"):
        for sub in world:
            tag = _xml.local_name(sub)
            if tag == "model":
                models.append(sub)
            elif tag == "include":
                includes.append(sub)
            elif tag == "joint":
                raise DescriptionError(path, _xml.describe(sub), "world-level joints are not read",
                                       "move the joint into the model it moves", sub.sourceline)
    return models, includes


def _choose(root: etree._Element, path: str, directory: Path | None, roots: Sequence[str | Path],
            wanted: str | None, warnings: list[str]) -> tuple[str, etree._Element, Scope, bool]:
    """The model to analyse: its name (an include's ``<name>`` first), element, file scope, static flag.

    The one named ``wanted``, else the one non-static model with joints (or the one
    non-static model). World includes are read to learn their names; one that cannot be
    read is an error unless ``wanted`` names another model.
    """
    version = sdf_version(root)
    own = Scope("", MODEL, version, path, directory)
    models, includes = _candidates(root, path)
    found: list[tuple[str, etree._Element, Scope, bool]] = []
    failed: list[tuple[etree._Element, DescriptionError]] = []
    count = [0]
    for model in models:
        found.append((str(model.get("name") or ""), model, own, is_true(child_of(model, "static"))))
    for include in includes:
        given = text_of(child_of(include, "name"))
        if wanted is not None and given and given != wanted:
            warnings.append(f"{path}:{include.sourceline}: <include> {given!r} not read (--model {wanted})")
            continue
        try:
            model, scope = load_include(include, own, roots, 0, count)
        except DescriptionError as err:
            failed.append((include, err))
            continue
        static = child_of(include, "static")
        found.append((given or str(model.get("name") or ""), model, scope,
                      is_true(static if static is not None else child_of(model, "static"))))
    names = [name for name, *_ in found]
    if wanted is not None:
        chosen = [f for f in found if f[0] == wanted]
        if not chosen:
            if failed:
                raise failed[0][1]
            raise DescriptionError(path, "<sdf>", f"has no model named {wanted!r} (models: "
                                   f"{', '.join(repr(n) for n in names) or 'none'})", "choose one of them as the model",
                                   root.sourceline, hint="model.one_of")
        for include, failure in failed:
            warnings.append(f"{path}:{include.sourceline}: <include> not read ({failure.problem})")
        return chosen[0]
    if failed:
        raise failed[0][1]
    movable = [f for f in found if not f[3]] or found
    if not movable:
        raise DescriptionError(path, "<sdf>", "has no <model>", "describe the mechanism in a <model>",
                               root.sourceline)
    jointed = [f for f in movable if any(_xml.local_name(e) == "joint" for e in f[1].iter())]
    chosen = jointed if len(jointed) == 1 else movable
    if len(chosen) != 1:
        shown = ", ".join(repr(f[0]) for f in (jointed or movable))
        raise DescriptionError(path, "<sdf>", f"has {len(jointed or movable)} <model> elements that could be the "
                               f"mechanism ({shown})", "choose one as the model, by its name",
                               root.sourceline, hint="model.choose")
    return chosen[0]


def read_document(root: etree._Element, path: str, directory: Path | None, roots: Sequence[str | Path],
          wanted: str | None) -> tuple[str, _Read, etree._Element, bool]:
    warnings: list[str] = []
    name, model, scope, static = _choose(root, path, directory, roots, wanted, warnings)
    read = _Read(path, roots, Frames(path))
    read.collected.warnings.extend(warnings)
    canonical = _read_model(model, scope, read, 0, [0])
    if not read.links:
        raise DescriptionError(scope.path, _xml.describe(model), "has no <link>", "describe at least one link",
                               model.sourceline)
    read.frames.attached[MODEL] = canonical
    frames = read.frames
    for joint in read.joints:
        for end in ("parent", "child"):
            target = getattr(joint, end)
            if target == WORLD and end == "parent":
                continue
            link = frames.link_of(target)
            if link == MODEL:
                link = canonical
            if link not in read.links:
                sub = child_of(joint.element, end)
                raise DescriptionError(joint.scope.path, _xml.describe(joint.element), f"<{end}> "
                                       f"{text_of(sub) or target!r} is not a link",
                                       "name a <link> (or a frame attached to one) of this model",
                                       (sub if sub is not None else joint.element).sourceline)
            setattr(joint, end, link)
        joint.pose = frames.pose(joint.name)
        joint.axes = (axis_of(joint, "axis", frames), axis_of(joint, "axis2", frames))
        needs = AXES.get(joint.kind, 0)
        if joint.axes[0] is None and needs >= 1 or joint.axes[1] is None and needs >= 2:
            raise DescriptionError(joint.scope.path, _xml.describe(joint.element), f"{joint.kind} joint lacks an axis",
                                   "add <axis><xyz>x y z</xyz></axis> (and <axis2> for two-axis joints)",
                                   joint.element.sourceline)
        if joint.kind == "screw":
            joint.pitch = pitch_of(joint, read.collected.warnings)
    return name, read, model, static
