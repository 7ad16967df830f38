"""Where the coupling graph's links go: a drawing without crossings wherever the graph is planar.

The graph's straight-line drawing is the one of a few candidates with the fewest edge
crossings, tried in turn until one has none:

1. Kamada–Kawai (networkx) started from a planar embedding (:func:`networkx.planar_layout`),
   when the graph is planar: a cycle comes out a convex polygon, a chain of four-bars a row
   of quadrilaterals;
2. Kamada–Kawai from its default (circular) start;
3. the planar embedding itself (straight lines, never a crossing, but less even).

Above :data:`MAX_KAMADA_KAWAI` links, a spring layout alone (the others take too long).
Positions are in layout units (about one per edge); the drawing scales them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["MAX_KAMADA_KAWAI", "crossings", "positions"]

#: Most links laid out by Kamada–Kawai; a spring layout above.
MAX_KAMADA_KAWAI = 300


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
    denominator = r[i, 0] * r[j, 1] - r[i, 1] * r[j, 0]
    gap = p[j] - p[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (gap[:, 0] * r[j, 1] - gap[:, 1] * r[j, 0]) / denominator
        u = (gap[:, 0] * r[i, 1] - gap[:, 1] * r[i, 0]) / denominator
    eps = 1e-9
    cross = (np.abs(denominator) > 1e-12) & (t > eps) & (t < 1 - eps) & (u > eps) & (u < 1 - eps) & ~shared
    return int(np.count_nonzero(cross))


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
    candidates = []
    if embedding is not None:
        candidates.append(lambda: array(nx.kamada_kawai_layout(graph, pos=dict(enumerate(embedding)))))
    candidates.append(lambda: array(nx.kamada_kawai_layout(graph)))
    if embedding is not None:
        candidates.append(lambda: embedding)
    best, fewest = np.zeros((n, 2)), -1
    for make in candidates:
        xy = make()
        count = crossings(xy, pairs)
        if fewest < 0 or count < fewest:
            best, fewest = xy, count
        if count == 0:
            break
    return best
