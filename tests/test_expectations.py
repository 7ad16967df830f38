"""Expectations that gate: the file's <mechscrew:expect>, --expect's names, --no-expect.

The counts asserted are derived by hand. A four-bar of parallel revolutes (F = 4, one
loop) moves in its plane: its loop twists span 3 of the 6 spatial directions, so m = 3,
F_N = F − m = 1 and C_N = 6·1 − m = 3 at λ = 6; at λ = 3, m = 3, F_N = 1, C_N = 0. The
five-bar (F = 5) has m = 3 the same way: F_N = 2, C_N = 3.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.ci import expectations
from mechscrew.cli.main import main
from mechscrew.exceptions import ExpectationError

from .conftest import MODELS

FOUR_BAR = MODELS / "four_bar.urdf"
# Declared in the four-bar file at λ = 6: what it really gives, except the fields changed below.
_REAL = ('lambda="6" loops="1" gross_freedom="4" gruebler_mobility="-2" net_freedom="1" idle="0" mobility="1" '
         'redundant_constraints="3"')


def _four_bar(tmp_path: Path, declared: str, name: str = "four_bar.urdf") -> Path:
    """The bundled four-bar with its λ = 6 expectation replaced by ``declared``."""
    text = FOUR_BAR.read_text()
    assert _REAL in text
    path = tmp_path / name
    path.write_text(text.replace(_REAL, declared))
    return path


def test_field_names_and_aliases() -> None:
    assert expectations.field_name("redundant") == "redundant_constraints"
    assert expectations.field_name("C_N") == "redundant_constraints"
    assert expectations.field_name("F_N") == "net_freedom"
    assert expectations.field_name("gruebler") == "gruebler_mobility"
    assert expectations.field_name("generic.redundant") == "generic.redundant_constraints"
    assert expectations.field_name("generic_net_freedom") == "generic.net_freedom"
    assert expectations.field_name("lambda") == "lambda"
    assert expectations.field_name("singular") == "singular"
    assert expectations.field_name("generic.lambda") is None
    assert expectations.field_name("generic.singular") is None
    assert expectations.field_name("mobilty") is None


def test_parse_and_normalise() -> None:
    assert expectations.parse("redundant=3,F_N=1, singular=false,generic.idle=0,lambda=6") == {
        "redundant_constraints": 3, "net_freedom": 1, "singular": False, "generic.idle": 0, "lambda": 6}
    assert expectations.normalise({"generic": {"net_freedom": 3}, "idle": "0"}, "x") == {
        "generic.net_freedom": 3, "idle": 0}
    with pytest.raises(ExpectationError, match="mobilty: is not a field"):
        expectations.parse("mobilty=1")
    with pytest.raises(ExpectationError, match="expected an integer"):
        expectations.parse("idle=one")
    with pytest.raises(ExpectationError, match="expected true or false"):
        expectations.parse("singular=2")
    with pytest.raises(ExpectationError, match="expected an integer"):
        expectations.normalise({"idle": True}, "x")  # a boolean is not a count
    with pytest.raises(ExpectationError, match="FIELD=VALUE"):
        expectations.parse("idle")


def test_declared_by_lambda() -> None:
    model = urdf_ext.load(FOUR_BAR)
    spatial = expectations.declared(model, 6)
    planar = expectations.declared(model, 3)
    assert (spatial["redundant_constraints"], spatial["net_freedom"], spatial["singular"]) == (3, 1, False)
    assert (planar["redundant_constraints"], planar["gruebler_mobility"]) == (0, 1)
    assert "lambda" not in spatial and "note" not in spatial


def test_check_result_and_failure_text(tmp_path: Path) -> None:
    path = _four_bar(tmp_path, 'lambda="6" net_freedom="1" redundant_constraints="0" idle="1" note="hoped"')
    model = urdf_ext.load(path)
    analysis = mechscrew.analyse(model)
    result = expectations.check("four_bar.urdf", analysis, model, {"mobility": 2}, "--expect")
    assert [(u.field, u.actual, u.expected, u.origin) for u in result.unmet] == [
        ("redundant_constraints", 3, 0, expectations.FILE), ("idle", 0, 1, expectations.FILE),
        ("mobility", 1, 2, "--expect")]
    # singular="false" stays from the file (it follows the replaced attributes).
    assert [e.field for e in result.expected] == ["net_freedom", "redundant_constraints", "idle", "mobility",
                                                  "singular"]
    text = result.failure_text()
    lines = text.splitlines()
    assert lines[:4] == ["four_bar.urdf: expectation not met",
                         "  redundant_constraints is 3, expected 0 (<mechscrew:expect> in the file)",
                         "  idle is 0, expected 1 (<mechscrew:expect> in the file)",
                         "  mobility is 1, expected 2 (--expect)"]
    assert lines[5].startswith("four_bar: 1 independent motion and 3 redundant constraints: ")
    assert lines[6].startswith("In Davies' terms: 1 mobility, 3 redundant constraints: over-constrained")
    assert text.index("expected 0") < text.index("Redundant constraints (self-stress states):")
    # Given values replace the file's for the same field; without the file only they count.
    assert expectations.check("x", analysis, model, {"redundant_constraints": 3, "idle": 0}).met
    assert expectations.check("x", analysis, model, None, file_expectations=False).met


def test_file_expectation_not_met_exits_1_with_one_line_per_field(tmp_path: Path, capsys) -> None:
    path = _four_bar(tmp_path, 'lambda="6" loops="1" net_freedom="1" mobility="2" redundant_constraints="0"')
    assert main(["check", str(path)]) == 1
    captured = capsys.readouterr()
    assert captured.out.startswith("four_bar: 1 independent motion and 3 redundant constraints: ")
    lines = captured.err.splitlines()
    assert lines == [
        f"mechscrew: expectation not met: {path}: redundant_constraints is 3, expected 0 "
        "(<mechscrew:expect> in the file)",
        f"mechscrew: expectation not met: {path}: mobility is 1, expected 2 (<mechscrew:expect> in the file)",
    ]


def test_no_expect_skips_the_file(tmp_path: Path, capsys) -> None:
    path = _four_bar(tmp_path, 'lambda="6" redundant_constraints="0"')
    assert main(["check", str(path), "--no-expect"]) == 0
    assert capsys.readouterr().err == ""
    # --expect is still checked with --no-expect.
    assert main(["check", str(path), "--no-expect", "--expect", "redundant=1"]) == 1
    assert capsys.readouterr().err.count("\n") == 1


def test_file_expectations_of_another_lambda_are_not_checked(tmp_path: Path) -> None:
    # Only the λ = 6 element is wrong; a planar check reads the λ = 3 one (C_N 0), which holds.
    path = _four_bar(tmp_path, 'lambda="6" redundant_constraints="0"')
    assert main(["check", str(path), "--lambda", "3"]) == 0
    assert main(["check", str(path)]) == 1


def test_every_bundled_model_meets_its_file(capsys) -> None:
    """The gate is on by default: every bundled model checks clean against its own file."""
    paths = [str(p) for p in sorted(MODELS.glob("*.urdf"))]
    assert main(["check", *paths]) == 0
    out = capsys.readouterr().out
    assert f"{len(paths)} models: {len(paths)} ok, 0 with expectations not met, 0 errors" in out


@pytest.mark.parametrize(("expect", "code"), [
    ("redundant_constraints=3,net_freedom=1,idle=0,mobility=1", 0),
    ("C_N=3,F_N=1", 0),
    ("gruebler=-2,loops=1,gross_freedom=4,gross_constraint=20,motion_rank=3,action_rank=17", 0),
    ("lambda=6,singular=false,ambiguous=false", 0),
    ("generic.redundant_constraints=3,generic.net_freedom=1,generic_idle=0", 0),
    ("lambda=3", 1),
    ("singular=true", 1),
    ("generic.redundant=0", 1),
])
def test_expect_takes_the_report_fields(expect: str, code: int, capsys) -> None:
    # Counts of the spatial four-bar: C = 4 revolutes × 5 = 20 constraints, a = C − C_N = 17.
    assert main(["check", str(FOUR_BAR), "--expect", expect]) == code
    err = capsys.readouterr().err
    assert (err == "") == (code == 0)


def test_singular_file_gates_on_its_generic_result(tmp_path: Path, capsys) -> None:
    """parallelogram_flat is saved with its four pins collinear (singular): F_N 2, C_N 4 there,
    a generic parallelogram has F_N 1, C_N 3. It can gate on either."""
    path = str(MODELS / "parallelogram_flat.urdf")
    assert main(["check", path, "--expect", "singular=true,generic.redundant_constraints=3,redundant=4"]) == 0
    assert main(["check", path, "--expect", "generic.redundant_constraints=4"]) == 1
    err = capsys.readouterr().err
    assert "generic.redundant_constraints is 3, expected 4 (--expect)" in err


@pytest.mark.parametrize("bad", ["mobilty=1", "idle=x", "singular=maybe", "idle"])
def test_bad_expect_is_one_line_exit_2(bad: str, capsys) -> None:
    assert main(["check", str(FOUR_BAR), "--expect", bad]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("mechscrew: error: --expect")


def test_bad_value_in_the_file_is_one_line_exit_2(tmp_path: Path, capsys) -> None:
    path = _four_bar(tmp_path, 'lambda="6" redundant_constraints="three"')
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert re.search(r"four_bar\.urdf: <mechscrew:expect>: redundant_constraints=three is not a value", err)
    path = _four_bar(tmp_path, 'lambda="4" redundant_constraints="3"', "lambda.urdf")
    assert main(["check", str(path)]) == 2
    assert "lambda='4' is not 6 or 3" in capsys.readouterr().err


@pytest.mark.parametrize("namespace", ['xmlns:mechscrew="https://mechscrew.org"', ""])
def test_an_expectation_that_would_not_be_read_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                          namespace: str) -> None:
    """A four-bar declaring mobility 7 under a mistyped namespace (or none): the expectation
    would be ignored and the gate left open, so the file is refused in one line, exit 2."""
    text = (MODELS / "four_bar.urdf").read_text()
    text = re.sub(r'xmlns:mechscrew="[^"]*"', namespace, text)
    prefix = "mechscrew:" if namespace else ""
    text = re.sub(r"<mechscrew:expect[^>]*/>", f'<{prefix}expect mobility="7"/>', text)
    path = tmp_path / "typo.urdf"
    path.write_text(text)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is not read" in err[0] and "urn:mechscrew" in err[0]


def test_a_field_given_twice_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(MODELS / "four_bar.urdf"), "--expect", "mobility=1,mobility=2"]) == 2
    assert "given twice" in capsys.readouterr().err
