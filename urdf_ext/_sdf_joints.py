"""SDFormat joints: types, axes (in the frame each version puts them), screw pitches, mimic, gearboxes.

* ``JOINT_WEIGHT``, ``LOOP_KIND``, ``AXES``: the joint types read, their spanning-tree
  weights, the URDF+ loop kind of each and the axes each needs;
* :class:`Joint`: one joint as read, its pose and axes resolved to the model frame;
* :func:`axis_of`: an axis in the model frame (joint frame, model frame for 1.4 and
  ``use_parent_model_frame``, or ``expressed_in``); :func:`pitch_of`: a screw joint's
  helical pitch by its file's version;
* :func:`mimic_of` (``<axis><mimic>``, SDFormat ≥ 1.11) and :func:`gearbox_of`: couplings
  of the spanning tree's coordinates.

Part of the SDFormat reader (:mod:`urdf_ext._sdf`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np
from lxml import etree

from . import _xml
from ._assemble import RawCoupling
from ._sdf_frames import Frames, Scope, child_of, is_true, text_of
from .exceptions import DescriptionError

__all__ = ["AXES", "LOOP_KIND", "JOINT_WEIGHT", "Joint", "axis_of", "gearbox_of", "mimic_of", "pitch_of"]

#: SDFormat joint type → spanning-tree weight (heavier joints become loop joints first).
JOINT_WEIGHT = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "screw": 1, "universal": 2, "revolute2": 2,
           "ball": 3}
LOOP_KIND = {"fixed": "fixed", "revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
              "screw": "helical", "universal": "universal", "revolute2": "universal", "ball": "spherical"}
#: Axes each joint type needs.
AXES = {"revolute": 1, "continuous": 1, "prismatic": 1, "screw": 1, "universal": 2, "revolute2": 2, "gearbox": 2}

@dataclass
class Joint:
    name: str
    kind: str
    parent: str
    child: str
    element: etree._Element
    scope: Scope
    pose: np.ndarray | None = None  # model frame
    axes: tuple[np.ndarray | None, np.ndarray | None] = (None, None)  # model frame
    pitch: float = 0.0  # helical pitch [m/rad] (screw joints)

def axis_of(joint: Joint, tag: str, frames: Frames) -> np.ndarray | None:
    """A joint axis in the model frame, in the frame its file's version puts it."""
    scope, path = joint.scope, joint.scope.path
    axis_el = child_of(joint.element, tag)
    xyz = child_of(axis_el, "xyz") if axis_el is not None else None
    if xyz is None:
        return None
    vector = _xml.floats(text_of(xyz), 3, path, xyz, "xyz")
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
    elif scope.version < (1, 5) or (scope.version < (1, 7) and is_true(child_of(axis_el, "use_parent_model_frame"))):
        # SDFormat 1.4 axes are the model's (the 1.4 → 1.5 conversion adds use_parent_model_frame).
        rotation = frames.pose(scope.model_frame)[:3, :3]
    else:
        rotation = joint.pose[:3, :3]
    return rotation @ vector


def pitch_of(joint: Joint, warnings: list[str]) -> float:
    """Helical pitch [m/rad] of a screw joint, as its file's SDFormat version defines it.

    SDFormat ≥ 1.10: ``screw_thread_pitch`` [m/rev], positive for a right-handed thread
    (default 1), else the deprecated ``thread_pitch``. SDFormat ≤ 1.9: ``thread_pitch``
    [rad/m], positive for a left-handed thread (default 1). The lead L [m/rev] and the
    thread pitch p [rad/m] are related by L = −2π / p; the pitch is L / 2π.
    """
    scope, where = joint.scope, _xml.describe(joint.element)
    new, old = child_of(joint.element, "screw_thread_pitch"), child_of(joint.element, "thread_pitch")
    version = ".".join(str(v) for v in scope.version)
    if new is not None and scope.version >= (1, 10):
        lead = float(_xml.floats(text_of(new) or None, 1, scope.path, new, "screw_thread_pitch")[0])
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
    value = float(_xml.floats(text_of(old) or None, 1, scope.path, old, "thread_pitch")[0])
    if abs(value) < 1.0 / _xml.MAX_MAGNITUDE:
        raise DescriptionError(scope.path, where, f"thread_pitch {value:g} rad/m is a lead beyond "
                               f"{_xml.MAX_MAGNITUDE:g} m/rad", "give the thread's rotation per length [rad/m], or "
                               "use a prismatic joint", old.sourceline)
    return -1.0 / value

_ONE_FREEDOM = ("revolute", "continuous", "prismatic", "screw")


def _tree_sign(joint: Joint, parent_of: dict[str, tuple[str, Joint]]) -> float | None:
    """+1 when the tree runs a one-freedom joint parent → child, −1 backwards, ``None`` for a chord."""
    forward, backward = parent_of.get(joint.child), parent_of.get(joint.parent)
    if forward is not None and forward[1] is joint:
        return 1.0
    if backward is not None and backward[1] is joint:
        return -1.0
    return None


def mimic_of(joint: Joint, by_name: dict[str, Joint], parent_of: dict[str, tuple[str, Joint]],
           warnings: list[str]) -> list[RawCoupling]:
    """The ``<axis><mimic>`` of a joint (SDFormat ≥ 1.11) as a coupling of the tree's coordinates.

    ``follower = multiplier · (leader − reference) + offset``: the rates keep the ratio
    ``multiplier`` (signs flipped for joints the tree runs backwards).
    """
    out = []
    scope, where = joint.scope, _xml.describe(joint.element)
    for tag in ("axis", "axis2"):
        axis_el = child_of(joint.element, tag)
        mimic = child_of(axis_el, "mimic") if axis_el is not None else None
        if mimic is None:
            continue
        if scope.version < (1, 11):
            warnings.append(f"{scope.path}:{mimic.sourceline}: {where}: <mimic> is SDFormat 1.11 and later; this "
                            f"file is SDFormat {'.'.join(str(v) for v in scope.version)}: ignored")
            continue
        leader = by_name.get(scope.name(mimic.get("joint") or ""))
        ratio_el = child_of(mimic, "multiplier")
        ratio = float(_xml.floats(text_of(ratio_el) or None, 1, scope.path,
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


def gearbox_of(joint: Joint, parent_of: dict[str, tuple[str, Joint]], frames: Frames) -> str:
    where, path = _xml.describe(joint.element), joint.scope.path
    reference = text_of(child_of(joint.element, "gearbox_reference_body"))
    if not reference:
        raise DescriptionError(path, where, "gearbox has no <gearbox_reference_body>",
                               "name the link both geared links turn against", joint.element.sourceline)
    reference = frames.link_of(joint.scope.name(reference))
    ratio_el = child_of(joint.element, "gearbox_ratio")
    ratio = float(_xml.floats(text_of(ratio_el) or None, 1, path, ratio_el if ratio_el is not None else joint.element,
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
