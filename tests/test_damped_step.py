"""The step rule of closure on plain arrays: minimum-norm, bounded by the trust radius, stack-free."""

from __future__ import annotations

import numpy as np

from mechscrew.closure.damped_step import FLOOR, MAX_RADIUS, RADIUS, damped_step, gain_ratio, next_radius, stages


def _problems(n: int, rows: int, columns: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, rows, columns)), rng.normal(size=(n, rows))


def test_an_unbounded_step_is_the_minimum_norm_solution() -> None:
    jac, rhs = _problems(5, 3, 7)
    step = damped_step(jac, rhs)
    for k in range(5):
        expected = np.linalg.pinv(jac[k]) @ rhs[k]
        assert np.allclose(step.dx[k], expected, rtol=1e-9, atol=1e-12)
        assert np.isclose(step.norm[k], np.linalg.norm(expected))
    assert not step.bounded.any()
    assert np.all(step.predicted < 1e-9 * np.linalg.norm(rhs, axis=1))  # full row rank: nothing left


def test_a_bounded_step_has_the_radius_and_is_levenberg_marquardt_s() -> None:
    """Next to a singular pose (a singular value of 1e-6) the Gauss–Newton step is huge; the bounded
    step has the radius, lies along (JᵀJ + μI)⁻¹ Jᵀ r for a μ ≥ the floor, and reports the residual
    its linear model leaves."""
    jac, rhs = _problems(4, 3, 5, seed=1)
    u, s, vt = np.linalg.svd(jac, full_matrices=False)
    s[:, -1] = 1e-6
    jac = u @ (s[..., None] * vt)
    step = damped_step(jac, rhs, np.array([0.3, 0.3, 1e9, 0.05]))
    assert step.bounded.tolist() == [True, True, False, True]
    assert np.allclose(step.norm[step.bounded], [0.3, 0.3, 0.05], rtol=0.1)
    for k in np.flatnonzero(step.bounded):
        j, r, dx = jac[k], rhs[k], step.dx[k]
        assert np.isclose(step.predicted[k], np.linalg.norm(r - j @ dx), rtol=1e-8)
        # dx = (JᵀJ + μI)⁻¹ Jᵀ r: Jᵀ(r − J dx) = μ dx for one μ, above the floor
        mu = (j.T @ (r - j @ dx)) / dx
        assert np.allclose(mu, mu[0], rtol=1e-2) and mu[0] >= FLOOR * np.sum(j * j)  # eigh of J Jᵀ: to ~1e-3


def test_each_problem_of_a_stack_is_solved_as_if_alone() -> None:
    """Bit for bit, whether a problem is bounded or not, whatever the others in the stack: the maps'
    results do not depend on their chunks."""
    jac, rhs = _problems(12, 4, 6, seed=2)
    radius = np.linspace(0.05, 3.0, 12)
    together = damped_step(jac, rhs, radius)
    assert 0 < together.bounded.sum() < 12
    for k in range(12):
        alone = damped_step(jac[k:k + 1], rhs[k:k + 1], radius[k:k + 1])
        assert np.array_equal(alone.dx[0], together.dx[k]) and alone.predicted[0] == together.predicted[k]


def test_held_columns_stay_exactly_still() -> None:
    jac, rhs = _problems(6, 3, 6, seed=3)
    jac[:, :, [1, 4]] = 0.0
    for radius in (np.inf, 1e-3):
        dx = damped_step(jac, rhs, radius).dx
        assert np.all(dx[:, [1, 4]] == 0.0)


def test_the_radius_follows_the_gain_ratio() -> None:
    radius, norm = np.full(5, 1.0), np.array([1.0, 1.0, 1.0, 0.2, 1.0])
    ratio = gain_ratio(np.full(5, 1.0), np.array([1.2, 0.99, 0.1, 0.1, 0.5]), np.array([0.5, 0.5, 0.1, 0.1, 1.0]))
    assert ratio[4] == -np.inf  # no decrease predicted
    accepted = np.array([False, True, True, True, True])
    out = next_radius(radius, ratio, norm, accepted)
    assert out[0] == 0.25  # rejected: a quarter of the step
    assert out[1] == 0.5  # poor: half the step
    assert out[2] == 2.0 and out[3] == 1.0  # good at the boundary: doubled; well inside: as it was
    assert next_radius(np.array([MAX_RADIUS]), np.array([1.0]), np.array([MAX_RADIUS]), np.array([True]))[0] \
        == MAX_RADIUS


def test_held_joints_far_away_are_reached_in_stages_of_one_radius() -> None:
    assert stages(np.array([0.0, 0.2, RADIUS, 1.01 * RADIUS, 3.0])).tolist() == [1, 1, 1, 2, int(np.ceil(3.0 / RADIUS))]
