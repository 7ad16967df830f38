"""Reports: the per-block summary of many self-stress states, the full list with --verbose and in JSON."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mechscrew.cli import main

CHAIN = Path(__file__).resolve().parents[2] / "shared/data/urdfplus/four_bar_chains/four_bar_branch_6_10.urdf"


@pytest.mark.skipif(not CHAIN.exists(), reason="the shared four-bar corpus is not here")
def test_many_states_are_summarised_per_block(capsys: pytest.CaptureFixture[str]) -> None:
    """60 four-bars of one-freedom joints (a floating base) at a folded pose: the motion rank is 120 = 60 × 2
    (each loop's four twists span 2), so each loop has C_N = 6 − 2 = 4, 240 in all, printed as one
    summary line and the first loop's 4 states."""
    assert main(["check", str(CHAIN)]) == 0
    out = capsys.readouterr().out
    assert "60 loops, 240 redundant constraints: 4 per block of 1 loop and 4 joints (60 blocks)" in out
    assert sum(1 for line in out.splitlines() if " at " in line and "; carried by " in line) == 4
    assert main(["check", str(CHAIN), "--verbose"]) == 0
    verbose = capsys.readouterr().out
    assert "per block" not in verbose
    assert sum(1 for line in verbose.splitlines() if " at " in line and "; carried by " in line) == 240
    assert main(["check", str(CHAIN), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["redundancies"]) == 240
    assert len({r["block"] for r in data["redundancies"]}) == 60
