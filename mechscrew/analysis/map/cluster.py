"""Workspace maps on Dask: the chunks on a cluster, its progress bar, and lazy, file-backed results.

- :class:`Cluster` starts a ``dask.distributed`` ``LocalCluster`` (or connects to a scheduler)
  in a background thread, so that the workers start while this process closes the grid's
  first column; :func:`run_chunks` then runs the chunks on it, a bounded number at a time,
  and yields their results as they complete (the caller writes them out at once: memory
  stays bounded by the chunks in flight).
- :class:`TerminalBar` is distributed's text progress bar, drawn on stderr as results arrive.
- :class:`LazyMap` (:func:`read_lazy`, :meth:`mechscrew.WorkspaceMap.to_dask`) holds a map's
  columns as dask arrays backed by the file (NPZ members memory-mapped at their offset in
  the zip, Parquet read row group by row group), so a map larger than memory can be
  reduced without loading it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib.util
import multiprocessing
import sys
import threading
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mechscrew.analysis.map import connect as dask_connect
from mechscrew.analysis.map import files as workspace_map_io
from mechscrew.analysis.results import mobility_of
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE, DesignTolerance
from mechscrew.exceptions import ConfigurationError, OutputError

__all__ = ["CONNECT_TIMEOUT", "IN_FLIGHT", "Cluster", "LazyMap", "TerminalBar", "read_lazy", "run_chunks"]

#: Chunks in flight per worker: bounds the memory of results not yet written.
IN_FLIGHT = 2
#: Seconds to wait for a cluster or scheduler to answer.
CONNECT_TIMEOUT = 60.0
#: How the LocalCluster's worker processes start: forked where the platform can (measured
#: here: the cluster ready in 0.4 s instead of 1.0 s with ``spawn``, whose workers import
#: Python, distributed and mechscrew afresh), spawned elsewhere.
START_METHOD = "fork" if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods() \
    else "spawn"
_EXTRA = "install it: pip install 'mechscrew[dask]'"


def _check_distributed(source: str, option: str) -> None:
    """A one-line refusal when dask.distributed is not installed (without importing it here)."""
    try:
        found = importlib.util.find_spec("distributed") is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        raise ConfigurationError(source, option, "needs dask.distributed", _EXTRA, option=option)


class Cluster:
    """A Dask client, connected in a background thread from the moment this is made.

    Args:
        source: The model's file (named in errors).
        workers: Worker processes of a ``LocalCluster`` on this machine (one thread each).
        scheduler: The address of an existing scheduler instead.
        timeout: Seconds to wait for the scheduler or the cluster [s], the handshake
            included (distributed's own timeout bounds the TCP connection only).
        setup: What every job needs besides its rows (picklable, with a ``tools()`` method):
            scattered to every worker once connected, and each worker's ``tools()`` made then.
        tls: The TLS files of a ``tls://`` scheduler (Dask's Security).
    """

    def __init__(self, source: str, workers: int, scheduler: str | None, timeout: float = CONNECT_TIMEOUT,
                 setup: Any = None, tls: dask_connect.TlsFiles | None = None) -> None:
        self.source, self.workers, self.scheduler, self.timeout = source, workers, scheduler, timeout
        self.setup, self.shared, self.tls = setup, None, tls
        _check_distributed(source, "scheduler" if scheduler else "workers")
        if tls is not None:
            tls.check(source, scheduler)
        self._imported = threading.Event()
        self._resolved = False
        self._abandoned = False
        self._distributed: Any = None
        self._client: Any = None
        self._cluster: Any = None
        self._error: dask_connect.Failure | None = None
        self._closing: threading.Thread | None = None
        self._thread = threading.Thread(target=self._start, name="mechscrew-map-cluster", daemon=True)
        self._thread.start()

    def _start(self) -> None:
        import logging

        try:
            try:
                import distributed  # imported here, while the caller works
            finally:
                self._imported.set()

            self._distributed = distributed
            if self.scheduler is not None:
                distributed.comm.resolve_address(self.scheduler)  # a malformed address: ValueError, no connection
            self._resolved = True
            security = dask_connect.security(self.tls, self.scheduler)
            if self.scheduler is None:
                import dask

                with dask.config.set({"distributed.worker.multiprocessing-method": START_METHOD}):
                    self._cluster = distributed.LocalCluster(
                        n_workers=self.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address="127.0.0.1:0", silence_logs=logging.CRITICAL)  # errors reach the client;
                    # its HTTP server on a free port: never 8787, which another Dask may hold
            client = dask_connect.quiet_client(distributed)(self._cluster or self.scheduler, timeout=self.timeout,
                                                            set_as_default=False, security=security)
            self._client = client  # (the caller's dask default is kept)
            if self.setup is not None:  # each worker unpickles the model once and makes its pipeline now
                self.shared = client.scatter(self.setup, broadcast=True, hash=False)
                for address in client.scheduler_info().get("workers", {}):
                    client.submit(_warm, self.shared, workers=[address], pure=False, allow_other_workers=True)
        except BaseException as err:  # handed to the caller's thread, as words: the traceback would keep
            # a half-made Client alive, whose finaliser later prints its own timeout traceback
            text = " ".join(f"{type(err).__name__}: {err}".split())[:200]
            self._error = dask_connect.Failure(not self._resolved and isinstance(err, ValueError | TypeError), text,
                                               self._resolved and not isinstance(err, OSError | TimeoutError))
            del err
            dask_connect.collect_quietly()

    def ready(self) -> bool:
        """Whether the connection attempt is over (connected or failed)."""
        return not self._thread.is_alive()

    def client(self) -> Any:
        """The connected client.

        Raises:
            ConfigurationError: No scheduler answered in time, or the address is malformed.
        """
        if not dask_connect.wait(self._thread, self._imported, self.timeout):
            self._abandoned = True
        if self._client is None:
            where = self.scheduler or "a LocalCluster"
            option = "scheduler" if self.scheduler else "workers"
            if self._error is not None and self._error.address:
                raise ConfigurationError(self.source, where, f"is not a scheduler address ({self._error.text})",
                                         "give tcp://HOST:PORT or tls://HOST:PORT", option=option)
            if self._error is not None and self._error.answered and self.scheduler is not None:
                raise ConfigurationError(self.source, where, "answered, but not as a Dask scheduler "
                                         f"({self._error.text})", "check the address and the port (and tls:// "
                                         "with a CA file for a TLS scheduler)", option=option,
                                         hint="scheduler.answered")
            reason = f" ({self._error.text})" if self._error is not None else ""
            raise ConfigurationError(self.source, where, f"no Dask scheduler answered within {self.timeout:g} s"
                                     + reason, "start one or check the address (tcp://HOST:PORT)", option=option)
        return self._client

    def close(self, wait: bool = True) -> None:
        """Disconnect (and stop the LocalCluster this made); without ``wait``, in a background
        thread (a later ``close()`` waits for it). A connection still being attempted past
        its deadline is abandoned (its thread is a daemon)."""
        if self._abandoned or not dask_connect.wait(self._thread, self._imported, self.timeout):
            self._abandoned = True
            return
        parts, self._client, self._cluster = (self._client, self._cluster), None, None

        def stop() -> None:
            import logging

            quiet = logging.getLogger("distributed.batched")  # "Batched Comm Closed" (INFO) as the cluster stops
            level = quiet.level
            quiet.setLevel(logging.WARNING)
            try:
                for part in parts:
                    if part is not None:
                        with contextlib.suppress(Exception):  # closing is best effort
                            part.close()
            finally:
                quiet.setLevel(level)

        if any(part is not None for part in parts):
            self._closing = threading.Thread(target=stop, name="mechscrew-map-cluster-close", daemon=True)
            self._closing.start()
        if wait and self._closing is not None:
            self._closing.join(self.timeout + 30)


def _warm(setup: Any) -> None:
    """Make the worker's pipeline for this setup (the model unpickled once, then cached)."""
    setup.tools()


def run_chunks(cluster: Cluster, run: Callable[[Any, Any], Any], jobs: Iterator[Any]) -> Iterator[Any]:
    """``run(setup, job)`` for every job (the setup given to the cluster), yielded as they complete
    (not in order).

    The first job is made (on a grid: the first column closed) while the cluster starts and
    its workers make their pipelines; then the jobs run on the cluster, at most
    :data:`IN_FLIGHT` a worker at a time. (Running jobs here too until the cluster is ready
    was measured slower on 2 cores: the start-up then competes with them.)
    """
    try:
        job = next(jobs, None)  # on a grid: the first column closed here while the cluster starts
        client = cluster.client()
        shared = cluster.shared if cluster.shared is not None else client.scatter(cluster.setup, broadcast=True,
                                                                                  hash=False)
        count = len(client.scheduler_info().get("workers", {})) or cluster.workers or 1
        window = IN_FLIGHT * max(1, count)
        pending = cluster._distributed.as_completed(loop=client.loop)
        while job is not None:
            pending.add(client.submit(run, shared, job, pure=False))
            if pending.count() >= window:
                yield next(pending).result()
            job = next(jobs, None)
        for future in pending:
            yield future.result()
    finally:
        cluster.close(wait=False)  # while the caller classifies and writes; it waits at its end


class TerminalBar:
    """distributed's text progress bar (:class:`distributed.diagnostics.progressbar.TextProgressBar`),
    drawn on stderr and advanced as results are written, so the results keep streaming.

    Args:
        total: Configurations in the map.
    """

    def __init__(self, total: int) -> None:
        from distributed.diagnostics.progressbar import TextProgressBar

        class _Bar(TextProgressBar):  # type: ignore[misc]
            def _draw_bar(self, remaining: int, all: int, **kwargs: Any) -> None:  # distributed's names
                saved, sys.stdout = sys.stdout, sys.stderr
                try:
                    super()._draw_bar(remaining, all, **kwargs)
                finally:
                    sys.stdout = saved

            def _draw_stop(self, **kwargs: Any) -> None:
                sys.stderr.write("\n")
                sys.stderr.flush()

        self.total = total
        self._bar = _Bar([], scheduler="tcp://127.0.0.1:0", start=False)
        self._bar._draw_bar(total, total)

    def __call__(self, done: int) -> None:
        """Draw the bar with ``done`` configurations of the total done."""
        self._bar._draw_bar(self.total - done, self.total)
        if done >= self.total:
            self._bar._draw_stop()


@dataclass(frozen=True)
class LazyMap:
    """A workspace map whose columns are dask arrays (rows chunked), backed by its file.

    Attributes:
        model: Model name.
        source: File the model was read from.
        driven: The driven joints, one column of ``values`` each.
        shape: The grid's shape, or ``(N,)`` for scattered samples.
        columns: ``values`` (N, d) [rad or m], ``q`` (N, nq), ``closed``, the counts
            (``net_freedom``, ``redundant_constraints``, ``idle``, ``locked_remaining``,
            ``rank``), ``distance`` [rad, lengths / L], ``code``, ``residual`` [-] → dask array;
            each is an attribute too, as is ``mobility``
            (:func:`mechscrew.analysis.results.mobility_of`).
        generic: The generic counts.
        actuated: Joints locked for the actuation count.
        tolerance: Design tolerance of the near-singular class.
        scattered: The rows are scattered samples, not a grid.
        class_names: The class of each code.
    """

    model: str
    source: str
    driven: tuple[str, ...]
    shape: tuple[int, ...]
    columns: Mapping[str, Any]
    generic: Mapping[str, int]
    actuated: tuple[str, ...]
    tolerance: DesignTolerance = DEFAULT_TOLERANCE
    scattered: bool = False
    class_names: tuple[str, ...] = ()

    def __len__(self) -> int:
        return int(self.columns["code"].shape[0])

    def __getattr__(self, name: str) -> Any:
        columns = object.__getattribute__(self, "columns")
        if name in columns:
            return columns[name]
        if name == "mobility" and "net_freedom" in columns:  # as every per-configuration result has it
            return mobility_of(columns["net_freedom"], columns["idle"])
        raise AttributeError(name)

    def counts(self) -> dict[str, int]:
        """Number of configurations of each class (computed chunk by chunk)."""
        import dask.array as da

        found = da.bincount(self.columns["code"].astype(np.int64), minlength=len(self.class_names)).compute()
        return {name: int(n) for name, n in zip(self.class_names, found, strict=False)}

    def compute(self) -> Any:
        """The whole map in memory, a :class:`mechscrew.WorkspaceMap`."""
        import dask

        from mechscrew.analysis.map.workspace import WorkspaceMap

        names = list(self.columns)
        arrays = dict(zip(names, dask.compute(*(self.columns[k] for k in names)), strict=True))
        info = {field.name: getattr(self, field.name) for field in dataclasses.fields(self) if field.name != "columns"}
        return WorkspaceMap.from_columns(info, arrays)


def _version(path: str | Path) -> str:
    """The file as it is now: its resolved path, inode, modification time and size."""
    resolved = Path(path).resolve()
    found = resolved.stat()
    return f"{resolved}-{found.st_ino}-{found.st_mtime_ns}-{found.st_size}"


def _rows_of(path: str, version: str, group: int, name: str, driven: tuple[str, ...]) -> np.ndarray:
    """One row group of a Parquet map's column, from the file as it was opened lazily.

    Raises:
        OutputError: The file was replaced or changed since.
    """
    try:
        now = _version(path)
    except OSError:
        now = ""
    if now != version:
        raise OutputError(path, "changed since it was opened lazily", "open it again with read_map(path, lazy=True)")
    return workspace_map_io.read_parquet_rows(path, group, name, driven)


def read_lazy(path: str | Path, schema: str, chunk: int = workspace_map_io.ROW_GROUP) -> LazyMap:
    """A map file's columns as dask arrays: NPZ members memory-mapped, Parquet row groups read on demand.

    Args:
        path: An .npz or .parquet map.
        schema: The schema id the file must carry.
        chunk: Rows per dask chunk (NPZ; a Parquet chunk is a row group).

    Raises:
        OutputError: Not a mechscrew map.
        ConfigurationError: dask is not installed.
    """
    try:
        import dask
        import dask.array as da
    except ImportError as err:
        raise ConfigurationError(str(path), "lazy", "needs dask", _EXTRA, option="read_map") from err
    try:
        return _read_lazy(path, schema, chunk, dask, da)
    except (KeyError, ValueError, TypeError, AttributeError, IndexError, MemoryError) as err:
        raise OutputError(str(path), "cannot be read (" + " ".join(str(err).split()) + ")",
                          "give a file written by mechscrew map") from err


def _read_lazy(path: str | Path, schema: str, chunk: int, dask: Any, da: Any) -> LazyMap:
    meta = workspace_map_io.metadata(path, schema)
    info = workspace_map_io.map_info(meta)
    columns: dict[str, Any] = {}
    # The graph's keys name this file as it is now (a rewritten file, or another chunking, is another graph).
    version = f"{_version(path)}-{chunk}"
    if workspace_map_io.output_format(path) == "npz":
        members = workspace_map_io.with_added(workspace_map_io.npz_members(path))
        for name in workspace_map_io.COLUMNS:
            array = members[name]
            columns[name] = da.from_array(array, chunks=(max(1, chunk), *array.shape[1:]), asarray=False,
                                          name=f"mechscrew-map-{name}-{version}")
        workspace_map_io.check(path, meta, members)
        return LazyMap(columns=columns, **info)
    groups = workspace_map_io.parquet_row_groups(path, info["driven"])
    n = sum(groups)
    stored = workspace_map_io.stored_columns(path)
    first = {name: workspace_map_io.read_parquet_rows(path, 0, name, info["driven"]) if groups else None
             for name in stored}
    for name in workspace_map_io.COLUMNS:
        if name not in stored:  # added after the file was written: NaN, one chunk a row group
            columns[name] = da.full((n,), np.nan, chunks=(tuple(groups),)) if n else da.zeros((0,), dtype=float)
            continue
        sample = first[name]
        if sample is None or n == 0:
            columns[name] = da.zeros((0,), dtype=float)
            continue
        read = dask.delayed(_rows_of, pure=False)
        parts = [da.from_delayed(read(str(path), _version(path), g, name, info["driven"],
                                      dask_key_name=f"mechscrew-map-{name}-{g}-{version}"),
                                 shape=(rows, *sample.shape[1:]), dtype=sample.dtype) for g, rows in enumerate(groups)]
        columns[name] = da.concatenate(parts, axis=0)
    workspace_map_io.check(path, meta, columns)
    return LazyMap(columns=columns, **info)


def from_arrays(result: Any, chunk: int) -> LazyMap:
    """A map in memory (a :class:`mechscrew.WorkspaceMap`) as a :class:`LazyMap` of dask arrays."""
    import dask.array as da

    from mechscrew.analysis.map.workspace import CLASSES

    columns = {name: da.from_array(np.asarray(getattr(result, name)),
                                   chunks=(max(1, chunk), *np.shape(getattr(result, name))[1:]))
               for name in workspace_map_io.COLUMNS}
    return LazyMap(model=result.model, source=result.source, driven=result.driven, shape=result.shape,
                   columns=columns, generic=dict(result.generic), actuated=result.actuated,
                   tolerance=result.tolerance, scattered=result.scattered,
                   class_names=tuple(CLASSES))
