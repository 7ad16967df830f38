"""Coupling graph of a mechanism: circuit and cutset matrices.

Nodes are bodies (the ground first), edges are joints: tree joints first, in the
spanning tree's order, then loop joints (chords). Edges are oriented from parent
(predecessor) to child (successor), the direction in which their twists are measured.
The incidence matrix follows networkx's ``incidence_matrix(oriented=True)``: −1 at an
edge's tail, +1 at its head.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np

from urdf_ext import ClosedLoopModel

__all__ = ["CouplingGraph", "coupling_graph"]


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class CouplingGraph:
    """The coupling graph with its fundamental circuit and cutset matrices.

    Attributes:
        nodes: Body indices, ground first (n nodes).
        node_names: Body names, same order.
        edges: (E, 2) node positions (tail, head) of each edge.
        edge_names: Joint names, tree edges first then chords.
        n_tree: Number of tree edges (k = n − 1).
        incidence: (n, E) oriented incidence matrix.
        circuit: B, (l, E): row c is the fundamental circuit of chord c, oriented along it.
        cutset: Q, (k, E): row i is the fundamental cutset of tree edge i, oriented along it.
    """

    nodes: tuple[int, ...]
    node_names: tuple[str, ...]
    edges: np.ndarray
    edge_names: tuple[str, ...]
    n_tree: int
    incidence: np.ndarray
    circuit: np.ndarray
    cutset: np.ndarray

    @property
    def n_loops(self) -> int:
        """Number of independent loops l = E − n + 1."""
        return int(self.circuit.shape[0])

    def tree_path(self, node: int) -> list[int]:
        """Tree edges (positions) from the ground to node position ``node``, ground side first."""
        parent_edge = {int(self.edges[e, 1]): e for e in range(self.n_tree)}
        path: list[int] = []
        while node != 0:
            edge = parent_edge[node]
            path.append(edge)
            node = int(self.edges[edge, 0])
        return path[::-1]

    def to_networkx(self) -> nx.MultiDiGraph:
        """The graph as a networkx MultiDiGraph, edges keyed by joint name."""
        graph = nx.MultiDiGraph()
        graph.add_nodes_from(range(len(self.nodes)))
        for e, (tail, head) in enumerate(self.edges):
            graph.add_edge(int(tail), int(head), key=self.edge_names[e], position=e)
        return graph


def coupling_graph(model: ClosedLoopModel) -> CouplingGraph:
    """Build the coupling graph of a closed-loop model.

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
    graph = nx.MultiDiGraph()
    graph.add_nodes_from(range(n))
    for e, (tail, head) in enumerate(ends):
        graph.add_edge(tail, head, key=e)
    incidence = nx.incidence_matrix(
        graph, nodelist=list(range(n)), edgelist=[(t, h, e) for e, (t, h) in enumerate(ends)],
        oriented=True,
    ).toarray()
    # Fundamental circuits: chord (tail → head) then the tree path head → tail.
    parent_edge = {head: e for e, (_, head) in enumerate(ends[:k])}
    def path_to_root(node: int) -> list[tuple[int, int]]:
        steps = []
        while node != 0:
            e = parent_edge[node]
            steps.append((e, node))
            node = ends[e][0]
        return steps

    circuit = np.zeros((n_edges - k, n_edges))
    for c in range(n_edges - k):
        chord = k + c
        tail, head = ends[chord]
        circuit[c, chord] = 1.0
        # Going from head up to the root traverses tree edges against their orientation;
        # from the root down to tail, along it. Common ancestors cancel.
        up = path_to_root(head)
        down = path_to_root(tail)
        for e, _ in up:
            circuit[c, e] -= 1.0
        for e, _ in down:
            circuit[c, e] += 1.0
    cutset = np.zeros((k, n_edges))
    cutset[:, :k] = np.eye(k)
    cutset[:, k:] = -circuit[:, :k].T
    names = tuple(model.joint_names)
    return CouplingGraph(
        nodes=tuple(b.index for b in model.bodies),
        node_names=tuple(b.name for b in model.bodies),
        edges=_readonly(edges),
        edge_names=names,
        n_tree=k,
        incidence=_readonly(incidence),
        circuit=_readonly(circuit),
        cutset=_readonly(cutset),
    )
