"""Idle freedoms (mechscrew.idle): candidate groups, intersections, the span, locking."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdf_ext
from mechscrew import Pipeline, kinematics
from mechscrew.idle import IdleSearch, intersection_matrix
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from .conftest import MODELS

X, Z = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def _pipeline(name: str) -> tuple[Pipeline, np.ndarray]:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    pipeline = Pipeline(model)
    return pipeline, pipeline.scaled(kinematics.screws(model, model.q_ref))


def test_intersection_of_two_coaxial_revolutes_is_one_line() -> None:
    twist = np.array([0.0, 0.0, 1.0, 0.0, -1.0, 0.0])[None, :, None]
    other = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])[None, :, None]
    same = intersection_matrix([twist, 2.0 * twist])
    apart = intersection_matrix([twist, other])
    assert same.shape == (1, 6, 2)
    assert 2 - np.linalg.matrix_rank(same[0]) == 1
    assert 2 - np.linalg.matrix_rank(apart[0]) == 0


def test_six_sps_legs_are_groups_of_two_links() -> None:
    pipeline, twists = _pipeline("gough_stewart_6sps")
    nullity = pipeline.idle.nullities(twists)[0]
    moving = [pipeline.idle.groups[i] for i in np.flatnonzero(nullity)]
    assert len(moving) == 6 and all(len(pipeline.idle.links(g)) == 2 and len(g.edges) == 2 for g in moving)
    names = {"+".join(sorted(pipeline.graph.node_names[v] for v in pipeline.idle.links(g))) for g in moving}
    assert names == {f"lower{k}+upper{k}" for k in range(6)}
    # Each spin is about the leg's line: the group's twist has no pitch and passes through both ball centres.
    assert int(pipeline.idle.counts(twists)[0]) == 6


def test_ball_closed_form_agrees_with_the_intersection() -> None:
    pipeline, twists = _pipeline("delta")
    search = pipeline.idle
    balls = [i for i, g in enumerate(search.groups) if g.balls]
    assert balls, "the Delta's rods sit between ball joints"
    closed_form = search.nullities(twists)[0, balls]
    for i, count in zip(balls, closed_form, strict=True):
        matrix = search._matrices(twists, [i])[0, 0]
        assert matrix.shape[1] - np.linalg.matrix_rank(matrix, tol=1e-8 * np.abs(matrix).max()) == count


def test_ground_is_never_in_a_group_and_outputs_are_not_idle() -> None:
    for name in ("shaft_3s", "stool_point_feet", "shaft_2s"):
        pipeline, twists = _pipeline(name)
        assert all(0 not in pipeline.idle.links(g) for g in pipeline.idle.groups)
        assert int(pipeline.idle.counts(twists)[0]) == 0, name


def test_locked_spin_is_not_idle() -> None:
    model = urdf_ext.load(MODELS / "rssr.urdf")
    pipeline = Pipeline(model)
    locked = [f for f, n in enumerate(pipeline.names) if n.startswith("S1")]
    held = IdleSearch(pipeline.graph, pipeline.freedom_edge, pipeline.couplings, pipeline.kinds, locked)
    twists = pipeline.scaled(kinematics.screws(model, model.q_ref))
    assert int(pipeline.idle.counts(twists)[0]) == 1 and int(held.counts(twists)[0]) == 0


def _coaxial3(tmp_path: Path) -> urdf_ext.ClosedLoopModel:
    """Three coaxial revolutes in series between two fixed ends: ground – a – b – ground."""
    spec = MechanismSpec("coaxial3", ("ground", "a", "b"), (
        JointSpec("R1", "revolute", "ground", "a", (0.0, 0.0, 0.0), X),
        JointSpec("R2", "revolute", "a", "b", (1.0, 0.0, 0.0), X),
        JointSpec("R3", "revolute", "b", "ground", (2.0, 0.0, 0.0), X),
    ))
    path = tmp_path / "coaxial3.urdf"
    path.write_text(to_urdfplus(spec, chords=("R3",)))
    return urdf_ext.load(path)


def test_overlapping_groups_count_their_span(tmp_path: Path) -> None:
    """Three coaxial revolutes in series between two fixed ends (ground … ground): links a and b
    turn alone ({a}, {b}) and together ({a, b}); the three motions span 2 dimensions, not 3."""
    model = _coaxial3(tmp_path)
    pipeline = Pipeline(model)
    twists = pipeline.scaled(kinematics.screws(model, model.q_ref))
    nullity = pipeline.idle.nullities(twists)[0]
    # {a} and {b} are jointed to the ground and the other link; {a, b} to the ground twice: an output.
    assert int(nullity.sum()) == 2
    assert int(pipeline.idle.counts(twists)[0]) == 2
    result = pipeline.pose(model.q_ref)
    assert (result.counts.net_freedom, result.counts.idle, result.counts.mobility) == (2, 2, 0)


def test_spin_axis_of_the_rssr_coupler() -> None:
    model = urdf_ext.load(MODELS / "rssr.urdf")
    result = Pipeline(model).pose(model.q_ref)
    (idle,) = result.idle_freedoms
    assert idle.link == "coupler"
    js = kinematics.screws(model, model.q_ref, centres=True)
    centres = js.centres[0]
    s1, s2 = (centres[list(model.joint_names).index(n)] for n in ("S1_r", "S2"))
    line = (s2 - s1) / np.linalg.norm(s2 - s1)
    assert abs(abs(float(np.dot(idle.axis.direction, line))) - 1.0) < 1e-9
    assert idle.axis.pitch == 0.0 or abs(idle.axis.pitch) < 1e-9


def test_overlapping_groups_are_named_once_each(tmp_path: Path) -> None:
    model = _coaxial3(tmp_path)
    result = Pipeline(model).pose(model.q_ref)
    assert len(result.idle_freedoms) == result.counts.idle == 2
