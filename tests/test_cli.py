"""The command line as a new user meets it: its output names files their way, its help, its edges."""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

from mechscrew import installed_robots
from mechscrew.cli.main import main
from mechscrew.cli.main import parser as _parser
from mechscrew.report import schemas

from .conftest import MODELS, ROOT

needs_robots = pytest.mark.skipif(not installed_robots(), reason="example-robot-data is not installed")


def _machine_paths(cwd: Path) -> list[str]:
    """Absolute folders of this machine that no output may show."""
    paths = {str(ROOT), str(ROOT.resolve()), str(cwd), str(cwd.resolve()), sys.prefix, sys.base_prefix,
             os.path.expanduser("~"), *site.getsitepackages()}
    return sorted((p for p in paths if len(p) > 1), key=len, reverse=True)


#: An absolute path under a usual top folder, wherever it stands in a line.
_ABSOLUTE = re.compile(r"(?<![\w.-])/(?:work|usr|tmp|home|root|opt|var|private|Users|srv)/")


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@needs_robots
@pytest.mark.slow
def test_no_output_of_the_whole_cli_shows_a_path_of_this_machine(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """Every command, format, warning and error, run from another folder: names as the user gave them."""
    work = tmp_path / "repo"
    (work / "robots").mkdir(parents=True)
    shutil.copy(MODELS / "four_bar.urdf", work / "robots" / "four_bar.urdf")
    (work / "robots" / "broken.urdf").write_text("<robot name='x'><link name='a'/><joint name='j'/></robot>")
    monkeypatch.chdir(work)
    runs = [
        ["check", "four_bar"], ["check", "four_bar", "--format", "json"],
        ["check", "four_bar", "--format", "markdown"], ["check", "robots/four_bar.urdf", "--format", "json"],
        ["check", "ur5"], ["check", "cassie", "--format", "json"],
        ["check", "talos"], ["check", "pr2", "--format", "markdown"], ["check", "four_bar", "--q", "D=20"],
        ["check", "ur5", "--q", "elbow_joint=4"], ["check", "cassie", "--q", "nope=1"], ["check", "cassy"],
        ["check", "robots"], ["check", "robots/broken.urdf"], ["check", "missing.urdf"],
        ["check", "four_bar", "--contacts", "nothing.toml"],
        ["sweep", "four_bar", "--drive", "O=0:0.3:4", "--format", "json"],
        ["sweep", "four_bar", "--drive", "O=0:0.3:4", "--format", "csv"], ["sweep", "cassie", "--drive", "x=0:1:3"],
        ["sample", "four_bar", "--random", "3", "--format", "json"], ["sample", "four_bar", "--random", "3"],
        ["suggest", "four_bar", "--limit", "2"], ["suggest", "four_bar", "--limit", "1", "--format", "json"],
        ["suggest", "four_bar", "--limit", "1", "--write", "out"],
        ["export", "four_bar", "--to", "pinocchio"], ["export", "cassie", "--to", "mjcf"],
        ["export", "four_bar", "--to", "urdfplus"], ["models"], ["models", "--format", "json"],
        ["robots", "--format", "json"], ["check", "four_bar", "cassie", "talos", "nowhere"],
        ["check", "four_bar", "cassie", "--format", "json"], ["view", "cassie", "-o", "page.html"],
        ["check", "robots/four_bar.urdf", "--html", "check.html"],
    ]
    forbidden = _machine_paths(work)
    for argv in runs:
        code, out, err = _run(argv, capsys)
        assert code in (0, 1, 2), argv
        for text in (out, err):
            shown = [p for p in forbidden if p in text]
            assert not shown, f"{argv} shows {shown[0]}: {text[:400]}"
            assert not _ABSOLUTE.search(text), f"{argv}: {_ABSOLUTE.search(text)}: {text[:400]}"
    for page in ("page.html", "check.html"):
        text = (work / page).read_text()
        assert not [p for p in forbidden if p in text] and not _ABSOLUTE.search(text), page
    code, out, _ = _run(["check", "robots/four_bar.urdf", "--format", "json"], capsys)
    assert json.loads(out)["source"] == "robots/four_bar.urdf"
    _, out, _ = _run(["check", "cassie", "--format", "json"], capsys)
    assert json.loads(out)["source"] == "robot:cassie"
    _, out, _ = _run(["check", "four_bar"], capsys)
    assert "(source model:four_bar)" in out


@needs_robots
def test_warnings_name_files_like_the_source_and_each_is_printed_once(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(["check", "talos"], capsys)
    lines = err.splitlines()
    assert code == 0 and lines and all(line.startswith("mechscrew: warning: robot:talos:") for line in lines)
    assert len(lines) == len(set(lines))


def test_q_outside_the_limits_is_a_warning_naming_joint_and_limits(capsys: pytest.CaptureFixture[str]) -> None:
    # four_bar's joints are limited to [-10, 10] in the file; D = 10.5 closes (the loop turns round).
    code, _, err = _run(["check", "four_bar", "--q", "D=9"], capsys)
    assert code == 0 and err == ""
    code, _, err = _run(["check", "four_bar", "--q", "D=20"], capsys)
    assert code == 2 and len(err.splitlines()) == 1
    assert "--q D=20 is outside the joint's limits [-10, 10]" in err


@needs_robots
def test_q_outside_the_limits_of_a_robot(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(["check", "ur5", "--q", "elbow_joint=4"], capsys)
    assert code == 0 and out.startswith("ur5:")
    assert err.splitlines() == ["mechscrew: warning: --q elbow_joint=4 is outside the joint's limits "
                                "[-3.14159, 3.14159] [rad or m] in the file"]


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    from mechscrew import __version__

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0 and capsys.readouterr().out.strip() == f"mechscrew {__version__}"


def test_every_option_has_help_and_the_exit_codes_are_in_the_top_level_help(
        capsys: pytest.CaptureFixture[str]) -> None:
    parser = _parser()
    subcommands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert set(subcommands.choices) == {"check", "view", "sweep", "sample", "map", "suggest", "export", "assemble",
                                        "models", "robots"}
    missing = []
    for name, sub in [("mechscrew", parser), *subcommands.choices.items()]:
        for action in sub._actions:
            if action.option_strings and not action.help:
                missing.append(f"{name} {action.option_strings[0]}")
    assert missing == []
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    for code in ("0 ", "1 ", "2 ", "141"):
        assert re.search(rf"^\s+{code}", text, re.M), code


def _closed_pipe(argv: list[str], tmp_path: Path) -> subprocess.CompletedProcess[str]:
    """``mechscrew ARGV | true``: its stdout closed before it writes anything."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen([sys.executable, "-m", "mechscrew.cli", *argv], cwd=tmp_path, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stdout is not None and process.stderr is not None
    process.stdout.close()
    err = process.stderr.read()
    process.wait(timeout=120)
    return subprocess.CompletedProcess(argv, process.returncode, "", err)


def test_a_closed_stdout_ends_quietly(tmp_path: Path) -> None:
    result = _closed_pipe(["sweep", "four_bar", "--drive", "O=0:0.5:200", "--format", "csv"], tmp_path)
    assert result.stderr == "" and result.returncode == 141


@needs_robots
def test_robots_listing_closed_early_ends_quietly(tmp_path: Path) -> None:
    result = _closed_pipe(["robots"], tmp_path)
    assert result.stderr == "" and result.returncode == 141


def test_plot_and_write_to_a_missing_folder_are_one_line_before_the_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # A model that does not exist: the line is about the folder, so it came before loading anything.
    code, out, err = _run(["sweep", "no_such_model", "--drive", "O=0:1:3", "--plot", str(tmp_path / "a" / "p.png")],
                          capsys)
    assert code == 2 and out == "" and len(err.splitlines()) == 1 and "--plot" in err
    code, out, err = _run(["suggest", "no_such_model", "--write", str(tmp_path / "a" / "b")], capsys)
    assert code == 2 and out == "" and len(err.splitlines()) == 1 and "--write" in err and "does not exist" in err
    assert not (tmp_path / "a").exists()
    code, out, _ = _run(["suggest", "four_bar", "--limit", "1", "--write", str(tmp_path / "made")], capsys)
    assert code == 0 and "four_bar_suggestion_1.urdf" in {p.name for p in (tmp_path / "made").iterdir()}  # made


def test_a_misspelled_name_gets_the_closest_names(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(["check", "four_barr"], capsys)
    assert code == 2 and "did you mean four_bar" in err and len(err.splitlines()) == 1


@needs_robots
def test_robots_are_among_the_candidates(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(["check", "cassy"], capsys)
    assert code == 2 and "did you mean cassie" in err
    _, _, err = _run(["sweep", "talso", "--drive", "x=0:1:3"], capsys)
    assert "did you mean talos" in err


def test_a_folder_given_as_a_model_says_which_files_are_read(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "robot").mkdir()
    (tmp_path / "robot" / "arm.urdf").write_text("<robot name='arm'/>")
    (tmp_path / "robot" / "notes.txt").write_text("")
    code, _, err = _run(["check", str(tmp_path / "robot")], capsys)
    assert code == 2 and len(err.splitlines()) == 1
    assert "is a folder" in err and ".urdf" in err and ".sdf" in err and ".xacro" in err and "MJCF" in err
    assert "arm.urdf" in err and "notes.txt" not in err


def test_every_model_listed_is_checked_by_the_name_listed(capsys: pytest.CaptureFixture[str],
                                                          tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``mechscrew models`` names each model as ``check`` takes it, the dialect examples too
    (``dialects/FILE``), from any folder; a name that leaves the folder is no bundled model."""
    code, out, _ = _run(["models", "--format", "json"], capsys)
    monkeypatch.chdir(tmp_path)
    names = [r["model"] for r in json.loads(out)]
    assert code == 0 and "dialects/four_bar.sdf" in names
    for name in names:
        assert _run(["check", name, "--format", "json"], capsys)[0] in (0, 1), name
    assert _run(["check", "dialects/../four_bar.urdf"], capsys)[0] == 2


def test_models_and_robots_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(["models", "--format", "json"], capsys)
    rows = json.loads(out)
    schemas.validate(rows, "mechscrew.models/1")
    by_file = {r["file"]: r for r in rows}
    four_bar = by_file["four_bar.urdf"]
    assert code == 0 and four_bar["model"] == "four_bar" and four_bar["loops"] == 1
    assert "four-bar" in str(four_bar["description"])
    # The dialect examples too, each with the loop count of its URDF+ equivalent.
    for dialect in ("four_bar_connect", "knee_connect"):
        assert by_file[f"dialects/{dialect}.xml"]["loops"] == by_file[f"dialects/{dialect}.urdf"]["loops"] > 0
    assert all(r["description"] for r in rows)
    if installed_robots():
        code, out, _ = _run(["robots", "--format", "json"], capsys)
        rows = json.loads(out)
        schemas.validate(rows, "mechscrew.robots/1")
        cassie = next(r for r in rows if r["robot"] == "cassie")
        # cassie.sdf: 6 loops closing the legs (3 per leg), a floating pelvis, and 10 gearbox couplings
        # (motor "-ip" to output "-op" of roll, yaw, pitch, knee and foot, on each leg).
        assert code == 0 and cassie["base"] == "floating" and cassie["loops"] == 6 and cassie["couplings"] == 10


@needs_robots
def test_tree_robots_are_open_chains_with_no_closure_line(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(["check", "ur5"], capsys)
    assert code == 0 and "self-aligning" not in out and "Closure residual" not in out
    assert out.splitlines()[0] == ("ur5: 6 independent motions and no redundant constraint: an open chain, "
                                   "nothing to align.")
    assert out.splitlines()[1] == "In Davies' terms: 6 mobilities, 0 redundant constraints: open chain, no loops"
    # pr2's grippers are mimic couplings, no loop: never named as the worst loop.
    _, out, _ = _run(["check", "pr2"], capsys)
    assert ":mimic" not in out and "Closure residual" not in out and "self-aligning" not in out
    _, out, _ = _run(["check", "cassie"], capsys)
    assert "(worst loop: left-" in out or "(worst loop: right-" in out
