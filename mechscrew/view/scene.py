"""The mechanism in 3D at the analysed pose, as MeshCat scene commands (three.js JSON).

Layers (MeshCat paths, each toggled in the page's scene controls):

- ``visuals``: the description's link geometry (meshes, boxes, cylinders, spheres...);
- ``links``: each link without visuals drawn as capsules from its hub (the mean of its
  joint centres) to each of its joint centres; the ground as small blocks at its joints;
- ``joints``: a sphere at each joint centre, tree joints grey, loop joints orange;
- ``axes``: each freedom's screw axis near its joint (rotations blue, translations green);
- ``redundancies/K``: self-stress K as its force line (red), clipped to the mechanism's
  bounds (:func:`clip`), with a ball at the point the page's text says it passes through;
  or as a couple arrow (purple) at the joint that relieves it;
- ``idle/K``: idle freedom K as its spin axis (green) through the spinning group;
- ``near/K``: near decision K (with ``--tolerance``) as the change that makes it exact
  (gold), at the joint it changes.

Lengths are scaled so that the mechanism spans about two scene units: the scene is the
same whatever the file's units. :attr:`Scene.radius` (the bounds' half diagonal, in scene
units) lets the page frame it whatever the window's shape, and :attr:`Scene.marks` (each
joint's and link's name and place) lets it name what the pointer is over.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from itertools import count
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew import kinematics
from mechscrew.davies.result import PoseResult
from mechscrew.davies.screws import ScrewAxis
from mechscrew.utils import ground_node

if TYPE_CHECKING:
    from mechscrew.analysis.near import Decision
    from urdf_ext import ClosedLoopModel
    from urdf_ext.visuals import Visual

__all__ = ["MARGIN", "Scene", "bounds", "clip", "scene", "skeletons"]

#: How far lines may run past the joints' bounding box, per side [fraction of the span].
MARGIN = 0.25

_GREY, _ORANGE, _BLUE, _GREEN, _RED, _PURPLE, _IDLE, _VISUAL, _NEAR = (
    0x8C96A0, 0xF28E2B, 0x4E79A7, 0x59A14F, 0xE15759, 0xB07AA1, 0x2CA02C, 0xB8C4D0, 0xEDC948)


@dataclass(frozen=True)
class Scene:
    """MeshCat commands and what they draw.

    Attributes:
        commands: ``set_object`` / ``set_transform`` commands, in order.
        redundancies: Number of self-stresses drawn.
        idle_axes: Number of idle spin axes drawn.
        size: Span of the mechanism [m] (before the scene's scaling).
        near: Near decisions drawn.
        radius: How far the joints and visuals reach from the scene's centre, in scene units
            (after scaling): what the camera frames.
        marks: Each joint (``kind`` ``joint``, its type, whether it closes a loop) and link
            (``kind`` ``link``) with its place ``at`` [m, before the scene's scaling].
    """

    commands: tuple[dict[str, Any], ...]
    redundancies: int
    idle_axes: int
    size: float
    near: int = 0
    radius: float = 1.0
    marks: tuple[dict[str, Any], ...] = ()


def bounds(centres: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """The box lines are clipped to: the joint centres' box grown by :data:`MARGIN` × ``size`` [m]."""
    pad = MARGIN * size
    return centres.min(axis=0) - pad, centres.max(axis=0) + pad


def clip(start: np.ndarray, end: np.ndarray, low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The part of the segment ``start``–``end`` inside the box ``low``–``high``, or ``None``
    when it misses the box (Liang–Barsky)."""
    direction = end - start
    enter, leave = 0.0, 1.0
    for k in range(len(start)):
        if abs(float(direction[k])) < 1e-15:
            if not low[k] <= start[k] <= high[k]:
                return None
            continue
        t1, t2 = (low[k] - start[k]) / direction[k], (high[k] - start[k]) / direction[k]
        enter, leave = max(enter, float(min(t1, t2))), min(leave, float(max(t1, t2)))
        if enter >= leave:
            return None
    return start + enter * direction, start + leave * direction


class _Builder:
    """three.js JSON objects with unique identifiers."""

    def __init__(self, prefix: str = "mechscrew") -> None:
        self._ids = count()
        self._prefix = prefix

    def _uuid(self) -> str:
        return f"{self._prefix}-{next(self._ids)}"

    def mesh(self, geometry: dict[str, Any], color: int, matrix: np.ndarray, opacity: float = 1.0,
             flat: bool = False) -> dict[str, Any]:
        g, m, o = self._uuid(), self._uuid(), self._uuid()
        material: dict[str, Any] = {"uuid": m, "type": "MeshPhongMaterial" if flat else "MeshLambertMaterial",
                                    "color": color}
        if flat:  # a mesh carries no normals: shade its faces flat
            material.update(flatShading=True, side=2)
        if opacity < 1.0:
            material.update(transparent=True, opacity=opacity)
        return {
            "metadata": {"version": 4.5, "type": "Object"},
            "geometries": [{"uuid": g, **geometry}],
            "materials": [material],
            "object": {"uuid": o, "type": "Mesh", "geometry": g, "material": m,
                       "matrix": [float(x) for x in matrix.T.ravel()]},
        }


def _frame(origin: np.ndarray, y_axis: np.ndarray | None = None) -> np.ndarray:
    """A 4×4 placement at ``origin`` whose y axis (three.js cylinders' axis) is ``y_axis``."""
    out = np.eye(4)
    out[:3, 3] = origin
    if y_axis is not None:
        y = y_axis / float(np.linalg.norm(y_axis))
        helper = np.array([1.0, 0.0, 0.0]) if abs(y[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
        x = np.cross(y, helper)
        x /= float(np.linalg.norm(x))
        out[:3, :3] = np.column_stack([x, y, np.cross(x, y)])
    return out


def _rod(b: _Builder, start: np.ndarray, end: np.ndarray, radius: float, color: int,
         opacity: float = 1.0) -> dict[str, Any] | None:
    length = float(np.linalg.norm(end - start))
    if length < 1e-12:
        return None
    geometry = {"type": "CylinderGeometry", "radiusTop": radius, "radiusBottom": radius, "height": length,
                "radialSegments": 12}
    return b.mesh(geometry, color, _frame((start + end) / 2, end - start), opacity)


def _ball(b: _Builder, centre: np.ndarray, radius: float, color: int) -> dict[str, Any]:
    geometry = {"type": "SphereGeometry", "radius": radius, "widthSegments": 16, "heightSegments": 12}
    return b.mesh(geometry, color, _frame(centre))


def _cone(b: _Builder, base: np.ndarray, direction: np.ndarray, radius: float, color: int) -> dict[str, Any]:
    height = 3 * radius
    geometry = {"type": "ConeGeometry", "radius": radius, "height": height, "radialSegments": 12}
    unit = direction / float(np.linalg.norm(direction))
    return b.mesh(geometry, color, _frame(base + unit * height / 2, unit))


def _nearest(axis: ScrewAxis, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The axis's direction and its point nearest ``target`` (``target`` for a couple)."""
    direction = np.asarray(axis.direction, dtype=float)
    if axis.point is None:
        return direction, target
    point = np.asarray(axis.point, dtype=float)
    return direction, point + direction * float(np.dot(target - point, direction))


def _set(path: str, obj: dict[str, Any] | None) -> Iterator[dict[str, Any]]:
    if obj is not None:
        yield {"type": "set_object", "path": f"/meshcat/{path}", "object": obj}


def _arrow(b: _Builder, path: str, start: np.ndarray, end: np.ndarray, radius: float, color: int,
           heads: int = 1, head: float = 2.5) -> Iterator[dict[str, Any]]:
    """A shaft from ``start`` to ``end`` with ``heads`` cones of ``head`` times its radius."""
    direction = end - start
    yield from _set(f"{path}/shaft", _rod(b, start, end, radius, color))
    yield from _set(f"{path}/head", _cone(b, end, direction, head * radius, color))
    if heads == 2:
        yield from _set(f"{path}/head2", _cone(b, end - direction * 0.25, direction, head * radius, color))


def _visual_object(b: _Builder, visual: Visual, world: np.ndarray) -> dict[str, Any] | None:
    """A visual as a three.js mesh at ``world`` (link placement · visual placement)."""
    placement = world @ visual.placement
    z_up = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0], [0, -1.0, 0, 0], [0, 0, 0, 1.0]])  # three.js y → z
    size = visual.size
    if visual.shape == "box":
        geometry = {"type": "BoxGeometry", "width": size[0], "height": size[1], "depth": size[2]}
    elif visual.shape in ("cylinder", "capsule"):
        geometry = {"type": "CylinderGeometry", "radiusTop": size[0], "radiusBottom": size[0],
                    "height": size[1] + (2 * size[0] if visual.shape == "capsule" else 0.0), "radialSegments": 16}
        placement = placement @ z_up.T
    elif visual.shape == "sphere":
        geometry = {"type": "SphereGeometry", "radius": size[0], "widthSegments": 16, "heightSegments": 12}
    elif visual.shape == "ellipsoid":
        geometry = {"type": "SphereGeometry", "radius": 1.0, "widthSegments": 16, "heightSegments": 12}
        placement = placement @ np.diag([size[0], size[1], size[2], 1.0])
    elif visual.shape == "mesh" and len(visual.faces):
        geometry = {"type": "BufferGeometry", "data": {
            "attributes": {"position": {"itemSize": 3, "type": "Float32Array", "normalized": False,
                                        "array": [round(float(x), 6) for x in visual.vertices.ravel()]}},
            "index": {"type": "Uint32Array", "array": [int(i) for i in visual.faces.ravel()]}}}
        return b.mesh(geometry, _VISUAL, placement, 0.55, flat=True)
    else:
        return None
    return b.mesh(geometry, _VISUAL, placement, 0.55)


def _touching(model: ClosedLoopModel) -> dict[int, list[int]]:
    """Body index → the edges (tree joints, then loops) that touch it."""
    edges = [(tj.parent, tj.child) for tj in model.tree_joints] + [
        (lp.predecessor_body, lp.successor_body) for lp in model.loops]
    by_body: dict[int, list[int]] = {}
    for e, (p, c) in enumerate(edges):
        by_body.setdefault(p, []).append(e)
        by_body.setdefault(c, []).append(e)
    return by_body


def _size(model: ClosedLoopModel, centres: np.ndarray, length: float) -> float:
    span = float(np.ptp(centres, axis=0).max()) if len(centres) > 1 else 0.0
    return span or length or 1.0


def _skeleton(b: _Builder, model: ClosedLoopModel, centres: np.ndarray, size: float,
              prefix: str, shown: frozenset[int] = frozenset()) -> list[dict[str, Any]]:
    """Links as capsules from their hubs to their joint centres (but the ``shown`` bodies,
    drawn from their visuals), and the joints as spheres."""
    radius = 0.015 * size
    commands: list[dict[str, Any]] = []
    ground = model.bodies[ground_node()].index
    by_body = _touching(model)
    for body in model.bodies:
        touching = by_body.get(body.index, [])
        if not touching or body.index in shown:
            continue
        points = centres[touching]
        hub = points.mean(axis=0)
        if body.index == ground:
            for k, point in enumerate(points):
                commands.extend(_set(f"{prefix}links/ground/{k}", b.mesh(
                    {"type": "BoxGeometry", "width": 6 * radius, "height": 6 * radius, "depth": 6 * radius},
                    0x555555, _frame(point), 0.5)))
            continue
        for k, point in enumerate(points):
            commands.extend(_set(f"{prefix}links/{body.index}/{k}", _rod(b, hub, point, radius, _GREY)))
        commands.extend(_set(f"{prefix}links/{body.index}/hub", _ball(b, hub, 1.3 * radius, _GREY)))
    n_tree = len(model.tree_joints)
    for e, centre in enumerate(centres):
        commands.extend(_set(f"{prefix}joints/{e}", _ball(b, centre, 2.2 * radius,
                                                           _GREY if e < n_tree else _ORANGE)))
    return commands


def skeletons(model: ClosedLoopModel, qs: np.ndarray, size: float) -> list[dict[str, Any]]:
    """Links and joints of each configuration of ``qs`` under ``samples/K/``, sized like a scene.

    Args:
        model: The mechanism.
        qs: (N, nq) configurations.
        size: The :attr:`Scene.size` whose links and joints these match [m].
    """
    stack = kinematics.screws(model, np.asarray(qs, dtype=float), centres=True)
    b = _Builder("sample")
    commands: list[dict[str, Any]] = []
    for k in range(len(stack)):
        commands.extend(_skeleton(b, model, np.asarray(stack.centres[k]), size, f"samples/{k}/"))
    return commands


def scene(model: ClosedLoopModel, q: np.ndarray, result: PoseResult, visuals: Sequence[Visual] = (),
          near: Sequence[Decision] = ()) -> Scene:
    """Draw ``model`` at ``q`` with the self-stresses and idle freedoms of ``result``.

    Args:
        model: The mechanism.
        q: The analysed configuration.
        result: The analysis there.
        visuals: The description's link geometry (links without any are drawn as capsules).
        near: Decisions a design tolerance decides otherwise: each drawn at the joint its fix
            changes, as the rotation (gold arrow about the axis to turn it about) or the
            displacement (gold arrow along it) that makes it exact.
    """
    names = tuple(model.joint_names)
    js = kinematics.screws(model, np.asarray(q, dtype=float)[None, :], centres=True)
    centres = np.asarray(js.centres[0])
    twists = np.asarray(js.twists[0])
    size = _size(model, centres, js.length)
    radius = 0.015 * size
    b = _Builder()
    placements = kinematics.link_placements(model, q, sorted({v.link for v in visuals}))
    owner = {name: body.index for body in model.bodies for name in body.links}
    commands: list[dict[str, Any]] = []
    shown: set[int] = set()
    extent = [centres]  # what the camera frames: the joints and the visuals' corners
    for k, visual in enumerate(visuals):
        if visual.link in placements and visual.link in owner:
            obj = _visual_object(b, visual, placements[visual.link])
            if obj is not None:
                commands.extend(_set(f"visuals/{visual.link}/{k}", obj))
                shown.add(owner[visual.link])
                extent.append(_corners(visual, placements[visual.link]))
    commands += _skeleton(b, model, centres, size, "", frozenset(shown))
    by_body = _touching(model)
    for f in range(twists.shape[1]):
        w, v = twists[:3, f], twists[3:, f]
        centre = centres[int(js.freedom_edge[f])]
        if float(np.linalg.norm(w)) > 1e-9:
            direction = w / float(np.linalg.norm(w))
            point = np.cross(w, v) / float(np.dot(w, w))
            point = point + direction * float(np.dot(centre - point, direction))
            color = _BLUE
        else:
            direction, point, color = v / float(np.linalg.norm(v)), centre, _GREEN
        half = direction * 0.06 * size
        commands.extend(_set(f"axes/{f}", _rod(b, point - half, point + half, 0.4 * radius, color)))
    index = {name: e for e, name in enumerate(names)}
    low, high = bounds(centres, size)
    for k, stress in enumerate(result.redundancies, start=1):
        at = centres[index[stress.joint]] if stress.joint in index else centres.mean(axis=0)
        direction, point = _nearest(stress.axis, at)
        if stress.kind == "couple":
            commands.extend(_arrow(b, f"redundancies/{k}", at, at + direction * 0.25 * size, 0.5 * radius,
                                   _PURPLE, heads=2))
            continue
        through = np.asarray(stress.axis.point, dtype=float)  # the point the text names
        reach = float(np.linalg.norm(high - low))
        inside = clip(through - direction * reach, through + direction * reach, low, high)
        start, end = inside if inside is not None else (through - direction * MARGIN * size,
                                                        through + direction * MARGIN * size)
        commands.extend(_arrow(b, f"redundancies/{k}", start, end, 0.5 * radius, _RED))
        commands.extend(_set(f"redundancies/{k}/through", _ball(b, through, 1.6 * radius, _RED)))
    body_of = {b_.name: b_.index for b_ in model.bodies}
    for k, idle in enumerate(result.idle_freedoms, start=1):
        group = [body_of[n] for n in idle.link.split("+") if n in body_of]
        points = np.concatenate([centres[by_body.get(g, [])] for g in group]) if group else centres
        direction, point = _nearest(idle.axis, points.mean(axis=0) if len(points) else centres.mean(axis=0))
        half = direction * 0.22 * size
        commands.extend(_arrow(b, f"idle/{k}", point - half, point + half, 1.3 * radius, _IDLE, head=1.6))
    drawn_near = 0
    for k, decision in enumerate(near, start=1):
        fix = decision.fix[0] if decision.fix else None
        if fix is None or fix.joint not in index:
            continue
        at = centres[index[fix.joint]]
        direction = np.asarray(fix.about if fix.rotation > 0.0 else fix.along, dtype=float)
        if float(np.linalg.norm(direction)) < 1e-12:
            continue
        commands.extend(_arrow(b, f"near/{k}", at, at + direction * 0.2 * size, 0.7 * radius, _NEAR,
                               heads=2 if fix.rotation > 0.0 else 1))
        drawn_near += 1
    centre = (centres.max(axis=0) + centres.min(axis=0)) / 2 if len(centres) else np.zeros(3)
    scale = 2.0 / size
    root = np.eye(4) * scale
    root[3, 3] = 1.0
    root[:3, 3] = -scale * centre
    commands.append({"type": "set_transform", "path": "/meshcat", "matrix": [float(x) for x in root.T.ravel()]})
    marks = _marks(model, centres)
    return Scene(tuple(commands), len(result.redundancies), len(result.idle_freedoms), size, drawn_near,
                 _reach(np.concatenate(extent), centre) * scale, marks)


def _corners(visual: Visual, world: np.ndarray) -> np.ndarray:
    """The corners of a visual's bounding box, placed by ``world`` (its link's placement) [m]."""
    if visual.shape == "mesh" and len(visual.vertices):
        low, high = visual.vertices.min(axis=0), visual.vertices.max(axis=0)
    else:
        size = np.asarray(visual.size, dtype=float)
        half = size / 2 if visual.shape == "box" else np.full(3, float(np.max(size)))
        low, high = -half, half
    corners = np.array([[x, y, z, 1.0] for x in (low[0], high[0]) for y in (low[1], high[1])
                        for z in (low[2], high[2])])
    return (corners @ (world @ visual.placement).T)[:, :3]


def _reach(points: np.ndarray, centre: np.ndarray) -> float:
    """The largest distance of ``points`` from ``centre`` [m] (1 without points)."""
    return float(np.max(np.linalg.norm(points - centre, axis=1))) if len(points) else 1.0


def _marks(model: ClosedLoopModel, centres: np.ndarray) -> tuple[dict[str, Any], ...]:
    """Each joint at its centre and each link at its hub (the mean of its joints' centres)."""
    n_tree = len(model.tree_joints)
    kinds = [tj.kind for tj in model.tree_joints] + [lp.kind for lp in model.loops]
    marks = [{"kind": "joint", "name": name, "type": kinds[e], "loop": e >= n_tree,
              "at": [round(float(x), 6) for x in centres[e]]} for e, name in enumerate(model.joint_names)]
    name_of = {body.index: body.name for body in model.bodies}
    for body, touching in sorted(_touching(model).items()):
        marks.append({"kind": "link", "name": name_of[body],
                      "at": [round(float(x), 6) for x in centres[touching].mean(axis=0)]})
    return tuple(marks)
