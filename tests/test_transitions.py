"""Transitions along paths: singular poses found, located against closed forms, classified."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import mechscrew
import urdf_ext

from ._builders import fichter_platform, four_bar, tsai_symmetric
from .conftest import MODELS

LOCATION = 1e-6  # [rad]: transitions are located to 1e-7 in the driven coordinate


def test_four_bar_rocker_dead_centres() -> None:
    """Crank-rocker (crank 1.5, coupler 4, rocker 3, ground 4) driven by its rocker D: at the
    two ends of its range crank and coupler are collinear (|OB| = 5.5 or 2.5), and with D
    locked the crank and coupler can fold: actuation singularities, instantaneous."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    result = mechscrew.sweep(model, {"D": np.linspace(-0.2, 1.1, 131)})
    phi0 = math.atan2(2.9756215673251636, 0.38167563200882704)
    expected = sorted(math.pi - math.acos((16 + 9 - r * r) / 24) - phi0 for r in (5.5, 2.5))
    found = [tr for tr in result.transitions if tr.kind == "actuation singularity"]
    assert len(found) == 2 and all(tr.limit for tr in found)
    for tr, angle in zip(found, expected, strict=True):
        assert abs(tr.at["D"] - angle) < LOCATION
        assert tr.singular["locked_remaining"] == 1 and tr.singular["net_freedom"] == 1
        assert tr.finite is False
    assert not result.closed[0] and not result.closed[-1]  # beyond the range nothing closes


def test_change_point_four_bar_collinear_pose(tmp_path: Path) -> None:
    """Grashof equality (1 + 3.5 = 3 + 1.5): at crank angle 0 all four pins are collinear and
    F_N rises from 1 to 2 (the bifurcation of the change-point mechanism)."""
    model = four_bar(tmp_path / "cp.urdf", 1.0, 3.5, 1.5, 3.0, math.radians(60), "change_point")
    result = mechscrew.sweep(model, {"O": np.linspace(0.0, 2 * math.pi, 361)})
    (tr,) = result.transitions
    assert tr.kind == "constraint singularity"
    assert abs(tr.at["O"] - (2 * math.pi - math.radians(60))) < LOCATION
    assert (tr.before["net_freedom"], tr.singular["net_freedom"]) == (1, 2)
    assert tr.finite is False


def test_parallelogram_flat_poses() -> None:
    """The parallelogram (crank at 60°) is flat at crank increments of 120° and 300°."""
    model = urdf_ext.load(MODELS / "parallelogram.urdf")
    result = mechscrew.sweep(model, {"O": np.linspace(0.0, 6.283, 720)})
    assert [tr.kind for tr in result.transitions] == ["constraint singularity"] * 2
    for tr, angle in zip(result.transitions, (2 * math.pi / 3, 5 * math.pi / 3), strict=True):
        assert abs(tr.at["O"] - angle) < LOCATION
        assert (tr.singular["net_freedom"], tr.singular["redundant_constraints"]) == (2, 4)
        assert tr.finite is False  # the extra freedom beyond the branch it bifurcates to


def test_tsai_passes_the_base_plane(tmp_path: Path) -> None:
    """3-UPU with the three base universals driven together: the platform reaches the base
    plane when the legs are horizontal (elevation atan(1 / 0.5)): F_N 3 → 4, C_N 0 → 1."""
    model = tsai_symmetric(tmp_path / "tsai.urdf")
    angles = np.linspace(0.0, -1.4, 141)
    result = mechscrew.sweep(model, {f"UA{i}_r0": angles for i in range(3)})
    (tr,) = result.transitions
    assert tr.kind == "constraint singularity"
    assert abs(tr.at["UA0_r0"] + math.atan2(1.0, 0.5)) < LOCATION
    assert (tr.before["net_freedom"], tr.before["redundant_constraints"]) == (3, 0)
    assert (tr.singular["net_freedom"], tr.singular["redundant_constraints"]) == (4, 1)
    assert tr.finite is not None


def test_gough_stewart_fichter_singularity(tmp_path: Path) -> None:
    """6-UPS turned about its vertical axis: at ±90° the six legs cannot resist a screw about
    that axis (Fichter 1986); with the legs locked the platform gains an instantaneous freedom."""
    model = fichter_platform(tmp_path / "fichter.urdf")
    angles = np.radians(np.linspace(-120.0, 120.0, 241))
    result = mechscrew.sweep(model, {"turn": angles, "lift": np.zeros_like(angles)},
                             actuated=[f"P{i}" for i in range(6)])
    kinds = [tr.kind for tr in result.transitions]
    assert kinds == ["actuation singularity"] * 2
    for tr, angle in zip(result.transitions, (-math.pi / 2, math.pi / 2), strict=True):
        assert abs(tr.at["turn"] - angle) < LOCATION
        assert tr.singular["locked_remaining"] == 1 and tr.before["locked_remaining"] == 0
        assert tr.finite is False


def test_unclosed_sweep_of_closed_poses_gives_the_same_counts() -> None:
    model = urdf_ext.load(MODELS / "delta.urdf")
    joint = model.tree.names[model.tree_joints[0].joints[0]]
    closed = mechscrew.sweep(model, {joint: np.linspace(-0.2, 0.2, 9)})
    again = mechscrew.sweep(model, np.array(closed.q), close=False)
    for key in ("net_freedom", "redundant_constraints", "idle"):
        assert np.array_equal(getattr(closed, key), getattr(again, key))
    assert np.nanmax(again.residual) < 1e-8
