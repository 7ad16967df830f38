"""The first-order prediction of the misfit, and which tolerances it comes from.

At first order the closure residuals of a build are ``e = G δ``: ``G`` (6L × 6·features) maps
every feature error component ``[θ; t]`` [rad, m] to the scaled loop residuals ``[θ; p / L]``
(:meth:`~mechscrew.analysis.assemble.chain.Chain.feature_jacobian`). The best assembly removes
the part of ``e`` that joint motions can absorb, the range of ``M_N``; what is left is the
projection of ``e`` onto the left null space of ``M_N`` (the self-stress states), orthogonal in
the least squares' own metric: rotations in rad, translations divided by the characteristic
length L (so that the split does not depend on units). With ``N`` an orthonormal basis of that
space, the misfit is ``r = N Nᵀ G δ``; with the errors independent and normal of standard
deviations σ, its covariance is ``N Nᵀ G diag(σ²) Gᵀ N Nᵀ``.

The misfit's translation (and, separately, rotation) norm over all loops is then the square
root of a weighted sum of χ²₁ variables (weights: the eigenvalues of that part's covariance):
its RMS is the square root of their sum (exactly), its quantiles those of that distribution
(:func:`norm_quantiles`).

The first-order prediction holds while the errors are small against the mechanism: the
joint frames move by the tolerance times the lever arms, and the prediction departs from the
sampled misfit by a relative amount of the order of the tolerance angle (and of LENGTH / L).
On the bundled four-bar the sampled RMS leaves the prediction by 0.03 % at 10 mrad, 0.3 % at
30 mrad and 13 % at 0.1 rad (where a quarter of the builds no longer assemble near the pose).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mechscrew.utils import readonly

__all__ = ["QUANTILE_DRAWS", "Prediction", "norm_draws", "norm_quantiles", "predict"]


@dataclass(frozen=True)
class Prediction:
    """The first-order misfit distribution.

    Attributes:
        covariance: (6L, 6L) covariance of the scaled misfit residuals ``[θ; p / L]`` per loop.
        length: (rms, p50, p95) of the translation misfit norm over all loops [m].
        angle: (rms, p50, p95) of the rotation misfit norm over all loops [rad].
        contributions: (features, 6) each feature error component's part of the misfit
            variance in the least squares' metric (rad² and (m / L)²) [-], summing to the total.
        length_weights: The translation norm's χ² weights: √(Σ wᵢ zᵢ²) is distributed as it [m²].
        angle_weights: The same for the rotation norm [rad²].
    """

    covariance: np.ndarray
    length: tuple[float, float, float]
    angle: tuple[float, float, float]
    contributions: np.ndarray
    length_weights: np.ndarray
    angle_weights: np.ndarray


#: Draws of the first-order distribution its quantiles are read from when its weights differ [-]
#: (their precision: about 0.3 % at the 95th percentile).
QUANTILE_DRAWS = 1 << 18


def norm_draws(weights: np.ndarray, count: int = QUANTILE_DRAWS) -> np.ndarray:
    """(count,) draws of √(Σ wᵢ zᵢ²) for standard normal zᵢ, from a fixed generator (the same
    weights, the same draws)."""
    z = np.random.default_rng(0).standard_normal((count, weights.size))
    return np.sqrt((z * z) @ weights)


def norm_quantiles(weights: np.ndarray, levels: tuple[float, ...], floor: float = 0.0) -> tuple[float, ...]:
    """Quantiles at ``levels`` of √(Σ wᵢ zᵢ²) for standard normal zᵢ (weights ≥ 0, any units²).

    Weights below ``floor`` are rounding and left out. Equal weights give the χ distribution's
    quantiles exactly; otherwise they are read from :data:`QUANTILE_DRAWS` draws of the sum (a
    fixed generator: the same weights give the same numbers).
    """
    w = np.asarray(weights, dtype=float)
    w = w[w > max(floor, 1e-14 * float(w.max(initial=0.0)), 1e-300)]
    if w.size == 0:
        return tuple(0.0 for _ in levels)
    from scipy.stats import chi

    if float(w.max() - w.min()) <= 1e-9 * float(w.max()):
        return tuple(float(math.sqrt(float(w.mean())) * chi.ppf(p, w.size)) for p in levels)
    return tuple(float(x) for x in np.percentile(norm_draws(w), [100.0 * p for p in levels]))


def _spread(block: np.ndarray, floor: float) -> tuple[tuple[float, float, float], np.ndarray]:
    weights = np.clip(np.linalg.eigvalsh(0.5 * (block + block.T)), 0.0, None)
    weights = weights[weights > floor]
    p50, p95 = norm_quantiles(weights, (0.5, 0.95), floor)
    return (float(math.sqrt(weights.sum())), p50, p95), weights


def predict(feature_jacobian: np.ndarray, stresses: np.ndarray, scale: np.ndarray, length: float) -> Prediction:
    """The first-order misfit of builds with independent normal feature errors.

    Args:
        feature_jacobian: ``G`` (6L, features × 6), scaled residuals per error component.
        stresses: ``N`` (6L, C_N), orthonormal basis of the left null space of ``M_N``.
        scale: (features, 6) standard deviations of the error components [rad, m].
        length: The characteristic length L [m].
    """
    loops = feature_jacobian.shape[0] // 6
    projected = stresses.T @ feature_jacobian  # (C_N, 6·features): each component's misfit, in N's coordinates
    variance = scale.reshape(-1) ** 2
    inner = (projected * variance[None, :]) @ projected.T
    covariance = stresses @ inner @ stresses.T
    contributions = (np.sum(projected**2, axis=0) * variance).reshape(scale.shape)
    rotation = np.concatenate([np.arange(6 * i, 6 * i + 3) for i in range(loops)]) if loops else np.zeros(0, int)
    translation = rotation + 3
    floor = 1e-24 * max(float(np.trace(covariance)), 1e-300)  # rounding, 1e-12 of the misfit's RMS
    lengths, length_weights = _spread(covariance[np.ix_(translation, translation)] * length**2, floor * length**2)
    angles, angle_weights = _spread(covariance[np.ix_(rotation, rotation)], floor)
    return Prediction(readonly(covariance), lengths, angles, readonly(contributions), readonly(length_weights),
                      readonly(angle_weights))
