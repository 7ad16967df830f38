"""The benchmark's mechanisms: four-bar chains, the 6-SPS and the Delta with 4S parallelograms."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import urdf_ext
from urdf_ext.writer import MechanismSpec, to_urdfplus

ROOT = Path(__file__).resolve().parent.parent
Z = (0.0, 0.0, 1.0)

__all__ = ["chords", "delta_4s", "expected", "four_bar_chain", "load_spec", "six_sps"]

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
from _generate import four_bar_chain  # noqa: E402  (the one generator of the chain)
from _generate import four_bar_chain_chords as chords  # noqa: E402


def load_spec(spec: MechanismSpec, directory: Path, chords: tuple[str, ...] = ()) -> urdf_ext.ClosedLoopModel:
    path = directory / f"{spec.name}.urdf"
    path.write_text(to_urdfplus(spec, chords=chords))
    return urdf_ext.load(path)


def six_sps(directory: Path) -> tuple[urdf_ext.ClosedLoopModel, str]:
    """The 6-SPS: ``models/`` once merged, else the ``idle-models`` branch, else the 6-UPS with S for U."""
    if (ROOT / "models" / "gough_stewart_6sps.urdf").exists():
        return urdf_ext.load(ROOT / "models" / "gough_stewart_6sps.urdf"), "models/gough_stewart_6sps.urdf"
    try:
        text = subprocess.run(["git", "-C", str(ROOT), "show", "idle-models:models/gough_stewart_6sps.urdf"],
                              capture_output=True, text=True, check=True).stdout
        path = directory / "gough_stewart_6sps.urdf"
        path.write_text(text)
        return urdf_ext.load(path), "idle-models:models/gough_stewart_6sps.urdf"
    except (subprocess.CalledProcessError, OSError):
        pass
    generate = importlib.util.spec_from_file_location("_generate", ROOT / "models" / "_generate.py")
    assert generate is not None and generate.loader is not None
    module = importlib.util.module_from_spec(generate)
    generate.loader.exec_module(module)
    ups = module.gough_stewart()
    joints = tuple(replace(j, name="B" + j.name[1:], kind="spherical", axis2=None) if j.name.startswith("U") else j
                   for j in ups.joints)
    spec = MechanismSpec("gough_stewart_6sps", ups.links, joints, (module.expect(6, 5, 42, 12, 12, 6, 0),))
    return load_spec(spec, directory), "generated here from models/_generate.py gough_stewart() (U → S)"


def delta_4s(directory: Path) -> tuple[urdf_ext.ClosedLoopModel, str]:
    """The Delta with 4S parallelograms (``models/delta.urdf`` is one), from ``idle-models`` when there."""
    if (ROOT / "models" / "delta_4s.urdf").exists():
        return urdf_ext.load(ROOT / "models" / "delta_4s.urdf"), "models/delta_4s.urdf"
    for name in ("delta_4s.urdf", "delta.urdf"):
        try:
            text = subprocess.run(["git", "-C", str(ROOT), "show", f"idle-models:models/{name}"],
                                  capture_output=True, text=True, check=True).stdout
        except (subprocess.CalledProcessError, OSError):
            continue
        path = directory / name
        path.write_text(text)
        return urdf_ext.load(path), f"idle-models:models/{name}"
    return urdf_ext.load(ROOT / "models" / "delta.urdf"), "models/delta.urdf"


def expected(model: urdf_ext.ClosedLoopModel, key: str) -> int | None:
    """A count the file declares at a regular pose (``mechscrew:expect idle=…``), if any."""
    for e in model.expectations:
        if key in e and e.get("singular", "false") == "false":
            return int(e[key])
    return None


