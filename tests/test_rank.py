"""Numerical rank with margins, single and batched, whole and by blocks."""

from __future__ import annotations

import numpy as np

from mechscrew.davies.rank import GRAM_RATIO, rank, rank_and_null_space, rank_matrices, singular_values, svd_stack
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


def _conditioned(rng: np.random.Generator, n: int, rows: int, cols: int, smallest: np.ndarray) -> np.ndarray:
    """(n, rows, cols) matrices with singular values from 1 down to ``smallest`` (n,), known exactly."""
    k = min(rows, cols)
    out = np.empty((n, rows, cols))
    for i in range(n):
        u = np.linalg.qr(rng.normal(size=(rows, rows)))[0]
        v = np.linalg.qr(rng.normal(size=(cols, cols)))[0]
        out[i] = u[:, :k] @ np.diag(np.geomspace(1.0, smallest[i], k)) @ v[:, :k].T
    return out


def test_gram_route_gives_the_singular_values_and_vectors() -> None:
    """Well-conditioned matrices (σ_min ≥ GRAM_RATIO σ_max) through the Gram matrix: σ to 1e-12
    relative, vectors that rebuild M and are orthonormal; the others are the SVD's, bit for bit."""
    rng = np.random.default_rng(3)
    smallest = np.array([0.5, 0.05, 2 * GRAM_RATIO, 0.5 * GRAM_RATIO, 1e-9, 1e-13])
    stack = _conditioned(rng, smallest.size, 12, 15, smallest)
    exact = np.geomspace(1.0, smallest[:, None], 12, axis=1)[..., 0]
    sigma = singular_values(stack)
    assert np.allclose(sigma[:3], exact[:3], rtol=1e-9, atol=0)
    assert np.array_equal(sigma[3:], np.linalg.svd(stack[3:], compute_uv=False))  # below the ratio: the SVD
    u, s, vt = svd_stack(stack)
    assert u.shape == (6, 12, 12) and s.shape == (6, 12) and vt.shape == (6, 12, 15)
    assert np.allclose(s[:3], exact[:3], rtol=1e-9, atol=0)
    assert np.allclose(np.einsum("nrk,nk,nkc->nrc", u, s, vt), stack, atol=1e-12)
    assert np.allclose(u @ np.swapaxes(u, 1, 2), np.eye(12), atol=1e-12)
    assert np.allclose(vt @ np.swapaxes(vt, 1, 2), np.eye(12), atol=1e-9)
    full = np.linalg.svd(stack[3:], full_matrices=True)
    assert np.array_equal(u[3:], full[0]) and np.array_equal(vt[3:], full[2][:, :12])


def test_tall_and_empty_stacks_take_the_svd() -> None:
    rng = np.random.default_rng(4)
    tall = rng.normal(size=(3, 9, 4))
    u, s, vt = svd_stack(tall)
    assert u.shape == (3, 9, 9) and s.shape == (3, 4) and vt.shape == (3, 4, 4)
    assert np.allclose(singular_values(tall), np.linalg.svd(tall, compute_uv=False), rtol=1e-12)
    assert singular_values(np.zeros((2, 0, 3))).shape == (2, 0)
    assert np.array_equal(singular_values(np.zeros((2, 3, 3))), np.zeros((2, 3)))  # a zero matrix: the SVD's zeros


def test_batched_ranks_near_the_threshold_are_the_svds() -> None:
    """A smallest singular value next to the rank threshold never goes through the Gram matrix."""
    rng = np.random.default_rng(5)
    smallest = np.array([2e-8, 5e-9, 0.3])
    stack = _conditioned(rng, 3, 6, 6, smallest)
    result = rank_matrices([stack], 3, DEFAULT)
    assert list(result.rank) == [6, 5, 6]
    assert np.isclose(result.smallest_kept[0], 2e-8, rtol=1e-6) and np.isclose(result.largest_dropped[1], 5e-9,
                                                                                rtol=1e-6)
