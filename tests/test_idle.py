"""Idle freedoms (mechscrew.davies.idle): candidate groups, intersections, the span, locking."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdf_ext
from mechscrew import Pipeline, kinematics
from mechscrew.davies.idle import IdleSearch
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from .conftest import MODELS

X, Z = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def _pipeline(name: str) -> tuple[Pipeline, np.ndarray]:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    pipeline = Pipeline(model)
    return pipeline, pipeline.scaled(kinematics.screws(model, model.q_ref))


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
    s1, s2 = (centres[list(model.joint_names).index(n)] for n in ("S1", "S2"))
    line = (s2 - s1) / np.linalg.norm(s2 - s1)
    assert abs(abs(float(np.dot(idle.axis.direction, line))) - 1.0) < 1e-9
    assert idle.axis.pitch == 0.0 or abs(idle.axis.pitch) < 1e-9


def test_overlapping_groups_are_named_once_each(tmp_path: Path) -> None:
    model = _coaxial3(tmp_path)
    result = Pipeline(model).pose(model.q_ref)
    assert len(result.idle_freedoms) == result.counts.idle == 2


def test_a_group_is_decided_on_its_own_joints(tmp_path: Path) -> None:
    """Links elsewhere in the model do not move the threshold: the coaxial chain with its middle
    axis tilted by 3e-7 rad gives the same idle counts with 10,000 unrelated columns appended."""
    tilt = 3e-7
    spec = MechanismSpec("tilted", ("ground", "a", "b"), (
        JointSpec("R1", "revolute", "ground", "a", (0.0, 0.0, 0.0), X),
        JointSpec("R2", "revolute", "a", "b", (1.0, 0.0, 0.0), (1.0, tilt, 0.0)),
        JointSpec("R3", "revolute", "b", "ground", (2.0, 0.0, 0.0), X),
    ))
    path = tmp_path / "tilted.urdf"
    path.write_text(to_urdfplus(spec, chords=("R3",)))
    model = urdf_ext.load(path)
    pipeline = Pipeline(model)
    twists = pipeline.scaled(kinematics.screws(model, model.q_ref))
    extra = np.random.default_rng(0).normal(size=(1, 6, 10_000))
    alone = pipeline.idle.nullities(twists)
    crowded = pipeline.idle.nullities(np.concatenate([twists, extra], axis=2))
    assert np.array_equal(alone, crowded)
    assert int(alone.sum()) == 0  # 3e-7 rad is far above the 1e-8 threshold: nothing turns alone


def test_candidate_groups_are_linear_in_a_ring(tmp_path: Path) -> None:
    """A planar ring of revolutes: every pair of its joints lies on the same loop, but only
    pairs at most REACH tree joints apart are tried, so the groups grow linearly."""
    from mechscrew.davies.idle_groups import REACH

    counts = []
    for n in (40, 80):
        links = tuple(f"l{k}" for k in range(n))
        joints = tuple(JointSpec(f"R{k}", "revolute", links[k], links[(k + 1) % n],
                                 (float(np.cos(2 * np.pi * k / n)), float(np.sin(2 * np.pi * k / n)), 0.0),
                                 (0.0, 0.0, 1.0)) for k in range(n))
        path = tmp_path / f"ring{n}.urdf"
        path.write_text(to_urdfplus(MechanismSpec(f"ring{n}", links, joints)))
        counts.append(len(Pipeline(urdf_ext.load(path)).idle.candidates))
    assert counts[1] < 2.5 * counts[0] and counts[1] <= (REACH + 2) * 80  # all pairs would be 80 · 79 / 2


def test_coaxial_test_agrees_with_the_intersection(tmp_path: Path) -> None:
    # Groups between one-freedom joints are decided on their unit twists (all on one screw or
    # not); the nullity of their intersection matrix must say the same, idle or not.
    moving = 0
    for model in (_coaxial3(tmp_path), urdf_ext.load(MODELS / "human_shoulder.urdf"),
                  urdf_ext.load(MODELS / "watt_six_bar.urdf")):
        pipeline = Pipeline(model)
        rng = np.random.default_rng(5)
        qs = np.stack([model.q_ref] + [kinematics.perturb(model, model.q_ref, rng, 0.2) for _ in range(3)])
        twists = pipeline.scaled(kinematics.screws(model, qs))
        # every candidate, not only the structural ones the pipeline searches
        search = IdleSearch(pipeline.graph, pipeline.freedom_edge, pipeline.couplings, pipeline.kinds)
        lines = [i for i, g in enumerate(search.groups) if not g.balls and all(s.size == 1 for s in g.spans)]
        assert lines, model.name
        nullity = search.nullities(twists)
        for i in lines:
            matrices = search._matrices(twists, [i])[:, 0]
            for k, matrix in enumerate(matrices):
                expected = matrix.shape[1] - np.linalg.matrix_rank(matrix, tol=1e-8 * np.abs(matrix).max())
                assert nullity[k, i] == expected, (model.name, i, k)
                moving += int(expected)
    assert moving > 0  # the coaxial revolutes do turn


def test_ball_pairs_count_as_their_centres_decide() -> None:
    # Capped counts skip the centres of balls in pairs with one structural spin: the same count as
    # the uncapped closed form, capped, at poses away from the reference too.
    for name in ("delta", "gough_stewart_6sps"):
        model = urdf_ext.load(MODELS / f"{name}.urdf")
        pipeline = Pipeline(model)
        rng = np.random.default_rng(3)
        qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(20)])
        twists = pipeline.scaled(kinematics.screws(model, qs))
        search = pipeline.idle
        assert search._pairs_capped, name
        uncapped = search.nullities(twists, capped=False)
        assert set(np.unique(uncapped[:, search._balls]).tolist()) <= {1, 3}
        expected = np.minimum(uncapped, search._caps[None, :])
        assert np.array_equal(search.nullities(twists), expected), name
        assert np.array_equal(search.counts(twists), expected.sum(axis=1)), name
