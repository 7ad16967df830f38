"""Remake the README's screenshots: ``mechscrew view`` pages shot by headless Chromium
(``cassie_page.png``, the README's opening, in a taller window than the others).

    python docs/screenshots.py

Needs the ``view`` extra and Chromium (``apt-get install chromium``).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from mechscrew.view import browser

HERE = Path(__file__).resolve().parent
#: Picture name → the ``mechscrew view`` arguments and the window (width, height) [px].
SHOTS = {"cassie": (["cassie"], (1400, 900)), "cassie_page": (["cassie"], (1400, 1250)),
         "delta": (["models/delta.urdf"], (1400, 900)), "four_bar": (["models/four_bar.urdf"], (1400, 900))}


def main() -> int:
    if browser.chromium() is None:
        print("no Chromium: apt-get install chromium", file=sys.stderr)
        return 2
    mechscrew = str(Path(sys.executable).with_name("mechscrew"))
    with tempfile.TemporaryDirectory() as scratch:
        for name, (args, (width, height)) in SHOTS.items():
            page = Path(scratch) / f"{name}.html"
            subprocess.run([mechscrew, "view", *args, "-o", str(page)], check=True, cwd=HERE.parent)
            browser.screenshot(page, HERE / f"{name}.png", width, height)
            print(HERE / f"{name}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
