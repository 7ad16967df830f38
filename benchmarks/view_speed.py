"""The page (``mechscrew view``): time to write it, time for headless Chromium to open it, its size.

Targets (issue 14): ``view`` of Cassie under 5 s, the page open in headless Chromium in
under 2 s, a 40-loop chain's page under 20 MB. Wall times of fresh processes (start-up
included), best of three. Writes ``benchmarks/view_results.json``; ``run.py`` keeps its
headline beside the analysis figures.

    python benchmarks/view_speed.py
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "models"))

from _generate import four_bar_chain, four_bar_chain_chords  # noqa: E402

from mechscrew.view import browser  # noqa: E402
from urdf_ext.writer import to_urdfplus  # noqa: E402

_FLAGS = [*(f for f in browser.FLAGS if not f.startswith("--virtual-time-budget")), "--dump-dom"]


def _best(command: list[str], runs: int = 3) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, timeout=300)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    mechscrew = str(Path(sys.executable).with_name("mechscrew"))
    chromium = browser.chromium()
    out: dict[str, object] = {"what": __doc__.splitlines()[0], "machine": {
        "cpus": __import__("os").cpu_count(), "platform": platform.platform(), "python": platform.python_version()}}
    cases = {}
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        chain = folder / "four_bar_chain_40.urdf"
        chain.write_text(to_urdfplus(four_bar_chain(40), chords=four_bar_chain_chords(40)))
        for name, model in (("cassie", "cassie"), ("delta", str(ROOT / "models" / "delta.urdf")),
                            ("four_bar_chain_40", str(chain))):
            page = folder / f"{name}.html"
            seconds = _best([mechscrew, "view", model, "-o", str(page)])
            case = {"view_s": round(seconds, 2), "page_mb": round(page.stat().st_size / 1e6, 2)}
            if chromium is not None:
                case["chromium_open_s"] = round(_best([chromium, *_FLAGS, page.as_uri()]), 2)
                ready = min(float(browser.page_attributes(page).get("data-ready-ms", "nan")) for _ in range(3))
                case["page_ready_s"] = round(ready / 1000.0, 2)
                blank = folder / "blank.html"
                blank.write_text("<!doctype html><title>blank</title>")
                case["chromium_blank_s"] = round(_best([chromium, *_FLAGS, blank.as_uri()]), 2)
            cases[name] = case
            print(name, case)
    out["cases"] = cases
    out["targets"] = {"view of cassie < 5 s": cases["cassie"]["view_s"] < 5,
                      "40-loop page < 20 MB": cases["four_bar_chain_40"]["page_mb"] < 20}
    if chromium is not None:
        out["targets"]["page opens in headless Chromium < 2 s"] = all(  # type: ignore[index]
            c["page_ready_s"] < 2 for c in cases.values())
    out["note"] = ("page_ready_s: from navigation start to the page's scripts done (its data-ready-ms), best of 3; "
                   "chromium_open_s: a whole headless Chromium process (start, load the page, run its scripts, "
                   "dump the DOM); chromium_blank_s the same for an empty page, its start-up alone")
    (HERE / "view_results.json").write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
