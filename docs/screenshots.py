"""Remake the README's screenshots: ``mechscrew view`` pages shot by headless Chromium.

    python docs/screenshots.py

Needs the ``view`` extra and Chromium (``apt-get install chromium``).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SHOTS = {"cassie": ["cassie"], "delta": ["models/delta.urdf"], "four_bar": ["models/four_bar.urdf"]}
_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
          "--hide-scrollbars", "--no-first-run", "--virtual-time-budget=6000", "--window-size=1400,900"]


def main() -> int:
    chromium = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p), None)
    if chromium is None:
        print("no Chromium: apt-get install chromium", file=sys.stderr)
        return 2
    mechscrew = str(Path(sys.executable).with_name("mechscrew"))
    with tempfile.TemporaryDirectory() as scratch:
        for name, args in SHOTS.items():
            page = Path(scratch) / f"{name}.html"
            subprocess.run([mechscrew, "view", *args, "-o", str(page)], check=True, cwd=HERE.parent)
            subprocess.run([chromium, *_FLAGS, f"--screenshot={HERE / (name + '.png')}", page.as_uri()], check=True,
                           capture_output=True, timeout=120)
            print(HERE / f"{name}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
