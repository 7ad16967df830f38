"""Reports of a sweep: the JSON contract (``mechscrew.sweep/1``), CSV, text and a plot."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from mechscrew.analysis.results import COUNTS
from mechscrew.analysis.sweep import PATH_STEP, SCHEMA, Stretch, Sweep, Transition
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE, FAR_DISTANCE
from mechscrew.closure import as_given
from mechscrew.io.text import escape_controls, join_lines, plural
from mechscrew.report.figure import picture_target, pyplot, save

__all__ = ["gap_note", "open_note", "plot", "to_csv", "to_dict", "to_json", "to_text", "transition_counts"]

#: Smallest distance drawn on the logarithmic axis of the sweep chart [rad or -]: a zero distance is drawn there.
_FLOOR = 1e-16


def _number(x: float) -> float | None:
    return None if not math.isfinite(float(x)) else float(x)


def _counts(sweep: Sweep, k: int) -> dict[str, int | None]:
    """Sample ``k``'s counts; ``None`` for a sample that did not close (no analysis)."""
    closed = bool(sweep.closed[k])
    return {key: int(getattr(sweep, key)[k]) if closed else None for key in COUNTS}


def _cell(value: float | int | None, spec: str = "") -> str:
    """A CSV cell: empty for a missing value (an unclosed sample's counts, a NaN margin)."""
    if value is None or isinstance(value, float) and not math.isfinite(value):
        return ""
    return format(value, spec)


def _sample_at(sweep: Sweep, k: int) -> dict[str, float]:
    if sweep.driven:
        return {j: float(v) for j, v in zip(sweep.driven, sweep.values[k], strict=True)}
    return {"sample": float(k)}


def _side(counts: Any) -> dict[str, int | None]:
    """Counts on one side of a transition; ``None`` where that side does not close."""
    return {k: None if int(v) < 0 else int(v) for k, v in dict(counts).items()}


def _transition(tr: Transition) -> dict[str, Any]:
    return {
        "at": dict(tr.at), "parameter": tr.parameter, "kind": tr.kind, "before": _side(tr.before),
        "after": _side(tr.after), "singular": _side(tr.singular), "finite": tr.finite, "limit": tr.limit,
        "margin": _number(tr.margin),
    }


def to_dict(sweep: Sweep) -> dict[str, Any]:
    """The sweep as plain data, following the ``mechscrew.sweep/1`` contract.

    A sample that did not close has ``null`` counts, margin and residual (never -1); one taken
    as given with its loops open (:attr:`~mechscrew.analysis.sweep.Sweep.open`) keeps its closure residual.
    """
    samples = []
    for k in range(len(sweep)):
        samples.append({
            "at": _sample_at(sweep, k), "closed": bool(sweep.closed[k]), **_counts(sweep, k),
            "rank_margin": _number(sweep.margin[k]), "closure_residual": _number(sweep.residual[k]),
            "singular": bool(sweep.singular[k]),
            "distance_rad": _number(sweep.distance[k]) if sweep.distance is not None else None,
            "near": bool(sweep.near[k]) if sweep.near is not None else False,
        })
    return {
        "schema": SCHEMA, "model": sweep.model, "source": sweep.source, "driven": list(sweep.driven),
        "actuated": list(sweep.actuated), "samples": samples,
        "transitions": [_transition(tr) for tr in sweep.transitions],
        "path": sweep.is_path, "gaps": list(sweep.gaps),
        "tolerance": {"angle_rad": sweep.tolerance.angle, "length_m": sweep.tolerance.length},
        "near_singular": [_stretch(sweep, st) for st in sweep.stretches],
    }


def _at_parameter(sweep: Sweep, t: float) -> dict[str, float]:
    if sweep.driven:
        k = np.arange(len(sweep))
        return {j: float(np.interp(t, k, sweep.values[:, c])) for c, j in enumerate(sweep.driven)}
    return {"sample": float(t)}


def _stretch(sweep: Sweep, st: Stretch) -> dict[str, Any]:
    return {"first": st.first, "last": st.last, "from": _at_parameter(sweep, st.start),
            "to": _at_parameter(sweep, st.stop), "parameter_from": st.start, "parameter_to": st.stop,
            "closest_rad": _number(st.closest), "closest_at": _sample_at(sweep, st.at)}


def gap_note(sweep: Sweep) -> str | None:
    """One line saying that the samples are not a path, or ``None`` when they are."""
    if sweep.is_path:
        return None
    k = sweep.gaps[0]
    verb = "is" if len(sweep.gaps) == 1 else "are"
    return (f"{plural(len(sweep.gaps), 'neighbouring sample pair')} {verb} more than {PATH_STEP:g} rad apart "
            f"(first samples {k} and {k + 1}): not a path, so no transition is searched between them; use "
            "mechscrew.analysis.sample for independent configurations")


def open_note(sweep: Sweep) -> str:
    """One line saying how many samples taken as given have their loops open (with the largest
    residual and the fix), as ``sample`` says it; ``""`` when none has."""
    return as_given.open_note(sweep.open, sweep.residual, "samples",
                              "drop --no-close to close each from the previous one first")


def to_json(sweep: Sweep) -> str:
    """The sweep as JSON text."""
    return json.dumps(to_dict(sweep), indent=2)


def to_csv(sweep: Sweep) -> str:
    """One row per sample: the driven values, then the counts, margin, residual, distance and nearness
    (empty cells when not closed)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    head = list(sweep.driven) or ["sample"]
    writer.writerow([*map(escape_controls, head), "closed", *COUNTS, "rank_margin", "closure_residual", "singular",
                     "distance_rad", "near"])
    for k in range(len(sweep)):
        at = _sample_at(sweep, k)
        counts = _counts(sweep, k)
        distance = float(sweep.distance[k]) if sweep.distance is not None else math.nan
        writer.writerow([*(f"{at[h]:.12g}" for h in head), int(sweep.closed[k]),
                         *(_cell(counts[key]) for key in COUNTS), _cell(float(sweep.margin[k]), ".6g"),
                         _cell(float(sweep.residual[k]), ".3g"), int(sweep.singular[k]), _cell(distance, ".3g"),
                         int(sweep.near[k]) if sweep.near is not None else 0])
    return buffer.getvalue()


def _fmt_at(at: dict[str, float] | Any) -> str:
    items = list(dict(at).items())
    shown = ", ".join(f"{k}={v:.6g}" for k, v in items[:3])
    return shown + (f", ... ({len(items)} joints)" if len(items) > 3 else "")


#: The counts a transition is told by: key and the name printed.
_TRANSITION_FIELDS = (("net_freedom", "F_N"), ("redundant_constraints", "C_N"), ("idle", "idle"),
                      ("locked_remaining", "locked"))


def transition_counts(tr: Transition) -> str:
    """The counts at a transition that differ from the samples on either side of it, and how:
    ``F_N 2 (1 around), C_N 4 (3 around)``, ``idle 1 (0 before, 1 after)``; F_N and C_N when none differs."""
    s, before, after = dict(tr.singular), dict(tr.before), dict(tr.after)
    parts = []
    for key, name in _TRANSITION_FIELDS:
        here, b, a = s[key], before[key], after[key]
        if here == b == a:
            continue
        parts.append(f"{name} {here} ({b} around)" if b == a else f"{name} {here} ({b} before, {a} after)")
    return ", ".join(parts) or f"F_N {s['net_freedom']}, C_N {s['redundant_constraints']} (as around)"


def to_text(sweep: Sweep, tolerance_given: bool | None = None) -> str:
    """Summary for a person at a terminal: runs of equal counts, then the transitions.

    Args:
        sweep: The sweep.
        tolerance_given: Whether the user gave a design tolerance: the nearest decision along
            the path prints only then, or when a stretch is near (``None``: when the sweep's
            tolerance is not the default 1e-9 rad).
    """
    if tolerance_given is None:
        tolerance_given = sweep.tolerance != DEFAULT_TOLERANCE
    lines = []
    n, closed = len(sweep), int(np.sum(sweep.closed))
    what = ", ".join(sweep.driven) if sweep.driven else "the trajectory"
    lines.append(f"{sweep.model}: {plural(n, 'sample')} along {what} ({closed} closed), "
                 f"{plural(len(sweep.transitions), 'transition')}")
    if sweep.actuated:
        shown = ", ".join(sweep.actuated[:6]) + (", ..." if len(sweep.actuated) > 6 else "")
        lines.append(f"actuated (locked for the actuation test): {shown}")
    lines.append("")
    lines.append("  samples        F_N  C_N  idle  locked  closed")
    start, is_open = 0, sweep.open
    for k in range(1, n + 1):
        if k == n or (sweep.net_freedom[k], sweep.redundant_constraints[k], sweep.idle[k], sweep.locked_remaining[k],
                      sweep.closed[k], is_open[k]) != (sweep.net_freedom[start], sweep.redundant_constraints[start],
                                                          sweep.idle[start], sweep.locked_remaining[start],
                                                          sweep.closed[start], is_open[start]):
            span = f"{start}–{k - 1}" if k - 1 > start else f"{start}"
            if sweep.closed[start]:
                lines.append(f"  {span:<13} {sweep.net_freedom[start]:>4} {sweep.redundant_constraints[start]:>4} "
                             f"{sweep.idle[start]:>5} {sweep.locked_remaining[start]:>7}  yes")
            else:
                why = "open as given" if is_open[start] else "closure fails"
                lines.append(f"  {span:<13}    -    -     -       -  no ({why})")
            start = k
    note = open_note(sweep)
    if note:
        lines += ["", note[0].upper() + note[1:] + "."]
    if sweep.transitions:
        lines.append("")
        lines.append("Transitions:")
        for tr in sweep.transitions:
            finite = {True: "finite", False: "instantaneous", None: "-"}[tr.finite]
            limit = ", end of range" if tr.limit else ""
            lines.append(f"  {tr.kind} at {_fmt_at(tr.at)}{limit}: {transition_counts(tr)}; extra freedom {finite}")
    # Without near stretches: the nearest decision along the path (when one is within first-order reach),
    # and the tolerance it was held to when one was given.
    measured = sweep.distance is not None and bool(np.isfinite(sweep.distance).any())
    if not sweep.stretches and measured:
        assert sweep.distance is not None
        k = int(np.nanargmin(np.where(np.isfinite(sweep.distance), sweep.distance, np.nan)))
        at = f"{sweep.distance[k]:.2g} rad at {_fmt_at(_sample_at(sweep, k))}"
        lines += ["", f"No decision comes within {sweep.tolerance.angle:.3g} rad along the path (nearest: {at})."
                  if tolerance_given else f"Nearest decision along the path: {at}."]
    elif not sweep.stretches and closed and tolerance_given:  # (nothing closed: no decision was measured)
        lines += ["", f"No decision comes within {sweep.tolerance.angle:.3g} rad along the path (every one is far)."]
    if sweep.stretches:
        lines.append("")
        tol = f"{sweep.tolerance.angle:.3g} rad"
        if sweep.tolerance.length:
            tol += f", {sweep.tolerance.length:.3g} m"
        lines.append(f"Near-singular stretches (a decision within {tol}):")
        for st in sweep.stretches:
            span = f"{st.first}–{st.last}" if st.last > st.first else f"{st.first}"
            lines.append(f"  samples {span}: from {_fmt_at(_at_parameter(sweep, st.start))} to "
                         f"{_fmt_at(_at_parameter(sweep, st.stop))}, closest {st.closest:.2g} rad at "
                         f"{_fmt_at(_sample_at(sweep, st.at))}")
    return join_lines(lines)  # names escaped: a control character cannot add a line


def plot(sweep: Sweep, path: str | Path, unit: str | None = None) -> None:
    """F_N, C_N and the distance to another state against the driven coordinate, transitions marked.

    Args:
        sweep: The sweep.
        path: A .png or .svg file.
        unit: The driven coordinate's unit (``rad`` or ``m``: :func:`mechscrew.kinematics.coordinate_unit`);
            ``rad or m`` when not given.

    Raises:
        ValueError: The file suffix is not .png or .svg.
    """
    target = picture_target(path)
    plt = pyplot()

    x = sweep.values[:, 0] if sweep.driven else np.arange(len(sweep), dtype=float)
    label = sweep.driven[0] + (" (and the other driven joints)" if len(sweep.driven) > 1 else "") \
        if sweep.driven else "sample"
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.5), height_ratios=(3, 2))
    ok = sweep.closed
    for values, name, colour in ((sweep.net_freedom, "F_N (net freedom)", "tab:blue"),
                                 (sweep.redundant_constraints, "C_N (redundant constraints)", "tab:red"),
                                 (sweep.locked_remaining, "motions left with the actuators locked", "tab:green")):
        y = np.where(ok, values, np.nan).astype(float)
        top.step(x, y, where="mid", color=colour, lw=1.8, label=name)
    top.set_ylabel("count (○ at a located singular pose)")
    top.margins(y=0.35)
    top.legend(loc="upper left", fontsize=8, framealpha=0.9)
    top.grid(alpha=0.3)
    distance = sweep.distance if sweep.distance is not None else sweep.margin
    floor = _FLOOR
    # Decisions farther than first order reaches are drawn at that reach (the dotted ceiling).
    shown = np.where(np.isinf(distance), FAR_DISTANCE, np.maximum(distance, floor))
    bottom.semilogy(x, np.where(ok, shown, np.nan), color="tab:purple", lw=1.2,
                    label="distance to the nearest other state of constraint")
    bottom.axhline(FAR_DISTANCE, color="tab:purple", lw=0.6, ls=":",
                   label=f"≥ {FAR_DISTANCE:g}: far (first order ends)")
    bottom.axhline(sweep.tolerance.angle, color="tab:red", lw=0.8, ls="--",
                   label=f"tolerance {sweep.tolerance.angle:.2g} rad")
    bottom.legend(loc="lower left", fontsize=7, framealpha=0.9)
    for st in sweep.stretches:
        lo = float(np.interp(st.start, np.arange(len(sweep)), x))
        hi = float(np.interp(st.stop, np.arange(len(sweep)), x))
        bottom.axvspan(min(lo, hi), max(lo, hi), color="tab:red", alpha=0.12, lw=0)
    bottom.set_ylabel("axis rotation [rad]\n(or displacement / L)")
    bottom.set_xlabel(label + (f" [{unit or 'rad or m'}]" if sweep.driven else ""))
    bottom.grid(alpha=0.3, which="both")
    for tr in sweep.transitions:
        at = float(np.interp(tr.parameter, np.arange(len(sweep)), x))
        for axis in (top, bottom):
            axis.axvline(at, color="0.3", ls=":", lw=1)
        # The counts at the singular pose itself, which the samples on either side do not show.
        for key, colour in (("net_freedom", "tab:blue"), ("redundant_constraints", "tab:red"),
                            ("locked_remaining", "tab:green")):
            top.plot([at], [tr.singular[key]], marker="o", ms=6, mfc="white", mec=colour, mew=1.6, zorder=5)
        finite = {True: ", finite motion", False: ", instantaneous", None: ""}[tr.finite]
        # In full, along its line at the top of the panel (staggered so neighbours do not overlap).
        top.annotate(f"{tr.kind}{finite} at {at:.4g}", (at, 0.98), xycoords=("data", "axes fraction"),
                     xytext=(-2, -2 - 10 * (len(top.texts) % 2)), textcoords="offset points", rotation=90,
                     fontsize=7, va="top", ha="right", color="0.2")
    fig.suptitle(f"{sweep.model}: state of constraint along {label}", fontsize=10)
    fig.tight_layout()
    save(fig, target)
