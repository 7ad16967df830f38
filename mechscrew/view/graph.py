"""The coupling graph drawn as SVG: links are nodes, joints are edges.

- The ground is a square; other links are circles, each labelled with its full name.
- Tree joints are solid lines, loop-closing joints dashed; each edge is labelled with its
  joint's name and type letter (R, P, S, U, C, E, F…). Parallel joints between two links
  are drawn as arcs.
- Every edge carries ``data-joint`` (its name): the page colours the joints that carry a
  self-stress when that self-stress is selected, and marks the joint that relieves it.
- Each idle group is outlined (a dashed green hull around its links).
- Blocks of loops (links joined by more than one path: biconnected components) are drawn
  on a shaded background, so that a 40-loop chain reads as 40 four-bars in a row.

The links' places come from :mod:`mechscrew.view.layout` (no crossing wherever the graph is
planar); the labels from :mod:`mechscrew.view.labels`: no two labels overlap (the drawing is
spread until each finds a free place), and none is shortened. The SVG is shown at its natural
size [px] (a small one enlarged up to 1.5 times), shrunk to fit its column to 85 % at most: a
larger graph scrolls rather than shrinks its text further. A drawing wider than 1200 px is
turned upright.
"""

from __future__ import annotations

import html
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mechscrew.davies.graph import coupling_graph
from mechscrew.davies.result import PoseResult
from mechscrew.utils import ground_node
from mechscrew.view.labels import EDGE_FONT, NODE_FONT, Box, Label, place, text_width
from mechscrew.view.layout import positions

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["GraphDrawing", "draw_graph"]

#: Letter drawn on an edge for each joint kind.
LETTERS = {
    "revolute": "R", "continuous": "R", "prismatic": "P", "spherical": "S", "ball": "S", "universal": "U",
    "cylindrical": "C", "planar": "E", "fixed": "W", "floating": "F", "helical": "H", "compound": "K",
    "sphere_cylinder": "SC", "point_contact": "PC",
}
_PAD, _HULL, _BEND = 8.0, 26.0, 22.0
#: A line's height [em].
_LINE = 1.3
#: Median edge length to start from [px]; times the layout is spread (×1.2) to free the labels.
_EDGE_PX, _SPREADS = 90.0, 30
#: Least scale a graph is shown at to fit its column (below it, the column scrolls) [-].
_SHRINK = 0.85
#: Widest drawing laid out across [px]: a wider one is turned upright (a page scrolls down).
_MAX_WIDTH = 1200.0
#: Where along an edge its label may sit (curve parameter), best first.
_ALONG = (0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8)


@dataclass(frozen=True)
class GraphDrawing:
    """The SVG of the coupling graph and what it draws.

    Attributes:
        svg: The ``<svg>`` element.
        nodes: Links drawn.
        edges: Joints drawn.
        blocks: Blocks of loops shaded.
        labels: The labels' boxes [px, in the SVG's frame]: each link's, then each joint's.
        width: Width it is shown at [px].
    """

    svg: str
    nodes: int
    edges: int
    blocks: int
    labels: tuple[Box, ...] = ()
    width: float = 0.0


def _blocks(n: int, pairs: list[tuple[int, int]]) -> list[set[int]]:
    import networkx as nx

    simple = nx.Graph()
    simple.add_nodes_from(range(n))
    counts: dict[tuple[int, int], int] = {}
    for a, b in pairs:
        key = (min(a, b), max(a, b))
        counts[key] = counts.get(key, 0) + 1
        simple.add_edge(a, b)
    blocks = [set(c) for c in nx.biconnected_components(simple) if len(c) > 2]
    blocks += [set(key) for key, k in counts.items() if k > 1 and not any(set(key) <= b for b in blocks)]
    return blocks


def _turn(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(points: np.ndarray, margin: float) -> str:
    """An SVG path around ``points``: the convex hull of circles of radius ``margin`` about them."""
    ring = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    circle = margin * np.column_stack([np.cos(ring), np.sin(ring)])
    grown = sorted({(float(x), float(y)) for x, y in (points[:, None, :] + circle[None]).reshape(-1, 2)})

    def half(sequence: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for point in sequence:  # Andrew's monotone chain
            while len(out) >= 2 and _turn(out[-2], out[-1], point) <= 0:
                out.pop()
            out.append(point)
        return out

    boundary = half(grown)[:-1] + half(grown[::-1])[:-1]
    return "M" + " L".join(f"{x:.1f},{y:.1f}" for x, y in boundary) + " Z"


def _curve(p: np.ndarray, q: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """The control point of the ``order``-th edge between ``p`` and ``q`` (0: straight, then arcs
    alternately on either side), and its unit normal."""
    length = float(np.hypot(*(q - p))) or 1.0
    normal = np.array([-(q - p)[1], (q - p)[0]]) / length
    bend = 0.0 if order == 0 else _BEND * ((order + 1) // 2) * (1 if order % 2 else -1)
    return (p + q) / 2 + bend * normal, normal


def _on_curve(p: np.ndarray, c: np.ndarray, q: np.ndarray, t: float) -> np.ndarray:
    return (1 - t) ** 2 * p + 2 * t * (1 - t) * c + t**2 * q


def _lines(name: str) -> list[str]:
    """A link's name on the lines it is written on: a merged name ``a::b`` on two, the ``::``
    ending the first (nothing is left out)."""
    head, sep, tail = name.partition("::")
    return [head + sep, tail] if sep and head and tail else [name]


def _text(name: str, box: Box) -> str:
    """A link's label: its name's lines, centred in ``box``."""
    lines = _lines(name)
    step = box.height / len(lines)
    top = box.y - box.height / 2 + step / 2
    return "".join(f'<tspan x="{box.x:.1f}" y="{top + k * step:.1f}">{html.escape(line)}</tspan>'
                   for k, line in enumerate(lines))


def _labels(xy: np.ndarray, pairs: list[tuple[int, int]], orders: list[int], node_texts: list[str],
            edge_texts: list[str]) -> list[Label]:
    """Node labels (beside their node), then edge labels (along their edge), at positions ``xy`` [px]."""
    out = []
    for (x, y), text in zip(xy, node_texts, strict=True):
        lines = _lines(text)
        w, h = max(text_width(line, NODE_FONT) for line in lines), NODE_FONT * _LINE * len(lines)
        dx, dy = 10 + w / 2, 10 + h / 2
        places = [(x, y - dy), (x, y + dy), (x + dx, y), (x - dx, y), (x + dx, y - dy), (x - dx, y - dy),
                  (x + dx, y + dy), (x - dx, y + dy)]
        places += [(x + sx * (dx + k * w / 4), y + sy * (dy + k * h / 2)) for k in (1, 2) for sx in (0, 1, -1)
                   for sy in (-1, 1)]
        out.append(Label(text, w, h, np.array(places)))
    for (a, b), order, text in zip(pairs, orders, edge_texts, strict=True):
        p, q = xy[a], xy[b]
        c, normal = _curve(p, q, order)
        w, h = text_width(text, EDGE_FONT), EDGE_FONT * _LINE
        along = [_on_curve(p, c, q, t) for t in _ALONG]
        along += [_on_curve(p, c, q, t) + side * (h / 2 + 3) * normal for t in _ALONG for side in (1, -1)]
        out.append(Label(text, w, h, np.array(along)))
    return out


def _spread(xy: np.ndarray, pairs: list[tuple[int, int]], orders: list[int], node_texts: list[str],
            edge_texts: list[str], fixed: Callable[[np.ndarray], list[Box]]) -> tuple[np.ndarray, list[Box]]:
    """Positions [px] and label boxes (each link's, then each joint's): the layout scaled up
    until every label finds a free place. Joints' labels are placed first (they have fewer places)."""
    lengths = [float(np.hypot(*(xy[a] - xy[b]))) for a, b in pairs if a != b]
    unit = float(np.median(lengths)) if lengths else 1.0
    scale = _EDGE_PX / (unit or 1.0)
    n = len(node_texts)
    for _ in range(_SPREADS):
        points = xy * scale
        labels = _labels(points, pairs, orders, node_texts, edge_texts)
        boxes = place(labels[n:] + labels[:n], fixed(points))
        if boxes is not None:
            return points, boxes[len(labels) - n:] + boxes[:len(labels) - n]
        scale *= 1.1
    return points, [Box(float(label.places[0][0]), float(label.places[0][1]), label.width, label.height)
                    for label in labels]


def _oriented(xy: np.ndarray) -> np.ndarray:
    """``xy`` turned so that its longest extent is horizontal (its principal axis along x)."""
    centred = xy - xy.mean(axis=0)
    if len(xy) < 2 or not np.any(centred):
        return centred
    _, _, axes = np.linalg.svd(centred, full_matrices=False)
    return centred @ axes.T


def _shape_boxes(ground: int) -> Callable[[np.ndarray], list[Box]]:
    return lambda points: [Box(float(x), float(y), 20.0 if i == ground else 16.0, 20.0 if i == ground else 16.0)
                           for i, (x, y) in enumerate(points)]


def draw_graph(model: ClosedLoopModel, result: PoseResult) -> GraphDrawing:
    """Draw the coupling graph of ``model`` with the idle groups of ``result`` outlined."""
    graph = coupling_graph(model)
    n = len(graph.nodes)
    pairs = [(int(a), int(b)) for a, b in graph.edges]
    kinds = [tj.kind for tj in model.tree_joints] + [lp.kind for lp in model.loops]
    letters = [LETTERS.get(kind, kind[:2].upper()) for kind in kinds]
    seen: dict[tuple[int, int], int] = {}
    orders = []
    for a, b in pairs:
        key = (min(a, b), max(a, b))
        orders.append(seen.get(key, 0))
        seen[key] = orders[-1] + 1
    ground = ground_node()
    node_texts = list(graph.node_names)
    edge_texts = [f"{name} ({letter})" for name, letter in zip(graph.edge_names, letters, strict=True)]
    flat = _oriented(positions(n, pairs))
    xy, boxes = _spread(flat, pairs, orders, node_texts, edge_texts, _shape_boxes(ground))
    if float(np.ptp(xy[:, 0])) > _MAX_WIDTH:  # wider than a page: stand it up
        xy, boxes = _spread(flat[:, ::-1], pairs, orders, node_texts, edge_texts, _shape_boxes(ground))
    extent = np.array([[b.x - b.width / 2, b.y - b.height / 2, b.x + b.width / 2, b.y + b.height / 2]
                       for b in boxes] + [[x - _HULL, y - _HULL, x + _HULL, y + _HULL] for x, y in xy])
    low = extent[:, :2].min(axis=0) - _PAD
    width, height = extent[:, 2:].max(axis=0) - low + _PAD
    xy = xy - low
    boxes = [Box(b.x - float(low[0]), b.y - float(low[1]), b.width, b.height) for b in boxes]
    shown = max(width, min(1.5 * width, 480.0))  # a small graph a little enlarged
    parts: list[str] = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.0f} {height:.0f}" '
                        f'style="width:{shown:.0f}px;max-width:100%;min-width:{_SHRINK * shown:.0f}px" '
                        'class="graph" role="img" '
                        'aria-label="coupling graph">']
    blocks = _blocks(n, pairs)
    for k, block in enumerate(blocks):
        members = sorted(block)
        parts.append(f'<path class="block" data-block="{k}" d="{_hull(xy[members], 18.0)}"/>')
    position = {name: i for i, name in enumerate(graph.node_names)}
    for k, idle in enumerate(result.idle_freedoms, start=1):
        members = [position[name] for name in idle.link.split("+") if name in position]
        if members:
            parts.append(f'<path class="idle" data-idle="{k}" d="{_hull(xy[members], _HULL)}"/>')
    texts = []
    for e, ((a, b), order) in enumerate(zip(pairs, orders, strict=True)):
        p, q = xy[a], xy[b]
        c, _ = _curve(p, q, order)
        loop = e >= graph.n_tree
        name = html.escape(graph.edge_names[e], quote=True)
        box = boxes[n + e]
        parts.append(
            f'<g class="edge{" loop" if loop else ""}" data-joint="{name}"><title>{name} ({html.escape(kinds[e])}'
            f'{", loop joint" if loop else ""})</title>'
            f'<path d="M{p[0]:.1f},{p[1]:.1f} Q{c[0]:.1f},{c[1]:.1f} {q[0]:.1f},{q[1]:.1f}"/></g>')
        texts.append(f'<text class="edge-label" data-joint="{name}" x="{box.x:.1f}" y="{box.y:.1f}">{name}'
                     f'<tspan class="kind"> ({html.escape(letters[e])})</tspan></text>')
    for i, name in enumerate(graph.node_names):
        x, y = xy[i]
        title = html.escape(name, quote=True)
        if i == ground:
            shape = f'<rect x="{x - 9:.1f}" y="{y - 9:.1f}" width="18" height="18"/>'
        else:
            shape = f'<circle cx="{x:.1f}" cy="{y:.1f}" r="7"/>'
        parts.append(f'<g class="node{" ground" if i == ground else ""}" data-link="{title}"><title>{title}</title>'
                     f"{shape}</g>")
        texts.append(f'<text class="node-label" data-link="{title}" x="{boxes[i].x:.1f}" y="{boxes[i].y:.1f}">'
                     f"{_text(name, boxes[i])}</text>")
    parts += texts  # above every edge and node
    parts.append("</svg>")
    return GraphDrawing("".join(parts), n, len(pairs), len(blocks), tuple(boxes), float(shown))
