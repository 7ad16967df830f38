"""Self-aligning suggestions, Reshetov's table and the minimal constraints for simulators."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.cli import main
from mechscrew.export import minimal_constraints, pinocchio_constraints, to_mjcf, to_urdfplus_text
from mechscrew.reshetov import reshetov
from mechscrew.suggest import Suggestion, suggest
from mechscrew.suggest_report import to_text
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from .conftest import MODELS

sys.path.insert(0, str(MODELS))
import _generate  # noqa: E402  (the reference mechanisms' generator)


def _kinds(s: Suggestion) -> dict[str, str]:
    return {c.joint: c.after for c in s.changes}


def test_slider_crank_rrrp_suggestions() -> None:
    """RRRP (3 redundant): RSRC-type and RSUP-type answers with 3 added freedoms, each
    verified C_N = 0, mobility 1, no idle; RSSP only as one that adds an idle freedom."""
    result = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"))
    assert result.suggestions
    for s in result.suggestions:
        c, g = s.after.local.counts, s.after.generic.counts
        assert (c.redundant_constraints, c.mobility, c.idle, g.redundant_constraints) == (0, 1, 0, 0)
        assert s.added_freedoms == 3 and s.self_aligning
    kinds = [_kinds(s) for s in result.suggestions]
    assert {"A": "spherical", "P": "cylindrical"} in kinds  # RSRC
    assert any(set(k.values()) == {"spherical", "universal"} for k in kinds)  # RSUP
    assert not any(set(k.values()) == {"spherical"} and len(k) == 2 for k in kinds)
    rssp = [s for s in result.idle_adding if sorted(_kinds(s).values()) == ["spherical", "spherical"]]
    assert rssp and rssp[0].after.local.counts.idle == 1 and rssp[0].after.local.counts.redundant_constraints == 0


def test_shaft_on_three_bearings() -> None:
    """C_N = 10: the classic answer (one spherical bearing, one sphere-in-cylinder, the third
    removed) is among the suggestions, all verified by re-analysis."""
    result = suggest(urdf_ext.load(MODELS / "shaft_3r.urdf"), limit=10)
    assert result.suggestions
    for s in result.suggestions:
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 1, 0)
    kinds = [sorted(_kinds(s).values()) for s in result.suggestions]
    assert ["removed", "sphere_cylinder", "spherical"] in kinds


def test_table_on_frictionless_feet() -> None:
    """No upgrade of a point contact removes the wobble without adding mobility; only taking a
    foot away (a three-legged table) does, and the report says so."""
    model = urdf_ext.load(MODELS / "table_point_feet.urdf")
    upgrades_only = suggest(model, allowed=["cylindrical", "universal", "spherical", "sphere_cylinder",
                                            "point_contact", "revolute", "prismatic"])
    assert not upgrades_only.suggestions
    result = suggest(model)
    assert result.suggestions and all(_kinds(s) == {s.changes[0].joint: "removed"} for s in result.suggestions)
    text = to_text(result)
    assert "only removing a support does" in text


def test_written_suggestions_recheck(tmp_path: Path) -> None:
    result = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"), limit=2, write=tmp_path)
    for s in result.suggestions:
        assert s.file is not None
        model = urdf_ext.load(s.file)
        (expect,) = model.expectations
        assert "mechscrew suggest" in expect["note"]
        c = mechscrew.analyse(model).local.counts
        assert (c.redundant_constraints, c.mobility) == (0, 1)


def test_cli_suggest_json(capsys) -> None:
    assert main(["suggest", str(MODELS / "slider_crank_rrrp.urdf"), "--format", "json", "--limit", "3"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["schema"] == "mechscrew.suggest/1" and len(data["suggestions"]) == 3
    first = data["suggestions"][0]
    assert first["after"]["redundant_constraints"] == 0 and first["changes"][0]["from"] == "revolute"
    assert data["before"]["schema"] == "mechscrew.report/1" and data["reshetov"]["agrees"] is True


def test_cli_suggest_bad_kind(capsys) -> None:
    assert main(["suggest", str(MODELS / "shaft_3r.urdf"), "--allow", "gimbal"]) == 2
    assert "gimbal" in capsys.readouterr().err


def _rrrc() -> MechanismSpec:
    """The dissertation's Figure 14 a: the slider-crank with a C pair for its slider."""
    z, x = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)
    return MechanismSpec("rrrc", ("ground", "crank", "rod", "slider"), (
        JointSpec("a", "revolute", "ground", "crank", (0.0, 0.0, 0.0), z),
        JointSpec("b", "revolute", "crank", "rod", (0.5, 0.8660254037844386, 0.0), z),
        JointSpec("c", "revolute", "rod", "slider", (3.3722813232690143, 0.0, 0.0), z),
        JointSpec("d", "cylindrical", "slider", "ground", (3.3722813232690143, 0.0, 0.0), x),
    ))


@pytest.mark.parametrize(("name", "redundant", "mobility"), [
    ("four_bar", 3, 1), ("slider_crank_rrrp", 3, 1), ("slider_crank_rsrc", 0, 1), ("parallelogram", 3, 1),
    ("five_bar", 3, 2), ("watt_six_bar", 6, 1), ("rssr", 0, 2),
])
def test_reshetov_agrees_on_aligned_mechanisms(name: str, redundant: int, mobility: int) -> None:
    result = reshetov(urdf_ext.load(MODELS / f"{name}.urdf"))
    assert result.applies and result.agrees
    assert (result.redundant_constraints, result.mobility) == (redundant, mobility)


def test_reshetov_figure_14(tmp_path: Path) -> None:
    """Figure 14 a: RRRC, 2 redundant (Ry, Tz missing), mobility 1; b: with S at b, none."""
    path = tmp_path / "rrrc.urdf"
    path.write_text(to_urdfplus(_rrrc()))
    a = reshetov(urdf_ext.load(path))
    assert a.applies and a.agrees and (a.redundant_constraints, a.mobility) == (2, 1)
    assert sorted(a.loops[0].missing) == ["Ry", "Tz"]
    spec = _rrrc()
    spec = MechanismSpec("rsrc", spec.links, (spec.joints[0], JointSpec("b", "spherical", "crank", "rod",
                                                                        spec.joints[1].position),
                                              *spec.joints[2:]))
    path.write_text(to_urdfplus(spec))
    b = reshetov(urdf_ext.load(path))
    assert b.applies and b.agrees and b.redundant_constraints == 0


def test_reshetov_two_loops_with_spherical_joints(tmp_path: Path) -> None:
    """Figure 14 d in spirit: the Watt six-bar with three pins made spherical."""
    spec = _generate.watt()
    joints = tuple(JointSpec(j.name, "spherical", j.parent, j.child, j.position) if j.name in ("A", "C", "D") else j
                   for j in spec.joints)
    path = tmp_path / "watt_s.urdf"
    path.write_text(to_urdfplus(MechanismSpec("watt_s", spec.links, joints)))
    result = reshetov(urdf_ext.load(path))
    assert result.applies
    davies = result.davies.local.counts
    assert result.agrees == (result.redundant_constraints == davies.redundant_constraints
                             and result.mobility == davies.net_freedom)


def test_reshetov_declines_on_skew_axes() -> None:
    result = reshetov(urdf_ext.load(MODELS / "bennett.urdf"))
    assert not result.applies and "skew" in result.reason and result.agrees is None


def test_reshetov_says_where_it_disagrees() -> None:
    """Coaxial bearings: the count ignores that coaxial rotations cannot stand in for translations."""
    result = reshetov(urdf_ext.load(MODELS / "shaft_3r.urdf"))
    assert result.applies and result.agrees is False


def _constraint_jacobian(model: urdf_ext.ClosedLoopModel, q: np.ndarray) -> np.ndarray:
    data = model.tree.createData()
    pin.forwardKinematics(model.tree, data, q)
    pin.computeJointJacobians(model.tree, data, q)
    pin.updateFramePlacements(model.tree, data)
    rows = []
    for constraint, indices in pinocchio_constraints(model):
        cdata = constraint.createData()
        constraint.calc(model.tree, data, cdata)
        rows.append(np.asarray(constraint.jacobian(model.tree, data, cdata))[indices])
    for c in model.couplings:  # couplings stay linear rows on the joint velocities
        row = np.zeros(model.tree.nv)
        row[model.tree.joints[c.successor_joint].idx_v] = 1.0
        row[model.tree.joints[c.predecessor_joint].idx_v] = -c.ratio
        rows.append(row[None])
    return np.vstack(rows)


@pytest.mark.parametrize("name", ["four_bar", "cassie"])
def test_exported_pinocchio_constraints_have_full_row_rank(name: str) -> None:
    model = mechscrew.load(MODELS / f"{name}.urdf" if name == "four_bar" else name)
    analysis = mechscrew.analyse(model)
    rng = np.random.default_rng(7)
    q = np.array(mechscrew.close(model, kinematics.perturb(model, model.q_ref, rng, 0.05)).q)
    jacobian = _constraint_jacobian(model, q)
    sigma = np.linalg.svd(jacobian, compute_uv=False)
    rank = int(np.sum(sigma > 1e-9 * sigma[0]))
    assert rank == jacobian.shape[0]  # no redundant row left
    assert model.tree.nv - rank == analysis.generic.counts.net_freedom  # the same mobility


def test_four_bar_minimal_rows_and_other_formats() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    (rows,) = minimal_constraints(model)
    assert rows.kept == ("tx", "ty") and set(rows.dropped) == {"tz", "rx", "ry"}
    mjcf = to_mjcf(model)
    assert '<connect name="B" body1="coupler" body2="rocker"' in mjcf and "redundant" in mjcf
    text = to_urdfplus_text(model)
    assert "B: revolute -&gt; sphere_cylinder" in text  # the pin keeps only its in-plane rows


def test_cli_export_urdfplus_is_exactly_constrained(tmp_path: Path, capsys) -> None:
    assert main(["export", str(MODELS / "four_bar.urdf"), "--to", "urdfplus"]) == 0
    path = tmp_path / "minimal.urdf"
    path.write_text(capsys.readouterr().out)
    c = mechscrew.analyse(urdf_ext.load(path)).local.counts
    assert (c.net_freedom, c.redundant_constraints) == (1, 0)
    assert main(["export", str(MODELS / "delta.urdf"), "--to", "pinocchio"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["schema"] == "mechscrew.export/1" and len(data["constraints"]) == 5
