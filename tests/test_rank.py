"""Numerical rank with margins, single and batched, whole and by blocks."""

from __future__ import annotations

import numpy as np

from mechscrew.rank import rank, rank_and_null_space, rank_matrices
from mechscrew.utils import DEFAULT, Tolerances


def test_batched_block_ranks_match_single() -> None:
    rng = np.random.default_rng(0)
    a = rng.normal(size=(20, 12, 8))
    b = rng.normal(size=(20, 6, 4))
    a[::3, :, 0] = a[::3, :, 1]  # rank 7 on every third
    b[1::2, :, 3] = 0.0  # rank 3 on every other
    result = rank_matrices([a, b], 20, DEFAULT)
    for k in range(20):
        whole = np.zeros((18, 12))
        whole[:12, :8], whole[12:, 8:] = a[k], b[k]
        assert result.rank[k] == rank(whole).rank
        assert tuple(result.blocks[k]) == (7 if k % 3 == 0 else 8, 3 if k % 2 else 4)


def test_rank_margin_flags_ambiguous() -> None:
    result = rank(np.diag([1.0, 1e-7, 1e-12]))
    assert result.rank == 2 and result.ambiguous  # 1e-12 / 1e-7 > 1e-6: too close to call
    clear = rank(np.diag([1.0, 1.0, 0.0]))
    assert (clear.rank, clear.ambiguous, clear.smallest_kept, clear.largest_dropped) == (2, False, 1.0, 0.0)


def test_threshold_decides_rank() -> None:
    matrix = np.diag([1.0, 1e-6])
    assert rank(matrix).rank == 2
    assert rank(matrix, Tolerances(rank=1e-5)).rank == 1


def test_null_space_is_orthonormal_and_annihilated() -> None:
    rng = np.random.default_rng(2)
    matrix = rng.normal(size=(4, 7))
    result, null = rank_and_null_space(matrix)
    assert result.rank == 4 and null.shape == (7, 3)
    assert np.allclose(null.T @ null, np.eye(3)) and np.allclose(matrix @ null, 0.0)
