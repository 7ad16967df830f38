"""Which groups are tried for idle freedoms (mechscrew.davies.idle_groups): bridges, reaching the
ground, parts that hang from a group, and the candidates of trees, loops and braced legs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import Pipeline
from mechscrew.davies.idle_groups import candidate_groups
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from ._builders import _generate, braced_sps
from .conftest import MODELS

Z = (0.0, 0.0, 1.0)


def _load(tmp_path: Path, spec: MechanismSpec) -> urdf_ext.ClosedLoopModel:
    path = tmp_path / f"{spec.name}.urdf"
    path.write_text(to_urdfplus(spec))
    return urdf_ext.load(path)


def _names(pipeline: Pipeline, nodes: tuple[int, ...]) -> set[str]:
    return {pipeline.graph.node_names[v] for v in nodes}


def test_open_trees_have_no_candidate() -> None:
    """Every part of an open tree hangs from the rest by one joint: no group is held on two
    sides, whatever the pose lines up (UR5's and Panda's straight arms)."""
    for name in ("ur5", "panda", "talos"):
        model = mechscrew.load(name)
        pipeline = Pipeline(model)
        assert pipeline.idle.candidates == () and pipeline.idle.groups == (), name


def test_a_part_hanging_from_the_coupler_turns_with_it(tmp_path: Path) -> None:
    """RSSR with a tool on a revolute hanging from the coupler: the coupler and the tool form the
    group (the tool's joint is no boundary), held by the crank and the rocker; it spins about
    S1–S2, so idle stays 1 and the tool's own turn is one more mobility."""
    spec = _generate.rssr()
    tool = JointSpec("tool_pin", "revolute", "coupler", "tool", (2.0, 0.6, 1.0), (0.3, 0.4, 0.866))
    spec = MechanismSpec("rssr_tool", (*spec.links, "tool"), (*spec.joints, tool))
    model = _load(tmp_path, spec)
    pipeline = Pipeline(model)
    moving = [g for g in pipeline.idle.groups if g.structural > 0]
    assert [_names(pipeline, g.nodes) for g in moving] == [{"coupler", "tool"}]
    c = mechscrew.analyse(model).local.counts
    assert (c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == (3, 0, 1, 2)


def test_a_floating_robot_is_held_through_its_free_joint() -> None:
    """Menagerie's Cassie floats without contacts; its achilles rods sit between a ball at the
    hip and a connect at the heel spring. Both links reach the world through the pelvis's free
    joint, so each rod is a candidate (and spins: idle 2)."""
    path = MODELS.parents[1] / "shared" / "data" / "external" / "mujoco_menagerie" / "agility_cassie" / "cassie.xml"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    pipeline = Pipeline(urdf_ext.load(path))
    rods = sorted(sorted(_names(pipeline, g.nodes)) for g in pipeline.idle.groups)
    assert rods == [["left-achilles-rod"], ["right-achilles-rod"]]
    assert all(g.structural == 1 for g in pipeline.idle.groups)


def test_a_braced_leg_is_tried_with_its_three_outside_links(tmp_path: Path) -> None:
    model = _load(tmp_path, braced_sps())
    graph = mechscrew.coupling_graph(model)
    sizes = np.bincount(Pipeline(model).freedom_edge, minlength=len(graph.edge_names))
    found, reach = candidate_groups(graph, sizes, 6)
    leg = [c for c in found if {graph.node_names[v] for v in c.nodes} == {"cylinder", "piston"}]
    assert len(leg) == 1
    assert {graph.node_names[v] for _, v in leg[0].outside} == {"ground", "top", "brace"}
    assert {graph.edge_names[e] for e in leg[0].edges} == {"S1", "S2", "S3"}
    assert reach.held_bodies(set(leg[0].nodes), leg[0].outside) == 3
    assert not reach.bridge.any()  # every joint is on a loop


def _braced_leg(links: int, chords: tuple[str, ...] = ()) -> MechanismSpec:
    """A leg of ``links`` links in series (slides along z between them) from a ball on the ground
    to a ball on a top that slides along z, braced by a third ball on its second link, centred on
    the axis, to a brace on another slide along z."""
    names = [f"L{k}" for k in range(1, links + 1)]
    joints = [JointSpec("S1", "spherical", "ground", "L1", (0.0, 0.0, 0.0))]
    joints += [JointSpec(f"P{k}", "prismatic", f"L{k}", f"L{k + 1}", (0.0, 0.0, 0.2 * k), Z) for k in range(1, links)]
    joints += [JointSpec("S2", "spherical", names[-1], "top", (0.0, 0.0, 1.0)),
               JointSpec("top_slide", "prismatic", "ground", "top", (0.0, 0.0, 1.2), Z),
               JointSpec("S3", "spherical", names[min(1, links - 1)], "brace", (0.0, 0.0, 0.3)),
               JointSpec("brace_slide", "prismatic", "ground", "brace", (0.0, 0.0, 0.3), Z)]
    return MechanismSpec(f"braced{links}", ("ground", *names, "top", "brace"), tuple(joints))


@pytest.mark.parametrize("links", [2, 3, 4, 6])
def test_a_leg_of_many_links_braced_in_its_middle_spins(tmp_path: Path, links: int) -> None:
    """Groups of any size held by three joints: the whole leg, its slides still, spins about the
    axis through the three ball centres (idle 1, named as the leg's links); its slides and the
    top's are mobility."""
    model = _load(tmp_path, _braced_leg(links))
    a = mechscrew.analyse(model)
    c = a.local.counts
    assert c.idle == 1 and c.mobility == c.net_freedom - 1
    assert [set(f.link.split("+")) for f in a.local.idle_freedoms] == [{f"L{k}" for k in range(1, links + 1)}]


@pytest.mark.parametrize("links", [9, 12])
def test_a_long_leg_between_two_balls_spins_whatever_the_cut(tmp_path: Path, links: int) -> None:
    """An S–P…P–S leg of many links between a ball on the ground and a ball on a top sliding
    across: the leg spins about the line through the two centres (idle 1), with the loop cut at
    the far ball or at a slide in the middle (the two balls are more than REACH tree joints apart)."""
    names = [f"L{k}" for k in range(1, links + 1)]
    joints = [JointSpec("S1", "spherical", "ground", "L1", (0.0, 0.0, 0.0))]
    joints += [JointSpec(f"P{k}", "prismatic", f"L{k}", f"L{k + 1}", (0.0, 0.0, k / (links + 1)), Z)
               for k in range(1, links)]
    joints += [JointSpec("S2", "spherical", names[-1], "top", (0.0, 0.0, 1.0)),
               JointSpec("top_slide", "prismatic", "ground", "top", (0.3, 0.0, 1.0), (1.0, 0.0, 0.0))]
    spec = MechanismSpec(f"leg{links}", ("ground", *names, "top"), tuple(joints))
    answers = set()
    for chord in ("S2", f"P{links // 2}"):
        path = tmp_path / f"leg{links}_{chord}.urdf"
        path.write_text(to_urdfplus(spec, chords=(chord,)))
        c = mechscrew.analyse(urdf_ext.load(path)).local.counts
        answers.add((c.net_freedom, c.redundant_constraints, c.idle, c.mobility))
    assert answers == {(links, 0, 1, links - 1)}


def test_a_pose_on_another_branch_is_decided_near_itself(tmp_path: Path) -> None:
    """A kite four-bar (ground = crank = 1, coupler = rocker = 0.8) assembled on its ordinary
    branch. With the crank at −60° and the rocker held, it closes on the folded branch, where the
    crank pin A lies on the ground pin D: the crank is locked and coupler + rocker turn about D,
    the knee B still, at every pose of that branch: idle 1 there, none on the reference branch."""
    import math

    crank, rod, theta = 1.0, 0.8, math.pi / 3
    a = np.array([math.cos(theta), math.sin(theta), 0.0])
    d = np.array([crank, 0.0, 0.0])
    span = float(np.linalg.norm(d - a))
    e = (d - a) / span
    b = a + 0.5 * span * e + math.sqrt(rod ** 2 - (0.5 * span) ** 2) * np.array([-e[1], e[0], 0.0])
    spec = MechanismSpec("kite", ("ground", "crank", "coupler", "rocker"), (
        JointSpec("O", "revolute", "ground", "crank", (0.0, 0.0, 0.0), Z),
        JointSpec("A", "revolute", "crank", "coupler", (float(a[0]), float(a[1]), 0.0), Z),
        JointSpec("B", "revolute", "coupler", "rocker", (float(b[0]), float(b[1]), 0.0), Z),
        JointSpec("D", "revolute", "rocker", "ground", (float(d[0]), float(d[1]), 0.0), Z),
    ))
    path = tmp_path / "kite.urdf"
    path.write_text(to_urdfplus(spec, chords=("B",)))
    model = urdf_ext.load(path)
    assert mechscrew.analyse(model).local.counts.idle == 0
    folded = mechscrew.analyse(model, q={"O": -theta, "D": 0.7})
    c = folded.local.counts
    assert (c.net_freedom, c.idle, c.mobility) == (1, 1, 0) and not folded.singular
    assert [set(f.link.split("+")) for f in folded.local.idle_freedoms] == [{"coupler", "rocker"}]
