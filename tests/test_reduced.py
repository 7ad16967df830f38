"""The reduced network: the rank of M_N less the loop joints' own freedoms, block by block."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew import Pipeline, kinematics
from mechscrew.davies.graph import coupling_graph
from mechscrew.davies.network import motion_stack
from mechscrew.davies.rank import rank, rank_matrices
from mechscrew.davies.reduced import ReducedNetwork
from mechscrew.utils import DEFAULT
from urdf_ext.writer import to_urdfplus

from .conftest import MODELS
from .test_network import _scaled

sys.path.insert(0, str(MODELS))
from _generate import four_bar_chain, four_bar_chain_chords  # noqa: E402  (the one generator of the chain)


@pytest.mark.parametrize("name", ["four_bar", "delta", "gough_stewart_6ups", "tsai_3upu", "bennett", "watt_six_bar"])
def test_reduced_network_has_the_rank_of_m_n(name: str) -> None:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    graph = coupling_graph(model)
    rng = np.random.default_rng(1)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(5)])  # ranks, not closure
    js, twists = _scaled(model, qs)
    couplings = kinematics.coupling_matrix(model)
    local = []
    for loop in model.loops:
        scaled = np.array(loop.local_freedoms)
        scaled[3:] /= js.length
        local.append(scaled)
    n_tree = int(np.sum(js.freedom_edge < graph.n_tree))
    reduced = ReducedNetwork(graph, js.freedom_edge, couplings, local, n_tree)
    ranks = rank_matrices(reduced.blocks(twists, js.predecessor_frames, js.length), len(qs), DEFAULT, reduced.scale)
    whole = motion_stack(graph, twists, js.freedom_edge, couplings)
    for k in range(len(qs)):
        assert ranks.rank[k] + reduced.loop_rank == rank(whole[k]).rank


def test_copies_of_one_block_are_ranked_together(tmp_path: Path) -> None:
    # A chain of four four-bars, each on the crank of the previous: four blocks of one loop
    # each, alike, assembled and ranked as one class. Each planar four-bar has net freedom 1
    # (F = 4 freedoms, 3 tree and 1 loop joint), so rank M_N = 3 per loop: 1 for the loop
    # joint's own column and 2 for its reduced block, whatever the (planar) pose.
    path = tmp_path / "chain4.urdf"
    path.write_text(to_urdfplus(four_bar_chain(4), chords=four_bar_chain_chords(4)))
    model = urdf_ext.load(path)
    pipeline = Pipeline(model)
    reduced = pipeline.reduced
    assert reduced is not None and len(reduced.decomposition.blocks) == 4
    assert [c.blocks.size for c in reduced._classes] == [4]
    rng = np.random.default_rng(2)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(5)])
    js = kinematics.screws(model, qs)
    twists = pipeline.scaled(js)
    ranks = reduced.ranks(twists, js.predecessor_frames, pipeline.length, pipeline.centre, DEFAULT)
    assert np.array_equal(ranks.blocks, np.full((5, 4), 2))
    assert reduced.loop_ranks == (1, 1, 1, 1)
    # Each block, ranked alone, is what the class gives.
    blocks = reduced.blocks(twists, js.predecessor_frames, pipeline.length, pipeline.centre)
    assert [b.shape for b in blocks] == [(5, 5, 3)] * 4
    assert all(rank(blocks[b][k]).rank == 2 for b in range(4) for k in range(5))


@pytest.mark.parametrize(("name", "alone"), [("gough_stewart_6sps", True), ("delta", True), ("shaft_3r", False),
                                             ("watt_six_bar", False)])
def test_stack_independence_is_read_off_the_blocks_plans(name: str, alone: bool) -> None:
    """A platform's legs (each at most as many constrained rows as private columns) leave nothing else in
    the shared rest, so a pose's ranks never depend on the poses beside it; a block whose rest also holds
    loops without private columns or taller legs (three coaxial shafts, the Watt six-bar) is not so."""
    pipeline = Pipeline(urdf_ext.load(MODELS / f"{name}.urdf"))
    assert pipeline.reduced is not None
    assert pipeline.reduced.stack_independent is alone


def test_legs_of_full_row_rank_keep_the_svds_values() -> None:
    # The 6-SPS's legs take their singular values from their Gram matrices where well conditioned:
    # the same values as the SVD's to 1e-13 relative (the margins printed change in the last bits only).
    from mechscrew.davies.reduced import GRAM_EXACT, _values
    rng = np.random.default_rng(2)
    a = rng.normal(size=(400, 5, 3, 4))
    a[:7, 0, 2] = a[:7, 0, 1] * 1e-3 + a[:7, 0, 2] * 1e-4  # badly conditioned: through the SVD
    sigma = _values(a, a @ np.swapaxes(a, -1, -2))
    exact = np.linalg.svd(a, compute_uv=False)
    assert np.all(np.abs(sigma - exact) <= 1e-13 * exact)
    assert np.array_equal(sigma[:7, 0], exact[:7, 0]) and np.all(exact[:7, 0, -1] < GRAM_EXACT * exact[:7, 0, 0])


@pytest.mark.parametrize("r", [1, 2, 3, 4])
def test_certificate_determinants_are_lu_s(r: int) -> None:
    from mechscrew.davies.reduced import _det
    a = np.random.default_rng(r).normal(size=(50, 2, r, r + 1))
    gram = a @ np.swapaxes(a, -1, -2)
    gram[0, 0] = np.outer(gram[0, 0, 0], gram[0, 0, 0])  # rank one: a determinant near zero, both ways
    exact = np.linalg.det(gram)
    assert np.all(np.abs(_det(gram) - exact) <= 1e-12 * np.abs(gram).max(axis=(2, 3)) ** r)
