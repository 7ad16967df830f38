"""The HTML page: what it exposes equals the report, it is self-contained and escaped."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main
from mechscrew.view import html as view

from .conftest import MODELS

pytest.importorskip("meshcat", reason="the page needs the view extra (meshcat)")


def _root(text: str) -> dict[str, str]:
    match = re.search(r'<main id="mechscrew" ([^>]*)>', text)
    assert match is not None
    return dict(re.findall(r'([\w-]+)="([^"]*)"', match.group(1)))


@pytest.mark.parametrize(("stem", "redundancies", "idle"), [("four_bar", 3, 0), ("delta", 0, 6),
                                                             ("gough_stewart_6sps", 0, 6)])
def test_page_exposes_the_reports_counts(stem: str, redundancies: int, idle: int) -> None:
    model = urdf_ext.load(MODELS / f"{stem}.urdf")
    analysis = mechscrew.analyse(model)
    built = view.page(analysis, model)
    root = _root(built.html)
    assert int(root["data-redundancies"]) == redundancies == len(analysis.local.redundancies)
    assert int(root["data-idle-axes"]) == idle == analysis.local.counts.idle
    assert int(root["data-nodes"]) == len(model.bodies)
    assert int(root["data-edges"]) == len(model.tree_joints) + len(model.loops)
    assert int(root["data-redundant-constraints"]) == analysis.local.counts.redundant_constraints
    assert built.html.count("<li data-stress=") == redundancies


def test_page_is_self_contained() -> None:
    """No script, style or image is fetched: nothing has a src or href."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    text = view.page(mechscrew.analyse(model), model).html
    assert not re.search(r"<(script|img|link|iframe)[^>]*\s(src|href)=", text)
    assert "MeshCat" in text  # the viewer bundle is inlined


def test_names_are_escaped(tmp_path: Path) -> None:
    """A joint named like markup stays text: in the list, the graph and the scene data."""
    text = (MODELS / "four_bar.urdf").read_text().replace('name="B"', 'name="B&lt;/script&gt;&lt;b&gt;"')
    path = tmp_path / "odd.urdf"
    path.write_text(text)
    model = urdf_ext.load(path)
    page = view.page(mechscrew.analyse(model), model).html
    assert "</script><b>" not in page
    assert "B&lt;/script&gt;&lt;b&gt;" in page


def test_view_and_check_html_write_the_page(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "fb.html"
    assert main(["view", str(MODELS / "four_bar.urdf"), "-o", str(out)]) == 0
    assert "page written to" in capsys.readouterr().out
    assert _root(out.read_text())["data-redundancies"] == "3"
    other = tmp_path / "check.html"
    assert main(["check", str(MODELS / "four_bar.urdf"), "--html", str(other)]) == 0
    assert _root(other.read_text())["data-redundancies"] == "3"


def test_unwritable_page_is_refused_before_the_work(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["view", str(MODELS / "four_bar.urdf"), "-o", str(tmp_path / "no" / "x.html")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--output" in err[0]


def test_missing_viewer_bundle_is_one_line(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(view.importlib.util, "find_spec", lambda name: None)
    assert main(["view", str(MODELS / "four_bar.urdf"), "-o", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "mechscrew[view]" in err[0]
    assert not (tmp_path / "x.html").exists()


def test_near_decisions_are_listed_and_drawn(tmp_path: Path) -> None:
    """Cassie at --tolerance 1e-3: its two knee-spring triangles are near-freedoms (see
    test_near); the page lists both with their fixes, draws both at the joint each fix turns,
    and shows the counts within the tolerance (F_N 18, C_N 10) beside the counts here."""
    out = tmp_path / "cassie.html"
    assert main(["view", "cassie", "--tolerance", "1e-3", "-o", str(out)]) == 0
    text = out.read_text()
    root = _root(text)
    assert root["data-near"] == "2"
    assert text.count("<li data-near=") == 2 and "shin-spring-joint&#x27;s axis" in text
    assert "within the tolerance" in text and "Within 0.001 rad: F_N 18, C_N 10" in text
