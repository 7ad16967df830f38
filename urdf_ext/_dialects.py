"""Loop closures written in other tools' URDF dialects.

- Drake: ``<drake:ball_constraint>`` (bodies A and B, points ``p_AP`` and ``p_BQ``).
- Isaac Sim: ``<loop_joint type=...>`` with ``<link1 link xyz rpy/>`` and ``<link2 .../>``.
- Gazebo: ``<gazebo><joint type=...><parent/><child/><pose/><axis/></joint></gazebo>``, an
  SDFormat joint whose pose is given in the child link's frame.
"""

from __future__ import annotations

import numpy as np
from lxml import etree

from . import _xml
from ._assemble import RawLoop
from ._joint_types import universal_axes_problem
from .exceptions import DescriptionError

__all__ = ["DRAKE_NS", "drake_ball_constraint", "gazebo_joints", "isaac_loop_joint", "sdf_pose"]

#: Drake's URDF/SDFormat extension namespace.
DRAKE_NS = "http://drake.mit.edu"

_ISAAC_TYPES = {"spherical": "spherical", "ball": "spherical", "revolute": "revolute", "continuous": "revolute",
                "prismatic": "prismatic", "fixed": "fixed"}
_GAZEBO_TYPES = {"ball": "spherical", "revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
                 "fixed": "fixed", "universal": "universal"}


def _child(element: etree._Element, tag: str) -> etree._Element | None:
    for sub in element:
        if _xml.local_name(sub) == tag:
            return sub
    return None


def _text_or(element: etree._Element | None, attribute: str) -> str | None:
    if element is None:
        return None
    value = element.get(attribute)
    return value if value is not None else (element.text or "").strip() or None


def sdf_pose(text: str | None, path: str, element: etree._Element) -> np.ndarray:
    """4×4 transform of an SDFormat ``x y z roll pitch yaw`` pose (identity when empty)."""
    transform = np.eye(4)
    if text is None or not text.strip():
        return transform
    degrees = (element.get("degrees") or "").strip().lower() == "true"
    if (element.get("rotation_format") or "euler_rpy") == "quat_xyzw":
        values = _xml.floats(text, 7, path, element, "pose")
        norm = float(np.linalg.norm(values[3:]))
        if not norm > 1e-9:  # normalised, a zero quaternion is NaN: refused by name, not as 'nan nan nan'
            raise DescriptionError(path, _xml.describe(element), f"rotation_format=\"quat_xyzw\" quaternion "
                                   f"{' '.join(f'{v:g}' for v in values[3:])} is zero (no rotation)",
                                   "give a unit quaternion x y z w, e.g. 0 0 0 1 for none", element.sourceline)
        x, y, z, w = values[3:] / norm
        transform[:3, :3] = np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ])
    else:
        values = _xml.floats(text, 6, path, element, "pose")
        angles = np.radians(values[3:]) if degrees else values[3:]
        transform[:3, :3] = _xml.rpy_matrix(angles)
    transform[:3, 3] = values[:3]
    return transform


def drake_ball_constraint(element: etree._Element, path: str, index: int) -> RawLoop:
    """A spherical loop from ``<drake:ball_constraint>`` (attribute or text form)."""
    where = _xml.describe(element)
    parts = {}
    for tag in ("body_A", "body_B", "p_AP", "p_BQ"):
        sub = _child(element, f"ball_constraint_{tag}")
        value = _text_or(sub, "name" if tag.startswith("body") else "value")
        if value is None:
            raise DescriptionError(
                path, where, f"has no <drake:ball_constraint_{tag}>",
                f"add <drake:ball_constraint_{tag} {'name' if tag.startswith('body') else 'value'}=...>",
                element.sourceline,
            )
        parts[tag] = value
    frames = []
    for tag in ("p_AP", "p_BQ"):
        frame = np.eye(4)
        frame[:3, 3] = _xml.floats(parts[tag], 3, path, element, f"drake:ball_constraint_{tag}")
        frames.append(frame)
    name = element.get("name") or f"drake_ball_constraint_{index}"
    return RawLoop(name, "spherical", parts["body_A"], parts["body_B"], frames[0], frames[1], np.array([1.0, 0, 0]),
                   element=where, line=element.sourceline, source=path)


def isaac_loop_joint(element: etree._Element, path: str) -> RawLoop:
    """A loop from Isaac Sim's ``<loop_joint>``."""
    where = _xml.describe(element)
    name = element.get("name")
    if not name:
        raise DescriptionError(path, "<loop_joint>", "has no name", 'add name="..."', element.sourceline)
    kind = _ISAAC_TYPES.get(element.get("type", ""))
    if kind is None:
        raise DescriptionError(
            path, where, f"loop_joint type {element.get('type')!r} is not supported",
            "use one of " + ", ".join(sorted(_ISAAC_TYPES)), element.sourceline,
        )
    ends, frames = [], []
    for tag in ("link1", "link2"):
        sub = _child(element, tag)
        if sub is None or not sub.get("link"):
            raise DescriptionError(path, where, f"has no <{tag} link=...>", f'add <{tag} link="LINK" xyz rpy/>',
                                   element.sourceline)
        ends.append(str(sub.get("link")))
        frames.append(_xml.origin(sub, path))
    axis_el = _child(element, "axis")
    if kind in ("revolute", "prismatic") and axis_el is None:
        raise DescriptionError(path, where, f"{kind} loop_joint has no <axis>", 'add <axis xyz="x y z"/>',
                               element.sourceline)
    axis = _xml.unit_axis(axis_el, path) if axis_el is not None else np.array([1.0, 0.0, 0.0])
    return RawLoop(name, kind, ends[0], ends[1], frames[0], frames[1], axis, element=where,
                   line=element.sourceline, source=path)


def gazebo_joints(gazebo: etree._Element, path: str) -> list[RawLoop]:
    """Loops closed by SDFormat ``<joint>`` elements inside a URDF ``<gazebo>`` block."""
    out = []
    for element in gazebo:
        if _xml.local_name(element) != "joint":
            continue
        where = _xml.describe(element)
        name = element.get("name")
        kind = _GAZEBO_TYPES.get(element.get("type", ""))
        if not name or kind is None:
            raise DescriptionError(
                path, where, f"gazebo joint needs a name and a type among {', '.join(sorted(_GAZEBO_TYPES))}",
                'write <joint name="..." type="ball">', element.sourceline,
            )
        ends = []
        for tag in ("parent", "child"):
            sub = _child(element, tag)
            link = (sub.text or "").strip() if sub is not None else ""
            if not link:
                raise DescriptionError(path, where, f"has no <{tag}>", f"add <{tag}>LINK</{tag}>", element.sourceline)
            ends.append(link)
        pose_el = _child(element, "pose")
        frame = sdf_pose(pose_el.text if pose_el is not None else None, path, pose_el if pose_el is not None
                         else element)
        axes: list[np.ndarray | None] = []
        for tag in ("axis", "axis2"):
            sub = _child(element, tag)
            xyz = _child(sub, "xyz") if sub is not None else None
            if xyz is None:
                axes.append(None)
                continue
            vector = _xml.floats((xyz.text or "").strip(), 3, path, xyz, "xyz")
            if np.linalg.norm(vector) < 1e-12:
                raise DescriptionError(path, where, "axis has zero length", "give a non-zero <xyz>", xyz.sourceline)
            use_model = _child(sub, "use_parent_model_frame") if sub is not None else None
            if use_model is not None and (use_model.text or "").strip() in ("1", "true"):
                raise DescriptionError(
                    path, where, "use_parent_model_frame is not supported in a URDF <gazebo> joint",
                    "give the axis in the joint frame", use_model.sourceline,
                )
            axes.append(vector / np.linalg.norm(vector))
        if kind in ("revolute", "prismatic", "universal") and axes[0] is None:
            raise DescriptionError(path, where, f"{kind} joint has no <axis><xyz>", "add <axis><xyz>x y z</xyz></axis>",
                                   element.sourceline)
        if kind == "universal" and axes[1] is None:
            raise DescriptionError(path, where, "universal joint has no <axis2>", "add <axis2><xyz>..</xyz></axis2>",
                                   element.sourceline)
        axis = axes[0] if axes[0] is not None else np.array([1.0, 0.0, 0.0])
        problem = universal_axes_problem(axis, axes[1]) if kind == "universal" and axes[1] is not None else None
        if problem:
            raise DescriptionError(path, where, problem,
                                   "give <axis2> at an angle to <axis> (any angle but 0° or 180°)", element.sourceline)
        out.append(RawLoop(name, kind, ends[0], ends[1], None, frame, axis, axes[1], element=where,
                           line=element.sourceline, source=path))
    return out
