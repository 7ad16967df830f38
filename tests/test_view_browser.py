"""The page in a real browser: headless Chromium (from the machine's Debian packages).

Chromium loads each page from a file, offline; the scripts must run without an error,
the counts the page exposes must equal the report's, and the 3D view must show the
wrenches and spin axes (their colours are found in the canvas).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from mechscrew.cli.main import main
from mechscrew.view import browser

from .conftest import MODELS

pytest.importorskip("meshcat", reason="the page needs the view extra (meshcat)")
if browser.chromium() is None and os.environ.get("MECHSCREW_REQUIRE_BROWSER"):
    pytest.fail("MECHSCREW_REQUIRE_BROWSER is set but no Chromium is installed", pytrace=False)
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(browser.chromium() is None, reason="no Chromium here (apt-get install chromium)")]


def _canvas(page: Path, tmp_path: Path) -> np.ndarray:
    from matplotlib import image

    shot = tmp_path / f"{page.stem}.png"
    browser.screenshot(page, shot, 1280, 900)
    pixels = np.asarray(image.imread(shot))[..., :3]
    height, width = pixels.shape[:2]
    return pixels[int(0.14 * height):int(0.62 * height), int(0.36 * width):int(0.98 * width)]


def _page(tmp_path: Path, *args: str) -> Path:
    out = tmp_path / "page.html"
    assert main(["view", *args, "-o", str(out)]) == 0
    return out


def _json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:  # type: ignore[type-arg]
    capsys.readouterr()
    assert main([*args, "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize(("args", "colour"), [
    ((str(MODELS / "four_bar.urdf"),), "red"),  # its out-of-plane force line
    ((str(MODELS / "delta.urdf"),), "green"),  # its rods' idle spin axes
    (("cassie",), "red"),
])
def test_page_in_chromium(args: tuple[str, ...], colour: str, tmp_path: Path,
                          capsys: pytest.CaptureFixture[str]) -> None:
    page = _page(tmp_path, *args)
    root = browser.page_attributes(page)
    assert root["data-ready"] == "1" and root["data-errors"] == ""
    report = _json(capsys, "check", *args)
    assert int(root["data-redundancies"]) == len(report["redundancies"])
    assert int(root["data-idle-axes"]) == report["idle"] == len(report["idle_freedoms"])
    assert int(root["data-nodes"]) == report["links"]
    canvas = _canvas(page, tmp_path)
    assert len(np.unique((canvas * 255).astype(int).reshape(-1, 3), axis=0)) > 1
    r, g, b = canvas[..., 0], canvas[..., 1], canvas[..., 2]
    found = (r > 0.6) & (g < 0.45) & (b < 0.45) if colour == "red" else (g > 0.45) & (r < 0.35) & (b < 0.35)
    assert int(found.sum()) > 20, f"no {colour} drawn in the 3D view"


def test_sweep_of_the_parallelogram(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The parallelogram driven half a turn: every closed sample selectable, the transition
    (its instantaneous constraint singularity) marked, and a sample's pose shown on request."""
    model = str(MODELS / "parallelogram.urdf")
    page = _page(tmp_path, model, "--drive", "O=0:3.14:40")
    swept = _json(capsys, "sweep", model, "--drive", "O=0:3.14:40")
    closed = sum(1 for sample in swept["samples"] if sample["closed"])
    root = browser.page_attributes(page)
    assert root["data-errors"] == "" and root["data-shown"] == "analysed"
    assert int(root["data-samples"]) == closed == 40
    assert int(root["data-transitions"]) == len(swept["transitions"]) >= 1
    shown = browser.page_attributes(page, "#sample=7")
    assert shown["data-shown"] == "7" and shown["data-errors"] == ""


def _graph_geometry(dom: str) -> tuple[dict[str, list[np.ndarray]], dict[str, tuple[float, ...]]]:
    """From the DOM after layout: each edge's drawn polyline (``data-points``), by joint, and each
    label's box (``data-box``: x, y, width, height from the browser's getBBox), by its text."""
    import re

    edges = {name: np.array([float(v) for v in points.split()]).reshape(-1, 2)
             for name, points in re.findall(r'<g class="edge[^"]*" data-joint="([^"]*)"[^>]*data-points="([^"]*)"',
                                            dom)}
    boxes = {}
    for tag in re.findall(r"<text [^>]*>.*?</text>", dom):
        text = re.sub(r"<[^>]+>", "", tag)
        box = re.search(r'data-box="([^"]*)"', tag)
        assert box is not None, tag
        boxes[text] = tuple(float(v) for v in box.group(1).split())
    return edges, boxes


def _polylines_cross(a: np.ndarray, b: np.ndarray) -> bool:
    def side(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> float:
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))
    for p, q in zip(a[:-1], a[1:], strict=True):
        for r, s in zip(b[:-1], b[1:], strict=True):
            if side(p, q, r) * side(p, q, s) < 0 and side(r, s, p) * side(r, s, q) < 0:
                return True
    return False


def test_four_bar_graph_in_chromium(tmp_path: Path) -> None:
    """The four-bar's coupling graph as Chromium lays it out: no two edges cross (edges that share a
    link meet only there), every joint's name is drawn, and no two labels overlap."""
    import urdf_ext

    page = _page(tmp_path, str(MODELS / "four_bar.urdf"))
    dom = browser.dump_dom(page, "#geometry")
    edges, boxes = _graph_geometry(dom)
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    assert sorted(edges) == sorted(model.joint_names)
    ends = {name: {tuple(line[0].round(0)), tuple(line[-1].round(0))} for name, line in edges.items()}
    names = sorted(edges)
    for i, a in enumerate(names):
        for b in names[:i]:
            if ends[a] & ends[b]:  # adjacent: they meet at their shared link
                continue
            assert not _polylines_cross(edges[a], edges[b]), (a, b)
    for joint in model.joint_names:
        labels = [text for text in boxes if text.split(" (")[0] == joint]
        assert len(labels) == 1 and boxes[labels[0]][2] > 0, joint
    drawn = list(boxes.values())
    for i, (x, y, w, h) in enumerate(drawn):
        for (u, v, s, t) in drawn[:i]:
            assert x + w <= u or u + s <= x or y + h <= v or v + t <= y, "two labels overlap"


def test_a_click_on_a_joint_selects_its_self_stress(tmp_path: Path) -> None:
    """``#joint=B`` (what a click on joint B in 3D does) selects the self-stress B relieves, as the list does."""
    import mechscrew
    import urdf_ext

    page = _page(tmp_path, str(MODELS / "four_bar.urdf"))
    stresses = mechscrew.analyse(urdf_ext.load(MODELS / "four_bar.urdf")).local.redundancies
    relieved = [k for k, stress in enumerate(stresses, start=1) if stress.joint == "B"]
    root = browser.page_attributes(page, "#joint=B")
    assert root["data-errors"] == "" and root["data-selected"] == str(relieved[0])
    assert browser.page_attributes(page)["data-selected"] == ""


def test_cassies_graph_labels_in_chromium(tmp_path: Path) -> None:
    """Cassie's 77 labels as Chromium draws them: each link's and joint's whole name, no two boxes overlapping."""
    from mechscrew.davies.graph import coupling_graph
    from mechscrew.io.registry import load

    graph = coupling_graph(load("cassie"))
    _, boxes = _graph_geometry(browser.dump_dom(_page(tmp_path, "cassie"), "#geometry"))
    assert len(boxes) == len(graph.node_names) + len(graph.edge_names)  # no two labels alike
    assert {text.split(" (")[0] for text in boxes} == {*graph.node_names, *graph.edge_names}
    drawn = list(boxes.values())
    for i, (x, y, w, h) in enumerate(drawn):
        for (u, v, s, t) in drawn[:i]:
            assert x + w <= u or u + s <= x or y + h <= v or v + t <= y, "two labels overlap"
