"""Checks of untrusted descriptions before (and after) Pinocchio reads them.

Native parsers accept what they should not: urdfdom prints an error for ``<mass
value="abc"/>`` and goes on, Pinocchio's MJCF parser reads ``pos="nan 0 0"`` as a NaN,
and a value of 1e308 overflows the analysis long after the file was read. These checks
refuse such files up front, naming the element and its line:

- :func:`check_urdf`: every number urdfdom parses (origins, inertials, geometry, limits,
  dynamics, mimics) is a finite decimal within ±:data:`urdf_ext._xml.MAX_MAGNITUDE`, the
  elements urdfdom requires are there (a robot name, ``<limit>`` on revolute and
  prismatic joints, a mass and an inertia in every ``<inertial>``);
- :func:`check_mjcf`: the same for MJCF placement, axis, range and inertia attributes,
  and non-zero joint axes and quaternions;
- :func:`check_assembled`: on the built model, every joint placement, loop frame,
  coupling ratio and pitch is finite and bounded, and no loop is named like a tree
  joint (the names designate joints on the command line and in reports);
- :func:`check_freedom_names`: no generated freedom name (``S2:rx`` of a folded ball
  joint ``S2``) is also the name of another joint, loop or freedom.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from . import _xml
from .exceptions import DescriptionError

if TYPE_CHECKING:
    from ._assemble import RawCoupling, RawLoop
    from ._model import LoopJoint, TreeJoint

from ._lazy import lazy_module

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["check_assembled", "check_freedom_names", "check_mjcf", "check_urdf"]

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
_GEOMETRY = {"box": {"size": 3}, "cylinder": {"radius": 1, "length": 1}, "sphere": {"radius": 1},
             "capsule": {"radius": 1, "length": 1}, "mesh": {"scale": 3}}
_GEOMETRY_REQUIRED = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",),
                      "capsule": ("radius", "length"), "mesh": ("filename",)}
_JOINT_NUMBERS = {"limit": ("lower", "upper", "effort", "velocity"), "dynamics": ("damping", "friction"),
                  "calibration": ("rising", "falling"),
                  "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
                  "mimic": ("multiplier", "offset")}
#: Limits are not used by the analysis but urdfdom parses them; real files write 1e16 for "none".
_LIMIT_BOUND = 1e300


def _children(element: etree._Element, tag: str) -> list[etree._Element]:
    return [sub for sub in element if _xml.local_name(sub) == tag and _xml.namespace(sub) is None]


def _scalar(element: etree._Element, key: str, path: str, bound: float = _xml.MAX_MAGNITUDE,
            required: bool = False) -> float | None:
    text = element.get(key)
    if text is None:
        if required:
            raise DescriptionError(path, _xml.describe(element), f"has no {key} attribute",
                                   f'add {key}="NUMBER"', element.sourceline)
        return None
    values = _xml.numbers(text, path, element, key, bound)
    if len(values) != 1:
        raise DescriptionError(path, _xml.describe(element), f"{key}={_xml.shorten(text)} is not one number",
                               f'write {key}="NUMBER"', element.sourceline)
    return values[0]


def _origin(element: etree._Element, path: str) -> None:
    for sub in _children(element, "origin"):
        _xml.origin(sub, path)


def _inertial(link: etree._Element, path: str) -> None:
    for inertial in _children(link, "inertial"):
        _origin(inertial, path)
        where = f'<inertial> of <link name="{link.get("name")}">'
        masses = _children(inertial, "mass")
        if not masses:
            raise DescriptionError(path, where, "has no <mass>", 'add <mass value="KG"/>', inertial.sourceline)
        mass = _scalar(masses[0], "value", path, required=True)
        if mass is not None and mass < 0:
            raise DescriptionError(path, where, f"mass {mass:g} is negative", "give a mass ≥ 0 [kg]",
                                   masses[0].sourceline)
        inertias = _children(inertial, "inertia")
        if not inertias:
            raise DescriptionError(path, where, "has no <inertia>", "add <inertia ixx ixy ixz iyy iyz izz/>",
                                   inertial.sourceline)
        for key in _INERTIA:
            _scalar(inertias[0], key, path, required=True)


def _shapes(link: etree._Element, path: str) -> None:
    for tag in ("visual", "collision"):
        for item in _children(link, tag):
            _origin(item, path)
            for geometry in _children(item, "geometry"):
                for shape in geometry:
                    kind = _xml.local_name(shape)
                    if kind not in _GEOMETRY:
                        continue
                    for key in _GEOMETRY_REQUIRED[kind]:
                        if shape.get(key) is None:
                            raise DescriptionError(path, f"<{kind}> in <link name=\"{link.get('name')}\">",
                                                   f"has no {key}", f'add {key}="..."', shape.sourceline)
                    for key, count in _GEOMETRY[kind].items():
                        if shape.get(key) is not None:
                            _xml.floats(shape.get(key), count, path, shape, key)
            for material in _children(item, "material"):
                _color(material, path)


def _color(material: etree._Element, path: str) -> None:
    for color in _children(material, "color"):
        _xml.floats(color.get("rgba"), 4, path, color, "rgba", (0.0, 0.0, 0.0, 1.0))


def check_urdf(root: etree._Element, path: str) -> None:
    """Refuse what urdfdom would refuse, or read as garbage, in a ``<robot>``, naming the element.

    Raises:
        DescriptionError: No robot name; a malformed, non-finite or non-physical number;
            an ``<inertial>`` without mass or inertia; a revolute or prismatic joint
            without ``<limit effort velocity>``.
    """
    if not (root.get("name") or "").strip():
        raise DescriptionError(path, "<robot>", "has no name", 'add name="..." to <robot>', root.sourceline)
    for element in root:
        if _xml.namespace(element) is not None:
            continue
        tag = _xml.local_name(element)
        if tag == "link":
            _inertial(element, path)
            _shapes(element, path)
        elif tag == "material":
            _color(element, path)
        elif tag == "joint":
            _joint(element, path)


def _joint(joint: etree._Element, path: str) -> None:
    kind = joint.get("type", "")
    for tag, keys in _JOINT_NUMBERS.items():
        for sub in _children(joint, tag):
            for key in keys:
                _scalar(sub, key, path, _LIMIT_BOUND if tag in ("limit", "safety_controller") else _xml.MAX_MAGNITUDE)
    limits = _children(joint, "limit")
    if kind in ("revolute", "prismatic") and not limits:
        raise DescriptionError(path, _xml.describe(joint), f"{kind} joint has no <limit>",
                               'add <limit lower="..." upper="..." effort="..." velocity="..."/> '
                               '(or make it type="continuous")', joint.sourceline)
    for limit in limits:
        for key in ("effort", "velocity"):
            if kind in ("revolute", "prismatic") and limit.get(key) is None:
                raise DescriptionError(path, _xml.describe(joint), f"<limit> has no {key}",
                                       f'add {key}="..." to <limit>', limit.sourceline)
    for mimic in _children(joint, "mimic"):
        if not mimic.get("joint"):
            raise DescriptionError(path, _xml.describe(joint), "<mimic> names no joint", 'add joint="LEADER"',
                                   mimic.sourceline)
    for safety in _children(joint, "safety_controller"):
        if safety.get("k_velocity") is None:
            raise DescriptionError(path, _xml.describe(joint), "<safety_controller> has no k_velocity",
                                   'add k_velocity="..."', safety.sourceline)


# -- MJCF ---------------------------------------------------------------------------------

#: MJCF attribute → numbers it holds (several counts where MuJoCo allows them).
_MJCF_NUMBERS: dict[str, tuple[int, ...]] = {
    "pos": (3,), "quat": (4,), "axisangle": (4,), "euler": (3,), "xyaxes": (6,), "zaxis": (3,), "axis": (3,),
    "fromto": (6,), "size": (1, 2, 3), "range": (2,), "ref": (1,), "springref": (1,), "mass": (1,),
    "diaginertia": (3,), "fullinertia": (6,), "anchor": (3,), "relpose": (7,), "polycoef": (5,),
    "stiffness": (1,), "damping": (1,), "armature": (1,), "frictionloss": (1,), "density": (1,),
}
#: Attributes whose direction matters: zero is refused.
_DIRECTIONS = {"axis": 3, "zaxis": 3, "quat": 4}
#: Elements whose numbers place bodies and joints (other elements are left to MuJoCo's rules).
_MJCF_PLACING = {"body", "joint", "geom", "site", "inertial", "frame", "camera", "light", "freejoint", "connect",
                 "weld", "default"}


def check_mjcf(document: etree._Element, path: str) -> None:
    """Refuse malformed, non-finite or non-physical numbers in an MJCF model, and zero axes.

    Several ``<worldbody>`` sections (a Menagerie ``scene.xml`` adds one to the robot it
    includes) are MJCF: MuJoCo merges them, in document order, when it compiles the model.

    Raises:
        DescriptionError: Naming the element, the attribute and its line.
    """
    for element in document.iter():
        if not isinstance(element.tag, str):
            continue
        tag = element.tag
        parent = element.getparent()
        in_default = parent is not None and parent.tag == "default"
        if tag not in _MJCF_PLACING and not in_default and not (parent is not None and parent.tag == "equality"):
            continue
        for key, counts in _MJCF_NUMBERS.items():
            text = element.get(key)
            if text is None:
                continue
            values = _xml.numbers(text, path, element, key)
            if len(values) not in counts:
                raise DescriptionError(path, _xml.describe(element), f"{key}={_xml.shorten(text)} has "
                                       f"{len(values)} numbers", f"give {key} {' or '.join(map(str, counts))} numbers",
                                       element.sourceline)
            if key in _DIRECTIONS and tag != "weld" and float(np.linalg.norm(values)) < 1e-12:
                raise DescriptionError(path, _xml.describe(element), f"{key}={_xml.shorten(text)} has zero length",
                                       f"give a non-zero {key}", element.sourceline)


# -- the built model ------------------------------------------------------------------------

def _bounded(matrix: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(matrix)) and np.all(np.abs(matrix) <= _xml.MAX_MAGNITUDE))


def check_assembled(tree: pin.Model, path: str, loops: Iterable[RawLoop], couplings: Iterable[RawCoupling]) -> None:
    """Refuse a built model with non-finite or non-physical numbers, or a loop named like a tree joint.

    Args:
        tree: The Pinocchio spanning tree.
        path: Source file.
        loops: Raw loop records (``urdf_ext._assemble.RawLoop``).
        couplings: Raw coupling records (``urdf_ext._assemble.RawCoupling``).

    Raises:
        DescriptionError: Naming the joint, loop or coupling.
    """
    names = list(tree.names)
    for index in range(1, len(names)):
        placement = np.asarray(tree.jointPlacements[index].homogeneous)
        if not _bounded(placement):
            raise DescriptionError(path, f'<joint name="{names[index]}">',
                                   "is placed at a non-finite or non-physical position",
                                   f"give its placement within ±{_xml.MAX_MAGNITUDE:g} m")
    for frame in tree.frames:
        if not _bounded(np.asarray(frame.placement.homogeneous)):
            raise DescriptionError(path, f'<frame name="{frame.name}">', "has a non-finite or non-physical placement",
                                   f"give placements within ±{_xml.MAX_MAGNITUDE:g} m")
    joint_names = set(names[1:])
    for raw in loops:
        element, line, where, name = raw.element or "<loop>", raw.line, raw.source or path, raw.name
        if name in joint_names:
            raise DescriptionError(where, element, f"loop {name!r} has the name of a tree joint",
                                   "give every joint and loop a unique name", line)
        for attribute in ("predecessor_frame", "successor_frame", "axis", "axis2", "normal"):
            value = getattr(raw, attribute)
            if value is not None and not _bounded(np.asarray(value, dtype=float)):
                raise DescriptionError(where, element, f"{attribute.replace('_', ' ')} is non-finite or non-physical",
                                       f"give values within ±{_xml.MAX_MAGNITUDE:g} (m, rad)", line)
        pitch = float(raw.pitch)
        if not (np.isfinite(pitch) and abs(pitch) <= _xml.MAX_MAGNITUDE):
            raise DescriptionError(where, element, f"pitch {pitch:g} is not physical",
                                   f"give a pitch within ±{_xml.MAX_MAGNITUDE:g} m/rad", line)
    for coupling in couplings:
        ratio = float(coupling.ratio)
        if not (np.isfinite(ratio) and abs(ratio) <= _xml.MAX_MAGNITUDE):
            raise DescriptionError(path, coupling.element or "<coupling>", f"ratio {ratio:g} is not physical",
                                   f"give a ratio within ±{_xml.MAX_MAGNITUDE:g}", coupling.line)


def check_freedom_names(tree_joints: Iterable[TreeJoint], loops: Iterable[LoopJoint], path: str) -> None:
    """Refuse a freedom name that designates two things.

    A joint of several freedoms names them ``JOINT:label`` (``S2:rx``); a joint of the file
    may be named the same, and then reports list the name twice and ``--actuated`` or
    ``--drive`` pick one of the two without a word.

    Args:
        tree_joints: The folded tree joints.
        loops: The loop joints and contacts.
        path: Source file.

    Raises:
        DescriptionError: Naming both owners and the fix.
    """
    owner: dict[str, str] = {}
    joints: list[tuple[str, tuple[str, ...], str, int | None]] = [
        (tj.name, tj.freedom_names, f'<joint name="{tj.name}">', None) for tj in tree_joints]
    joints += [(lp.name, lp.freedom_names, f'<{"contact" if lp.role == "contact" else "loop"} name="{lp.name}">',
                lp.line) for lp in loops]
    for name, *_ in joints:
        owner.setdefault(name, name)
    for name, freedoms, element, line in joints:
        for freedom in freedoms:
            if freedom == name:
                continue
            other = owner.get(freedom)
            if other is not None and other != name:
                what = f"the joint {other!r}" if other == freedom else f"a freedom of the joint {other!r}"
                raise DescriptionError(path, element, f"its freedom {freedom!r} has the name of {what}",
                                       f"rename the joint {freedom!r} (names with ':' are taken by the freedoms "
                                       "of multi-freedom joints)", line)
            owner[freedom] = name
