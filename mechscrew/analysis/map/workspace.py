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

Classes (:data:`CLASSES`, the code is the index):

- ``generic``: the generic counts, no decision within the tolerance;
- ``near-singular``: the generic counts, but a rank decision within the design tolerance
  (:func:`mechscrew.analysis.distances.stack_distances`, as sweeps measure it), or one too close to call;
- ``constraint singular``: F_N or C_N differs from the generic counts;
- ``actuation singular``: only the motions left with the actuated joints locked differ;
- ``idle change``: only the number of idle freedoms differs;
- ``not closable``: the loops cannot be closed there (out of reach);
- ``open as given``: without closure (``close=False``), the loops or couplings are open at the
  reference pose with the driven values (:func:`mechscrew.closure.as_given.given_closure`, the
  tolerance ``check`` holds a pose to): no pose of the mechanism, so no counts, its residual kept.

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
from mechscrew.analysis.actuation import actuated_freedoms
from mechscrew.analysis.distances import stack_distances
from mechscrew.analysis.map import cluster as workspace_map_dask
from mechscrew.analysis.map import files as workspace_map_io
from mechscrew.analysis.map.cluster import LazyMap
from mechscrew.analysis.map.connect import TlsFiles
from mechscrew.analysis.map.order import morton_order
from mechscrew.analysis.pipeline import Pipeline, pipeline_for
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE, DesignTolerance
from mechscrew.analysis.transitions import KEYS
from mechscrew.closure.as_given import given_closure, open_poses
from mechscrew.closure.grid import CHAIN, Closer, close_chains, close_lines, first_column
from mechscrew.exceptions import ConfigurationError, OutputError, TrajectoryError
from mechscrew.io import output as _output
from mechscrew.io import validate
from mechscrew.utils import DEFAULT, Tolerances, one_thread, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["CHUNK", "CLASSES", "SCHEMA", "LazyMap", "WorkspaceMap", "parse_grid", "read_map", "workspace_map"]

SCHEMA = "mechscrew.map/1"
#: Class names; a configuration's ``code`` is the index.
CLASSES = ("generic", "near-singular", "constraint singular", "actuation singular", "idle change", "not closable",
           "open as given")
#: Configurations per chunk (whole grid lines: at least one line).
CHUNK = 32768
#: Configurations analysed at once (a chunk is closed whole, then analysed in parts of this size).
_ANALYSED = 4096
#: Most scattered samples in one map (a grid goes to MAX_CONFIGURATIONS).
MAX_SCATTERED = 10_000_000
#: Most configurations in one map.
MAX_CONFIGURATIONS = 100_000_000


@dataclass(frozen=True)
class WorkspaceMap:
    """Result of :func:`workspace_map`: one row per configuration (C order over the grid).

    Counts of configurations that are not closed are −1, their distances NaN: those that could
    not be closed, and those taken as given whose loops or couplings are open (:attr:`open`).

    Attributes:
        model: Model name.
        source: File it was read from.
        driven: The driven joints, one column of ``values`` each.
        shape: The grid's shape, or ``(N,)`` for scattered samples.
        values: (N, d) driven values [rad or m].
        q: (N, nq) configurations analysed (closed where ``closed``).
        closed: (N,) whether the loops closed (were closed, or are closed as given).
        net_freedom: F_N.
        redundant_constraints: C_N.
        idle: Idle freedoms.
        locked_remaining: Non-idle motions left with the actuated joints locked.
        rank: Rank of ``M_N``.
        distance: First-order distance to the nearest other state of constraint [rad,
            lengths / L]: of the nearest kept decision, or of the farthest dropped one where
            the rank is below the generic rank.
        residual: Largest loop-closure error (scaled) [-] or, taken as given, coupling error
            [rad or m], whichever is larger; NaN where the loops could not be closed (and in
            files written before the column was added).
        code: (N,) class code, an index into :data:`CLASSES`.
        generic: The generic counts (``KEYS`` → count); −1 when nothing closed.
        actuated: Joints locked for the actuation count.
        tolerance: Design tolerance of the near-singular class.
        scattered: The rows are scattered samples, not a grid.
    """

    model: str
    source: str
    driven: tuple[str, ...]
    shape: tuple[int, ...]
    values: np.ndarray
    q: np.ndarray
    closed: np.ndarray
    net_freedom: np.ndarray
    redundant_constraints: np.ndarray
    idle: np.ndarray
    locked_remaining: np.ndarray
    rank: np.ndarray
    distance: np.ndarray
    residual: np.ndarray
    code: np.ndarray
    generic: Mapping[str, int]
    actuated: tuple[str, ...]
    tolerance: DesignTolerance = DEFAULT_TOLERANCE
    scattered: bool = False

    def __len__(self) -> int:
        return int(self.code.shape[0])

    @property
    def open(self) -> np.ndarray:
        """(N,) configurations taken as given whose loops or couplings are open (not closed, a
        finite residual); those that could not be closed are not among them."""
        return open_poses(self.closed, self.residual)

    def counts(self) -> dict[str, int]:
        """Number of configurations of each class (every class listed)."""
        found = np.bincount(np.asarray(self.code, dtype=int), minlength=len(CLASSES))
        return {name: int(n) for name, n in zip(CLASSES, found, strict=True)}

    @classmethod
    def from_columns(cls, info: Mapping[str, Any], columns: Mapping[str, np.ndarray]) -> WorkspaceMap:
        """A map from its fields (:func:`mechscrew.analysis.map.files.map_info`; ``class_names``
        ignored) and its columns (:data:`mechscrew.analysis.map.files.COLUMNS`), read-only and
        copied only where their type differs (a memory-mapped file's stay mapped)."""
        def ints(key: str) -> np.ndarray:  # as stored: no copy of a mapped file
            return readonly(np.asarray(columns[key]), None)

        return cls(
            model=info["model"], source=info["source"], driven=tuple(info["driven"]), shape=tuple(info["shape"]),
            values=readonly(np.asarray(columns["values"], dtype=float)),
            q=readonly(np.asarray(columns["q"], dtype=float)), closed=readonly(np.asarray(columns["closed"]), bool),
            net_freedom=ints("net_freedom"), redundant_constraints=ints("redundant_constraints"), idle=ints("idle"),
            locked_remaining=ints("locked_remaining"), rank=ints("rank"),
            distance=readonly(np.asarray(columns["distance"], dtype=float)),
            residual=readonly(np.asarray(columns["residual"], dtype=float)),
            code=readonly(np.asarray(columns["code"], dtype=np.int8), np.int8), generic=dict(info["generic"]),
            actuated=tuple(info["actuated"]), tolerance=info["tolerance"], scattered=bool(info["scattered"]))

    def to_dask(self, chunk: int = CHUNK) -> LazyMap:
        """The columns as dask arrays of ``chunk`` rows a chunk (:func:`read_map` with ``lazy=True``
        gives the same backed by the file instead of memory)."""
        return workspace_map_dask.from_arrays(self, chunk)


def parse_grid(spec: str | Sequence[str], source: str = "--grid") -> dict[str, np.ndarray]:
    """``NAME=a:b:n[,NAME=a:b:n...]`` → joint → n values from a to b [rad or m].

    Raises:
        TrajectoryError: The text is malformed, a count is below 2 or a joint given twice.
    """
    items = [part.strip() for text in ([spec] if isinstance(spec, str) else spec) for part in text.split(",")]
    out: dict[str, np.ndarray] = {}
    for item in items:
        name, _, rest = item.partition("=")
        fields = rest.split(":")
        if not name.strip() or len(fields) != 3:
            raise TrajectoryError(source, None, f"{item!r} is not NAME=START:STOP:COUNT",
                                  "give e.g. --grid O=0:3.14:50,D=-1:1:20")
        try:
            a, b, n = float(fields[0]), float(fields[1]), int(fields[2])
        except ValueError:
            raise TrajectoryError(source, None, f"{item!r}: START and STOP are numbers [rad or m], COUNT an integer",
                                  "give e.g. O=0:3.14:50") from None
        a = validate.value(a, source, "START")
        b = validate.value(b, source, "STOP")
        if not 2 <= n <= validate.MAX_SAMPLES:
            raise TrajectoryError(source, None, f"{item!r}: COUNT must lie in [2, {validate.MAX_SAMPLES}]",
                                  "give a count of grid values per joint")
        if name.strip() in out:
            raise TrajectoryError(source, None, f"{name.strip()} is given twice", "give each joint once")
        if a == b:
            raise TrajectoryError(source, None, f"{item!r}: START and STOP are equal",
                                  "give an axis of some width (or leave the joint out of the grid)")
        out[name.strip()] = np.linspace(a, b, n)
    return out


def _check_driven(model: ClosedLoopModel, names: Sequence[str], option: str) -> None:
    for joint in names:
        if not kinematics.is_joint(model, joint) or kinematics.joint_freedoms(model, joint) != 1:
            raise ConfigurationError(model.source, joint, "is not a one-freedom joint of the tree",
                                     f"give a revolute or prismatic <joint> of the file to {option}", option=option)


@dataclass(frozen=True)
class _Setup:
    """What a chunk needs besides its rows: small and picklable (the model pickles as its text)."""

    model: ClosedLoopModel
    order: int
    thresholds: Tolerances
    actuated: tuple[str, ...]
    driven: tuple[str, ...]
    close: bool
    tolerance: DesignTolerance

    def tools(self) -> tuple[Pipeline, Closer]:
        """The pipeline (made once per process and model: :func:`pipeline_for` caches it) and the closer."""
        names = pipeline_for(self.model, self.order, self.thresholds).names
        locked = actuated_freedoms(self.model, self.actuated, names) if self.actuated else []
        pipeline = pipeline_for(self.model, self.order, self.thresholds, tuple(locked))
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
        values = _row_values(grid, np.arange(line * n, stop * n)).reshape(stop - line, n, len(grid))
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
        out["values"][:], out["q"][:], out["closed"][:] = values, q, closed
        for start in range(0, q.shape[0], _ANALYSED):  # the analysis's temporaries stay in cache
            rows = slice(start, start + _ANALYSED)
            _analyse(pipeline, js.select(rows), closed[rows], setup.tolerance, out, rows, not setup.close)
    del out["distance"], out["code"]  # set once the generic counts are known
    return job.start, out


def _row_values(axes: Sequence[np.ndarray], rows: np.ndarray) -> np.ndarray:
    """(len(rows), d) grid values of the given C-order rows."""
    index = np.unravel_index(rows, tuple(a.size for a in axes))
    return np.stack([a[i] for a, i in zip(axes, index, strict=True)], axis=1)


def _columns(n: int, d: int, nq: int, folder: Path | None) -> dict[str, np.ndarray]:
    specs: dict[str, tuple[tuple[int, ...], Any]] = {
        "values": ((n, d), float), "q": ((n, nq), float), "closed": ((n,), bool),
        **{key: ((n,), np.int32) for key in workspace_map_io.INT_COLUMNS},
        "kept": ((n,), float), "dropped": ((n,), float), "change": ((n,), np.int32), "ambiguous": ((n,), bool),
        "distance": ((n,), float), "code": ((n,), np.int8), "residual": ((n,), float),
    }
    if folder is None:
        return {name: np.zeros(shape, dtype=dtype) for name, (shape, dtype) in specs.items()}
    return {name: np.lib.format.open_memmap(folder / f"{name}.npy", mode="w+", dtype=dtype, shape=shape)
            for name, (shape, dtype) in specs.items()}


def _analyse(pipeline: Pipeline, screws: kinematics.JointScrews, closed: np.ndarray, tolerance: DesignTolerance,
             out: dict[str, np.ndarray], rows: slice, as_given: bool = False) -> None:
    """Counts, distances and residuals of one chunk (the screws, with centres, of its configurations),
    written into the columns' rows. ``as_given``: the configurations were not closed, and those whose
    loops or couplings are open (by the residual the analysis computes) are not closed either."""
    n = len(screws)
    ints = {key: np.full(n, -1, dtype=np.int32) for key in workspace_map_io.INT_COLUMNS}
    kept, dropped, change = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, dtype=np.int32)
    ambiguous, residual = np.zeros(n, dtype=bool), np.full(n, np.nan)
    ok = np.array(closed, dtype=bool)
    if ok.any():
        js = screws if ok.all() else screws.select(ok)
        result = pipeline.evaluate(js, spectra=True)
        residual[ok] = result.residual
        distances = stack_distances(pipeline, js, np.asarray(result.motion.blocks), tolerance, result.spectra)
        given: np.ndarray | slice = slice(None)  # of the analysed configurations, those closed
        model = pipeline.model
        if as_given and (model.loops or model.couplings):
            residual[ok], given = given_closure(model, np.asarray(out["q"][rows])[ok], result.residual)
            ok[ok] = given
        for key in KEYS:
            ints[key][ok] = np.asarray(getattr(result, key))[given]
        ints["rank"][ok] = np.asarray(result.motion.rank)[given]
        kept[ok], dropped[ok], change[ok] = (np.asarray(d)[given] for d in distances)
        ambiguous[ok] = np.asarray(result.ambiguous)[given]
    for key, array in ints.items():
        out[key][rows] = array
    out["kept"][rows], out["dropped"][rows], out["change"][rows] = kept, dropped, change
    out["ambiguous"][rows], out["residual"][rows], out["closed"][rows] = ambiguous, residual, ok


def _tally(part: Mapping[str, np.ndarray], tally: Counter[tuple[int, ...]]) -> None:
    """Add a chunk's closed rows to the tally of their counts (F_N, C_N, idle, locked, rank)."""
    ok = np.asarray(part["closed"])
    if ok.any():
        stacked = np.stack([np.asarray(part[key])[ok] for key in (*KEYS, "rank")], axis=1)
        rows, counts = np.unique(stacked, axis=0, return_counts=True)
        tally.update({tuple(int(x) for x in r): int(c) for r, c in zip(rows, counts, strict=True)})


def _classify(out: dict[str, np.ndarray], chunk: int, tally: Counter[tuple[int, ...]]) -> dict[str, int]:
    """The generic counts (the most common in the tally of the closed rows), then each row's class
    and distance."""
    n = out["code"].shape[0]
    if not tally:
        generic = dict.fromkeys((*KEYS, "rank"), -1)
    else:
        best = max(tally.values())
        generic = dict(zip((*KEYS, "rank"), min(key for key, c in tally.items() if c == best), strict=True))
    for start in range(0, n, chunk):
        part = slice(start, start + chunk)
        ok = np.asarray(out["closed"][part])
        col = {key: np.asarray(out[key][part])
               for key in (*KEYS, "rank", "change", "ambiguous", "kept", "dropped", "residual")}
        code = np.zeros(ok.size, dtype=np.int8)
        code[(col["change"] != 0) | col["ambiguous"]] = 1
        code[col["idle"] != generic["idle"]] = 4
        code[col["locked_remaining"] != generic["locked_remaining"]] = 3
        code[(col["net_freedom"] != generic["net_freedom"])
             | (col["redundant_constraints"] != generic["redundant_constraints"])] = 2
        code[~ok] = 5
        code[open_poses(ok, col["residual"])] = 6
        out["code"][part] = code
        out["distance"][part] = np.where(col["rank"] < generic["rank"], col["dropped"], col["kept"])
    return {key: int(generic[key]) for key in KEYS}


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
    progress: Callable[[int], None] | None = None,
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
        progress: Called with the number of configurations done, when given.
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
    if (grid is None) == (samples is None):
        raise TrajectoryError("map", None, "give a grid or samples", "give exactly one of grid and samples")
    given = grid if grid is not None else samples
    assert given is not None
    driven = tuple(given)
    limit = MAX_SCATTERED if samples is not None else validate.MAX_SAMPLES
    columns = [validate.samples(np.asarray(given[j], dtype=float).reshape(-1, 1), "map", "driven values", limit,
                                "split the samples into several maps")[:, 0] for j in driven]
    if not driven or any(c.size < 1 for c in columns):
        raise TrajectoryError("map", None, "no driven values", "give at least one joint with values")
    if samples is not None and len({c.size for c in columns}) != 1:
        raise TrajectoryError("samples", None, "the driven joints have different numbers of values",
                              "give every joint the same count")
    if grid is not None:  # continuation walks each axis in the order given: it must be a path
        for joint, axis in zip(driven, columns, strict=True):
            steps = np.diff(axis)
            if axis.size > 1 and not (np.all(steps > 0) or np.all(steps < 0)):
                raise TrajectoryError("map", None, f"the grid values of {joint} are not strictly increasing or "
                                      "decreasing", "give each axis sorted, without repeated values (np.linspace)")
    if workers and scheduler:
        raise TrajectoryError("map", None, "both workers and a scheduler given",
                              "give workers (a LocalCluster here) or a scheduler address, not both")
    _check_driven(model, driven, "--grid")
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
        setup = _Setup(model, order, thresholds, actuated, driven, close, tolerance)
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
            done = 0
            tally: Counter[tuple[int, ...]] = Counter()
            for start, part in parts:
                _tally(part, tally)  # as the chunks arrive (on workers, while the others run)
                rows: slice | np.ndarray = slice(start, start + part["closed"].shape[0])
                if sequence is not None:  # back in the user's order
                    rows = sequence[rows]
                for key, array in part.items():
                    out[key][rows] = array
                done += part["closed"].shape[0]
                if progress is not None:
                    progress(done)
            generic = _classify(out, max(chunk, CHUNK), tally)
        meta = _metadata(model, driven, shape, generic, actuated, tolerance, samples is not None)
        if target is None:
            return WorkspaceMap.from_columns(workspace_map_io.map_info(meta), out)
        workspace_map_io.write(out, meta, folder, target)  # type: ignore[arg-type]
    finally:
        if cluster is not None:
            cluster.close()
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
    return read_map(target)


def _metadata(model: ClosedLoopModel, driven: tuple[str, ...], shape: tuple[int, ...], generic: Mapping[str, int],
              actuated: tuple[str, ...], tolerance: DesignTolerance, scattered: bool) -> dict[str, np.ndarray]:
    return {
        "schema": np.array(SCHEMA), "model": np.array(model.name), "source": np.array(model.source),
        "driven": np.array(driven, dtype=str), "shape": np.array(shape, dtype=np.int64),
        "class_names": np.array(CLASSES, dtype=str), "generic_keys": np.array(KEYS, dtype=str),
        "generic": np.array([generic[k] for k in KEYS], dtype=np.int64),
        "actuated": np.array(actuated, dtype=str),
        "scattered": np.array(len(shape) != len(driven) or scattered),
        "tolerance": np.array([tolerance.angle, np.nan if tolerance.length is None else tolerance.length]),
    }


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
