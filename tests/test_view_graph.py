"""The coupling graph drawing: nodes, edges, loop joints, blocks and idle groups."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.view.graph import draw_graph
from urdf_ext.writer import to_urdfplus

from ._builders import _generate, block_on_table
from .conftest import MODELS, URDFPLUS


def _drawing(model: urdf_ext.ClosedLoopModel):  # noqa: ANN202
    return draw_graph(model, mechscrew.analyse(model).local)


def test_four_bar() -> None:
    """4 links (the ground a square), 3 tree joints and 1 dashed loop joint, one block, labelled R."""
    drawing = _drawing(urdf_ext.load(MODELS / "four_bar.urdf"))
    assert (drawing.nodes, drawing.edges, drawing.blocks) == (4, 4, 1)
    assert drawing.svg.count('class="edge loop"') == 1 and drawing.svg.count("<rect") == 1
    assert re.findall(r"<text[^>]*>R</text>", drawing.svg).__len__() == 4


def test_delta_idle_groups_are_outlined() -> None:
    drawing = _drawing(urdf_ext.load(MODELS / "delta.urdf"))
    assert drawing.svg.count('class="idle"') == 6
    assert drawing.svg.count('class="edge loop"') == 5


@pytest.mark.slow
def test_forty_loop_chain_is_drawn_block_by_block(tmp_path: Path) -> None:
    """40 four-bars, each on the crank of the previous: 40 shaded blocks, every joint drawn,
    and the whole page (viewer bundle included) far under 20 MB."""
    path = tmp_path / "chain.urdf"
    path.write_text(to_urdfplus(_generate.four_bar_chain(40), chords=_generate.four_bar_chain_chords(40)))
    model = urdf_ext.load(path)
    drawing = _drawing(model)
    assert (drawing.nodes, drawing.edges, drawing.blocks) == (121, 160, 40)
    if importlib.util.find_spec("meshcat") is not None:
        from mechscrew.view.html import page

        assert len(page(mechscrew.analyse(model), model).html.encode()) < 20e6


def test_branching_corpus_chain() -> None:
    """The corpus's branched four-bar chain (10 loops on one trunk): one block per four-bar."""
    path = URDFPLUS / "four_bar_chains" / "four_bar_branch_1_10.urdf"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    model = urdf_ext.load(path)
    drawing = _drawing(model)
    assert drawing.edges == len(model.tree_joints) + len(model.loops)
    assert drawing.blocks == len(model.loops) == 10


def test_a_folded_planar_chain_is_drawn_as_one_planar_pair(tmp_path: Path) -> None:
    """A block on the ground by a planar pair written as slides P–P and a continuous turn R
    through massless links, and a pin R along the normal: two nodes (the chain's massless
    links are joint internals) and two edges, labelled E and R, as with URDF's planar joint."""
    spec = block_on_table((0.0, 0.6, 0.8))
    letters = {}
    for chains in (False, True):
        path = tmp_path / f"e_{chains}.urdf"
        path.write_text(to_urdfplus(spec, planar_chains=chains, continuous=chains))
        drawing = _drawing(urdf_ext.load(path))
        assert (drawing.nodes, drawing.edges) == (2, 2)
        letters[chains] = sorted(re.findall(r"<text[^>]*>([A-Z])</text>", drawing.svg))
    assert letters[True] == letters[False] == ["E", "R"]
