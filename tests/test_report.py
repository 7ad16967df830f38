"""The report's words ("self-aligning" only for closed chains, the closure line only where there are
loops), and the per-block summary of many self-stress states, the full list with --verbose and in JSON."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from mechscrew import analyse, load
from mechscrew.cli.main import main
from mechscrew.davies.result import Counts
from mechscrew.report import check as report


def _counts(loops: int, mobility: int, redundant: int) -> Counts:
    return Counts(order=6, links=3, joints=2, loops=loops, gross_freedom=2, gross_constraint=10,
                  gruebler_mobility=2, motion_rank=0, action_rank=0, net_freedom=mobility,
                  redundant_constraints=redundant, idle=0, mobility=mobility)


def test_verdicts() -> None:
    assert report.verdict(_counts(0, 2, 0)) == "2 mobilities, 0 redundant constraints: open chain, no loops"
    assert report.verdict(_counts(0, 0, 0)).endswith("open chain, no loops (rigid)")
    assert report.verdict(_counts(1, 1, 0)).endswith("exactly constrained (MinCD), self-aligning")
    assert report.verdict(_counts(1, 0, 0)).endswith("exactly constrained, rigid (MinCD)")
    assert report.verdict(_counts(0, 1, 1)).endswith("over-constrained (RedCD)")  # couplings that fight
    assert report.verdict(_counts(1, 1, 3)).endswith("over-constrained (RedCD)")


def test_the_closure_line_names_the_worst_loop_never_a_coupling() -> None:
    four_bar = analyse(load("four_bar"))
    text = report.to_text(four_bar)
    assert "(worst loop: B)" in text and "(source model:four_bar)" in text
    # A coupling residual larger than every loop's is still not "the worst loop".
    coupled = replace(four_bar, reference_closure={"B": 1e-12, "gear:mimic": 0.5})
    assert "(worst loop: B)" in report.to_text(coupled)


def test_a_tree_has_no_closure_line() -> None:
    tree = analyse(load("four_bar"))
    tree = replace(tree, loops=(), local=replace(tree.local, counts=replace(tree.local.counts, loops=0)))
    text = report.to_text(tree)
    assert "Closure residual" not in text and "Source: model:four_bar" in text

CHAIN = Path(__file__).resolve().parents[2] / "shared/data/urdfplus/four_bar_chains/four_bar_branch_6_10.urdf"


@pytest.mark.skipif(not CHAIN.exists(), reason="the shared four-bar corpus is not here")
@pytest.mark.slow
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


def test_singular_line_names_every_field_that_differs_and_only_those() -> None:
    """A Panda-like pose: F_N 8 and C_N 0 both here and nearby, idle 2 here and 0 nearby, so mobility 6 and 8:
    the line names idle and mobility, never the equal F_N and C_N."""
    nearby = replace(_counts(0, 8, 0), idle=0)
    here = replace(nearby, idle=2, mobility=6)
    assert report.singular_differences(here, nearby) == (("idle", 2, 0), ("mobility", 6, 8))
    line = report.singular_line(here, nearby)
    assert line.startswith("Singular pose: idle 2 here, 0 at nearby generic poses; mobility 6 here, 8 at nearby "
                           "generic poses (8 mobilities")
    assert "F_N" not in line and "C_N" not in line
    # F_N and C_N differing, idle the same: mobility differs with them.
    folded = replace(_counts(1, 2, 4), idle=0)
    assert [name for name, _, _ in report.singular_differences(folded, _counts(1, 1, 3))] == ["F_N", "C_N",
                                                                                                "mobility"]


def test_idle_motions_are_worded_as_spins_screws_or_slides() -> None:
    from mechscrew.davies.result import IdleFreedom
    from mechscrew.davies.screws import ScrewAxis

    spin = IdleFreedom("rod", ("S1", "S2"), ScrewAxis((1.0, 0.0, 0.0), (0.0, 0.5, 0.0), 0.0))
    assert report.describe_idle(spin) == "rod turns alone about the line through (0, 0.5, 0) along (1, 0, 0) (S1, S2)"
    screw = replace(spin, axis=ScrewAxis((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), 0.01))
    assert report.describe_idle(screw).endswith("along (0, 0, 1), pitch 0.01 m/rad (S1, S2)")
    slide = IdleFreedom("plate+quill", ("P1", "P2"), ScrewAxis((0.0, 0.0, 1.0), None, float("inf")))
    assert report.describe_idle(slide) == "plate + quill slide together, alone, along (0, 0, 1) (P1, P2)"
    assert "about" not in report.describe_idle(slide)


def test_an_idle_spin_is_printed_about_its_line(tmp_path: Path) -> None:
    """The RSSR's rod spins about the line through its two ball centres."""
    text = report.to_text(analyse(load("rssr")))
    (line,) = [x for x in text.splitlines() if x.startswith("  ") and "alone" in x]
    assert " turns alone about the line through (" in line and ") along (" in line and "about about" not in line


def test_the_tolerance_lines_print_for_a_given_tolerance_or_a_near_decision() -> None:
    """The bundled four-bar's decisions are all far: at the default tolerance neither the distances nor the
    counts within it print; given a tolerance (told, or other than the default) both do."""
    from mechscrew.analysis.tolerance import DesignTolerance

    four_bar = analyse(load("four_bar"))
    quiet = report.to_text(four_bar)
    assert "Distances" not in quiet and "Within " not in quiet
    told = report.to_text(four_bar, tolerance_given=True)
    assert "Distances (axis rotation, or displacement): every kept decision far" in told
    assert "Within 1e-09 rad no decision changes: F_N 1, C_N 3." in told
    wider = report.to_markdown(analyse(load("four_bar"), tolerance=DesignTolerance(1e-3)))
    assert "- Within 0.001 rad no decision changes: F_N 1, C_N 3." in wider


def test_actuation_line_agrees_in_number() -> None:
    one = analyse(load("four_bar"), actuated=("O",)).actuation
    assert one is not None
    assert report.actuation_line(one) == "actuation: determinate (1 actuated joint locks every motion)"


def test_the_summary_of_many_states_says_where_all_are_in_the_front_end_s_words(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Above SUMMARY_LIMIT states the text shows the first block's and says where every state is: the library in
    its terms, the command line (given its wording) with ``--verbose``; verbose lists them all."""
    from mechscrew.cli.hints import FIXES

    analysis = analyse(load("watt_six_bar"))
    total = len(analysis.local.redundancies)
    monkeypatch.setattr(report, "SUMMARY_LIMIT", 1)
    library, cli = report.to_text(analysis), report.to_text(analysis, fixes=FIXES)
    assert f"The states of the first block follow; the verbose report (or JSON) lists all {total}." in library
    assert "--" not in library
    assert cli == library.replace("the verbose report (or JSON)", "--verbose (or JSON)")
    assert "lists all" not in report.to_text(analysis, verbose=True)
    assert "--verbose (or JSON)" in report.to_markdown(analysis, fixes=FIXES)
