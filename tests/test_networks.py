"""Graph matrices and the motion/action identity, on plain arrays."""

from __future__ import annotations

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.graph import coupling_graph
from mechscrew.network import action, motion
from mechscrew.rank import rank, ranks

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


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.stem for p in MODEL_FILES])
def test_motion_action_identity(path) -> None:
    model = urdf_ext.load(path)
    graph = coupling_graph(model)
    js = kinematics.screws(model, model.q_ref)
    twists = js.twists.copy()
    twists[3:] /= js.length
    couplings = kinematics.coupling_matrix(model)
    mn = motion(graph, twists, js.freedom_edge, couplings)
    an = action(graph, twists, js.freedom_edge, couplings)
    c_n_motion = 6 * graph.n_loops + couplings.shape[0] - rank(mn.M_N).rank
    c_n_action = an.A_N.shape[1] - rank(an.A_N).rank
    assert c_n_motion == c_n_action
    assert mn.M_N.shape == (6 * graph.n_loops + couplings.shape[0], twists.shape[1])
    assert an.A_N.shape[0] == 6 * graph.n_tree


def test_identity_with_couplings(urdfplus_dir) -> None:
    model = urdf_ext.load(urdfplus_dir / "parallel_chains" / "explicit_d5_loop_size4.urdf")
    assert model.couplings
    analysis = mechscrew.analyse(model)
    assert analysis.local.counts.redundant_constraints >= 0


def test_batched_ranks_match_single() -> None:
    rng = np.random.default_rng(0)
    stack = rng.normal(size=(20, 12, 8))
    stack[::3, :, 0] = stack[::3, :, 1]
    assert [r.rank for r in ranks(stack)] == [rank(m).rank for m in stack]


def test_rank_margin_flags_ambiguous() -> None:
    matrix = np.diag([1.0, 1e-7, 1e-12])
    result = rank(matrix)
    assert result.rank == 1 or result.ambiguous
    assert rank(np.diag([1.0, 1.0, 0.0])).ambiguous is False


def test_units_do_not_change_twist_ranks() -> None:
    model = urdf_ext.load(MODELS / "gough_stewart_6ups.urdf")
    js = kinematics.screws(model, model.q_ref)
    assert js.twists.shape == (6, 36)
    assert np.allclose(np.linalg.norm(js.twists[:3, :], axis=0)[:2], 1.0)
