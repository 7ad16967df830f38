"""Self-aligning suggestions, Reshetov's table and the minimal constraints for simulators.

Floating bases and planar (E) pairs: tests/test_suggest_floating.py."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.cli.main import main
from mechscrew.design.export import minimal_constraints, pinocchio_constraints, to_mjcf, to_urdfplus_text
from mechscrew.design.reshetov import reshetov
from mechscrew.design.suggest import suggest
from mechscrew.exceptions import OutputError
from mechscrew.report.suggest import to_text
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from ._suggest_models import _A, _B, _X, _Z, _kinds
from .conftest import MODELS

sys.path.insert(0, str(MODELS))
import _generate  # noqa: E402  (the reference mechanisms' generator)


@pytest.mark.slow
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
    """C_N = 10: every suggestion is verified by re-analysis; with the kinds of the classic answer
    only (one spherical bearing, one sphere-in-cylinder, the third removed) that answer is found."""
    model = urdf_ext.load(MODELS / "shaft_3r.urdf")
    result = suggest(model, limit=10)
    assert result.suggestions
    for s in result.suggestions:
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 1, 0)
    classic = suggest(model, allowed=["spherical", "sphere_cylinder", "removed"], limit=10)
    kinds = [sorted(_kinds(s).values()) for s in classic.suggestions]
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


@pytest.mark.slow
def test_written_suggestions_recheck(tmp_path: Path) -> None:
    result = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"), limit=2, write=tmp_path)
    for s in result.suggestions:
        assert s.file is not None
        model = urdf_ext.load(s.file)
        (expect,) = model.expectations
        assert "mechscrew suggest" in expect["note"]
        c = mechscrew.analyse(model).local.counts
        assert (c.redundant_constraints, c.mobility) == (0, 1)


@pytest.mark.slow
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


def test_writer_couplings_follow_the_joints(tmp_path: Path) -> None:
    """A coupling is written on the links its joints lead to; a joint written from its child end
    turns the other way, so the ratio changes sign once per reversed joint. Two pins in series
    (F = 2) with one coupling: F_N 1 whatever the root."""
    from urdf_ext.writer import CouplingSpec

    spec = MechanismSpec("geared", ("ground", "a", "b"), (
        JointSpec("R1", "revolute", "ground", "a", (0.0, 0.0, 0.0), _Z),
        JointSpec("R2", "revolute", "a", "b", (1.0, 0.0, 0.0), _Z)), (), (CouplingSpec("g", "R1", "R2", 2.0),))
    path = tmp_path / "geared.urdf"
    for root, ratio in (("ground", 2.0), ("a", -2.0), ("b", 2.0)):
        path.write_text(to_urdfplus(spec, root=root))
        model = urdf_ext.load(path)
        (coupling,) = model.couplings
        assert coupling.ratio == ratio
        assert mechscrew.analyse(model).local.counts.net_freedom == 1
    closed = MechanismSpec(spec.name, spec.links, (*spec.joints, JointSpec("S", "spherical", "b", "ground",
                                                                           (2.0, 0.0, 0.0))), (), spec.couplings)
    with pytest.raises(ValueError, match="coupled joint must be a tree joint"):
        to_urdfplus(closed, chords=("R2",))


@pytest.mark.parametrize("kind", ["revolute", "prismatic", "cylindrical", "universal", "spherical", "fixed",
                                  "planar", "sphere_cylinder"])
def test_every_upgrade_contains_the_pair(kind: str) -> None:
    """Each offered pair moves in every way the joint did (its twists span the old ones) and
    adds exactly the freedoms it claims: P → E takes a normal across the slide, a
    sphere-in-cylinder → point contact a normal across its axis, E → point contact E's normal."""
    from types import SimpleNamespace

    from mechscrew.design.rewrite import FREEDOMS, JointGeometry
    from mechscrew.design.suggest import UPGRADES, _freedoms, _options

    point, axis = np.array([0.3, -0.2, 0.5]), np.array([0.0, 0.6, 0.8])
    axis2 = np.array([1.0, 0.0, 0.0]) if kind == "universal" else None
    edge = JointGeometry("J", kind, "a", "b", point, axis, axis2)
    old = _freedoms(kind, point, axis, axis2) if kind != "fixed" else np.zeros((6, 0))
    options = _options(edge, SimpleNamespace(redundancies=()), allow_removal=False)  # type: ignore[arg-type]
    assert {c.after for c in options} == set(UPGRADES[kind])
    for change in options:
        new = _freedoms(change.after, np.array(change.point), np.array(change.axis),
                        None if change.axis2 is None else np.array(change.axis2))
        assert np.linalg.matrix_rank(new) == FREEDOMS[change.after]
        assert np.linalg.matrix_rank(np.hstack([new, old])) == FREEDOMS[change.after], change


def test_cassie_export_urdfplus_round_trip(tmp_path: Path, capsys) -> None:
    """export --to urdfplus of cassie writes its free pelvis and its 10 gear couplings; the 8
    redundant rows dropped become 8 freedoms (F 54 → 62), and the file checks with the same
    F_N 16 and C_N 0. With --fixed: no free joint, F_N 10."""
    if mechscrew.robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    for flag, free, f_n in (([], True, 16), (["--fixed"], False, 10)):
        assert main(["export", "cassie", "--to", "urdfplus", *flag]) == 0
        path = tmp_path / "cassie_minimal.urdf"
        path.write_text(capsys.readouterr().out)
        model = urdf_ext.load(path)
        assert len(model.couplings) == 10 and ("floating" in [tj.kind for tj in model.tree_joints]) == free
        c = mechscrew.analyse(model).local.counts
        assert (c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle) == (62 - 6 * (not free), f_n, 0, 0)


def test_independent_loops_are_searched_apart(tmp_path: Path) -> None:
    """Two RRRP slider-cranks on one ground share no freedom: two blocks of M_N, C_N 3 + 3 = 6,
    mobility 1 + 1 = 2. Each block needs +3 of its own; with one change per block the best
    sets join one sphere-in-cylinder per crank (6 added by 2 joints), verified C_N 0,
    mobility 2, no idle."""
    joints = []
    for k, dz in ((1, 0.0), (2, 1.5)):
        def at(p: tuple[float, float, float], dz: float = dz) -> tuple[float, float, float]:
            return (p[0], p[1], p[2] + dz)
        joints += [JointSpec(f"O{k}", "revolute", "ground", f"crank{k}", at((0.0, 0.0, 0.0)), _Z),
                   JointSpec(f"A{k}", "revolute", f"crank{k}", f"rod{k}", at(_A), _Z),
                   JointSpec(f"B{k}", "revolute", f"rod{k}", f"slider{k}", at(_B), _Z),
                   JointSpec(f"P{k}", "prismatic", f"slider{k}", "ground", at(_B), _X)]
    links = ("ground", *(f"{name}{k}" for k in (1, 2) for name in ("crank", "rod", "slider")))
    spec = MechanismSpec("two_cranks", links, tuple(joints))
    path = tmp_path / "two.urdf"
    path.write_text(to_urdfplus(spec))
    result = suggest(urdf_ext.load(path), max_changes=1, limit=3)
    b = result.before.local.counts
    assert (b.redundant_constraints, b.mobility) == (6, 2)
    assert len(result.suggestions) == 3
    for s in result.suggestions:
        assert s.added_freedoms == 6 and sorted(c.joint[-1] for c in s.changes) == ["1", "2"]
        assert {c.after for c in s.changes} == {"sphere_cylinder"}
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 2, 0)


@pytest.mark.parametrize("name", ["four_bar", "shaft_3r", "table_point_feet"])
def test_each_headline_agrees_with_its_table(name: str) -> None:
    """The headline's F and C before → after are the table's; removals say constraints released, not freedoms."""
    import re

    from mechscrew import load
    from mechscrew.design.reshetov import reshetov
    from mechscrew.design.suggest import suggest
    from mechscrew.report import suggest as suggest_report

    model = load(name)
    result = suggest(model, limit=3)
    text = suggest_report.to_text(result, reshetov(model))
    heads = re.findall(r"^  \d+\. .*: F (\d+) → (\d+), C (\d+) → (\d+) \((\d+) constraints? released\)", text, re.M)
    tables_f = re.findall(r"^\s+F \(gross freedom\)\s+(\d+)\s+(\d+)$", text, re.M)
    tables_c = re.findall(r"^\s+C \(gross constraint\)\s+(\d+)\s+(\d+)$", text, re.M)
    assert heads and len(heads) == len(tables_f) == len(tables_c)
    for (f0, f1, c0, c1, released), tf, tc in zip(heads, tables_f, tables_c, strict=True):
        assert (f0, f1) == tf and (c0, c1) == tc and int(c0) - int(c1) == int(released)
    assert "freedom(s) added" not in text
    if name == "shaft_3r":
        # A shaft in three revolute bearings, each kept: a spherical one (+2) and two point contacts (+4 each)
        # release 10; F rises 3 → 13.
        assert ("3", "13", "15", "5", "10") in heads and "3 joints changed" in text


def test_an_added_idle_freedom_is_worded_as_its_motion(capsys) -> None:
    """The slider-crank's alternatives that add an idle freedom say how the rod moves: a spin about its line
    (through a point, along a direction), or a slide along a direction; never a bare "turns alone"."""
    assert main(["suggest", str(MODELS / "slider_crank_rrrp.urdf"), "--limit", "5"]) == 0
    lines = [x.strip() for x in capsys.readouterr().out.splitlines() if "adds an idle freedom:" in x]
    assert any("turns alone about the line through (" in x for x in lines)
    assert all(" about the line through (" in x and ") along (" in x or " slides alone along (" in x for x in lines)


def test_mjcf_export_never_locks_a_loop_freedom() -> None:
    """A weld on Bennett's closing pin would lock the linkage (F_N 1 → 0): the pin is two connects
    on its axis, one characteristic length apart. Hooke's universal keeps a rotation row, which
    no connect or weld imposes without locking the cross: refused, naming the loop."""
    model = urdf_ext.load(MODELS / "bennett.urdf")
    root = etree.fromstring(to_mjcf(model).encode())
    connects = [e for e in root if e.tag == "connect"]
    assert [e.get("name") for e in connects] == ["R3", "R3:axis"] and not [e for e in root if e.tag == "weld"]
    (loop,) = model.loops
    a, b = (np.array([float(x) for x in e.get("anchor", "").split()]) for e in connects)
    axis = loop.predecessor_frame[:3, :3] @ np.asarray(loop.local_freedoms)[:3, 0]
    assert np.linalg.norm(b - a) == pytest.approx(kinematics.characteristic_length(model), rel=1e-8)
    assert abs(abs(float((b - a) @ axis) / np.linalg.norm(b - a)) - 1.0) < 1e-8  # along the pin's axis
    with pytest.raises(OutputError, match="'U' \\(universal\\)"):
        to_mjcf(urdf_ext.load(MODELS / "hooke_skew.urdf"))


def _four_bars(path: Path, count: int) -> Path:
    """``count`` independent four-bars on one ground, one above the other."""
    text = (MODELS / "four_bar.urdf").read_text()
    lines = [line for line in text.splitlines() if line.strip().startswith(("<link", "<joint", "<loop"))]
    body = [line for line in lines if 'link name="ground"' in line]
    for i in range(count):
        for line in lines:
            if 'link name="ground"' in line:
                continue
            for name in ("crank", "coupler", "rocker"):
                line = line.replace(f'"{name}"', f'"{name}{i}"')
            for name in ("O", "D", "A", "B"):
                line = line.replace(f'name="{name}"', f'name="{name}{i}"')
            body.append(line.replace('xyz="0 0 0" rpy', f'xyz="0 0 {i}" rpy').replace('xyz="4.0 0 0" rpy',
                                                                                     f'xyz="4.0 0 {i}" rpy'))
    path.write_text('<robot name="bars">\n' + "\n".join(body) + "\n</robot>\n")
    return path


@pytest.mark.slow
def test_independent_loops_are_screened_apart(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each block of loops is screened on its own joints (20 independent four-bars took 130 s,
    each change set counted on the whole mechanism): the idle search of a change set sees one
    four-bar's four joints, the whole mechanism only for the screen's own count and the sets verified."""
    from mechscrew.design import screen as screen_module

    seen: list[int] = []
    real = screen_module.IdleSearch
    monkeypatch.setattr(screen_module, "IdleSearch",
                        lambda graph, *a, **k: seen.append(len(graph.edge_names)) or real(graph, *a, **k))
    model = urdf_ext.load(_four_bars(tmp_path / "bars.urdf", 3))
    found = suggest(model, limit=2)
    assert len(seen) > 10 and sum(size > 4 for size in seen) <= 5
    best = found.suggestions[0]
    assert best.self_aligning and best.after.local.counts.redundant_constraints == 0
    assert best.after.local.counts.mobility == 3 and len(best.changes) == 3
    assert sorted(c.joint[-1] for c in best.changes) == ["0", "1", "2"]
