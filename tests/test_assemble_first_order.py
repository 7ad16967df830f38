"""The first-order misfit: its χ² weights, quantiles and shares."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi

from mechscrew import load
from mechscrew.analysis.assemble.chain import Chain
from mechscrew.analysis.assemble.first_order import norm_quantiles, predict
from mechscrew.analysis.assemble.misfit import nominal


@pytest.mark.parametrize("k", [1, 2, 3, 6])
def test_equal_weights_give_the_chi_distribution(k: int) -> None:
    p50, p95 = norm_quantiles(np.full(k, 4.0), (0.5, 0.95))
    assert p50 == pytest.approx(2 * chi.ppf(0.5, k), rel=1e-12) and p95 == pytest.approx(2 * chi.ppf(0.95, k))


def test_unequal_weights_give_the_sum_s_quantiles() -> None:
    weights = np.array([3.0, 1.0, 0.2])
    z = np.random.default_rng(5).standard_normal((400_000, 3))
    sampled = np.percentile(np.sqrt((z * z) @ weights), [50, 95])
    assert np.allclose(norm_quantiles(weights, (0.5, 0.95)), sampled, rtol=0.01)
    assert norm_quantiles(np.zeros(3), (0.5,)) == (0.0,)
    assert norm_quantiles(np.array([1.0, 1e-40]), (0.95,), floor=1e-30) == norm_quantiles(np.array([1.0]), (0.95,))


def test_the_four_bar_prediction_is_its_eight_axial_errors() -> None:
    model = load("four_bar")
    chain = Chain(model, np.asarray(model.q_ref))
    split = nominal(chain)
    scale = np.tile([0.0, 0.0, 0.0, 1e-5, 1e-5, 1e-5], (len(chain.features), 1))
    prediction = predict(chain.feature_jacobian(), split.stresses, scale, chain.length)
    assert prediction.length[0] == pytest.approx(math.sqrt(8) * 1e-5, rel=1e-12)
    assert prediction.length_weights.size == 1 and prediction.angle[0] == 0.0
    axial = prediction.contributions[:, 5]  # each feature's z translation: the pins are along z
    assert np.allclose(axial, axial[0]) and prediction.contributions[:, 3:5].max() < 1e-20 * axial[0]
    assert prediction.contributions.sum() == pytest.approx(np.trace(prediction.covariance))
