"""Every example-robot-data robot loads by name and analyses."""

from __future__ import annotations

import glob

import pytest

import mechscrew
from mechscrew.cli import main

ROBOTS_DIR = mechscrew.robots_dir()
NAMES = sorted(mechscrew.ROBOTS)
CLOSED = {name for name in NAMES if name.startswith("cassie")}


def test_example_robot_data_is_installed() -> None:
    assert ROBOTS_DIR is not None, "example-robot-data is a dependency: its robots must be found"


def test_every_description_file_has_a_name() -> None:
    assert ROBOTS_DIR is not None
    files = {p[len(str(ROBOTS_DIR)) + 1:] for p in glob.glob(f"{ROBOTS_DIR}/*/*/*.urdf") + glob.glob(
        f"{ROBOTS_DIR}/*/*/*.sdf")}
    named = {robot.path for robot in mechscrew.ROBOTS.values()}
    # ur_description/urdf/ur3.urdf is an empty xacro leftover (no <link>), not a robot.
    assert files - named == {"ur_description/urdf/ur3.urdf"}


@pytest.mark.parametrize("name", NAMES)
def test_robot_by_name(name: str) -> None:
    """Tree robots: no redundancy; net freedom = freedoms − couplings (mimic joints).

    Some trees have idle freedoms: a link between two ball joints (human) or two coaxial
    revolutes can spin while everything else stays.
    """
    model = mechscrew.load(name)
    analysis = mechscrew.analyse(model, samples=1)
    c = analysis.local.counts
    if name in CLOSED:
        assert c.loops >= 4
        return
    assert c.loops == 0
    assert c.redundant_constraints == 0
    assert c.net_freedom == model.tree.nv - len(model.couplings)
    assert c.mobility == c.net_freedom - c.idle


def test_robots_command_lists_loops(capsys) -> None:
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert set(rows) == set(NAMES)
    assert rows["cassie"][4] == "6" and rows["cassie_v2"][4] == "4" and rows["panda"][4] == "0"
