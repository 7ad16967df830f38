"""The model options every command shares (mechscrew.cli.options), and the parser's habits."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mechscrew.ci import request as request_module
from mechscrew.ci.request import ModelOptions
from mechscrew.cli import check as check_command
from mechscrew.cli import map as map_command
from mechscrew.cli import options
from mechscrew.cli.main import main, parser

from .conftest import MODELS

#: A shaft in two coaxial bearings whose bearing distance is a xacro argument without default:
#: it cannot be read without ``--arg length:=VALUE``.
XACRO = """<?xml version="1.0"?>
<robot name="bar" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="length" default=""/>
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <loop name="bearing" type="revolute">
    <predecessor link="base"><origin xyz="$(arg length) 0 0"/></predecessor>
    <successor link="a"/>
    <axis xyz="1 0 0"/>
  </loop>
</robot>
"""


def _commands(out: Path) -> dict[str, list[str]]:
    """Every subcommand that loads a model, with the arguments of its own it needs."""
    return {
        "check": [], "view": ["-o", str(out / "page.html")], "sweep": ["--drive", "ja=0:0.5:3"],
        "sample": ["--random", "2"], "map": ["--grid", "ja=0:0.5:3", "-o", str(out / "map.npz")],
        "suggest": [], "export": ["--to", "urdfplus"], "assemble": ["--tolerance", "0,1e-5", "--samples", "5"],
    }


COMMANDS = tuple(_commands(Path(".")))


def test_every_command_that_loads_a_model_is_tested_here() -> None:
    top = parser()
    subcommands = next(a for a in top._actions if a.__class__.__name__ == "_SubParsersAction")
    loading = {name for name, sub in subcommands.choices.items()
               if any("--package-path" in a.option_strings for a in sub._actions)}
    assert loading == set(COMMANDS) and set(subcommands.choices) - loading == {"models", "robots"}


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_reads_the_same_model_options(command: str, tmp_path: Path) -> None:
    """Parsed from the same flags, every command's model options are the same value."""
    given = ["--arg", "length:=2", "--arg", "scale:=3", "--contacts", "stance.toml", "--fixed",
             "--package-path", f"pkg={tmp_path}", "--trust-xacro", "--model", "inner", "--lambda", "3",
             "--q", "ja=0.25,jb=-1", "--q", "jc=2", "--close"]
    args = parser().parse_args([command, "bar.urdf", *_commands(tmp_path)[command], *given])
    assert options.model_options(args) == ModelOptions(
        xacro_args={"length": "2", "scale": "3"}, contacts="stance.toml", floating=False,
        package_paths={"pkg": str(tmp_path.resolve())}, trust_xacro=True, model_name="inner", order=3,
        q={"ja": 0.25, "jb": -1.0, "jc": 2.0}, close=True)


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_passes_the_xacro_arguments_to_the_model(command: str, tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    """A xacro model that needs an argument: refused without it, analysed with it, by every command."""
    path = tmp_path / "bar.urdf.xacro"
    path.write_text(XACRO)
    extra = _commands(tmp_path)[command]
    assert main([command, str(path), *extra]) == 2
    assert main([command, str(path), *extra, "--arg", "length:=2.5"]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("command", COMMANDS)
def test_the_model_options_reach_the_loader(command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """What the loader receives is what was given (one load for every command)."""
    seen: list[tuple[str, ModelOptions]] = []

    class StopError(Exception):
        pass

    def loader(model: str, given: ModelOptions, *_: object) -> None:
        seen.append((model, given))
        raise StopError

    monkeypatch.setattr(request_module, "load_model", loader)
    monkeypatch.setattr(options, "load_model", loader)
    with pytest.raises(StopError):
        main([command, "four_bar", *_commands(tmp_path)[command], "--contacts", "side.toml", "--floating",
              "--model", "inner", "--arg", "n:=1"])
    (model, given), = seen
    assert model == "four_bar" and given.contacts == "side.toml" and given.floating is True
    assert given.model_name == "inner" and dict(given.xacro_args) == {"n": "1"}


@pytest.mark.parametrize(("command", "flags", "named"), [
    ("sweep", ["--q", "O=0.1"], "--q"), ("sample", ["--q", "O=0.1"], "--q"), ("map", ["--q", "O=0.1"], "--q"),
    ("export", ["--lambda", "3"], "--lambda 3"), ("assemble", ["--lambda", "3"], "--lambda 3"),
    ("assemble", ["--q", "O=0.1"], "--q"),
])
def test_an_option_a_command_cannot_honour_yet_is_refused_in_one_line(
        command: str, flags: list[str], named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    extra = [a.replace("ja", "O") for a in _commands(tmp_path)[command]]
    assert main([command, "four_bar", *extra, *flags]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith(f"mechscrew: error: {named}: {command} ")


def test_q_before_or_after_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    """A model after ``--q`` is never read as one of its values; several overrides in one or in repeats."""
    model = str(MODELS / "five_bar.urdf")  # two mobilities: two joints can be held
    outputs = []
    for argv in (["check", "--q", "O1=0.1", model, "--format", "json"],
                 ["check", model, "--q", "O1=0.1", "--format", "json"],
                 ["check", "--q", "O1=0.1,O2=-0.1", model, "--format", "json"],
                 ["check", "--q", "O1=0.1", "--q", "O2=-0.1", model, "--format", "json"]):
        assert main(argv) == 0, capsys.readouterr().err
        outputs.append(json.loads(capsys.readouterr().out))
    assert outputs[0] == outputs[1] and outputs[2] == outputs[3]
    assert outputs[0]["configuration"]["O1"] == pytest.approx(0.1)
    assert outputs[2]["configuration"]["O1"] == pytest.approx(0.1)
    assert outputs[2]["configuration"]["O2"] == pytest.approx(-0.1) != outputs[0]["configuration"]["O2"]


def test_an_unknown_option_gets_did_you_mean(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["check", "four_bar", "--lamda", "3"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err.splitlines()) == 1
    assert "--lamda: did you mean --lambda?" in err and "mechscrew check --help" in err


@pytest.mark.parametrize(("argv", "hint"), [
    (["chek", "four_bar"], "did you mean check?"), (["check", "four_bar", "--format", "jsn"], "did you mean json?"),
])
def test_a_misspelt_choice_gets_did_you_mean(argv: list[str], hint: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err.splitlines()) == 1 and hint in err


def test_options_are_never_abbreviated(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["check", "four_bar", "--lamb", "3"])
    out, err = capsys.readouterr()
    assert stop.value.code == 2 and out == "" and "unrecognized arguments: --lamb" in err
    with pytest.raises(SystemExit):
        main(["map", "four_bar", "--grid", "O=0:1:3", "-o", "x.npz", "--work", "2"])
    assert "unrecognized arguments: --work" in capsys.readouterr().err


def test_the_parser_constants_are_the_librarys() -> None:
    from mechscrew.analysis.map.workspace import CHUNK
    from mechscrew.io.registry import DEFAULT_MODEL

    assert map_command.CHUNK == CHUNK and check_command.DEFAULT_MODEL == DEFAULT_MODEL


def test_the_sweep_s_default_location_tolerance_is_the_librarys() -> None:
    import inspect

    from mechscrew.analysis.sweep import sweep
    from mechscrew.cli import sweep as sweep_command
    from mechscrew.utils import LOCATION_TOL

    assert sweep_command.LOCATION_TOL == LOCATION_TOL == inspect.signature(sweep).parameters["location_tol"].default


def _project(tmp_path: Path, table: str) -> Path:
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "four_bar.urdf").write_text((MODELS / "four_bar.urdf").read_text())
    (tmp_path / "pyproject.toml").write_text(table)
    return tmp_path


def test_check_of_a_file_reads_the_projects_configuration(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    """As the pre-commit hook runs it: the entry's model options are the defaults, flags win."""
    monkeypatch.chdir(_project(tmp_path, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", '
                                         'lambda = 3, q = { O = 0.5 } }]\n'))
    (tmp_path / "sub").mkdir()

    def counts(*argv: str, folder: Path = tmp_path) -> tuple[int, float]:
        monkeypatch.chdir(folder)
        assert main(["check", *argv, "--format", "json"]) == 0
        data = json.loads(capsys.readouterr().out)
        return data["lambda"], data["configuration"]["O"]

    order, held = counts("robots/four_bar.urdf")
    assert order == 3 and held == pytest.approx(0.5)
    assert counts("robots/four_bar.urdf", "--lambda", "6", "--q", "O=0.7") == (6, pytest.approx(0.7))
    assert counts("robots/four_bar.urdf", "--isolated")[0] == 6
    assert counts("../robots/four_bar.urdf", folder=tmp_path / "sub")[0] == 3  # found above the folder
    assert counts("four_bar")[0] == 6  # a bundled model by name: no project file applies


def test_check_of_a_file_takes_the_projects_package_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    project = _project(tmp_path, '[tool.mechscrew]\npackage_paths = { bar_description = "pkg" }\n')
    (project / "pkg").mkdir()
    (project / "pkg" / "bar.xacro").write_text(XACRO.replace("$(arg length)", "2.5"))
    (project / "robots" / "top.urdf.xacro").write_text(
        '<robot name="top" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:include filename="$(find bar_description)/bar.xacro"/></robot>')
    monkeypatch.chdir(project)
    assert main(["check", "robots/top.urdf.xacro", "--isolated"]) == 2
    assert "bar_description" in capsys.readouterr().err
    assert main(["check", "robots/top.urdf.xacro", "--expect", "loops=1"]) == 0
