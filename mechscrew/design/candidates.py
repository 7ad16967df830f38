"""The change sets of one block of loops, in rank order, counted on demand.

:class:`BlockSearch` lists every set of at most ``max_changes`` joint changes that adds at least
the block's redundant constraints, sorts them by their standing
(:func:`~mechscrew.design.rank.standing`: the order does not depend on the counts), then counts
them (:class:`~mechscrew.design.screen.Screen`) in that order, a chunk at a time, only as far as
the answers asked for need: the best self-aligning sets, the best that add idle freedoms, and,
only when there is nothing better to offer, every compromise.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew.design.rewrite import Change
from mechscrew.design.screen import Layout, Screen

__all__ = ["BlockSearch", "Entry", "Option", "Target"]

Entry = tuple[int, int, tuple[Change, ...], tuple[int, int, int]]
"""A change set as screened: (freedoms added, joints changed, changes, (F_N, C_N, idle))."""

#: Change sets counted at a time.
CHUNK = 256


@dataclass(frozen=True)
class Option:
    """One possible change of one joint, with its new twists as the screen scales them (λ, w)."""

    change: Change
    twists: np.ndarray


@dataclass(frozen=True)
class Target:
    """What a change set of a block must reach.

    Attributes:
        redundant: C_N of the mechanism with the block's redundancy removed.
        released: Constraints the block must release (its C_N).
        mobility: The mobility to keep.
        idle: Idle freedoms of the mechanism as it is (a self-aligning set adds none).
        accept_idle: Accept sets that add idle freedoms.
    """

    redundant: int
    released: int
    mobility: int
    idle: int
    accept_idle: bool


class BlockSearch:
    """Change sets of one block, ranked, classified as they are counted.

    Args:
        screen: The screen of the mechanism.
        block: The block (position in the pipeline's decomposition).
        edges: Edge position of each changeable joint.
        options: Each changeable joint's options.
        target: What a set must reach.
        max_changes: Most joints changed in one set.
        order_of: The sort key of a set of changes.
    """

    def __init__(self, screen: Screen, block: int, edges: Sequence[int], options: Sequence[Sequence[Option]],
                 target: Target, max_changes: int, order_of: Callable[[tuple[Change, ...]], tuple[object, ...]]
                 ) -> None:
        self.screen, self.block, self.target = screen, block, target
        listed: list[tuple[tuple[object, ...], int, tuple[int, ...], tuple[Option, ...]]] = []
        for size in range(1, max_changes + 1):
            for joints in itertools.combinations(range(len(options)), size):
                for combo in itertools.product(*(options[j] for j in joints)):
                    if sum(o.change.added_freedoms for o in combo) < target.released:
                        continue
                    listed.append((order_of(tuple(o.change for o in combo)), len(listed),
                                   tuple(edges[j] for j in joints), combo))
        listed.sort(key=lambda x: (x[0], x[1]))
        self._listed = [(joints, combo) for _, _, joints, combo in listed]
        self._next = 0
        self.found: list[Entry] = []
        self.with_idle: list[Entry] = []
        self.compromises: list[Entry] = []

    @property
    def considered(self) -> int:
        """Change sets listed."""
        return len(self._listed)

    @property
    def counted(self) -> int:
        """Change sets counted so far."""
        return self._next

    @property
    def done(self) -> bool:
        """Every set counted."""
        return self._next >= len(self._listed)

    def step(self) -> None:
        """Count the next chunk of sets, grouped by layout, and classify those that reach the target."""
        chunk = self._listed[self._next:self._next + CHUNK]
        self._next += len(chunk)
        groups: dict[Layout, list[int]] = {}
        for i, (joints, combo) in enumerate(chunk):
            layout = Layout(self.block, joints, tuple(o.twists.shape[1] for o in combo))
            groups.setdefault(layout, []).append(i)
        results: dict[int, Entry] = {}
        t = self.target
        for layout, members in groups.items():
            new = [np.stack([chunk[i][1][j].twists for i in members]) for j in range(len(layout.edges))]
            f_n, c_n = self.screen.counts(layout, new)
            hit = np.flatnonzero(c_n == t.redundant)
            if not hit.size:
                continue
            idle = self.screen.idle_counts(layout, [n[hit] for n in new])
            for h, d in zip(hit.tolist(), idle.tolist(), strict=True):
                combo = chunk[members[h]][1]
                results[members[h]] = (sum(o.change.added_freedoms for o in combo), len(combo),
                                       tuple(o.change for o in combo), (int(f_n[h]), t.redundant, int(d)))
        for i in sorted(results):  # in rank order
            entry = results[i]
            net, _, spins = entry[3]
            if net - spins == t.mobility and (t.accept_idle or spins <= t.idle):
                self.found.append(entry)
            elif net - spins == t.mobility:
                self.with_idle.append(entry)
            else:
                self.compromises.append(entry)

    def take(self, which: str, n: int | None, on_step: Callable[[], None] | None = None) -> list[Entry]:
        """The first ``n`` sets of a class (``found``, ``with_idle``, ``compromises``; ``None``: all of
        them), counting in rank order as far as needed."""
        entries: list[Entry] = getattr(self, which)
        while (n is None or len(entries) < n) and not self.done:
            self.step()
            if on_step is not None:
                on_step()
        return list(entries) if n is None else entries[:n]
