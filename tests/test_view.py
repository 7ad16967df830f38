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


def test_tolerance_column_and_selection_hint_only_where_they_apply() -> None:
    """The four-bar without a tolerance: no "within the tolerance" column nor line; with one given,
    both. The delta (no self-stress): "none" and no hint about selecting one; the four-bar has it."""
    from mechscrew.analysis.tolerance import DesignTolerance

    four_bar = urdf_ext.load(MODELS / "four_bar.urdf")
    bare = view.page(mechscrew.analyse(four_bar), four_bar).html
    assert "within the tolerance" not in bare and "Within " not in bare
    given = view.page(mechscrew.analyse(four_bar, tolerance=DesignTolerance(1e-3)), four_bar).html
    assert "<th>within the tolerance</th>" in given and "Within 0.001 rad" in given
    assert "Select one" in bare
    delta = urdf_ext.load(MODELS / "delta.urdf")
    text = view.page(mechscrew.analyse(delta), delta).html
    section = text.split("Redundant constraints (self-stresses)</h2>")[1].split("<h2>")[0]
    assert "<p>none</p>" in section and "Select one" not in section


def test_the_3d_view_names_every_joint_and_link() -> None:
    """The marks the page names on hover: each joint (type, whether it closes a loop) and each link,
    at its joint's centre or its link's hub; the four-bar's loop joint is B."""
    import json

    model = urdf_ext.load(MODELS / "four_bar.urdf")
    text = view.page(mechscrew.analyse(model), model).html
    marks = json.loads(text.split('<script id="scene-marks" type="application/json">')[1].split("</script>")[0])
    joints = {m["name"]: m for m in marks if m["kind"] == "joint"}
    assert sorted(joints) == sorted(model.joint_names)
    assert [name for name, m in joints.items() if m["loop"]] == [lp.name for lp in model.loops]
    assert sorted(m["name"] for m in marks if m["kind"] == "link") == sorted(b.name for b in model.bodies)
