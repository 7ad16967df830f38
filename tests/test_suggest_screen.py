"""Screening through the pipeline (mechscrew.design.screen, .candidates): λ, thresholds, the pose and
the written files honoured."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.design import suggest as suggest_module
from mechscrew.design.screen import Screen
from mechscrew.design.suggest import suggest
from mechscrew.utils import DEFAULT, Tolerances

from .conftest import MODELS


@pytest.mark.parametrize(("name", "order"), [("four_bar", 6), ("shaft_3r", 6), ("shaft_2r", 3), ("rrr3_planar", 3),
                                             ("parallelogram_flat", 3), ("slider_crank_rrrp", 6)])
def test_screen_counts_as_the_pipeline(name: str, order: int) -> None:
    """Unchanged, the screen's F_N and C_N at the pose are the pipeline's, at either λ."""
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    pipeline = pipeline_for(model, order)
    stack = pipeline.evaluate(model.q_ref[None])
    screen = Screen(pipeline, np.asarray(model.q_ref))
    assert (screen.net_freedom, screen.redundant) == (int(stack.net_freedom[0]), int(stack.redundant_constraints[0]))
    assert sum(c for _, c in screen.blocks()) == screen.redundant


def test_a_planar_screen_gives_the_planar_answer() -> None:
    """λ = 3 is honoured: a shaft in two bearings has 2 redundant constraints in the plane (5 in
    space); its planar suggestions stay in the plane (a bearing made a planar pair on the shaft's
    axis, or removed: 2 constraints released, not 5), each verified at λ = 3."""
    model = urdf_ext.load(MODELS / "shaft_2r.urdf")
    spatial, planar = suggest(model), suggest(model, order=3)
    assert spatial.before.local.counts.redundant_constraints == 5
    assert planar.before.local.counts.redundant_constraints == 2 and planar.before.local.counts.order == 3
    assert planar.suggestions
    for s in planar.suggestions:
        c = s.after.local.counts
        assert (c.order, c.redundant_constraints, c.mobility) == (3, 0, 1)
        (change,) = s.changes
        assert change.after in ("planar", "removed") and change.added_freedoms == 2
        assert change.after == "removed" or np.allclose(np.abs(change.axis), (1.0, 0.0, 0.0))
    assert {c.after for s in spatial.suggestions for c in s.changes} - {"planar", "removed"}


def test_a_planar_four_bar_needs_nothing_in_the_plane() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    planar = suggest(model, order=3)
    assert planar.before.local.counts.redundant_constraints == 0 and not planar.suggestions
    assert suggest(model, limit=1).suggestions


@pytest.mark.parametrize(("name", "order"), [("shaft_3r", 6), ("slider_crank_rrrp", 6), ("shaft_2r", 3)])
def test_every_written_suggestion_rechecks(tmp_path: Path, name: str, order: int) -> None:
    """Each file ``write`` leaves re-checks at its own λ with C_N = 0 and the mobility kept, and
    expects the counts it gives."""
    result = suggest(urdf_ext.load(MODELS / f"{name}.urdf"), order=order, limit=4, write=tmp_path)
    mobility = result.before.local.counts.mobility
    written = [*result.suggestions, *result.idle_adding]
    assert result.suggestions and len(list(tmp_path.iterdir())) == len(written)
    for s in written:
        assert s.file is not None
        model = urdf_ext.load(s.file)
        (expect,) = model.expectations
        assert expect["lambda"] == str(order)
        c = mechscrew.analyse(model, order=order).local.counts
        assert (c.redundant_constraints, c.mobility) == (0, mobility)
        assert (expect["net_freedom"], expect["redundant_constraints"], expect["idle"]) == (
            str(c.net_freedom), str(c.redundant_constraints), str(c.idle))


def test_the_pose_and_thresholds_are_honoured(monkeypatch: pytest.MonkeyPatch) -> None:
    """``q`` moves the analysed pose (the loops closed holding it), and ``order`` and ``tol`` reach the
    pipeline the screen counts with."""
    seen: list[tuple[int, Tolerances]] = []
    real = suggest_module.pipeline_for

    def spy(model: urdf_ext.ClosedLoopModel, order: int = 6, tol: Tolerances = DEFAULT) -> object:
        seen.append((order, tol))
        return real(model, order, tol)

    monkeypatch.setattr(suggest_module, "pipeline_for", spy)
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    tol = Tolerances(rank=1e-7)
    result = suggest(model, {"O": 0.4}, thresholds=tol, limit=2)
    assert seen == [(6, tol)]
    assert result.before.configuration["O"] == pytest.approx(0.4)
    assert result.before.configuration["O"] != pytest.approx(float(kinematics.joint_values(model, model.q_ref)["O"]))
    for s in result.suggestions:
        assert s.after.local.counts.redundant_constraints == 0


def test_progress_is_reported() -> None:
    """``on_step`` hears (done, total) with done rising to total, total the sets considered."""
    calls: list[tuple[int, int]] = []
    result = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"), limit=2,
                     on_step=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (result.searched, result.searched)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls) and {t for _, t in calls} == {result.searched}
