"""Labels of a drawing that never overlap: text boxes measured, then placed one by one.

Text is measured with DejaVu Sans's advance widths (the font the page asks for first; other
characters count as the widest), so a box is the text's true extent in that font. Each label
has candidate places (beside its node, along its edge); :func:`place` takes, label by label,
the first candidate whose box meets no box already taken (the nodes' own boxes included).
A label with no free candidate makes :func:`place` return ``None``: the caller spreads the
drawing and tries again.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["EDGE_FONT", "FONT", "NODE_FONT", "Box", "Label", "overlapping", "place", "text_width"]

#: The labels' font (CSS ``font-family``): DejaVu Sans, whose widths :func:`text_width` knows.
FONT = "'DejaVu Sans', Verdana, sans-serif"
#: Font sizes of a link's label and of a joint's label [px] (the page's style sheet sets the same).
NODE_FONT, EDGE_FONT = 11.0, 10.0

#: DejaVu Sans advance widths of the printable ASCII characters (space to ``~``) [em].
_WIDTHS = (
    0.318, 0.401, 0.46, 0.838, 0.636, 0.95, 0.78, 0.275, 0.39, 0.39, 0.5, 0.838, 0.318, 0.361, 0.318, 0.337, 0.636,
    0.636, 0.636, 0.636, 0.636, 0.636, 0.636, 0.636, 0.636, 0.636, 0.337, 0.337, 0.838, 0.838, 0.838, 0.531, 1.0,
    0.684, 0.686, 0.698, 0.77, 0.632, 0.575, 0.775, 0.752, 0.295, 0.295, 0.656, 0.557, 0.863, 0.748, 0.787, 0.603,
    0.787, 0.695, 0.635, 0.611, 0.732, 0.684, 0.989, 0.685, 0.611, 0.685, 0.39, 0.337, 0.39, 0.838, 0.5, 0.5,
    0.613, 0.635, 0.55, 0.635, 0.615, 0.352, 0.635, 0.634, 0.278, 0.278, 0.579, 0.278, 0.974, 0.634, 0.612, 0.635,
    0.635, 0.411, 0.521, 0.392, 0.634, 0.592, 0.818, 0.592, 0.592, 0.525, 0.636, 0.337, 0.636, 0.838)


def text_width(text: str, size: float) -> float:
    """Width of ``text`` in DejaVu Sans at font size ``size`` [px]."""
    return size * sum(_WIDTHS[ord(c) - 32] if 32 <= ord(c) < 127 else 1.0 for c in text)


@dataclass(frozen=True)
class Box:
    """An axis-aligned box: centre ``(x, y)``, ``width`` × ``height`` [px]."""

    x: float
    y: float
    width: float
    height: float

    def meets(self, other: Box, gap: float = 0.0) -> bool:
        """Whether the two boxes, each grown by ``gap`` / 2 on every side, intersect."""
        return (abs(self.x - other.x) * 2 < self.width + other.width + 2 * gap
                and abs(self.y - other.y) * 2 < self.height + other.height + 2 * gap)


@dataclass(frozen=True)
class Label:
    """A text and the centres it may be drawn at, best first.

    Attributes:
        text: What is written.
        width: Its width [px].
        height: Its height [px].
        places: (k, 2) candidate centres [px].
    """

    text: str
    width: float
    height: float
    places: np.ndarray


def place(labels: Sequence[Label], fixed: Sequence[Box] = (), gap: float = 1.0) -> list[Box] | None:
    """A box for each of ``labels`` (in order) meeting no other box nor ``fixed``; ``None`` when
    some label has no free place."""
    capacity = len(fixed) + len(labels)
    taken = np.zeros((capacity, 4))  # x, y, half width, half height
    for k, box in enumerate(fixed):
        taken[k] = box.x, box.y, box.width / 2, box.height / 2
    count = len(fixed)
    out: list[Box] = []
    for label in labels:
        half_w, half_h = label.width / 2 + gap / 2, label.height / 2 + gap / 2
        for x, y in label.places:
            rows = taken[:count]
            if not np.any((np.abs(rows[:, 0] - x) < rows[:, 2] + half_w + gap / 2)
                          & (np.abs(rows[:, 1] - y) < rows[:, 3] + half_h + gap / 2)):
                break
        else:
            return None
        taken[count] = x, y, label.width / 2, label.height / 2
        count += 1
        out.append(Box(float(x), float(y), label.width, label.height))
    return out


def overlapping(boxes: Sequence[Box]) -> int:
    """How many pairs of ``boxes`` intersect."""
    return sum(1 for i, a in enumerate(boxes) for b in boxes[i + 1:] if a.meets(b))
