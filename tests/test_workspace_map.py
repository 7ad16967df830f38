"""Workspace maps: classes against sweeps and closed forms, streaming, the command line."""

from __future__ import annotations

import importlib
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.map.workspace import CLASSES, parse_grid, read_map, workspace_map
from mechscrew.cli.main import main
from mechscrew.closure.pose import CLOSURE_TOL, residual_norm
from mechscrew.exceptions import OutputError, TrajectoryError

from ._builders import four_bar

MODELS = Path(__file__).resolve().parent.parent / "models"
CODE = {name: i for i, name in enumerate(CLASSES)}


def _four_bar_toggles() -> tuple[float, float]:
    """models/four_bar.urdf (crank 1.5, coupler 4, rocker 3, ground 4; crank at 60° at q = 0):
    the crank angles [rad, from the reference] where crank and coupler are collinear,
    extended (|OB| = 1.5 + 4) and folded (|OB| = 4 − 1.5), by the law of cosines in O-B-D."""
    a, b, c, g = 1.5, 4.0, 3.0, 4.0
    extended = math.acos(((a + b) ** 2 + g ** 2 - c ** 2) / (2 * (a + b) * g))
    folded = math.acos(((b - a) ** 2 + g ** 2 - c ** 2) / (2 * (b - a) * g)) + math.pi  # A opposite B
    return extended - math.pi / 3, folded - math.pi / 3


def test_four_bar_toggle_cells_are_actuation_singular_where_the_closed_form_puts_them() -> None:
    """Driven by the crank O with the rocker D actuated: locking D leaves the crank free exactly
    when crank and coupler are collinear, at the two ends of this grid; the sweep agrees."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    extended, folded = _four_bar_toggles()
    values = np.linspace(extended, folded, 13)
    result = workspace_map(model, {"O": values}, actuated=["D"])
    expected = np.full(13, CODE["generic"])
    expected[[0, -1]] = CODE["actuation singular"]
    assert result.code.tolist() == expected.tolist()
    assert result.generic == {"net_freedom": 1, "redundant_constraints": 3, "idle": 0, "locked_remaining": 0}
    line = mechscrew.sweep(model, {"O": values}, actuated=["D"])
    assert np.array_equal(line.closed, result.closed)
    for key in ("net_freedom", "redundant_constraints", "idle", "locked_remaining"):
        assert np.array_equal(getattr(line, key), getattr(result, key)), key
    assert np.array_equal(line.singular, result.code >= CODE["constraint singular"])
    # The closed configurations are the sweep's (the same branch, by continuation).
    assert np.allclose(np.cos(result.q), np.cos(line.q), atol=1e-7)
    assert np.allclose(np.sin(result.q), np.sin(line.q), atol=1e-7)


@pytest.mark.slow
def test_triple_rocker_crank_closes_exactly_within_its_dead_centres(tmp_path: Path) -> None:
    """Crank 1, coupler 1, rocker 1.2, ground 2 (not Grashof): the crank reaches |θ| ≤ θ*, where
    |AD|² = 1 + 4 − 4 cos θ* = (1 + 1.2)²; beyond, the configurations are not closable."""
    model = four_bar(tmp_path / "rocker.urdf", 1.0, 1.0, 1.2, 2.0, 0.0)
    dead = math.acos((1 + 4 - 2.2 ** 2) / 4)
    values = np.linspace(-2.0, 2.0, 41)
    result = workspace_map(model, {"O": values})
    assert np.array_equal(result.closed, np.abs(values) <= dead)
    assert np.array_equal(result.code == CODE["not closable"], np.abs(values) > dead)
    assert np.all(result.net_freedom[~result.closed] == -1) and np.all(np.isnan(result.distance[~result.closed]))
    assert max(residual_norm(model, q)[0] for q in result.q[result.closed]) < CLOSURE_TOL
    line = mechscrew.sweep(model, {"O": values})
    assert np.array_equal(line.closed, result.closed)


def test_tsai_constraint_singular_cells_are_exactly_those_in_the_base_plane() -> None:
    """Leg 0 swung about its first U axis (the y axis at A0) through the base plane: the platform
    is in the plane z = 0 exactly in the row UA0_r0 = 0, where the three constraint couples are
    horizontal and F_N rises from 3 to 4."""
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    swing, lengths = np.linspace(-0.25, 0.25, 5), np.linspace(-0.125, 0.125, 3)
    result = workspace_map(model, {"UA0_r0": swing, "P0": lengths})
    assert result.shape == (5, 3) and result.closed.all()
    height = np.array([kinematics.link_placements(model, q, ["platform"])["platform"][2, 3] for q in result.q])
    in_plane = np.abs(height) < 1e-9
    assert in_plane.sum() == 3 and np.all(result.values[in_plane, 0] == 0.0)
    assert np.array_equal(result.code == CODE["constraint singular"], in_plane)
    assert np.all(result.net_freedom[in_plane] == 4) and np.all(result.net_freedom[~in_plane] == 3)
    # Leg 0 (length 0.5 + P0 from A0) tilted by UA0_r0 out of the plane: |z| = (0.5 + P0) |sin UA0_r0|.
    assert np.allclose(np.abs(height), (0.5 + result.values[:, 1]) * np.abs(np.sin(result.values[:, 0])), atol=1e-9)
    # The driven joints are held at the grid's values.
    held = np.array([[kinematics.joint_values(model, q)[j] for j in ("UA0_r0", "P0")] for q in result.q])
    assert np.array_equal(held, result.values)


def test_the_chunk_size_and_the_file_change_nothing(tmp_path: Path) -> None:
    """Continuation runs along whole grid lines from a first column closed once: one line a chunk
    gives the same map bit for bit, and the NPZ read back equals the map in memory."""
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    grid = {"UA0_r0": np.linspace(-0.25, 0.25, 3), "P0": np.linspace(-0.125, 0.125, 4)}
    whole = workspace_map(model, grid)
    lines = workspace_map(model, grid, chunk=1, output=tmp_path / "m.npz")
    again = read_map(tmp_path / "m.npz")
    for other in (lines, again):
        for key in ("values", "q", "closed", "net_freedom", "locked_remaining", "rank", "distance", "code"):
            assert np.array_equal(getattr(whole, key), getattr(other, key), equal_nan=True), key
        assert other.driven == ("UA0_r0", "P0") and other.shape == (3, 4) and other.generic == whole.generic
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.npz"]  # the column files are gone


def test_parse_grid() -> None:
    grid = parse_grid("O=0:1:5, D=-1:1:3")
    assert list(grid) == ["O", "D"] and np.array_equal(grid["O"], [0, 0.25, 0.5, 0.75, 1]) and grid["D"].size == 3
    for bad in ("O=0:1", "O=a:1:3", "O=0:1:1", "=0:1:3", "O=0:1:3,O=0:2:3", "O=0:nan:3"):
        with pytest.raises(TrajectoryError):
            parse_grid(bad)


def test_cli_writes_the_columns_and_the_picture(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, picture = tmp_path / "m.npz", tmp_path / "m.png"
    code = main(["map", str(MODELS / "tsai_3upu_base_plane.urdf"), "--grid", "UA0_r0=-0.25:0.25:3,P0=0:0.1:2",
                 "-o", str(out), "--plot", str(picture)])
    assert code == 0
    text = capsys.readouterr().out
    assert "constraint singular" in text and "6 configurations" in text
    result = read_map(out)
    assert result.counts()["constraint singular"] == 2 and result.counts()["generic"] == 4
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=-1:1:2", "--random", "5", "--seed", "3",
                 "-o", str(out)]) == 0
    scattered = read_map(out)
    assert scattered.scattered and len(scattered) == 5 and np.all(np.abs(scattered.values) <= 1)
    assert np.array_equal(scattered.values[:, 0], np.random.default_rng(3).uniform(-1, 1, 5))
    given = np.array([[0.25, 0.0], [-0.25, 0.1], [0.125, 0.0], [0.0, 0.1]])  # the last in the base plane
    np.save(tmp_path / "given.npy", given)
    assert main(["map", str(MODELS / "tsai_3upu_base_plane.urdf"), "--samples", str(tmp_path / "given.npy"),
                 "--driven", "UA0_r0,P0", "-o", str(out)]) == 0
    from_file = read_map(out)
    assert np.array_equal(from_file.values, given) and from_file.code.tolist() == [0, 0, 0, 2]


@pytest.mark.parametrize("args", [
    ["--grid", "O=0:1"],
    ["--grid", "O=0:1:x"],
    ["--grid", "NOPE=0:1:3"],
    ["--grid", "O=0:1:3", "-o", "/nonexistent-folder/m.npz"],
    ["--grid", "O=0:1:3", "-o", "m.txt"],
    ["--grid", "O=0:1:3", "--plot", "m.pdf"],
    ["--grid", "O=0:1:3", "--chunk", "0"],
    ["--grid", "O=0:1:3", "--workers", "-1"],
    [],
    ["--samples", "missing.npy"],
    ["--samples", "missing.npy", "--driven", "O"],
    ["--samples", "missing.npy", "--driven", "O", "--grid", "O=0:1:3"],
    ["--grid", "O=1:1:3"],  # a zero-width axis: repeated configurations
    ["--grid", "O=0:1:3", "--driven", "O"],  # --driven names --samples columns
    ["--grid", "O=0:1:3", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
    ["--grid", "O=0:1:3", "--plot", "/nonexistent-folder/m.png"],  # refused before the map is computed
    ["--grid", "O=0:1:3", "-o", "/proc/m.npz"],  # a folder where nothing can be made
    ["--grid", "O=0:1:3", "--random", "10000001"],  # more scattered samples than a map takes
])
def test_bad_input_is_one_line_and_exit_2(args: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    if "-o" not in args:
        args = [*args, "-o", "m.npz"]
    assert main(["map", str(MODELS / "four_bar.urdf"), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mechscrew: error:") and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "m.npz").exists()


def test_an_unsorted_axis_is_refused_not_walked() -> None:
    """Continuation walks each axis in the order given: a shuffled axis would jump across the
    workspace (and close onto other branches), so it is refused in one line."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    with pytest.raises(TrajectoryError, match="not strictly increasing or decreasing"):
        workspace_map(model, {"O": np.array([0.0, 0.3, 0.1])})
    with pytest.raises(TrajectoryError, match="not strictly increasing or decreasing"):
        workspace_map(model, {"O": np.array([0.2, 0.2])})
    down = workspace_map(model, {"O": np.linspace(0.3, 0.0, 4)})  # decreasing is a path too
    up = workspace_map(model, {"O": np.linspace(0.0, 0.3, 4)})
    assert np.allclose(down.q[::-1], up.q, atol=1e-9) and list(down.code) == list(up.code)[::-1]


def test_a_parquet_column_name_is_refused_before_any_work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("pyarrow")
    text = (MODELS / "four_bar.urdf").read_text().replace('"O"', '"code"')
    (tmp_path / "m.urdf").write_text(text)
    model = urdf_ext.load(tmp_path / "m.urdf")
    monkeypatch.setattr(sys.modules["mechscrew.analysis.map.workspace"], "_run", lambda *a: pytest.fail("computed"))
    with pytest.raises(OutputError, match="'code' has the name of a Parquet column"):
        workspace_map(model, {"code": np.linspace(0, 1, 5)}, output=tmp_path / "m.parquet")
    assert list(tmp_path.iterdir()) == [tmp_path / "m.urdf"]


_SERIAL_AND_PARALLEL = """
import numpy as np, urdf_ext
from mechscrew.analysis.map.workspace import workspace_map

if __name__ == "__main__":
    model = urdf_ext.load({model!r})
    grid = {{"UA0_r0": np.linspace(-0.25, 0.25, 5), "P0": np.linspace(-0.125, 0.125, 6)}}
    serial = workspace_map(model, grid, chunk=6)
    parallel = workspace_map(model, grid, chunk=6, workers=2)
    for key in ("values", "q", "closed", "net_freedom", "redundant_constraints", "idle", "locked_remaining", "rank",
                "distance", "code"):
        assert np.array_equal(getattr(serial, key), getattr(parallel, key), equal_nan=True), key
    print("identical", serial.counts()["constraint singular"])
"""


@pytest.mark.slow
def test_two_workers_give_the_serial_map_bit_for_bit(tmp_path: Path) -> None:
    """Five chunks of one grid line each on a 2-worker LocalCluster, in a child process with a
    time limit (a cluster that does not start cannot hang the suite)."""
    pytest.importorskip("distributed")
    script = tmp_path / "parallel.py"
    script.write_text(_SERIAL_AND_PARALLEL.format(model=str(MODELS / "tsai_3upu_base_plane.urdf")))
    env = {**os.environ, "PYTHONPATH": str(MODELS.parent)}
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["identical", "6"]


def test_near_singular_cells_lie_within_the_tolerance_of_the_base_plane() -> None:
    """The distance to the base-plane state grows with the tilt of leg 0 on either side, and the
    cells nearer than the tolerance (0.1 rad) are near-singular, the others generic."""
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    swing = np.linspace(-0.25, 0.25, 9)
    result = workspace_map(model, {"UA0_r0": swing, "P0": np.array([0.0])},
                           tolerance=mechscrew.DesignTolerance(0.1))
    plane = swing == 0.0
    assert np.all(result.code[plane] == CODE["constraint singular"]) and result.distance[plane][0] < 1e-9
    off = ~plane
    assert np.array_equal(result.code[off] == CODE["near-singular"], result.distance[off] < 0.1)
    assert 0 < np.sum(result.code == CODE["near-singular"]) < off.sum()
    right, left = result.distance[swing > 0], result.distance[swing < 0][::-1]
    assert np.all(np.diff(right) > 0) and np.allclose(right, left, rtol=1e-6)


def test_scattered_samples_closed_by_chains_of_neighbours_as_if_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    """150 crank angles in random order, 10 chains of 16 neighbours (Morton order): the same counts and
    configurations as each sample closed alone from the reference pose, written back in the given
    order, and bit for bit the same whatever the chunk size."""
    module = importlib.import_module("mechscrew.analysis.map.workspace")
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    crank = np.random.default_rng(5).uniform(-0.5, 0.5, 150)
    chained = workspace_map(model, samples={"O": crank})
    assert module.CHAIN == 16 and np.array_equal(chained.values[:, 0], crank) and chained.closed.all()
    for chunk in (1, 100, 1000):
        other = workspace_map(model, samples={"O": crank}, chunk=chunk)
        for key in ("q", "closed", "net_freedom", "locked_remaining", "rank", "distance", "code"):
            assert np.array_equal(getattr(chained, key), getattr(other, key), equal_nan=True), (chunk, key)
    monkeypatch.setattr(module, "CHAIN", 1)
    alone = workspace_map(model, samples={"O": crank})
    for key in ("closed", "net_freedom", "redundant_constraints", "idle", "locked_remaining", "rank", "code"):
        assert np.array_equal(getattr(chained, key), getattr(alone, key)), key
    assert np.allclose(np.cos(chained.q), np.cos(alone.q), atol=1e-8)
    assert np.allclose(np.sin(chained.q), np.sin(alone.q), atol=1e-8)
    assert max(residual_norm(model, q)[0] for q in chained.q) < CLOSURE_TOL
    held = np.array([kinematics.joint_values(model, q)["O"] for q in chained.q])
    assert np.array_equal(held, crank)


def test_morton_order_puts_neighbours_together() -> None:
    from mechscrew.analysis.map.order import morton_order

    points = np.array([[0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0], [0.1, 0.1]])
    assert morton_order(points).tolist() == [0, 4, 3, 2, 1]  # x in the lower bit of each pair: (1, 0) before (0, 1)
    shuffled = np.random.default_rng(0).permutation(100)
    line = np.linspace(-3.0, 7.0, 100)[shuffled, None]
    assert np.array_equal(line[morton_order(line), 0], np.sort(line[:, 0]))  # one axis: sorted
    assert morton_order(np.zeros((3, 2))).tolist() == [0, 1, 2]  # equal keys keep their order


def _crank_gap(model: urdf_ext.ClosedLoopModel, turns: np.ndarray) -> np.ndarray:
    """models/four_bar.urdf with its crank O turned alone by ``turns`` [rad]: the coupler turns with it
    about O, so pin B (at |OB| from O) leaves the rocker's by 2 |OB| sin(turn / 2); over the model's
    characteristic length, the loop residual [-]."""
    b = np.array([0.75 + 3.631675632008827, 1.299038105676658 + 1.6765834616485056])
    return 2.0 * np.linalg.norm(b) * np.abs(np.sin(turns / 2.0)) / kinematics.characteristic_length(model)


def test_a_four_bar_mapped_as_given_is_open_but_at_its_reference_pose() -> None:
    """Without closure each cell is the reference pose with the crank set: only O = 0 closes. The other 8
    are open as given (their own class, not 'not closable'), keep the residual of the closed form, and
    have no counts; with closure all 9 are generic."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    turns = np.linspace(-1.0, 1.0, 9)
    given = workspace_map(model, {"O": turns}, close=False)
    assert given.closed.tolist() == [False] * 4 + [True] + [False] * 4 and given.open.sum() == 8
    assert given.code.tolist() == [CODE["open as given"]] * 4 + [CODE["generic"]] + [CODE["open as given"]] * 4
    assert given.counts()["open as given"] == 8 and given.counts()["not closable"] == 0
    assert given.residual[4] < 1e-12 and given.residual == pytest.approx(_crank_gap(model, turns), rel=1e-9, abs=1e-12)
    assert np.all(given.net_freedom[given.open] == -1) and np.all(given.rank[given.open] == -1)
    assert np.all(np.isnan(given.distance[given.open])) and given.net_freedom[4] == 1
    closed = workspace_map(model, {"O": turns})
    assert closed.closed.all() and not closed.open.any() and closed.counts()["generic"] == 9
    assert np.all(closed.residual < CLOSURE_TOL)


def test_a_broken_coupling_is_open_on_a_map(tmp_path: Path) -> None:
    """j2 mimics j1 twice over: j1 set alone breaks the coupling by 2 |j1| rad, open except at 0."""
    from ._builders import mimic_pair

    model = mimic_pair(tmp_path / "mimic.urdf")
    values = np.array([-0.3, 0.0, 0.1, 0.4])
    result = workspace_map(model, {"j1": values}, close=False)
    assert result.closed.tolist() == [False, True, False, False]
    assert result.residual == pytest.approx(2.0 * np.abs(values), abs=1e-15)
    assert workspace_map(model, {"j1": values}).closed.all()


def test_an_assembled_map_as_given_is_unchanged(tmp_path: Path) -> None:
    """A joint outside the four-bar's loop driven: every cell closes as given, and the map without closure
    holds exactly the columns and summary of the map with closure (no class or note added)."""
    from mechscrew.analysis.map import files as workspace_map_io
    from mechscrew.report import map as workspace_map_report

    from ._builders import four_bar_with_tip

    model = four_bar_with_tip(tmp_path / "tip.urdf")
    grid = {"T": np.linspace(-1.0, 1.0, 7)}
    given, closed = workspace_map(model, grid, close=False), workspace_map(model, grid)
    assert given.closed.all() and not given.open.any() and np.all(given.residual < 1e-12)
    for name in workspace_map_io.COLUMNS:
        assert np.array_equal(getattr(given, name), getattr(closed, name), equal_nan=True), name
    text = workspace_map_report.to_text(given)
    assert text == workspace_map_report.to_text(closed) and "open" not in text and "note" not in text
    assert [line.split()[0] for line in text.splitlines()[2:]] == ["generic", "near-singular", "constraint",
                                                                   "actuation", "idle", "not"]


def test_on_a_terminal_a_map_shows_one_bar(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """On a terminal the map's configurations advance one tqdm bar (a rate, no hand-made counter); to a
    pipe nothing is drawn."""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:6", "-o", str(tmp_path / "m.npz")]) == 0
    err = capsys.readouterr().err
    assert "mapping:" in err and "configuration/s" in err and "of 6 configurations" not in err
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:6", "-o", str(tmp_path / "n.npz")]) == 0
    assert capsys.readouterr().err == ""
