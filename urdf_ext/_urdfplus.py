"""URDF+ reader: a URDF tree plus ``<loop>``, ``<loop_constraint>`` and ``<coupling>``."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import pinocchio as pin
from lxml import etree

from . import _xml
from ._fold import fold_tree
from ._joint_types import LOOP_TYPES
from ._model import Body, ClosedLoopModel, Coupling, LoopJoint, readonly
from .exceptions import DescriptionError

#: Namespace of mechscrew's own elements (``xmlns:mechscrew="urn:mechscrew"``).
MECHSCREW_NS = "urn:mechscrew"

_URDF_JOINT_TYPES = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"}
_KNOWN_ROBOT_CHILDREN = {"link", "joint", "material", "transmission", "gazebo", ""}
_LOOP_TAGS = {"loop", "loop_constraint", "coupling"}
_EXPECT_KEYS = {
    "lambda", "loops", "gross_freedom", "gruebler_mobility", "net_freedom", "idle",
    "mobility", "redundant_constraints", "singular", "generic_net_freedom",
    "generic_redundant_constraints", "note",
}


@dataclass(frozen=True)
class _RawLoop:
    name: str
    kind: str
    predecessor: str
    successor: str
    predecessor_frame: np.ndarray
    successor_frame: np.ndarray | None
    axis: np.ndarray
    axis2: np.ndarray | None
    pitch: float
    element: etree._Element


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


def _parse_loop(element: etree._Element, path: str, links: set[str]) -> _RawLoop:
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
                'add <axis2 xyz="x y z"/>, perpendicular to <axis>', element.sourceline,
            )
        axis2 = _xml.unit_axis(axis2_el, path)
        if abs(float(axis @ axis2)) > 1e-6:
            raise DescriptionError(
                path, _xml.describe(element), "universal loop axes are not perpendicular",
                "give <axis2> perpendicular to <axis>", axis2_el.sourceline,
            )
    pitch = 0.0
    if kind == "helical":
        pitch_text = element.get("pitch") or (axis_el.get("pitch") if axis_el is not None else None)
        pitch = float(_xml.floats(pitch_text, 1, path, element, "pitch")[0])
    succ_frame = _xml.origin(succ_origin, path) if succ_origin is not None else None
    return _RawLoop(
        name, kind, pred, succ, _xml.origin(pred_origin, path), succ_frame, axis, axis2, pitch,
        element,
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
        if axis is not None:
            _xml.unit_axis(axis, path)
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        shown = ", ".join(repr(r) for r in roots[:4]) or "none"
        raise DescriptionError(
            path, "<robot>", f"the joint graph is not one tree (root links: {shown})",
            "connect every link to the tree with a <joint>, closing cycles with <loop>", root.sourceline,
        )
    for link in links:  # detect cycles among parent links
        seen: set[str] = set()
        node = link
        while node in parent_of:
            if node in seen:
                raise DescriptionError(
                    path, f'<link name="{node}">', "joints form a cycle",
                    "close cycles with a <loop> element", links[node].sourceline,
                )
            seen.add(node)
            node = parent_of[node]
    return set(links), links


def parse_urdfplus(root: etree._Element, path: str, name_hint: str = "") -> ClosedLoopModel:
    """Build a :class:`ClosedLoopModel` from a parsed URDF+ document.

    Raises:
        DescriptionError: Any inconsistency, naming the element and the fix.
    """
    if _xml.local_name(root) != "robot":
        raise DescriptionError(
            path, f"<{_xml.local_name(root)}>", "root element is not <robot>",
            "a URDF file starts with <robot name=...>", root.sourceline,
        )
    links, link_elements = _validate_tree(root, path)
    warnings: list[str] = []
    raw_loops: list[_RawLoop] = []
    coupling_elements: list[etree._Element] = []
    expectations: list[dict[str, str]] = []
    independent: dict[str, bool] = {}
    loop_names: set[str] = set()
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
            expectations.append(dict(element.attrib))
            root.remove(element)
        elif tag in _LOOP_TAGS and ns is None:
            if tag == "coupling":
                coupling_elements.append(element)
            else:
                loop = _parse_loop(element, path, links)
                if loop.name in loop_names:
                    raise DescriptionError(
                        path, _xml.describe(element), "duplicate loop name",
                        "give every loop a unique name", element.sourceline,
                    )
                loop_names.add(loop.name)
                raw_loops.append(loop)
            root.remove(element)
        elif tag == "joint" and ns is None:
            flag = element.get("independent")
            if flag is not None:
                independent[element.get("name", "")] = _bool(flag, path, element, "independent")
                del element.attrib["independent"]
        elif tag not in _KNOWN_ROBOT_CHILDREN or ns is not None:
            warnings.append(f"{path}:{element.sourceline}: ignored unknown element <{tag}>")
    try:
        tree = pin.buildModelFromXML(etree.tostring(root, encoding="unicode"))
    except (RuntimeError, ValueError) as err:
        raise DescriptionError(
            path, "<robot>", f"Pinocchio cannot build the tree ({str(err).splitlines()[0]})",
            "fix the URDF tree", root.sourceline,
        ) from err

    frame_body: dict[str, int] = {}
    body_links: dict[int, list[str]] = {}
    for frame in tree.frames:
        if (frame.type == pin.FrameType.BODY or frame.name == tree.frames[0].name) and frame.name in links:
            frame_body[frame.name] = int(frame.parentJoint)
            body_links.setdefault(int(frame.parentJoint), []).append(frame.name)
    missing = links - set(frame_body)
    if missing:
        link = sorted(missing)[0]
        raise DescriptionError(
            path, f'<link name="{link}">', "did not reach the Pinocchio model",
            "check the joint that attaches this link", link_elements[link].sourceline,
        )

    q_ref = pin.neutral(tree)
    data = tree.createData()
    pin.forwardKinematics(tree, data, q_ref)
    pin.updateFramePlacements(tree, data)

    def link_pose(link: str) -> np.ndarray:
        return np.asarray(data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous)

    loops: list[LoopJoint] = []
    for raw in raw_loops:
        pred_body, succ_body = frame_body[raw.predecessor], frame_body[raw.successor]
        if pred_body == succ_body:
            raise DescriptionError(
                path, _xml.describe(raw.element),
                f"joins links {raw.predecessor!r} and {raw.successor!r}, which are welded into one body",
                "join links that can move relative to each other", raw.element.sourceline,
            )
        succ_frame = raw.successor_frame
        if succ_frame is None:
            world = link_pose(raw.predecessor) @ raw.predecessor_frame
            succ_frame = np.linalg.solve(link_pose(raw.successor), world)
        loops.append(LoopJoint(
            raw.name, "spherical" if raw.kind == "ball" else raw.kind, raw.predecessor, raw.successor,
            pred_body, succ_body, readonly(raw.predecessor_frame), readonly(succ_frame),
            readonly(raw.axis), None if raw.axis2 is None else readonly(raw.axis2), raw.pitch,
            raw.element.sourceline,
        ))

    couplings: list[Coupling] = []
    for element in coupling_elements:
        cname = element.get("name") or "coupling"
        joints = []
        for tag in ("predecessor", "successor"):
            link = _required_link(element, tag, path, links)
            body = frame_body[link]
            if body == 0 or tree.joints[body].nv != 1:
                raise DescriptionError(
                    path, _xml.describe(element), f"{tag} link {link!r} is not moved by a one-freedom joint",
                    "couple links whose parent joints are revolute or prismatic", element.sourceline,
                )
            joints.append(body)
        ratio_el = _child(element, "ratio")
        ratio_text = ratio_el.get("value") if ratio_el is not None else element.get("ratio")
        ratio = float(_xml.floats(ratio_text, 1, path, element, "ratio value")[0])
        if joints[0] == joints[1]:
            raise DescriptionError(
                path, _xml.describe(element), "couples a joint with itself",
                "couple two different joints", element.sourceline,
            )
        couplings.append(Coupling(cname, joints[0], joints[1], ratio))

    referenced = {lp.predecessor_body for lp in loops} | {lp.successor_body for lp in loops}
    referenced |= {c.predecessor_joint for c in couplings} | {c.successor_joint for c in couplings}
    tree_joints = fold_tree(tree, data, link_elements, body_links, referenced)
    nodes = [0, *(tj.child for tj in tree_joints)]
    bodies = tuple(
        Body(index, body_links.get(index, [tree.names[index]])[0], tuple(body_links.get(index, ())))
        for index in nodes
    )
    return ClosedLoopModel(
        name=root.get("name") or name_hint,
        source=path,
        tree=tree,
        bodies=bodies,
        tree_joints=tree_joints,
        loops=tuple(loops),
        couplings=tuple(couplings),
        independent=MappingProxyType(independent),
        q_ref=readonly(q_ref),
        expectations=tuple(MappingProxyType(e) for e in expectations),
        warnings=tuple(warnings),
    )
