"""SDFormat (1.6 and later) reader: a joint graph with native loops, turned into URDF+.

Pinocchio's PyPI build has no SDFormat parser. This module reads the file with lxml,
resolves every pose to the model frame (link poses relative to the model frame, joint
poses relative to the child link, ``relative_to`` and ``<frame>`` where given, axes in
the joint frame unless ``use_parent_model_frame`` or ``expressed_in`` says otherwise),
chooses a spanning tree (one-freedom joints first, ball joints last, so that ball joints
close the loops), and writes the tree as URDF with the chords as ``<loop>`` elements and
the gearboxes as ``<coupling>`` elements. The URDF link frames are aligned with the model
frame and sit at the origin of the joint that leads to the link.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING
from xml.sax.saxutils import quoteattr

import numpy as np
from lxml import etree

from . import _xml
from ._assemble import Collected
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

__all__ = ["parse_sdf"]

_MODEL = "__model__"
_WORLD = "world"
#: SDFormat joint type → spanning-tree weight (heavier joints become loop joints first).
_WEIGHT = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "universal": 2, "revolute2": 2, "ball": 3}
_LOOP_KIND = {"fixed": "fixed", "revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
              "universal": "universal", "revolute2": "universal", "ball": "spherical"}


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    element: etree._Element
    pose: np.ndarray | None = None  # model frame
    axes: tuple[np.ndarray | None, np.ndarray | None] = (None, None)  # model frame


def _child(element: etree._Element, tag: str) -> etree._Element | None:
    for sub in element:
        if _xml.local_name(sub) == tag:
            return sub
    return None


def _text(element: etree._Element | None) -> str:
    return (element.text or "").strip() if element is not None else ""


class _Frames:
    """Poses of links, joints and frames in the model frame."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.relative: dict[str, tuple[str, np.ndarray, etree._Element]] = {}
        self.attached: dict[str, str] = {}
        self.resolved: dict[str, np.ndarray] = {_MODEL: np.eye(4), _WORLD: np.eye(4)}

    def add(self, name: str, relative_to: str, pose: np.ndarray, element: etree._Element, attached: str) -> None:
        if name in self.relative or name in (_MODEL, _WORLD):
            raise DescriptionError(self.path, _xml.describe(element), "name used twice among links, joints, frames",
                                   "give every link, joint and frame a unique name", element.sourceline)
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


def _pose_of(element: etree._Element, path: str, default: str) -> tuple[str, np.ndarray]:
    pose_el = _child(element, "pose")
    if pose_el is None:
        return default, np.eye(4)
    base = pose_el.get("relative_to") or pose_el.get("frame") or default
    return base, sdf_pose(pose_el.text, path, pose_el)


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


def _find_model(root: etree._Element, path: str) -> etree._Element:
    if _xml.local_name(root) != "sdf":
        raise DescriptionError(path, f"<{_xml.local_name(root)}>", "root element is not <sdf>",
                               "an SDFormat file starts with <sdf version=...>", root.sourceline)
    models = [e for e in root if _xml.local_name(e) == "model"]
    for world in (e for e in root if _xml.local_name(e) == "world"):
        models += [e for e in world if _xml.local_name(e) == "model"]
    if len(models) != 1:
        raise DescriptionError(path, "<sdf>", f"has {len(models)} <model> elements",
                               "give exactly one <model> (at top level or in the <world>)", root.sourceline)
    model = models[0]
    for sub in model:
        if _xml.local_name(sub) in ("model", "include"):
            raise DescriptionError(path, _xml.describe(sub), "nested models and includes are not supported",
                                   "flatten the model into one <model> of links and joints", sub.sourceline)
    return model


def _axis(joint: _Joint, tag: str, frames: _Frames, path: str, version: tuple[int, ...]) -> np.ndarray | None:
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
    use_model = _text(_child(axis_el, "use_parent_model_frame")).lower() in ("1", "true")
    expressed = xyz.get("expressed_in")
    if expressed:
        try:
            rotation = frames.pose(expressed)[:3, :3]
        except KeyError as err:
            raise DescriptionError(path, _xml.describe(joint.element), f"axis expressed in unknown frame {expressed!r}",
                                   "name a link, joint or frame of this model", xyz.sourceline) from err
    elif use_model and version < (1, 7):
        rotation = np.eye(3)
    else:
        rotation = joint.pose[:3, :3]
    return rotation @ vector


def _read(root: etree._Element, path: str) -> tuple[str, dict[str, etree._Element], list[_Joint], Collected, _Frames]:
    version_text = root.get("version", "1.6")
    try:
        version = tuple(int(p) for p in version_text.split(".")[:2])
    except ValueError:
        version = (1, 6)
    model = _find_model(root, path)
    frames = _Frames(path)
    links: dict[str, etree._Element] = {}
    joints: list[_Joint] = []
    collected = Collected()
    for element in model:
        tag = _xml.local_name(element)
        if tag in ("link", "joint", "frame") and not element.get("name"):
            raise DescriptionError(path, f"<{tag}>", "has no name", 'add name="..."', element.sourceline)
        name = str(element.get("name"))
        if tag == "link":
            base, pose = _pose_of(element, path, _MODEL)
            frames.add(name, base, pose, element, name)
            links[name] = element
        elif tag == "frame":
            attached = element.get("attached_to") or _MODEL
            base, pose = _pose_of(element, path, attached)
            frames.add(name, base, pose, element, attached)
        elif tag == "joint":
            kind = element.get("type", "")
            ends = []
            for end in ("parent", "child"):
                sub = _child(element, end)
                if not _text(sub):
                    raise DescriptionError(path, _xml.describe(element), f"has no <{end}>", f"add <{end}>LINK</{end}>",
                                           element.sourceline)
                ends.append(_text(sub))
            if kind not in _WEIGHT and kind != "gearbox":
                raise DescriptionError(
                    path, _xml.describe(element), f"joint type {kind!r} is not supported",
                    "use " + ", ".join(sorted([*_WEIGHT, "gearbox"])), element.sourceline,
                )
            base, pose = _pose_of(element, path, ends[1])
            frames.add(name, base, pose, element, ends[1])
            joints.append(_Joint(name, kind, ends[0], ends[1], element))
        elif _xml.namespace(element) == DRAKE_NS and tag == "ball_constraint":
            collected.loops.append(drake_ball_constraint(element, path, len(collected.loops)))
        elif tag not in ("static", "self_collide", "allow_auto_disable", "enable_wind", "pose", "plugin",
                         "gripper", "") and _xml.namespace(element) is None:
            collected.warnings.append(f"{path}:{element.sourceline}: ignored <{tag}>")
    if not links:
        raise DescriptionError(path, _xml.describe(model), "has no <link>", "describe at least one link",
                               model.sourceline)
    for joint in joints:
        for end in ("parent", "child"):
            target = getattr(joint, end)
            if target == _WORLD and end == "parent":
                continue
            link = frames.link_of(target)
            if link not in links:
                raise DescriptionError(path, _xml.describe(joint.element), f"<{end}> {target!r} is not a link",
                                       "name a <link> (or a frame attached to one) of this model",
                                       _child(joint.element, end).sourceline)  # type: ignore[union-attr]
            setattr(joint, end, link)
        joint.pose = frames.pose(joint.name)
        joint.axes = (_axis(joint, "axis", frames, path, version), _axis(joint, "axis2", frames, path, version))
        needs = {"revolute": 1, "continuous": 1, "prismatic": 1, "universal": 2, "revolute2": 2, "gearbox": 2}
        if joint.axes[0] is None and needs.get(joint.kind, 0) >= 1 or joint.axes[1] is None and \
                needs.get(joint.kind, 0) >= 2:
            raise DescriptionError(path, _xml.describe(joint.element), f"{joint.kind} joint lacks an axis",
                                   "add <axis><xyz>x y z</xyz></axis> (and <axis2> for two-axis joints)",
                                   joint.element.sourceline)
    return str(model.get("name") or ""), links, joints, collected, frames


def _fmt(vector: np.ndarray) -> str:
    return " ".join(f"{v:.17g}" for v in vector)


def parse_sdf(
    root: etree._Element, path: str, name_hint: str = "", floating: bool = False, extra: Collected | None = None
) -> ClosedLoopModel:
    """Read an SDFormat document into a :class:`ClosedLoopModel`.

    Args:
        root: The ``<sdf>`` element.
        path: File name for messages.
        name_hint: Name when the model has none.
        floating: Give the root link a free-flyer joint (refused when a joint names ``world``).
        extra: Loops, contacts and flags from a sidecar file.

    Raises:
        DescriptionError: Unsupported or inconsistent content, naming the element and the fix.
    """
    name, links, joints, collected, frames = _read(root, path)
    graph = nx.MultiGraph()
    graph.add_nodes_from(links)
    world_joints = [j for j in joints if j.parent == _WORLD]
    if world_joints:
        if floating:
            raise DescriptionError(path, _xml.describe(world_joints[0].element), "is a joint to the world",
                                   "a model fixed to the world cannot float; drop --floating", None)
        graph.add_node(_WORLD)
        root_link = _WORLD
    else:
        model = _find_model(root, path)
        root_link = model.get("canonical_link") or next(iter(links))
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
        raise DescriptionError(path, _xml.describe(links[lost[0]]), "is not connected to the model by any joint",
                               "attach it with a <joint>", links[lost[0]].sourceline)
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
    lines.append(link_xml(root_link, 0.0 if root_link == _WORLD else _mass(links[root_link], path)))
    for link in nx.bfs_tree(tree, root_link):
        if link == root_link:
            continue
        parent, joint = parent_of[link]
        assert joint.pose is not None
        lines.append(link_xml(link, _mass(links[link], path)))
        if joint.kind == "fixed":
            lines.append(f"<joint name={quoteattr(joint.name)} type=\"fixed\"><parent link={quoteattr(parent)}/>"
                         f"<child link={quoteattr(link)}/>{origin_xml(np.linalg.solve(world[parent], world[link]))}"
                         "</joint>")
            continue
        local = [None if a is None else joint.pose[:3, :3].T @ a for a in joint.axes]
        if joint.kind in ("revolute", "continuous", "prismatic"):
            steps = [("prismatic" if joint.kind == "prismatic" else "revolute", local[0], joint.name)]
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
        axis_xml = ""
        if local[0] is not None and kind not in ("spherical", "fixed"):
            axis_xml = f"<axis xyz=\"{_fmt(local[0])}\"/>"
        if kind == "universal":
            assert local[0] is not None and local[1] is not None
            problem = universal_axes_problem(local[0], local[1])
            if problem:
                raise DescriptionError(path, _xml.describe(joint.element), problem,
                                       "give <axis2> at an angle to <axis> (any angle but 0° or 180°)",
                                       joint.element.sourceline)
            axis_xml += f"<axis2 xyz=\"{_fmt(local[1])}\"/>"
        lines.append(
            f"<loop name={quoteattr(joint.name)} type=\"{kind}\"><predecessor link={quoteattr(joint.parent)}>"
            f"{origin_xml(np.linalg.solve(world[joint.parent], joint.pose))}</predecessor>"
            f"<successor link={quoteattr(joint.child)}/>{axis_xml}</loop>"
        )
    for joint in joints:
        if joint.kind == "gearbox":
            lines.append(_gearbox(joint, parent_of, path))
    lines.append("</robot>")
    document = _xml.parse_bytes("\n".join(lines).encode(), f"{path} (as URDF)")
    collected.merge(extra)
    return parse_urdfplus(document, path, name_hint, floating, collected)


def _rpy(rotation: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = float(np.arcsin(-np.clip(rotation[2, 0], -1.0, 1.0)))
    if abs(rotation[2, 0]) < 1.0 - 1e-12:
        roll = float(np.arctan2(rotation[2, 1], rotation[2, 2]))
        yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    else:
        roll, yaw = float(np.arctan2(-rotation[1, 2], rotation[1, 1])), 0.0
    return np.array([roll, pitch, yaw])


def _gearbox(joint: _Joint, parent_of: dict[str, tuple[str, _Joint]], path: str) -> str:
    where = _xml.describe(joint.element)
    reference = _text(_child(joint.element, "gearbox_reference_body"))
    if not reference:
        raise DescriptionError(path, where, "gearbox has no <gearbox_reference_body>",
                               "name the link both geared links turn against", joint.element.sourceline)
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
