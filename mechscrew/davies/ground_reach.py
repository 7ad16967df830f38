"""How each link reaches the ground: the coupling graph's bridges and two-edge-connected components.

Rule (c) of an idle group G (:mod:`mechscrew.davies.idle_groups`) asks whether the links outside G
reach the ground without passing through G. It is decided on the graph's two-edge-connected
components (the pieces left when the bridges are removed), arranged as a tree rooted at the
ground's: a link outside G across a bridge towards the ground reaches it; a link across a joint
on a loop reaches it when it is connected, inside its component and avoiding G, to the point
where the component hangs from the rest (the ground itself in the ground's component).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

import numpy as np

from mechscrew.davies.graph import CouplingGraph
from mechscrew.utils import components, ground_node

__all__ = ["GroundReach", "bridges"]


class GroundReach:
    """The bridges of the coupling graph and how each link reaches the ground.

    Args:
        graph: Coupling graph.
        connects: (E,) whether each edge connects its links (False for an edge from a link
            to itself).
        welds: (E,) edges with no freedom (a fixed loop joint): the links they join are one
            body (:attr:`body`).
    """

    def __init__(self, graph: CouplingGraph, connects: np.ndarray, welds: np.ndarray | None = None) -> None:
        n = len(graph.nodes)
        self.edges = np.asarray(graph.edges, dtype=int)
        self.connects = np.asarray(connects, dtype=bool)
        self.around: list[list[int]] = [[] for _ in range(n)]
        for e in np.flatnonzero(self.connects).tolist():
            tail, head = self.edges[e]
            self.around[int(tail)].append(e)
            self.around[int(head)].append(e)
        self.bridge = bridges(n, self.edges, self.around)
        #: The links jointed to each link on a loop (across joints that are no bridges).
        self.ring: list[list[int]] = [[self._other(e, v) for e in self.around[v] if not self.bridge[e]]
                                      for v in range(n)]
        # Two-edge-connected components (numbered in the order of their smallest link), and the
        # tree they form, rooted at the ground's.
        loop = self.connects & ~self.bridge
        roots, self.component = np.unique(components(n, self.edges[loop, 0], self.edges[loop, 1]),
                                          return_inverse=True)
        count = roots.size
        ground = ground_node()
        #: The link of each component where it hangs from its parent component (the ground for its own);
        #: -1 for components that do not reach the ground at all.
        self.anchor = np.full(count, -1, dtype=int)
        #: For each bridge, its end on the ground's side (-1 when neither side reaches the ground).
        self.near = np.full(len(self.edges), -1, dtype=int)
        self.anchor[self.component[ground]] = ground
        queue = deque([ground])
        seen = np.zeros(count, dtype=bool)
        seen[self.component[ground]] = True
        members: list[list[int]] = [[] for _ in range(count)]
        for v in range(n):
            members[int(self.component[v])].append(v)
        while queue:
            v = queue.popleft()
            for u in members[int(self.component[v])]:
                for e in self.around[u]:
                    if not self.bridge[e]:
                        continue
                    w = self._other(e, u)
                    c = int(self.component[w])
                    if seen[c]:
                        continue
                    seen[c] = True
                    self.anchor[c] = w
                    self.near[e] = u
                    queue.append(w)
        self.members = members
        #: One representative link of each set of links welded together.
        weld = np.flatnonzero(np.zeros(len(self.edges), dtype=bool) if welds is None else welds)
        self.body = components(n, self.edges[weld, 0], self.edges[weld, 1]).tolist()

    def _other(self, e: int, v: int) -> int:
        tail, head = int(self.edges[e, 0]), int(self.edges[e, 1])
        return head if tail == v else tail

    def reaches(self, node: int) -> bool:
        """Whether a link is connected to the ground at all."""
        return bool(self.anchor[self.component[node]] >= 0)

    def pendant(self, group: set[int]) -> set[int]:
        """The links of the parts hanging from ``group`` alone (across bridges away from the ground)."""
        out: set[int] = set()
        stack = [e for v in group for e in self.around[v] if self.bridge[e] and int(self.near[e]) == v
                 and self._other(e, v) not in group]
        while stack:
            e = stack.pop()
            tail, head = int(self.edges[e, 0]), int(self.edges[e, 1])
            far = head if int(self.near[e]) == tail else tail
            if far in out or far in group:
                continue
            todo = [far]
            out.add(far)
            while todo:
                v = todo.pop()
                for f in self.around[v]:
                    w = self._other(f, v)
                    if w in out or w in group:
                        continue
                    out.add(w)
                    todo.append(w)
        return out

    def held_bodies(self, group: set[int], outside: Sequence[tuple[int, int]]) -> int:
        """How many distinct bodies among the outside links (edge, link) reach the ground avoiding
        the group: across a bridge, the link on the ground's side; across a joint on a loop, a
        link connected inside its component, avoiding the group, to where the component hangs
        from the rest (one search a component)."""
        reached: dict[int, set[int]] = {}
        bodies = set()
        for edge, link in outside:
            if self.bridge[edge]:
                if int(self.near[edge]) == link:
                    bodies.add(self.body[link])
                continue
            c = int(self.component[link])
            if c not in reached:
                reached[c] = self._reached(c, group)
            if link in reached[c]:
                bodies.add(self.body[link])
        return len(bodies)

    def _reached(self, c: int, group: set[int]) -> set[int]:
        """Links of component ``c`` connected to its anchor inside it, avoiding ``group``."""
        target = int(self.anchor[c])
        if target < 0 or target in group:
            return set()
        seen = {target}
        stack = [target]
        while stack:  # inside the component only: leaving it leads away from the ground
            v = stack.pop()
            for w in self.ring[v]:
                if w in seen or w in group:
                    continue
                seen.add(w)
                stack.append(w)
        return seen


def bridges(n: int, edges: np.ndarray, around: Sequence[Sequence[int]]) -> np.ndarray:
    """(E,) whether each edge is a bridge (Tarjan's low-link, iterative; parallel edges are no bridges)."""
    bridge = np.zeros(len(edges), dtype=bool)
    order = np.full(n, -1, dtype=int)
    low = np.zeros(n, dtype=int)
    counter = 0
    for root in range(n):
        if order[root] >= 0:
            continue
        order[root] = low[root] = counter
        counter += 1
        stack: list[tuple[int, int, int]] = [(root, -1, 0)]  # (node, edge from parent, next position)
        while stack:
            v, via, i = stack[-1]
            if i < len(around[v]):
                stack[-1] = (v, via, i + 1)
                e = around[v][i]
                if e == via:
                    continue
                tail, head = int(edges[e, 0]), int(edges[e, 1])
                w = head if tail == v else tail
                if order[w] < 0:
                    order[w] = low[w] = counter
                    counter += 1
                    stack.append((w, e, 0))
                else:
                    low[v] = min(low[v], order[w])
                continue
            stack.pop()
            if stack:
                parent = stack[-1][0]
                low[parent] = min(low[parent], low[v])
                if low[v] > order[parent]:
                    bridge[via] = True
    return bridge
