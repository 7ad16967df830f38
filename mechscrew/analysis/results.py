"""The results with one row per configuration, and the columns they share.

:class:`CountColumns` holds the integer counts of N configurations (one entry each), and is
the base of every result with one row per configuration:
:class:`StackResult` (what :meth:`~mechscrew.analysis.pipeline.Pipeline.evaluate` gives),
:class:`~mechscrew.analysis.sample.Samples`,
:class:`~mechscrew.analysis.sweep.Sweep` and :class:`~mechscrew.analysis.map.workspace.WorkspaceMap`
(:class:`~mechscrew.analysis.map.cluster.LazyMap` holds the same columns as dask arrays, by
these names). :class:`ConfiguredColumns` adds the configurations themselves, whether each is
closed and its closure residual, for the results of the drivers (sample, sweep, map).

:data:`COUNTS` is the one list of the count names that tell two states of constraint apart.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from mechscrew.closure.as_given import open_poses
from mechscrew.davies.rank import BatchedRanks, Spectrum
from mechscrew.utils import readonly

__all__ = ["COUNTS", "ConfiguredColumns", "CountColumns", "StackResult", "mobility_of"]

#: The counts that make a state of constraint (F_N, C_N, idle, locked): a transition is a change of
#: one of them, and a map's generic counts are these (with the rank of ``M_N``).
COUNTS = ("net_freedom", "redundant_constraints", "idle", "locked_remaining")


def mobility_of(net_freedom: Any, idle: Any) -> Any:
    """F_N − idle per configuration, −1 where the counts are −1 (not closed). Works on numpy and
    dask arrays alike (``np.where`` dispatches)."""
    return np.where(idle < 0, -1, net_freedom - idle)


@dataclass(frozen=True, kw_only=True)
class CountColumns:
    """The counts at each of N configurations (integer arrays of length N; −1 where a result
    leaves a configuration out: not closed).

    Attributes:
        net_freedom: F_N = F − m.
        redundant_constraints: C_N = λl + couplings − m.
        idle: Idle freedoms.
        locked_remaining: Non-idle motions left with the actuated freedoms locked (equal to
            ``mobility`` when nothing is actuated).
    """

    net_freedom: np.ndarray
    redundant_constraints: np.ndarray
    idle: np.ndarray
    locked_remaining: np.ndarray

    @cached_property
    def mobility(self) -> np.ndarray:
        """F_N − idle (−1 where the counts are)."""
        return readonly(mobility_of(np.asarray(self.net_freedom), np.asarray(self.idle)), None)


@dataclass(frozen=True, kw_only=True)
class ConfiguredColumns(CountColumns):
    """The counts with the N configurations they are of.

    Attributes:
        q: (N, nq) configurations analysed (closed where ``closed``).
        closed: (N,) whether each closed (was closed, or is closed as given).
        residual: (N,) largest loop-closure error (scaled) [-] or, taken as given, coupling
            error [rad or m], whichever is larger; NaN where the loops could not be closed.
    """

    q: np.ndarray
    closed: np.ndarray
    residual: np.ndarray

    def __len__(self) -> int:
        return int(self.q.shape[0])

    @property
    def open(self) -> np.ndarray:
        """(N,) configurations analysed as given whose loops or couplings are open (not closed, a
        finite residual); those that could not be closed are not among them."""
        return open_poses(self.closed, self.residual)


@dataclass(frozen=True, kw_only=True)
class StackResult(CountColumns):
    """Counts at each of N configurations (arrays of length N): the count columns
    (:class:`CountColumns`: ``net_freedom``, ``redundant_constraints``,
    ``idle``, ``mobility``, ``locked_remaining``) and the following.

    Attributes:
        motion: Rank of ``M_N`` with its margin, per configuration.
        locked_rank: Rank of ``M_N`` with the actuated freedoms' columns removed.
        margin: Smallest kept singular value of the ranked network, relative [-].
        locked_margin: The same with the actuated freedoms locked [-].
        residual: Largest first-order loop-closure error (scaled) [-].
        ambiguous: A rank decision had too small a gap to trust.
        spectra: The SVD of each block of ``M_N`` (length-normalised, as ranked), when asked
            for (:meth:`~mechscrew.analysis.pipeline.Pipeline.evaluate` with ``spectra``) and ranked whole (no reduced
            network); else empty.
    """

    motion: BatchedRanks
    locked_rank: np.ndarray
    margin: np.ndarray
    locked_margin: np.ndarray
    residual: np.ndarray
    ambiguous: np.ndarray
    spectra: tuple[Spectrum | None, ...] = ()

    def __len__(self) -> int:
        return int(self.net_freedom.shape[0])

    def counts(self, k: int) -> dict[str, int]:
        """The counts of configuration ``k`` by name (:data:`COUNTS`)."""
        return {key: int(getattr(self, key)[k]) for key in COUNTS}
