"""Reports of a suggestion search: the JSON contract (``mechscrew.suggest/1``) and text."""

from __future__ import annotations

import json
from typing import Any

from mechscrew.design.reshetov import ReshetovResult
from mechscrew.design.suggest import Change, Suggestion, Suggestions
from mechscrew.io.text import join_lines, plural
from mechscrew.report import check as report
from mechscrew.report.opening import opening

__all__ = ["SCHEMA", "to_dict", "to_json", "to_text"]

SCHEMA = "mechscrew.suggest/1"


def _change(c: Change) -> dict[str, Any]:
    return {"joint": c.joint, "from": c.before, "to": c.after, "axis": c.axis, "axis2": c.axis2, "point": c.point,
            "added_freedoms": c.added_freedoms}


def _suggestion(s: Suggestion) -> dict[str, Any]:
    return {"changes": [_change(c) for c in s.changes], "added_freedoms": s.added_freedoms,
            "self_aligning": s.self_aligning, "added_motion": list(s.added_motion),
            "after": report.to_dict(s.after), "file": s.file, "reason": s.reason}


def _reshetov(r: ReshetovResult | None) -> dict[str, Any] | None:
    if r is None:
        return None
    return {"applies": r.applies, "reason": r.reason, "redundant_constraints": r.redundant_constraints,
            "mobility": r.mobility, "agrees": r.agrees,
            "loops": [{"joints": list(t.joints), "rotations": list(t.rotations), "translations": list(t.translations),
                       "replaced": [list(p) for p in t.replaced], "missing": list(t.missing), "mobility": t.mobility}
                      for t in r.loops]}


def to_dict(result: Suggestions, reshetov: ReshetovResult | None = None) -> dict[str, Any]:
    """The search as plain data, following the ``mechscrew.suggest/1`` contract."""
    return {"schema": SCHEMA, "before": report.to_dict(result.before),
            "suggestions": [_suggestion(s) for s in result.suggestions],
            "idle_adding": [_suggestion(s) for s in result.idle_adding],
            "compromises": [_suggestion(s) for s in result.compromises],
            "searched": result.searched, "free_joints": list(result.free_joints), "reshetov": _reshetov(reshetov)}


def to_json(result: Suggestions, reshetov: ReshetovResult | None = None) -> str:
    """The search as JSON text."""
    return json.dumps(to_dict(result, reshetov), indent=2)


def _fmt(v: tuple[float, float, float] | None) -> str:
    return "" if v is None else "(" + ", ".join(f"{x + 0.0:.4g}" for x in v) + ")"


def _describe(c: Change) -> str:
    where = f" at {_fmt(c.point)}"
    if c.after == "removed":
        return f"{c.joint}: remove this {c.before} support{where} ({plural(c.added_freedoms, 'constraint')} released)"
    axis = f", axis {_fmt(c.axis)}" if c.after not in ("spherical",) and c.axis is not None else ""
    axis2 = f", second axis {_fmt(c.axis2)}" if c.axis2 is not None else ""
    return f"{c.joint}: {c.before} → {c.after}{axis}{axis2}{where} (+{plural(c.added_freedoms, 'freedom')})"


def _headline(s: Suggestion, before: Any) -> str:
    """What the alternative changes, in the table's own numbers: F and C before → after."""
    b, a = before.local.counts, s.after.local.counts
    removed = sum(ch.after == "removed" for ch in s.changes)
    changed = len(s.changes) - removed
    what = ", ".join(part for part in (f"{plural(changed, 'joint')} changed" if changed else "",
                                       f"{plural(removed, 'support')} removed" if removed else "") if part)
    return (f"{what}: F {b.gross_freedom} → {a.gross_freedom}, C {b.gross_constraint} → {a.gross_constraint} "
            f"({plural(b.gross_constraint - a.gross_constraint, 'constraint')} released)")


def _table(before: Any, after: Any) -> list[str]:
    b, a = before.local.counts, after.local.counts
    rows = [("F (gross freedom)", b.gross_freedom, a.gross_freedom),
            ("C (gross constraint)", b.gross_constraint, a.gross_constraint),
            ("C_N (redundant)", b.redundant_constraints,
            a.redundant_constraints), ("mobility", b.mobility, a.mobility), ("idle", b.idle, a.idle),
            ("F_N (net freedom)", b.net_freedom, a.net_freedom)]
    lines = ["      quantity             before  after"]
    lines += [f"      {name:<20} {x:>6} {y:>6}" for name, x, y in rows]
    g = after.generic.counts
    lines.append(f"      generic nearby poses: C_N {g.redundant_constraints}, mobility {g.mobility}")
    return lines


def _block(title: str, items: tuple[Suggestion, ...], before: Any) -> list[str]:
    lines = ["", title]
    for i, s in enumerate(items, 1):
        lines.append(f"  {i}. {_headline(s, before)}" + (f" — written to {s.file}" if s.file else ""))
        if s.reason:
            lines.append(f"     why here: {s.reason}")
        lines += [f"     {_describe(c)}" for c in s.changes]
        lines += _table(before, s.after)
        extra_idle = s.after.local.idle_freedoms[len(before.local.idle_freedoms):]
        for idle in extra_idle:
            lines.append(f"      adds an idle freedom: {report.describe_idle(idle)}")
        if s.added_motion and not s.self_aligning and not extra_idle:
            lines.append(f"      adds motion through: {', '.join(s.added_motion[:8])}")
    return lines


def to_text(result: Suggestions, reshetov: ReshetovResult | None = None) -> str:
    """Ranked alternatives with before/after tables, then Reshetov's cross-check."""
    before = result.before
    c = before.local.counts
    lines = [opening(before), f"In Davies' terms: {report.verdict(c)}"]
    if result.free_joints:
        lines.append(f"Floating base ({', '.join(result.free_joints)}): the world of the mechanism, never changed; "
                     f"its {6 * len(result.free_joints)} freedoms are part of the mobility kept.")
    if c.redundant_constraints == 0:
        lines.append("Nothing to do: no redundant constraint.")
    elif result.suggestions:
        only_removal = all(any(ch.after == "removed" for ch in s.changes) for s in result.suggestions)
        lines += _block(f"Self-aligning alternatives (C_N → 0, mobility {c.mobility} kept, no new idle freedom; "
                        f"{result.searched} change sets considered):", result.suggestions, before)
        if only_removal:
            lines.append("")
            lines.append("No upgrade of a joint removes the redundancy without adding mobility: only removing a "
                         "support does.")
    else:
        lines.append("")
        redundant = plural(c.redundant_constraints, "redundant constraint")
        lines.append(f"No set of at most the allowed changes removes the {redundant} without adding mobility.")
        if result.compromises:
            lines += _block("Best compromises (they add the motion named):", result.compromises, before)
    if result.idle_adding:
        lines += _block("Also removes the redundancy, but adds an idle freedom (offered only as such):",
                        result.idle_adding[:3], before)
    if reshetov is not None:
        lines.append("")
        if not reshetov.applies:
            lines.append(f"Reshetov's table: {reshetov.reason}.")
        else:
            verdict = "agrees" if reshetov.agrees else "disagrees (it ignores where the axes are)"
            lines.append(f"Reshetov's table: {reshetov.redundant_constraints} redundant, mobility {reshetov.mobility}; "
                         f"{verdict} with Davies (C_N {c.redundant_constraints}, F_N {c.net_freedom}).")
            for k, t in enumerate(reshetov.loops, 1):
                rot = " ".join(f"R{a}={n}" for a, n in zip("xyz", t.rotations, strict=True))
                tra = " ".join(f"T{a}={n}" for a, n in zip("xyz", t.translations, strict=True))
                repl = ", ".join(f"{r}→{m}" for r, m in t.replaced) or "none"
                lines.append(f"  loop {k} ({', '.join(t.joints)}): {rot}  {tra}; replaced {repl}; missing "
                             f"{', '.join(t.missing) or 'none'}; mobility {t.mobility}")
    return join_lines(lines)  # names escaped: a control character cannot add a line
