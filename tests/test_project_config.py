"""[tool.mechscrew] and mechscrew.toml: entries, globs, options as check's arguments, one-line errors;
and the pre-commit hook that runs check on changed descriptions."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import pytest

from mechscrew.ci import project_config
from mechscrew.cli import main as cli
from mechscrew.cli.main import main
from urdf_ext import DescriptionError

from .conftest import MODELS, ROOT


def _write(folder: Path, text: str, name: str = "pyproject.toml") -> Path:
    (folder / "robots").mkdir(exist_ok=True)
    for model in ("four_bar", "five_bar"):
        (folder / "robots" / f"{model}.urdf").write_text((MODELS / f"{model}.urdf").read_text())
    path = folder / name
    path.write_text(text)
    return path


def test_find_prefers_mechscrew_toml_and_ignores_other_pyprojects(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    assert project_config.find(tmp_path) is None
    (tmp_path / "pyproject.toml").write_text("[tool.mechscrew]\nmodels = []\n")
    assert project_config.find(tmp_path) == tmp_path / "pyproject.toml"
    (tmp_path / "mechscrew.toml").write_text("models = []\n")
    assert project_config.find(tmp_path) == tmp_path / "mechscrew.toml"
    assert project_config.find(tmp_path / "robots", tmp_path) == tmp_path / "mechscrew.toml"


def test_entries_and_their_arguments(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    planar = ('{ model = "robots/four_bar.urdf", lambda = 3, q = { O = 0.25 }, expect = { C_N = 0, singular = false }, '
              'no_expect = true, close = true, floating = false, actuated = ["O"], args = { scale = 2 } }')
    file = _write(tmp_path, f"""
[tool.mechscrew]
package_paths = {{ robots_pkg = "robots" }}
models = [
    "robots/*.urdf",
    {planar},
    {{ model = "cassie", contacts = "solo12_stance.toml", name = "cassie standing" }},
]
""")
    config = project_config.read(file)
    assert config is not None
    assert [e.name for e in config.entries] == ["robots/five_bar.urdf", "robots/four_bar.urdf",
                                                "robots/four_bar.urdf[lambda=3]", "cassie standing"]
    planar = config.entries[2]
    assert planar.argv(config) == [
        "robots/four_bar.urdf", "--lambda", "3", "--q", "O=0.25", "--expect",
        "redundant_constraints=0,singular=false", "--no-expect", "--close", "--fixed", "--actuated", "O",
        "--arg", "scale:=2", "--package-path", f"robots_pkg={(tmp_path / 'robots').resolve()}"]
    # A name that is no file stays a name (a robot, a bundled sidecar).
    assert config.entries[3].model == "cassie" and config.entries[3].contacts == "solo12_stance.toml"
    with pytest.raises(DescriptionError, match="xacro arguments"):  # the file is no xacro: check refuses them
        cli.check_result(planar.argv(config))
    planar = replace(planar, args={})
    model, result = cli.check_result(planar.argv(config), name=planar.name, origin="x")
    assert result.met and result.analysis.local.counts.order == 3
    assert result.name == "robots/four_bar.urdf[lambda=3]"


def test_tolerance_reaches_check(tmp_path: Path) -> None:
    file = _write(tmp_path, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", '
                            'tolerance = [1e-3, 1e-4] }]\n')
    config = project_config.read(file)
    assert config is not None
    (entry,) = config.entries
    assert entry.tolerance == "0.001,0.0001"
    argv = entry.argv(config)
    assert argv[argv.index("--tolerance") + 1] == "0.001,0.0001"
    _, result = cli.check_result(argv, name=entry.name)
    assert result.analysis.near is not None and result.analysis.near.tolerance.angle == 1e-3


@pytest.mark.parametrize(("table", "message"), [
    ('models = "robots"', r"\[tool.mechscrew\] models: is not a list"),
    ("modles = []", r"\[tool.mechscrew\]: unknown key 'modles'"),
    ("models = [3]", r"models\[0\]: is neither a model nor a table"),
    ('models = [{ path = "x" }]', r"models\[0\]: unknown key 'path'"),
    ("models = [{ lambda = 3 }]", r"models\[0\]: has no model"),
    ('models = [{ model = "robots/four_bar.urdf", lambda = 4 }]', r"models\[0\] lambda: is 4; give 6"),
    ('models = [{ model = "robots/four_bar.urdf", lambda = "3" }]', r"models\[0\] lambda: is '3', not 6 or 3"),
    ('models = [{ model = "robots/four_bar.urdf", expect = { mobilty = 1 } }]', r"mobilty: is not a field"),
    ('models = [{ model = "robots/four_bar.urdf", expect = { idle = true } }]', r"expected an integer"),
    ('models = [{ model = "robots/four_bar.urdf", q = { O = "a" } }]', r"q.O: is 'a', not a number"),
    ('models = [{ model = "robots/four_bar.urdf", close = 1 }]', r"close: is 1, not true or false"),
    ('models = [{ model = "robots/*.urdf", name = "all" }]', r"name: names one test item but"),
    ('package_paths = { p = "missing" }', r"package_paths.p: missing is not a folder"),
    ("models = [", r"is not valid TOML"),
])
def test_errors_are_one_line(tmp_path: Path, table: str, message: str) -> None:
    file = _write(tmp_path, f"[tool.mechscrew]\n{table}\n")
    with pytest.raises(DescriptionError, match=message) as info:
        project_config.read(file)
    assert "\n" not in str(info.value) and str(info.value).startswith("pyproject.toml")


def test_pre_commit_hook_runs_check_on_descriptions(tmp_path: Path, capsys) -> None:
    yaml = pytest.importorskip("yaml")
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    assert hook["id"] == "mechscrew-check" and hook["pass_filenames"] is True
    files = re.compile(hook["files"])
    assert [bool(files.search(n)) for n in ("arm.urdf", "arm.urdf.xacro", "arm.sdf", "macros.xacro", "scene.xml",
                                            "setup.py")] == [True, True, True, False, False, False]
    command = hook["entry"].split()
    assert command[0] == "mechscrew"
    # What pre-commit runs on two changed files: one verdict each and the summary.
    assert main([*command[1:], str(MODELS / "four_bar.urdf"), str(MODELS / "five_bar.urdf")]) == 0
    assert "2 models: 2 ok" in capsys.readouterr().out


def test_package_paths_outside_the_repository_are_refused_unless_allowed(tmp_path: Path) -> None:
    """The configuration comes with a pull request: ``{ evil = "/" }`` would let xacro.load_yaml
    read /etc/passwd into a test failure. Only the command line allows a folder outside."""
    repo = tmp_path / "repo"
    repo.mkdir()
    (tmp_path / "shared").mkdir()
    (repo / "inside").symlink_to(tmp_path / "shared")  # a link out is outside too
    for folder in ("/", "..", "../shared", "inside"):
        file = _write(repo, f'[tool.mechscrew]\npackage_paths = {{ evil = "{folder}" }}\n')
        with pytest.raises(DescriptionError, match=r"package_paths.evil: .* is outside the configuration file's "
                                                   r"folder; .*--mechscrew-allow-package-path") as info:
            project_config.read(file)
        assert "\n" not in str(info.value)
    config = project_config.read(file, allow_packages=[tmp_path / "shared"])
    assert config is not None and config.package_paths == {"evil": str((tmp_path / "shared").resolve())}
    file = _write(repo, '[tool.mechscrew]\npackage_paths = { mine = "robots", here = "." }\n')
    config = project_config.read(file)
    assert config is not None and set(config.package_paths) == {"mine", "here"}


def test_trust_xacro_only_from_the_command_line(tmp_path: Path) -> None:
    file = _write(tmp_path, '[tool.mechscrew]\ntrust_xacro = true\nmodels = ["robots/four_bar.urdf"]\n')
    with pytest.raises(DescriptionError, match=r"trust_xacro: cannot be set in the configuration file.*"
                                               r"--mechscrew-trust-xacro"):
        project_config.read(file)
    file = _write(tmp_path, '[tool.mechscrew]\nmodels = ["robots/four_bar.urdf"]\n')
    config = project_config.read(file)
    assert config is not None and not config.trust_xacro
    assert "--trust-xacro" not in config.entries[0].argv(config)
    config = project_config.read(file, trust_xacro=True)
    assert config is not None and "--trust-xacro" in config.entries[0].argv(config)


def test_an_entry_is_the_request_check_builds_from_its_arguments(tmp_path: Path,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """The plugin's request of an entry and the command line's of the same options are one value."""
    from mechscrew.cli import check
    from mechscrew.cli.main import parser

    monkeypatch.chdir(tmp_path)
    file = _write(tmp_path, '[tool.mechscrew]\npackage_paths = { robots_pkg = "robots" }\nmodels = [\n'
                            '  { model = "robots/four_bar.urdf", lambda = 3, q = { O = 0.25 }, '
                            'tolerance = [1e-3, 1e-4], expect = { C_N = 0 }, no_expect = true, close = true, '
                            'floating = false, actuated = ["O"], args = { scale = 2 } },\n'
                            '  "robots/five_bar.urdf",\n]\n')
    config = project_config.read(file)
    assert config is not None
    for entry in config.entries:
        args = parser().parse_args(["check", *entry.argv(config)])
        built = check.request(args, entry.model, label=entry.name, origin=config.display)
        assert entry.request(config) == built
    planar = config.entries[0].request(config)
    assert planar.options.order == 3 and dict(planar.options.q) == {"O": 0.25} and planar.actuated == ("O",)
    assert planar.tolerance is not None and planar.tolerance.angle == 1e-3 and not planar.file_expect


def test_a_file_checked_alone_takes_its_first_entrys_options(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    file = _write(tmp_path, '[tool.mechscrew]\npackage_paths = { robots_pkg = "robots" }\nmodels = [\n'
                            '  { model = "robots/four_bar.urdf", lambda = 3 },\n  "robots/*.urdf",\n]\n')
    config = project_config.read(file)
    assert config is not None
    assert config.model_options(tmp_path / "robots" / "four_bar.urdf").order == 3
    five = config.model_options(Path("robots/five_bar.urdf"))
    assert five.order == 6 and dict(five.package_paths) == {"robots_pkg": str((tmp_path / "robots").resolve())}
    (tmp_path / "other.urdf").write_text("")
    alone = config.model_options(tmp_path / "other.urdf")
    assert alone.order == 6 and dict(alone.package_paths) == dict(five.package_paths)


def test_pre_commit_hook_reads_the_projects_configuration(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    """As ruff reads its own: run from the repository with changed files, the hook checks each at the
    λ its entry gives (the planar four-bar meets its λ = 3 expectation, C_N 0, only so)."""
    yaml = pytest.importorskip("yaml")
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    command = hook["entry"].split()[1:]
    monkeypatch.chdir(tmp_path)
    _write(tmp_path, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", lambda = 3 }]\n')
    assert main([*command, "robots/four_bar.urdf", "robots/five_bar.urdf", "--expect", "C_N=0",
                 "--format", "json"]) == 1
    reports = json.loads(capsys.readouterr().out)
    assert [(r["lambda"], r["redundant_constraints"]) for r in reports] == [(3, 0), (6, 3)]
