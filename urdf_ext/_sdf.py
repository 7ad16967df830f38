"""SDFormat reader: a joint graph with native loops, turned into URDF+.

Pinocchio's PyPI build has no SDFormat parser. This module reads the file with lxml,
as the specification of the file's own version (``<sdf version>``) says:

* the model analysed is the file's ``<model>``, or in a ``<world>`` the one model that
  is not ``static`` and has joints, or the one named by the caller; static models are
  part of the world;
* nested ``<model>`` elements and ``<include>`` (``model://NAME``, relative and
  ``file://`` URIs, resolved against the including file and the ``SDF_PATH`` and
  ``GZ_SIM_RESOURCE_PATH`` folders, never over a network) are read with scoped names
  (``inner::link``), each included file with its own version's rules;
* every pose is resolved to the model frame (link poses relative to their model frame,
  joint poses relative to the child link, ``relative_to`` and ``<frame>`` where given);
  axes are in the joint frame, in the model frame for SDFormat 1.4 (its axes are the
  model's) and where ``use_parent_model_frame`` says so (1.5, 1.6), or in the frame
  ``expressed_in`` names;
* ``screw`` joints are helical: the lead is ``screw_thread_pitch`` (SDFormat ≥ 1.10,
  metres per revolution, positive for a right-handed thread) or ``thread_pitch`` (≤ 1.9,
  and deprecated after: radians per metre, positive for a left-handed thread);
* a model that is not static and has no joint to ``world`` is free: its canonical link
  floats unless the caller fixes it.

It chooses a spanning tree (one-freedom joints first, ball joints last, so that ball
joints close the loops) and writes the tree as URDF with the chords as ``<loop>``
elements and the gearboxes as ``<coupling>`` elements; screw joints in the tree are
written as revolute placeholders that :func:`urdf_ext._assemble.assemble` turns into
Pinocchio helical joints. The URDF link frames are aligned with the model frame and sit
at the origin of the joint that leads to the link.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING
from xml.sax.saxutils import quoteattr

import numpy as np
from lxml import etree

from . import _guard, _xml
from ._assemble import Collected, RawCoupling
from ._dialects import DRAKE_NS, drake_ball_constraint, sdf_pose
from ._joint_types import universal_axes_problem
from ._lazy import lazy_module
from ._model import ClosedLoopModel
from ._urdfplus import parse_urdfplus
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import networkx as nx
else:
    nx = lazy_module("networkx")

__all__ = ["MAX_INCLUDES", "MAX_INCLUDE_DEPTH", "SEARCH_PATH_VARIABLES", "parse_sdf", "search_path"]

_MODEL = "__model__"
_WORLD = "world"
#: SDFormat joint type → spanning-tree weight (heavier joints become loop joints first).
_WEIGHT = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "screw": 1, "universal": 2, "revolute2": 2,
           "ball": 3}
_LOOP_KIND = {"fixed": "fixed", "revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
              "screw": "helical", "universal": "universal", "revolute2": "universal", "ball": "spherical"}
#: Axes each joint type needs.
_AXES = {"revolute": 1, "continuous": 1, "prismatic": 1, "screw": 1, "universal": 2, "revolute2": 2, "gearbox": 2}
#: Environment variables whose folders ``model://`` URIs are looked up in (``os.pathsep``-separated).
SEARCH_PATH_VARIABLES = ("SDF_PATH", "GZ_SIM_RESOURCE_PATH")
#: Deepest chain of included files.
MAX_INCLUDE_DEPTH = 8
#: Most ``<include>`` elements expanded for one file.
MAX_INCLUDES = 256
#: Most elements read, the included files' included [-].
MAX_ELEMENTS = 200_000
#: Elements of a model that carry no kinematics (read silently).
_QUIET = {"static", "self_collide", "allow_auto_disable", "enable_wind", "pose", "plugin", "gripper", "", "link",
          "joint", "frame", "model", "include"}


def search_path() -> list[str]:
    """Folders of :data:`SEARCH_PATH_VARIABLES`, absolute, in order, each once."""
    folders: list[str] = []
    for variable in SEARCH_PATH_VARIABLES:
        folders += [str(Path(p).resolve()) for p in os.environ.get(variable, "").split(os.pathsep) if p.strip()]
    return list(dict.fromkeys(folders))


def _version(root: etree._Element) -> tuple[int, int]:
    text = root.get("version", "1.6")
    try:
        major, minor = (int(p) for p in text.strip().split(".")[:2])
    except ValueError:
        return (1, 6)
    return (major, minor)


@dataclass(frozen=True)
class _Scope:
    """Where names of one (nested or included) model live.

    Attributes:
        prefix: Scope of its entities in the analysed model (``""``, ``"inner::"``).
        model_frame: Name of its model frame (``__model__``, ``inner::__model__``).
        version: SDFormat version of the file it comes from.
        path: That file, for messages.
        directory: That file's folder (relative ``<include>`` URIs start there).
    """

    prefix: str
    model_frame: str
    version: tuple[int, int]
    path: str
    directory: Path | None

    def name(self, reference: str) -> str:
        """The scoped name of a frame reference made in this scope."""
        if reference == _WORLD:
            return _WORLD
        if reference == _MODEL:
            return self.model_frame
        return self.prefix + reference


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    element: etree._Element
    scope: _Scope
    pose: np.ndarray | None = None  # model frame
    axes: tuple[np.ndarray | None, np.ndarray | None] = (None, None)  # model frame
    pitch: float = 0.0  # helical pitch [m/rad] (screw joints)


def _child(element: etree._Element, tag: str) -> etree._Element | None:
    for sub in element:
        if _xml.local_name(sub) == tag:
            return sub
    return None


def _text(element: etree._Element | None) -> str:
    return (element.text or "").strip() if element is not None else ""


def _true(element: etree._Element | None) -> bool:
    return _text(element).lower() in ("1", "true")


class _Frames:
    """Poses of links, joints and frames in the model frame."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.relative: dict[str, tuple[str, np.ndarray, etree._Element]] = {}
        self.attached: dict[str, str] = {}
        self.resolved: dict[str, np.ndarray] = {_MODEL: np.eye(4), _WORLD: np.eye(4)}

    def add(self, name: str, relative_to: str, pose: np.ndarray, element: etree._Element, attached: str,
            path: str | None = None) -> None:
        if name in self.relative or name in (_MODEL, _WORLD):
            raise DescriptionError(path or self.path, _xml.describe(element), f"name {name!r} used twice among "
                                   "links, joints, frames and models", "give every link, joint, frame and nested "
                                   "model of a scope a unique name", element.sourceline)
        self.relative[name] = (relative_to, pose, element)
        self.attached[name] = attached

    def pose(self, name: str) -> np.ndarray:
        """Pose of a link, joint or frame in the model frame (chains of any length, no recursion).

        Raises:
            KeyError: ``name`` is no frame of the model.
            DescriptionError: A ``relative_to`` chain is a cycle or ends at an unknown frame.
        """
        if name in self.resolved:
            return self.resolved[name]
        if name not in self.relative:
            raise KeyError(name)
        chain: list[str] = []
        on_chain: set[str] = set()
        node = name
        while node not in self.resolved:
            if node in on_chain:
                element = self.relative[node][2]
                raise DescriptionError(self.path, _xml.describe(element), "poses are relative to each other in a "
                                       "cycle", "make relative_to end at a link or the model frame", element.sourceline)
            base, _, element = self.relative[node]
            if base not in self.relative and base not in self.resolved:
                raise DescriptionError(self.path, _xml.describe(element), f"pose is relative to unknown frame "
                                       f"{base!r}", "name a link, joint or frame of this model", element.sourceline)
            chain.append(node)
            on_chain.add(node)
            node = base
        for step in reversed(chain):
            base, pose, _ = self.relative[step]
            self.resolved[step] = self.resolved[base] @ pose
        return self.resolved[name]

    def link_of(self, name: str) -> str:
        """The link a frame is attached to (a link is attached to itself)."""
        seen: set[str] = set()
        while True:
            target = self.attached.get(name, name)
            if target == name or target in (_WORLD, _MODEL) or name in seen:
                return target
            seen.add(name)
            name = target


def _pose_of(element: etree._Element, scope: _Scope, default: str) -> tuple[str, np.ndarray]:
    """Scoped frame the element's pose is relative to, and the pose."""
    pose_el = _child(element, "pose")
    if pose_el is None:
        return default, np.eye(4)
    base = pose_el.get("relative_to") or pose_el.get("frame")
    return scope.name(base) if base else default, sdf_pose(pose_el.text, scope.path, pose_el)


def _mass(link: etree._Element, path: str) -> float:
    inertial = _child(link, "inertial")
    if inertial is None:
        return 1.0  # SDFormat's default inertial is a unit mass
    mass = _child(inertial, "mass")
    if mass is None or not _text(mass):
        return 1.0
    value = float(_xml.floats(_text(mass), 1, path, mass, "mass")[0])
    if value < 0:
        raise DescriptionError(path, _xml.describe(link), f"mass {value:g} is negative", "give a mass ≥ 0 [kg]",
                               mass.sourceline)
    return value


def _axis(joint: _Joint, tag: str, frames: _Frames) -> np.ndarray | None:
    """A joint axis in the model frame, in the frame its file's version puts it."""
    scope, path = joint.scope, joint.scope.path
    axis_el = _child(joint.element, tag)
    xyz = _child(axis_el, "xyz") if axis_el is not None else None
    if xyz is None:
        return None
    vector = _xml.floats(_text(xyz), 3, path, xyz, "xyz")
    norm = float(np.linalg.norm(vector))
    if norm < 1e-12:
        raise DescriptionError(path, _xml.describe(joint.element), f"<{tag}> has zero length",
                               "give a non-zero <xyz>", xyz.sourceline)
    vector = vector / norm
    assert joint.pose is not None and axis_el is not None
    expressed = xyz.get("expressed_in")
    if expressed and scope.version >= (1, 7):
        try:
            rotation = frames.pose(scope.name(expressed))[:3, :3]
        except KeyError as err:
            raise DescriptionError(path, _xml.describe(joint.element), f"axis expressed in unknown frame {expressed!r}",
                                   "name a link, joint or frame of this model", xyz.sourceline) from err
    elif scope.version < (1, 5) or (scope.version < (1, 7) and _true(_child(axis_el, "use_parent_model_frame"))):
        # SDFormat 1.4 axes are the model's (the 1.4 → 1.5 conversion adds use_parent_model_frame).
        rotation = frames.pose(scope.model_frame)[:3, :3]
    else:
        rotation = joint.pose[:3, :3]
    return rotation @ vector


def _pitch(joint: _Joint, warnings: list[str]) -> float:
    """Helical pitch [m/rad] of a screw joint, as its file's SDFormat version defines it.

    SDFormat ≥ 1.10: ``screw_thread_pitch`` [m/rev], positive for a right-handed thread
    (default 1), else the deprecated ``thread_pitch``. SDFormat ≤ 1.9: ``thread_pitch``
    [rad/m], positive for a left-handed thread (default 1). The lead L [m/rev] and the
    thread pitch p [rad/m] are related by L = −2π / p; the pitch is L / 2π.
    """
    scope, where = joint.scope, _xml.describe(joint.element)
    new, old = _child(joint.element, "screw_thread_pitch"), _child(joint.element, "thread_pitch")
    version = ".".join(str(v) for v in scope.version)
    if new is not None and scope.version >= (1, 10):
        lead = float(_xml.floats(_text(new) or None, 1, scope.path, new, "screw_thread_pitch")[0])
        return lead / (2.0 * math.pi)
    if new is not None:
        warnings.append(f"{scope.path}:{new.sourceline}: {where}: <screw_thread_pitch> is SDFormat 1.10 and later; "
                        f"this file is SDFormat {version}, whose <thread_pitch> is read")
    if old is None:
        if scope.version >= (1, 10):
            warnings.append(f"{scope.path}:{joint.element.sourceline}: {where}: screw joint without "
                            "<screw_thread_pitch>: SDFormat's default, 1 m per revolution, is used")
            return 1.0 / (2.0 * math.pi)
        warnings.append(f"{scope.path}:{joint.element.sourceline}: {where}: screw joint without <thread_pitch>: "
                        f"SDFormat {version}'s default, 1 rad/m (left-handed), is used")
        return -1.0
    value = float(_xml.floats(_text(old) or None, 1, scope.path, old, "thread_pitch")[0])
    if abs(value) < 1.0 / _xml.MAX_MAGNITUDE:
        raise DescriptionError(scope.path, where, f"thread_pitch {value:g} rad/m is a lead beyond "
                               f"{_xml.MAX_MAGNITUDE:g} m/rad", "give the thread's rotation per length [rad/m], or "
                               "use a prismatic joint", old.sourceline)
    return -1.0 / value


@dataclass
class _Read:
    """What was read of the analysed model, its nested and included models flattened."""

    path: str
    roots: Sequence[str | Path]
    frames: _Frames
    links: dict[str, etree._Element] = field(default_factory=dict)
    link_sources: dict[str, str] = field(default_factory=dict)
    joints: list[_Joint] = field(default_factory=list)
    collected: Collected = field(default_factory=Collected)
    elements: int = 0


def _include_target(include: etree._Element, scope: _Scope, roots: Sequence[str | Path]) -> Path:
    """The SDFormat file an ``<include>`` names, found locally (never over a network).

    Raises:
        DescriptionError: The URI is a network address, or names nothing readable.
    """
    uri = _text(_child(include, "uri"))
    where = f"<include uri={quoteattr(_xml.shorten(uri))}>"
    if not uri:
        raise DescriptionError(scope.path, "<include>", "has no <uri>", "write <uri>model://NAME</uri> or a path",
                               include.sourceline)
    scheme = uri.split("://", 1)[0].lower() if "://" in uri else ""
    if scheme not in ("", "model", "file"):
        raise DescriptionError(scope.path, where, f"names {uri!r}, which is on a network ({scheme}://); mechscrew "
                               "never downloads", "download the model and include it by a relative path, or as "
                               "model://NAME from a folder on SDF_PATH or GZ_SIM_RESOURCE_PATH", include.sourceline)
    rest = uri.split("://", 1)[1] if scheme else uri
    if scheme == "model":
        bases = ([scope.directory] if scope.directory is not None else []) + [Path(d) for d in search_path()]
        candidates = [base / rest for base in bases]
    else:
        candidates = [Path(rest) if Path(rest).is_absolute() or scope.directory is None else scope.directory / rest]
    for candidate in candidates:
        if candidate.is_dir():
            return _model_file(candidate, scope, where, include, roots)
        if candidate.is_file():
            return candidate
    searched = ", ".join(str(c) for c in candidates[:4]) or "no folder (SDF_PATH and GZ_SIM_RESOURCE_PATH are unset)"
    raise DescriptionError(scope.path, where, f"{uri!r} resolves to no file (looked for {searched})",
                           "put the model's folder on SDF_PATH or GZ_SIM_RESOURCE_PATH, or give a path relative to "
                           "this file", include.sourceline)


def _model_file(folder: Path, scope: _Scope, where: str, include: etree._Element,
                roots: Sequence[str | Path]) -> Path:
    """The SDFormat file of a model folder: the one ``model.config`` names, else ``model.sdf``."""
    config = folder / "model.config"
    if config.is_file():
        data = _read_confined(config, scope, where, include, roots)
        root = _xml.parse_bytes(data, str(config))
        names = [_text(e) for e in root.iter() if _xml.local_name(e) == "sdf" and _text(e)]
        if names:
            return folder / names[0]
    return folder / "model.sdf"


def _read_confined(target: Path, scope: _Scope, where: str, include: etree._Element,
                   roots: Sequence[str | Path]) -> bytes:
    try:
        return _guard.read_confined(target, roots, _xml.MAX_DOCUMENT_BYTES, "included file")
    except _guard.MissingFile as err:
        raise DescriptionError(scope.path, where, f"{target} cannot be read ({err.reason})",
                               "check the include's URI", include.sourceline) from err
    except _guard.FileRefused as err:
        raise DescriptionError(scope.path, where, err.reason, err.fix, include.sourceline) from err


def _load_include(include: etree._Element, scope: _Scope, roots: Sequence[str | Path], depth: int,
                  count: list[int]) -> tuple[etree._Element, _Scope]:
    """The ``<model>`` an ``<include>`` brings, with the scope of its own file (prefix not yet set)."""
    uri = _text(_child(include, "uri"))
    where = f"<include uri={quoteattr(_xml.shorten(uri))}>"
    if depth >= MAX_INCLUDE_DEPTH:
        raise DescriptionError(scope.path, where, f"includes nest more than {MAX_INCLUDE_DEPTH} deep",
                               "flatten the includes", include.sourceline)
    count[0] += 1
    if count[0] > MAX_INCLUDES:
        raise DescriptionError(scope.path, where, f"is include number {count[0]}; at most {MAX_INCLUDES} are read",
                               "include fewer models", include.sourceline)
    if _true(_child(include, "merge")) or (include.get("merge") or "").lower() in ("1", "true"):
        raise DescriptionError(scope.path, where, "merge-includes are not supported",
                               "include the model without merge (its names are then scoped)", include.sourceline)
    if _child(include, "placement_frame") is not None:
        raise DescriptionError(scope.path, where, "<placement_frame> is not supported",
                               "give the include's <pose> for the model frame", include.sourceline)
    target = _include_target(include, scope, roots)
    data = _read_confined(target, scope, where, include, roots)
    root = _xml.parse_bytes(data, str(target))
    if _xml.local_name(root) != "sdf":
        raise DescriptionError(str(target), f"<{_xml.local_name(root)}>", "included file is not SDFormat",
                               "include a file that starts with <sdf version=...>", root.sourceline)
    models = [e for e in root if _xml.local_name(e) == "model"]
    if len(models) != 1:
        raise DescriptionError(str(target), "<sdf>", f"included file has {len(models)} <model> elements",
                               "include a file with exactly one <model>", root.sourceline)
    return models[0], _Scope("", _MODEL, _version(root), str(target), target.parent)


def _read_model(model: etree._Element, scope: _Scope, read: _Read, depth: int, count: list[int]) -> str:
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
            base, pose = _pose_of(element, scope, scope.model_frame)
            frames.add(name, base, pose, element, name, path)
            read.links[name] = element
            read.link_sources[name] = path
            first_link = first_link or name
        elif tag == "frame":
            attached = scope.name(element.get("attached_to") or _MODEL)
            base, pose = _pose_of(element, scope, attached)
            frames.add(name, base, pose, element, attached, path)
        elif tag == "joint":
            kind = element.get("type", "")
            ends = []
            for end in ("parent", "child"):
                sub = _child(element, end)
                if not _text(sub):
                    raise DescriptionError(path, _xml.describe(element), f"has no <{end}>", f"add <{end}>LINK</{end}>",
                                           element.sourceline)
                ends.append(scope.name(_text(sub)))
            if kind not in _WEIGHT and kind != "gearbox":
                raise DescriptionError(
                    path, _xml.describe(element), f"joint type {kind!r} is not supported",
                    "use " + ", ".join(sorted([*_WEIGHT, "gearbox"])), element.sourceline,
                )
            base, pose = _pose_of(element, scope, ends[1])
            frames.add(name, base, pose, element, ends[1], path)
            read.joints.append(_Joint(name, kind, ends[0], ends[1], element, scope))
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


def _read_nested(element: etree._Element, scope: _Scope, read: _Read, depth: int, count: list[int]) -> str:
    """Read a nested ``<model>`` or an ``<include>`` as a scope of its own; return its canonical link."""
    if _xml.local_name(element) == "include":
        model, inner = _load_include(element, scope, read.roots, depth, count)
        name = _text(_child(element, "name")) or str(model.get("name") or "")
        pose_holder, static = element if _child(element, "pose") is not None else model, _child(element, "static")
        static = static if static is not None else _child(model, "static")
        depth += 1
    else:
        model, inner, name = element, scope, str(element.get("name"))
        pose_holder, static = element, _child(element, "static")
    if not name:
        raise DescriptionError(scope.path, _xml.describe(element), "included model has no name",
                               "give the include a <name>", element.sourceline)
    if model.get("placement_frame"):
        raise DescriptionError(inner.path, _xml.describe(model), "placement_frame is not supported",
                               "give the model's <pose> for its model frame", model.sourceline)
    prefix = scope.prefix + name + "::"
    nested = _Scope(prefix, prefix + _MODEL, inner.version, inner.path, inner.directory)
    if pose_holder is element:  # the pose is written in the including scope
        base, pose = _pose_of(pose_holder, scope, scope.model_frame)
    else:  # the included model's own pose is relative to the including model's frame
        pose_el = _child(model, "pose")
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
    if _true(static):  # a static nested model is part of the world: weld its links to it
        for link in list(read.links)[placeholder:]:
            weld = etree.Element("joint", name=f"{link}::static", type="fixed")
            read.joints.append(_Joint(weld.get("name", ""), "fixed", _WORLD, link, weld, nested, pose=None))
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
            wanted: str | None, warnings: list[str]) -> tuple[str, etree._Element, _Scope, bool]:
    """The model to analyse: its name (an include's ``<name>`` first), element, file scope, static flag.

    The one named ``wanted``, else the one non-static model with joints (or the one
    non-static model). World includes are read to learn their names; one that cannot be
    read is an error unless ``wanted`` names another model.
    """
    version = _version(root)
    own = _Scope("", _MODEL, version, path, directory)
    models, includes = _candidates(root, path)
    found: list[tuple[str, etree._Element, _Scope, bool]] = []
    failed: list[tuple[etree._Element, DescriptionError]] = []
    count = [0]
    for model in models:
        found.append((str(model.get("name") or ""), model, own, _true(_child(model, "static"))))
    for include in includes:
        given = _text(_child(include, "name"))
        if wanted is not None and given and given != wanted:
            warnings.append(f"{path}:{include.sourceline}: <include> {given!r} not read (--model {wanted})")
            continue
        try:
            model, scope = _load_include(include, own, roots, 0, count)
        except DescriptionError as err:
            failed.append((include, err))
            continue
        static = _child(include, "static")
        found.append((given or str(model.get("name") or ""), model, scope,
                      _true(static if static is not None else _child(model, "static"))))
    names = [name for name, *_ in found]
    if wanted is not None:
        chosen = [f for f in found if f[0] == wanted]
        if not chosen:
            if failed:
                raise failed[0][1]
            raise DescriptionError(path, "<sdf>", f"has no model named {wanted!r} (models: "
                                   f"{', '.join(repr(n) for n in names) or 'none'})", "give --model one of them",
                                   root.sourceline)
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
                               f"mechanism ({shown})", "choose one with --model NAME", root.sourceline)
    return chosen[0]


def _read(root: etree._Element, path: str, directory: Path | None, roots: Sequence[str | Path],
          wanted: str | None) -> tuple[str, _Read, etree._Element, bool]:
    warnings: list[str] = []
    name, model, scope, static = _choose(root, path, directory, roots, wanted, warnings)
    read = _Read(path, roots, _Frames(path))
    read.collected.warnings.extend(warnings)
    canonical = _read_model(model, scope, read, 0, [0])
    if not read.links:
        raise DescriptionError(scope.path, _xml.describe(model), "has no <link>", "describe at least one link",
                               model.sourceline)
    read.frames.attached[_MODEL] = canonical
    frames = read.frames
    for joint in read.joints:
        for end in ("parent", "child"):
            target = getattr(joint, end)
            if target == _WORLD and end == "parent":
                continue
            link = frames.link_of(target)
            if link == _MODEL:
                link = canonical
            if link not in read.links:
                sub = _child(joint.element, end)
                raise DescriptionError(joint.scope.path, _xml.describe(joint.element), f"<{end}> "
                                       f"{_text(sub) or target!r} is not a link",
                                       "name a <link> (or a frame attached to one) of this model",
                                       (sub if sub is not None else joint.element).sourceline)
            setattr(joint, end, link)
        joint.pose = frames.pose(joint.name)
        joint.axes = (_axis(joint, "axis", frames), _axis(joint, "axis2", frames))
        needs = _AXES.get(joint.kind, 0)
        if joint.axes[0] is None and needs >= 1 or joint.axes[1] is None and needs >= 2:
            raise DescriptionError(joint.scope.path, _xml.describe(joint.element), f"{joint.kind} joint lacks an axis",
                                   "add <axis><xyz>x y z</xyz></axis> (and <axis2> for two-axis joints)",
                                   joint.element.sourceline)
        if joint.kind == "screw":
            joint.pitch = _pitch(joint, read.collected.warnings)
    return name, read, model, static


def _fmt(vector: np.ndarray) -> str:
    return " ".join(f"{v:.17g}" for v in vector)


def parse_sdf(
    root: etree._Element,
    path: str,
    name_hint: str = "",
    floating: bool | None = None,
    extra: Collected | None = None,
    *,
    file: Path | None = None,
    roots: Sequence[str | Path] | None = None,
    model: str | None = None,
) -> ClosedLoopModel:
    """Read an SDFormat document into a :class:`ClosedLoopModel`.

    Args:
        root: The ``<sdf>`` element.
        path: File name for messages.
        name_hint: Name when the model has none.
        floating: Give the root link a free-flyer joint (refused when a joint names
            ``world`` or the model is static); ``None``: as SDFormat says, free when the
            model is not static and has no joint to ``world``.
        extra: Loops, contacts and flags from a sidecar file.
        file: The file itself (relative ``<include>`` URIs start at its folder).
        roots: Folders included files may be read from (default: the file's folder);
            the :data:`SEARCH_PATH_VARIABLES` folders are added.
        model: Name of the model to analyse in a world of several.

    Raises:
        DescriptionError: Unsupported or inconsistent content, naming the element and the fix.
    """
    directory = file.resolve().parent if file is not None else None
    allowed = list(roots) if roots is not None else ([str(directory)] if directory is not None else [])
    allowed += search_path()
    name, read, model_el, static = _read(root, path, directory, allowed, model)
    links, joints, collected, frames = read.links, read.joints, read.collected, read.frames
    world_joints = [j for j in joints if j.parent == _WORLD]
    if world_joints or static:
        if floating:
            what = "is a joint to the world" if world_joints else "is a static model"
            element = world_joints[0].element if world_joints else model_el
            raise DescriptionError(path, _xml.describe(element), what,
                                   "a model fixed to the world cannot float; drop --floating", None)
        if static and not world_joints:
            collected.base_reason = "SDFormat: static model"
    elif floating is None:
        floating = True
        collected.base_reason = "SDFormat: no joint to world"
    graph = nx.MultiGraph()
    graph.add_nodes_from(links)
    if world_joints:
        graph.add_node(_WORLD)
        root_link = _WORLD
    else:
        root_link = frames.attached.get(_MODEL) or next(iter(links))  # the canonical link
    for joint in joints:
        if joint.kind != "gearbox":
            graph.add_edge(joint.parent, joint.child, key=joint.name, weight=_WEIGHT[joint.kind])
    tree_keys = {key for _, _, key in nx.minimum_spanning_edges(graph, algorithm="kruskal", keys=True, data=False)}
    tree = nx.Graph()
    tree.add_nodes_from(graph.nodes)
    by_name = {j.name: j for j in joints}
    for key in tree_keys:
        joint = by_name[key]
        tree.add_edge(joint.parent, joint.child, joint=key)
    reached = nx.node_connected_component(tree, root_link)
    lost = [link for link in links if link not in reached]
    if lost:
        raise DescriptionError(read.link_sources[lost[0]], _xml.describe(links[lost[0]]), "is not connected to the "
                               "model by any joint", "attach it with a <joint>", links[lost[0]].sourceline)
    parent_of: dict[str, tuple[str, _Joint]] = {}
    for tail, head in nx.bfs_edges(tree, root_link):
        parent_of[head] = (tail, by_name[tree.edges[tail, head]["joint"]])

    world = {link: frames.pose(link) for link in links}
    world[_WORLD] = np.eye(4)
    lines = [f"<robot name={quoteattr(name or name_hint)}>"]

    def link_xml(link: str, mass: float) -> str:
        inertia = '<inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>'
        inertial = f'<inertial><mass value="{mass:.17g}"/>{inertia}</inertial>' if mass > 0 else ""
        return f"<link name={quoteattr(link)}>{inertial}</link>"

    def origin_xml(transform: np.ndarray) -> str:
        return f"<origin xyz=\"{_fmt(transform[:3, 3])}\" rpy=\"{_fmt(_rpy(transform[:3, :3]))}\"/>"

    limit = '<limit lower="-1e3" upper="1e3" effort="1" velocity="1"/>'
    lines.append(link_xml(root_link, 0.0 if root_link == _WORLD else _mass(links[root_link],
                                                                          read.link_sources[root_link])))
    for link in nx.bfs_tree(tree, root_link):
        if link == root_link:
            continue
        parent, joint = parent_of[link]
        assert joint.pose is not None
        lines.append(link_xml(link, _mass(links[link], read.link_sources[link])))
        if joint.kind == "fixed":
            lines.append(f"<joint name={quoteattr(joint.name)} type=\"fixed\"><parent link={quoteattr(parent)}/>"
                         f"<child link={quoteattr(link)}/>{origin_xml(np.linalg.solve(world[parent], world[link]))}"
                         "</joint>")
            continue
        local = [None if a is None else joint.pose[:3, :3].T @ a for a in joint.axes]
        if joint.kind in ("revolute", "continuous", "prismatic", "screw"):
            steps = [("prismatic" if joint.kind == "prismatic" else "revolute", local[0], joint.name)]
            if joint.kind == "screw":  # a revolute placeholder, made helical once built
                assert local[0] is not None
                collected.helical[joint.name] = (local[0] / np.linalg.norm(local[0]), joint.pitch)
        elif joint.kind == "ball":
            steps = [("revolute", e, f"{joint.name}::r{c}") for e, c in zip(np.eye(3), "xyz", strict=True)]
        else:
            steps = [("revolute", local[0], f"{joint.name}::r1"), ("revolute", local[1], f"{joint.name}::r2")]
        previous = parent
        for k, (kind, axis, jname) in enumerate(steps):
            assert axis is not None
            target = f"{link}::{joint.name}" if k == len(steps) - 1 else f"{joint.name}::link{k + 1}"
            lines.append(link_xml(target, 0.0))
            placement = np.linalg.solve(world[parent], joint.pose) if k == 0 else np.eye(4)
            lines.append(
                f"<joint name={quoteattr(jname)} type=\"{kind}\"><parent link={quoteattr(previous)}/>"
                f"<child link={quoteattr(target)}/>{origin_xml(placement)}<axis xyz=\"{_fmt(axis)}\"/>{limit}</joint>"
            )
            previous = target
        lines.append(
            f"<joint name={quoteattr(link + '::frame')} type=\"fixed\"><parent link={quoteattr(previous)}/>"
            f"<child link={quoteattr(link)}/>{origin_xml(np.linalg.solve(joint.pose, world[link]))}</joint>"
        )
    for joint in joints:
        if joint.name in tree_keys or joint.kind == "gearbox":
            continue
        assert joint.pose is not None
        kind = _LOOP_KIND[joint.kind]
        local = [None if a is None else joint.pose[:3, :3].T @ a for a in joint.axes]
        pitch_xml = f" pitch=\"{joint.pitch:.17g}\"" if kind == "helical" else ""
        axis_xml = ""
        if local[0] is not None and kind not in ("spherical", "fixed"):
            axis_xml += f"<axis xyz=\"{_fmt(local[0])}\"/>"
        if kind == "universal":
            assert local[0] is not None and local[1] is not None
            problem = universal_axes_problem(local[0], local[1])
            if problem:
                raise DescriptionError(joint.scope.path, _xml.describe(joint.element), problem,
                                       "give <axis2> at an angle to <axis> (any angle but 0° or 180°)",
                                       joint.element.sourceline)
            axis_xml += f"<axis2 xyz=\"{_fmt(local[1])}\"/>"
        lines.append(
            f"<loop name={quoteattr(joint.name)} type=\"{kind}\"{pitch_xml}>"
            f"<predecessor link={quoteattr(joint.parent)}>"
            f"{origin_xml(np.linalg.solve(world[joint.parent], joint.pose))}</predecessor>"
            f"<successor link={quoteattr(joint.child)}/>{axis_xml}</loop>"
        )
    for joint in joints:
        if joint.kind == "gearbox":
            lines.append(_gearbox(joint, parent_of, frames))
        for coupling in _mimic(joint, by_name, parent_of, collected.warnings):
            collected.couplings.append(coupling)
    lines.append("</robot>")
    document = _xml.parse_bytes("\n".join(lines).encode(), f"{path} (as URDF)")
    collected.merge(extra)
    return parse_urdfplus(document, path, name_hint, bool(floating), collected)


def _rpy(rotation: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = float(np.arcsin(-np.clip(rotation[2, 0], -1.0, 1.0)))
    if abs(rotation[2, 0]) < 1.0 - 1e-12:
        roll = float(np.arctan2(rotation[2, 1], rotation[2, 2]))
        yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    else:
        roll, yaw = float(np.arctan2(-rotation[1, 2], rotation[1, 1])), 0.0
    return np.array([roll, pitch, yaw])


_ONE_FREEDOM = ("revolute", "continuous", "prismatic", "screw")


def _tree_sign(joint: _Joint, parent_of: dict[str, tuple[str, _Joint]]) -> float | None:
    """+1 when the tree runs a one-freedom joint parent → child, −1 backwards, ``None`` for a chord."""
    forward, backward = parent_of.get(joint.child), parent_of.get(joint.parent)
    if forward is not None and forward[1] is joint:
        return 1.0
    if backward is not None and backward[1] is joint:
        return -1.0
    return None


def _mimic(joint: _Joint, by_name: dict[str, _Joint], parent_of: dict[str, tuple[str, _Joint]],
           warnings: list[str]) -> list[RawCoupling]:
    """The ``<axis><mimic>`` of a joint (SDFormat ≥ 1.11) as a coupling of the tree's coordinates.

    ``follower = multiplier · (leader − reference) + offset``: the rates keep the ratio
    ``multiplier`` (signs flipped for joints the tree runs backwards).
    """
    out = []
    scope, where = joint.scope, _xml.describe(joint.element)
    for tag in ("axis", "axis2"):
        axis_el = _child(joint.element, tag)
        mimic = _child(axis_el, "mimic") if axis_el is not None else None
        if mimic is None:
            continue
        if scope.version < (1, 11):
            warnings.append(f"{scope.path}:{mimic.sourceline}: {where}: <mimic> is SDFormat 1.11 and later; this "
                            f"file is SDFormat {'.'.join(str(v) for v in scope.version)}: ignored")
            continue
        leader = by_name.get(scope.name(mimic.get("joint") or ""))
        ratio_el = _child(mimic, "multiplier")
        ratio = float(_xml.floats(_text(ratio_el) or None, 1, scope.path,
                                  ratio_el if ratio_el is not None else mimic, "multiplier", (1.0,))[0])
        if leader is None:
            raise DescriptionError(scope.path, where, f"<mimic joint={mimic.get('joint')!r}> names no joint of "
                                   "this model", "name the leader joint", mimic.sourceline)
        if tag == "axis2" or (mimic.get("axis") or "axis") != "axis" or joint.kind not in _ONE_FREEDOM \
                or leader.kind not in _ONE_FREEDOM:
            raise DescriptionError(scope.path, where, "<mimic> is read between the axes of two one-freedom "
                                   "joints only", "couple revolute, prismatic or screw joints by their <axis>",
                                   mimic.sourceline)
        signs = _tree_sign(leader, parent_of), _tree_sign(joint, parent_of)
        if signs[0] is None or signs[1] is None:
            chord = leader.name if signs[0] is None else joint.name
            raise DescriptionError(scope.path, where, f"<mimic> couples joint {chord!r}, which closes a loop",
                                   "couple joints of the spanning tree (not loop-closing ones)", mimic.sourceline)
        out.append(RawCoupling(f"{joint.name}:mimic", leader.name, joint.name, ratio * signs[0] * signs[1], True,
                               where, mimic.sourceline))
    return out


def _gearbox(joint: _Joint, parent_of: dict[str, tuple[str, _Joint]], frames: _Frames) -> str:
    where, path = _xml.describe(joint.element), joint.scope.path
    reference = _text(_child(joint.element, "gearbox_reference_body"))
    if not reference:
        raise DescriptionError(path, where, "gearbox has no <gearbox_reference_body>",
                               "name the link both geared links turn against", joint.element.sourceline)
    reference = frames.link_of(joint.scope.name(reference))
    ratio_el = _child(joint.element, "gearbox_ratio")
    ratio = float(_xml.floats(_text(ratio_el) or None, 1, path, ratio_el if ratio_el is not None else joint.element,
                              "gearbox_ratio", (1.0,))[0])
    signs = []
    for link, axis in ((joint.parent, joint.axes[0]), (joint.child, joint.axes[1])):
        assert axis is not None
        entry = parent_of.get(link)
        if entry is None or entry[0] != reference or entry[1].kind not in ("revolute", "continuous"):
            raise DescriptionError(
                path, where, f"link {link!r} does not turn on a revolute joint from reference body {reference!r}",
                "join both geared links to the gearbox reference body with revolute joints", joint.element.sourceline,
            )
        tree_axis = entry[1].axes[0]
        assert tree_axis is not None
        if entry[1].parent != reference:  # the tree runs the joint backwards
            tree_axis = -tree_axis
        cosine = float(axis @ tree_axis)
        if abs(cosine) < 1e-6:
            raise DescriptionError(path, where, f"gearbox axis at {link!r} is perpendicular to its joint",
                                   "give gearbox axes along the geared joints' axes", joint.element.sourceline)
        signs.append(np.sign(cosine))
    # SDFormat: θ_child = −ratio · θ_parent, both measured against the reference body.
    value = -ratio * signs[0] / signs[1]
    return (f"<coupling name={quoteattr(joint.name)}><predecessor link={quoteattr(joint.parent)}/>"
            f"<successor link={quoteattr(joint.child)}/><ratio value=\"{value:.17g}\"/></coupling>")
