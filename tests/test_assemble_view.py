"""The page's assembly panel: the verdict, the histogram, the largest share highlighted."""

from __future__ import annotations

import html
from pathlib import Path
from xml.etree import ElementTree

import pytest

from mechscrew import load
from mechscrew.analysis.assemble import assemble
from mechscrew.cli.main import main
from mechscrew.view.assemble import BINS, assemble_panel


def test_the_panel_of_an_over_constrained_model_highlights_the_largest_share() -> None:
    result = assemble(load("four_bar"), (1e-4, 1e-5), samples=300, seed=1)
    panel = assemble_panel(result)
    ElementTree.fromstring(panel)  # well-formed
    assert html.escape("does not assemble without force") in panel and panel.count("<rect") == BINS
    top = panel.split('<tr class="top">')[1].split("</tr>")[0]
    assert f"{100 * result.per_redundancy[0].share:.1f} %" in top and panel.count('class="top"') == 1
    assert result.sensitivity[0].joint in panel.split("Which tolerances matter")[1]


def test_an_exactly_constrained_model_has_its_verdict_and_no_histogram() -> None:
    panel = assemble_panel(assemble(load("rssr"), 1e-4, samples=20))
    assert "assembles without force" in panel and "<svg" not in panel and "<table" not in panel


def test_view_and_check_html_carry_the_panel_when_asked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--assemble ANGLE[,LENGTH]`` adds the panel to the page; on ``check`` it needs ``--html``."""
    page, checked = tmp_path / "view.html", tmp_path / "check.html"
    assert main(["view", "four_bar", "--assemble", "1e-4,1e-5", "-o", str(page)]) == 0
    assert main(["check", "four_bar", "--html", str(checked), "--assemble", "1e-4,1e-5"]) == 0
    for written in (page, checked):
        assert written.read_text().count('<section class="assembly">') == 1
    assert main(["view", "four_bar", "-o", str(tmp_path / "plain.html")]) == 0
    assert '<section class="assembly">' not in (tmp_path / "plain.html").read_text()
    capsys.readouterr()
    assert main(["check", "four_bar", "--assemble", "1e-4"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--assemble 1e-4" in err and "--html" in err
    assert main(["view", "four_bar", "--assemble", "-1", "-o", str(tmp_path / "bad.html")]) == 2
    assert not (tmp_path / "bad.html").exists()
