"""The benchmark's mechanisms: four-bar chains, the 6-SPS and the Delta with 4S parallelograms."""

from __future__ import annotations

import importlib.util
import subprocess
from dataclasses import replace
from pathlib import Path

import urdf_ext
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

ROOT = Path(__file__).resolve().parent.parent
Z = (0.0, 0.0, 1.0)

__all__ = ["chords", "delta_4s", "expected", "four_bar_chain", "load_spec", "six_sps"]


def four_bar_chain(n: int) -> MechanismSpec:
    """N four-bars, each mounted on the crank of the previous (the first on the ground)."""
    links, joints = ["ground"], []
    base = "ground"
    for k in range(n):
        x = 5.0 * k
        o, a, b, d = (x, 0.0, 0.0), (x + 0.75, 1.299038105676658, 0.0), (x + 4.381675632008827, 2.9756215673251636,
                                                                          0.0), (x + 4.0, 0.0, 0.0)
        crank, coupler, rocker = f"crank{k}", f"coupler{k}", f"rocker{k}"
        links += [crank, coupler, rocker]
        joints += [JointSpec(f"O{k}", "revolute", base, crank, o, Z),
                   JointSpec(f"A{k}", "revolute", crank, coupler, a, Z),
                   JointSpec(f"B{k}", "revolute", coupler, rocker, b, Z),
                   JointSpec(f"D{k}", "revolute", rocker, base, d, Z)]
        base = crank
    return MechanismSpec(f"four_bar_chain_{n}", tuple(links), tuple(joints))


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


def chords(n: int) -> tuple[str, ...]:
    return tuple(f"B{k}" for k in range(n))
