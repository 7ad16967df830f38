"""Label boxes: text measured in DejaVu Sans, placed where no other box is."""

from __future__ import annotations

import numpy as np
import pytest

from mechscrew.view.labels import Box, Label, overlapping, place, text_width


def test_text_width_adds_the_characters_advances() -> None:
    """'mm' is twice 'm'; 'i' is narrower than 'm'; an unknown character counts as one em."""
    assert text_width("mm", 10.0) == pytest.approx(2 * text_width("m", 10.0))
    assert text_width("i", 10.0) < text_width("m", 10.0)
    assert text_width("\u00e9", 10.0) == pytest.approx(10.0)


def test_boxes_meet_only_when_they_overlap() -> None:
    a = Box(0.0, 0.0, 10.0, 4.0)
    assert a.meets(Box(9.0, 0.0, 10.0, 4.0)) and not a.meets(Box(10.5, 0.0, 10.0, 4.0))
    assert a.meets(Box(10.5, 0.0, 10.0, 4.0), gap=1.0)
    assert overlapping([a, Box(9.0, 0.0, 10.0, 4.0), Box(0.0, 10.0, 2.0, 2.0)]) == 1


def test_place_takes_the_first_free_place() -> None:
    """The second label cannot sit on the first: it takes its second candidate; with no free
    candidate at all, no placement."""
    first = Label("a", 10.0, 4.0, np.array([[0.0, 0.0]]))
    second = Label("b", 10.0, 4.0, np.array([[2.0, 0.0], [0.0, 20.0]]))
    boxes = place([first, second])
    assert boxes is not None and (boxes[1].x, boxes[1].y) == (0.0, 20.0)
    assert place([first, second], fixed=[Box(0.0, 20.0, 4.0, 4.0)]) is None
