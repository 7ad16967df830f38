"""How links reach the ground (mechscrew.davies.ground_reach): bridges, pendant parts, held bodies."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import mechscrew
import urdf_ext
from mechscrew.davies.ground_reach import GroundReach, bridges
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

Z = (0.0, 0.0, 1.0)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(2, 9).flatmap(lambda n: st.tuples(st.just(n), st.lists(
    st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), min_size=1, max_size=14))))
def test_bridges_are_networkx_bridges(graph: tuple[int, list[tuple[int, int]]]) -> None:
    """Tarjan's low-link on a multigraph: a bridge is an edge on no cycle; two parallel edges
    are a cycle. networkx's bridges (on the simple graph, parallel pairs removed) agree."""
    n, pairs = graph
    pairs = [(a, b) for a, b in pairs if a != b]
    edges = np.array(pairs, dtype=int).reshape(-1, 2)
    around: list[list[int]] = [[] for _ in range(n)]
    for e, (a, b) in enumerate(pairs):
        around[a].append(e)
        around[b].append(e)
    got = {tuple(sorted(pairs[e])) for e in np.flatnonzero(bridges(n, edges, around))}
    simple = nx.Graph()
    simple.add_nodes_from(range(n))
    counts: dict[tuple[int, int], int] = {}
    for a, b in pairs:
        key = (min(a, b), max(a, b))
        counts[key] = counts.get(key, 0) + 1
    simple.add_edges_from(key for key, count in counts.items())
    expected = {tuple(sorted(e)) for e in nx.bridges(simple) if counts[tuple(sorted(e))] == 1}
    assert got == expected


def test_reaching_the_ground_avoids_the_group(tmp_path: Path) -> None:
    """A chain ground – a – b – c – ground (a loop) with d hanging from b: b's neighbours a and c
    reach the ground around b; d does not (it hangs from b); the hanging part of {b} is {d}."""
    spec = MechanismSpec("ring", ("ground", "a", "b", "c", "d"), (
        JointSpec("R1", "revolute", "ground", "a", (0.0, 0.0, 0.0), Z),
        JointSpec("R2", "revolute", "a", "b", (1.0, 0.0, 0.0), Z),
        JointSpec("R3", "revolute", "b", "c", (2.0, 0.5, 0.0), Z),
        JointSpec("R4", "revolute", "c", "ground", (3.0, 0.0, 0.0), Z),
        JointSpec("R5", "revolute", "b", "d", (1.5, 1.0, 0.0), Z),
    ))
    path = tmp_path / f"{spec.name}.urdf"
    path.write_text(to_urdfplus(spec))
    model = urdf_ext.load(path)
    graph = mechscrew.coupling_graph(model)
    index = {name: k for k, name in enumerate(graph.node_names)}
    edge = {name: k for k, name in enumerate(graph.edge_names)}
    reach = GroundReach(graph, np.ones(len(graph.edge_names), dtype=bool))
    b = {index["b"]}
    assert reach.held_bodies(b, [(edge["R2"], index["a"]), (edge["R3"], index["c"])]) == 2
    assert reach.held_bodies(b, [(edge["R5"], index["d"])]) == 0
    assert reach.pendant(b) == {index["d"]}
    # b's way round to the ground is through a and c
    assert reach.held_bodies({index["a"], index["c"]}, [(edge["R2"], index["b"])]) == 0
