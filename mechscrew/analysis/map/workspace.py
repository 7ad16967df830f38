"""Workspace singularity maps: every configuration of a grid (or scattered samples) classified.

:func:`workspace_map` holds a few driven joints at the values of a grid (``--grid``) or of
scattered samples (``--random``, a mapping of values), closes the loops at each (the rest of
the mechanism free), analyses the stack through the one pipeline and classifies each
configuration against the map's **generic counts**: the most common (F_N, C_N, idle, motions
left with the actuated joints locked, rank of M_N) among the configurations that closed (a tie
goes to the smallest counts). A map that is mostly singular therefore calls its singular
state generic (the summary of :mod:`mechscrew.report.map` says so): choose the grid
so that generic configurations are the majority. Each grid axis runs one way (strictly
increasing or decreasing): the continuation walks it in the order given.

Each configuration's class (``generic``, ``near-singular``, ``constraint singular``, ``actuation
singular``, ``idle change``, ``not closable``, ``open as given``) is described in
:mod:`mechscrew.analysis.map.classes` (:data:`CLASSES`, the code is the index); its counts come
from the one driver (:func:`mechscrew.analysis.driver.evaluate`).

The closure (:mod:`mechscrew.closure.grid`) is, on a grid, a **continuation along the grid
lines**: the first point of each line (along the last axis longer than 1) is closed by
continuation along the other axes, and
then all lines of a chunk step together along that axis, each configuration starting from
its closed neighbour with a secant predictor (:func:`mechscrew.closure.stack.close_stack`,
the driven joints held; what it leaves open is closed one by one by :func:`mechscrew.close`).
The result therefore does not depend on the chunk size. Scattered samples are put in Morton
order (:func:`mechscrew.analysis.map.order.morton_order`, each axis scaled to its range) and the
order is cut into chains of :data:`CHAIN` samples; each chain starts from the reference pose
and each next sample from the last closed one of its chain (from the reference pose when
that fails), all the chains of a chunk stepping together; the rows are written back in the
given order. The cut does not depend on the chunk size or the workers.

With ``output`` the columns are streamed chunk by chunk to memory-mapped files and packed
into one NPZ or written to Parquet row group by row group (:mod:`mechscrew.analysis.map.files`;
:func:`read_map` reads either back), so memory is bounded by the chunk size; the map returned
is then memory-mapped from an NPZ file (read into memory from Parquet).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections import Counter
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, overload

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis import driver
from mechscrew.analysis.map import cluster as workspace_map_dask
from mechscrew.analysis.map import files as workspace_map_io
from mechscrew.analysis.map.classes import CLASSES, INT_COLUMNS, classify, tally_chunk
from mechscrew.analysis.map.cluster import LazyMap
from mechscrew.analysis.map.connect import TlsFiles
from mechscrew.analysis.map.grid import MAX_SCATTERED, check_driven, driven_values, parse_grid, row_values
from mechscrew.analysis.map.order import morton_order
from mechscrew.analysis.map.result import CHUNK, WorkspaceMap
from mechscrew.analysis.map.schema import SCHEMA, metadata_of
from mechscrew.analysis.pipeline import Pipeline
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.closure.continuation import CHAIN, Closer, close_chains, close_lines
from mechscrew.closure.grid import first_column
from mechscrew.exceptions import OutputError, TrajectoryError
from mechscrew.io import output as _output
from mechscrew.io.progress import progress_bar
from mechscrew.utils import DEFAULT, Tolerances, one_thread
from urdf_ext import ClosedLoopModel

__all__ = ["CHUNK", "CLASSES", "MAX_CONFIGURATIONS", "MAX_SCATTERED", "SCHEMA", "LazyMap", "WorkspaceMap",
           "parse_grid", "read_map", "workspace_map"]

#: Most configurations in one map.
MAX_CONFIGURATIONS = 100_000_000


@dataclass(frozen=True)
class _Setup:
    """What a chunk needs besides its rows: small and picklable (the model pickles as its text)."""

    counting: driver.Setup
    driven: tuple[str, ...]
    close: bool
    tolerance: DesignTolerance

    @property
    def model(self) -> ClosedLoopModel:
        return self.counting.model

    def tools(self) -> tuple[Pipeline, Closer]:
        """The pipeline (made once per process and model: :func:`pipeline_for` caches it) and the closer."""
        pipeline = self.counting.pipeline()
        return pipeline, Closer(self.model, pipeline, self.driven, self.close)


@dataclass(frozen=True)
class _Job:
    """One chunk: whole grid lines (M, n, d) from their closed first points, or scattered rows (M, d)."""

    start: int
    values: np.ndarray
    first: np.ndarray | None = None
    first_closed: np.ndarray | None = None


def _sizes(units: int, per: int, share: int) -> Iterator[tuple[int, int]]:
    """(first, stop) of consecutive runs of ``units`` whole lines or chains, at most ``per`` a run;
    with ``share`` workers, runs of equal size whose number is a multiple of ``share``, so that
    the workers end together."""
    size = per
    if share > 0:
        count = share * -(-units // (share * per))
        size = max(1, -(-units // count))
    for start in range(0, units, size):
        yield start, min(units, start + size)


def _jobs(closer: Closer, grid: list[np.ndarray] | None, scattered: np.ndarray | None, reference: np.ndarray,
          chunk: int, share: int = 0) -> Iterator[_Job]:
    """The chunks, in order (on a grid, after closing the first column once, by continuation);
    ``share``: the number of workers sharing them (0: in this process)."""
    if grid is None:
        assert scattered is not None  # in chain order: whole chains a chunk
        chains = -(-scattered.shape[0] // CHAIN)
        for first_chain, stop_chain in _sizes(chains, max(1, chunk // CHAIN), share):
            yield _Job(first_chain * CHAIN, scattered[first_chain * CHAIN:stop_chain * CHAIN])
        return
    long = [i for i, a in enumerate(grid) if a.size > 1]
    k = long[-1]  # every later axis has one value: the lines along k are contiguous rows
    first_axes = [*grid[:k], grid[k][:1], *grid[k + 1:]]
    lines = int(np.prod([a.size for a in first_axes]))
    first, first_closed = np.empty((lines, reference.size)), np.zeros(lines, dtype=bool)
    column = first_column(closer, first_axes, reference)
    have, n = 0, grid[k].size
    for line, stop in _sizes(lines, max(1, chunk // n), share):
        while have < stop:  # the first points of these lines closed, no more
            q, closed = next(column)
            first[have:have + q.shape[0]], first_closed[have:have + q.shape[0]] = q, closed
            have += q.shape[0]
        values = row_values(grid, np.arange(line * n, stop * n)).reshape(stop - line, n, len(grid))
        yield _Job(line * n, values, first[line:stop], first_closed[line:stop])


def _run(setup: _Setup, job: _Job) -> tuple[int, dict[str, np.ndarray]]:
    """Close and analyse one chunk: its first row and its columns (the same wherever it runs)."""
    with one_thread():
        pipeline, closer = setup.tools()
        if job.first is None:
            q, closed, js = close_chains(closer, job.values, np.asarray(setup.model.q_ref, dtype=float))
            values = job.values
        else:
            assert job.first_closed is not None
            q3, closed3, lines_js = close_lines(closer, job.first, job.first_closed, job.values)
            q, closed = q3.reshape(-1, q3.shape[-1]), closed3.reshape(-1)
            js = lines_js if lines_js is not None else kinematics.screws(setup.model, q, centres=True)
            values = job.values.reshape(-1, job.values.shape[-1])
        out = _columns(values.shape[0], values.shape[1], q.shape[1], None)
        out["values"][:], out["q"][:] = values, q
        # Counts, distances and residuals (taken as given: those whose loops or couplings are open are not closed).
        found = driver.evaluate(pipeline, q, closed, screws=js, tolerance=setup.tolerance, as_given=not setup.close)
        for key in (*INT_COLUMNS, "kept", "dropped", "change", "ambiguous", "residual", "closed"):
            out[key][:] = getattr(found, key)
    del out["distance"], out["code"]  # set once the generic counts are known
    return job.start, out


def _columns(n: int, d: int, nq: int, folder: Path | None) -> dict[str, np.ndarray]:
    specs: dict[str, tuple[tuple[int, ...], Any]] = {
        "values": ((n, d), float), "q": ((n, nq), float), "closed": ((n,), bool),
        **{key: ((n,), np.int32) for key in INT_COLUMNS},
        "kept": ((n,), float), "dropped": ((n,), float), "change": ((n,), np.int32), "ambiguous": ((n,), bool),
        "distance": ((n,), float), "code": ((n,), np.int8), "residual": ((n,), float),
    }
    if folder is None:
        return {name: np.zeros(shape, dtype=dtype) for name, (shape, dtype) in specs.items()}
    return {name: np.lib.format.open_memmap(folder / f"{name}.npy", mode="w+", dtype=dtype, shape=shape)
            for name, (shape, dtype) in specs.items()}


def _gather(parts: Iterator[tuple[int, dict[str, np.ndarray]]], out: dict[str, np.ndarray],
            sequence: np.ndarray | None, advance: Callable[[int], None]) -> Counter[tuple[int, ...]]:
    """Write the chunks' columns into the map's as they arrive (``sequence``: the rows' places in the
    user's order), and tally their closed rows' counts; ``advance``: the configurations done."""
    done = 0
    tally: Counter[tuple[int, ...]] = Counter()
    for start, part in parts:
        tally_chunk(part, tally)  # as the chunks arrive (on workers, while the others run)
        rows: slice | np.ndarray = slice(start, start + part["closed"].shape[0])
        if sequence is not None:  # back in the user's order
            rows = sequence[rows]
        for key, array in part.items():
            out[key][rows] = array
        done += part["closed"].shape[0]
        advance(done)
    return tally


def _writable(path: Path, driven: Sequence[str]) -> None:
    workspace_map_io.require(path, driven)
    _output.writable(path)  # never through a symbolic link
    if path.is_dir() or not path.parent.is_dir() or not os.access(path.parent, os.W_OK) \
            or (path.exists() and not os.access(path, os.W_OK)):
        raise OutputError(str(path), "cannot be written", "give a file in an existing, writable folder")


def workspace_map(
    model: ClosedLoopModel,
    grid: Mapping[str, Sequence[float]] | Mapping[str, np.ndarray] | None = None,
    *,
    samples: Mapping[str, Sequence[float]] | Mapping[str, np.ndarray] | None = None,
    close: bool = True,
    order: int = 6,
    actuated: Sequence[str] | None = None,
    tolerance: DesignTolerance | None = None,
    thresholds: Tolerances = DEFAULT,
    chunk: int = CHUNK,
    output: str | Path | None = None,
    progress: bool = False,
    workers: int = 0,
    scheduler: str | None = None,
    timeout: float = 60.0,
    tls: TlsFiles | None = None,
) -> WorkspaceMap:
    """Classify every configuration of a grid of driven values, or of scattered samples.

    Args:
        model: The mechanism.
        grid: Joint → the values of its grid axis [rad or m]; the map is their Cartesian
            product in C order (the last joint fastest).
        samples: Joint → N values [rad or m]: scattered configurations (instead of ``grid``).
        close: Close the loops at each configuration (continuation along the grid lines),
            the driven joints held; otherwise the reference pose with the driven values, not
            closed where its loops or couplings are open (class ``open as given``).
        order: λ, 6 or 3.
        actuated: Joints locked for the actuation count (default: the driven joints).
        tolerance: Design tolerance of the near-singular class (default 1e-9 rad).
        thresholds: Rank thresholds.
        chunk: Configurations per chunk (whole grid lines); bounds the memory.
        output: An .npz or .parquet file (:mod:`mechscrew.analysis.map.files`) the columns are
            streamed to; the map returned is then read back from it (:func:`read_map`).
        progress: Draw a progress bar on stderr when it is a terminal
            (:func:`mechscrew.io.progress.progress_bar`).
        workers: Run the chunks on a ``dask.distributed`` ``LocalCluster`` of this many
            worker processes (one thread each; 0: in this process). The result is the
            serial one, bit for bit: every chunk starts from the same first column.
        scheduler: The address of an existing Dask scheduler to run the chunks on instead.
        timeout: Seconds to wait for the scheduler (or the LocalCluster) to answer [s].
        tls: The TLS files of a ``tls://`` scheduler (:class:`mechscrew.analysis.map.connect.TlsFiles`).

    Raises:
        TrajectoryError: Neither or both of ``grid`` and ``samples``, or malformed values.
        ConfigurationError: A driven joint is unknown or has more than one freedom.
        OutputError: ``output`` cannot be written, has a suffix other than .npz or .parquet, or
            is Parquet without pyarrow installed.
        ConfigurationError: ``workers`` or ``scheduler`` without ``dask.distributed`` installed,
            or no scheduler answered within ``timeout``.
    """
    if workers < 0:
        raise TrajectoryError("map", None, f"workers {workers}", "give 0 (this process) or more worker processes")
    driven, columns = driven_values(grid, samples)
    if workers and scheduler:
        raise TrajectoryError("map", None, "both workers and a scheduler given",
                              "give workers (a LocalCluster here) or a scheduler address, not both")
    check_driven(model, driven, "grid")
    shape = tuple(c.size for c in columns) if grid is not None else (columns[0].size,)
    n = int(np.prod(shape, dtype=np.int64))
    if n > MAX_CONFIGURATIONS:
        raise TrajectoryError("map", None, f"{n:,} configurations", f"give at most {MAX_CONFIGURATIONS:,}")
    if chunk < 1:
        raise TrajectoryError("map", None, f"chunk {chunk}", "give a chunk of at least 1 configuration")
    target = Path(output) if output is not None else None
    if target is not None:
        _writable(target, driven)
    tolerance = tolerance or DesignTolerance()
    actuated = tuple(driven if actuated is None else actuated)
    nq, _ = kinematics.sizes(model)
    folder = None
    if target is not None:
        try:
            folder = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
        except OSError as err:
            raise OutputError(str(target), f"cannot be written ({err.strerror or err})",
                              "give a file in an existing, writable folder") from err
    cluster = None
    try:
        setup = _Setup(driver.Setup(model, order, thresholds, actuated), driven, close, tolerance)
        # The workers start (and make their pipelines) while this process closes the first column.
        cluster = workspace_map_dask.Cluster(model.source, workers, scheduler, timeout, setup, tls) \
            if workers or scheduler else None
        with one_thread():
            _, closer = setup.tools()
            out = _columns(n, len(driven), nq, folder)
            reference = np.asarray(model.q_ref, dtype=float)
            scattered = np.stack(columns, axis=1) if samples is not None or n == 1 else None
            sequence = None
            if scattered is not None:  # chains of neighbours
                sequence = morton_order(scattered)
                scattered = scattered[sequence]
            grid_axes = columns if scattered is None else None
            # On workers the chunks shrink towards the end (the result does not depend on it).
            jobs = _jobs(closer, grid_axes, scattered, reference, chunk, max(workers, 2) if cluster else 0)
            parts = workspace_map_dask.run_chunks(cluster, _run, jobs) if cluster is not None else \
                (_run(setup, job) for job in jobs)
            with progress_bar(n, progress, "mapping", "configuration") as advance:
                tally = _gather(parts, out, sequence, advance)
            generic = classify(out, max(chunk, CHUNK), tally)
        meta = metadata_of(model, driven, shape, generic, actuated, tolerance, samples is not None)
        if target is None:
            return WorkspaceMap.from_columns(workspace_map_io.map_info(meta), out)
        workspace_map_io.write(out, meta, folder, target)  # type: ignore[arg-type]
    finally:
        if cluster is not None:
            cluster.close()
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
    return read_map(target)


@overload
def read_map(path: str | Path, lazy: Literal[False] = False) -> WorkspaceMap: ...


@overload
def read_map(path: str | Path, lazy: Literal[True]) -> LazyMap: ...


def read_map(path: str | Path, lazy: bool = False) -> WorkspaceMap | LazyMap:
    """A map written by :func:`workspace_map` with ``output``: an .npz or a .parquet file (by its suffix).

    Args:
        path: The file.
        lazy: Return a :class:`mechscrew.analysis.map.cluster.LazyMap` whose columns are dask
            arrays backed by the file (NPZ members memory-mapped, Parquet row groups read on
            demand) instead of reading the columns into memory.

    Raises:
        OutputError: The file is not a mechscrew map, or has another suffix, or is Parquet
            without pyarrow installed.
        ConfigurationError: ``lazy`` without dask installed.
    """
    if lazy:
        return workspace_map_dask.read_lazy(path, SCHEMA)
    meta, columns = workspace_map_io.read(path, SCHEMA)
    return WorkspaceMap.from_columns(workspace_map_io.map_info(meta), columns)
