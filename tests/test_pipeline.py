"""The one pipeline: a stack of poses gives, pose by pose, what the check gives."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import Pipeline, Tolerances, kinematics
from mechscrew.exceptions import PlanarityError

from .conftest import MODELS


@pytest.mark.parametrize("name", ["four_bar", "delta", "gough_stewart_6ups", "gough_stewart_6sps", "tsai_3upu",
                                  "rssr", "watt_six_bar"])
def test_a_stack_gives_pose_by_pose_what_check_gives(name: str) -> None:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    joint = model.tree_joints[0].freedom_names[0]
    result = mechscrew.sweep(model, {joint: np.linspace(0.0, 0.3, 7)})
    assert result.closed.all()
    stack = Pipeline(model).evaluate(np.array(result.q))
    for k in range(len(result)):
        counts = mechscrew.analyse(model, np.array(result.q[k]), samples=0).local.counts
        assert (result.net_freedom[k], result.redundant_constraints[k], result.idle[k]) == (
            counts.net_freedom, counts.redundant_constraints, counts.idle)
        assert (stack.net_freedom[k], stack.idle[k], stack.mobility[k]) == (
            counts.net_freedom, counts.idle, counts.mobility)


def test_reduced_and_full_networks_decide_the_same_ranks(urdfplus_dir) -> None:
    """The spatial pipeline ranks the reduced network; with an actuated loop freedom it must
    rank M_N itself. Both routes give the same counts on every corpus chain."""
    rng = np.random.default_rng(5)
    for path in [*sorted((urdfplus_dir / "four_bar_chains").glob("*.urdf"))[:3], MODELS / "delta.urdf",
                 MODELS / "gough_stewart_6sps.urdf"]:
        model = urdf_ext.load(path)
        reduced = Pipeline(model)
        assert reduced.reduced is not None
        loop_freedom = [f for f in range(reduced.n_free) if f >= reduced.n_tree][:1]
        full = Pipeline(model, actuated=loop_freedom)
        assert full.reduced is None
        qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.2) for _ in range(3)])
        a, b = reduced.evaluate(qs), full.evaluate(qs)
        assert np.array_equal(a.net_freedom, b.net_freedom) and np.array_equal(a.idle, b.idle), path.name


def test_thresholds_are_passed_down_not_swapped() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    pipeline = Pipeline(model)
    q = kinematics.set_joint_values(model, model.q_ref, {"O": 0.0})
    loose = replace(pipeline.tol, rank=0.5)
    strict = pipeline.evaluate(q[None])
    relaxed = pipeline.evaluate(q[None], loose)
    assert pipeline.tol == Tolerances()  # unchanged by the call
    assert int(relaxed.net_freedom[0]) >= int(strict.net_freedom[0])


def test_planar_pipeline_projects_and_refuses_spatial_motion() -> None:
    planar = Pipeline(urdf_ext.load(MODELS / "four_bar.urdf"), order=3)
    assert planar.basis is not None and planar.basis.shape == (3, 6)
    result = planar.pose(planar.model.q_ref)
    assert (result.counts.net_freedom, result.counts.redundant_constraints) == (1, 0)
    with pytest.raises(PlanarityError):
        Pipeline(urdf_ext.load(MODELS / "bennett.urdf"), order=3)


def test_pose_result_names_locked_freedoms_and_inputs() -> None:
    model = urdf_ext.load(MODELS / "shaft_3r.urdf")
    result = Pipeline(model).pose(model.q_ref)
    assert result.counts.mobility == 1 and len(result.independent_freedoms) == 1
    assert result.locked_freedoms == ()
    assert len(result.redundancies) == result.counts.redundant_constraints == 10


@pytest.mark.parametrize("name", ["gough_stewart_6ups", "tsai_3upu", "slider_crank_rrrp"])
def test_rank_margins_do_not_depend_on_units_or_world_frame(name: str, tmp_path) -> None:
    """Twists are ranked at the model's centroid, lengths divided by its size and translation
    columns of unit size, so the singular values themselves (not only the ranks) are invariant."""
    import sys

    from urdf_ext.writer import to_urdfplus

    from ._variants import moved, rigid_motion, scaled

    sys.path.insert(0, str(MODELS))
    import _generate

    spec = {s.name: s for s in _generate.all_specs()}[name]
    margins = []
    for k, variant in enumerate((spec, scaled(spec, 1000.0), moved(spec, rigid_motion(3)))):
        path = tmp_path / f"{name}_{k}.urdf"
        path.write_text(to_urdfplus(variant))
        model = urdf_ext.load(path)
        margins.append(Pipeline(model).pose(model.q_ref).motion_margin.smallest_kept)
    assert margins[1] == pytest.approx(margins[0], rel=1e-6)
    assert margins[2] == pytest.approx(margins[0], rel=1e-6)


def test_universal_loop_away_from_its_reference_pose() -> None:
    """R0 (x) and R1 (z) closed by a universal loop to the ground (axes z, then x, fixed in the
    ground): the cross turns with R1, so the loop's constrained rows move with it. Every R1
    closes and leaves the two freedoms (F_N 2) — a fixed complement would see F_N 1 away from 0."""
    model = urdf_ext.load(MODELS.parent / "tests" / "data" / "universal_loop.urdf")
    result = mechscrew.sweep(model, {"R1": np.linspace(0.0, 1.0, 5)})
    assert result.closed.all() and list(result.net_freedom) == [2] * 5 and not result.transitions
    assert float(np.nanmax(result.residual)) < 1e-9
    q = kinematics.set_joint_values(model, model.q_ref, {"R1": 1.0})
    counts = mechscrew.analyse(model, q, samples=0).local.counts
    assert (counts.net_freedom, counts.redundant_constraints) == (2, 4)


def test_closed_universal_loops_report_no_residual() -> None:
    model = urdf_ext.load(MODELS / "tsai_3upu.urdf")
    rng = np.random.default_rng(3)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.05) for _ in range(4)])
    result = mechscrew.sample(model, qs, close=True)
    assert result.closed.all() and float(result.residual.max()) < 1e-9


def test_a_long_stack_is_evaluated_in_runs_with_the_counts_of_one_stack(monkeypatch: pytest.MonkeyPatch) -> None:
    """Above EVALUATION_CHUNK poses the stack goes in near-equal runs; every column (margins to the
    bit) is what one stack of all the poses gives."""
    import dataclasses

    from mechscrew.analysis import pipeline as module

    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    rng = np.random.default_rng(8)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(13)])
    pipeline = Pipeline(model)
    assert pipeline.reduced is not None and pipeline.reduced.stack_independent
    whole = pipeline.evaluate(qs)
    monkeypatch.setattr(module, "EVALUATION_CHUNK", 4)  # runs of 3 or 4 poses
    sizes: list[int] = []
    run_one = Pipeline._evaluate
    monkeypatch.setattr(Pipeline, "_evaluate",
                        lambda self, js, *args: sizes.append(len(js)) or run_one(self, js, *args))
    for given in (qs, kinematics.screws(model, qs)):
        sizes.clear()
        runs = pipeline.evaluate(given)
        assert sizes == [3, 3, 4, 3]
        for field in dataclasses.fields(module.StackResult):
            a, b = getattr(whole, field.name), getattr(runs, field.name)
            if isinstance(a, np.ndarray):
                assert a.tobytes() == b.tobytes(), field.name
        for field in dataclasses.fields(whole.motion):
            assert getattr(whole.motion, field.name).tobytes() == getattr(runs.motion, field.name).tobytes()
        assert len(runs) == 13
