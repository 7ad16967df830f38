"""io.text.plural: the count and the word in the number it takes."""

from __future__ import annotations

import pytest

from mechscrew.io.text import plural


@pytest.mark.parametrize(("count", "word", "expected"), [
    (1, "actuated joint", "1 actuated joint"), (2, "actuated joint", "2 actuated joints"),
    (0, "transition", "0 transitions"), (1, "mobility", "1 mobility"), (3, "mobility", "3 mobilities"),
    (2, "day", "2 days"), (4, "match", "4 matches"), (2, "bus", "2 buses"),
])
def test_plural(count: int, word: str, expected: str) -> None:
    assert plural(count, word) == expected


def test_an_irregular_plural_is_given() -> None:
    assert plural(2, "axis", "axes") == "2 axes" and plural(1, "axis", "axes") == "1 axis"
