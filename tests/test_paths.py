"""Files named to the user: as given, model:NAME, robot:NAME, relative to the working folder, never absolute."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from mechscrew import bundled_models, installed_robots, load, robots_dir
from mechscrew.io import names as _paths


def test_bundled_models_and_robots_by_name() -> None:
    four_bar = bundled_models()["four_bar"]
    assert _paths.scrub(f"{four_bar}:12: <joint>") == "model:four_bar:12: <joint>"
    assert _paths.scrub(f"source {four_bar.resolve()})") == "source model:four_bar)"
    assert _paths.scrub(f"{four_bar.parent / 'contacts' / 'x.toml'}") == "model:contacts/x.toml"
    robots = installed_robots()
    if robots:
        _, cassie = robots["cassie"]
        assert _paths.scrub(f'"{cassie}"') == '"robot:cassie"'
        folder = robots_dir()
        assert folder is not None
        assert _paths.scrub(str(folder / "cassie_description" / "meshes" / "a.stl")) == \
            "example-robot-data:cassie_description/meshes/a.stl"


def test_working_folder_home_and_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert _paths.scrub(f"{tmp_path}/robots/arm.urdf: bad") == "robots/arm.urdf: bad"
    assert _paths.scrub(f"in {tmp_path}.") == "in .."
    assert _paths.scrub(f"{tmp_path}-other/x") == f"{tmp_path}-other/x"  # another folder, not the working one
    home = os.path.expanduser("~")
    if home not in (str(tmp_path), "/") and not str(tmp_path).startswith(home):
        assert _paths.scrub(f"{home}/robots/a.urdf") == "~/robots/a.urdf"
    assert "site-packages:" in _paths.scrub(f"{[p for p in sys.path if p.endswith('site-packages')][0]}/x/y.py")
    assert _paths.scrub("mechscrew.report/1, 0.5 m/rad") == "mechscrew.report/1, 0.5 m/rad"


def test_folders_the_user_named(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    work, other = tmp_path / "work", tmp_path / "elsewhere"
    work.mkdir()
    other.mkdir()
    monkeypatch.chdir(work)
    naming = _paths.Naming()
    naming.alias(other, "../elsewhere")
    assert naming.scrub(f"{other}/part.xacro:3: <link>") == "../elsewhere/part.xacro:3: <link>"
    assert _paths.scrub(f"{other}/part.xacro") != "../elsewhere/part.xacro"  # only in that naming


def test_a_loaded_model_names_its_source_as_given(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "fb.urdf").write_text(bundled_models()["four_bar"].read_text())
    monkeypatch.chdir(tmp_path)
    assert load("sub/fb.urdf").source == "sub/fb.urdf"
    assert load("four_bar").source == "model:four_bar"
    if installed_robots():
        assert load("ur5").source == "robot:ur5"


def test_an_absolute_path_the_user_wrote_is_shown_as_written() -> None:
    """In the naming the caller passes to load; nothing is remembered anywhere else."""
    four_bar = str(bundled_models()["four_bar"])
    naming = _paths.Naming()
    assert load(four_bar, naming=naming).source == four_bar
    assert naming.scrub(f"{four_bar}: 1 mobility") == f"{four_bar}: 1 mobility"
    assert load(four_bar).source == four_bar
    assert _paths.scrub(f"{four_bar}: 1 mobility") == "model:four_bar: 1 mobility"  # no table filled by load


def test_a_closing_tag_is_no_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """Working in a folder named like a tag (/code, /b, common in containers): markup keeps its
    text, and a path under the folder is still named relative to it."""
    for folder, tag in (("/code", "code"), ("/b", "b")):
        monkeypatch.setattr(os, "getcwd", lambda folder=folder: folder)
        text = f"<p>Run <{tag}>x</{tag}></p>; read {folder}/models/a.urdf"
        assert _paths.scrub(text) == f"<p>Run <{tag}>x</{tag}></p>; read models/a.urdf"
