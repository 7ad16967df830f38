"""A workspace map in memory (or memory-mapped from its NPZ file): one row per configuration."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from mechscrew.analysis.map import cluster as workspace_map_dask
from mechscrew.analysis.map.classes import CLASSES, INT_COLUMNS
from mechscrew.analysis.map.cluster import LazyMap
from mechscrew.analysis.results import ConfiguredColumns
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE, DesignTolerance
from mechscrew.utils import readonly

__all__ = ["CHUNK", "WorkspaceMap"]

#: Configurations per chunk (whole grid lines: at least one line).
CHUNK = 32768


@dataclass(frozen=True)
class WorkspaceMap(ConfiguredColumns):
    """Result of :func:`~mechscrew.analysis.map.workspace.workspace_map`: one row per configuration (C order
    over the grid).

    Counts of configurations that are not closed are −1, their distances NaN: those that could
    not be closed, and those taken as given whose loops or couplings are open (:attr:`open`).

    The configurations (``q``), whether each closed, their residuals and counts (F_N, C_N, idle,
    mobility, locked) are the columns every per-configuration result has
    (:class:`~mechscrew.analysis.results.ConfiguredColumns`); a map has besides:

    Attributes:
        model: Model name.
        source: File it was read from.
        driven: The driven joints, one column of ``values`` each.
        shape: The grid's shape, or ``(N,)`` for scattered samples.
        values: (N, d) driven values [rad or m].
        rank: Rank of ``M_N``.
        distance: First-order distance to the nearest other state of constraint [rad,
            lengths / L]: of the nearest kept decision, or of the farthest dropped one where
            the rank is below the generic rank.
        residual: As in :class:`~mechscrew.analysis.results.ConfiguredColumns` (NaN also in
            files written before the column was added).
        code: (N,) class code, an index into :data:`CLASSES`.
        generic: The generic counts (:data:`~mechscrew.analysis.results.COUNTS` → count); −1 when
            nothing closed.
        actuated: Joints locked for the actuation count.
        tolerance: Design tolerance of the near-singular class.
        scattered: The rows are scattered samples, not a grid.
    """

    model: str
    source: str
    driven: tuple[str, ...]
    shape: tuple[int, ...]
    values: np.ndarray
    rank: np.ndarray
    distance: np.ndarray
    code: np.ndarray
    generic: Mapping[str, int]
    actuated: tuple[str, ...]
    tolerance: DesignTolerance = DEFAULT_TOLERANCE
    scattered: bool = False

    def __len__(self) -> int:
        return int(self.code.shape[0])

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
            **{key: ints(key) for key in INT_COLUMNS},
            distance=readonly(np.asarray(columns["distance"], dtype=float)),
            residual=readonly(np.asarray(columns["residual"], dtype=float)),
            code=readonly(np.asarray(columns["code"], dtype=np.int8), np.int8), generic=dict(info["generic"]),
            actuated=tuple(info["actuated"]), tolerance=info["tolerance"], scattered=bool(info["scattered"]))

    def to_dask(self, chunk: int = CHUNK) -> LazyMap:
        """The columns as dask arrays of ``chunk`` rows a chunk (:func:`~mechscrew.analysis.map.workspace.read_map`
        with ``lazy=True`` gives the same backed by the file instead of memory)."""
        return workspace_map_dask.from_arrays(self, chunk)
