"""Where the coupling graph's links go: a drawing without crossings wherever the graph is planar.

1. Kamada–Kawai (networkx), started from a planar embedding (:func:`networkx.planar_layout`)
   when the graph is planar: a cycle comes out a convex polygon, a chain of four-bars a row of
   quadrilaterals; taken when it has no crossing.
2. Otherwise, for a planar graph, the embedding moved as far towards that even drawing as it
   goes without a crossing (a straight-line planar embedding is never crossed, but uneven),
   then evened out by spring forces node by node, each step kept only if it adds no crossing.
3. A graph that is not planar: Kamada–Kawai from the embedding's or its default (circular)
   start, whichever crosses less.

Above :data:`MAX_KAMADA_KAWAI` links, a spring layout alone (the others take too long).
Positions are in layout units; the drawing scales them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["MAX_KAMADA_KAWAI", "MAX_RELAXED", "crossings", "positions"]

#: Most links laid out by Kamada–Kawai; a spring layout above.
MAX_KAMADA_KAWAI = 300
#: Most links whose crossing-free blend is evened out, and the rounds of it.
MAX_RELAXED, _RELAX_ROUNDS = 60, 60


def crossings(xy: np.ndarray, pairs: Sequence[tuple[int, int]]) -> int:
    """How many pairs of straight edges ``pairs`` (node indices into ``xy``, (n, 2)) cross.

    Edges that share a node, and repeated edges, never count; touching at an end does not count.
    """
    unique = sorted({(min(a, b), max(a, b)) for a, b in pairs if a != b})
    if len(unique) < 2:
        return 0
    ends = np.asarray(unique)
    p, r = xy[ends[:, 0]], xy[ends[:, 1]] - xy[ends[:, 0]]
    i, j = np.triu_indices(len(unique), k=1)
    shared = ((ends[i, 0, None] == ends[j]) | (ends[i, 1, None] == ends[j])).any(axis=1)
    return int(np.count_nonzero(_segments_cross(p[i], r[i], p[j], r[j]) & ~shared))


def _normalised(xy: np.ndarray, pairs: Sequence[tuple[int, int]]) -> np.ndarray:
    """``xy`` centred, its median edge of length 1."""
    lengths = [float(np.hypot(*(xy[a] - xy[b]))) for a, b in pairs if a != b]
    unit = float(np.median(lengths)) if lengths else 1.0
    return (xy - xy.mean(axis=0)) / (unit or 1.0)


def _blend(planar: np.ndarray, even: np.ndarray, pairs: Sequence[tuple[int, int]], steps: int = 8) -> np.ndarray:
    """The point of the way from the planar drawing to the even one that goes farthest without a
    crossing (bisection on the share of the way)."""
    a, b = _normalised(planar, pairs), _normalised(even, pairs)
    low, high = 0.0, 1.0
    for _ in range(steps):
        middle = (low + high) / 2
        if crossings((1 - middle) * a + middle * b, pairs) == 0:
            low = middle
        else:
            high = middle
    return (1 - low) * a + low * b


def _segments_cross(p: np.ndarray, r: np.ndarray, q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Whether segments p→p+r cross segments q→q+t, element by element (inside both, not at an end)."""
    denominator = r[:, 0] * t[:, 1] - r[:, 1] * t[:, 0]
    gap = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (gap[:, 0] * t[:, 1] - gap[:, 1] * t[:, 0]) / denominator
        v = (gap[:, 0] * r[:, 1] - gap[:, 1] * r[:, 0]) / denominator
    eps = 1e-9
    return (np.abs(denominator) > 1e-12) & (u > eps) & (u < 1 - eps) & (v > eps) & (v < 1 - eps)


def _relax(xy: np.ndarray, pairs: Sequence[tuple[int, int]], rounds: int = _RELAX_ROUNDS) -> np.ndarray:
    """``xy`` (no crossing, median edge 1) evened out: node by node, a capped step along the spring
    forces (edges pull towards length 1; nodes, and edges not at the node, push away), kept only
    when none of the node's edges then crosses another."""
    ends = np.asarray(sorted({(min(a, b), max(a, b)) for a, b in pairs if a != b}), dtype=int).reshape(-1, 2)
    xy = xy.copy()
    n = len(xy)
    if not len(ends):
        return xy
    for round_ in range(rounds):
        step = 0.08 * (1.0 - round_ / rounds) + 0.005
        for i in range(n):
            gap = xy[i] - xy
            distance = np.maximum(np.linalg.norm(gap, axis=1), 1e-3)
            force = (gap / distance[:, None] ** 2).sum(axis=0) * 0.3
            mine = (ends[:, 0] == i) | (ends[:, 1] == i)
            others = xy[np.where(ends[mine, 0] == i, ends[mine, 1], ends[mine, 0])]
            along = others - xy[i]
            length = np.maximum(np.linalg.norm(along, axis=1), 1e-9)[:, None]
            force += (along * (length - 1.0) / length).sum(axis=0)
            start, end = xy[ends[~mine, 0]], xy[ends[~mine, 1]]  # edges elsewhere push the node off
            span = end - start
            t = np.clip(((xy[i] - start) * span).sum(axis=1) / np.maximum((span * span).sum(axis=1), 1e-12), 0, 1)
            off = xy[i] - (start + t[:, None] * span)
            d = np.maximum(np.linalg.norm(off, axis=1), 1e-3)[:, None]
            force += (off / d**2 * (d < 0.6)).sum(axis=0) * 0.2
            size = float(np.linalg.norm(force))
            if size < 1e-9:
                continue
            moved = xy.copy()
            moved[i] = xy[i] + force / size * min(size, step)
            own, rest = ends[mine], ends[~mine]
            if len(rest) and len(own):
                a, b = np.repeat(own, len(rest), axis=0), np.tile(rest, (len(own), 1))
                shared = (a[:, :1] == b).any(axis=1) | (a[:, 1:] == b).any(axis=1)
                p, q = moved[a[:, 0]], moved[b[:, 0]]
                if np.any(_segments_cross(p, moved[a[:, 1]] - p, q, moved[b[:, 1]] - q) & ~shared):
                    continue
            xy = moved
    return xy


def positions(n: int, pairs: Sequence[tuple[int, int]]) -> np.ndarray:
    """(n, 2) positions of ``n`` nodes joined by ``pairs``, with as few crossings as found."""
    import networkx as nx  # lazily: only the drawing needs a layout

    if n <= 1:
        return np.zeros((n, 2))
    graph = nx.Graph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from((a, b) for a, b in pairs if a != b)

    def array(layout: dict[int, np.ndarray]) -> np.ndarray:
        return np.array([layout[i] for i in range(n)], dtype=float)

    if n > MAX_KAMADA_KAWAI:
        return array(nx.spring_layout(graph, seed=0))
    planar, _ = nx.check_planarity(graph)
    embedding = array(nx.planar_layout(graph)) if planar else None
    start = dict(enumerate(embedding)) if embedding is not None else None
    even = array(nx.kamada_kawai_layout(graph, pos=start))
    if crossings(even, pairs) == 0:
        return even
    if embedding is not None:  # as far towards the even drawing as planarity allows, then evened out
        blend = _blend(embedding, even, pairs)
        return _relax(blend, pairs) if n <= MAX_RELAXED else blend
    default = array(nx.kamada_kawai_layout(graph))
    return default if crossings(default, pairs) < crossings(even, pairs) else even
