"""Evaluation in chunks: a long stack of poses runs through the pipeline in near-equal runs.

Each pose's counts do not depend on the other poses of its stack (where the reduced networks are
stack-independent), so the runs' results, put end to end, are those of the whole stack.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from mechscrew.analysis.results import StackResult

__all__ = ["EVALUATION_CHUNK", "joined", "runs"]

#: Most poses :meth:`~mechscrew.analysis.pipeline.Pipeline.evaluate` runs through at once: a longer
#: stack goes in near-equal runs, whose arrays stay in the processor's caches (measured: 17 % less time
#: per pose on the Delta, 13 % on the 6-SPS, in runs of 250 than in one stack of 1,000).
EVALUATION_CHUNK = 256


def runs(n: int, chunk: int = EVALUATION_CHUNK) -> list[tuple[int, int]]:
    """The (start, stop) of near-equal runs of at most ``chunk`` of ``n`` poses, in order."""
    bounds = np.linspace(0, n, -(-n // chunk) + 1).round().astype(int).tolist()
    return list(zip(bounds[:-1], bounds[1:], strict=True))


def joined(parts: list[StackResult]) -> StackResult:
    """One result of the results of consecutive runs of a stack (their arrays end to end; spectra none)."""
    return _stacked(parts)


def _stacked(items: list[Any]) -> Any:
    first = items[0]
    if isinstance(first, np.ndarray):
        return np.concatenate(items)
    if dataclasses.is_dataclass(first) and not isinstance(first, type):
        return type(first)(**{f.name: _stacked([getattr(item, f.name) for item in items])
                              for f in dataclasses.fields(first) if f.init})
    return first
