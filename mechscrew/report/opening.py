"""The sentence a report opens with: the result in a designer's words, derived from the result.

``1 independent motion and 3 redundant constraints: D, O, A and B must be parallel to z and
agree in position along z, or the linkage binds (over-constrained).`` The counts give the first
half; the self-stress states (:class:`~mechscrew.davies.result.Redundancy`) give what the
joints that carry them must satisfy: a couple a joint group carries about a direction is an
angle they must hold (two couples about the directions across ``n``: the joints must be
parallel to ``n``), a force along a direction is a position they must agree in (two forces
across ``n``: the joints must be in line along ``n``), a wrench with a pitch a screw
displacement. The idle freedoms, the actuation check and a singular pose add their clause.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import numpy as np

from mechscrew.analysis.actuation import Actuation
from mechscrew.analysis.check import Analysis
from mechscrew.davies.result import Counts, PoseResult, Redundancy
from mechscrew.io.text import plural
from mechscrew.utils import SPAN_RANK, TINY

__all__ = ["counts_phrase", "opening", "requirements", "sentence"]

#: A direction within this angle [rad] of a world axis is named by the axis; a component of a unit
#: direction below it prints as 0 [-].
_AXIS = 1e-3

#: Joint groups whose requirement is spelled out; the others are counted ("2 more groups").
_GROUPS_SHOWN = 2
#: Joints named in a group; a larger group is named by its first ones and its size.
_JOINTS_SHOWN = 6
_AXES = ("x", "y", "z")
_CONTACT = re.compile(r"contact (.+?) (?:normal force|tangential force|moment)")


def _direction(vector: Sequence[float] | np.ndarray) -> str:
    """``z`` for a direction within 1e-3 of a world axis (either sense), else ``(0.86, 0.51, 0)``."""
    v = np.asarray(vector, dtype=float)
    v = v / max(float(np.linalg.norm(v)), TINY)
    k = int(np.argmax(np.abs(v)))
    if abs(v[k]) > math.cos(_AXIS):
        return _AXES[k]
    v = v * (1.0 if v[np.flatnonzero(np.abs(v) > _AXIS)[0]] > 0 else -1.0)  # either sense: the first one positive
    return "(" + ", ".join(f"{x:.2g}" if abs(x) > _AXIS else "0" for x in v) + ")"


def _spanned(directions: list[tuple[float, float, float]]) -> tuple[int, np.ndarray]:
    """Rank of the directions and the normal of their plane (rank 2) or the direction (rank 1)."""
    d = np.asarray(directions, dtype=float)
    _, s, vt = np.linalg.svd(d)
    rank = int(np.sum(s > SPAN_RANK * max(float(s[0]), TINY)))
    return rank, (vt[0] if rank == 1 else vt[-1])


def _asks(group: Sequence[Redundancy]) -> list[str]:
    """What the joints carrying ``group`` (states on the same joints) must satisfy."""
    asks = []
    couples = [r.axis.direction for r in group if r.kind == "couple"]
    forces = [r.axis.direction for r in group if r.kind == "force"]
    wrenches = [r for r in group if r.kind == "wrench"]
    if couples:
        rank, n = _spanned(couples)
        asks.append({1: f"hold their angle about {_direction(n)}", 2: f"be parallel to {_direction(n)}"}
                    .get(rank, "hold their relative orientation"))
    if forces:
        rank, n = _spanned(forces)
        asks.append({1: f"agree in position along {_direction(n)}", 2: f"be in line along {_direction(n)}"}
                    .get(rank, "agree in position in every direction"))
    if 0 < len(wrenches) <= 2:
        asks += [f"agree in the screw displacement along {_direction(r.axis.direction)} "
                 f"(pitch {r.axis.pitch:.2g} m/rad)" for r in wrenches]
    elif wrenches:
        asks.append(f"agree in {len(wrenches)} screw displacements")
    return asks


def _and(items: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _joints(names: Sequence[str]) -> str:
    if len(names) <= _JOINTS_SHOWN:
        return _and(list(names))
    return f"{len(names)} joints ({', '.join(names[:3])}, ...)"


def requirements(result: PoseResult) -> tuple[str, bool]:
    """What the redundant constraints ask of their joints, and whether they all run through contacts.

    ``("D, O, A and B must be parallel to z and agree in position along z", False)``; states through
    ground contacts say which contacts share a load the model cannot determine.
    """
    contacts: list[str] = []
    groups: dict[tuple[str, ...], list[Redundancy]] = {}
    for r in result.redundancies:
        if r.description:
            contacts += [c for c in _CONTACT.findall(r.description) if c not in contacts]
        else:
            groups.setdefault(r.joints, []).append(r)
    # Groups asked the same (the legs of a parallel robot) said once.
    same: dict[str, list[tuple[str, ...]]] = {}
    for joints, group in groups.items():
        asks = _and(_asks(group))
        same.setdefault(asks, []).append(joints)
    parts = []
    for asks, sets in same.items():
        likewise = f" (and likewise {'; '.join(_joints(j) for j in sets[1:])})" if len(sets) > 1 else ""
        parts.append(f"{_joints(sets[0])}{likewise} must {asks}")
    if len(parts) > _GROUPS_SHOWN:
        parts = parts[:_GROUPS_SHOWN] + [f"{plural(len(parts) - _GROUPS_SHOWN, 'more group')} of joints must match "
                                         "too"]
    if contacts:
        parts.append(f"the load shared by contacts {_and(contacts)} is not determined by the model "
                     "(statically indeterminate)")
    return "; ".join(parts), bool(contacts) and not groups


def counts_phrase(counts: Counts) -> str:
    """``1 independent motion and 3 redundant constraints``, ``no motion and no redundant constraint``."""
    motions = plural(counts.mobility, "independent motion") if counts.mobility else "no motion"
    if counts.idle:
        motions += f" (and {plural(counts.idle, 'idle spin')})"
    redundant = (plural(counts.redundant_constraints, "redundant constraint") if counts.redundant_constraints
                 else "no redundant constraint")
    return f"{motions} and {redundant}"


def _state(counts: Counts, result: PoseResult) -> str:
    """The second half: what the counts mean for the one who builds it."""
    if counts.redundant_constraints:
        asks, contacts_only = requirements(result)
        if contacts_only:
            consequence = "or a contact lifts"
        elif counts.mobility:
            consequence = "or the mechanism binds"
        else:
            consequence = "or it can only be assembled by force"
        state = "over-constrained" if counts.mobility else "over-constrained structure"
        return f"{asks}, {consequence} ({state})" if asks else f"it can only be assembled by force ({state})"
    if counts.loops == 0:
        return "an open chain, nothing to align" if counts.mobility else "a rigid open chain, nothing to align"
    if counts.mobility:
        return "it assembles and moves without forcing, whatever the manufacturing errors (exactly constrained)"
    return "a rigid structure that assembles without stress, whatever the manufacturing errors (exactly constrained)"


def _idle(result: PoseResult) -> str:
    links = [i.link.replace("+", " + ") for i in result.idle_freedoms]
    shown = _and(links) if len(links) <= 3 else f"{', '.join(links[:3])}, ..."
    verb = "turns" if len(links) == 1 else "turn"
    axes = "its own axis" if len(links) == 1 else "their own axes"
    return f"; {shown} {verb} alone about {axes}, moving nothing else (idle, under-constrained there)"


def _actuation(actuation: Actuation | None) -> str:
    if actuation is None:
        return ""
    parts = []
    if actuation.remaining:
        parts.append(f"with the actuated joints locked {plural(actuation.remaining, 'motion')} "
                     f"{'remains' if actuation.remaining == 1 else 'remain'} (under-actuated)")
    if actuation.redundant:
        load = "loads" if actuation.redundant == 1 else "load"
        parts.append(f"{actuation.redundant} of the {plural(len(actuation.actuated), 'actuator')} only {load} the "
                     "mechanism internally (redundantly actuated)")
    return "".join(f"; {p}" for p in parts)


def opening(analysis: Analysis) -> str:
    """The first line of a report: ``four_bar: 1 independent motion and 3 redundant constraints: ...``."""
    return f"{analysis.model}: {sentence(analysis)}"


def sentence(analysis: Analysis) -> str:
    """The result in a designer's words, ending with a full stop (see the module's documentation)."""
    c = analysis.local.counts
    text = f"{counts_phrase(c)}: {_state(c, analysis.local)}"
    if c.idle and analysis.local.idle_freedoms:
        text += _idle(analysis.local)
    text += _actuation(analysis.actuation)
    if analysis.ambiguous:
        text += "; ambiguous: a rank decision here is too close to call (see below)"
    if analysis.singular:
        text += f"; at this singular pose only: nearby, {counts_phrase(analysis.generic.counts)}"
    return text + "."
