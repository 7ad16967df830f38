"""Remake the README's screenshots: ``mechscrew view`` pages shot by headless Chromium.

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
SHOTS = {"cassie": ["cassie"], "delta": ["models/delta.urdf"], "four_bar": ["models/four_bar.urdf"]}


def main() -> int:
    if browser.chromium() is None:
        print("no Chromium: apt-get install chromium", file=sys.stderr)
        return 2
    mechscrew = str(Path(sys.executable).with_name("mechscrew"))
    with tempfile.TemporaryDirectory() as scratch:
        for name, args in SHOTS.items():
            page = Path(scratch) / f"{name}.html"
            subprocess.run([mechscrew, "view", *args, "-o", str(page)], check=True, cwd=HERE.parent)
            browser.screenshot(page, HERE / f"{name}.png")
            print(HERE / f"{name}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
