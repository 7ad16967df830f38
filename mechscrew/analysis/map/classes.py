"""The classes of a workspace map: the generic counts (the most common) and each configuration's class.

Classes (:data:`CLASSES`, the code is the index):

- ``generic``: the generic counts, no decision within the tolerance;
- ``near-singular``: the generic counts, but a rank decision within the design tolerance
  (:func:`mechscrew.analysis.distances.stack_distances`, as sweeps measure it), or one too close to call;
- ``constraint singular``: F_N or C_N differs from the generic counts;
- ``actuation singular``: only the motions left with the actuated joints locked differ;
- ``idle change``: only the number of idle freedoms differs;
- ``not closable``: the loops cannot be closed there (out of reach);
- ``open as given``: without closure, the loops or couplings are open as given
  (:func:`mechscrew.closure.as_given.given_closure`): no pose of the mechanism, so no counts.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping

import numpy as np

from mechscrew.analysis.results import COUNTS
from mechscrew.closure.as_given import open_poses

__all__ = ["CLASSES", "INT_COLUMNS", "classify", "tally_chunk"]

#: Class names; a configuration's ``code`` is the index.
CLASSES = ("generic", "near-singular", "constraint singular", "actuation singular", "idle change", "not closable",
           "open as given")
#: The integer columns: the counts and the rank of M_N, −1 where a configuration did not close.
INT_COLUMNS = (*COUNTS, "rank")


def tally_chunk(part: Mapping[str, np.ndarray], tally: Counter[tuple[int, ...]]) -> None:
    """Add a chunk's closed rows to the tally of their counts (F_N, C_N, idle, locked, rank)."""
    ok = np.asarray(part["closed"])
    if ok.any():
        stacked = np.stack([np.asarray(part[key])[ok] for key in INT_COLUMNS], axis=1)
        rows, counts = np.unique(stacked, axis=0, return_counts=True)
        tally.update({tuple(int(x) for x in r): int(c) for r, c in zip(rows, counts, strict=True)})


def classify(out: dict[str, np.ndarray], chunk: int, tally: Counter[tuple[int, ...]]) -> dict[str, int]:
    """The generic counts (the most common in the tally of the closed rows), then each row's class
    and distance."""
    n = out["code"].shape[0]
    if not tally:
        generic = dict.fromkeys(INT_COLUMNS, -1)
    else:
        best = max(tally.values())
        generic = dict(zip(INT_COLUMNS, min(key for key, c in tally.items() if c == best), strict=True))
    for start in range(0, n, chunk):
        part = slice(start, start + chunk)
        ok = np.asarray(out["closed"][part])
        col = {key: np.asarray(out[key][part])
               for key in (*INT_COLUMNS, "change", "ambiguous", "kept", "dropped", "residual")}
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
    return {key: int(generic[key]) for key in COUNTS}
