"""Coupling graph: circuit and cutset matrices."""

from __future__ import annotations

import numpy as np
import pytest

import urdf_ext
from mechscrew.davies.graph import coupling_graph

from .conftest import MODELS

MODEL_FILES = sorted(MODELS.glob("*.urdf"))


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.stem for p in MODEL_FILES])
def test_circuit_cutset_orthogonal_and_incidence(path) -> None:
    graph = coupling_graph(urdf_ext.load(path))
    assert np.allclose(graph.circuit @ graph.cutset.T, 0.0)
    # Fundamental cutsets are the reduced incidence matrix normalised by its tree block.
    reduced = graph.incidence[1:]
    tree_block = reduced[:, : graph.n_tree]
    assert np.allclose(np.linalg.solve(tree_block, reduced), graph.cutset)
    assert graph.n_loops == len(graph.edge_names) - len(graph.nodes) + 1


def test_four_bar_circuit_by_hand() -> None:
    graph = coupling_graph(urdf_ext.load(MODELS / "four_bar.urdf"))
    # One loop through all four joints; the chord's row has 1 at the chord itself.
    assert graph.n_loops == 1
    chord = graph.n_tree
    assert graph.circuit[0, chord] == 1.0
    assert np.count_nonzero(graph.circuit[0]) == 4


def test_contracted_keeps_one_block(tmp_path) -> None:
    """Two four-bars on one ground with the second's joints contracted: the first four-bar's graph."""
    from mechscrew.davies.graph import contracted

    from .test_suggest import _four_bars

    graph = coupling_graph(urdf_ext.load(_four_bars(tmp_path / "bars.urdf", 2)))
    kept = np.array(sorted(i for i, name in enumerate(graph.edge_names) if name.endswith("0")))
    sub = contracted(graph, kept)
    assert sorted(sub.edge_names) == ["A0", "B0", "D0", "O0"] and len(sub.nodes) == 4 and sub.n_tree == 3
    assert np.array_equal(sub.circuit, graph.circuit[[0]][:, kept])
    assert sub.node_names[0] == graph.node_names[0]
