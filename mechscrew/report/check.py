"""Reports of an analysis: the JSON contract (``mechscrew.report/1``), text and Markdown."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from mechscrew.analysis.actuation import Actuation
from mechscrew.analysis.check import Analysis
from mechscrew.analysis.near import Decision, Nearness
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE
from mechscrew.davies.result import Counts, IdleFreedom, PoseResult
from mechscrew.davies.screws import ScrewAxis
from mechscrew.io.text import escape_markdown, join_lines, plural
from mechscrew.report.legend import legend_lines
from mechscrew.report.opening import opening
from mechscrew.utils import ROUNDING

__all__ = ["SCHEMA", "TABLE", "actuation_line", "describe_axis", "describe_idle", "singular_differences",
           "singular_line", "to_dict", "to_json", "to_markdown", "to_text", "verdict"]

#: A screw axis' pitch below this [m/rad] is not printed (a pure rotation).
_NO_PITCH = 1e-9

SCHEMA = "mechscrew.report/1"


#: The table of counts: each row's label and its report field (:func:`to_dict`).
TABLE: tuple[tuple[str, str], ...] = (
    ("λ", "lambda"), ("links n", "links"), ("joints j", "joints"), ("loops l", "loops"),
    ("gross freedom F", "gross_freedom"), ("gross constraint C", "gross_constraint"),
    ("Grübler M", "gruebler_mobility"), ("motion rank m", "motion_rank"), ("action rank a", "action_rank"),
    ("net freedom F_N", "net_freedom"), ("redundant C_N", "redundant_constraints"), ("idle", "idle"),
    ("mobility", "mobility"),
)


def _counts(counts: Counts) -> dict[str, int]:
    return {
        "lambda": counts.order,
        "links": counts.links,
        "joints": counts.joints,
        "loops": counts.loops,
        "gross_freedom": counts.gross_freedom,
        "gross_constraint": counts.gross_constraint,
        "gruebler_mobility": counts.gruebler_mobility,
        "motion_rank": counts.motion_rank,
        "action_rank": counts.action_rank,
        "net_freedom": counts.net_freedom,
        "redundant_constraints": counts.redundant_constraints,
        "idle": counts.idle,
        "mobility": counts.mobility,
    }


def _axis(axis: ScrewAxis) -> dict[str, Any]:
    return {
        "direction": list(axis.direction),
        "point": None if axis.point is None else list(axis.point),
        "pitch": None if math.isinf(axis.pitch) else axis.pitch,
    }


def _lists(result: PoseResult) -> dict[str, Any]:
    return {
        "idle_freedoms": [
            {"link": i.link, "freedoms": list(i.freedoms), "axis": _axis(i.axis)} for i in result.idle_freedoms
        ],
        "locked_freedoms": list(result.locked_freedoms),
        "independent_freedoms": list(result.independent_freedoms),
        "redundancies": [
            {"joint": r.joint, "joints": list(r.joints), "kind": r.kind, "axis": _axis(r.axis),
             "description": r.description, "block": r.block}
            for r in result.redundancies
        ],
    }


def to_dict(analysis: Analysis) -> dict[str, Any]:
    """The report as plain data, following the ``mechscrew.report/1`` contract."""
    local = analysis.local
    out: dict[str, Any] = {"schema": SCHEMA, "model": analysis.model, "source": analysis.source,
                           "base": analysis.base}
    out.update(_counts(local.counts))
    out.update(_lists(local))
    out["configuration"] = {k: round(v, 12) for k, v in analysis.configuration.items()}
    out["closure_residual"] = analysis.closure_residual
    out["rank_margin"] = {
        "motion": {"smallest_kept": local.motion_margin.smallest_kept,
                   "largest_dropped": local.motion_margin.largest_dropped},
        "action": {"smallest_kept": local.action_margin.smallest_kept,
                   "largest_dropped": local.action_margin.largest_dropped},
    }
    out["ambiguous"] = analysis.ambiguous
    out["singular"] = analysis.singular
    generic = _counts(analysis.generic.counts)
    generic.update(_lists(analysis.generic))
    out["generic"] = generic
    out["closure"] = {"analysed": dict(analysis.closure), "reference": dict(analysis.reference_closure)}
    out["actuation"] = _actuation(analysis.actuation)
    out["generic"]["actuation"] = _actuation(analysis.generic_actuation)
    near = analysis.near
    if near is not None:
        angle, span = near.tolerance.resolved(near.length)
        out["tolerance"] = {"angle_rad": angle, "length_m": span, "characteristic_length_m": near.length}
        out["within_tolerance"] = near.within()
        out["near"] = [_decision(d, True) for d in near.near]
        out["decisions"] = [_decision(d, False) for d in near.decisions]
    return out


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _decision(d: Decision, full: bool) -> dict[str, Any]:
    """A decision as data: ``near`` entries carry the joints and the fix, ``decisions`` the numbers."""
    out: dict[str, Any] = {"kind": d.kind, "kept": d.kept, "block": d.block, "index": d.index,
                           "singular_value": d.singular_value, "distance": _finite(d.distance),
                           "distance_rad": _finite(d.distance_rad), "distance_m": _finite(d.distance_m),
                           "joints": list(d.joints)}
    if full:
        out["fix"] = [{"joint": f.joint, "rotation_rad": f.rotation, "about": list(f.about),
                       "displacement_m": f.displacement, "along": list(f.along)} for f in d.fix]
        out["description"] = d.fix_text()
    return out


def _actuation(actuation: Actuation | None) -> dict[str, Any] | None:
    if actuation is None:
        return None
    return {
        "actuated": list(actuation.actuated),
        "status": actuation.status,
        "remaining": actuation.remaining,
        "remaining_motions": [list(m) for m in actuation.remaining_motions],
        "redundant": actuation.redundant,
        "fighting": [list(g) for g in actuation.fighting],
    }


def _names(groups: tuple[tuple[str, ...], ...], joiner: str) -> str:
    """Groups of names in words: each group when few and short, else their union."""
    if len(groups) <= 2 and all(len(g) <= 6 for g in groups):
        return "; ".join(joiner.join(g) for g in groups)
    union = list(dict.fromkeys(name for g in groups for name in g))
    return "among " + ", ".join(union[:8]) + (f", ... ({len(union)} in all)" if len(union) > 8 else "")


def actuation_line(actuation: Actuation) -> str:
    """``actuation: determinate | under-actuated (...) | redundant (...)``."""
    details = []
    if actuation.remaining:
        remain = "remains" if actuation.remaining == 1 else "remain"
        details.append(f"under-actuated, {plural(actuation.remaining, 'motion')} {remain} with the actuators locked "
                       f"({_names(actuation.remaining_motions, ', ')})")
    if actuation.redundant:
        load = "loads" if actuation.redundant == 1 else "load"
        details.append(f"redundant, {actuation.redundant} of {plural(len(actuation.actuated), 'actuator')} only {load} "
                       f"the mechanism internally ({_names(actuation.fighting, ' ↔ ')})")
    if not details:
        lock = "locks" if len(actuation.actuated) == 1 else "lock"
        return f"actuation: determinate ({plural(len(actuation.actuated), 'actuated joint')} {lock} every motion)"
    return "actuation: " + "; ".join(details)

def to_json(analysis: Analysis) -> str:
    """The report as JSON text."""
    return json.dumps(to_dict(analysis), indent=2)


def verdict(counts: Counts) -> str:
    """One-line verdict in the dissertation's vocabulary.

    "Self-aligning" is kept for closed chains with C_N = 0: a tree (no loop, no contact)
    has nothing to align and is an open chain.
    """
    if counts.redundant_constraints > 0:
        state = "over-constrained (RedCD)"
    elif counts.loops == 0:
        state = "open chain, no loops (rigid)" if counts.mobility == 0 else "open chain, no loops"
    elif counts.mobility == 0:
        state = "exactly constrained, rigid (MinCD)"
    else:
        state = "exactly constrained (MinCD), self-aligning"
    text = f"{plural(counts.mobility, 'mobility')}, {plural(counts.redundant_constraints, 'redundant constraint')}"
    if counts.idle:
        text += f", {plural(counts.idle, 'idle freedom')}"
    return f"{text}: {state}"


def _coordinates(vector: tuple[float, float, float]) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in vector) + ")"


def _pitch(axis: ScrewAxis) -> str:
    return "" if abs(axis.pitch) < _NO_PITCH else f", pitch {axis.pitch:.4g} m/rad"


def describe_axis(axis: ScrewAxis) -> str:
    """``along (direction) through (point), pitch h m/rad``, or ``about (direction)`` for a couple."""
    if axis.point is None:
        return f"about {_coordinates(axis.direction)}"
    return f"along {_coordinates(axis.direction)} through {_coordinates(axis.point)}{_pitch(axis)}"


def describe_idle(idle: IdleFreedom) -> str:
    """An idle motion in words, with its freedoms.

    ``rod turns alone about the line through (0.5, 0, 0) along (1, 0, 0) (S1, S2)`` for a
    spin (a screw motion adds its pitch [m/rad]); ``a + b turn together, alone, ...`` for a
    group; ``plate slides alone along (0, 0, 1) (...)`` for a translation (a twist without
    rotation has a direction and no line).
    """
    group = "+" in idle.link
    who = " + ".join(idle.link.split("+"))
    axis = idle.axis
    if axis.point is None:
        verb = "slide together, alone," if group else "slides alone"
        motion = f"along {_coordinates(axis.direction)}"
    else:
        verb = "turn together, alone," if group else "turns alone"
        motion = (f"about the line through {_coordinates(axis.point)} along {_coordinates(axis.direction)}"
                  f"{_pitch(axis)}")
    return f"{who} {verb} {motion} ({', '.join(idle.freedoms)})"


#: The counts a singular pose is told by: report field and the name printed.
_SINGULAR_FIELDS = (("net_freedom", "F_N"), ("redundant_constraints", "C_N"), ("idle", "idle"),
                    ("mobility", "mobility"))


def singular_differences(here: Counts, generic: Counts) -> tuple[tuple[str, int, int], ...]:
    """The counts that differ between a pose and the generic poses near it: (name, here, there),
    among F_N, C_N, idle and mobility, in that order (all of those that differ, only those)."""
    return tuple((name, int(getattr(here, key)), int(getattr(generic, key))) for key, name in _SINGULAR_FIELDS
                 if getattr(here, key) != getattr(generic, key))


def singular_line(here: Counts, generic: Counts) -> str:
    """``Singular pose: mobility 6 here, 8 at nearby generic poses (verdict there).``"""
    parts = [f"{name} {a} here, {b} at nearby generic poses" for name, a, b in singular_differences(here, generic)]
    said = "; ".join(parts) if parts else "the counts here are those of the nearby generic poses"
    return f"Singular pose: {said} ({verdict(generic)})."


#: More self-stress states than this are summarised per block unless ``verbose``.
SUMMARY_LIMIT = 12


#: Where every self-stress state is listed; a front end words it itself (``fixes["check.verbose"]``).
ALL_STATES = "the verbose report (or JSON)"


def _summary(result: PoseResult, near: Nearness | None, fixes: Mapping[str, str]) -> tuple[list[str], int]:
    """Per-block summary of many self-stress states, and how many states to list after it."""
    per_block: dict[int, list[int]] = {}
    for i, r in enumerate(result.redundancies):
        per_block.setdefault(r.block, []).append(i)
    loops = near.blocks if near is not None else ()
    groups: dict[tuple[int, int, int], list[int]] = {}
    for b, members in per_block.items():
        joints = len({j for i in members for j in result.redundancies[i].joints})
        size = len(loops[b]) if 0 <= b < len(loops) else 0
        groups.setdefault((size, joints, len(members)), []).append(b)
    total = len(result.redundancies)
    parts = [f"{c_n} per block of {plural(n_loops, 'loop')} and {plural(joints, 'joint')} "
             f"({plural(len(bs), 'block')})"
             for (n_loops, joints, c_n), bs in sorted(groups.items(), key=lambda kv: -len(kv[1]))]
    n_loops = result.counts.loops
    head = f"{plural(n_loops, 'loop')}, {plural(total, 'redundant constraint')}: " + "; ".join(parts)
    first = per_block[min(per_block)] if per_block else []
    everything = fixes.get("check.verbose", ALL_STATES)
    return [head, f"The states of the first block follow; {everything} lists all {total}."], len(first)


def _shown(text: str, markdown: bool) -> str:
    """``text`` (names, and the words around them) as Markdown shows it literally, or as it
    stands in text (where :func:`~mechscrew.io.text.join_lines` escapes its controls)."""
    return escape_markdown(text) if markdown else text


def _table(result: PoseResult, markdown: bool, verbose: bool = False, near: Nearness | None = None,
           fixes: Mapping[str, str] | None = None) -> list[str]:
    lines: list[str] = []
    if result.redundancies:
        lines.append("")
        lines.append("Redundant constraints (self-stress states):" if not markdown else "**Redundant constraints**")
        shown = len(result.redundancies)
        if not verbose and shown > SUMMARY_LIMIT:
            summary, shown = _summary(result, near, fixes or {})
            lines += [_shown(line, markdown) for line in summary]
        if markdown:
            lines += ["", "| # | relieved at | kind | wrench axis | carried by |", "|---|---|---|---|---|"]
        for i, r in enumerate(result.redundancies[:shown], 1):
            carried = ", ".join(r.joints)
            if r.description:
                carried = r.description
            if markdown:
                cells = (str(i), r.joint, r.kind, describe_axis(r.axis), carried)
                lines.append("| " + " | ".join(escape_markdown(cell) for cell in cells) + " |")
            else:
                lines.append(f"  {i:>2}. {r.kind:<6} {describe_axis(r.axis)}  at {r.joint}; carried by {carried}")
    if result.idle_freedoms:
        lines.append("")
        lines.append("Idle freedoms:" if not markdown else "**Idle freedoms**")
        if markdown:
            lines.append("")
        for idle in result.idle_freedoms:
            lines.append(f"{'-' if markdown else ' '} {_shown(describe_idle(idle), markdown)}")
    return lines


def _distance(d: Decision) -> str:
    if not math.isfinite(d.distance):
        return "far (no small change of one joint)"
    parts = []
    if math.isfinite(d.distance_rad):
        parts.append(f"{d.distance_rad:.2g} rad")
    if math.isfinite(d.distance_m):
        parts.append(f"{d.distance_m:.2g} m")
    return " or ".join(parts) if parts else f"{d.distance:.2g} (rotation and displacement / L)"


def _near_lines(near: Nearness, c: Counts, markdown: bool, full: bool) -> list[str]:
    """The tolerance verdict, the nearest decisions and each near one with its fix; unless ``full``
    (no tolerance given, no decision near), only the distances of the decisions within first-order
    reach (none when every one is far)."""
    lines = [""]
    tol = near.tolerance.describe(near.length)
    kept, dropped = near.nearest_kept, near.farthest_dropped
    margin = []
    if kept is not None and math.isfinite(kept.distance):
        margin.append(f"nearest kept decision {_distance(kept)} from dropping ({', '.join(kept.joints[:6])})")
    elif kept is not None:
        margin.append("every kept decision far from dropping (no change of one joint below 0.3 rad or 0.3 L)")
    if dropped is not None and dropped.distance > ROUNDING:
        margin.append(f"farthest dropped one {_distance(dropped)} from exact")
    finite = ((kept is not None and math.isfinite(kept.distance))
              or (dropped is not None and dropped.distance > ROUNDING))
    if margin and (full or finite):
        lines.append(("- " if markdown else "") + _shown("Distances (axis rotation, or displacement): "
                                                         + "; ".join(margin), markdown))
    if not full:
        return lines if len(lines) > 1 else []
    w = near.within()
    if not near.near:
        lines.append(("- " if markdown else "") + _shown(f"Within {tol} no decision changes: F_N {w['net_freedom']}, "
                                                         f"C_N {w['redundant_constraints']}.", markdown))
        return lines
    lines.append(("- " if markdown else "") + _shown(
        f"Within {tol} this mechanism behaves as F_N {w['net_freedom']}, C_N {w['redundant_constraints']} "
        f"(mobility {w['mobility']}; here F_N {c.net_freedom}, C_N {c.redundant_constraints}):", markdown))
    for i, d in enumerate(near.near, 1):
        fix = d.fix_text()
        text = f"{d.label}, {_distance(d)}: {', '.join(d.joints)}" + (f"; exact if: {fix}" if fix else "")
        lines.append(f"  {i:>2}. {text}" if not markdown else f"  {i}. {escape_markdown(text)}")
    return lines


def _tolerance_shown(analysis: Analysis, tolerance_given: bool | None) -> bool:
    """Whether the tolerance lines print: a tolerance was given (``None``: one other than the
    default), or a decision is near."""
    near = analysis.near
    if near is None:
        return False
    if tolerance_given is None:
        tolerance_given = near.tolerance != DEFAULT_TOLERANCE
    return tolerance_given or bool(near.near)


def _body(analysis: Analysis, markdown: bool, verbose: bool = False, explain: bool = False,
          tolerance_given: bool | None = None, fixes: Mapping[str, str] | None = None) -> str:
    c = analysis.local.counts
    lines = []
    head = opening(analysis)
    lines += [f"**{escape_markdown(head)}**", ""] if markdown else [head]  # (a paragraph of its own)
    davies = f"In Davies' terms: {verdict(c)}" + (" (ambiguous)" if analysis.ambiguous else "")
    lines.append(_shown(davies, markdown))
    if analysis.singular:
        lines.append(f"{'> ' if markdown else ''}{_shown(singular_line(c, analysis.generic.counts), markdown)}")
    if analysis.ambiguous:
        why = []
        if analysis.near_default:
            why.append("a decision is within the default tolerance (1e-9 rad) of the other state")
        if analysis.local.ambiguous or analysis.generic.ambiguous:
            why.append("a rank margin is too small to trust the counts")
        ambiguous = "Ambiguous: " + " and ".join(why) + "."
        lines.append(f"{'> ' if markdown else ''}{_shown(ambiguous, markdown)}")
    if analysis.base != "fixed":
        lines.append(_shown(f"Base: {analysis.base}", markdown))
    lines.append("")
    fields = _counts(c)
    rows = [(label, fields[key]) for label, key in TABLE]
    if markdown:
        lines += ["| quantity | value |", "|---|---|"] + [f"| {k} | {v} |" for k, v in rows]
    else:
        lines += [f"  {k:<20} {v}" for k, v in rows]
    if explain:
        lines += legend_lines(markdown)
    lines += _table(analysis.local, markdown, verbose, analysis.near, fixes)
    if analysis.near is not None:
        lines += _near_lines(analysis.near, c, markdown, _tolerance_shown(analysis, tolerance_given))
    lines += [_shown(line, markdown) for line in _tail(analysis)]
    return join_lines(lines)  # names escaped: a control character cannot add a line


def _tail(analysis: Analysis) -> list[str]:
    """The lines after the tables: independent inputs, actuation, closure and source (no markup)."""
    lines = []
    c = analysis.local.counts
    if analysis.local.independent_freedoms:
        lines.append("")
        lines.append(f"Independent inputs: {', '.join(analysis.local.independent_freedoms)}")
    if analysis.actuation is not None:
        lines.append(actuation_line(analysis.actuation))
        nearby = analysis.generic_actuation
        if nearby is not None and (nearby.status, nearby.remaining, nearby.redundant) != (
                analysis.actuation.status, analysis.actuation.remaining, analysis.actuation.redundant):
            lines.append("  at generic nearby poses, " + actuation_line(nearby))
    loops = [name for name in analysis.loops if name in analysis.reference_closure]
    if loops:  # a tree has nothing to close; couplings (mimic) are never "the worst loop"
        worst = max(loops, key=lambda k: analysis.reference_closure[k])
        lines.append(f"Closure residual: {analysis.closure_residual:.2e} here; at the file's reference pose "
                     f"{analysis.reference_closure[worst]:.2e} (worst loop: {worst}) (source {analysis.source})")
    elif c.loops:
        lines.append(f"Closure residual: {analysis.closure_residual:.2e} (source {analysis.source})")
    else:
        lines.append(f"Source: {analysis.source}")
    return lines


def to_text(analysis: Analysis, verbose: bool = False, explain: bool = False,
            tolerance_given: bool | None = None, fixes: Mapping[str, str] | None = None) -> str:
    """Report for a person at a terminal.

    Args:
        analysis: The check.
        verbose: Every self-stress state, however many.
        explain: A legend of the table's symbols and terms under it (:mod:`~mechscrew.report.legend`).
        tolerance_given: Whether the user gave a design tolerance: the distances of the decisions
            and the counts within the tolerance print only then, or when a decision is near
            (``None``: when the analysis' tolerance is not the default 1e-9 rad).
        fixes: A front end's wording of what to do (``"check.verbose"``: where every state is
            listed, default :data:`ALL_STATES`).
    """
    return _body(analysis, False, verbose, explain, tolerance_given, fixes)


def to_markdown(analysis: Analysis, verbose: bool = False, explain: bool = False,
                tolerance_given: bool | None = None, fixes: Mapping[str, str] | None = None) -> str:
    """Report as Markdown (for CI summaries and pull requests); arguments as :func:`to_text`."""
    return _body(analysis, True, verbose, explain, tolerance_given, fixes)
