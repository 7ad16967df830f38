"""Ranking of joint-change sets: what a designer picks first, and why each one stands where it does.

Change sets are ordered by, in turn:

1. supports removed, fewest first: a change that keeps every support (a bearing made
   self-aligning, a pin given play) comes before one that takes a support away;
2. freedoms added (constraints released), fewest first: the smallest change to the mechanism;
3. joints changed, fewest first;
4. the pairs' rarity (:data:`RARITY`): pins, slides and balls before a sphere in a cylinder,
   before a plane or a point contact;
5. where the constraint is held: every joint's constraints after the change, largest first,
   compared in turn, so that one joint that locates and the others floating (a shaft in a
   spherical bearing and two point contacts) comes before every joint half-free;
6. the joints' names.

:func:`standing` gives a set's place in that order, :func:`reason` says it in words.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from mechscrew.design.rewrite import FREEDOMS, Change
from mechscrew.io.text import plural

__all__ = ["RARITY", "Standing", "constraints", "reason", "sort_key", "standing"]

#: How unusual each pair is as a part to buy or make, 0 the commonest (a removed support: 4).
RARITY: dict[str, int] = {"fixed": 0, "revolute": 0, "continuous": 0, "prismatic": 0, "spherical": 1,
                          "cylindrical": 1, "universal": 1, "sphere_cylinder": 2, "planar": 3, "point_contact": 3,
                          "removed": 4}

_WORDS = {"sphere_cylinder": "sphere in a cylinder", "point_contact": "point contact"}


def constraints(kind: str, order: int) -> int:
    """Constraints a joint of ``kind`` imposes at λ = ``order`` (a removed support, with all six
    freedoms in :data:`~mechscrew.design.rewrite.FREEDOMS`, none)."""
    return max(0, order - FREEDOMS.get(kind, order))


@dataclass(frozen=True)
class Standing:
    """A change set's place in the ranking.

    Attributes:
        removed: Supports removed.
        added: Freedoms added.
        joints: Joints changed.
        held: Every joint's constraints after the change, largest first.
        rarity: Sum of the new pairs' :data:`RARITY`.
        names: The changed joints' names.
        strongest: The joint that holds the most constraints after the change.
        pairs: The new pairs, in words, with their counts (``spherical, point contact ×2``; empty
            when every change removes a support).
    """

    removed: int
    added: int
    joints: int
    held: tuple[int, ...]
    rarity: int
    names: tuple[str, ...]
    strongest: str
    pairs: str

    @property
    def key(self) -> tuple[int, int, int, int, tuple[int, ...], tuple[str, ...]]:
        """The sort key (ascending): :func:`sort_key` of the same changes."""
        counts = [0] * 7
        for h in self.held:
            counts[h] += 1
        return (self.removed, self.added, self.joints, self.rarity, tuple(-n for n in reversed(counts)), self.names)


def standing(changes: Sequence[Change], now: Mapping[str, int], order: int) -> Standing:
    """The place of a change set in the ranking.

    Args:
        changes: The changes.
        now: Every joint's name → the constraints it imposes now (:func:`constraints`).
        order: λ.
    """
    after = dict(now)
    for c in changes:
        after[c.joint] = constraints(c.after, order)
    strongest = max(after, key=lambda name: after[name]) if after else ""
    counted: dict[str, int] = {}
    for c in changes:
        if c.after != "removed":
            word = _WORDS.get(c.after, c.after)
            counted[word] = counted.get(word, 0) + 1
    pairs = ", ".join(word if n == 1 else f"{word} ×{n}" for word, n in counted.items())
    return Standing(sum(c.after == "removed" for c in changes), sum(c.added_freedoms for c in changes), len(changes),
                    tuple(sorted(after.values(), reverse=True)), sum(RARITY.get(c.after, 4) for c in changes),
                    tuple(c.joint for c in changes), strongest, pairs)


def sort_key(changes: Sequence[Change], histogram: Sequence[int], now: Mapping[str, int], order: int
             ) -> tuple[int, int, int, int, tuple[int, ...], tuple[str, ...]]:
    """:attr:`Standing.key` of a change set, cheaply (it orders every set listed).

    The joints' constraints largest first, compared in turn, order as the number of joints with
    6 constraints, then with 5, … compared in turn (more first), which is what is compared here.

    Args:
        changes: The changes.
        histogram: (7,) number of joints with 0 … 6 constraints now.
        now: Every joint's name → the constraints it imposes now.
        order: λ.
    """
    counts = list(histogram)
    removed = added = rarity = 0
    for c in changes:
        counts[now[c.joint]] -= 1
        counts[constraints(c.after, order)] += 1
        removed += c.after == "removed"
        added += c.added_freedoms
        rarity += RARITY.get(c.after, 4)
    return (removed, added, len(changes), rarity, tuple(-n for n in reversed(counts)),
            tuple(c.joint for c in changes))


def reason(this: Standing, previous: Standing | None, place: int) -> str:
    """Why a set stands where it does: what it keeps and changes, and, after the first, the first
    criterion on which it gives way to the one before it (number ``place − 1``)."""
    kept = "keeps every support" if not this.removed else f"removes {plural(this.removed, 'support')}"
    text = f"{kept}; changes {plural(this.joints, 'joint')}, releasing {plural(this.added, 'constraint')}"
    if len(this.held) > 1 and this.held[0] > this.held[1]:
        text += f"; {this.strongest} holds the most ({plural(this.held[0], 'constraint')}), the others less"
    if this.pairs:
        text += f"; new pairs: {this.pairs}"
    if previous is None:
        return f"{text}; ranked first"
    before = place - 1
    if this.removed != previous.removed:
        why = "those that keep every support come first" if not previous.removed else \
            f"it removes more supports than {before}"
    elif this.added != previous.added:
        why = f"it releases more constraints than {before}"
    elif this.joints != previous.joints:
        why = f"it changes more joints than {before}"
    elif this.rarity != previous.rarity:
        why = f"its pairs are less common than {before}'s"
    elif this.held != previous.held:
        why = f"its constraint is spread over more joints than in {before}"
    else:
        why = f"it ties with {before} (the same counts and pairs), listed by joint name and axis"
    return f"{text}; after {before}: {why}"
