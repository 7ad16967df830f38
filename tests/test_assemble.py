"""mechscrew.assemble: the misfit of builds under manufacturing tolerances, by two routes."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import mechscrew
from mechscrew import load
from mechscrew.analysis.assemble import AssemblyTolerance, assemble
from mechscrew.analysis.assemble import errors as draws
from mechscrew.analysis.assemble.chain import Chain
from mechscrew.analysis.assemble.misfit import assemble_stack, nominal
from mechscrew.cli.main import main
from mechscrew.exceptions import ConfigurationError

from .conftest import MODELS

FOUR_BAR = MODELS / "four_bar.urdf"


@pytest.fixture(scope="module")
def four_bar() -> mechscrew.analysis.assemble.Assembly:
    return assemble(load("four_bar"), (0.0, 1e-5), samples=8000, seed=3)


def test_the_four_bar_misfits_along_its_pin_axes_by_root_8_tolerances(four_bar) -> None:
    """Eight features, one axial error each, none absorbed by the planar motion: RMS √8 · 1e-5 m, no rotation."""
    expected = math.sqrt(8.0) * 1e-5
    assert four_bar.first_order.length_m.rms == pytest.approx(expected, rel=1e-9)
    assert four_bar.first_order.length_m.p95 == pytest.approx(1.959964 * expected, rel=1e-5)  # |N(0, 8σ²)|
    assert four_bar.misfit.length_m.rms == pytest.approx(expected, rel=0.03)  # 8000 builds: 0.8 % standard error
    assert four_bar.misfit.length_m.p95 == pytest.approx(four_bar.first_order.length_m.p95, rel=0.05)
    assert four_bar.misfit.angle_rad.max < 1e-15 and four_bar.first_order.angle_rad.rms == 0.0
    (loop,) = four_bar.loops
    assert loop.loop == "B" and np.allclose(np.abs(loop.direction), [0.0, 0.0, 1.0], atol=1e-9)
    assert four_bar.reached == 8000 and four_bar.redundant_constraints == 3


def test_the_four_bar_misfit_is_the_z_force_state_and_every_length_tolerance_shares_it(four_bar) -> None:
    top = four_bar.per_redundancy[0]
    assert top.kind == "force" and np.allclose(np.abs(top.axis.direction), [0, 0, 1]) and top.share > 0.999
    assert set(top.joints) == {"O", "A", "B", "D"}
    lengths = [s for s in four_bar.sensitivity if s.kind == "length"]
    assert len(lengths) == 8 and all(s.share == pytest.approx(1 / 8, rel=1e-9) for s in lengths)
    assert sum(s.share for s in four_bar.sensitivity) == pytest.approx(1.0)


def test_twice_the_tolerance_gives_twice_the_misfit() -> None:
    model = load("bennett")
    one = assemble(model, (1e-5, 1e-6), samples=300, seed=5)
    two = assemble(model, (2e-5, 2e-6), samples=300, seed=5)
    assert two.misfit.length_m.rms == pytest.approx(2 * one.misfit.length_m.rms, rel=1e-4)
    assert two.misfit.angle_rad.p95 == pytest.approx(2 * one.misfit.angle_rad.p95, rel=1e-4)
    assert two.first_order.length_m.rms == pytest.approx(2 * one.first_order.length_m.rms, rel=1e-9)
    assert one.misfit.length_m.rms > 1e-7  # Bennett's linkage is over-constrained: C_N 3


def test_sampled_and_first_order_agree_at_small_tolerances_and_part_at_large_ones() -> None:
    model = load("watt_six_bar")
    small = assemble(model, (1e-6, None), samples=2000, seed=1)
    assert small.misfit.length_m.rms == pytest.approx(small.first_order.length_m.rms, rel=0.05)
    assert small.misfit.angle_rad.rms == pytest.approx(small.first_order.angle_rad.rms, rel=0.05)
    lengths = np.asarray(small.lengths)
    large = assemble(model, (3e-2, None), samples=2000, seed=1)
    ratio = np.asarray(large.lengths) / 3e4 / lengths  # the same builds, scaled back
    assert np.nanmax(np.abs(ratio - 1.0)) > 1e-3  # nonlinear at 30 mrad: no longer proportional


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.urdf")), ids=lambda p: p.stem)
def test_every_exactly_constrained_bundled_model_assembles_with_zero_misfit(path: Path) -> None:
    model = load(str(path))
    result = assemble(model, (1e-4, None), samples=40, seed=2)
    if result.redundant_constraints:
        assert result.first_order.length_m.rms + result.first_order.angle_rad.rms * result.length > 1e-7
        return
    assert result.reached == 40
    assert result.misfit.length_m.max < 1e-11 * result.length and result.misfit.angle_rad.max < 1e-11
    assert result.first_order.length_m.rms == 0.0 and not result.per_redundancy


@pytest.mark.parametrize("name", ["four_bar", "slider_crank_rrrp", "shaft_2r", "bennett", "hooke_skew", "shaft_3s",
                                  "table_point_feet", "kinematic_coupling_parallel_vees"])
def test_every_self_aligning_file_suggest_writes_assembles_with_zero_misfit(name: str, tmp_path: Path,
                                                                            capsys: pytest.CaptureFixture[str]
                                                                            ) -> None:
    assert main(["suggest", name, "--write", str(tmp_path)]) == 0
    capsys.readouterr()
    written = sorted(tmp_path.glob("*suggestion_*.urdf"))
    assert written
    base = load(name)
    for file in written:
        result = assemble(base, (1e-4, None), samples=30, seed=4, compare=load(str(file)))
        assert result.misfit.length_m.p95 > 1e-7
        other = result.compared
        assert other is not None and other.redundant_constraints == 0 and other.reached == 30
        assert other.misfit.length_m.max < 1e-11 * other.length and other.misfit.angle_rad.max < 1e-11


def _rewritten(text: str, scale: float = 1.0, prefix: str = "", placed: bool = False) -> str:
    def origin(match: re.Match[str]) -> str:
        values = " ".join(repr(float(x) * scale) for x in match.group(1).split())
        return f'<origin xyz="{values}"'

    out = re.sub(r'<origin xyz="([^"]*)"', origin, text)
    if prefix:
        out = re.sub(r'(name|link)="([^"]+)"', lambda m: f'{m.group(1)}="{prefix}{m.group(2)}"', out)
        out = out.replace(f'<robot name="{prefix}', '<robot name="')
    if placed:
        ground = f"{prefix}ground"
        out = out.replace(f'<link name="{ground}">', f'<link name="frame"/><joint name="place" type="fixed"><parent '
                          f'link="frame"/><child link="{ground}"/><origin xyz="0.3 -0.2 0.5" rpy="0.4 0.2 -0.7"/>'
                          f'</joint><link name="{ground}">', 1)
    return out


@pytest.mark.parametrize("variant", [dict(scale=1000.0), dict(prefix="x_"), dict(placed=True)],
                         ids=["millimetres", "names", "world frame"])
def test_millimetres_names_and_the_world_frame_change_no_misfit(variant: dict, tmp_path: Path) -> None:
    file = tmp_path / "variant.urdf"
    file.write_text(_rewritten(FOUR_BAR.read_text(), **variant))
    scale = variant.get("scale", 1.0)
    base = assemble(load(str(FOUR_BAR)), (2e-4, 1e-5), samples=200, seed=7)
    other = assemble(load(str(file)), (2e-4, 1e-5 * scale), samples=200, seed=7)
    assert other.misfit.length_m.rms / scale == pytest.approx(base.misfit.length_m.rms, rel=1e-7)
    assert other.misfit.angle_rad.p95 == pytest.approx(base.misfit.angle_rad.p95, rel=1e-7)
    assert other.first_order.length_m.rms / scale == pytest.approx(base.first_order.length_m.rms, rel=1e-9)
    assert np.allclose(np.asarray(other.lengths) / scale, base.lengths, rtol=1e-7, atol=1e-18)


def test_the_same_seed_gives_the_same_numbers_and_another_seed_others() -> None:
    model = load("five_bar")
    one = assemble(model, 1e-4, samples=50, seed=11)
    again = assemble(model, 1e-4, samples=50, seed=11)
    other = assemble(model, 1e-4, samples=50, seed=12)
    assert np.array_equal(one.lengths, again.lengths) and np.array_equal(one.angles, again.angles)
    assert one.misfit == again.misfit and one.per_redundancy == again.per_redundancy
    assert not np.array_equal(one.lengths, other.lengths)


def test_a_chunked_stack_gives_the_stack_s_numbers_bit_for_bit() -> None:
    model = load("gough_stewart_6ups")
    chain = Chain(model, np.asarray(model.q_ref))
    split = nominal(chain)
    scale = draws.sigmas(AssemblyTolerance(1e-3), chain.length, [f.joint for f in chain.features])
    errors = draws.draw(0, 0, 40, scale)
    whole = assemble_stack(chain, split, errors)
    parts = [assemble_stack(chain, split, errors[a:b]) for a, b in ((0, 7), (7, 8), (8, 40))]
    assert np.array_equal(whole.residual, np.concatenate([p.residual for p in parts]))
    assert np.array_equal(whole.reached, np.concatenate([p.reached for p in parts]))


def test_more_samples_than_a_block_keep_the_first_block_s_builds() -> None:
    model = load("four_bar")
    few = assemble(model, (0.0, 1e-5), samples=10, seed=9)
    many = assemble(model, (0.0, 1e-5), samples=draws.BLOCK + 5, seed=9)
    assert np.array_equal(few.lengths, np.asarray(many.lengths)[:10])


def test_on_dask_the_numbers_are_the_serial_ones_bit_for_bit() -> None:
    pytest.importorskip("distributed")
    model = load("four_bar")
    serial = assemble(model, (1e-4, 1e-5), samples=draws.BLOCK + 100, seed=1)
    parallel = assemble(model, (1e-4, 1e-5), samples=draws.BLOCK + 100, seed=1, workers=1)
    assert np.array_equal(serial.lengths, parallel.lengths) and np.array_equal(serial.angles, parallel.angles)
    assert serial.misfit == parallel.misfit


def test_clearance_counts_the_builds_that_fit_in_it(four_bar) -> None:
    model = load("four_bar")
    loose = assemble(model, (0.0, 1e-5), samples=500, seed=3, clearance=(1.0, 1.0))
    tight = assemble(model, (0.0, 1e-5), samples=500, seed=3, clearance=(1e-9, 1.0))
    median = assemble(model, (0.0, 1e-5), samples=500, seed=3, clearance=(loose.misfit.length_m.p50, 1.0))
    assert loose.assembled_fraction == 1.0 and tight.assembled_fraction == 0.0
    assert median.assembled_fraction == pytest.approx(0.5, abs=0.01)
    assert median.clearance == (loose.misfit.length_m.p50, 1.0)


def test_a_comparison_with_other_joints_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ConfigurationError, match="--with"):
        assemble(load("four_bar"), 1e-4, samples=5, compare=load("five_bar"))


@pytest.mark.parametrize("tolerance", [-1e-4, math.nan, math.inf, (1e-4, -1.0)])
def test_a_negative_or_non_finite_tolerance_is_refused(tolerance) -> None:
    with pytest.raises(ValueError, match="finite number"):
        assemble(load("four_bar"), tolerance, samples=5)


def test_per_joint_tolerances_from_the_sidecar(tmp_path: Path) -> None:
    sidecar = tmp_path / "tolerances.toml"
    sidecar.write_text("[tolerance]\nangle = 0.0\nlength = 1e-5\n[tolerance.joints.A]\nlength = 0.0\n")
    tolerance = draws.read_tolerances(sidecar, None)
    assert tolerance is not None and tolerance.resolved(1.0, "A") == (0.0, 0.0)
    result = assemble(load("four_bar"), tolerance, samples=10, seed=1)
    assert result.first_order.length_m.rms == pytest.approx(math.sqrt(6.0) * 1e-5, rel=1e-9)  # A's two are exact
    shares = {(s.joint, s.kind): s.share for s in result.sensitivity if s.feature in ("parent", "predecessor")}
    assert shares[("A", "length")] == 0.0 and shares[("O", "length")] == pytest.approx(1 / 6)


def test_the_progress_callback_counts_every_build_once() -> None:
    seen: list[tuple[int, int]] = []
    total = 2 * draws.BLOCK + 3
    assemble(load("four_bar"), 1e-4, samples=total, on_step=lambda done, of: seen.append((done, of)))
    assert seen == [(draws.BLOCK, total), (2 * draws.BLOCK, total), (total, total)]
