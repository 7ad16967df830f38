"""urdf_ext._sdf_include: <include> resolved locally, confined to the allowed folders, bounded."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree

from urdf_ext import _sdf_include
from urdf_ext._sdf_frames import MODEL, Scope
from urdf_ext._sdf_include import MAX_INCLUDE_DEPTH, MAX_INCLUDES, load_include, search_path
from urdf_ext.exceptions import DescriptionError

MODEL_SDF = '<?xml version="1.0"?>\n<sdf version="{version}"><model name="{name}"><link name="l"/></model></sdf>\n'


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _include(body: str) -> etree._Element:
    return etree.fromstring(f"<world>\n<include>{body}</include>\n</world>")[0]


def _scope(folder: Path) -> Scope:
    return Scope("", MODEL, (1, 9), str(folder / "world.sdf"), folder)


@pytest.fixture(autouse=True)
def _no_search_path(monkeypatch: pytest.MonkeyPatch) -> None:
    for variable in _sdf_include.SEARCH_PATH_VARIABLES:
        monkeypatch.delenv(variable, raising=False)


def test_model_uri_finds_the_folder_next_to_the_file_and_the_file_model_config_names(tmp_path: Path) -> None:
    target = _write(tmp_path / "arm" / "arm.sdf", MODEL_SDF.format(version="1.4", name="arm"))
    _write(tmp_path / "arm" / "model.config", "<model><name>arm</name><sdf version='1.4'>arm.sdf</sdf></model>")
    model, scope = load_include(_include("<uri>model://arm</uri>"), _scope(tmp_path), [tmp_path], 0, [0])
    assert model.get("name") == "arm"
    # the included model keeps its own file's version, path and folder; the prefix comes later
    assert scope == Scope("", MODEL, (1, 4), str(target), target.parent)


def test_a_model_folder_without_model_config_gives_model_sdf(tmp_path: Path) -> None:
    target = _write(tmp_path / "arm" / "model.sdf", MODEL_SDF.format(version="1.9", name="plain"))
    model, scope = load_include(_include("<uri>model://arm</uri>"), _scope(tmp_path), [tmp_path], 0, [0])
    assert (model.get("name"), scope.path) == ("plain", str(target))


def test_model_uris_are_looked_up_on_the_search_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    shelf = tmp_path / "shelf"
    _write(shelf / "arm" / "model.sdf", MODEL_SDF.format(version="1.9", name="from_shelf"))
    monkeypatch.setenv("SDF_PATH", f"{shelf}:{shelf}/../shelf")
    monkeypatch.setenv("GZ_SIM_RESOURCE_PATH", str(tmp_path / "other"))
    assert search_path() == [str(shelf.resolve()), str((tmp_path / "other").resolve())]
    world = tmp_path / "worlds"
    model, _ = load_include(_include("<uri>model://arm</uri>"), _scope(world), [world, shelf], 0, [0])
    assert model.get("name") == "from_shelf"


def test_relative_and_file_uris(tmp_path: Path) -> None:
    _write(tmp_path / "parts" / "p.sdf", MODEL_SDF.format(version="1.9", name="p"))
    for uri in ("parts/p.sdf", f"file://{tmp_path}/parts/p.sdf"):
        model, _ = load_include(_include(f"<uri>{uri}</uri>"), _scope(tmp_path), [tmp_path], 0, [0])
        assert model.get("name") == "p"


def test_a_file_outside_the_allowed_folders_is_answered_as_missing(tmp_path: Path) -> None:
    _write(tmp_path / "secret" / "s.sdf", MODEL_SDF.format(version="1.9", name="s"))
    world = tmp_path / "world"
    missing = _include("<uri>../secret/nothing.sdf</uri>")
    outside = _include("<uri>../secret/s.sdf</uri>")
    messages = []
    for include in (missing, outside):
        with pytest.raises(DescriptionError) as err:
            load_include(include, _scope(world), [world], 0, [0])
        assert err.value.path == str(world / "world.sdf") and err.value.line == 2
        assert "resolves to no file in the allowed folders" in err.value.problem
        assert "files outside the allowed folders are never read" in err.value.fix
        messages.append(err.value.problem.replace("nothing.sdf", "s.sdf"))
    assert messages[0] == messages[1]  # whether the file exists or not


def test_a_model_uri_whose_folder_is_outside_is_never_looked_at(tmp_path: Path,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    shelf = tmp_path / "shelf"
    _write(shelf / "arm" / "model.sdf", MODEL_SDF.format(version="1.9", name="arm"))
    monkeypatch.setenv("SDF_PATH", str(shelf))
    world = tmp_path / "world"
    with pytest.raises(DescriptionError, match="'model://arm' resolves to no file in the allowed folders"):
        load_include(_include("<uri>model://arm</uri>"), _scope(world), [world], 0, [0])


@pytest.mark.parametrize(("body", "problem"), [
    ("<uri>https://fuel.gazebosim.org/arm</uri>", "which is on a network (https://); mechscrew never downloads"),
    ("", "has no <uri>"),
    ("<uri>a.sdf</uri><merge>true</merge>", "merge-includes are not supported"),
    ("<uri>a.sdf</uri><placement_frame>l</placement_frame>", "<placement_frame> is not supported"),
])
def test_refused_includes_name_the_include_and_its_line(tmp_path: Path, body: str, problem: str) -> None:
    with pytest.raises(DescriptionError) as err:
        load_include(_include(body), _scope(tmp_path), [tmp_path], 0, [0])
    assert problem in err.value.problem and err.value.line == 2
    assert err.value.element.startswith("<include")


def test_depth_and_number_of_includes_are_bounded(tmp_path: Path) -> None:
    _write(tmp_path / "a.sdf", MODEL_SDF.format(version="1.9", name="a"))
    include = _include("<uri>a.sdf</uri>")
    with pytest.raises(DescriptionError, match=f"includes nest more than {MAX_INCLUDE_DEPTH} deep"):
        load_include(include, _scope(tmp_path), [tmp_path], MAX_INCLUDE_DEPTH, [0])
    count = [MAX_INCLUDES - 1]
    load_include(include, _scope(tmp_path), [tmp_path], 0, count)
    with pytest.raises(DescriptionError, match=f"is include number {MAX_INCLUDES + 1}; at most {MAX_INCLUDES}"):
        load_include(include, _scope(tmp_path), [tmp_path], 0, count)


def test_an_included_file_must_hold_one_sdformat_model(tmp_path: Path) -> None:
    _write(tmp_path / "robot.urdf", '<robot name="r"/>')
    _write(tmp_path / "two.sdf", '<sdf version="1.9"><model name="a"/><model name="b"/></sdf>')
    with pytest.raises(DescriptionError, match="included file is not SDFormat") as err:
        load_include(_include("<uri>robot.urdf</uri>"), _scope(tmp_path), [tmp_path], 0, [0])
    assert err.value.path == str(tmp_path / "robot.urdf") and err.value.element == "<robot>"
    with pytest.raises(DescriptionError, match="included file has 2 <model> elements") as err:
        load_include(_include("<uri>two.sdf</uri>"), _scope(tmp_path), [tmp_path], 0, [0])
    assert err.value.fix == "include a file with exactly one <model>"
