"""The shared URDF+ corpus (generalized_rbda, MIT) loads and analyses; xacro input works."""

from __future__ import annotations

from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main

from .conftest import MODELS, URDFPLUS

CORPUS = sorted(URDFPLUS.rglob("*.urdf")) if URDFPLUS.is_dir() else []


def test_corpus_present() -> None:
    if not CORPUS:
        pytest.skip(f"shared URDF+ corpus not found at {URDFPLUS}")
    assert len(CORPUS) >= 20


@pytest.mark.parametrize("path", CORPUS, ids=[str(p.relative_to(URDFPLUS)) for p in CORPUS])
def test_corpus_file_analyses(path) -> None:
    model = urdf_ext.load(path)
    analysis = mechscrew.analyse(model, close_reference=True, samples=2)
    counts = analysis.generic.counts
    assert counts.loops == len(model.loops)
    if not model.loops:
        assert analysis.local.counts.redundant_constraints == 0
        expected = model.tree.nv - len(model.couplings)
        assert analysis.local.counts.net_freedom == expected


def test_shared_four_bar_is_singular_at_zero(urdfplus_dir: Path, capsys) -> None:
    analysis = mechscrew.analyse(urdf_ext.load(urdfplus_dir / "four_bar.urdf"))
    assert analysis.singular
    assert analysis.local.counts.net_freedom == 2 and analysis.local.counts.redundant_constraints == 4
    assert analysis.generic.counts.mobility == 1 and analysis.generic.counts.redundant_constraints == 3
    assert main(["check", str(urdfplus_dir / "four_bar.urdf")]) == 0
    out = capsys.readouterr().out
    (line,) = [x for x in out.splitlines() if x.startswith("Singular pose")]
    assert line.startswith("Singular pose: F_N 2 here, 1 at nearby generic poses; C_N 4 here, 3 at nearby generic "
                           "poses; mobility 2 here, 1 at nearby generic poses (")
    assert "idle" not in line  # 0 on both sides


def test_shared_four_bar_declares_independent_joint(urdfplus_dir: Path) -> None:
    model = urdf_ext.load(urdfplus_dir / "four_bar.urdf")
    assert model.independent == {"joint1": True, "joint2": False, "joint3": False}


def test_mini_cheetah_rotors_are_couplings(urdfplus_dir: Path) -> None:
    model = urdf_ext.load(urdfplus_dir / "mini_cheetah.urdf")
    assert len(model.couplings) == 12
    analysis = mechscrew.analyse(model)
    assert analysis.local.counts.net_freedom == 6 + 12  # floating base and one freedom per leg joint


def test_six_bar_needs_close(urdfplus_dir: Path, capsys) -> None:
    path = str(urdfplus_dir / "six_bar.urdf")
    assert main(["check", path]) == 2
    assert "does not close" in capsys.readouterr().err
    # Both chains start at the origin: besides the 2 shape freedoms of the closed chain, the whole
    # linkage turns rigidly about the shared pivot. Everything but the ground moves, jointed to
    # the ground alone: an output, so mobility 3 and no idle freedom.
    assert main(["check", path, "--close", "--lambda", "3", "--expect", "net_freedom=3,idle=0,redundant=0"]) == 0


def test_q_override_closes_holding_the_joint() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    analysis = mechscrew.analyse(model, {"O": 1.2})
    assert abs(analysis.configuration["O"] - 1.2) < 1e-12
    assert analysis.closure_residual < 1e-9
    assert analysis.local.counts.net_freedom == 1


XACRO = """<?xml version="1.0"?>
<robot name="pendulum_bar" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="length" default="1.0"/>
  <xacro:property name="L" value="$(arg length)"/>
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <loop name="bearing" type="revolute">
    <predecessor link="base"><origin xyz="${L} 0 0"/></predecessor>
    <successor link="a"/>
    <axis xyz="1 0 0"/>
  </loop>
</robot>
"""


def test_xacro_with_arguments(tmp_path: Path, capsys) -> None:
    path = tmp_path / "bar.urdf.xacro"
    path.write_text(XACRO)
    model = urdf_ext.load(path, length="2.5")
    assert len(model.loops) == 1
    analysis = mechscrew.analyse(model)
    # A shaft on two coaxial bearings: 1 mobility, 5 redundant constraints.
    assert (analysis.local.counts.mobility, analysis.local.counts.redundant_constraints) == (1, 5)
    assert main(["check", str(path), "--arg", "length:=2.5", "--expect", "mobility=1,redundant=5"]) == 0


def test_loop_constraint_form_matches_loop_form(tmp_path: Path) -> None:
    text = (MODELS / "four_bar.urdf").read_text()
    start, end = text.index("  <loop "), text.index("</loop>") + len("</loop>")
    loop = text[start:end]
    pred = loop[loop.index("<origin", loop.index("<predecessor")):loop.index("</predecessor>")]
    succ = loop[loop.index("<origin", loop.index("<successor")):loop.index("</successor>")]
    old = (
        '  <loop_constraint name="B" type="revolute"><parent link="coupler"/><child link="rocker"/>'
        f"{pred.replace('<origin', '<parent_origin')}{succ.replace('<origin', '<child_origin')}"
        '<axis xyz="0 0 1"/></loop_constraint>'
    )
    path = tmp_path / "four_bar_old_form.urdf"
    path.write_text(text[:start] + old + text[end:])
    model = urdf_ext.load(path)
    assert [lp.name for lp in model.loops] == ["B"]
    counts = mechscrew.analyse(model).local.counts
    assert (counts.net_freedom, counts.redundant_constraints) == (1, 3)
