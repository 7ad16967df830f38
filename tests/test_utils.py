"""Shared helpers (mechscrew.utils): the cross product, the BLAS thread limit."""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from mechscrew import utils
from mechscrew.utils import cross, one_thread


def test_cross_is_numpys_along_any_axis() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(4, 5, 3, 1)), rng.normal(size=(4, 5, 3, 2))
    assert np.array_equal(cross(a, b, axis=-2), np.cross(a, b, axis=-2))  # broadcast over the last axis
    c, d = rng.normal(size=(7, 3)), rng.normal(size=(1, 3))
    assert np.array_equal(cross(c, d), np.cross(c, d))
    e, f = rng.normal(size=(2, 3, 6)), rng.normal(size=(1, 3, 1))
    assert np.array_equal(cross(e, f, axis=1), np.cross(e, f, axis=1))
    # e_x × e_y = e_z: a value, not only an agreement.
    assert np.array_equal(cross(np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])), [0.0, 0.0, 1.0])


def test_one_thread_limits_blas_and_restores_it() -> None:
    def blas_threads() -> list[int]:
        return [int(i["num_threads"]) for i in threadpool_info() if i["user_api"] == "blas"]

    before = blas_threads()
    with one_thread():
        assert blas_threads() and all(n == 1 for n in blas_threads())
    assert blas_threads() == before
    # The scan of loaded libraries is made once, not at every call.
    assert utils._controller() is utils._controller()


def test_components_are_labelled_by_their_smallest_node() -> None:
    from mechscrew.utils import components

    labels = components(6, np.array([4, 3, 1]), np.array([3, 5, 2]))
    assert labels.tolist() == [0, 1, 1, 3, 3, 3]
    assert components(3, np.zeros(0, dtype=int), np.zeros(0, dtype=int)).tolist() == [0, 1, 2]


def test_a_renamed_keyword_still_works_with_a_warning() -> None:
    import warnings

    from mechscrew.utils import renamed

    @renamed(tol="thresholds")
    def f(x: int, thresholds: int = 1) -> int:
        return x * thresholds

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert f(2, thresholds=3) == 6  # the new name: no warning
    with pytest.warns(DeprecationWarning, match=r"f\(tol=\.\.\.\) is deprecated: pass thresholds="):
        assert f(2, tol=5) == 10
    with pytest.raises(TypeError, match="both 'tol' and 'thresholds'"):
        f(2, tol=5, thresholds=3)
