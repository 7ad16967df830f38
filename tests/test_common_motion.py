"""Motions common to a group's boundary joints (mechscrew.davies.common_motion): the intersection
matrix and the coaxial closed form."""

from __future__ import annotations

import numpy as np

from mechscrew.davies.common_motion import coaxial, intersection_matrix


def test_intersection_of_two_coaxial_revolutes_is_one_line() -> None:
    twist = np.array([0.0, 0.0, 1.0, 0.0, -1.0, 0.0])[None, :, None]
    other = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])[None, :, None]
    same = intersection_matrix([twist, 2.0 * twist])
    apart = intersection_matrix([twist, other])
    assert same.shape == (1, 6, 2)
    assert 2 - np.linalg.matrix_rank(same[0]) == 1
    assert 2 - np.linalg.matrix_rank(apart[0]) == 0


def test_coaxial_shortcut_is_the_accurate_test_at_any_threshold() -> None:
    # The cheap "certainly not on one screw" bound must never decide otherwise than the
    # accurate ‖u_i ∓ u_1‖ test, whatever the rank threshold: pairs of twists at angles from
    # 1e-10 to 1 rad, sizes up to 10³ apart, and both orientations.
    rng = np.random.default_rng(11)
    n, pairs = 64, 40
    base = rng.normal(size=(n, pairs, 6))
    base /= np.linalg.norm(base, axis=-1, keepdims=True)
    angles = 10.0 ** rng.uniform(-10, 0, size=(n, pairs, 1))
    other = base + angles * rng.normal(size=(n, pairs, 6))
    other *= rng.choice([-1.0, 1.0], size=(n, pairs, 1)) * 10.0 ** rng.uniform(0, 3, size=(n, pairs, 1))
    lines = np.concatenate([base, other], axis=1)  # (N, 2·pairs, λ)
    norms = np.linalg.norm(lines, axis=-1)
    units = lines / norms[..., None]
    index = np.stack([np.arange(pairs), pairs + np.arange(pairs)], axis=1)
    both = 0
    for rank_tol in (1e-12, 1e-8, 1e-4, 1e-1, 0.5):
        got = coaxial(units, norms, index, rank_tol)
        a, b = units[:, index[:, 0]], units[:, index[:, 1]]
        sign = np.sign(np.sum(a * b, axis=-1, keepdims=True))
        apart = np.linalg.norm(b - np.where(sign == 0, 1.0, sign) * a, axis=-1)
        sizes = norms[:, index]
        expected = apart * sizes.min(axis=2) <= np.sqrt(2.0) * rank_tol * sizes.max(axis=2)
        assert np.array_equal(got, expected.astype(int)), rank_tol
        both += int(0 < expected.sum() < expected.size)
    assert both >= 3  # most thresholds see pairs on both sides of the decision
