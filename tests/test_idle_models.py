"""Idle freedoms on issue 9's reference cases, and the invariance of the idle count.

The definition: an idle freedom is a motion in the null space of M_N in which one connected
group G of links moves as a single rigid body (every joint inside G still), every link
outside G is still, the ground (the root link) is never in G, and G is jointed to at least
two distinct links outside G. A group jointed to one link only moves as an output: its
motion is mobility. idle = dimension of the span of all such motions; mobility = F_N − idle.

Every expected tuple below is (F_N, C_N, idle, mobility), derived by hand (the Grübler count
M = 6(n − j − 1) + F, then the motions) in the comment next to it and in the generator's
docstring in ``models/_generate.py``; none was copied from mechscrew. The variants write the
same mechanism in millimetres, in another world frame, under other names, in another element
order and with another spanning tree (``chords``), and must give the same tuple. A different
root is a kinematic inversion (another link fixed), which keeps F_N and C_N but may change
idle: those cases have their own derived tuples.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from urdf_ext.writer import MechanismSpec, to_urdfplus

from ._builders import braced_sps
from ._variants import moved, renamed, rigid_motion, scaled, shuffled_text
from .conftest import MODELS

sys.path.insert(0, str(MODELS))
import _generate  # noqa: E402

SPECS = {s.name: s for s in _generate.all_specs()}

EXPECTED: dict[str, tuple[int, int, int, int]] = {
    # n 14, j 18, l 5, F 42, M 12. Platform 6 + one spin per S–P–S leg (cylinder and piston
    # together about b–p, the P still). m = 30 = 6l.
    "gough_stewart_6sps": (12, 0, 6, 6),
    # Delta, 4S parallelograms: n 11, j 15, l 5, F 39, M 9. Platform translates (3), each of
    # the 6 rods spins about its axis between its arm and the platform. m = 30 = 6l.
    "delta": (9, 0, 6, 3),
    # n 4, j 4, l 1, F 8, M 2. Crank motion + coupler spin about S1–S2. m = 6.
    "rssr": (2, 0, 1, 1),
    # as the RSSR, the slider's P in place of the rocker's R: coupler spin about S1–S2.
    "rssp": (2, 0, 1, 1),
    # n 14, j 18, l 5, F 42, M 12: as the 6-SPS, each S–R–S leg's two links turn, knee
    # still, about the line through its two S centres.
    "srs_legs": (12, 0, 6, 6),
    # Shafts jointed to the ground only: their turn about x is mobility.
    # 2S: F 6, M 0, the common twist is the turn about x: F_N 1, m 5, C_N 6 − 5 = 1.
    "shaft_2s": (1, 1, 0, 1),
    # 3S: F 9, l 2, M −3, F_N 1, m 8, C_N 12 − 8 = 4.
    "shaft_3s": (1, 4, 0, 1),
    # S + sphere-in-cylinder: F 7, M 1, F_N 1, m 6, C_N 0.
    "shaft_s_sc": (1, 0, 0, 1),
    # One seat on 3 frictionless points: F 15, l 2, M 3; x, y slides and z spin: F_N 3, m 12.
    "stool_point_feet": (3, 0, 0, 3),
    # 4 frictionless points: F 20, l 3, M 2; F_N 3, m 17, C_N 18 − 17 = 1 (the wobbly table).
    "table_point_feet": (3, 1, 0, 3),
    # 3 balls in parallel vees, 6 points: F 30, l 5, M 0. The slide along the vees; contact
    # wrenches of rank 5 of 6: C_N 1, F_N 1.
    "kinematic_coupling_parallel_vees": (1, 1, 0, 1),
    # S–R–R–S arm gripping the ground: F 8, l 1, M 2, m 6. Upper arm between the shoulder's
    # last revolute and the coaxial humeral R: idle 1. The whole arm about shoulder–hand:
    # jointed to the ground only, mobility 1.
    "human_shoulder": (2, 0, 1, 1),
    # Skewed Hooke's coupling (cross at 75°), a spherical four-bar: F 4, M −2, m 3, F_N 1,
    # C_N 6 − 3 = 3; neither yoke's shaft axis lies in the cross's plane of axes.
    "hooke_skew": (1, 3, 0, 1),
    # 12R + 2 welds, l 1, F 12, M 6, m 6. Symmetric stance: hip-pitch, knee and ankle-pitch
    # axes of the two legs coaxial in pairs, so the pelvis group turns about each common line
    # with the two legs' next links still: idle 3 here (0 off this pose).
    "humanoid_double_support": (6, 0, 0, 6),
    # 12R + 4S, l 3, F 24, M 6, m 18: the trunk's 6 freedoms, no link or group turns alone.
    "quadruped_point_feet": (6, 0, 0, 6),
}

#: Loop joints forced for another spanning tree (each set leaves a spanning tree of the rest).
CHORDS: dict[str, list[str]] = {
    "gough_stewart_6sps": ["S0", "SB1", "SB2", "SB3", "SB4"],  # base S's as spherical loops
    "delta": ["E0a", "E1a", "E2a", "B0b", "B1b"],
    "rssr": ["R2"],  # both S's in the tree, a revolute loop
    "rssp": ["R"],  # both S's in the tree (folded), the crank a revolute loop
    "shaft_3s": ["bearing0", "bearing1"],
    "shaft_s_sc": ["bearing0"],  # the sphere-in-cylinder in the tree
    "hooke_skew": ["Rb"],  # the skewed universal in the tree (two revolutes, folded)
}

INVARIANT = sorted(CHORDS)


def _counts(path: Path) -> tuple[int, int, int, int]:
    c = mechscrew.analyse(urdf_ext.load(path)).local.counts
    return c.net_freedom, c.redundant_constraints, c.idle, c.mobility




def _renamed(spec: MechanismSpec) -> dict[str, str]:
    return {n: f"x{i}_{n[::-1]}" for i, n in enumerate([*spec.links, *(j.name for j in spec.joints)])}


def _variant(spec: MechanismSpec, variant: str) -> str:
    """``spec`` written in one of :data:`VARIANTS`."""
    if variant == "order":
        return shuffled_text(spec, 11)
    if variant == "tree":
        return to_urdfplus(spec, chords=CHORDS[spec.name])
    return to_urdfplus({
        "mm": lambda: scaled(spec, 1000.0),
        "frame": lambda: moved(spec, rigid_motion(5)),
        "mm_and_frame": lambda: moved(scaled(spec, 1000.0), rigid_motion(6)),
        "names": lambda: renamed(spec, _renamed(spec)),
    }[variant]())


def _write(tmp_path: Path, spec: MechanismSpec, tag: str, text: str) -> Path:
    path = tmp_path / f"{spec.name}-{tag}.urdf"
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_reference_file(name: str) -> None:
    assert _counts(MODELS / f"{name}.urdf") == EXPECTED[name]


VARIANTS = ["mm", "frame", "mm_and_frame", "names", "order", "tree"]


@pytest.mark.parametrize(("name", "variant"), [(n, v) for n in INVARIANT for v in VARIANTS],
                         ids=[f"{n}-{v}" for n in INVARIANT for v in VARIANTS])
def test_idle_count_invariant(name: str, variant: str, tmp_path: Path) -> None:
    spec = SPECS[name]
    assert _counts(_write(tmp_path, spec, variant, _variant(spec, variant))) == EXPECTED[name]


INVERSIONS = [
    # RSSR with the coupler fixed: crank, old ground and rocker form a chain between the two S's
    # that turns about S1–S2 jointed to the coupler only: an output. No R axis passes through
    # an S centre, so nothing turns alone: idle 0, mobility 2.
    ("rssr", "coupler", (2, 0, 0, 2)),
    # RSSR with the crank fixed: the coupler is still between two moving links: idle 1.
    ("rssr", "crank", (2, 0, 1, 1)),
    # Delta with rod 0a fixed: the other 5 rods spin between their arm and the platform (idle
    # 5); everything else turns about rod 0a's axis, jointed to rod 0a only: mobility 3 + 1.
    ("delta", "rod0a", (9, 0, 5, 4)),
    # 6-SPS with the platform fixed: the same six leg spins, between the platform and the base.
    ("gough_stewart_6sps", "platform", (12, 0, 6, 6)),
]


@pytest.mark.parametrize(("name", "root", "expected"), INVERSIONS, ids=[f"{n}-{r}" for n, r, _ in INVERSIONS])
def test_inversion(name: str, root: str, expected: tuple[int, int, int, int], tmp_path: Path) -> None:
    spec = SPECS[name]
    assert _counts(_write(tmp_path, spec, f"root-{root}", to_urdfplus(spec, root=root))) == expected


def test_rssp_unfolded_gimbal_has_no_idle_spin(tmp_path: Path) -> None:
    """The same RSSP with mass on the two links inside the tree S: they are bodies, not joint
    internals, so nothing folds; the coupler's spin turns them at different rates, no group
    moves rigidly, and by the definition the spin is mobility: F_N 2, idle 0, mobility 2."""
    inertial = ('<inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>'
                "</inertial>")
    text = to_urdfplus(SPECS["rssp"])
    for link in ("S1__0", "S1__1"):
        assert f'<link name="{link}"/>' in text
        text = text.replace(f'<link name="{link}"/>', f'<link name="{link}">{inertial}</link>')
    path = tmp_path / "rssp_gimbal.urdf"
    path.write_text(text)
    assert _counts(path) == (2, 0, 0, 2)


#: Mechanisms whose tree holds balls (three revolutes through massless links) or point
#: contacts (two slides, then three revolutes, through massless links), with their
#: redundancies: the 6-SPS, the RSSP, the stool (a seat on three point contacts), the table
#: on four and the shaft in two balls (C_N 1).
CONTINUOUS = ["gough_stewart_6sps", "rssp", "stool_point_feet", "table_point_feet", "shaft_2s"]


def _everything(path: Path) -> tuple[object, ...]:
    """Tree joints (name, kind, freedoms), the counts, the joints of every redundancy and the
    links of every idle freedom, of a file analysed at its reference pose."""
    model = urdf_ext.load(path)
    local = mechscrew.analyse(model).local
    c = local.counts
    return ([(tj.name, tj.kind, tj.freedom_names) for tj in model.tree_joints],
            (c.net_freedom, c.redundant_constraints, c.idle, c.mobility),
            sorted(tuple(sorted(r.joints)) for r in local.redundancies), sorted(i.link for i in local.idle_freedoms))


@pytest.mark.parametrize("name", CONTINUOUS)
def test_continuous_joints_fold_as_revolute_ones(name: str, tmp_path: Path) -> None:
    """Every revolute of the tree written as URDF ``continuous`` (Pinocchio's unbounded
    revolute: two coordinates for one freedom) folds as ``revolute`` does: the same tree
    joints, F_N, C_N, idle, mobility, redundancy joints and idle links, and the expected
    tuple (6-SPS: F_N 12, idle 6, mobility 6; RSSP: mobility 1, idle 1). Unfolded, the
    6-SPS gave mobility 12 and idle 0, the RSSP 2 and 0, the stool an idle top."""
    spec = SPECS[name]
    revolute = _write(tmp_path, spec, "revolute", to_urdfplus(spec))
    continuous = _write(tmp_path, spec, "continuous", to_urdfplus(spec, continuous=True))
    assert 'type="continuous"' in continuous.read_text() and 'type="continuous"' not in revolute.read_text()
    model = urdf_ext.load(continuous)
    assert model.tree.nq > model.tree.nv  # the continuous joints' (cos, sin) coordinates
    assert not [b.name for b in model.bodies if "__" in b.name]  # the writer's dummy links are joint internals
    both = _everything(continuous)
    assert both == _everything(revolute)
    assert both[1] == EXPECTED[name]


def test_skewed_universal_reads() -> None:
    model = urdf_ext.load(MODELS / "hooke_skew.urdf")
    (loop,) = model.loops
    assert loop.kind == "universal" and loop.axis2 is not None
    angle = math.degrees(math.acos(float(np.dot(loop.axis, loop.axis2))))
    assert abs(angle - 75.0) < 1e-9


def _human() -> Path:
    robots = mechscrew.robots_dir()
    if robots is None:
        pytest.skip("example-robot-data is not installed")
    return Path(robots) / "human_description" / "robots" / "human.urdf"


def test_human_model() -> None:
    """example-robot-data's ``human`` (36 revolutes, ball joints as three revolutes through
    massless ``*_virtual`` links), pelvis fixed (the root link is the ground), at q = 0.

    A tree: l 0, F_N = F = 36, C_N 0, and no idle freedom: every part of an open tree hangs
    from the rest through one joint. At this pose the straight elbows put each shoulder's last
    revolute and the elbow's second on the humerus line, and two ball centres line up with the
    spine, but those are motions of the pose (rule d), and parts that hang from a group alone
    move with it (rule c). mobility 36.
    """
    assert _counts(_human()) == (36, 0, 0, 36)


def _spec_counts(tmp_path: Path, spec: MechanismSpec, **kwargs) -> tuple[int, int, int, int]:
    return _counts(_write(tmp_path, spec, "case", to_urdfplus(spec, **kwargs)))


def test_braced_sps_leg_keeps_its_spin(tmp_path: Path) -> None:
    """An S–P–S leg (cylinder, piston) from the ground to a top on a slide along the leg's axis,
    braced by a third ball on the cylinder, centred on the axis, to a brace on another slide
    along that axis. The brace holds the cylinder's axis on z; the group {cylinder, piston} is
    jointed to three links (ground, top, brace), its three ball centres collinear: it spins
    about z (idle). The top and the piston slide together (mobility). n 5, j 6, l 2, F 12,
    M 0; F_N 2, m 10, C_N 12 − 10 = 2; idle 1, mobility 1."""
    spec = braced_sps()
    assert _spec_counts(tmp_path, spec) == (2, 2, 1, 1)


def test_plate_lifted_by_two_scara_quills_is_mobility(tmp_path: Path) -> None:
    """A plate welded to the quills of two SCARA arms (R, R, P along z each). In the plane the
    arms and the plate are a four-bar (1 freedom); the plate with both quills translates along
    their parallel slides (1): that translation is output motion, never idle (rule e).
    n 8, j 8, l 1, F 6; F_N 2, m 4, C_N 6 − 4 = 2; idle 0, mobility 2."""
    from urdf_ext.writer import JointSpec

    z = (0.0, 0.0, 1.0)
    joints = []
    for side, base, elbow, quill in (("a", (0.0, 0.0, 0.0), (0.3, 0.9, 0.0), (0.8, 1.7, 0.0)),
                                     ("b", (2.0, 0.0, 0.0), (1.6, 1.0, 0.0), (1.5, 1.9, 0.0))):
        joints += [JointSpec(f"R1{side}", "revolute", "ground", f"upper_{side}", base, z),
                   JointSpec(f"R2{side}", "revolute", f"upper_{side}", f"fore_{side}", elbow, z),
                   JointSpec(f"P{side}", "prismatic", f"fore_{side}", f"quill_{side}", quill, z),
                   JointSpec(f"weld_{side}", "fixed", f"quill_{side}", "plate", (quill[0], quill[1], -0.4))]
    links = ("ground", "upper_a", "fore_a", "quill_a", "upper_b", "fore_b", "quill_b", "plate")
    assert _spec_counts(tmp_path, MechanismSpec("scara_plate", links, tuple(joints))) == (2, 2, 0, 2)


def test_spindle_screwing_through_two_nuts_is_mobility(tmp_path: Path) -> None:
    """A spindle through two nuts of equal lead on one axis, each nut welded to the ground: it
    screws (a helical motion), which is output motion, not idle (rule e). The spindle hangs on a
    free joint in the tree (it constrains nothing; the nuts are the loops). n 4, j 5, l 2, F 8;
    F_N 1, m 7, C_N 12 − 7 = 5; idle 0, mobility 1."""
    from urdf_ext.writer import JointSpec

    x = (1.0, 0.0, 0.0)
    spec = MechanismSpec("spindle", ("ground", "nut_a", "nut_b", "spindle"), (
        JointSpec("weld_a", "fixed", "ground", "nut_a", (0.0, 0.2, 0.0)),
        JointSpec("weld_b", "fixed", "ground", "nut_b", (1.0, 0.2, 0.0)),
        JointSpec("free", "floating", "ground", "spindle", (0.5, 0.0, 0.0)),
        JointSpec("Ha", "helical", "nut_a", "spindle", (0.0, 0.0, 0.0), x, pitch=0.002),
        JointSpec("Hb", "helical", "nut_b", "spindle", (1.0, 0.0, 0.0), x, pitch=0.002),
    ))
    assert _spec_counts(tmp_path, spec) == (1, 5, 0, 1)
