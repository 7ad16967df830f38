"""Geometric distance of rank decisions, design tolerance, near-freedoms and near-redundancies.

Expected counts are derived by hand:

- a four-bar with four parallel pins is planar: F = 4 freedoms, λl = 6 rows, rank 3, so
  F_N 1, C_N 3; with one pin tilted the four twists are independent: rank 4, F_N 0, C_N 2;
- a spherical four-bar (four axes through one point) has rank 3 too (F_N 1, C_N 3);
  with one axis moved off that point by δ, rank 4 (F_N 0, C_N 2).

The distances are checked against the geometry that was built (θ, δ) and, independently
of the first-order formula, by applying the reported fix and re-measuring: the singular
value must fall to second order.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis import near
from mechscrew.analysis.near import DesignTolerance
from mechscrew.analysis.pipeline import Pipeline, pipeline_for
from mechscrew.cli.main import main
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

_LINKS = {"O": ("ground", "crank"), "A": ("crank", "coupler"), "B": ("coupler", "rocker"), "D": ("rocker", "ground")}
_PLANAR = {"O": (0.0, 0.0, 0.0), "A": (0.0, 1.0, 0.0), "B": (2.0, 1.5, 0.0), "D": (2.5, 0.0, 0.0)}


def _write(path: Path, positions: dict[str, np.ndarray], axes: dict[str, np.ndarray], name: str = "fb"
           ) -> urdf_ext.ClosedLoopModel:
    spec = MechanismSpec(name, ("ground", "crank", "coupler", "rocker"), tuple(
        JointSpec(j, "revolute", *_LINKS[j], tuple(float(x) for x in positions[j]),
                  tuple(float(x) for x in axes[j] / np.linalg.norm(axes[j]))) for j in "OABD"))
    path.write_text(to_urdfplus(spec, chords=("B",)))
    return urdf_ext.load(path)


def _tilted(path: Path, theta: float) -> urdf_ext.ClosedLoopModel:
    """The planar four-bar with pin D tilted by θ about y: axis (sin θ, 0, cos θ)."""
    z = np.array([0.0, 0.0, 1.0])
    axes = {"O": z, "A": z, "B": z, "D": np.array([math.sin(theta), 0.0, math.cos(theta)])}
    return _write(path, {k: np.array(v) for k, v in _PLANAR.items()}, axes)


def _spherical(path: Path, offset: float, scale: float = 1.0) -> urdf_ext.ClosedLoopModel:
    """A spherical four-bar (axes through the origin, pins at unit distance), D's axis moved by ``offset``
    along z (perpendicular to it); every length times ``scale`` (1000: millimetres)."""
    directions = {"O": (1.0, 0.0, 0.0), "A": (0.6, 0.8, 0.0), "B": (0.0, 0.6, 0.8), "D": (0.0, -0.6, 0.8)}
    axes = {k: np.array(v) for k, v in directions.items()}
    positions = {k: scale * axes[k] for k in axes}
    positions["D"] = positions["D"] + scale * offset * np.array([1.0, 0.0, 0.0])
    return _write(path, positions, axes, "sph")


def _analyse(model: urdf_ext.ClosedLoopModel, angle: float, length: float | None = None) -> mechscrew.Analysis:
    return mechscrew.analyse(model, tolerance=DesignTolerance(angle, length))


@pytest.mark.parametrize("theta", [1e-6, 1e-4, 1e-2])
def test_tilted_pin_distance_and_counts(tmp_path: Path, theta: float) -> None:
    model = _tilted(tmp_path / "fb.urdf", theta)
    tight = _analyse(model, theta / 3)
    c = tight.local.counts
    assert (c.net_freedom, c.redundant_constraints) == (0, 2)  # spatial: four independent twists
    assert tight.near is not None
    assert tight.near.within()["net_freedom"] == 0 and tight.near.within()["redundant_constraints"] == 2
    assert not tight.near.near
    nearest = tight.near.nearest_kept
    assert nearest is not None
    assert theta / 2 <= nearest.distance_rad <= 2 * theta
    loose = _analyse(model, 3 * theta)
    assert loose.near is not None
    within = loose.near.within()
    assert (within["net_freedom"], within["redundant_constraints"], within["mobility"]) == (1, 3, 1)  # planar
    (decision,) = loose.near.near
    assert decision.kind == "freedom" and set(decision.joints) == {"O", "A", "B", "D"}
    assert decision.fix and decision.fix[0].rotation > 0


def _sigma(pipeline: Pipeline, q: np.ndarray, block: int, index: int) -> float:
    js = kinematics.screws(pipeline.model, q, centres=True)
    stack = pipeline.evaluate(js)
    return next(d.singular_value for d in near.decisions(pipeline, js, np.asarray(stack.motion.blocks))
                if d.block == block and d.index == index)


def test_fix_makes_the_tilted_four_bar_exact(tmp_path: Path) -> None:
    """Rebuilt with the reported fix (the joint's axis turned as said), σ falls to second order."""
    theta = 1e-3
    model = _tilted(tmp_path / "fb.urdf", theta)
    analysis = _analyse(model, 3 * theta)
    assert analysis.near is not None
    (decision,) = analysis.near.near
    fix = decision.fix[0]
    z = np.array([0.0, 0.0, 1.0])
    axes = {"O": z, "A": z, "B": z, "D": np.array([math.sin(theta), 0.0, math.cos(theta)])}
    turn = Rotation.from_rotvec(np.array(fix.about) * fix.rotation).as_matrix()
    axes[fix.joint] = turn @ axes[fix.joint]
    positions = {k: np.array(v) for k, v in _PLANAR.items()}
    positions[fix.joint] = positions[fix.joint] + np.array(fix.along) * fix.displacement
    fixed = _write(tmp_path / "fixed.urdf", positions, axes)
    before = _sigma(pipeline_for(model), model.q_ref, decision.block, decision.index)
    after = _sigma(pipeline_for(fixed), fixed.q_ref, decision.block, decision.index)
    assert before == pytest.approx(decision.singular_value)
    assert after < 1e-2 * before  # first order removed: what is left is O(θ²)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_offset_pin_in_metres_and_millimetres(tmp_path: Path, scale: float) -> None:
    delta = 1e-4  # [m] at scale 1, 0.1 [mm-units] at scale 1000
    model = _spherical(tmp_path / "sph.urdf", delta, scale)
    exact = mechscrew.analyse(_spherical(tmp_path / "exact.urdf", 0.0, scale))
    assert (exact.local.counts.net_freedom, exact.local.counts.redundant_constraints) == (1, 3)
    angle = 1e-12  # rotations do not count: only displacements fix it
    tight = _analyse(model, angle, delta * scale / 3)
    c = tight.local.counts
    assert (c.net_freedom, c.redundant_constraints) == (0, 2)
    assert tight.near is not None and not tight.near.near
    nearest = tight.near.nearest_kept
    assert nearest is not None
    assert delta * scale / 2 <= nearest.distance_m <= 2 * delta * scale
    loose = _analyse(model, angle, 3 * delta * scale)
    assert loose.near is not None
    assert (loose.near.within()["net_freedom"], loose.near.within()["redundant_constraints"]) == (1, 3)
    (decision,) = loose.near.near
    assert decision.fix[0].displacement == pytest.approx(decision.distance_m, rel=1e-6)


def test_distances_do_not_depend_on_units(tmp_path: Path) -> None:
    metres = _analyse(_spherical(tmp_path / "m.urdf", 1e-3, 1.0), 1e-2).near
    millimetres = _analyse(_spherical(tmp_path / "mm.urdf", 1e-3, 1000.0), 1e-2).near
    assert metres is not None and millimetres is not None
    for a, b in zip(metres.decisions, millimetres.decisions, strict=True):
        assert a.kept == b.kept
        if a.singular_value > 1e-12:
            assert b.distance == pytest.approx(a.distance, rel=1e-6)
            assert b.distance_m == pytest.approx(1000.0 * a.distance_m, rel=1e-6)
    assert metres.within() == millimetres.within()


def test_json_fields_added_none_renamed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "fb.urdf"
    _tilted(path, 1e-4)
    assert main(["check", str(path), "--format", "json", "--tolerance", "1e-3"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("schema", "lambda", "net_freedom", "redundant_constraints", "mobility", "redundancies",
                "rank_margin", "ambiguous", "singular", "generic", "closure", "actuation"):
        assert key in data
    assert data["schema"] == "mechscrew.report/1"
    assert data["within_tolerance"]["net_freedom"] == 1 and data["within_tolerance"]["redundant_constraints"] == 3
    assert data["tolerance"]["angle_rad"] == 1e-3
    (entry,) = data["near"]
    assert entry["kind"] == "freedom" and set(entry["joints"]) == {"O", "A", "B", "D"}
    assert 5e-5 <= entry["distance_rad"] <= 2e-4
    assert entry["fix"][0]["joint"] in entry["joints"]
    assert all({"kept", "distance_rad", "distance_m", "singular_value"} <= set(d) for d in data["decisions"])


def test_text_says_within_the_tolerance(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "fb.urdf"
    _tilted(path, 1e-4)
    assert main(["check", str(path), "--tolerance", "1e-3"]) == 0
    out = capsys.readouterr().out
    assert "Within 0.001 rad this mechanism behaves as F_N 1, C_N 3" in out
    assert "near-freedom" in out and "exact if: rotate" in out
    assert main(["check", str(path), "--format", "markdown", "--tolerance", "1e-3"]) == 0
    assert "behaves as F_N 1, C_N 3" in capsys.readouterr().out


def test_ambiguous_when_near_at_the_default(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """θ = 3e-9: the rank threshold (1e-8) drops it (planar counts), but the geometry is off exact by more
    than the default tolerance (1e-9 rad): a near-redundancy, and the verdict line says ambiguous."""
    path = tmp_path / "fb.urdf"
    model = _tilted(path, 3e-9)
    analysis = mechscrew.analyse(model)
    assert analysis.local.counts.redundant_constraints == 3
    assert analysis.near is not None
    kinds = [d.kind for d in analysis.near.near]
    assert kinds == ["redundancy"]
    assert analysis.near.within()["redundant_constraints"] == 2
    assert analysis.ambiguous
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "; ambiguous: a rank decision here is too close to call" in out[0]
    assert out[1].endswith("(ambiguous)")
    assert out[2] == "Ambiguous: a decision is within the default tolerance (1e-9 rad) of the other state."
    # A clean planar four-bar is not ambiguous.
    assert not mechscrew.analyse(_tilted(tmp_path / "flat.urdf", 0.0)).ambiguous


def test_rank_tol_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "fb.urdf"
    _tilted(path, 1e-4)
    assert main(["check", str(path), "--format", "json", "--rank-tol", "1e-3"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["redundant_constraints"] == 3  # σ ≈ 2e-5 of the largest falls under 1e-3
    assert main(["check", str(path), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["redundant_constraints"] == 2


@pytest.mark.parametrize("bad", ["x", "1e-3,y", "0", "1e-3,-1", "1,2,3", "nan"])
def test_bad_tolerance_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], bad: str) -> None:
    path = tmp_path / "fb.urdf"
    _tilted(path, 1e-4)
    assert main(["check", str(path), "--tolerance", bad]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--tolerance" in err


def test_bad_rank_tol_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "four_bar", "--rank-tol", "2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--rank-tol" in err


def _robot(name: str) -> urdf_ext.ClosedLoopModel:
    if name not in mechscrew.installed_robots():
        pytest.skip("example-robot-data is not installed")
    return mechscrew.load(name)


def _triangle_angle(model: urdf_ext.ClosedLoopModel, side: str) -> tuple[float, float]:
    """Angle of the knee-spring triangle's slide off the perpendicular to its pivot line, in the plane
    normal to the knee-shin axis, and the angle of the slide off that plane [rad], from the geometry."""
    pipeline = pipeline_for(model)
    js = kinematics.screws(model, model.q_ref, centres=True)
    names = pipeline.graph.edge_names

    def point_and_axis(joint: str) -> tuple[np.ndarray, np.ndarray]:
        e = names.index(f"{side}-{joint}")
        twist = js.twists[0, :, int(np.flatnonzero(pipeline.freedom_edge == e)[0])]
        return js.centres[0, e], twist[:3] if np.linalg.norm(twist[:3]) > 1e-9 else twist[3:]

    a, normal = point_and_axis("knee-spring-joint")
    b, _ = point_and_axis("knee-shin-joint")
    _, slide = point_and_axis("shin-spring-joint")
    pivots = a - b
    pivots -= normal * (normal @ pivots)
    in_plane = math.asin(abs(slide @ pivots) / np.linalg.norm(pivots))
    out_of_plane = math.asin(abs(slide @ normal))
    return in_plane, out_of_plane


def test_cassie_knee_spring_triangle() -> None:
    """cassie.sdf rounds 1.5708 and 0.7854: the right triangle's slide is 4.2e-5 rad off the perpendicular
    to its pivots (and in their plane); the left one is as far off in the plane and also 5.6e-4 rad
    out of it (its two revolutes lean by 8e-4 rad), so it is near at 1e-3 only."""
    model = _robot("cassie")
    right_in, right_out = _triangle_angle(model, "right")
    left_in, left_out = _triangle_angle(model, "left")
    assert right_in == pytest.approx(4.2e-5, rel=0.05) and right_out < 1e-5
    assert left_in == pytest.approx(4.2e-5, rel=0.05) and left_out == pytest.approx(5.6e-4, rel=0.05)
    at_1e4 = _analyse(model, 1e-4)
    assert at_1e4.near is not None
    (right,) = at_1e4.near.near
    assert right.kind == "freedom"
    assert 1e-5 <= right.distance_rad <= 1e-4
    assert right.distance_rad == pytest.approx(right_in, rel=0.5)
    assert {"right-knee-spring-joint", "right-knee-shin-joint", "right-shin-spring-joint"} <= set(right.joints)
    assert right.fix[0].joint == "right-shin-spring-joint"
    at_1e3 = _analyse(model, 1e-3)
    assert at_1e3.near is not None
    assert (at_1e3.local.counts.net_freedom, at_1e3.local.counts.redundant_constraints) == (16, 8)
    within = at_1e3.near.within()
    assert (within["net_freedom"], within["redundant_constraints"]) == (18, 10)
    left = [d for d in at_1e3.near.near if "left-shin-spring-joint" in d.joints]
    assert len(left) == 1 and left[0].distance_rad == pytest.approx(math.hypot(left_in, left_out), rel=0.5)


def test_cassie_reduced_plantar_loops() -> None:
    """cassie_reduced's plantar loops lean 0.1 rad off planar: the decision that would make each planar
    (and mobile) is about 0.1 rad away, not near at 1e-3 but near at 0.2."""
    model = _robot("cassie_reduced")
    pipeline = pipeline_for(model)
    plantar = [b for b, block in enumerate(pipeline.decomposition.blocks)
               if any("plantar" in pipeline.graph.edge_names[int(e)] for e in block.edges)]
    assert len(plantar) == 2

    def planarity(tolerance: float) -> list[near.Decision]:
        analysis = _analyse(model, tolerance)
        assert analysis.near is not None
        # The next-to-last kept value of each plantar block: the planar one (the last is a pose's toggle).
        return [[d for d in analysis.near.decisions if d.block == b and d.kept][-2] for b in plantar]

    for d in planarity(1e-3):
        assert 0.03 <= d.distance <= 0.2
        assert not d.near
    assert all(d.near for d in planarity(0.2))


@pytest.mark.slow
def test_sweep_reports_near_singular_stretches(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The parallelogram folds flat at O = 2π/3 (and 5π/3 from its start): the distance to the singular
    state goes to zero there, and with a tolerance the stretch around it is reported and located."""
    model = mechscrew.load("parallelogram")
    angles = np.linspace(1.8, 2.4, 61)
    result = mechscrew.sweep(model, {"O": angles}, tolerance=DesignTolerance(2e-2))
    assert result.distance is not None and result.near is not None
    (stretch,) = result.stretches
    at = float(np.interp(0.5 * (stretch.start + stretch.stop), np.arange(angles.size), angles))
    assert at == pytest.approx(2 * math.pi / 3, abs=0.02)
    # Located by bisection: symmetric about the flat pose, and the distance crosses the tolerance there.
    ends = [float(np.interp(t, np.arange(angles.size), angles)) for t in (stretch.start, stretch.stop)]
    assert ends[0] + ends[1] == pytest.approx(4 * math.pi / 3, abs=1e-4)
    for end, outside in ((ends[0], -1.0), (ends[1], 1.0)):
        pair = mechscrew.sweep(model, {"O": [end + outside * 1e-4, end - outside * 1e-4]},
                               tolerance=DesignTolerance(2e-2))
        assert pair.distance is not None
        assert pair.distance[0] > 2e-2 > pair.distance[1]
    far = int(np.argmin(np.abs(angles - 1.8)))
    assert result.distance[far] > 0.05
    assert stretch.closest < 1e-2
    plot = tmp_path / "p.svg"
    assert main(["sweep", "parallelogram", "--drive", "O=1.8:2.4:61", "--tolerance", "2e-2", "--plot", str(plot),
                 "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["near_singular"]) == 1 and "distance_rad" in data["samples"][0]
    assert "distance to the nearest other state" in plot.read_text()
    # The distance grows linearly away from the flat pose (0.94 rad of a joint per rad of crank here),
    # where the raw margin is not a geometric quantity; CSV carries it too.
    assert main(["sweep", "parallelogram", "--drive", "O=1.9944:2.1944:5", "--format", "csv", "--tolerance",
                 "2e-2"]) == 0
    rows = [line.split(",") for line in capsys.readouterr().out.strip().splitlines()]
    assert rows[0][-2:] == ["distance_rad", "near"]
    distance = [float(r[-2]) for r in rows[1:]]
    assert distance[1] == pytest.approx(0.5 * distance[0], rel=0.05)
    assert distance[2] < 1e-4 and rows[3][-1] == "1"
    assert main(["sweep", "parallelogram", "--drive", "O=1.8:2.4:61"]) == 0
    out = capsys.readouterr().out  # no tolerance given: the nearest decision, not the default tolerance
    assert "Nearest decision along the path: 0.0042 rad at O=2.09." in out and "1e-09" not in out
    assert main(["sweep", "parallelogram", "--drive", "O=1.8:2.4:61", "--tolerance", "1e-3"]) == 0
    assert "No decision comes within 0.001 rad along the path (nearest: 0.0042 rad at O=2.09)." in \
        capsys.readouterr().out


def test_a_tolerance_beyond_first_order_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    """Distances are searched up to 0.3 rad (FAR_DISTANCE): a larger tolerance would claim
    that nothing changes within it without having looked, so it is refused in one line."""
    from mechscrew.cli.main import main

    assert main(["check", "five_bar", "--lambda", "3", "--tolerance", "0.5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "0.3" in err[0]
    assert main(["check", "five_bar", "--lambda", "3", "--tolerance", "0.3"]) == 0


_FOUR_BAR = Path(__file__).resolve().parents[1] / "models" / "four_bar.urdf"


def _four_bar_pin_tilted(path: Path, pin: str, about: tuple[float, float, float], angle: float,
                         scale: float = 1.0) -> urdf_ext.ClosedLoopModel:
    """models/four_bar.urdf (its expectations dropped) with ``pin``'s axis (0, 0, 1) turned by ``angle``
    [rad] about ``about``, every origin times ``scale`` (1000: millimetres)."""
    import re

    text = re.sub(r"<mechscrew:expect[^>]*/>", "", _FOUR_BAR.read_text())
    axis = Rotation.from_rotvec(angle * np.array(about)).apply([0.0, 0.0, 1.0])
    pattern = re.compile(rf'(<(?:joint|loop) name="{pin}".*?<axis xyz=")0 0 1.0(")', re.S)
    text, n = pattern.subn(lambda m: m.group(1) + " ".join(repr(float(x)) for x in axis) + m.group(2), text, count=1)
    assert n == 1
    text = re.sub(r'<origin xyz="([^"]*)"', lambda m: '<origin xyz="' + " ".join(
        repr(scale * float(x)) for x in m.group(1).split()) + '"', text)
    path.write_text(text)
    return urdf_ext.load(path)


@pytest.mark.parametrize(("pin", "about"), [("O", (1.0, 0.0, 0.0)), ("O", (0.0, 1.0, 0.0)), ("A", (1.0, 0.0, 0.0)),
                                            ("B", (0.0, 1.0, 0.0)), ("D", (1.0, 0.0, 0.0))])
def test_a_tilted_pin_is_an_angle_away(tmp_path: Path, pin: str, about: tuple[float, float, float]) -> None:
    """The bundled four-bar with one pin tilted by 1e-4 rad: turning that pin back is a rotation alone, so
    distance_rad is 1e-4 (and distance, its rotation-and-displacement measure, too), in metres and in
    millimetres alike, and the text gives it in radians. (To first order another pin's tilt can look
    nearer, and fails once applied: the distance is the nearest joint whose change holds.)"""
    theta = 1e-4
    metres = _four_bar_pin_tilted(tmp_path / "m.urdf", pin, about, theta)
    millimetres = _four_bar_pin_tilted(tmp_path / "mm.urdf", pin, about, theta, 1000.0)
    kept = []
    for model in (metres, millimetres):
        analysis = mechscrew.analyse(model)
        c = analysis.local.counts
        assert (c.net_freedom, c.redundant_constraints) == (0, 2)  # spatial: four independent twists
        assert analysis.near is not None
        nearest = analysis.near.nearest_kept
        assert nearest is not None and set(nearest.joints) == {"O", "A", "B", "D"}
        assert nearest.distance_rad == pytest.approx(theta, rel=0.03)
        assert nearest.distance == pytest.approx(theta, rel=0.03)
        kept.append(nearest)
        text = mechscrew.report.to_text(analysis)
        assert "nearest kept decision 0.0001 rad" in text
        (decision,) = [d for d in mechscrew.report.to_dict(analysis)["decisions"] if d["index"] == nearest.index]
        assert decision["distance_rad"] == pytest.approx(theta, rel=0.03)
    assert kept[1].distance_rad == pytest.approx(kept[0].distance_rad, rel=1e-6)
