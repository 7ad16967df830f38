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

The reader is split by concept: :mod:`urdf_ext._sdf_frames` (version, scopes, frames and
poses), :mod:`urdf_ext._sdf_joints` (joint types, axes, pitches, mimic, gearboxes),
:mod:`urdf_ext._sdf_include` (confined ``<include>`` resolution and its bounds) and
:mod:`urdf_ext._sdf_models` (the model chosen in a file or world, nested and included
models read into one); this module assembles the URDF+ document (:func:`parse_sdf`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING
from xml.sax.saxutils import quoteattr

import numpy as np
from lxml import etree

from . import _xml
from ._assemble import Collected
from ._joint_types import universal_axes_problem
from ._lazy import lazy_module
from ._model import ClosedLoopModel
from ._sdf_frames import MODEL, WORLD, child_of, text_of
from ._sdf_include import MAX_INCLUDE_DEPTH, MAX_INCLUDES, SEARCH_PATH_VARIABLES, search_path
from ._sdf_joints import JOINT_WEIGHT, LOOP_KIND, Joint, gearbox_of, mimic_of
from ._sdf_models import read_document
from ._urdfplus import parse_urdfplus
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import networkx as nx
else:
    nx = lazy_module("networkx")

__all__ = ["MAX_INCLUDES", "MAX_INCLUDE_DEPTH", "SEARCH_PATH_VARIABLES", "parse_sdf", "search_path"]

def _mass(link: etree._Element, path: str) -> float:
    inertial = child_of(link, "inertial")
    if inertial is None:
        return 1.0  # SDFormat's default inertial is a unit mass
    mass = child_of(inertial, "mass")
    if mass is None or not text_of(mass):
        return 1.0
    value = float(_xml.floats(text_of(mass), 1, path, mass, "mass")[0])
    if value < 0:
        raise DescriptionError(path, _xml.describe(link), f"mass {value:g} is negative", "give a mass ≥ 0 [kg]",
                               mass.sourceline)
    return value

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
    name, read, model_el, static = read_document(root, path, directory, allowed, model)
    links, joints, collected, frames = read.links, read.joints, read.collected, read.frames
    world_joints = [j for j in joints if j.parent == WORLD]
    if world_joints or static:
        if floating:
            what = "is a joint to the world" if world_joints else "is a static model"
            element = world_joints[0].element if world_joints else model_el
            raise DescriptionError(path, _xml.describe(element), what,
                                   "a model fixed to the world cannot float; do not ask for a floating base", None,
                                   hint="floating.fixed")
        if static and not world_joints:
            collected.base_reason = "SDFormat: static model"
    elif floating is None:
        floating = True
        collected.base_reason = "SDFormat: no joint to world"
    graph = nx.MultiGraph()
    graph.add_nodes_from(links)
    if world_joints:
        graph.add_node(WORLD)
        root_link = WORLD
    else:
        root_link = frames.attached.get(MODEL) or next(iter(links))  # the canonical link
    for joint in joints:
        if joint.kind != "gearbox":
            graph.add_edge(joint.parent, joint.child, key=joint.name, weight=JOINT_WEIGHT[joint.kind])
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
    parent_of: dict[str, tuple[str, Joint]] = {}
    for tail, head in nx.bfs_edges(tree, root_link):
        parent_of[head] = (tail, by_name[tree.edges[tail, head]["joint"]])

    world = {link: frames.pose(link) for link in links}
    world[WORLD] = np.eye(4)
    lines = [f"<robot name={quoteattr(name or name_hint)}>"]

    def link_xml(link: str, mass: float) -> str:
        inertia = '<inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>'
        inertial = f'<inertial><mass value="{mass:.17g}"/>{inertia}</inertial>' if mass > 0 else ""
        return f"<link name={quoteattr(link)}>{inertial}</link>"

    def origin_xml(transform: np.ndarray) -> str:
        return f"<origin xyz=\"{_fmt(transform[:3, 3])}\" rpy=\"{_fmt(_rpy(transform[:3, :3]))}\"/>"

    limit = '<limit lower="-1e3" upper="1e3" effort="1" velocity="1"/>'
    lines.append(link_xml(root_link, 0.0 if root_link == WORLD else _mass(links[root_link],
                                                                          read.link_sources[root_link])))
    for link in nx.bfs_tree(tree, root_link):
        if link == root_link:
            continue
        parent, joint = parent_of[link]
        assert joint.pose is not None
        lines.append(link_xml(link, _mass(links[link], read.link_sources[link])))
        if child_of(links[link], "visual") is not None or child_of(links[link], "collision") is not None:
            collected.solid.add(link)  # a body even at zero mass: it has geometry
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
        kind = LOOP_KIND[joint.kind]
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
            lines.append(gearbox_of(joint, parent_of, frames))
        for coupling in mimic_of(joint, by_name, parent_of, collected.warnings):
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
