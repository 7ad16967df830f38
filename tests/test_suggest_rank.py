"""Ranking of suggestions (mechscrew.design.rank): supports kept first, and a reason for each place."""

from __future__ import annotations

import itertools

import urdf_ext
from mechscrew.design.rank import constraints, reason, sort_key, standing
from mechscrew.design.rewrite import Change
from mechscrew.design.suggest import suggest
from mechscrew.report import suggest as suggest_report

from .conftest import MODELS

_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
_NOW = {"bearing0": 5, "bearing1": 5, "bearing2": 5}


def _change(joint: str, after: str, axis: tuple[float, float, float] | None = _X) -> Change:
    return Change(joint, "revolute", after, None if after == "removed" else axis, None, (0.0, 0.0, 0.0))


def test_shaft_in_three_bearings_keeps_every_bearing_first() -> None:
    """A shaft in three revolute bearings (C_N 10): the first suggestion keeps all three (one
    bearing locates, the others float); every set that keeps every support comes before every
    removal, and the first removal says why it comes after them."""
    result = suggest(urdf_ext.load(MODELS / "shaft_3r.urdf"), limit=20)
    first = result.suggestions[0]
    assert sorted(c.joint for c in first.changes) == ["bearing0", "bearing1", "bearing2"]
    assert all(c.after != "removed" for c in first.changes)
    assert first.reason.startswith("keeps every support") and first.reason.endswith("ranked first")
    removes = [any(c.after == "removed" for c in s.changes) for s in result.suggestions]
    assert True in removes and removes == sorted(removes)  # no keeping set after a removal
    k = removes.index(True)
    assert result.suggestions[k].reason.endswith(f"after {k}: those that keep every support come first")
    for s in result.suggestions:
        c = s.after.local.counts
        assert (c.redundant_constraints, c.mobility, c.idle) == (0, 1, 0)


def test_one_locating_bearing_before_the_constraint_spread() -> None:
    """Same supports, freedoms, joints and rarity: the set whose strongest joint keeps more constraints
    (a ball that locates, two point contacts) comes before two sliding balls and a thrust contact."""
    located = [_change("bearing0", "spherical"), _change("bearing1", "point_contact", _Y),
               _change("bearing2", "point_contact", _Z)]
    spread = [_change("bearing0", "sphere_cylinder"), _change("bearing1", "sphere_cylinder"),
              _change("bearing2", "point_contact", _X)]
    a, b = standing(located, _NOW, 6), standing(spread, _NOW, 6)
    assert (a.removed, a.added, a.joints, a.rarity) == (b.removed, b.added, b.joints, b.rarity) == (0, 10, 3, 7)
    assert a.held == (3, 1, 1) and b.held == (2, 2, 1)
    assert a.key < b.key
    assert "spread over more joints than in 1" in reason(b, a, 2)


def test_sort_key_is_the_standing_key() -> None:
    """The cheap key that orders every listed set is the key of the standing the reasons are told from."""
    histogram = [sum(v == h for v in _NOW.values()) for h in range(7)]
    kinds = ["cylindrical", "spherical", "planar", "sphere_cylinder", "point_contact", "removed"]
    for size in (1, 2, 3):
        for joints in itertools.combinations(sorted(_NOW), size):
            for afters in itertools.product(kinds, repeat=size):
                changes = [_change(j, k) for j, k in zip(joints, afters, strict=True)]
                assert sort_key(changes, histogram, _NOW, 6) == standing(changes, _NOW, 6).key


def test_constraints_of_a_joint() -> None:
    kinds = ("fixed", "revolute", "spherical", "point_contact", "removed")
    assert [constraints(k, 6) for k in kinds] == [6, 5, 3, 1, 0]
    assert [constraints(k, 3) for k in ("revolute", "planar", "removed")] == [2, 0, 0]


def test_reasons_in_the_text_and_json() -> None:
    """Each alternative's reason is printed under its headline and carried by mechscrew.suggest/1."""
    result = suggest(urdf_ext.load(MODELS / "slider_crank_rrrp.urdf"), limit=4)
    text = suggest_report.to_text(result)
    data = suggest_report.to_dict(result)  # validated against the schema by the test suite's wrapper
    reasons = [s["reason"] for s in data["suggestions"]]
    assert reasons == [s.reason for s in result.suggestions] and all(reasons)
    for r in reasons:
        assert f"     why here: {r}" in text
    assert reasons[0].endswith("ranked first") and all(f"after {i}:" in r for i, r in enumerate(reasons[1:], 1))
