"""The page in a real browser: headless Chromium (from the machine's Debian packages).

Chromium loads each page from a file, offline; the scripts must run without an error,
the counts the page exposes must equal the report's, and the 3D view must show the
wrenches and spin axes (their colours are found in the canvas).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from mechscrew.cli import main

from .conftest import MODELS

pytest.importorskip("meshcat", reason="the page needs the view extra (meshcat)")
CHROMIUM = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p), None)
if CHROMIUM is None and os.environ.get("MECHSCREW_REQUIRE_BROWSER"):
    pytest.fail("MECHSCREW_REQUIRE_BROWSER is set but no Chromium is installed", pytrace=False)
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on this machine (apt-get install chromium)")
_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
          "--hide-scrollbars", "--no-first-run", "--disable-extensions", "--virtual-time-budget=5000"]


def _browser(page: Path, *extra: str) -> str:
    assert CHROMIUM is not None
    done = subprocess.run([CHROMIUM, *_FLAGS, *extra, page.as_uri()], capture_output=True, text=True, timeout=120,
                          check=False, cwd=page.parent)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def _loaded(page: Path) -> dict[str, str]:
    dom = _browser(page, "--dump-dom")
    match = re.search(r'<main id="mechscrew" ([^>]*)>', dom)
    assert match is not None, dom[:500]
    return dict(re.findall(r'([\w-]+)="([^"]*)"', match.group(1)))


def _canvas(page: Path, tmp_path: Path) -> np.ndarray:
    from matplotlib import image

    shot = tmp_path / f"{page.stem}.png"
    _browser(page, f"--screenshot={shot}", "--window-size=1280,900")
    pixels = np.asarray(image.imread(shot))[..., :3]
    height, width = pixels.shape[:2]
    return pixels[int(0.14 * height):int(0.62 * height), int(0.36 * width):int(0.98 * width)]


def _page(tmp_path: Path, *args: str) -> Path:
    out = tmp_path / "page.html"
    assert main(["view", *args, "-o", str(out)]) == 0
    return out


def _report(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, int]:
    import json

    capsys.readouterr()
    assert main(["check", *args, "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize(("args", "colour"), [
    ((str(MODELS / "four_bar.urdf"),), "red"),  # its out-of-plane force line
    ((str(MODELS / "delta.urdf"),), "green"),  # its rods' idle spin axes
    (("cassie",), "red"),
])
def test_page_in_chromium(args: tuple[str, ...], colour: str, tmp_path: Path,
                          capsys: pytest.CaptureFixture[str]) -> None:
    page = _page(tmp_path, *args)
    root = _loaded(page)
    assert root["data-ready"] == "1" and root["data-errors"] == ""
    report = _report(capsys, *args)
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
    import json

    model = str(MODELS / "parallelogram.urdf")
    page = _page(tmp_path, model, "--drive", "O=0:3.14:40")
    capsys.readouterr()
    assert main(["sweep", model, "--drive", "O=0:3.14:40", "--format", "json"]) == 0
    swept = json.loads(capsys.readouterr().out)
    closed = sum(1 for sample in swept["samples"] if sample["closed"])
    root = _loaded(page)
    assert root["data-errors"] == "" and root["data-shown"] == "analysed"
    assert int(root["data-samples"]) == closed == 40
    assert int(root["data-transitions"]) == len(swept["transitions"]) >= 1
    shown = _browser_at(page, "#sample=7")
    assert shown["data-shown"] == "7" and shown["data-errors"] == ""


def _browser_at(page: Path, fragment: str) -> dict[str, str]:
    assert CHROMIUM is not None
    done = subprocess.run([CHROMIUM, *_FLAGS, "--dump-dom", page.as_uri() + fragment], capture_output=True, text=True,
                          timeout=120, check=False, cwd=page.parent)
    match = re.search(r'<main id="mechscrew" ([^>]*)>', done.stdout)
    assert match is not None, done.stderr[-2000:]
    return dict(re.findall(r'([\w-]+)="([^"]*)"', match.group(1)))
