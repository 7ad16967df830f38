"""Workspace maps on Dask: an existing scheduler, an unreachable one, the progress bar, lazy results."""

from __future__ import annotations

import builtins
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import workspace_map_dask
from mechscrew.cli import main
from mechscrew.exceptions import ConfigurationError
from mechscrew.workspace_map import read_map, workspace_map

distributed = pytest.importorskip("distributed")
da = pytest.importorskip("dask.array")

MODELS = Path(__file__).resolve().parent.parent / "models"
KEYS = ("values", "q", "closed", "net_freedom", "redundant_constraints", "idle", "locked_remaining", "rank",
        "distance", "code", "residual")
GRID = {"UA0_r0": np.linspace(-0.25, 0.25, 5), "P0": np.linspace(-0.125, 0.125, 4)}


@pytest.fixture(scope="module")
def tsai() -> urdf_ext.ClosedLoopModel:
    return urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")


@pytest.fixture(scope="module")
def cluster() -> object:
    """A one-worker cluster in this process, listening on the loopback (tcp, not inproc)."""
    import logging

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                  silence_logs=logging.ERROR) as running:
        yield running


def _same(a: mechscrew.WorkspaceMap, b: mechscrew.WorkspaceMap) -> None:
    for key in KEYS:
        assert np.array_equal(getattr(a, key), getattr(b, key), equal_nan=True), key
    assert a.generic == b.generic and a.shape == b.shape and a.driven == b.driven


def test_a_map_on_an_existing_scheduler_is_the_serial_one_bit_for_bit(tsai: urdf_ext.ClosedLoopModel,
                                                                      cluster: object, tmp_path: Path) -> None:
    address = cluster.scheduler_address  # type: ignore[attr-defined]
    assert address.startswith("tcp://127.0.0.1:")
    serial = workspace_map(tsai, GRID, chunk=4)
    _same(serial, workspace_map(tsai, GRID, chunk=4, scheduler=address, timeout=10))
    assert serial.counts()["constraint singular"] == 4
    rng = np.random.default_rng(2)  # scattered: 10 chains of 16 neighbours, 4 a chunk
    samples = {"UA0_r0": rng.uniform(-0.25, 0.25, 150), "P0": rng.uniform(-0.125, 0.125, 150)}
    _same(workspace_map(tsai, samples=samples), workspace_map(tsai, samples=samples, chunk=64, scheduler=address))
    assert main(["map", str(MODELS / "tsai_3upu_base_plane.urdf"), "--grid", "UA0_r0=-0.25:0.25:5,P0=-0.125:0.125:4",
                 "--scheduler", address, "--chunk", "4", "-o", str(tmp_path / "m.npz")]) == 0
    _same(serial, read_map(tmp_path / "m.npz"))


def _closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_an_unreachable_scheduler_is_one_line_within_the_timeout(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    address = f"tcp://127.0.0.1:{_closed_port()}"
    start = time.perf_counter()
    with pytest.raises(ConfigurationError, match="no Dask scheduler answered within 1 s"):
        workspace_map(tsai, GRID, scheduler=address, timeout=1)
    assert time.perf_counter() - start < 10
    start = time.perf_counter()
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:3", "--scheduler", address,
                 "--connect-timeout", "1", "-o", str(tmp_path / "m.npz")]) == 2
    assert time.perf_counter() - start < 10
    err = capsys.readouterr().err
    assert err.startswith("mechscrew: error:") and err.count("\n") == 1 and address in err
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:3", "--scheduler", "nonsense://x",
                 "--connect-timeout", "1", "-o", str(tmp_path / "m.npz")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is not a scheduler address" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("address", ["garbage", "unreachable"])
def test_a_bad_scheduler_leaves_one_line_to_the_end_of_the_process(address: str, tmp_path: Path) -> None:
    """In a process of its own, to see what a half-made Client's finaliser prints at exit: nothing."""
    if address == "unreachable":
        address = f"tcp://127.0.0.1:{_closed_port()}"
    done = subprocess.run([sys.executable, "-m", "mechscrew.cli", "map", str(MODELS / "four_bar.urdf"), "--grid",
                           "O=0:1:3", "--scheduler", address, "--connect-timeout", "1", "-o", str(tmp_path / "m.npz")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith("mechscrew: error:") and done.stderr.count("\n") == 1, done.stderr


def test_the_progress_bar_is_distributeds_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    bar = workspace_map_dask.TerminalBar(200)
    bar(50)
    bar(200)
    captured = capsys.readouterr()
    assert captured.out == ""
    frames = captured.err.split("\r")
    assert "[          " in frames[1] and "| 0% Completed |" in frames[1]
    assert "| 25% Completed |" in frames[2] and "[##########  " in frames[2]
    assert "| 100% Completed |" in frames[3] and "#" * 40 in frames[3] and captured.err.endswith("\n")


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_a_lazy_map_is_backed_by_the_file(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path, suffix: str,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
        from mechscrew import workspace_map_io

        monkeypatch.setattr(workspace_map_io, "ROW_GROUP", 6)
    whole = workspace_map(tsai, GRID, output=tmp_path / f"m{suffix}")
    lazy = read_map(tmp_path / f"m{suffix}", lazy=True)
    assert isinstance(lazy, mechscrew.LazyMap) and isinstance(lazy.q, da.Array) and len(lazy) == 20
    assert lazy.q.shape == (20, 11) and lazy.values.shape == (20, 2)
    if suffix == ".parquet":
        assert lazy.code.chunks == ((6, 6, 6, 2),)  # one chunk a row group
    assert lazy.counts() == whole.counts() and lazy.generic == whole.generic and lazy.shape == (5, 4)
    assert float(lazy.distance[8:12].max().compute()) == float(np.max(whole.distance[8:12]))
    _same(whole, lazy.compute())
    memory = whole.to_dask(chunk=7)
    assert memory.code.chunks == ((7, 7, 6),) and memory.counts() == whole.counts()


def test_map_is_the_documented_name_and_does_not_shadow_the_builtin() -> None:
    assert mechscrew.map is workspace_map and "map" not in mechscrew.__all__
    space: dict[str, object] = {}
    exec("from mechscrew import *", space)  # noqa: S102 - the star import itself
    assert "map" not in space and "workspace_map" in space and builtins.map is map


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_a_lazy_map_never_mixes_two_versions_of_a_file(tmp_path: Path, suffix: str) -> None:
    """The graph's keys name the file as it was opened: a map rewritten at the same path is another
    graph (NPZ: the old members stay mapped; Parquet: reading the new file under the old map is refused)."""
    dask = pytest.importorskip("dask")
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    model = urdf_ext.load(Path(__file__).resolve().parent.parent / "models" / "four_bar.urdf")
    path = tmp_path / f"m{suffix}"
    workspace_map(model, {"O": np.linspace(0.0, 0.3, 7)}, output=path)
    old = read_map(path, lazy=True)
    workspace_map(model, {"O": np.linspace(0.5, 0.8, 7)}, output=path)
    new = read_map(path, lazy=True)
    assert old.values.name != new.values.name
    assert float(new.values.compute()[0, 0]) == 0.5
    if suffix == ".npz":
        first, second = dask.compute(old.values, new.values)
        assert float(first[0, 0]) == 0.0 and float(second[0, 0]) == 0.5
    else:
        with pytest.raises(mechscrew.MechscrewError, match="changed since it was opened lazily"):
            old.values.compute()
