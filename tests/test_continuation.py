"""The one continuation of paths, grid lines, chains and independent stacks (mechscrew.closure.continuation)."""

from __future__ import annotations

import numpy as np
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.closure import continuation
from mechscrew.closure.continuation import Closer, close_chains, close_lines
from mechscrew.closure.pose import CLOSURE_TOL, close, residual_norm
from mechscrew.exceptions import ClosureError

from .conftest import MODELS


def _closer(name: str, driven: tuple[str, ...], do_close: bool = True) -> Closer:
    model = urdf_ext.load(MODELS / f"{name}.urdf")
    return Closer(model, pipeline_for(model), driven, do_close)


def _crank(model: urdf_ext.ClosedLoopModel) -> int:
    """The crank O's coordinate index."""
    return int(model.tree.joints[model.tree.getJointId("O")].idx_q)


def _by_small_steps(model: urdf_ext.ClosedLoopModel, start: float, crank: float) -> np.ndarray:
    """The crank turned from the reference pose (at ``start``) to ``crank`` by steps of about 0.025 rad,
    each closed from the last."""
    q = np.asarray(model.q_ref, dtype=float)
    for v in np.linspace(start, crank, int(abs(crank - start) / 0.025) + 2)[1:]:
        q = np.array(close(model, q, {"O": float(v)}, restarts=0).q)
    return q


def test_a_path_keeps_the_assembly_it_starts_on() -> None:
    """A four-bar crank swept over 5 rad from its reference pose in 101 samples: every sample closes,
    holds its driven value, and is the pose that turning the crank by small steps reaches."""
    closer = _closer("four_bar", ("O",))
    start = float(np.asarray(closer.model.q_ref)[_crank(closer.model)])
    values = np.linspace(start, start + 5.0, 101)[:, None]
    q, closed = closer.path(values)
    assert closed.all()
    assert max(residual_norm(closer.model, x)[0] for x in q) < CLOSURE_TOL
    assert np.array_equal(q[:, _crank(closer.model)], values[:, 0])  # held exactly
    for row in (50, 100):
        expected = _by_small_steps(closer.model, start, float(values[row, 0]))
        assert np.allclose(np.angle(np.exp(1j * (q[row] - expected))), 0.0, atol=1e-6)


def test_a_path_and_a_grid_line_are_the_same_continuation() -> None:
    """One line of driven values closed as a path (one at a time) and as a grid line (stacked):
    the same samples close, at the same poses to within the closure's tolerance."""
    closer = _closer("four_bar", ("O",))
    values = np.linspace(0.2, 1.6, 30)[:, None]
    q_path, closed_path = closer.path(values)
    q_line, closed_line, js = close_lines(closer, q_path[:1], closed_path[:1], values[None])
    assert np.array_equal(closed_line[0], closed_path) and js is not None
    assert np.allclose(q_line[0], q_path, rtol=0.0, atol=1e-8)


def test_a_path_without_closure_takes_its_samples_as_given() -> None:
    closer = _closer("four_bar", ("O",), do_close=False)
    values = np.linspace(0.0, 1.0, 5)[:, None]
    q, closed = closer.path(values)
    expected = np.broadcast_to(np.asarray(closer.model.q_ref, dtype=float), q.shape).copy()
    expected[:, _crank(closer.model)] = values[:, 0]
    assert closed.all() and np.array_equal(q, expected)


def test_close_one_does_not_try_a_start_twice(monkeypatch: pytest.MonkeyPatch) -> None:
    """The one-at-a-time fallback tries each distinct start once, and raises the first start's error."""
    closer = _closer("four_bar", ("O",))
    calls: list[np.ndarray] = []

    def refuse(model: urdf_ext.ClosedLoopModel, q: np.ndarray, *args: object, **kwargs: object) -> None:
        calls.append(np.array(q))
        raise ClosureError(model.source, f"loop{len(calls)}", 1.0, "")

    monkeypatch.setattr(continuation, "close_loops", refuse)
    q = np.asarray(closer.model.q_ref, dtype=float)
    with pytest.raises(ClosureError, match="loop1"):
        closer.close_one((q, q.copy()), np.array([0.3]))
    assert len(calls) == 1 and calls[0][_crank(closer.model)] == 0.3
    with pytest.raises(ClosureError, match="loop2"):  # the first of this call's two attempts
        closer.close_one((q, q + 0.01), np.array([0.3]))
    assert len(calls) == 3


def test_independent_configurations_the_stack_cannot_close_are_closed_one_at_a_time() -> None:
    """A sphere-in-cylinder loop is not closed in a stack: each configuration is closed on its own."""
    model = urdf_ext.load(MODELS / "shaft_s_sc.urdf")
    rng = np.random.default_rng(4)
    poses = np.stack([kinematics.perturb(model, np.asarray(model.q_ref, dtype=float), rng, 0.05) for _ in range(4)])
    q, closed = Closer(model, pipeline_for(model), (), True).each(poses)
    assert closed.all() and max(residual_norm(model, x)[0] for x in q) < CLOSURE_TOL
    assert np.allclose(q, poses, atol=0.2) and not np.array_equal(q, poses)


def test_chains_close_every_sample_from_its_chain_s_last() -> None:
    """Scattered crank values in chains: every one closes, with its value, and the screws returned
    are those at the configurations returned."""
    closer = _closer("four_bar", ("O",))
    values = np.linspace(-0.5, 1.5, 2 * continuation.CHAIN + 3)[:, None]
    reference = np.asarray(closer.model.q_ref, dtype=float)
    q, closed, js = close_chains(closer, values, reference)
    assert closed.all() and np.array_equal(q[:, _crank(closer.model)], values[:, 0])
    fresh = kinematics.screws(closer.model, q, centres=True)
    assert np.allclose(js.twists, fresh.twists, rtol=0.0, atol=1e-12)


def test_a_given_configuration_that_does_not_close_is_kept_as_given(monkeypatch: pytest.MonkeyPatch) -> None:
    """A path of given configurations (nothing driven): a sample that does not close keeps its given
    configuration, not closed, and the path goes on from the last one closed."""
    closer = _closer("four_bar", ())
    reference = np.asarray(closer.model.q_ref, dtype=float)
    full = np.stack([reference + 0.01 * k for k in range(4)])
    closing = continuation.close_loops

    def refuse_the_third(model: urdf_ext.ClosedLoopModel, q: np.ndarray, *args: object, **kwargs: object) -> object:
        if np.array_equal(q, full[2]):
            raise ClosureError(model.source, "loop", 1.0, "")
        return closing(model, q, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(continuation, "close_loops", refuse_the_third)
    q, closed = closer.path(np.arange(4.0)[:, None], full)
    assert closed.tolist() == [True, True, False, True]
    assert np.array_equal(q[2], full[2])
