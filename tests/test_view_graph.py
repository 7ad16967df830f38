"""The coupling graph drawing: nodes, edges, loop joints, blocks and idle groups."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew.davies.graph import coupling_graph
from mechscrew.io.registry import load
from mechscrew.view.graph import draw_graph
from mechscrew.view.labels import overlapping, text_width
from mechscrew.view.layout import crossings, positions
from urdf_ext.writer import to_urdfplus

from ._builders import _generate, block_on_table
from .conftest import MODELS, URDFPLUS


def _drawing(model: urdf_ext.ClosedLoopModel):  # noqa: ANN202
    return draw_graph(model, mechscrew.analyse(model).local)


def _letters(svg: str) -> list[str]:
    """The joint-type letters drawn after the joints' names."""
    return re.findall(r'<tspan class="kind"> \(([A-Z]+)\)</tspan>', svg)


def _segments(svg: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each drawn edge's end points, read from its path."""
    ends = re.findall(r'<path d="M([-\d.]+),([-\d.]+) Q[-\d.]+,[-\d.]+ ([-\d.]+),([-\d.]+)"/>', svg)
    return [(np.array([float(a), float(b)]), np.array([float(c), float(d)])) for a, b, c, d in ends]


def _crossing(p: tuple[np.ndarray, np.ndarray], q: tuple[np.ndarray, np.ndarray]) -> bool:
    """Whether two segments cross at a point inside both (sharing an end is no crossing)."""
    def side(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    if any(np.allclose(a, b) for a in p for b in q):
        return False
    return (side(*p, q[0]) * side(*p, q[1]) < 0) and (side(*q, p[0]) * side(*q, p[1]) < 0)


@pytest.mark.parametrize("name", ["four_bar", "parallelogram", "watt_six_bar", "delta"])
def test_planar_graphs_are_drawn_without_a_crossing(name: str) -> None:
    """Each of these graphs is planar: no two drawn edges cross (read from the SVG's paths)."""
    drawing = _drawing(urdf_ext.load(MODELS / f"{name}.urdf"))
    segments = _segments(drawing.svg)
    assert len(segments) == drawing.edges
    crossed = [(i, j) for i in range(len(segments)) for j in range(i) if _crossing(segments[i], segments[j])]
    assert crossed == []


def test_crossings_are_counted() -> None:
    """A four-cycle drawn as a square has none; drawn as a bow-tie, one (its two diagonals)."""
    cycle = [(0, 1), (1, 2), (2, 3), (3, 0)]
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert crossings(square, cycle) == 0
    assert crossings(square[[0, 2, 1, 3]], cycle) == 1
    assert positions(4, cycle).shape == (4, 2) and crossings(positions(4, cycle), cycle) == 0


def test_cassies_labels_are_whole_and_apart() -> None:
    """Cassie (36 links, 41 joints, long names): every name written in full, no two label boxes
    overlapping, and each label's box as wide as its text."""
    model = load("cassie")
    drawing = _drawing(model)
    graph = coupling_graph(model)
    assert len(drawing.labels) == len(graph.node_names) + len(graph.edge_names)
    assert overlapping(drawing.labels) == 0
    texts = ["".join(re.findall(r"<tspan[^>]*>([^<]*)</tspan>", t))
             for t in re.findall(r'<text class="node-label"[^>]*>(.*?)</text>', drawing.svg)]
    assert texts == list(graph.node_names)
    names = re.findall(r'<text class="edge-label" data-joint="([^"]*)"[^>]*>([^<]*)<tspan', drawing.svg)
    assert [b for _, b in names] == [a for a, _ in names] == list(graph.edge_names)
    for box, name in zip(drawing.labels[len(graph.node_names):], graph.edge_names, strict=True):
        assert box.width == pytest.approx(text_width(f"{name} (R)", 10.0), rel=0.2)


def test_four_bar() -> None:
    """4 links (the ground a square), 3 tree joints and 1 dashed loop joint, one block, labelled R."""
    drawing = _drawing(urdf_ext.load(MODELS / "four_bar.urdf"))
    assert (drawing.nodes, drawing.edges, drawing.blocks) == (4, 4, 1)
    assert drawing.svg.count('class="edge loop"') == 1 and drawing.svg.count("<rect") == 1
    assert _letters(drawing.svg) == ["R"] * 4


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
        letters[chains] = sorted(_letters(drawing.svg))
    assert letters[True] == letters[False] == ["E", "R"]
