"""SDFormat names and poses: the file's version, scopes, frames and poses relative to frames.

* :func:`sdf_version`: the ``<sdf version>`` a file's rules come from (1.6 when unreadable);
* :class:`Scope`: where the names of one (nested or included) model live, and the
  version and file they come from;
* :class:`Frames`: poses of links, joints, frames and model frames in the analysed
  model's frame, resolved through ``relative_to`` chains, and the link each frame is
  attached to; :func:`pose_of` reads an element's ``<pose>`` in its scope;
* ``child_of``, ``text_of``, ``is_true``: the element readers every SDFormat module uses.

Part of the SDFormat reader (:mod:`urdf_ext._sdf`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree

from . import _xml
from ._dialects import sdf_pose
from .exceptions import DescriptionError

__all__ = ["MODEL", "WORLD", "Frames", "Scope", "child_of", "pose_of", "text_of", "is_true", "sdf_version"]

MODEL = "__model__"
WORLD = "world"

def sdf_version(root: etree._Element) -> tuple[int, int]:
    text = root.get("version", "1.6")
    try:
        major, minor = (int(p) for p in text.strip().split(".")[:2])
    except ValueError:
        return (1, 6)
    return (major, minor)


@dataclass(frozen=True)
class Scope:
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
        if reference == WORLD:
            return WORLD
        if reference == MODEL:
            return self.model_frame
        return self.prefix + reference

def child_of(element: etree._Element, tag: str) -> etree._Element | None:
    for sub in element:
        if _xml.local_name(sub) == tag:
            return sub
    return None


def text_of(element: etree._Element | None) -> str:
    return (element.text or "").strip() if element is not None else ""


def is_true(element: etree._Element | None) -> bool:
    return text_of(element).lower() in ("1", "true")


class Frames:
    """Poses of links, joints and frames in the model frame."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.relative: dict[str, tuple[str, np.ndarray, etree._Element]] = {}
        self.attached: dict[str, str] = {}
        self.resolved: dict[str, np.ndarray] = {MODEL: np.eye(4), WORLD: np.eye(4)}

    def add(self, name: str, relative_to: str, pose: np.ndarray, element: etree._Element, attached: str,
            path: str | None = None) -> None:
        if name in self.relative or name in (MODEL, WORLD):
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
            if target == name or target in (WORLD, MODEL) or name in seen:
                return target
            seen.add(name)
            name = target


def pose_of(element: etree._Element, scope: Scope, default: str) -> tuple[str, np.ndarray]:
    """Scoped frame the element's pose is relative to, and the pose."""
    pose_el = child_of(element, "pose")
    if pose_el is None:
        return default, np.eye(4)
    base = pose_el.get("relative_to") or pose_el.get("frame")
    return scope.name(base) if base else default, sdf_pose(pose_el.text, scope.path, pose_el)
