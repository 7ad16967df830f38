"""``mechscrew assemble``: the verdict first, the JSON contract, the plot, and bad input refused."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mechscrew.cli.main import main
from mechscrew.report import schemas


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_the_text_starts_with_the_verdict_in_words(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(["assemble", "four_bar", "--tolerance", "0,1e-5", "--samples", "300"], capsys)
    first = out.splitlines()[0]
    assert code == 0 and first.startswith("four_bar: does not assemble without force.")
    assert "3 redundant constraints" in first and "µm" in first
    assert "force along (0, 0, 1) through (4.38, 2.98, 0) at B" in out


def test_an_exactly_constrained_model_assembles_without_force(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(["assemble", "rssr", "--tolerance", "1e-4", "--samples", "50"], capsys)
    assert code == 0 and out.startswith("rssr: assembles without force.") and "exactly constrained" in out


def test_the_json_follows_its_contract_and_holds_the_numbers(capsys: pytest.CaptureFixture[str],
                                                            tmp_path: Path) -> None:
    code, _, _ = _run(["suggest", "four_bar", "--write", str(tmp_path)], capsys)
    variant = tmp_path / "four_bar_suggestion_1.urdf"
    code, out, _ = _run(["assemble", "four_bar", "--tolerance", "0,1e-5", "--samples", "400", "--seed", "2",
                         "--clearance", "5e-5", "--format", "json", "--with", str(variant)], capsys)
    data = json.loads(out)
    schemas.validate(data)
    assert code == 0 and data["schema"] == "mechscrew.assemble/1" and data["samples"] == 400 and data["seed"] == 2
    assert data["tolerance"] == {"angle_rad": 0.0, "length_m": 1e-5}
    assert data["first_order"]["length_m"]["rms"] == pytest.approx(math.sqrt(8) * 1e-5)
    assert data["first_order"]["length_m"]["max"] is None and data["misfit"]["angle_rad"]["max"] < 1e-15
    assert data["per_redundancy"][0]["joints"] and 0.0 < data["assembled_fraction"] < 1.0
    other = data["with"]
    assert other["redundant_constraints"] == 0 and other["zero"] and other["assembled_fraction"] == 1.0
    assert other["misfit"]["length_m"]["max"] < 1e-11 and other["file"] == str(variant)


def test_the_plot_is_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "misfit.svg"
    code, _, _ = _run(["assemble", "bennett", "--tolerance", "1e-4", "--samples", "200", "--plot", str(target)],
                      capsys)
    text = target.read_text()
    assert code == 0 and text.startswith("<?xml") and "translation misfit" in text and "rotation misfit" in text


@pytest.mark.parametrize("argv, words", [
    (["--tolerance=-1e-4"], "--tolerance -1e-4"),
    (["--tolerance", "nan"], "--tolerance nan"),
    (["--tolerance", "1e-4,inf"], "--tolerance 1e-4,inf"),
    (["--tolerance", "a"], "--tolerance a"),
    ([], "give --tolerance"),
    (["--tolerance", "1e-4", "--samples", "10000001"], "--samples 10000001"),
    (["--tolerance", "1e-4", "--samples", "0"], "--samples 0"),
    (["--tolerance", "1e-4", "--clearance=-1"], "--clearance -1"),
    (["--tolerance", "1e-4", "--with", "five_bar"], "--with"),
    (["--tolerance", "1e-4", "--plot", "{tmp}/misfit.pdf"], "--plot"),
])
def test_bad_input_is_refused_in_one_line_and_nothing_is_written(argv: list[str], words: str, tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    plot = tmp_path / "misfit.svg"
    given = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if "--plot" not in given:
        given += ["--plot", str(plot)]
    code, out, err = _run(["assemble", "four_bar", "--samples", "20", *given], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and words in err
    assert "Traceback" not in err and list(tmp_path.iterdir()) == []


def test_per_joint_tolerances_in_the_sidecar(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sidecar = tmp_path / "tolerances.toml"
    sidecar.write_text("[tolerance]\nangle = 0.0\nlength = 1e-5\n\n[tolerance.joints.B]\nlength = 0.0\n")
    code, out, _ = _run(["assemble", "four_bar", "--contacts", str(sidecar), "--samples", "20", "--format", "json"],
                        capsys)
    data = json.loads(out)
    assert code == 0 and data["first_order"]["length_m"]["rms"] == pytest.approx(math.sqrt(6) * 1e-5)
    assert {s["share"] for s in data["sensitivity"] if s["joint"] == "B"} == {0.0}


def test_a_bad_tolerance_table_is_refused_naming_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sidecar = tmp_path / "tolerances.toml"
    sidecar.write_text("[tolerance]\nangle = -1.0\n")
    code, out, err = _run(["assemble", "four_bar", "--contacts", str(sidecar)], capsys)
    assert code == 2 and out == "" and "[tolerance]" in err and "≥ 0" in err and len(err.splitlines()) == 1
