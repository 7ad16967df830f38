"""MJCF site loops that close only to the rounding of the file's numbers (urdf_ext._mjcf_rounding).

The model: a planar four-bar whose rocker end meets the coupler end by a site connect
(the crank 1 m, the coupler 2 m, the rocker 1 m; 3 hinges and 3 rows of which the
out-of-plane one is redundant: F_N 1, C_N 1), and a free tail on the coupler (1 more
hinge: F_N 2). The rocker's position is written to 8 decimals, as a program writes it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main
from urdf_ext import _xml
from urdf_ext._mjcf_rounding import site_loop_rounding

FOUR_BAR = """<mujoco model="rounded">
  <compiler angle="radian"/>
  <worldbody>
    <body name="crank"><joint name="crank_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
      <body name="coupler" pos="0 1 0" quat="1 0 0 0"><joint name="coupler_pin" type="hinge" axis="0 0 1"/>
        <geom size=".05"/>
        <site name="coupler_end" pos="2 0 0"/>
        <body name="tail" pos="2 0 0"><joint name="tail_pin" type="hinge" axis="0 0 1"/><geom size=".05"/></body>
      </body>
    </body>
    <body name="rocker" pos="{x} 0 0"><joint name="rocker_pin" type="hinge" axis="0 0 1"/><geom size=".05"/>
      <site name="rocker_end" pos="0 1 0"/>
    </body>
  </worldbody>
  <equality><connect name="close" site1="rocker_end" site2="coupler_end"/></equality>
</mujoco>
"""


def _write(tmp_path: Path, x: str) -> Path:
    path = tmp_path / "rounded.xml"
    path.write_text(FOUR_BAR.format(x=x))
    return path


def test_the_bound_is_the_rounding_of_the_numbers_on_the_loop(tmp_path: Path) -> None:
    """Five placements between the two sites (rocker_end, rocker; coupler_end, coupler,
    crank), the finest number ``2.00000002`` at 8 decimals (9 significant digits: a
    program's): δ = 5e-9 m a coordinate. Four of them write a ``pos`` (√3·δ each); the
    coupler's ``quat="1 0 0 0"`` turns by at most 4δ rad, over the 2 m of coupler_end's
    ``pos`` below it."""
    rounding = site_loop_rounding(_xml.parse_file(_write(tmp_path, "2.00000002")), "rocker_end", "coupler_end")
    assert rounding is not None and rounding.machine
    assert (rounding.decimals, rounding.placements) == (8, 5)
    delta = 5e-9
    assert rounding.distance == pytest.approx(4 * math.sqrt(3) * delta + 4 * delta * 2.0)
    assert rounding.angle == pytest.approx(4 * delta)
    assert rounding.size == pytest.approx(1 + 2.00000002 + 2 + 1)


def test_a_loop_within_the_rounding_is_closed_with_a_warning(tmp_path: Path,
                                                            capfd: pytest.CaptureFixture[str]) -> None:
    """The rocker 2e-8 m off (within the 7.5e-8 m the rounding can make): the coupler's
    site is taken onto the rocker's; the counts are the closed four-bar's."""
    path = _write(tmp_path, "2.00000002")
    model = urdf_ext.load(path)
    (warning,) = [w for w in model.warnings if "closes only to" in w]
    assert "loop 'close'" in warning and "2e-08 m" in warning and "8 decimals" in warning
    assert "up to 7.5e-08 m" in warning and "'coupler_end' moved onto site 'rocker_end'" in warning
    (loop,) = model.loops
    assert np.allclose(loop.successor_frame[:3, 3], [2.00000002, 0, 0], atol=1e-12, rtol=0)  # was (2, 0, 0)
    analysis = mechscrew.analyse(model)
    assert analysis.closure_residual < 1e-12
    counts = analysis.local.counts
    assert (counts.net_freedom, counts.redundant_constraints, counts.idle) == (2, 1, 0)
    for extra in ([], ["--close"]):
        assert main(["check", str(path), *extra]) == 0
        err = capfd.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("mechscrew: warning: ") and "closes only to 2e-08 m" in err[0]


def test_a_loop_beyond_the_rounding_is_refused_as_before(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    """The rocker 1e-6 m off, written to 8 decimals: 13 times what the rounding can make."""
    path = _write(tmp_path, "2.00000100")
    assert not [w for w in urdf_ext.load(path).warnings if "closes only to" in w]
    assert main(["check", str(path)]) == 2
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "loop 'close' does not close" in err[0] and "--close" in err[0]


def test_numbers_a_person_wrote_are_exact(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    """``2.01`` is a design value, not a rounded one (3 significant digits): no allowance,
    although half a unit at 2 decimals would cover the 1 cm gap."""
    path = _write(tmp_path, "2.01")
    rounding = site_loop_rounding(_xml.parse_file(path), "rocker_end", "coupler_end")
    assert rounding is not None and not rounding.machine and rounding.distance == 0.0
    assert main(["check", str(path)]) == 2
    assert "loop 'close' does not close" in capfd.readouterr().err


def test_sites_it_cannot_place_get_no_allowance(tmp_path: Path) -> None:
    document = _xml.parse_file(_write(tmp_path, "2.00000002"))
    assert site_loop_rounding(document, "rocker_end", "missing") is None
    site = next(document.iter("site"))
    site.addnext(site.__copy__())  # two sites of one name
    assert site_loop_rounding(document, "coupler_end", "rocker_end") is None


def test_a_weld_also_compares_the_turn_of_its_sites(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    """The same ends welded (the planar loop of 3 hinges welded shut: 6 rows of rank 3, so
    F_N 4 − 3 = 1, the tail, and C_N 3), 2e-8 m apart: closed with the warning. Turned
    besides by 2e-5 rad about z (``quat="1 0 0 0.00001000"``), far beyond the 4e-8 rad
    the rounding of the two quaternions on the loop can make: refused."""
    weld = FOUR_BAR.replace("<connect name=", "<weld name=")
    path = tmp_path / "welded.xml"
    path.write_text(weld.format(x="2.00000002"))
    model = urdf_ext.load(path)
    assert any("loop 'close'" in w and "closes only to 2e-08 m" in w for w in model.warnings)
    counts = mechscrew.analyse(model).local.counts
    assert (counts.net_freedom, counts.redundant_constraints) == (1, 3)
    path.write_text(weld.format(x="2.00000002").replace('name="rocker_end" pos="0 1 0"',
                                                         'name="rocker_end" pos="0 1 0" quat="1 0 0 0.00001000"'))
    assert not [w for w in urdf_ext.load(path).warnings if "closes only to" in w]
    assert main(["check", str(path)]) == 2
    assert "loop 'close' does not close" in capfd.readouterr().err
