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

**Reaching the ground** is :class:`~mechscrew.davies.ground_reach.GroundReach`'s to decide.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.davies.graph import CouplingGraph
from mechscrew.davies.ground_reach import GroundReach
from mechscrew.utils import ground_node

__all__ = ["MAX_FAR_PAIRS", "MAX_PREFIXES", "MAX_TRIPLE_DEGREE", "REACH", "Candidate", "candidate_groups"]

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
