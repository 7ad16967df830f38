"""The made mechanism's kinematics: its frames, and its derivatives against finite differences."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mechscrew import kinematics, load
from mechscrew.analysis.assemble.chain import Chain, State
from mechscrew.cli.main import main

MODELS = ["four_bar", "gough_stewart_6sps", "tsai_3upu", "kelvin_lumped", "kelvin_six_contacts", "hooke_skew",
          "watt_six_bar"]


def _residual(chain: Chain, errors: np.ndarray, state: State) -> np.ndarray:
    return chain.residual(chain.frames(chain.made(errors), state)[2])[0]


def _check_derivatives(chain: Chain) -> None:
    rng = np.random.default_rng(4)
    errors = rng.standard_normal((1, len(chain.features), 6)) * 1e-3
    state = chain.start(1)
    chain.step(state, np.array([0]), rng.standard_normal((1, chain.n_columns)) * 1e-2)  # away from the pose
    r = _residual(chain, errors, state)
    jac = chain.jacobian(*chain.frames(chain.made(errors), state))[0]
    eps = 1e-7
    for column in range(chain.n_columns):
        moved = State(state.motion.copy(), state.factors.copy())
        dx = np.zeros((1, chain.n_columns))
        dx[0, column] = eps
        chain.step(moved, np.array([0]), dx)
        assert np.allclose((_residual(chain, errors, moved) - r) / eps, jac[:, column], atol=2e-6), column
    g = chain.feature_jacobian()
    nominal = chain.start(1)
    for k in range(g.shape[1]):
        shifted = np.zeros((1, len(chain.features), 6))
        shifted.reshape(-1)[k] = eps
        assert np.allclose(_residual(chain, shifted, nominal) / eps, g[:, k], atol=2e-6), k


@pytest.mark.parametrize("name", MODELS)
def test_the_nominal_mechanism_closes_and_its_frames_are_pinocchio_s(name: str) -> None:
    model = load(name)
    q = np.asarray(model.q_ref)
    chain = Chain(model, q)
    r = _residual(chain, np.zeros((1, len(chain.features), 6)), chain.start(1))
    assert np.abs(r).max() < 1e-9
    placed = kinematics.link_placements(model, q, [b.name for b in model.bodies[1:]])
    for body in model.bodies[1:]:
        assert np.allclose(placed[body.name], chain.world[body.index], atol=1e-12)
    assert len(chain.features) == 2 * (len(model.tree_joints) + len(model.loops))


@pytest.mark.parametrize("name", MODELS)
def test_the_jacobians_are_the_finite_differences_away_from_the_pose(name: str) -> None:
    model = load(name)
    _check_derivatives(Chain(model, np.asarray(model.q_ref)))


def test_a_planar_tree_joint_is_stepped_as_pinocchio_integrates_it(tmp_path: Path,
                                                                   capsys: pytest.CaptureFixture[str]) -> None:
    # The first 20 suggestions hold planar pairs among them.
    assert main(["suggest", "slider_crank_rrrp", "--limit", "20", "--write", str(tmp_path)]) == 0
    capsys.readouterr()
    planar = [f for f in sorted(tmp_path.glob("*.urdf")) if 'type="planar"' in f.read_text()]
    assert planar
    model = load(str(planar[0]))
    _check_derivatives(Chain(model, np.asarray(model.q_ref)))


def test_a_coupling_is_refused_by_name(tmp_path: Path) -> None:
    from mechscrew.exceptions import ConfigurationError

    text = (Path(__file__).parents[1] / "models" / "four_bar.urdf").read_text()
    geared = text.replace('<child link="rocker"/>', '<child link="rocker"/><mimic joint="O" multiplier="2"/>', 1)
    file = tmp_path / "geared.urdf"
    file.write_text(geared)
    model = load(str(file))
    assert model.couplings
    with pytest.raises(ConfigurationError, match="coupling"):
        Chain(model, np.asarray(model.q_ref))
