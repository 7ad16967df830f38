"""Ground contacts from sidecar files: tables, a quadruped and a humanoid on the ground."""

from __future__ import annotations

from pathlib import Path

import pytest

import mechscrew
from mechscrew.cli.main import main

from .conftest import MODELS, ROOT

DATA = ROOT / "tests" / "data"
CONTACTS = MODELS / "contacts"


@pytest.mark.parametrize(("kind", "f_n", "c_n"), [("point", 3, 1), ("point_friction", 0, 6)])
def test_table(kind: str, f_n: int, c_n: int) -> None:
    """A rigid table (6 freedoms) on four feet: frictionless, 4 normal constraints of which 3
    are independent; with friction, 12 constraints of which 6 are independent."""
    model = mechscrew.load(DATA / "table.urdf", contacts=DATA / f"table_{kind}.toml")
    assert [lp.role for lp in model.loops] == ["contact"] * 4
    analysis = mechscrew.analyse(model)
    c = analysis.local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle) == (f_n, c_n, 0)
    assert not analysis.singular


def test_table_names_the_indeterminate_normal_forces() -> None:
    model = mechscrew.load(DATA / "table.urdf", contacts=DATA / "table_point.toml")
    (stress,) = mechscrew.analyse(model).local.redundancies
    assert stress.description == ("contact FL normal force ↔ contact FR normal force ↔ contact HL normal force"
                                  " ↔ contact HR normal force")
    assert stress.kind == "force" and abs(abs(stress.axis.direction[2]) - 1.0) < 1e-12


def _robots() -> None:
    if mechscrew.robots_dir() is None:
        pytest.skip("example-robot-data is not installed")


def test_solo12_standing_with_friction() -> None:
    """Solo-12 (free-flyer + 12 joints) on four ball-jointed feet: F_N = 6, C_N = 0.

    Each leg has 3 joints and its foot 3 rotations: the four loops through the ground
    take 4 × 6 = 24 constraints from 18 + 12 = 30 freedoms, leaving the base's 6. With
    the 12 motors locked the robot is rigid, and 6 motors are redundant: they can
    squeeze the ground (internal forces) without moving anything.
    """
    _robots()
    analysis = mechscrew.analyse(mechscrew.load("solo12", contacts="solo12_stance.toml"))
    c = analysis.local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle, c.loops) == (6, 0, 0, 4)
    assert analysis.actuation is not None
    assert (analysis.actuation.remaining, analysis.actuation.redundant) == (0, 6)


def test_solo12_cli(capsys) -> None:
    _robots()
    assert main(["check", "solo12", "--contacts", str(CONTACTS / "solo12_stance.toml"),
                 "--expect", "net_freedom=6,redundant=0"]) == 0
    assert "actuation: redundant, 6 of 12 actuators" in capsys.readouterr().out


def test_humanoid_double_support() -> None:
    """TALOS with both soles welded to the ground: each leg (6 joints) closes a loop with
    the free-flyer; 12 independent constraints, none redundant."""
    _robots()
    model = mechscrew.load("talos", contacts="talos_double_support.toml")
    analysis = mechscrew.analyse(model)
    c = analysis.local.counts
    assert c.loops == 2
    assert c.net_freedom == model.tree.nv - 12
    assert c.redundant_constraints == 0


def test_flat_feet_on_a_rigid_table_are_redundant(tmp_path: Path) -> None:
    text = (DATA / "table_point.toml").read_text().replace('type = "point"', 'type = "flat_foot"')
    sidecar = tmp_path / "flat.toml"
    sidecar.write_text(text)
    c = mechscrew.analyse(mechscrew.load(DATA / "table.urdf", contacts=sidecar)).local.counts
    assert (c.net_freedom, c.redundant_constraints) == (0, 18)


def test_line_contact_rolls_about_its_edge(tmp_path: Path) -> None:
    sidecar = tmp_path / "line.toml"
    sidecar.write_text('[[contact]]\nlink = "leg_FL"\ntype = "line"\npoint = [0, 0, -0.7]\nedge = [1, 0, 0]\n')
    c = mechscrew.analyse(mechscrew.load(DATA / "table.urdf", contacts=sidecar)).local.counts
    assert (c.net_freedom, c.redundant_constraints) == (1, 0)


def test_sidecar_loop_closes_a_tree(tmp_path: Path) -> None:
    """A loop given in a sidecar file gives the same analysis as the same loop in the file."""
    text = (MODELS / "four_bar.urdf").read_text()
    start, end = text.index("  <loop"), text.index("</loop>") + len("</loop>")
    tree = tmp_path / "open_four_bar.urdf"
    tree.write_text(text[:start] + text[end:])
    sidecar = tmp_path / "loop.toml"
    sidecar.write_text('[[loop]]\nname = "B"\ntype = "revolute"\npredecessor = "coupler"\nsuccessor = "rocker"\n'
                       "xyz = [3.631675632008827, 1.6765834616485056, 0.0]\naxis = [0.0, 0.0, 1.0]\n")
    a = mechscrew.analyse(mechscrew.load(tree, contacts=sidecar)).local.counts
    b = mechscrew.analyse(mechscrew.load(MODELS / "four_bar.urdf")).local.counts
    assert a == b
