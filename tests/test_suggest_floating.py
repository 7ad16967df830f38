"""Suggestions and exports on floating bases and planar (E) pairs: round trips through the writer,
suggest and its CLI with a free base or fixed (split from tests/test_suggest.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.cli.main import main
from mechscrew.design.export import to_urdfplus_text
from mechscrew.design.suggest import suggest
from mechscrew.report.suggest import to_text
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from ._builders import block_on_table
from ._suggest_models import _A, _B, _X, _Z, _kinds
from .conftest import MODELS


def _floating_slider_crank() -> MechanismSpec:
    """The RRRP slider-crank on a free base: a 6-freedom joint from the world to its frame."""
    return MechanismSpec("floating_rrrp", ("world", "base", "crank", "rod", "slider"), (
        JointSpec("free", "floating", "world", "base", (0.3, -0.2, 0.1)),
        JointSpec("O", "revolute", "base", "crank", (0.0, 0.0, 0.0), _Z),
        JointSpec("A", "revolute", "crank", "rod", _A, _Z),
        JointSpec("B", "revolute", "rod", "slider", _B, _Z),
        JointSpec("P", "prismatic", "slider", "base", _B, _X),
    ))


def _counts(model: urdf_ext.ClosedLoopModel) -> tuple[int, ...]:
    c = mechscrew.analyse(model).local.counts
    return (c.links, c.joints, c.loops, c.gross_freedom, c.gross_constraint, c.net_freedom,
            c.redundant_constraints, c.idle, c.mobility)


def _rewritten(model: urdf_ext.ClosedLoopModel, path: Path) -> urdf_ext.ClosedLoopModel:
    """The model written back unchanged by the rewriter (suggest's and export's path) and read again."""
    from mechscrew.design.rewrite import joint_geometry, rewritten_spec

    js = kinematics.screws(model, model.q_ref, centres=True)
    path.write_text(to_urdfplus(rewritten_spec(model, joint_geometry(model, model.q_ref, js), (), (-1, -1, -1))))
    return urdf_ext.load(path)


def test_floating_base_round_trip(tmp_path: Path) -> None:
    """A floating joint is written as URDF's own ``floating`` type and read back as the free joint.

    By hand: the slider-crank has n = 4, j = 4, F = 4, one loop, F_N 1, C_N 3 (reference
    table); the free base adds a body and a 6-freedom joint in no loop: n = 5, j = 5, F = 10,
    C = 0 + 3·5 (R) + 5 (P) = 20, l = 5 − 5 + 1 = 1; its columns of M_N are zero, so m = 3
    still: F_N = 10 − 3 = 7, C_N = 6 − 3 = 3, mobility 7.
    """
    path = tmp_path / "floating.urdf"
    text = to_urdfplus(_floating_slider_crank())
    assert 'type="floating"' in text
    path.write_text(text)
    model = urdf_ext.load(path)
    assert [tj.kind for tj in model.tree_joints if tj.name == "free"] == ["floating"]
    expected = (5, 5, 1, 10, 20, 7, 3, 0, 7)
    assert _counts(model) == expected
    again = _rewritten(model, tmp_path / "again.urdf")
    assert _counts(again) == expected and "floating" in [tj.kind for tj in again.tree_joints]
    # The loader's free-flyer (its world is Pinocchio's universe, no link) is written with a world link.
    loaded = urdf_ext.load(MODELS / "slider_crank_rrrp.urdf", floating=True)
    assert _counts(loaded) == (5, 5, 1, 10, 20, 7, 3, 0, 7)
    written = _rewritten(loaded, tmp_path / "loaded.urdf")
    assert _counts(written) == (5, 5, 1, 10, 20, 7, 3, 0, 7) and written.bodies[0].name == "world"


def test_floating_export_urdfplus_round_trip(tmp_path: Path) -> None:
    """export --to urdfplus of a floating model keeps the free joint; the closing pin B keeps its
    in-plane rows tx, ty only and becomes a sphere-in-cylinder (+3 freedoms): F = 13, F_N 7, C_N 0."""
    model = urdf_ext.load(MODELS / "slider_crank_rrrp.urdf", floating=True)
    path = tmp_path / "minimal.urdf"
    path.write_text(to_urdfplus_text(model))
    back = urdf_ext.load(path)
    assert "floating" in [tj.kind for tj in back.tree_joints]
    assert [lp.kind for lp in back.loops] == ["sphere_cylinder"]
    assert _counts(back) == (5, 5, 1, 13, 17, 7, 0, 0, 7)


#: How the planar tree joint is written: URDF's ``planar`` type, or (as real URDFs do) slides
#: P–P and the turn R through massless links, the turn ``revolute`` or ``continuous``.
PLANAR_WRITING = {"planar": {}, "chain": {"planar_chains": True},
                  "chain_continuous": {"planar_chains": True, "continuous": True}}


@pytest.mark.parametrize("writing", sorted(PLANAR_WRITING))
@pytest.mark.parametrize("normal", [_Z, (0.0, 0.6, 0.8)])
def test_planar_pair_round_trip(tmp_path: Path, normal: tuple[float, float, float], writing: str) -> None:
    """A planar tree joint is written as URDF's ``planar`` type, its plane the joint frame's xy,
    or as a P–P–R chain through massless links, which folds into the same pair (E).

    By hand: E (3 freedoms: turn about n, slide across n) and R about n elsewhere: n = 2,
    j = 2, l = 1, F = 4, C = 3 + 5 = 8. The pin's twist is E's turn plus a slide in the
    plane, so m = 3: F_N 1 (the block turns about R), C_N = 6 − 3 = 3 (the slide along n and
    the tilts, held by both). Had the plane been written in the wrong frame, R would not be
    along E's normal: m = 4, F_N 0, C_N 2. Unfolded, the chain's two massless links would be
    links: n = 4, j = 4.
    """
    options = PLANAR_WRITING[writing]
    path = tmp_path / "e.urdf"
    text = to_urdfplus(block_on_table(normal), **options)
    assert ('type="planar"' in text) == (writing == "planar")
    path.write_text(text)
    model = urdf_ext.load(path)
    assert [tj.kind for tj in model.tree_joints] == ["planar"] and [lp.kind for lp in model.loops] == ["revolute"]
    assert len(model.tree_joints[0].joints) == (1 if writing == "planar" else 3)
    assert _counts(model) == (2, 2, 1, 4, 8, 1, 3, 0, 1)
    again = _rewritten(model, tmp_path / "again.urdf")
    assert [tj.kind for tj in again.tree_joints] == ["planar"] and _counts(again) == (2, 2, 1, 4, 8, 1, 3, 0, 1)
    # Rooted at the block, the planar joint is written from its child end (a chain R–P–P): the same pair.
    path.write_text(to_urdfplus(block_on_table(normal), root="block", **options))
    rooted = urdf_ext.load(path)
    assert [tj.kind for tj in rooted.tree_joints] == ["planar"] and _counts(rooted) == (2, 2, 1, 4, 8, 1, 3, 0, 1)


def _change_sets(result: mechscrew.Suggestions) -> list[list[tuple[str, str]]]:
    return [sorted((c.joint, c.after) for c in s.changes) for s in result.suggestions]


@pytest.mark.slow
def test_suggest_on_a_floating_base(tmp_path: Path) -> None:
    """The free base is the world of the mechanism: C_N 3 as with the base fixed, mobility
    1 + 6 = 7; the same change sets (the free joint is in no loop: it adds its 6 freedoms to
    F_N whatever changes), each verified C_N 0 with mobility 7, none touching the free joint;
    written files keep the free joint and re-check."""
    path = tmp_path / "floating.urdf"
    path.write_text(to_urdfplus(_floating_slider_crank()))
    floating = suggest(urdf_ext.load(path), limit=4, write=tmp_path / "out")
    fixed = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"), limit=4)
    b = floating.before.local.counts
    assert (b.redundant_constraints, b.mobility, b.net_freedom) == (3, 7, 7)
    assert floating.free_joints == ("free",) and fixed.free_joints == ()
    assert _change_sets(floating) == _change_sets(fixed) and len(floating.suggestions) == 4
    assert ["A", "sphere_cylinder"] in [[c.joint, c.after] for s in floating.suggestions for c in s.changes]
    for s in floating.suggestions:
        assert all(c.joint != "free" for c in s.changes)
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle, s.added_freedoms) == (0, 7, 0, 3)
        assert s.file is not None and 'type="floating"' in Path(s.file).read_text()
        back = mechscrew.analyse(urdf_ext.load(s.file)).local.counts
        assert (back.redundant_constraints, back.mobility) == (0, 7)
    assert "Floating base (free)" in to_text(floating)


@pytest.mark.slow
def test_cli_suggest_floating_and_fixed(capsys) -> None:
    """--floating gives a file's root a free-flyer (kept as the world), --fixed keeps it fixed:
    the same 3 redundancies and change sets, mobility 7 against 1."""
    model = str(MODELS / "slider_crank_rrrp.urdf")
    out = {}
    for flag in ("--floating", "--fixed"):
        assert main(["suggest", model, flag, "--limit", "2", "--format", "json"]) == 0
        out[flag] = json.loads(capsys.readouterr().out)
    assert out["--floating"]["free_joints"] == ["root_joint"] and out["--fixed"]["free_joints"] == []
    assert [out[f]["before"]["redundant_constraints"] for f in out] == [3, 3]
    assert [out[f]["before"]["mobility"] for f in out] == [7, 1]
    assert [[s["after"]["mobility"] for s in out[f]["suggestions"]] for f in out] == [[7, 7], [1, 1]]
    changes = [[[(c["joint"], c["to"]) for c in s["changes"]] for s in out[f]["suggestions"]] for f in out]
    assert changes[0] == changes[1]
    with pytest.raises(SystemExit) as refused:  # one or the other, as argparse says
        main(["suggest", model, "--floating", "--fixed"])
    assert refused.value.code == 2


def _shaft_r_sc() -> MechanismSpec:
    """A disk on a pin R (axis z at the origin) and a sphere-in-cylinder (axis z, 0.4 above)."""
    return MechanismSpec("disk_r_sc", ("ground", "disk"), (
        JointSpec("R", "revolute", "ground", "disk", (0.0, 0.0, 0.0), _Z),
        JointSpec("L", "sphere_cylinder", "disk", "ground", (0.0, 0.0, 0.4), _Z),
    ))


def test_suggest_a_planar_pair(tmp_path: Path) -> None:
    """R → E (planar, normal along the pin) relieves exactly the two radial forces.

    By hand: F = 1 + 4 = 5; the twists are rz (R; the same line for L), rx, ry about L's
    centre and tz: m = 4, F_N 1, C_N 6 − 4 = 2 (the radial forces, held by both R and L).
    With R a planar pair: + tx, ty: m = 6, F = 7, F_N 1, C_N 0; the disk is jointed to the
    ground only, so nothing is idle: mobility 1. R → S (ball and linear annular bearing, the
    textbook answer) does it too, with the same +2.
    """
    path = tmp_path / "disk.urdf"
    path.write_text(to_urdfplus(_shaft_r_sc()))
    model = urdf_ext.load(path)
    result = suggest(model)
    b = result.before.local.counts
    assert (b.gross_freedom, b.net_freedom, b.redundant_constraints) == (5, 1, 2)
    kinds = [_kinds(s) for s in result.suggestions]
    assert {"R": "planar"} in kinds and {"R": "spherical"} in kinds
    assert all(s.added_freedoms == 2 for s in result.suggestions[:2])
    (planar,) = suggest(model, allowed=["planar"]).suggestions
    (change,) = planar.changes
    assert change.after == "planar" and abs(abs(change.axis[2]) - 1.0) < 1e-12  # normal along the pin
    c = planar.after.local.counts
    assert (c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle, c.mobility) == (7, 1, 0, 0, 1)
    assert 'type="planar"' in planar.document


@pytest.mark.parametrize("writing", sorted(PLANAR_WRITING))
def test_suggest_changes_a_planar_pair(tmp_path: Path, writing: str) -> None:
    """E → point contact (+2: the tilts) with R → C (+1: the slide along n) relieves the block on
    the table (C_N 3); R → sphere-in-cylinder alone does too (+3). By hand, E → point contact
    at p and C at q span rx, ry, rz, tx, ty (the contact) and tz (the C): m = 6, F = 5 + 2 = 7,
    F_N 1, C_N 0, the block jointed to the ground only: mobility 1. E written as a chain
    P–P–R through massless links (folded: kind planar, not a compound joint, which suggest
    refuses) gives the same suggestions as URDF's own planar joint."""
    path = tmp_path / "e.urdf"
    path.write_text(to_urdfplus(block_on_table(_Z), **PLANAR_WRITING[writing]))
    result = suggest(urdf_ext.load(path))
    if writing != "planar":
        own = tmp_path / "own.urdf"
        own.write_text(to_urdfplus(block_on_table(_Z)))
        assert _change_sets(result) == _change_sets(suggest(urdf_ext.load(own)))
    kinds = [_kinds(s) for s in result.suggestions]
    assert kinds[0] == {"R": "sphere_cylinder"}
    assert {"E": "point_contact", "R": "cylindrical"} in kinds
    for s in result.suggestions:
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 1, 0) and s.added_freedoms == 3
    contact = next(s for s in result.suggestions if _kinds(s).get("E") == "point_contact")
    (normal,) = [c.axis for c in contact.changes if c.joint == "E"]
    assert normal is not None and abs(abs(normal[2]) - 1.0) < 1e-12  # the point contact keeps E's normal


@pytest.mark.slow
def test_suggest_cassie_free_base_and_fixed(capsys) -> None:
    """example-robot-data's cassie (free-flyer pelvis, 6 loops, 10 gear couplings): C_N 8, mobility 16.

    By hand (see tests/test_dialects.py): per leg the knee-spring triangle carries 3
    redundant constraints and the plantar R-R-S-R loop 1 (a force along its parallel pins).
    The two loops share no freedom, nor do the legs: four independent blocks, each needing
    its own change, at least 3 + 1 freedoms per leg: 8 added by 4 joints. The couplings are
    written with the rotors, so the mobility stays 16 (26 had they been lost); fixing the
    pelvis leaves C_N 8 and takes 6 from the mobility.
    """
    try:
        model = mechscrew.load("cassie")
    except mechscrew.ModelNotFoundError:
        pytest.skip("example-robot-data is not installed")
    triangle = {"knee-shin-joint", "knee-spring-joint", "shin-spring-joint"}
    plantar = {"tarsus-crank-joint", "crank-rod-joint", "plantar-foot-joint", "foot-op"}
    for fixed in (False, True):
        result = suggest(mechscrew.load("cassie", floating=not fixed) if fixed else model, max_changes=1, limit=1)
        b = result.before.local.counts
        assert (b.redundant_constraints, b.mobility) == (8, 10 if fixed else 16)
        assert result.free_joints == (() if fixed else ("root_joint",))
        (best,) = result.suggestions
        assert best.added_freedoms == 8 and len(best.changes) == 4
        for side in ("left-", "right-"):
            mine = {c.joint.removeprefix(side): c.added_freedoms for c in best.changes if c.joint.startswith(side)}
            assert len(mine) == 2 and sum(v for k, v in mine.items() if k in triangle) == 3
            assert sum(v for k, v in mine.items() if k in plantar) == 1
        c = best.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 10 if fixed else 16, 0)
        assert best.document.count("<coupling") == 10
    assert main(["suggest", "cassie", "--fixed", "--max-changes", "1", "--limit", "1", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["before"]["mobility"] == 10 and data["free_joints"] == []
