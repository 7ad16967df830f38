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
