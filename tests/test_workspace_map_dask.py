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
from mechscrew.analysis.map import cluster as workspace_map_dask
from mechscrew.analysis.map.workspace import read_map, workspace_map
from mechscrew.cli.main import main
from mechscrew.exceptions import ConfigurationError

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


@pytest.mark.slow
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


@pytest.mark.slow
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
@pytest.mark.slow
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
        from mechscrew.analysis.map import files as workspace_map_io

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


class _Loopback:
    """A server on the loopback for one test: silent (accepts and never answers) or garbage-replying."""

    def __init__(self, reply: bytes | None) -> None:
        import threading

        self.reply, self.conns = reply, []
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.sock.settimeout(0.2)
        self.address = f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.conns.append(conn)
            if self.reply is not None:
                conn.settimeout(2)
                try:
                    conn.recv(65536)
                    conn.sendall(self.reply)
                except OSError:
                    pass

    def close(self) -> None:
        self.stop.set()
        self.thread.join(5)
        for conn in self.conns:
            conn.close()
        self.sock.close()


@pytest.mark.parametrize("reply", [None, b"\xff" * 4096, (2**61).to_bytes(8, "little") * 64],
                         ids=["silent", "garbage", "huge-frame"])
@pytest.mark.slow
def test_a_server_that_is_no_scheduler_is_one_line_within_the_timeout(reply: bytes | None, tmp_path: Path) -> None:
    """distributed's own timeout bounds the TCP connection, not the handshake: a silent server
    kept mechscrew waiting 40-105 s; a garbage reply ended in a MemoryError traceback."""
    server = _Loopback(reply)
    try:
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "mechscrew.cli", "map", str(MODELS / "four_bar.urdf"), "--grid",
                               "O=0:1:3", "--scheduler", server.address, "--connect-timeout", "2", "-o",
                               str(tmp_path / "m.npz")], capture_output=True, text=True, timeout=60)
        took = time.perf_counter() - start
    finally:
        server.close()
    assert done.returncode == 2 and done.stdout == "", done.stderr
    assert done.stderr.startswith("mechscrew: error:") and done.stderr.count("\n") == 1, done.stderr
    assert server.address in done.stderr and "Traceback" not in done.stderr
    expected = "no Dask scheduler answered within 2 s" if reply is None else "answered, but not as a Dask scheduler"
    assert expected in done.stderr
    assert took < 20
    assert not (tmp_path / "m.npz").exists()


def _openssl(*args: str, cwd: Path) -> None:
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True, timeout=30)


def _certificates(folder: Path) -> None:
    """A certificate authority, and a scheduler's and a client's certificates signed by it."""
    _openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.pem", "-days", "2",
             "-subj", "/CN=mechscrew test CA", cwd=folder)
    for name in ("scheduler", "client"):
        _openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key", "-out", f"{name}.csr",
                 "-subj", f"/CN={name}", cwd=folder)
        _openssl("x509", "-req", "-in", f"{name}.csr", "-CA", "ca.pem", "-CAkey", "ca.key", "-CAcreateserial",
                 "-out", f"{name}.pem", "-days", "2", cwd=folder)


@pytest.mark.slow
def test_a_tls_scheduler_with_dasks_security(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    import logging
    import shutil

    if shutil.which("openssl") is None:
        pytest.skip("needs the openssl command to make certificates")
    from distributed.security import Security

    _certificates(tmp_path)
    pem = {name: str(tmp_path / name) for name in ("ca.pem", "scheduler.pem", "scheduler.key", "client.pem",
                                                   "client.key")}
    server = Security(tls_ca_file=pem["ca.pem"], tls_scheduler_cert=pem["scheduler.pem"],
                      tls_scheduler_key=pem["scheduler.key"], tls_worker_cert=pem["scheduler.pem"],
                      tls_worker_key=pem["scheduler.key"], tls_client_cert=pem["client.pem"],
                      tls_client_key=pem["client.key"], require_encryption=True)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tls",
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0", security=server,
                                  silence_logs=logging.ERROR) as running:
        address = running.scheduler_address
        assert address.startswith("tls://127.0.0.1:")
        tls = workspace_map_dask.dask_connect.TlsFiles(pem["ca.pem"], pem["client.pem"], pem["client.key"])
        _same(workspace_map(tsai, GRID, chunk=8), workspace_map(tsai, GRID, chunk=8, scheduler=address, timeout=20,
                                                                tls=tls))
        out = tmp_path / "m.npz"
        argv = ["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:3", "--scheduler", address,
                "--connect-timeout", "20", "-o", str(out)]
        assert main([*argv, "--tls-ca-file", pem["ca.pem"], "--tls-cert", pem["client.pem"], "--tls-key",
                     pem["client.key"]]) == 0
        assert out.exists()
        capsys.readouterr()
    # Refusals before connecting: a tls:// scheduler without its authority, files for a tcp:// one, a missing file.
    for extra, message in ([[], "a tls:// scheduler needs --tls-ca-file"],
                           [["--tls-ca-file", str(tmp_path / "missing.pem")], "is not a file"]):
        assert main([*argv, *extra]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err, err
    tcp = ["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:3", "--scheduler", "tcp://127.0.0.1:1",
           "-o", str(out), "--tls-ca-file", pem["ca.pem"]]
    assert main(tcp) == 2
    assert "TLS files are given for a scheduler that is not tls://" in capsys.readouterr().err
