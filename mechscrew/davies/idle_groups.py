"""Which groups of links are tried for idle freedoms: rules (b) and (c) of the definition.

An idle group G (see :mod:`mechscrew.davies.idle`) never holds the ground (b), and it is jointed to
at least two distinct links outside it, each of which reaches the ground without passing
through G (c). Links welded together (by a fixed loop joint) are one outside link. A joint
that constrains nothing (a free joint: λ freedoms) joins no outside link to G, but it
carries a floating base to the world: a robot in the air is held, for this rule, through
its free joint.

**Pendant parts move with the group.** A joint that is a *bridge* (on no loop) and has G on
its ground side leads to a part that hangs from G alone: an end effector, a robot's upper
body on its pelvis, the rest of an open tree. With every link outside G still, that part
either moves with G or is held still by counter-turning its own joint, which rule (c)
excludes (the part reaches the ground only through G). So the part is taken into G and its
joint is not on G's boundary. In a tree every joint is a bridge: every group's boundary is
then its one joint towards the ground, and an open tree has no idle freedom.

**Candidates.** Every link but the ground; every pair and every triple of links jointed to
each other on a loop (a leg of two links braced by a third joint); every chain of links in
series (each jointed on loops to two others), alone and with the links at its ends, and every
link with the parts of the chains on its sides up to a ball (a leg of many links braced
anywhere); every group that two joints on exactly the same loops cut off
from the ground (a rod between two balls, a segment of a loop between two of its joints).
Each is completed with its pendant parts; groups with the same boundary are one group. Their
number is linear in the links for bounded joint degrees (:data:`MAX_TRIPLE_DEGREE`,
:data:`REACH`, :data:`MAX_FAR_PAIRS` bound the rest).

**Reaching the ground** is decided on the graph's two-edge-connected components (the
pieces left when the bridges are removed), arranged as a tree rooted at the ground's: a
link outside G across a bridge towards the ground reaches it; a link across a joint on a
loop reaches it when it is connected, inside its component and avoiding G, to the point
where the component hangs from the rest (the ground itself in the ground's component).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew.davies.graph import CouplingGraph
from mechscrew.utils import components, ground_node

__all__ = ["MAX_FAR_PAIRS", "MAX_PREFIXES", "MAX_TRIPLE_DEGREE", "REACH", "Candidate", "GroundReach",
           "candidate_groups"]

#: Two one-freedom joints that bound a segment of a loop are tried up to this many tree joints apart.
REACH = 8
#: Pairs of multi-freedom joints farther apart than :data:`REACH` tried per set of joints on the same loops.
MAX_FAR_PAIRS = 4096
#: Triples of links centred on a link are tried when it is jointed on loops to at most this many links.
MAX_TRIPLE_DEGREE = 12
#: Parts of a chain of links in series tried from each of its ends (up to a ball inside it).
MAX_PREFIXES = 4


@dataclass(frozen=True)
class Candidate:
    """A group of links to try, with the joints on its boundary.

    Attributes:
        nodes: Node positions of the group's own links, pendant parts included, sorted.
        edges: Edge positions of its boundary joints (pendant joints removed), sorted.
        signs: +1 where the group holds the joint's successor (head), −1 its predecessor.
        outside: (edge, link) of each boundary joint that joins the group to a link outside it
            (a free joint joins none): at least two distinct bodies. Whether those links reach
            the ground avoiding the group is :meth:`GroundReach.held_bodies`' to say.
    """

    nodes: tuple[int, ...]
    edges: tuple[int, ...]
    signs: tuple[float, ...]
    outside: tuple[tuple[int, int], ...]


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
        self.bridge = _bridges(n, self.edges, self.around)
        #: The links jointed to each link on a loop (across joints that are no bridges).
        self.ring: list[list[int]] = [[self._other(e, v) for e in self.around[v] if not self.bridge[e]]
                                      for v in range(n)]
        # Two-edge-connected components, and the tree they form, rooted at the ground's.
        self.component = np.full(n, -1, dtype=int)
        count = 0
        for start in range(n):
            if self.component[start] >= 0:
                continue
            self.component[start] = count
            stack = [start]
            while stack:
                v = stack.pop()
                for e in self.around[v]:
                    if self.bridge[e]:
                        continue
                    w = self._other(e, v)
                    if self.component[w] < 0:
                        self.component[w] = count
                        stack.append(w)
            count += 1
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


def _bridges(n: int, edges: np.ndarray, around: Sequence[Sequence[int]]) -> np.ndarray:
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


def _tree_runs(graph: CouplingGraph, ground: int) -> tuple[list[int], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The spanning tree in pre-order: (order, first, last, depth, parent); the links below any
    link are ``order[first[v]:last[v]]``."""
    n_nodes = len(graph.nodes)
    children: list[list[int]] = [[] for _ in range(n_nodes)]
    parent = np.full(n_nodes, -1, dtype=int)
    for e in range(graph.n_tree):
        children[int(graph.edges[e, 0])].append(int(graph.edges[e, 1]))
        parent[int(graph.edges[e, 1])] = int(graph.edges[e, 0])
    order: list[int] = []
    first = np.zeros(n_nodes, dtype=int)
    last = np.zeros(n_nodes, dtype=int)
    depth = np.zeros(n_nodes, dtype=int)
    stack: list[tuple[int, bool]] = [(ground, False)]
    while stack:
        node, done = stack.pop()
        if done:
            last[node] = len(order)
            continue
        first[node] = len(order)
        order.append(node)
        stack.append((node, True))
        for child in reversed(children[node]):
            depth[child] = depth[node] + 1
            stack.append((child, False))
    return order, first, last, depth, parent


def _loop_segments(graph: CouplingGraph, ground: int, reach: int, joint_freedoms: np.ndarray) -> list[set[int]]:
    """Groups that two joints on exactly the same loops (equal circuit columns up to sign) cut
    off from the ground: the links between two tree joints, the tree below a tree joint closed by
    a chord, or two subtrees side by side joined by the loops' chords.

    Two joints are taken up to ``reach`` tree joints apart when either has one freedom (coaxial
    revolutes far apart are rare, and every pair would be quadratic), at any distance when both
    have more (a rod of many links between two balls), up to :data:`MAX_FAR_PAIRS` a class.
    """
    order, first, last, depth, parent = _tree_runs(graph, ground)

    def below(top: int, node: int) -> bool:
        return bool(first[top] <= first[node] < last[top])

    def distance(x: int, y: int) -> int | None:
        if abs(int(depth[x]) - int(depth[y])) > reach:
            return None
        steps = 0
        while x != y:
            if depth[x] >= depth[y]:
                x = int(parent[x])
            else:
                y = int(parent[y])
            steps += 1
            if steps > reach:
                return None
        return steps

    def run(v: int) -> list[int]:
        return order[first[v]:last[v]]

    support = np.abs(graph.circuit) > 0
    classes: dict[tuple[int, ...], list[int]] = {}
    for e in range(len(graph.edge_names)):
        if int(graph.edges[e, 0]) == int(graph.edges[e, 1]):
            continue
        key = tuple(np.flatnonzero(support[:, e]).tolist())
        if key:
            classes.setdefault(key, []).append(e)
    out: list[set[int]] = []
    for members in classes.values():
        trees = [e for e in members if e < graph.n_tree]
        chords = [e for e in members if e >= graph.n_tree]
        far = 0
        for i, a in enumerate(trees):
            x = int(graph.edges[a, 1])
            for b in trees[i + 1:]:
                y = int(graph.edges[b, 1])
                if distance(x, y) is None:
                    if joint_freedoms[a] < 2 or joint_freedoms[b] < 2 or far >= MAX_FAR_PAIRS:
                        continue
                    far += 1
                if below(x, y):
                    out.append(set(order[first[x]:first[y]] + order[last[y]:last[x]]))
                elif below(y, x):
                    out.append(set(order[first[y]:first[x]] + order[last[x]:last[y]]))
                else:
                    out.append(set(run(x)) | set(run(y)))
            for c in chords:  # the tree below the joint, closed by the loops' chord
                tail, head = int(graph.edges[c, 0]), int(graph.edges[c, 1])
                inside = head if below(x, head) else tail
                if distance(x, inside) is None:
                    if joint_freedoms[a] < 2 or joint_freedoms[c] < 2 or far >= MAX_FAR_PAIRS:
                        continue
                    far += 1
                out.append(set(run(x)))
                break
    return out


def _series_chains(nodes: int, ground: int, on_loop: list[list[tuple[int, int]]]) -> list[list[int]]:
    """Maximal chains of links jointed on loops to exactly two others (a leg's links in series),
    each in order along the chain (a closed ring of them in any order)."""
    series = [v != ground and len(on_loop[v]) == 2 for v in range(nodes)]
    seen = [False] * nodes
    out = []
    for start in range(nodes):
        if not series[start] or seen[start]:
            continue
        chain, stack = [], [start]
        seen[start] = True
        while stack:
            v = stack.pop()
            chain.append(v)
            for w, _ in on_loop[v]:
                if series[w] and not seen[w]:
                    seen[w] = True
                    stack.append(w)
        members = set(chain)
        ends = [v for v in chain if any(w not in members for w, _ in on_loop[v])]
        if ends:  # walk it from one end
            path, previous = [ends[0]], -1
            while len(path) < len(chain):
                step = next(w for w, _ in on_loop[path[-1]] if w in members and w != previous and w not in path)
                previous = path[-1]
                path.append(step)
            chain = path
        out.append(chain)
    return out


def _prefixes(path: list[int], on_loop: list[list[tuple[int, int]]], freedoms: np.ndarray) -> list[set[int]]:
    """The parts of a chain from its first link up to a joint of two or more freedoms (a ball
    inside a leg), and the whole chain: where a group that takes part of the chain may end."""
    out = []
    for k in range(1, len(path)):
        joint = next((e for w, e in on_loop[path[k - 1]] if w == path[k]), -1)
        if joint >= 0 and freedoms[joint] >= 2:
            out.append(set(path[:k]))
    out.append(set(path))
    return out[-MAX_PREFIXES:]


def candidate_groups(graph: CouplingGraph, joint_freedoms: np.ndarray, order: int,
                     reach: int = REACH) -> tuple[list[Candidate], GroundReach]:
    """The groups to try for idle freedoms: each jointed to two or more distinct bodies (whether
    they reach the ground avoiding it is decided later, :meth:`GroundReach.held_bodies`, only for
    the groups whose joints share a motion).

    Args:
        graph: Coupling graph.
        joint_freedoms: (E,) freedoms of each edge.
        order: λ (an edge with λ freedoms constrains nothing and joins no outside link).
        reach: Tree joints apart up to which two one-freedom joints bound a loop segment.
    """
    ground = ground_node()
    n = len(graph.nodes)
    edges = np.asarray(graph.edges, dtype=int)
    loops_to_self = edges[:, 0] == edges[:, 1]
    freedoms = np.asarray(joint_freedoms)
    # A free joint constrains nothing: the link across it is never one the group is jointed to.
    # It still carries a floating base to the world (a robot in the air is held by its pelvis).
    connects = ~loops_to_self & (freedoms < order)
    reach_ = GroundReach(graph, ~loops_to_self, ~loops_to_self & (freedoms == 0))
    seeds: list[set[int]] = [{v} for v in range(n) if v != ground]
    # Pairs and triples of links jointed on a loop (within one two-edge-connected component), and
    # chains of links in series with the links at their ends.
    on_loop: list[list[tuple[int, int]]] = [[] for _ in range(n)]  # (link, joint) across joints on loops
    for e in np.flatnonzero(~loops_to_self & ~reach_.bridge).tolist():
        tail, head = int(edges[e, 0]), int(edges[e, 1])
        on_loop[tail].append((head, e))
        on_loop[head].append((tail, e))
        if ground not in (tail, head):
            seeds.append({tail, head})
    for v, near in enumerate(on_loop):
        distinct = sorted({w for w, _ in near} - {ground})
        if v == ground or len(distinct) > MAX_TRIPLE_DEGREE:
            continue  # a hub jointed to many links: its triples are bounded
        for i, a in enumerate(distinct):
            for b in distinct[i + 1:]:
                seeds.append({v, a, b})
    # Chains in series: each alone and with the links at its ends; and each link not in series with
    # the parts of the chains on its sides up to a ball (a leg of many links braced anywhere).
    beside: dict[int, list[list[set[int]]]] = {}
    for path in _series_chains(n, ground, on_loop):
        chain = set(path)
        ends = sorted({w for v in path for w, _ in on_loop[v] if w not in chain} - {ground})
        seeds.append(chain)
        seeds.extend(chain | {w} for w in ends)
        seeds.append(chain | set(ends))
        for end, walk in ((path[0], path), (path[-1], path[::-1])):
            parts = _prefixes(walk, on_loop, freedoms)
            for w in {w for w, _ in on_loop[end] if w not in chain} - {ground}:
                beside.setdefault(w, []).append(parts)
    for v, sides in beside.items():
        if len(sides) > MAX_TRIPLE_DEGREE:
            continue
        for i, parts in enumerate(sides):
            seeds.extend({v} | part for part in parts)
            for others in sides[i + 1:]:
                seeds.extend({v} | part | other for part in parts for other in others)
    seeds.extend(_loop_segments(graph, ground, reach, freedoms))
    around = reach_.around  # every joint but one from a link to itself, by link
    out: dict[tuple[int, ...], Candidate] = {}
    for seed in seeds:
        if ground in seed or not reach_.reaches(next(iter(seed))):
            continue  # (a seed is connected: its links reach the ground or none does)
        boundary: list[int] = []
        signs: list[float] = []
        outside: list[tuple[int, int]] = []
        if len(seed) > 32:  # a big segment: its boundary from the edge list at once
            inside = np.zeros(n, dtype=bool)
            inside[list(seed)] = True
            touching = np.flatnonzero((inside[edges[:, 0]] != inside[edges[:, 1]]) & ~loops_to_self).tolist()
        else:
            touching = sorted({e for v in seed for e in around[v]})
        for e in touching:
            tail, head = int(edges[e, 0]), int(edges[e, 1])
            if tail in seed and head in seed:
                continue
            inside_head = head in seed
            if reach_.bridge[e] and int(reach_.near[e]) == (head if inside_head else tail):
                continue  # a pendant part: it moves with the group
            other = tail if inside_head else head
            boundary.append(e)
            signs.append(1.0 if inside_head else -1.0)
            if connects[e] and not (reach_.bridge[e] and int(reach_.near[e]) != other):
                outside.append((e, other))
        if len({reach_.body[v] for _, v in outside}) < 2:
            continue  # held by one body at most (links welded together are one): an output
        key = tuple(boundary)
        if key not in out:
            group = seed | reach_.pendant(seed)
            out[key] = Candidate(tuple(sorted(group)), key, tuple(signs), tuple(outside))
    return list(out.values()), reach_
