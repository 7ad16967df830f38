"""The report's words: "self-aligning" only for closed chains, the closure line only where there are loops."""

from __future__ import annotations

from dataclasses import replace

from mechscrew import analyse, load, report
from mechscrew.result import Counts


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
