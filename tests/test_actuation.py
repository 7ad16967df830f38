"""The actuation check: determinate, under-actuated and redundant actuated sets."""

from __future__ import annotations

import pytest

import mechscrew
import urdf_ext

from .conftest import MODELS


def _check(name: str, actuated: list[str]) -> mechscrew.Actuation:
    analysis = mechscrew.analyse(urdf_ext.load(MODELS / f"{name}.urdf"), actuated=actuated)
    assert analysis.actuation is not None
    return analysis.actuation


def test_four_bar_driven_by_its_crank_is_determinate() -> None:
    act = _check("four_bar", ["O"])
    assert (act.status, act.remaining, act.redundant) == ("determinate", 0, 0)


def test_four_bar_with_two_motors_is_redundant() -> None:
    act = _check("four_bar", ["O", "D"])
    assert (act.status, act.remaining, act.redundant) == ("redundant", 0, 1)
    assert act.fighting == (("O", "D"),)


def test_five_bar_with_one_motor_is_under_actuated() -> None:
    model = urdf_ext.load(MODELS / "five_bar.urdf")
    first = model.tree_joints[0].name
    act = mechscrew.analyse(model, actuated=[first]).actuation
    assert act is not None and act.status == "under-actuated" and act.remaining == 1


def test_delta_with_its_three_motors_is_determinate() -> None:
    model = urdf_ext.load(MODELS / "delta.urdf")
    grounded = [tj.name for tj in model.tree_joints if tj.parent == 0]
    assert len(grounded) == 3
    act = mechscrew.analyse(model, actuated=grounded).actuation
    assert act is not None and act.status == "determinate"


def test_idle_freedoms_do_not_count_as_unactuated() -> None:
    """RSSR: the coupler spins between its two ball joints; with the crank locked only
    that idle spin remains, so the crank alone is a determinate input."""
    act = _check("rssr", ["R1"])
    assert act.status == "determinate"


@pytest.mark.parametrize("name", ["explicit_d5_loop_size4", "explicit_d10_loop_size8"])
def test_corpus_parallel_chains_declare_determinate_inputs(urdfplus_dir, name: str) -> None:
    model = urdf_ext.load(urdfplus_dir / "parallel_chains" / f"{name}.urdf")
    analysis = mechscrew.analyse(model)
    assert analysis.actuation is not None and analysis.actuation.status == "determinate"


def test_corpus_planar_leg_linkage_declared_inputs_leave_motion(urdfplus_dir) -> None:
    """The shared planar leg linkage declares too few independent joints for its mobility."""
    analysis = mechscrew.analyse(urdf_ext.load(urdfplus_dir / "planar_leg_linkage.urdf"))
    assert analysis.actuation is not None
    assert analysis.actuation.status == "under-actuated"
    assert analysis.actuation.remaining == analysis.local.counts.mobility - len(analysis.actuation.actuated)


def test_actuation_at_a_singular_pose_and_nearby(urdfplus_dir) -> None:
    """The shared four-bar is assembled with its pins collinear: its declared input does not
    drive it there, but does at every generic pose nearby; both are reported."""
    analysis = mechscrew.analyse(urdf_ext.load(urdfplus_dir / "four_bar.urdf"))
    assert analysis.singular
    assert analysis.actuation is not None and analysis.actuation.status == "under-actuated"
    assert analysis.generic_actuation is not None and analysis.generic_actuation.status == "determinate"
