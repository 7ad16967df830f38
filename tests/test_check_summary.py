"""check over many models: one verdict line each, a summary table, the worst exit code.

Counts by hand (see tests/test_expectations.py): the spatial four-bar has F_N 1, C_N 3;
the five-bar F_N 2, C_N 3; the RSSR (revolute–ball–ball–revolute, F = 8) has one loop
of rank 6, F_N 2, C_N 0, one of them the rod's idle spin about its own axis.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mechscrew.cli.main import main
from mechscrew.report.summary import Outcome, exit_code

from .conftest import MODELS

FOUR_BAR = MODELS / "four_bar.urdf"


def _unmet_five_bar(tmp_path: Path) -> Path:
    """The five-bar with a λ = 6 expectation it does not meet: C_N 0 (it has 3)."""
    text = (MODELS / "five_bar.urdf").read_text()
    old = 'lambda="6" loops="1" gross_freedom="5" gruebler_mobility="-1" net_freedom="2" idle="0" mobility="2" ' \
          'redundant_constraints="3"'
    assert old in text
    path = tmp_path / "five_bar.urdf"
    path.write_text(text.replace(old, 'lambda="6" redundant_constraints="0"'))
    return path


def _table(out: str) -> list[list[str]]:
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("model "))
    return [line.split() for line in lines[start:]]


def test_many_models_verdicts_table_and_worst_code(tmp_path: Path, capsys) -> None:
    bad = _unmet_five_bar(tmp_path)
    code = main(["check", str(FOUR_BAR), str(bad), str(MODELS / "rssr.urdf"), "no_such_model"])
    assert code == 2  # the error outweighs the unmet expectation
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert lines[0] == (f"{FOUR_BAR}: 1 independent motion and 3 redundant constraints: D, O, A and B must be "
                        "parallel to z and agree in position along z, or the mechanism binds (over-constrained).")
    assert lines[1].startswith(f"{bad}: 2 independent motions and 3 redundant constraints: ")
    assert lines[1].endswith("(over-constrained). [expectation not met: redundant_constraints]")
    assert lines[2].startswith(f"{MODELS / 'rssr.urdf'}: 1 independent motion (and 1 idle spin) and no redundant "
                               "constraint: ")
    assert lines[3] == "no_such_model: error, not analysed"
    table = _table(captured.out)
    assert table[0] == ["model", "mobility", "redundant", "idle", "F_N", "singular", "result"]
    assert table[1] == [str(FOUR_BAR), "1", "3", "0", "1", "no", "ok"]
    assert table[2] == [str(bad), "2", "3", "0", "2", "no", "not", "met:", "redundant_constraints"]
    assert table[3] == [str(MODELS / "rssr.urdf"), "1", "0", "1", "2", "no", "ok"]
    assert table[4] == ["no_such_model", "-", "-", "-", "-", "-", "error"]
    assert lines[-1] == "4 models: 2 ok, 1 with expectations not met, 1 error"
    err = captured.err.splitlines()
    assert err == [f"mechscrew: expectation not met: {bad}: redundant_constraints is 3, expected 0 "
                   "(<mechscrew:expect> in the file)",
                   err[1]]
    assert err[1].startswith("mechscrew: error: no_such_model: no such file, bundled model or robot")


def test_unmet_without_error_exits_1(tmp_path: Path, capsys) -> None:
    assert main(["check", str(FOUR_BAR), str(_unmet_five_bar(tmp_path))]) == 1
    assert main(["check", str(FOUR_BAR), str(MODELS / "five_bar.urdf")]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "2 models: 2 ok, 0 with expectations not met, 0 errors"


def test_expect_applies_to_every_model(capsys) -> None:
    # Both have C_N 3; the four-bar has F_N 1 and the five-bar 2.
    assert main(["check", str(FOUR_BAR), str(MODELS / "five_bar.urdf"), "--expect", "redundant=3,F_N=1"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == [f"mechscrew: expectation not met: {MODELS / 'five_bar.urdf'}: net_freedom is 2, expected 1 "
                   "(--expect)"]


def test_glob_expanded_by_mechscrew(tmp_path: Path, capsys, monkeypatch: pytest.MonkeyPatch) -> None:
    """A quoted glob is expanded (sorted, relative as written); one that matches nothing is an error."""
    monkeypatch.chdir(MODELS.parent)
    assert main(["check", "models/shaft_*.urdf", "models/nothing_*.urdf"]) == 2
    captured = capsys.readouterr()
    table = _table(captured.out)
    assert [row[0] for row in table[1:-1]] == ["models/shaft_2r.urdf", "models/shaft_2s.urdf", "models/shaft_3c.urdf",
                                               "models/shaft_3r.urdf", "models/shaft_3s.urdf",
                                               "models/shaft_s_sc.urdf", "models/nothing_*.urdf"]
    assert "models/nothing_*.urdf: matches no file" in captured.err
    # A glob matching one file is a single model: the full report.
    assert main(["check", "models/four_b*.urdf"]) == 0
    assert "Redundant constraints (self-stress states):" in capsys.readouterr().out


def test_json_is_a_list_of_reports(capsys) -> None:
    assert main(["check", str(FOUR_BAR), str(MODELS / "five_bar.urdf"), "--format", "json"]) == 0
    reports = json.loads(capsys.readouterr().out)
    assert [r["schema"] for r in reports] == ["mechscrew.report/1"] * 2
    assert [(r["net_freedom"], r["redundant_constraints"]) for r in reports] == [(1, 3), (2, 3)]


def test_markdown_summary(tmp_path: Path, capsys) -> None:
    assert main(["check", str(FOUR_BAR), str(_unmet_five_bar(tmp_path)), "--format", "markdown"]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"- {FOUR_BAR}: 1 independent motion and 3 redundant constraints: D, O, A and B must ")
    assert "| model | mobility | redundant | idle | F_N | singular | result |" in out
    assert f"| {FOUR_BAR} | 1 | 3 | 0 | 1 | no | ok |" in out


def test_exit_code_is_the_worst() -> None:
    assert exit_code([]) == 0
    assert exit_code([Outcome("a", error="x"), Outcome("b", error="y")]) == 2
    assert Outcome("a", error="x").status == "error"


def test_html_page_needs_one_model(tmp_path: Path, capsys) -> None:
    page = tmp_path / "page.html"
    assert main(["check", str(FOUR_BAR), str(MODELS / "five_bar.urdf"), "--html", str(page)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a page shows one model" in err
    assert not page.exists()


def test_a_singular_verdict_line_names_the_counts_that_differ(capsys) -> None:
    """The shared URDF+ four-bar at q = 0 is folded: F_N 2, C_N 4 there, 1 and 3 nearby (idle 0 on both sides)."""
    from .conftest import SHARED

    folded = SHARED / "data" / "urdfplus" / "four_bar.urdf"
    if not folded.exists():
        pytest.skip("the shared URDF+ corpus is not here")
    assert main(["check", str(folded), str(FOUR_BAR)]) == 0
    (line,) = [x for x in capsys.readouterr().out.splitlines() if "singular pose" in x]
    assert line.startswith(f"{folded}: 2 independent motions and 4 redundant constraints: ")
    assert line.endswith("; at this singular pose only: nearby, 1 independent motion and 3 redundant constraints.")
