"""The stacked closure solver (mechscrew.closure.solve) on residual models whose answers are known."""

from __future__ import annotations

import numpy as np

import urdf_ext
from mechscrew.closure import damped_step
from mechscrew.closure.solve import Linear, TrustRegion, solve

from .conftest import MODELS

MODEL = urdf_ext.load(MODELS / "four_bar.urdf")  # only named: the toy residuals are vector spaces


class _Square:
    """r(x) = x² − t, one unknown x per configuration (x, t): t is never stepped, and the Jacobian
    2x vanishes at x = 0."""

    vector_space = True

    def __init__(self) -> None:
        self.steps: list[np.ndarray] = []
        self.x, self.r = np.zeros(0), np.zeros(0)

    def linearise(self, q: np.ndarray, iteration: int) -> Linear:
        self.x, self.r = q[:, 0].copy(), q[:, 0] ** 2 - q[:, 1]
        return Linear(np.abs(self.r), np.abs(self.r) < 1e-12)

    def settle(self, rows: np.ndarray, done: np.ndarray, iteration: int) -> None:
        pass

    def step(self, keep: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        step = damped_step.damped_step((2.0 * self.x[keep])[:, None, None], -self.r[keep][:, None], radius)
        self.steps.append(step.norm)
        return np.concatenate([step.dx, np.zeros_like(step.dx)], axis=1), step.predicted, step.norm


def _solve(start: list[float], target: list[float]) -> tuple[np.ndarray, np.ndarray, _Square]:
    residuals = _Square()
    q = np.stack([start, target], axis=1)
    closed = solve(MODEL, residuals, q, 60)
    assert np.array_equal(q[:, 1], target)
    return q[:, 0], closed, residuals


def test_a_stack_closes_each_configuration_on_its_own_root() -> None:
    x, closed, _ = _solve([1.0, 3.0, -1.5], [4.0, 2.0, 9.0])
    assert closed.all()
    assert np.allclose(x, [2.0, np.sqrt(2.0), -3.0], rtol=0.0, atol=1e-12)


def test_an_equation_without_a_root_is_left_open() -> None:
    """x² = −1 has no root: its steps stop lowering the residual, its radius collapses, and it stays
    open while the other configuration of the stack closes."""
    x, closed, _ = _solve([1.0, 0.5], [4.0, -1.0])
    assert closed.tolist() == [True, False]
    assert abs(x[1]) < 1e-3  # it ends next to the least-squares point x = 0


def test_steps_next_to_a_singular_start_are_bounded_by_the_radius() -> None:
    """From x = 1e-6 the Gauss–Newton step of x² = 4 would be 2e6 long: the first step taken has the
    starting trust radius (to the secular equation's tolerance), and the solve still closes."""
    x, closed, residuals = _solve([1e-6], [4.0])
    assert closed[0] and abs(abs(x[0]) - 2.0) < 1e-12
    assert abs(residuals.steps[0][0] - damped_step.RADIUS) <= 0.1 * damped_step.RADIUS


def test_a_step_that_raises_the_residual_too_far_is_taken_back() -> None:
    """TrustRegion.judge: a step that raised the residual beyond NONMONOTONE times the least one is
    taken back (the configuration returns where it was, its radius shrinks); one that lowered it is kept."""
    q = np.array([[0.0], [0.0]])
    trust = TrustRegion(q)
    moving = np.array([0, 1])
    trust.record(moving, np.array([1.0, 1.0]), np.array([0.1, 0.1]), np.array([0.4, 0.4]))
    q += 0.4
    back = trust.judge(moving, np.array([0.5, 1.0 + damped_step.NONMONOTONE]))
    assert back.tolist() == [False, True]
    assert q[:, 0].tolist() == [0.4, 0.0]
    assert trust.radius[1] < damped_step.RADIUS and trust.radius[0] == damped_step.RADIUS
