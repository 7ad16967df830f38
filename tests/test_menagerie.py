"""Every XML file of the MuJoCo Menagerie (the shared corpus) against MuJoCo's own counts.

For every file that MuJoCo compiles (its own parser: includes, several ``<worldbody>``
sections merged, mesh stand-ins; see ``tests._mujoco_reference``):

- mechscrew reads it, except the documented refusals: ``<attach>`` (with its
  ``<asset><model>``) and plugins, each with its one-line message;
- F_N and C_N at ``qpos0`` equal the rank of MuJoCo's equality rows of ``efc_J``;
- a tree (no loop) has no idle freedom and its mobility is F_N;
- Cassie keeps the 2 idle spins of its achilles rods.

The files MuJoCo cannot compile alone are include fragments (actuators or keyframes of a
model that includes them); mechscrew refuses them too, with one line.

One exception is documented here, not hidden: Toddlerbot's neck sites are written to
8 decimals and close only to 36 nm at ``qpos0``. mechscrew takes each second site onto
the first, with a warning; MuJoCo's rows at the unassembled ``qpos0`` count three
singular values of about 1e-8 that exist only because of that gap. The reference is
MuJoCo's, at the same model with the sites moved onto each other (by at most the gap
the warning states).

Each file is read once (module cache): mechscrew's load and analysis, MuJoCo's compile.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import mechscrew
import urdf_ext
from mechscrew.cli.main import main
from mechscrew.davies.result import Counts
from urdf_ext import _xml
from urdf_ext._mjcf_include import expand_includes
from urdf_ext.exceptions import UrdfExtError

from ._mujoco_reference import assembled, equality_rows, mujoco_counts, stand_in_model
from .conftest import SHARED

MENAGERIE = SHARED / "data" / "menagerie"
FILES = sorted(MENAGERIE.rglob("*.xml")) if MENAGERIE.is_dir() else []


def _id(path: Path) -> str:
    return str(path.relative_to(MENAGERIE))


#: Elements mechscrew refuses by design (README, "MJCF"), and the words of its one line.
DOCUMENTED = {"attach": "from another file", "extension": "loads MuJoCo plugin", "plugin": "loads MuJoCo plugin"}

_ROUNDING = re.compile(r"loop '([^']+)' \(.*\) closes only to (\S+) m .* \(up to (\S+) m\)")


@dataclass(frozen=True)
class Read:
    """What mechscrew and MuJoCo make of one file.

    Attributes:
        refusal: mechscrew's error when it refuses the file, else empty.
        counts: mechscrew's counts at ``qpos0`` (``None`` when refused).
        loops: Loop joints mechscrew read.
        couplings: Couplings mechscrew read.
        warnings: mechscrew's warnings.
        compiled: MuJoCo's stand-in model (``None`` when MuJoCo cannot compile the file).
        mujoco_error: MuJoCo's error when it cannot.
        documented: The documented refusal the file's elements call for (a key of
            :data:`DOCUMENTED`), else empty.
        sections: ``<worldbody>`` sections of the file, its includes expanded.
        bodies: mechscrew's bodies (Pinocchio ``BODY`` frames), in order.
    """

    refusal: str
    counts: Counts | None
    loops: int
    couplings: int
    warnings: tuple[str, ...]
    compiled: mujoco.MjModel | None
    mujoco_error: str
    documented: str
    sections: int
    bodies: tuple[str, ...] = ()


def _elements(path: Path) -> tuple[str, int]:
    """The documented refusal the file's elements call for (or ``""``), and its ``<worldbody>`` sections."""
    document = _xml.parse_file(path)
    expand_includes(document, path.parent, str(path), [MENAGERIE])
    documented = next((tag for tag in DOCUMENTED if next(document.iter(tag), None) is not None), "")
    return documented, len(document.findall("worldbody"))


@functools.cache
def _read(path: Path) -> Read:
    try:
        compiled, error = stand_in_model(path), ""
    except ValueError as err:
        compiled, error = None, str(err).splitlines()[0]
    documented, sections = _elements(path)
    try:
        model = urdf_ext.load(path)
    except UrdfExtError as err:
        return Read(str(err), None, 0, 0, (), compiled, error, documented, sections)
    counts = mechscrew.analyse(model).local.counts
    bodies = tuple(f.name for f in model.tree.frames if f.type == pin.FrameType.BODY)
    return Read("", counts, len(model.loops), len(model.couplings), tuple(model.warnings), compiled, error,
                documented, sections, bodies)


@functools.cache
def _assembled_counts(path: Path) -> tuple[tuple[int, int], tuple[int, int], float]:
    """MuJoCo's counts at ``qpos0`` as written, with the sites moved onto each other, and the move [m]."""
    compiled = _read(path).compiled
    assert compiled is not None
    moved_model, moved = assembled(compiled)
    return mujoco_counts(compiled), mujoco_counts(moved_model), moved


def _models() -> list[Path]:
    return [p for p in FILES if _read(p).compiled is not None and not _read(p).refusal]


def _one_line_error(capfd: pytest.CaptureFixture[str], path: Path, *needles: str) -> str:
    captured = capfd.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1, captured.err[:2000]
    # The file, or the file it includes where the element is written.
    assert lines[0].startswith(f"mechscrew: error: {path.parent}/"), lines[0]
    assert "Traceback" not in captured.err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


@pytest.mark.slow
def test_corpus_present() -> None:
    if not FILES:
        pytest.skip(f"shared Menagerie corpus not found at {MENAGERIE}")
    models = [p for p in FILES if _read(p).compiled is not None]
    assert len(models) >= 180, len(models)
    assert len(FILES) - len(models) <= 5  # include fragments


@pytest.mark.parametrize("path", FILES, ids=_id)
def test_file_is_read_or_refused_as_documented(path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    read = _read(path)
    if read.compiled is None:
        # An include fragment: MuJoCo cannot compile it alone, and mechscrew says so in one line.
        assert read.refusal, f"mechscrew read a file MuJoCo refuses ({read.mujoco_error})"
        assert main(["check", str(path)]) == 2
        _one_line_error(capfd, path)
    elif read.documented:
        assert main(["check", str(path)]) == 2
        line = _one_line_error(capfd, path, DOCUMENTED[read.documented])
        assert f"<{read.documented}" in line or "<model" in line, line
    else:
        assert not read.refusal, read.refusal


@pytest.mark.parametrize("path", FILES, ids=_id)
def test_counts_match_mujoco(path: Path) -> None:
    read = _read(path)
    if read.counts is None or read.compiled is None:
        pytest.skip("not a model mechscrew reads (see test_file_is_read_or_refused_as_documented)")
    as_written, as_assembled, moved = _assembled_counts(path)
    gaps = [_ROUNDING.search(w) for w in read.warnings]
    stated = [float(g.group(3)) for g in gaps if g]
    counts = (read.counts.net_freedom, read.counts.redundant_constraints)
    if moved <= 1e-12:
        assert not stated, read.warnings
        assert counts == as_written
    else:
        # Closed at the file's rounding: mechscrew said so, and MuJoCo agrees once the sites meet.
        assert stated and moved <= max(stated), (moved, read.warnings)
        assert counts == as_assembled


TODDLERBOT = [p for p in FILES if p.parent.name.startswith("toddlerbot")]


@pytest.mark.parametrize("path", TODDLERBOT, ids=_id)
def test_toddlerbot_neck_closes_at_its_rounding(path: Path) -> None:
    """Toddlerbot: 50 tree freedoms (a free joint and 44 joints), 4 neck connects (the
    two neck rods, each joined to the neck link at two sites on one line) and 9 gear
    couplings: 21 equality rows of rank 12, so F_N 50 − 12 = 38 and C_N 21 − 12 = 9, from
    mechscrew and from MuJoCo with the sites moved onto each other (by at most 36 nm). At
    the file's ``qpos0`` the sites are 36 nm (front rod) and 10 nm (back rod) apart, and
    MuJoCo's rows there have three more singular values above its rank tolerance, each
    below 1e-7 of the largest: the gap's, gone once the sites meet (35/6 as written)."""
    read = _read(path)
    assert read.counts is not None and read.compiled is not None
    assert (read.counts.net_freedom, read.counts.redundant_constraints) == (38, 9)
    gaps = {g.group(1): float(g.group(2)) for g in (_ROUNDING.search(w) for w in read.warnings) if g}
    assert set(gaps) == {"connect_0", "connect_1", "connect_2", "connect_3"}
    assert 3e-8 < max(gaps.values()) < 4e-8 and 0.9e-8 < min(gaps.values()) < 1.1e-8
    as_written, as_assembled, moved = _assembled_counts(path)
    assert as_assembled == (38, 9) and moved < 4e-8
    assert as_written == (35, 6)
    values = np.linalg.svd(equality_rows(read.compiled), compute_uv=False)
    kept = np.sort(values[values > 1e-9 * values.max()])
    assert np.all(kept[:3] < 1e-7 * values.max()) and kept[3] > 1e-4 * values.max()


def test_toddlerbot_site_moved_beyond_its_rounding_is_refused(tmp_path: Path,
                                                           capfd: pytest.CaptureFixture[str]) -> None:
    """The same file with one neck site moved by 1 µm (30 times its rounding) is refused as
    before, with and without the warning's allowance: the loop does not close."""
    if not TODDLERBOT:
        pytest.skip(f"shared Menagerie corpus not found at {MENAGERIE}")
    source = next(p for p in TODDLERBOT if p.name == "toddlerbot_2xc.xml")
    text = source.read_text()
    before = 'name="closing_neck_pitch_front_2" pos="0.00724444 -0.004 0.0169411"'
    assert before in text
    path = tmp_path / source.name
    path.write_text(text.replace(before, before.replace("0.0169411", "0.0169421")))
    assert main(["check", str(path)]) == 2
    _one_line_error(capfd, path, "loop 'connect_0' does not close", "--close")


@pytest.mark.parametrize("path", FILES, ids=_id)
def test_tree_has_no_idle_freedom(path: Path) -> None:
    """An open tree (no loop; mimic couplings allowed: they join no links) has no idle freedom,
    whatever its home pose lines up: iiwa's and Panda's straight arms, TIAGo's, the fruit fly's head."""
    read = _read(path)
    if read.counts is None or read.loops:
        pytest.skip("not a tree")
    assert read.counts.idle == 0
    assert read.counts.mobility == read.counts.net_freedom


@pytest.mark.parametrize("path", [p for p in FILES if p.parent.name == "agility_cassie"], ids=_id)
def test_cassie_keeps_its_two_idle_rods(path: Path) -> None:
    """Cassie's two achilles rods, each between two balls (a connect at each end), spin idly."""
    read = _read(path)
    assert read.counts is not None and read.loops == 4
    assert read.counts.idle == 2
    assert read.counts.mobility == read.counts.net_freedom - 2


def test_worldbody_sections_are_merged_as_mujoco_merges_them() -> None:
    """A Menagerie ``scene.xml`` includes the robot (its ``<worldbody>``) and adds a floor,
    lights and often free objects in its own: mechscrew's bodies are MuJoCo's, in MuJoCo's
    order (the file's, section after section; an unnamed body is ``body{id}``)."""
    merged = [p for p in _models() if _read(p).sections > 1]
    if not merged:
        pytest.skip(f"shared Menagerie corpus not found at {MENAGERIE}")
    assert len(merged) >= 80
    for path in merged:
        compiled = _read(path).compiled
        assert compiled is not None
        bodies = tuple(mujoco.mj_id2name(compiled, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}"  # mechscrew's name
                       for b in range(1, compiled.nbody))
        assert _read(path).bodies == bodies, path
