"""The coupling graph drawn as SVG: links are nodes, joints are edges.

- The ground is a square; other links are circles, labelled with their names.
- Tree joints are solid lines, loop-closing joints dashed; each edge is labelled with its
  joint type (R, P, S, U, C, E, F…). Parallel joints between two links are drawn as arcs.
- Every edge carries ``data-joint`` (its name): the page colours the joints that carry a
  self-stress when that self-stress is selected, and marks the joint that relieves it.
- Each idle group is outlined (a dashed green hull around its links).
- Blocks of loops (links joined by more than one path: biconnected components) are drawn
  on a shaded background, so that a 40-loop chain reads as 40 four-bars in a row.

The layout is Kamada–Kawai (networkx) on up to 300 links, a spring layout above.
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mechscrew.davies.graph import coupling_graph
from mechscrew.davies.result import PoseResult
from mechscrew.utils import ground_node

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["GraphDrawing", "draw_graph"]

#: Letter drawn on an edge for each joint kind.
LETTERS = {
    "revolute": "R", "continuous": "R", "prismatic": "P", "spherical": "S", "ball": "S", "universal": "U",
    "cylindrical": "C", "planar": "E", "fixed": "W", "floating": "F", "helical": "H", "compound": "K",
    "sphere_cylinder": "SC", "point_contact": "PC",
}
_WIDTH, _HEIGHT, _PAD = 640.0, 440.0, 36.0


@dataclass(frozen=True)
class GraphDrawing:
    """The SVG of the coupling graph and what it draws.

    Attributes:
        svg: The ``<svg>`` element.
        nodes: Links drawn.
        edges: Joints drawn.
        blocks: Blocks of loops shaded.
    """

    svg: str
    nodes: int
    edges: int
    blocks: int


def _layout(n: int, pairs: list[tuple[int, int]]) -> np.ndarray:
    import networkx as nx  # lazily: only the drawing needs a layout

    graph = nx.Graph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from(pairs)
    if n == 1:
        return np.zeros((1, 2))
    layout = nx.kamada_kawai_layout(graph) if n <= 300 else nx.spring_layout(graph, seed=0)
    points = np.array([layout[i] for i in range(n)], dtype=float)
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.where(high - low > 1e-12, high - low, 1.0)
    box = np.array([_WIDTH - 2 * _PAD, _HEIGHT - 2 * _PAD])
    return _PAD + (points - low) / span * box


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


def draw_graph(model: ClosedLoopModel, result: PoseResult) -> GraphDrawing:
    """Draw the coupling graph of ``model`` with the idle groups of ``result`` outlined."""
    graph = coupling_graph(model)
    n = len(graph.nodes)
    pairs = [(int(a), int(b)) for a, b in graph.edges]
    xy = _layout(n, pairs)
    kinds = [tj.kind for tj in model.tree_joints] + [lp.kind for lp in model.loops]
    parts: list[str] = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_WIDTH:.0f} {_HEIGHT:.0f}" '
                        'class="graph" role="img" aria-label="coupling graph">']
    blocks = _blocks(n, pairs)
    for k, block in enumerate(blocks):
        members = sorted(block)
        parts.append(f'<path class="block" data-block="{k}" d="{_hull(xy[members], 18.0)}"/>')
    position = {name: i for i, name in enumerate(graph.node_names)}
    for k, idle in enumerate(result.idle_freedoms, start=1):
        members = [position[name] for name in idle.link.split("+") if name in position]
        if members:
            parts.append(f'<path class="idle" data-idle="{k}" d="{_hull(xy[members], 26.0)}"/>')
    seen: dict[tuple[int, int], int] = {}
    for e, (a, b) in enumerate(pairs):
        key = (min(a, b), max(a, b))
        order = seen.get(key, 0)
        seen[key] = order + 1
        (x1, y1), (x2, y2) = xy[a], xy[b]
        bend = 0.0 if order == 0 else 18.0 * ((order + 1) // 2) * (1 if order % 2 else -1)
        mx, my = (x1 + x2) / 2, (y1 + y2) / 2
        length = float(np.hypot(x2 - x1, y2 - y1)) or 1.0
        cx, cy = mx - bend * (y2 - y1) / length, my + bend * (x2 - x1) / length
        loop = e >= graph.n_tree
        name = html.escape(graph.edge_names[e], quote=True)
        letter = LETTERS.get(kinds[e], kinds[e][:2].upper())
        parts.append(
            f'<g class="edge{" loop" if loop else ""}" data-joint="{name}"><title>{name} ({html.escape(kinds[e])}'
            f'{", loop joint" if loop else ""})</title>'
            f'<path d="M{x1:.1f},{y1:.1f} Q{cx:.1f},{cy:.1f} {x2:.1f},{y2:.1f}"/>'
            f'<text x="{(mx + cx) / 2:.1f}" y="{(my + cy) / 2:.1f}">{html.escape(letter)}</text></g>')
    ground = ground_node()
    for i, name in enumerate(graph.node_names):
        x, y = xy[i]
        label = html.escape(name if len(name) <= 18 else name[:17] + "…")
        title = html.escape(name)
        if i == ground:
            shape = f'<rect x="{x - 9:.1f}" y="{y - 9:.1f}" width="18" height="18"/>'
        else:
            shape = f'<circle cx="{x:.1f}" cy="{y:.1f}" r="7"/>'
        parts.append(f'<g class="node{" ground" if i == ground else ""}" data-link="{title}"><title>{title}</title>'
                     f'{shape}<text x="{x:.1f}" y="{y - 12:.1f}">{label}</text></g>')
    parts.append("</svg>")
    return GraphDrawing("".join(parts), n, len(pairs), len(blocks))
