"""Motion and action networks: shapes, the identity C_N(motion) = C_N(action)."""

from __future__ import annotations

import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.davies.graph import coupling_graph
from mechscrew.davies.network import action, motion, motion_stack
from mechscrew.davies.rank import rank

from .conftest import MODELS

MODEL_FILES = sorted(MODELS.glob("*.urdf"))


def _scaled(model: urdf_ext.ClosedLoopModel, q: np.ndarray) -> tuple[kinematics.JointScrews, np.ndarray]:
    js = kinematics.screws(model, q)
    twists = np.array(js.twists)
    twists[:, 3:] /= js.length
    return js, twists


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.stem for p in MODEL_FILES])
def test_motion_action_identity(path) -> None:
    model = urdf_ext.load(path)
    graph = coupling_graph(model)
    js, twists = _scaled(model, model.q_ref)
    couplings = kinematics.coupling_matrix(model)
    mn = motion(graph, twists[0], js.freedom_edge, couplings)
    an = action(graph, twists[0], js.freedom_edge, couplings)
    c_n_motion = 6 * graph.n_loops + couplings.shape[0] - rank(mn.M_N).rank
    c_n_action = an.A_N.shape[1] - rank(an.A_N).rank
    assert c_n_motion == c_n_action
    assert mn.M_N.shape == (6 * graph.n_loops + couplings.shape[0], twists.shape[2])
    assert an.A_N.shape[0] == 6 * graph.n_tree


def test_stacked_motion_network_is_the_single_one() -> None:
    model = urdf_ext.load(MODELS / "bennett.urdf")
    graph = coupling_graph(model)
    js, twists = _scaled(model, np.stack([model.q_ref, model.q_ref]))
    couplings = kinematics.coupling_matrix(model)
    stack = motion_stack(graph, twists, js.freedom_edge, couplings)
    single = motion(graph, twists[0], js.freedom_edge, couplings).M_N
    assert np.array_equal(stack[1], single)
