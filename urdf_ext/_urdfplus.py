"""URDF+ reader: a URDF tree plus ``<loop>``, ``<loop_constraint>`` and ``<coupling>``."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from . import _checks, _native, _xml
from ._assemble import Collected, RawCoupling, RawLoop, assemble
from ._dialects import DRAKE_NS, drake_ball_constraint, gazebo_joints, isaac_loop_joint
from ._drake import free_bodies, ignored_drake_elements
from ._fold import massless_link
from ._joint_types import LOOP_TYPES, universal_axes_problem

#: Namespace of mechscrew's own elements (``xmlns:mechscrew="urn:mechscrew"``).
from ._lazy import lazy_module
from ._model import ClosedLoopModel
from ._tree import MAX_TREE_DEPTH, MAX_TREE_LINKS, on_big_stack, spanning_tree
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

MECHSCREW_NS = "urn:mechscrew"

_URDF_JOINT_TYPES = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"}
_KNOWN_ROBOT_CHILDREN = {"link", "joint", "material", "transmission", "gazebo", ""}
_LOOP_TAGS = {"loop", "loop_constraint", "coupling"}
_EXPECT_KEYS = {
    "lambda", "loops", "gross_freedom", "gruebler_mobility", "net_freedom", "idle",
    "mobility", "redundant_constraints", "singular", "generic_net_freedom",
    "generic_redundant_constraints", "note",
}


def _bool(text: str, path: str, element: etree._Element, what: str) -> bool:
    low = text.strip().lower()
    if low in ("true", "1", "yes"):
        return True
    if low in ("false", "0", "no"):
        return False
    raise DescriptionError(
        path, _xml.describe(element), f"{what}={text!r} is not a boolean",
        f'write {what}="true" or {what}="false"', element.sourceline,
    )


def _child(element: etree._Element, tag: str) -> etree._Element | None:
    for sub in element:
        if _xml.local_name(sub) == tag:
            return sub
    return None


def _required_link(element: etree._Element, tag: str, path: str, links: set[str]) -> str:
    sub = _child(element, tag)
    name = sub.get("link") if sub is not None else element.get(tag)
    if not name:
        raise DescriptionError(
            path, _xml.describe(element), f"has no <{tag} link=...>",
            f"add <{tag} link=\"LINK\"/> naming an existing link", element.sourceline,
        )
    if name not in links:
        raise DescriptionError(
            path, _xml.describe(element), f"names unknown link {name!r} as {tag}",
            "use the name of a <link> of this robot", (sub if sub is not None else element).sourceline,
        )
    return name


def _parse_loop(element: etree._Element, path: str, links: set[str]) -> RawLoop:
    tag = _xml.local_name(element)
    name = element.get("name")
    if not name:
        raise DescriptionError(path, f"<{tag}>", "has no name", 'add name="..."', element.sourceline)
    kind = element.get("type", "")
    if kind not in LOOP_TYPES:
        raise DescriptionError(
            path, _xml.describe(element), f"loop type {kind!r} does not exist",
            "use one of " + ", ".join(sorted(LOOP_TYPES)), element.sourceline,
        )
    if tag == "loop":
        pred_tag, succ_tag, pred_origin, succ_origin = "predecessor", "successor", None, None
        pred = _required_link(element, pred_tag, path, links)
        succ = _required_link(element, succ_tag, path, links)
        pred_el, succ_el = _child(element, pred_tag), _child(element, succ_tag)
        pred_origin = _child(pred_el, "origin") if pred_el is not None else None
        succ_origin = _child(succ_el, "origin") if succ_el is not None else None
    else:  # <loop_constraint>: parent/parent_origin/child/child_origin
        pred = _required_link(element, "parent", path, links)
        succ = _required_link(element, "child", path, links)
        pred_origin = _child(element, "parent_origin")
        succ_origin = _child(element, "child_origin")
    if pred == succ:
        raise DescriptionError(
            path, _xml.describe(element), f"joins link {pred!r} to itself",
            "a loop must join two different links", element.sourceline,
        )
    axis_el = _child(element, "axis")
    axis = (
        _xml.unit_axis(axis_el, path) if axis_el is not None else np.array([1.0, 0.0, 0.0])
    )
    if axis_el is None and kind in ("revolute", "continuous", "prismatic", "helical", "cylindrical",
                                    "universal", "planar", "sphere_cylinder", "point_contact"):
        raise DescriptionError(
            path, _xml.describe(element), f"{kind} loop has no <axis>",
            'add <axis xyz="x y z"/> in the loop frame', element.sourceline,
        )
    axis2 = None
    if kind == "universal":
        axis2_el = _child(element, "axis2")
        if axis2_el is None:
            raise DescriptionError(
                path, _xml.describe(element), "universal loop has no <axis2>",
                'add <axis2 xyz="x y z"/>, at an angle to <axis>', element.sourceline,
            )
        axis2 = _xml.unit_axis(axis2_el, path)
        problem = universal_axes_problem(axis, axis2)
        if problem:
            raise DescriptionError(
                path, _xml.describe(element), problem, "give <axis2> at an angle to <axis> (any angle but 0° or 180°)",
                axis2_el.sourceline,
            )
    pitch = 0.0
    if kind == "helical":
        pitch_text = element.get("pitch") or (axis_el.get("pitch") if axis_el is not None else None)
        pitch = float(_xml.floats(pitch_text, 1, path, element, "pitch")[0])
    succ_frame = _xml.origin(succ_origin, path) if succ_origin is not None else None
    return RawLoop(
        name, kind, pred, succ, _xml.origin(pred_origin, path), succ_frame, axis, axis2, pitch,
        _xml.describe(element), element.sourceline, source=path,
    )


def _validate_tree(root: etree._Element, path: str) -> tuple[set[str], dict[str, etree._Element]]:
    links: dict[str, etree._Element] = {}
    for element in root:
        if _xml.local_name(element) == "link" and _xml.namespace(element) is None:
            name = element.get("name")
            if not name:
                raise DescriptionError(path, "<link>", "has no name", 'add name="..."', element.sourceline)
            if name in links:
                raise DescriptionError(
                    path, _xml.describe(element), "duplicate link name",
                    "give every link a unique name", element.sourceline,
                )
            links[name] = element
    if not links:
        raise DescriptionError(path, "<robot>", "has no <link>", "describe at least one link", root.sourceline)
    parent_of: dict[str, str] = {}
    names: set[str] = set()
    for element in root:
        if _xml.local_name(element) != "joint" or _xml.namespace(element) is not None:
            continue
        name = element.get("name")
        if not name or name in names:
            raise DescriptionError(
                path, _xml.describe(element), "missing or duplicate joint name",
                "give every joint a unique name", element.sourceline,
            )
        names.add(name)
        kind = element.get("type", "")
        if kind not in _URDF_JOINT_TYPES:
            raise DescriptionError(
                path, _xml.describe(element), f"joint type {kind!r} does not exist in URDF",
                "use one of " + ", ".join(sorted(_URDF_JOINT_TYPES)) + " (or a <loop> for others)",
                element.sourceline,
            )
        ends = []
        for tag in ("parent", "child"):
            sub = _child(element, tag)
            link = sub.get("link") if sub is not None else None
            if link not in links:
                raise DescriptionError(
                    path, _xml.describe(element), f"<{tag} link={link!r}> is not a link of this robot",
                    "name an existing <link>", (sub if sub is not None else element).sourceline,
                )
            ends.append(link)
        parent, child = ends
        if child in parent_of:
            raise DescriptionError(
                path, _xml.describe(element), f"link {child!r} has two parent joints",
                "close the cycle with a <loop> element instead of a second <joint>", element.sourceline,
            )
        parent_of[child] = parent
        _xml.origin(_child(element, "origin"), path)
        axis = _child(element, "axis")
        if axis is not None and kind not in ("fixed", "floating"):  # fixed joints often carry xyz="0 0 0"
            direction = _xml.unit_axis(axis, path)
            if kind == "planar" and abs(abs(float(direction[2])) - 1.0) > 1e-12:
                # Pinocchio's URDF reader moves a planar joint in its frame's xy plane whatever the
                # axis: reading it would silently put the motion in another plane.
                raise DescriptionError(
                    path, _xml.describe(element), f"planar joint with axis {_xml.shorten(axis.get('xyz') or '')}:"
                    " Pinocchio reads every planar joint in its frame's xy plane (normal z)",
                    "turn the joint's <origin rpy> so that its z is the plane's normal and write <axis xyz=\"0 0 1\"/>",
                    axis.sourceline,
                )
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        shown = ", ".join(repr(r) for r in roots[:4]) or "none"
        raise DescriptionError(
            path, "<robot>", f"the joint graph is not one tree (root links: {shown})",
            "connect every link to the tree with a <joint>, closing cycles with <loop>", root.sourceline,
        )
    depth: dict[str, int] = {roots[0]: 0}
    for link in links:  # depth of every link, cycles detected: each link is walked once
        trail: list[str] = []
        on_trail: set[str] = set()
        node = link
        while node not in depth:
            if node in on_trail:
                raise DescriptionError(
                    path, f'<link name="{node}">', "joints form a cycle",
                    "close cycles with a <loop> element", links[node].sourceline,
                )
            trail.append(node)
            on_trail.add(node)
            node = parent_of[node]
        for level, step in enumerate(reversed(trail), start=depth[node] + 1):
            depth[step] = level
    _check_size(path, links, depth)
    return set(links), links


def _check_size(path: str, links: dict[str, etree._Element], depth: dict[str, int]) -> None:
    """Refuse, before Pinocchio sees it, a tree bigger or deeper than :mod:`urdf_ext._tree` bounds."""
    if len(links) > MAX_TREE_LINKS:
        raise DescriptionError(
            path, "<robot>", f"has {len(links)} links; at most {MAX_TREE_LINKS} are read "
            "(Pinocchio's model grows as the square of the link count)",
            "split the description, or merge links joined by fixed joints", None,
        )
    deepest = max(depth, key=depth.__getitem__)
    if depth[deepest] > MAX_TREE_DEPTH:
        raise DescriptionError(
            path, f'<link name="{deepest}">', f"is {depth[deepest]} joints below the root; at most "
            f"{MAX_TREE_DEPTH} levels are read (Pinocchio's model grows as the square of the depth)",
            "shorten the chain, or merge links joined by fixed joints", links[deepest].sourceline,
        )


def _coupling(element: etree._Element, path: str, links: set[str]) -> RawCoupling:
    name = element.get("name") or "coupling"
    ends = [_required_link(element, tag, path, links) for tag in ("predecessor", "successor")]
    ratio_el = _child(element, "ratio")
    ratio_text = ratio_el.get("value") if ratio_el is not None else element.get("ratio")
    ratio = float(_xml.floats(ratio_text, 1, path, element, "ratio value")[0])
    return RawCoupling(name, ends[0], ends[1], ratio, False, _xml.describe(element), element.sourceline)


def _mimic(
    joint: etree._Element, mimic: etree._Element, path: str, joints: dict[str, str], warnings: list[str]
) -> RawCoupling | None:
    leader = mimic.get("joint")
    still = ("fixed", "floating", "planar")
    if joint.get("type") in still or joints.get(str(leader)) in still:
        warnings.append(f"{path}:{mimic.sourceline}: {_xml.describe(joint)}: <mimic> between a "
                        f"{joint.get('type')} joint and a {joints.get(str(leader), 'missing')} joint; ignored")
        return None
    if not leader or leader not in joints:
        # Robot files in the wild carry such mimics; simulators ignore them, and so do we, aloud.
        warnings.append(f"{path}:{mimic.sourceline}: {_xml.describe(joint)}: <mimic joint={leader!r}> names no "
                        "joint of this robot; the coupling is ignored")
        return None
    ratio = float(_xml.floats(mimic.get("multiplier"), 1, path, mimic, "multiplier", (1.0,))[0])
    name = f"{joint.get('name')}:mimic"
    return RawCoupling(name, leader, str(joint.get("name")), ratio, True, _xml.describe(joint), mimic.sourceline)


def _transmission_joints(element: etree._Element) -> list[str]:
    return [str(sub.get("name")) for sub in element if _xml.local_name(sub) == "joint" and sub.get("name")]


def parse_urdfplus(
    root: etree._Element,
    path: str,
    name_hint: str = "",
    floating: bool = False,
    extra: Collected | None = None,
) -> ClosedLoopModel:
    """Build a :class:`ClosedLoopModel` from a parsed URDF+ document.

    Args:
        root: The ``<robot>`` element (modified: loop elements are removed).
        path: File name for messages.
        name_hint: Robot name when the file gives none.
        floating: Give the root link a free-flyer joint to the ground (moot when the
            file uses Drake's world or has several free bodies: see :mod:`urdf_ext._drake`).
        extra: Loops, contacts and flags from a sidecar file.

    Raises:
        DescriptionError: Any inconsistency, naming the element and the fix.
    """
    if _xml.local_name(root) != "robot":
        raise DescriptionError(
            path, f"<{_xml.local_name(root)}>", "root element is not <robot>",
            "a URDF file starts with <robot name=...>", root.sourceline,
        )
    collected = Collected()
    ignored_drake_elements(root, path, collected.warnings)
    if free_bodies(root, path, collected.warnings) and floating:
        floating = False  # the world is the root: it never floats, and the free bodies float already
        collected.warnings.append(f"{path}: a floating base has no effect here: the tree hangs from Drake's world, "
                                  "links jointed to it stay there and links without a parent joint float already")
    links, link_elements = _validate_tree(root, path)
    _checks.check_urdf(root, path)
    joint_names = {str(e.get("name")): str(e.get("type")) for e in root
                   if _xml.local_name(e) == "joint" and _xml.namespace(e) is None}
    actuated: list[str] = []
    for element in list(root):
        tag, ns = _xml.local_name(element), _xml.namespace(element)
        if ns == MECHSCREW_NS:
            if tag != "expect":
                raise DescriptionError(
                    path, f"<mechscrew:{tag}>", "unknown element in the mechscrew namespace",
                    "the namespace defines only <mechscrew:expect>", element.sourceline,
                )
            unknown = set(element.attrib) - _EXPECT_KEYS
            if unknown:
                raise DescriptionError(
                    path, "<mechscrew:expect>", f"unknown attribute {sorted(unknown)[0]!r}",
                    "use " + ", ".join(sorted(_EXPECT_KEYS)), element.sourceline,
                )
            collected.expectations.append(dict(element.attrib))
            root.remove(element)
        elif ns == DRAKE_NS and tag == "ball_constraint":
            collected.loops.append(drake_ball_constraint(element, path, len(collected.loops)))
            root.remove(element)
        elif ns is None and tag in _LOOP_TAGS:
            if tag == "coupling":
                collected.couplings.append(_coupling(element, path, links))
            else:
                collected.loops.append(_parse_loop(element, path, links))
            root.remove(element)
        elif ns is None and tag == "loop_joint":
            collected.loops.append(isaac_loop_joint(element, path))
            root.remove(element)
        elif ns is None and tag == "gazebo":
            found = gazebo_joints(element, path)
            collected.loops.extend(found)
            if found:
                root.remove(element)
        elif ns is None and tag == "transmission":
            actuated.extend(_transmission_joints(element))
        elif tag == "joint" and ns is None:
            flag = element.get("independent")
            if flag is not None:
                collected.independent[element.get("name", "")] = _bool(flag, path, element, "independent")
                del element.attrib["independent"]
            mimic = _child(element, "mimic")
            coupling = _mimic(element, mimic, path, joint_names, collected.warnings) if mimic is not None else None
            if coupling is not None:
                collected.couplings.append(coupling)
        elif tag == "expect" and ns != MECHSCREW_NS:
            # An expectation that is not read would leave a CI gate open without a word.
            raise DescriptionError(
                path, _xml.describe(element), f"an <expect> in namespace {ns or 'none'!r} is not read",
                f'declare xmlns:mechscrew="{MECHSCREW_NS}" on <robot> and write <mechscrew:expect .../>',
                element.sourceline,
            )
        elif tag not in _KNOWN_ROBOT_CHILDREN or ns is not None:
            collected.warnings.append(f"{path}:{element.sourceline}: ignored unknown element <{tag}>")
    for joint in actuated:
        if joint not in joint_names:
            collected.warnings.append(f"{path}: <transmission> names unknown joint {joint!r}; ignored")
        else:
            collected.independent.setdefault(joint, True)
    collected.merge(extra)
    text = etree.tostring(root, encoding="unicode")
    tree = spanning_tree()

    def build() -> None:  # into ``tree``; the copy Pinocchio returns is dropped at once
        if floating:
            pin.buildModelFromXML(text, pin.JointModelFreeFlyer(), tree)
        else:
            pin.buildModelFromXML(text, tree)

    with _native.urdfdom_messages(path, root, collected.warnings):  # urdfdom prints on the C-level stderr
        try:
            on_big_stack(build)  # the builder recurses once per tree level
        except (RuntimeError, ValueError) as err:
            raise DescriptionError(
                path, "<robot>", f"Pinocchio cannot build the tree ({str(err).splitlines()[0]})",
                "fix the URDF tree", root.sourceline,
            ) from err
    return assemble(
        tree, path, root.get("name") or name_hint,
        {name: link_elements[name].sourceline for name in links}, collected,
        lambda link: link not in collected.solid and massless_link(link_elements[link]),
    )
