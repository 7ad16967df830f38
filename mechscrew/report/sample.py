"""Reports of independent configurations (``mechscrew sample``): text, JSON (``mechscrew.sample/1``), CSV."""

from __future__ import annotations

import csv
import io
import json
import math
from collections import Counter
from collections.abc import Mapping
from typing import Any

from mechscrew.analysis.sample import Samples
from mechscrew.closure import as_given
from mechscrew.io.text import join_lines, plural

__all__ = ["SCHEMA", "open_note", "to_csv", "to_dict", "to_json", "to_text"]

SCHEMA = "mechscrew.sample/1"
_KEYS = ("net_freedom", "redundant_constraints", "idle", "mobility")


def _number(value: float) -> float | None:
    return None if math.isnan(value) else float(value)


def _states(samples: Samples) -> Counter[tuple[int, int, int, int]]:
    """How many closed configurations have each (F_N, C_N, idle, mobility)."""
    return Counter(
        tuple(int(getattr(samples, key)[k]) for key in _KEYS)  # type: ignore[misc]
        for k in range(len(samples)) if samples.closed[k]
    )


def to_dict(samples: Samples) -> dict[str, Any]:
    """The configurations' counts as plain data, following the ``mechscrew.sample/1`` contract.

    A configuration that is not closed has ``null`` counts (never -1) and rank margin, and is
    never ambiguous; one taken as given with its loops open keeps its closure residual.
    """
    rows = [{
        "closed": bool(samples.closed[k]),
        **{key: int(getattr(samples, key)[k]) if samples.closed[k] else None for key in _KEYS},
        "rank_margin": _number(samples.margin[k]) if samples.closed[k] else None,
        "closure_residual": _number(samples.residual[k]),
        "ambiguous": bool(samples.ambiguous[k] and samples.closed[k]),
    } for k in range(len(samples))]
    states = [{**dict(zip(_KEYS, state, strict=True)), "count": count}
              for state, count in sorted(_states(samples).items(), key=lambda item: -item[1])]
    return {"schema": SCHEMA, "model": samples.model, "source": samples.source, "configurations": len(samples),
            "closed": int(samples.closed.sum()), "states": states, "samples": rows}


def to_json(samples: Samples) -> str:
    """The configurations as JSON text."""
    return json.dumps(to_dict(samples), indent=2)


def to_csv(samples: Samples) -> str:
    """One row per configuration: closed, the counts, margin and residual."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["closed", *_KEYS, "rank_margin", "closure_residual", "ambiguous"])
    for row in to_dict(samples)["samples"]:
        writer.writerow([int(row["closed"]), *("" if row[key] is None else row[key] for key in _KEYS),
                         "" if row["rank_margin"] is None else row["rank_margin"],
                         "" if row["closure_residual"] is None else row["closure_residual"], int(row["ambiguous"])])
    return buffer.getvalue()


#: What to do about configurations open as given, in the library's terms (a front end words it
#: itself: ``fixes["sample.close"]``).
CLOSE_FIX = "sample them with close=True to close each from itself first"


def open_note(samples: Samples, fixes: Mapping[str, str] | None = None) -> str:
    """What is not counted and why, in one line: the configurations whose loops are open as given
    (how many, the largest residual, and the fix, ``fixes["sample.close"]`` or :data:`CLOSE_FIX`)
    and those that could not be closed; ``""`` when every configuration closed."""
    n, is_open = len(samples), samples.open
    note = as_given.open_note(is_open, samples.residual, "configurations",
                              (fixes or {}).get("sample.close", CLOSE_FIX))
    parts = [note] if note else []
    failed = int((~samples.closed & ~is_open).sum())
    if failed:
        parts.append(f"{failed} of {plural(n, 'configuration')} could not be closed and "
                     f"{'has' if failed == 1 else 'have'} no counts")
    return "; ".join(parts)


def to_text(samples: Samples, fixes: Mapping[str, str] | None = None) -> str:
    """How the configurations divide into states of constraint, most common first, and what is
    not counted (:func:`open_note`, with the front end's ``fixes``)."""
    n, closed = len(samples), int(samples.closed.sum())
    lines = [f"{samples.model}: {plural(n, 'configuration')}"
             + (f", {closed} closed" if closed != n else "")]
    if closed:
        lines += ["", f"  {'F_N':>5} {'C_N':>5} {'idle':>5} {'mobility':>8} {'configurations':>15}"]
    for (f_n, c_n, idle, mobility), count in sorted(_states(samples).items(), key=lambda item: -item[1]):
        lines.append(f"  {f_n:>5} {c_n:>5} {idle:>5} {mobility:>8} {count:>8} ({100.0 * count / max(closed, 1):.1f} %)")
    note = open_note(samples, fixes)
    if note:
        lines += ["", note[0].upper() + note[1:] + "."]
    ambiguous = int((samples.ambiguous & samples.closed).sum())
    if ambiguous:
        lines += ["", f"{plural(ambiguous, 'configuration')} {'has' if ambiguous == 1 else 'have'} a rank margin "
                      "too small to trust."]
    return join_lines(lines)  # names escaped: a control character cannot add a line
