"""Headless Chromium on a page: its DOM after the scripts ran, or a screenshot.

For the page's tests, the README's screenshots and the page benchmark. Chromium comes
from the machine's packages (``apt-get install chromium``); WebGL runs on SwiftShader,
so no GPU is needed.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

__all__ = ["FLAGS", "chromium", "dump_dom", "page_attributes", "screenshot"]

#: Command-line flags of a headless, offline, GPU-less run that lets the page's scripts finish.
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
         "--hide-scrollbars", "--no-first-run", "--disable-extensions", "--virtual-time-budget=6000")


def chromium() -> str | None:
    """The Chromium executable on the ``PATH``, or ``None``."""
    return next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p), None)


def _run(url: str, *extra: str, timeout: float = 120.0) -> str:
    executable = chromium()
    if executable is None:
        raise FileNotFoundError("no Chromium on this machine (apt-get install chromium)")
    done = subprocess.run([executable, *FLAGS, *extra, url], capture_output=True, text=True, timeout=timeout,
                          check=False)
    if done.returncode != 0:
        raise RuntimeError(f"chromium exited with {done.returncode}: {done.stderr[-500:]}")
    return done.stdout


def dump_dom(page: Path, fragment: str = "") -> str:
    """The page's DOM once its scripts ran (``fragment``: a ``#...`` appended to its URL)."""
    return _run(page.resolve().as_uri() + fragment, "--dump-dom")


def page_attributes(page: Path, fragment: str = "") -> dict[str, str]:
    """The attributes of the page's ``<main id="mechscrew">`` once its scripts ran."""
    match = re.search(r'<main id="mechscrew" ([^>]*)>', dump_dom(page, fragment))
    if match is None:
        raise ValueError(f"{page}: no <main id=\"mechscrew\"> element")
    return dict(re.findall(r'([\w-]+)="([^"]*)"', match.group(1)))


def screenshot(page: Path, target: Path, width: int = 1400, height: int = 900) -> None:
    """A PNG of the page as a ``width`` × ``height`` window shows it."""
    _run(page.resolve().as_uri(), f"--screenshot={target}", f"--window-size={width},{height}")
