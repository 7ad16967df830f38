"""Glob patterns (mechscrew.io.patterns): glob's answers on plain trees, bounded on hostile ones."""

from __future__ import annotations

import glob
import os
import time
from pathlib import Path

import pytest

from mechscrew.ci.project_config import read
from mechscrew.cli.main import main
from mechscrew.exceptions import PatternError
from mechscrew.io import patterns as _glob
from mechscrew.io.registry import expand
from urdf_ext import DescriptionError

from .conftest import MODELS


def _tree(root: Path) -> Path:
    for name in ("robots/r.urdf", "robots/a/x.urdf", "robots/a/b/y.urdf", "robots/.hidden/z.urdf",
                 "robots/c/.w.urdf", "robots/c/v.xml", "top.urdf"):
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text((MODELS / "four_bar.urdf").read_text())
    return root


@pytest.mark.parametrize("pattern", ["robots/**/*.urdf", "**/*.urdf", "robots/*/*.urdf", "robots/*", "**", "robots/**",
                                     "robots/.*/*.urdf", "robots/[ab]/*.urdf", "./robots/*.urdf",
                                     "robots/**/b/*.urdf", "nothing/*.urdf", "robots/a/b/y.ur?"])
def test_the_answers_of_glob_on_a_tree_without_links(tmp_path: Path, pattern: str) -> None:
    root = _tree(tmp_path)
    assert _glob.matches(pattern, root) == sorted(glob.glob(pattern, root_dir=root, recursive=True))
    absolute = str(root / pattern)
    assert _glob.matches(absolute) == sorted(glob.glob(absolute, recursive=True))


def test_a_link_loop_is_not_followed(tmp_path: Path) -> None:
    """``robots/x -> .`` made ``robots/**/*.urdf`` match without end (256,000 matches in 20 s):
    folders reached through a wildcard are never entered through a link."""
    root = _tree(tmp_path)
    (root / "robots" / "x").symlink_to(".")
    (root / "robots" / "up").symlink_to("..")
    start = time.monotonic()
    found = _glob.matches("robots/**/*.urdf", root)
    assert time.monotonic() - start < 5
    assert found == ["robots/a/b/y.urdf", "robots/a/x.urdf", "robots/r.urdf"]
    assert _glob.matches("robots/x/*.urdf", root) == ["robots/x/r.urdf"]  # a link written out is followed


def test_matches_and_folders_are_bounded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    root = _tree(tmp_path)
    monkeypatch.setattr(_glob, "MAX_MATCHES", 2)
    with pytest.raises(PatternError, match=r"\*\*/\*\.urdf: matches more than 2 files; narrow the pattern"):
        _glob.matches("**/*.urdf", root)
    monkeypatch.setattr(_glob, "MAX_MATCHES", 100)
    monkeypatch.setattr(_glob, "MAX_FOLDERS", 2)
    with pytest.raises(PatternError, match="more than 2 folders"):
        _glob.matches("**/*.xml", root)


def test_check_stops_on_a_link_loop_in_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    root = _tree(tmp_path)
    for index in range(40):
        os.symlink(".", root / "robots" / f"loop{index}")
    monkeypatch.chdir(root)
    assert expand("robots/**/*.urdf") == ["robots/a/b/y.urdf", "robots/a/x.urdf", "robots/r.urdf"]
    monkeypatch.setattr(_glob, "MAX_MATCHES", 2)
    assert main(["check", "robots/**/*.urdf"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip().splitlines() == [
        "mechscrew: error: robots/**/*.urdf: matches more than 2 files; narrow the pattern, or split it into several"]


def test_a_configuration_glob_through_a_link_loop(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The pytest plugin's ``models = ["robots/**/*.urdf"]`` ran forever on ``robots/x -> .``."""
    root = _tree(tmp_path)
    (root / "robots" / "x").symlink_to(".")
    (root / "pyproject.toml").write_text('[tool.mechscrew]\nmodels = ["robots/**/*.urdf"]\n')
    config = read(root / "pyproject.toml")
    assert config is not None
    assert [e.name for e in config.entries] == ["robots/a/b/y.urdf", "robots/a/x.urdf", "robots/r.urdf"]
    monkeypatch.setattr(_glob, "MAX_MATCHES", 2)
    with pytest.raises(DescriptionError, match=r"models\[0\] model: robots/\*\*/\*\.urdf matches more than 2 files"):
        read(root / "pyproject.toml")
