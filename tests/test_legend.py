"""The legend under a check's table (explain=True): every symbol of the table and every term of the report
explained, in text and in Markdown; none without explain."""

from __future__ import annotations

import pytest

from mechscrew import analyse, load
from mechscrew.analysis.check import Analysis
from mechscrew.report import check as report
from mechscrew.report.legend import LEGEND


@pytest.fixture(scope="module")
def four_bar() -> Analysis:
    return analyse(load("four_bar"))


def _table_labels(text: str) -> list[str]:
    """The quantity column of the text table (rows indented two spaces, a value last)."""
    labels = []
    for line in text.splitlines():
        if line.startswith("  ") and line.split()[-1].lstrip("-").isdigit() and "." not in line.split()[0]:
            labels.append(" ".join(line.split()[:-1]))
    return labels


def test_every_symbol_of_the_table_is_explained(four_bar: Analysis) -> None:
    text = report.to_text(four_bar, explain=True)
    labels = _table_labels(report.to_text(four_bar))
    assert len(labels) == 13
    terms = " ".join(term for term, _ in LEGEND)
    for label in labels:  # "motion rank m": each word of the label, or its symbol, is a legend term
        assert label in terms or label.split()[-1] in terms.split(), label
    for word in ("MinCD", "RedCD", "λ", "motion rank m", "action rank a"):
        assert f"  {word}" in text.split("Legend:")[1], word
    # Under the table, before the self-stress states.
    assert text.index("  mobility  ") < text.index("Legend:") < text.index("Redundant constraints")


def test_no_legend_unless_asked_and_markdown_lists_it(four_bar: Analysis) -> None:
    assert "Legend" not in report.to_text(four_bar)
    markdown = report.to_markdown(four_bar, explain=True)
    assert "**Legend**" in markdown and "- MinCD: minimal constraint design" in markdown
    assert "- net freedom F\\_N" not in markdown and "- net freedom F_N: F − m" in markdown
