"""Reports of an analysis: the JSON contract (``mechscrew.report/1``), text and Markdown."""

from __future__ import annotations

import json
import math
from typing import Any

from ._text import join_lines
from .actuation import Actuation
from .analysis import Analysis
from .result import Counts, PoseResult
from .screws import ScrewAxis

__all__ = ["SCHEMA", "actuation_line", "describe_axis", "to_dict", "to_json", "to_markdown", "to_text", "verdict"]

SCHEMA = "mechscrew.report/1"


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
             "description": r.description}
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
        details.append(f"under-actuated, {actuation.remaining} motion(s) remain with the actuators locked "
                       f"({_names(actuation.remaining_motions, ', ')})")
    if actuation.redundant:
        details.append(f"redundant, {actuation.redundant} of {len(actuation.actuated)} actuators only load the "
                       f"mechanism internally ({_names(actuation.fighting, ' ↔ ')})")
    if not details:
        return f"actuation: determinate ({len(actuation.actuated)} actuated joints lock every motion)"
    return "actuation: " + "; ".join(details)

def to_json(analysis: Analysis) -> str:
    """The report as JSON text."""
    return json.dumps(to_dict(analysis), indent=2)


def _plural(n: int, word: str) -> str:
    if n == 1:
        return f"{n} {word}"
    return f"{n} {word[:-1]}ies" if word.endswith("y") else f"{n} {word}s"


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
    text = f"{_plural(counts.mobility, 'mobility')}, {_plural(counts.redundant_constraints, 'redundant constraint')}"
    if counts.idle:
        text += f", {_plural(counts.idle, 'idle freedom')}"
    return f"{text}: {state}"


def describe_axis(axis: ScrewAxis) -> str:
    """``along (direction) through (point), pitch h m/rad``, or ``about (direction)`` for a couple."""
    d = ", ".join(f"{x:.4g}" for x in axis.direction)
    if axis.point is None:
        return f"about ({d})"
    p = ", ".join(f"{x:.4g}" for x in axis.point)
    pitch = "" if abs(axis.pitch) < 1e-9 else f", pitch {axis.pitch:.4g} m/rad"
    return f"along ({d}) through ({p}){pitch}"


def _table(result: PoseResult, markdown: bool) -> list[str]:
    lines: list[str] = []
    if result.redundancies:
        lines.append("")
        lines.append("Redundant constraints (self-stress states):" if not markdown else "**Redundant constraints**")
        if markdown:
            lines += ["", "| # | relieved at | kind | wrench axis | carried by |", "|---|---|---|---|---|"]
        for i, r in enumerate(result.redundancies, 1):
            carried = ", ".join(r.joints)
            if r.description:
                carried = r.description
            if markdown:
                lines.append(f"| {i} | {r.joint} | {r.kind} | {describe_axis(r.axis)} | {carried} |")
            else:
                lines.append(f"  {i:>2}. {r.kind:<6} {describe_axis(r.axis)}  at {r.joint}; carried by {carried}")
    if result.idle_freedoms:
        lines.append("")
        lines.append("Idle freedoms:" if not markdown else "**Idle freedoms**")
        if markdown:
            lines.append("")
        for idle in result.idle_freedoms:
            about = describe_axis(idle.axis).replace("along ", "")
            bullet = "-" if markdown else " "
            who = " + ".join(idle.link.split("+"))
            verb = "turn together, alone," if "+" in idle.link else "turns alone"
            lines.append(f"{bullet} {who} {verb} about {about} ({', '.join(idle.freedoms)})")
    return lines


def _body(analysis: Analysis, markdown: bool) -> str:
    c = analysis.local.counts
    lines = []
    head = f"{analysis.model}: {verdict(c)}"
    lines.append(f"**{head}**" if markdown else head)
    if analysis.singular:
        g = analysis.generic.counts
        lines.append(
            f"{'> ' if markdown else ''}Singular pose: this configuration has F_N = {c.net_freedom}, C_N = "
            f"{c.redundant_constraints}; generic nearby configurations have F_N = {g.net_freedom}, "
            f"C_N = {g.redundant_constraints} ({verdict(g)})."
        )
    if analysis.ambiguous:
        lines.append(f"{'> ' if markdown else ''}Ambiguous: a rank margin is too small to trust the counts.")
    if analysis.base != "fixed":
        lines.append(f"Base: {analysis.base}")
    lines.append("")
    rows = [
        ("λ", c.order), ("links n", c.links), ("joints j", c.joints), ("loops l", c.loops),
        ("gross freedom F", c.gross_freedom), ("gross constraint C", c.gross_constraint),
        ("Grübler M", c.gruebler_mobility), ("motion rank m", c.motion_rank), ("action rank a", c.action_rank),
        ("net freedom F_N", c.net_freedom), ("redundant C_N", c.redundant_constraints),
        ("idle", c.idle), ("mobility", c.mobility),
    ]
    if markdown:
        lines += ["| quantity | value |", "|---|---|"] + [f"| {k} | {v} |" for k, v in rows]
    else:
        lines += [f"  {k:<20} {v}" for k, v in rows]
    lines += _table(analysis.local, markdown)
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
    return join_lines(lines)  # names escaped: a control character cannot add a line


def to_text(analysis: Analysis) -> str:
    """Report for a person at a terminal."""
    return _body(analysis, markdown=False)


def to_markdown(analysis: Analysis) -> str:
    """Report as Markdown (for CI summaries and pull requests)."""
    return _body(analysis, markdown=True)
