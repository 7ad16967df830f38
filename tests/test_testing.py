"""assert_constraint for hand-written tests, and the Checker behind the mechscrew_check fixture.

Counts by hand: the spatial four-bar has F_N 1, C_N 3, no idle freedom (see
tests/test_expectations.py); planar (λ = 3) it has C_N 0.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import mechscrew
from mechscrew.exceptions import ExpectationError
from mechscrew.testing import Checker, ExpectationNotMetError, assert_constraint

from .conftest import MODELS

FOUR_BAR = MODELS / "four_bar.urdf"


def test_met_returns_the_analysis() -> None:
    analysis = assert_constraint(FOUR_BAR, mobility=1, redundant_constraints=3, idle=0, net_freedom=1,
                                 singular=False, generic={"redundant_constraints": 3}, expect={"loops": 1})
    assert analysis.local.counts.redundant_constraints == 3
    assert assert_constraint("four_bar", order=3, redundant_constraints=0).local.counts.order == 3


def test_message_names_the_unmet_fields_first() -> None:
    with pytest.raises(ExpectationNotMetError) as info:
        assert_constraint(str(FOUR_BAR), redundant_constraints=0, idle=0, generic={"net_freedom": 2})
    assert isinstance(info.value, AssertionError)
    lines = str(info.value).splitlines()
    assert lines[:3] == [f"{FOUR_BAR}: expectation not met",
                         "  redundant_constraints is 3, expected 0 (assert_constraint)",
                         "  generic.net_freedom is 1, expected 2 (assert_constraint)"]
    assert lines[4].startswith("four_bar: 1 independent motion and 3 redundant constraints: D, O, A and B must ")
    assert lines[5] == "In Davies' terms: 1 mobility, 3 redundant constraints: over-constrained (RedCD)"
    assert "Redundant constraints (self-stress states):" in lines
    assert [u.field for u in info.value.result.unmet] == ["redundant_constraints", "generic.net_freedom"]


def test_the_file_is_checked_too(tmp_path: Path) -> None:
    path = tmp_path / "four_bar.urdf"
    path.write_text(FOUR_BAR.read_text().replace('mobility="1" redundant_constraints="3"',
                                                 'mobility="1" redundant_constraints="2"', 1))
    with pytest.raises(ExpectationNotMetError, match=r"redundant_constraints is 3, expected 2 \(<mechscrew:expect>"):
        assert_constraint(path)
    assert_constraint(path, file_expectations=False)
    assert_constraint(path, redundant_constraints=3)  # given values replace the file's


def test_a_model_object_is_named_by_its_name() -> None:
    model = mechscrew.load(FOUR_BAR)
    with pytest.raises(ExpectationNotMetError, match=r"^four_bar: expectation not met\n  mobility is 1, expected 0"):
        assert_constraint(model, mobility=0)


def test_unknown_field_is_refused() -> None:
    with pytest.raises(ExpectationError, match="generic.mobilty: is not a field"):
        assert_constraint(FOUR_BAR, generic={"mobilty": 1})


def test_checker_takes_paths_from_its_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    check = Checker(MODELS.parent)
    assert check("models/four_bar.urdf", redundant_constraints=3).local.counts.net_freedom == 1
    with pytest.raises(ExpectationNotMetError, match=r"^models/four_bar.urdf: expectation not met"):
        check("models/four_bar.urdf", redundant_constraints=0)
    assert check("four_bar", mobility=1).local.counts.mobility == 1  # names still work
