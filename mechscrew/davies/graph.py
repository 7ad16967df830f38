"""Coupling graph of a mechanism: circuit and cutset matrices.

Nodes are bodies (the ground first), edges are joints: tree joints first, in the
spanning tree's order, then loop joints (chords). Edges are oriented from parent
(predecessor) to child (successor), the direction in which their twists are measured.
The incidence matrix follows networkx's ``incidence_matrix(oriented=True)``: −1 at an
edge's tail, +1 at its head.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from mechscrew.utils import components, readonly
from urdf_ext import ClosedLoopModel

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["CouplingGraph", "contracted", "coupling_graph"]



@dataclass(frozen=True)
class CouplingGraph:
    """The coupling graph with its fundamental circuit and cutset matrices.

    Attributes:
        nodes: Body indices, ground first (n nodes).
        node_names: Body names, same order.
        edges: (E, 2) node positions (tail, head) of each edge.
        edge_names: Joint names, tree edges first then chords.
        n_tree: Number of tree edges (k = n − 1).
        incidence: (n, E) oriented incidence matrix (made on first use).
        circuit: B, (l, E): row c is the fundamental circuit of chord c, oriented along it.
        cutset: Q, (k, E): row i is the fundamental cutset of tree edge i, oriented along it
            (made on first use: the analysis reads it block by block, :meth:`cut_weights`).
    """

    nodes: tuple[int, ...]
    node_names: tuple[str, ...]
    edges: np.ndarray
    edge_names: tuple[str, ...]
    n_tree: int
    circuit: np.ndarray
    _parent_edge: np.ndarray = field(init=False, repr=False, compare=False)
    _depth: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        parent_edge, depth = _tree_maps(self.edges, self.n_tree, len(self.nodes))
        object.__setattr__(self, "_parent_edge", parent_edge)
        object.__setattr__(self, "_depth", depth)

    @cached_property
    def cutset(self) -> np.ndarray:
        """Q, (k, E): the identity on tree edges, minus the circuits' transpose on chords."""
        return readonly(self.cut_weights(np.arange(self.n_tree), np.arange(self.edges.shape[0])))

    def cut_weights(self, tree_edges: np.ndarray, edges: np.ndarray) -> np.ndarray:
        """Rows ``tree_edges`` and columns ``edges`` of the cutset matrix Q, without forming Q."""
        tree_edges, edges = np.asarray(tree_edges, dtype=int), np.asarray(edges, dtype=int)
        out = np.zeros((tree_edges.size, edges.size))
        is_tree = edges < self.n_tree
        out[:, is_tree] = (tree_edges[:, None] == edges[is_tree][None, :]).astype(float)
        chords = edges[~is_tree] - self.n_tree
        out[:, ~is_tree] = -self.circuit[np.ix_(chords, tree_edges)].T
        return out

    @cached_property
    def incidence(self) -> np.ndarray:
        """(n, E) oriented incidence matrix, networkx's ``incidence_matrix(oriented=True)``:
        −1 at an edge's tail, +1 at its head."""
        incidence = np.zeros((len(self.nodes), self.edges.shape[0]))
        columns = np.arange(self.edges.shape[0])
        incidence[self.edges[:, 0], columns] -= 1.0
        incidence[self.edges[:, 1], columns] += 1.0
        return readonly(incidence)

    @property
    def n_loops(self) -> int:
        """Number of independent loops l = E − n + 1."""
        return int(self.circuit.shape[0])

    def tree_path(self, node: int) -> list[int]:
        """Tree edges (positions) from the ground to node position ``node``, ground side first.

        O(depth of ``node``): the parent edge of every node is found once, with the graph.
        """
        path: list[int] = []
        parent_edge, edges = self._parent_edge, self.edges
        while node != 0:
            edge = int(parent_edge[node])
            path.append(edge)
            node = int(edges[edge, 0])
        return path[::-1]

    def tree_depth(self) -> int:
        """Number of tree edges on the longest path from the ground."""
        return int(self._depth.max()) if self._depth.size else 0

    def to_networkx(self) -> nx.MultiDiGraph:
        """The graph as a networkx MultiDiGraph, edges keyed by joint name."""
        import networkx as nx  # imported lazily: only this conversion needs it

        graph = nx.MultiDiGraph()
        graph.add_nodes_from(range(len(self.nodes)))
        for e, (tail, head) in enumerate(self.edges):
            graph.add_edge(int(tail), int(head), key=self.edge_names[e], position=e)
        return graph


def _tree_maps(edges: np.ndarray, k: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Parent edge (−1 at the ground) and depth of every node, from the k tree edges.

    Raises:
        ValueError: The tree edges do not form a spanning tree rooted at node 0.
    """
    parent_edge = np.full(n, -1, dtype=int)
    heads = edges[:k, 1] if k else np.zeros(0, dtype=int)
    if k and (np.any(heads == 0) or np.unique(heads).size != k):
        raise ValueError("tree edges give a node two parents, or the ground a parent: not a spanning tree")
    parent_edge[heads] = np.arange(k)
    tails = edges[:k, 0] if k else np.zeros(0, dtype=int)
    depth = np.full(n, -1, dtype=int)
    depth[0] = 0
    # Depths by rounds from the ground: each round settles the children of settled nodes.
    # A node never settled is not reached from the ground.
    children: dict[int, list[int]] = {}
    for e in range(k):
        children.setdefault(int(tails[e]), []).append(int(heads[e]))
    frontier = [0]
    while frontier:
        following = []
        for node in frontier:
            for child in children.get(node, ()):
                depth[child] = depth[node] + 1
                following.append(child)
        frontier = following
    if np.any(depth < 0):
        raise ValueError("tree edges do not reach every body from the ground: not a spanning tree")
    return parent_edge, depth


def coupling_graph(model: ClosedLoopModel) -> CouplingGraph:
    """Build the coupling graph of a closed-loop model.

    Costs O(E) plus, for the circuits, the total length of the fundamental circuits (each
    chord's tree path is walked up to the common ancestor of its ends only), besides
    filling the dense (l, E) and (k, E) matrices.

    Raises:
        ValueError: The tree part is not a spanning tree of the bodies (a bug in the reader).
    """
    position = {body.index: i for i, body in enumerate(model.bodies)}
    ends = [(position[tj.parent], position[tj.child]) for tj in model.tree_joints]
    ends += [(position[lp.predecessor_body], position[lp.successor_body]) for lp in model.loops]
    edges = np.array(ends, dtype=int).reshape(-1, 2)
    n, n_edges, k = len(model.bodies), len(ends), len(model.tree_joints)
    if k != n - 1:
        raise ValueError(f"{k} tree edges for {n} bodies: not a spanning tree")
    parent_edge, depth = _tree_maps(edges, k, n)
    # Fundamental circuits: chord (tail → head) then the tree path head → tail. Going from
    # head up to the common ancestor traverses tree edges against their orientation (−1);
    # from the ancestor down to tail, along it (+1). Edges above the ancestor cancel and are
    # never visited.
    circuit = np.zeros((n_edges - k, n_edges))
    for c in range(n_edges - k):
        chord = k + c
        tail, head = int(edges[chord, 0]), int(edges[chord, 1])
        circuit[c, chord] = 1.0
        up, down = head, tail
        while up != down:
            if depth[up] >= depth[down]:
                e = int(parent_edge[up])
                circuit[c, e] -= 1.0
                up = int(edges[e, 0])
            else:
                e = int(parent_edge[down])
                circuit[c, e] += 1.0
                down = int(edges[e, 0])
    names = tuple(model.joint_names)
    return CouplingGraph(
        nodes=tuple(b.index for b in model.bodies),
        node_names=tuple(b.name for b in model.bodies),
        edges=readonly(edges, int),
        edge_names=names,
        n_tree=k,
        circuit=readonly(circuit),
    )


def contracted(graph: CouplingGraph, kept: np.ndarray) -> CouplingGraph:
    """The graph with every edge not in ``kept`` contracted: the links those edges join become one
    node (the ground's node stays node 0), and the kept edges, in their order, join the nodes.

    Used to count one independent block of ``M_N`` with every other joint held (welded): the
    kept edges are the block's and the freedoms in no loop. Every chord kept must have its
    whole fundamental circuit kept (the circuits are the original's, restricted).

    Args:
        graph: The coupling graph.
        kept: Sorted edge indices kept (tree edges before chords, as in ``graph``).

    Raises:
        ValueError: The kept tree edges are not a spanning tree of the contracted nodes, or a
            kept chord's circuit leaves the kept edges.
    """
    kept = np.asarray(kept, dtype=int)
    n = len(graph.nodes)
    held = np.ones(graph.edges.shape[0], dtype=bool)
    held[kept] = False
    # The smaller node leads each merged set: the ground (0) always does.
    label = components(n, graph.edges[held, 0], graph.edges[held, 1])
    roots = sorted(set(label.tolist()))
    position = {r: i for i, r in enumerate(roots)}
    edges = np.array([[position[int(label[graph.edges[e, 0]])], position[int(label[graph.edges[e, 1]])]]
                      for e in kept.tolist()], dtype=int).reshape(-1, 2)
    n_tree = int(np.sum(kept < graph.n_tree))
    chords = kept[n_tree:] - graph.n_tree
    circuit = graph.circuit[chords] if chords.size else np.zeros((0, graph.edges.shape[0]))
    if np.any(circuit[:, held] != 0):
        raise ValueError("a kept chord's circuit leaves the kept edges")
    return CouplingGraph(
        nodes=tuple(graph.nodes[r] for r in roots), node_names=tuple(graph.node_names[r] for r in roots),
        edges=readonly(edges, int), edge_names=tuple(graph.edge_names[e] for e in kept.tolist()), n_tree=n_tree,
        circuit=readonly(circuit[:, kept]),
    )
