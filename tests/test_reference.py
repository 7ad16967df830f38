"""Every reference mechanism of models/ gives the values of the reference table."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main

from .conftest import MODELS

CASES = [
    (path, dict(expectation))
    for path in sorted(MODELS.glob("*.urdf"))
    for expectation in urdf_ext.load(path).expectations
]
FIELDS = ("loops", "gross_freedom", "gruebler_mobility", "net_freedom", "idle", "mobility", "redundant_constraints")


def test_every_model_declares_expectations() -> None:
    names = {p.stem for p in MODELS.glob("*.urdf")}
    declared = {p.stem for p, _ in CASES}
    assert names == declared
    assert len(names) >= 24


@pytest.mark.parametrize(("path", "expected"), CASES, ids=[f"{p.stem}-l{e['lambda']}" for p, e in CASES])
def test_reference_values(path, expected) -> None:
    model = urdf_ext.load(path)
    analysis = mechscrew.analyse(model, order=int(expected["lambda"]))
    counts = analysis.local.counts
    for field in FIELDS:
        assert getattr(counts, field) == int(expected[field]), field
    if "mobility" in expected:
        assert counts.mobility == int(expected["mobility"])
    # Every idle freedom counted is named (its links, freedoms and screw axis) in the report.
    assert len(analysis.local.idle_freedoms) == counts.idle
    assert analysis.singular == (expected["singular"] == "true")
    generic = analysis.generic.counts
    assert generic.net_freedom == int(expected.get("generic_net_freedom", counts.net_freedom))
    assert generic.redundant_constraints == int(
        expected.get("generic_redundant_constraints", counts.redundant_constraints)
    )
    assert len(analysis.local.redundancies) == counts.redundant_constraints
    assert not analysis.ambiguous


@pytest.mark.parametrize("name", ["four_bar", "delta", "tsai_3upu_base_plane"])
def test_cli_json_contract(name, capsys) -> None:
    assert main(["check", str(MODELS / f"{name}.urdf"), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    expected = dict(urdf_ext.load(MODELS / f"{name}.urdf").expectations[0])
    assert report["schema"] == "mechscrew.report/1"
    for key in ("lambda", "links", "joints", "loops", "gross_freedom", "gross_constraint", "gruebler_mobility",
                "motion_rank", "action_rank", "net_freedom", "redundant_constraints", "mobility",
                "idle_freedoms", "locked_freedoms", "independent_freedoms", "redundancies", "configuration",
                "closure_residual", "rank_margin", "ambiguous", "singular", "generic", "model", "source", "base"):
        assert key in report, key
    assert report["net_freedom"] == int(expected["net_freedom"])
    assert report["redundant_constraints"] == int(expected["redundant_constraints"])
    assert report["redundant_constraints"] == report["gross_constraint"] - report["action_rank"]
    assert report["redundant_constraints"] == report["lambda"] * report["loops"] - report["motion_rank"]
    assert len(report["idle_freedoms"]) == report["idle"]
    assert report["base"] == "fixed"


def test_idle_rod_spin_is_about_the_rod_axis() -> None:
    analysis = mechscrew.analyse(urdf_ext.load(MODELS / "rssr.urdf"))
    (idle,) = analysis.local.idle_freedoms
    assert idle.link == "coupler"
    direction = idle.axis.direction
    rod = (3.0, 1.2, 2.0)
    norm = sum(x * x for x in rod) ** 0.5
    assert abs(abs(sum(a * b / norm for a, b in zip(direction, rod, strict=True))) - 1.0) < 1e-9


def test_delta_idle_rods() -> None:
    analysis = mechscrew.analyse(urdf_ext.load(MODELS / "delta.urdf"))
    assert sorted(i.link for i in analysis.local.idle_freedoms) == sorted(
        f"rod{i}{s}" for i in range(3) for s in "ab"
    )


def test_four_bar_redundancies_are_out_of_plane() -> None:
    analysis = mechscrew.analyse(urdf_ext.load(MODELS / "four_bar.urdf"))
    kinds = sorted(r.kind for r in analysis.local.redundancies)
    assert kinds == ["couple", "couple", "force"]
    for r in analysis.local.redundancies:
        if r.kind == "force":
            assert abs(abs(r.axis.direction[2]) - 1) < 1e-9
        else:
            assert abs(r.axis.direction[2]) < 1e-9


def test_expect_flag_exit_codes(capsys) -> None:
    path = str(MODELS / "four_bar.urdf")
    assert main(["check", path, "--expect", "mobility=1,redundant=3"]) == 0
    assert main(["check", path, "--expect", "mobility=1,redundant=0"]) == 1
    assert "expectation not met" in capsys.readouterr().err


def test_planar_refused_for_spatial_mechanism(capsys) -> None:
    assert main(["check", str(MODELS / "rssr.urdf"), "--lambda", "3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "plane" in err


def test_default_model_runs_from_console_script() -> None:
    result = subprocess.run([sys.executable, "-m", "mechscrew.cli", "check"], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("slider_crank_rrrp: 1 independent motion and 3 redundant constraints: ")
