"""Helpers shared by the suggestion tests (tests/test_suggest.py and tests/test_suggest_floating.py)."""

from __future__ import annotations

from mechscrew.design.suggest import Suggestion

__all__ = ["_A", "_B", "_X", "_Z", "_kinds"]


def _kinds(s: Suggestion) -> dict[str, str]:
    return {c.joint: c.after for c in s.changes}


_Z, _X = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)
_A = (0.5, 0.8660254037844386, 0.0)
_B = (3.3722813232690143, 0.0, 0.0)
