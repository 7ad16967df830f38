"""Block structure of M_N: blocks ranked apart give the whole matrix's rank and null space."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdf_ext
from mechscrew import Pipeline, kinematics
from mechscrew.davies.decompose import decompose
from mechscrew.davies.network import motion
from mechscrew.davies.rank import rank, rank_blocks
from mechscrew.utils import DEFAULT

from .conftest import MODELS


def _corpus_and_models(urdfplus: Path | None) -> list[Path]:
    files = sorted(MODELS.glob("*.urdf"))
    if urdfplus is not None and urdfplus.is_dir():
        files += sorted(urdfplus.glob("**/*.urdf"))
    return files


def test_decomposed_and_whole_ranks_agree(urdfplus_dir: Path) -> None:
    rng = np.random.default_rng(3)
    for path in _corpus_and_models(urdfplus_dir):
        model = urdf_ext.load(path)
        pipeline = Pipeline(model)
        q = kinematics.perturb(model, model.q_ref, rng, 0.3)  # any pose: ranks, not closure
        twists = pipeline.scaled(kinematics.screws(model, q))[0]
        m_n = motion(pipeline.graph, twists, pipeline.freedom_edge, pipeline.couplings).M_N
        blocks = decompose(pipeline.graph, pipeline.freedom_edge, pipeline.couplings, 6)
        whole = rank(m_n)
        parts, null, _ = rank_blocks(m_n, blocks, DEFAULT)
        assert parts.rank == whole.rank, path.name
        assert null.shape[1] == m_n.shape[1] - whole.rank
        assert np.linalg.norm(m_n @ null) < 1e-8 * max(1.0, np.linalg.norm(m_n)), path.name


def test_chain_of_four_bars_decomposes_into_one_block_per_loop(urdfplus_dir: Path) -> None:
    model = urdf_ext.load(urdfplus_dir / "four_bar_chains" / "four_bar_branch_1_10.urdf")
    pipeline = Pipeline(model)
    blocks = decompose(pipeline.graph, pipeline.freedom_edge, pipeline.couplings, 6)
    assert len(blocks.blocks) == 10 and blocks.largest == 4
