"""Sidecar TOML files: loops, ground contacts and actuated joints for a file one must not edit.

Example (a quadruped standing on four feet with friction)::

    floating_base = true          # free-flyer root (default: true when there are contacts)
    actuated = ["FL_HFE", "FL_KFE"]

    [[contact]]
    link = "FL_FOOT"
    type = "point_friction"       # point | point_friction | line | plane | flat_foot
    point = [0.0, 0.0, 0.0]       # contact point in the link frame [m]
    normal = [0.0, 0.0, 1.0]      # ground normal, world frame
    # edge = [1.0, 0.0, 0.0]      # line contacts: edge direction, world frame

    [[loop]]
    name = "rod"
    type = "spherical"            # any URDF+ loop type
    predecessor = "link_a"
    successor = "link_b"
    xyz = [0.1, 0.0, 0.0]         # loop frame in the predecessor link frame [m]
    rpy = [0.0, 0.0, 0.0]         # [rad]
    axis = [0.0, 0.0, 1.0]        # loop frame (axis2 for universal loops)

The ground plane passes through each contact point at the reference configuration.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import _guard, _xml
from ._assemble import CONTACT_TYPES, GROUND, Collected, RawLoop
from ._joint_types import LOOP_TYPES, universal_axes_problem
from .exceptions import DescriptionError

__all__ = ["MAX_SIDECAR_BYTES", "MAX_SIDECAR_ENTRIES", "Sidecar", "read_sidecar"]

#: Largest sidecar file read [bytes].
MAX_SIDECAR_BYTES = 1024 * 1024
#: Most contacts (and, separately, loops and actuated joints) in one sidecar file.
MAX_SIDECAR_ENTRIES = 256

_TOP_KEYS = {"floating_base", "actuated", "contact", "loop", "tolerance"}  # [tolerance]: read by mechscrew assemble
_CONTACT_KEYS = {"link", "type", "name", "point", "normal", "edge"}
_LOOP_KEYS = {"name", "type", "predecessor", "successor", "xyz", "rpy", "axis", "axis2", "pitch"}


@dataclass
class Sidecar(Collected):
    """What a sidecar file adds: loops and contacts, actuated joints, a floating base.

    ``floating`` is ``None`` when the file does not say; URDF and SDFormat robots with
    contacts then get a free-flyer root, MJCF ones keep their ``<freejoint/>``.
    """

    floating: bool | None = None


def _vector(table: dict[str, Any], key: str, path: str, where: str, default: tuple[float, ...] | None,
            unit: bool = False) -> np.ndarray:
    value = table.get(key)
    if value is None:
        if default is None:
            raise DescriptionError(path, where, f"has no {key}", f"add {key} = [x, y, z]")
        return np.array(default, dtype=float)
    if not isinstance(value, list) or len(value) != 3 or not all(_number(v) for v in value):
        raise DescriptionError(path, where, f"{key} = {_xml.clip(repr(value))} is not three finite numbers",
                               f"write {key} = [x, y, z]")
    if any(abs(v) > _xml.MAX_MAGNITUDE for v in value):
        raise DescriptionError(path, where, f"{key} = {_xml.clip(repr(value))} is not physical",
                               f"give {key} within ±{_xml.MAX_MAGNITUDE:g} (m, rad)")
    vector = np.array(value, dtype=float)
    if unit:
        norm = float(np.linalg.norm(vector))
        if norm < 1e-12:
            raise DescriptionError(path, where, f"{key} has zero length", f"give a non-zero {key}")
        vector /= norm
    return vector


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _string(table: dict[str, Any], key: str, path: str, where: str) -> str:
    value = table.get(key)
    if not isinstance(value, str) or not value:
        raise DescriptionError(path, where, f"has no {key} (a string)", f'add {key} = "..."')
    return value


def _check_keys(table: Any, allowed: set[str], path: str, where: str) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise DescriptionError(path, where, "is not a table", "write it as [[contact]] or [[loop]] with key = value")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise DescriptionError(path, where, f"unknown key {unknown[0]!r}", "use " + ", ".join(sorted(allowed)))
    return table


def _contact(table: dict[str, Any], path: str, index: int) -> RawLoop:
    where = f"[[contact]] #{index + 1}"
    table = _check_keys(table, _CONTACT_KEYS, path, where)
    link = _string(table, "link", path, where)
    where = f"[[contact]] #{index + 1} (link {link!r})"
    kind = table.get("type", "point_friction")
    if not isinstance(kind, str) or kind not in CONTACT_TYPES:
        raise DescriptionError(path, where, f"contact type {_xml.clip(repr(kind))} does not exist",
                               "use one of " + ", ".join(sorted(CONTACT_TYPES)))
    name = table.get("name", link)
    if not isinstance(name, str) or not name:
        raise DescriptionError(path, where, "name is not a string", 'write name = "..."')
    point = np.eye(4)
    point[:3, 3] = _vector(table, "point", path, where, (0.0, 0.0, 0.0))
    normal = _vector(table, "normal", path, where, (0.0, 0.0, 1.0), unit=True)
    edge = np.array([1.0, 0.0, 0.0])
    if CONTACT_TYPES[kind] == "revolute":
        edge = _vector(table, "edge", path, where, None, unit=True)
        if np.linalg.norm(edge - (edge @ normal) * normal) < 1e-6:
            raise DescriptionError(path, where, "edge is along the normal",
                                   "give an edge direction in the ground plane")
    return RawLoop(name, CONTACT_TYPES[kind], GROUND, link, None, point, edge, element=where, role="contact",
                   normal=normal, source=path)


def _loop(table: dict[str, Any], path: str, index: int) -> RawLoop:
    where = f"[[loop]] #{index + 1}"
    table = _check_keys(table, _LOOP_KEYS, path, where)
    name = _string(table, "name", path, where)
    where = f'[[loop]] "{name}"'
    kind = _string(table, "type", path, where)
    if kind not in LOOP_TYPES:
        raise DescriptionError(path, where, f"loop type {kind!r} does not exist", "use one of " + ", ".join(
            sorted(LOOP_TYPES)))
    frame = np.eye(4)
    frame[:3, :3] = _xml.rpy_matrix(_vector(table, "rpy", path, where, (0.0, 0.0, 0.0)))
    frame[:3, 3] = _vector(table, "xyz", path, where, (0.0, 0.0, 0.0))
    needs_axis = kind not in ("fixed", "spherical", "ball")
    axis = _vector(table, "axis", path, where, None if needs_axis else (1.0, 0.0, 0.0), unit=True)
    axis2 = _vector(table, "axis2", path, where, None, unit=True) if kind == "universal" else None
    problem = universal_axes_problem(axis, axis2) if axis2 is not None else None
    if problem:
        raise DescriptionError(path, where, problem, "give axis2 at an angle to axis (any angle but 0° or 180°)")
    pitch = table.get("pitch", 0.0)
    if not _number(pitch) or abs(pitch) > _xml.MAX_MAGNITUDE:
        raise DescriptionError(path, where, f"pitch = {_xml.clip(repr(pitch))} is not a physical number",
                               f"write pitch = NUMBER [m/rad], within ±{_xml.MAX_MAGNITUDE:g}")
    return RawLoop(name, kind, _string(table, "predecessor", path, where), _string(table, "successor", path, where),
                   frame, None, axis, axis2, float(pitch), element=where, source=path)


def read_sidecar(path: str | Path) -> Sidecar:
    """Read a sidecar TOML file.

    Raises:
        DescriptionError: The file cannot be read, is not TOML, or has unknown keys or
            bad values; the message names the table and the fix.
    """
    name = str(path)
    try:  # a regular file only (a FIFO would block), bounded in size
        raw = _guard.read_confined(path, ["/"], MAX_SIDECAR_BYTES, "sidecar file")
    except _guard.FileRefused as err:
        raise DescriptionError(name, "file", err.reason, err.fix, hint=err.hint) from err
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        message = " ".join(str(err).split())
        raise DescriptionError(name, "document", f"is not valid TOML ({_xml.clip(message, 120)})",
                               "fix the TOML syntax") from err
    except RecursionError as err:
        raise DescriptionError(name, "document", "nests arrays or tables too deeply",
                               "write flat tables of numbers and strings") from err
    data = _check_keys(data, _TOP_KEYS, name, "top level")
    out = Sidecar()
    for key, builder in (("contact", _contact), ("loop", _loop)):
        items = data.get(key, [])
        if not isinstance(items, list):
            raise DescriptionError(name, key, "is not an array of tables", f"write each as [[{key}]]")
        if len(items) > MAX_SIDECAR_ENTRIES:
            raise DescriptionError(name, f"[[{key}]]", f"{len(items)} entries; at most {MAX_SIDECAR_ENTRIES} are read",
                                   "describe fewer contacts and loops")
        out.loops.extend(builder(item, name, k) for k, item in enumerate(items))
    actuated = data.get("actuated", [])
    if not isinstance(actuated, list) or len(actuated) > MAX_SIDECAR_ENTRIES or not all(
            isinstance(j, str) and j for j in actuated):
        raise DescriptionError(name, "actuated", "is not a list of joint names", 'write actuated = ["j1", "j2"]')
    out.independent.update({j: True for j in actuated})
    floating = data.get("floating_base")
    if floating is not None and not isinstance(floating, bool):
        raise DescriptionError(name, "floating_base", "is not true or false", "write floating_base = true")
    out.floating = floating
    return out
