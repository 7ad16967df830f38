"""Every example-robot-data robot loads by name and analyses."""

from __future__ import annotations

import glob

import pytest

import mechscrew
from mechscrew.cli.main import main

ROBOTS_DIR = mechscrew.robots_dir()
NAMES = sorted(mechscrew.ROBOTS)
CLOSED = {name for name in NAMES if name.startswith("cassie")}
#: (F_N, C_N, idle, mobility) of the Cassie files at their reference poses.
CLOSED_COUNTS = {"cassie": (16, 8, 0, 16), "cassie_reduced": (11, 0, 0, 11), "cassie_simple": (11, 0, 0, 11),
                 "cassie_v2": (18, 2, 0, 18), "cassie_wo_gearbox_spring": (13, 2, 0, 13)}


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
    """Tree robots: no redundancy; net freedom = freedoms − couplings (mimic joints); no idle
    freedom (every part of an open tree hangs from the rest through one joint), so mobility =
    F_N, whatever the home pose lines up (iiwa's, Panda's and PR2's straight arms, TIAGo's).
    Cassie's files: the counts the README documents."""
    model = mechscrew.load(name)
    analysis = mechscrew.analyse(model, samples=1)
    c = analysis.local.counts
    if name in CLOSED:
        assert c.loops >= 4
        assert (c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == CLOSED_COUNTS[name]
        return
    assert c.loops == 0
    assert c.redundant_constraints == 0
    assert c.net_freedom == model.tree.nv - len(model.couplings)
    assert c.idle == 0 and c.mobility == c.net_freedom
    assert not analysis.singular


@pytest.mark.slow
def test_robots_command_lists_loops(capsys) -> None:
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert set(rows) == set(NAMES)
    assert rows["cassie"][4] == "6" and rows["cassie_v2"][4] == "4" and rows["panda"][4] == "0"
