"""Mechanisms built for the tests (not part of the reference table)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import urdf_ext
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
import _generate  # noqa: E402  (the reference mechanisms' generator)

Z = (0.0, 0.0, 1.0)


def _tuple(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def four_bar(path: Path, crank: float, coupler: float, rocker: float, ground: float, theta: float,
             name: str = "four_bar") -> urdf_ext.ClosedLoopModel:
    """Planar four-bar O-A-B-D (pins along z) assembled at crank angle ``theta`` [rad], open branch."""
    o, d = np.zeros(3), np.array([ground, 0.0, 0.0])
    a = np.array([crank * math.cos(theta), crank * math.sin(theta), 0.0])
    ad = d - a
    dist = float(np.linalg.norm(ad))
    x = (coupler ** 2 - rocker ** 2 + dist ** 2) / (2 * dist)
    h = math.sqrt(coupler ** 2 - x ** 2)
    e = ad / dist
    b = a + x * e + h * np.array([-e[1], e[0], 0.0])
    spec = MechanismSpec(name, ("ground", "crank", "coupler", "rocker"), (
        JointSpec("O", "revolute", "ground", "crank", _tuple(o), Z),
        JointSpec("A", "revolute", "crank", "coupler", _tuple(a), Z),
        JointSpec("B", "revolute", "coupler", "rocker", _tuple(b), Z),
        JointSpec("D", "revolute", "rocker", "ground", _tuple(d), Z),
    ))
    path.write_text(to_urdfplus(spec, chords=("B",)))
    return urdf_ext.load(path)


def fichter_platform(path: Path) -> urdf_ext.ClosedLoopModel:
    """6-UPS with the reference geometry, the platform centred at height 1.2 on a vertical
    slide ``lift`` and a vertical revolute ``turn``: Fichter's singular orientations are at
    ±90°, where the six legs cannot resist a screw about the vertical axis."""
    height = np.array([0.0, 0.0, 1.2])
    legs = _generate.gough_stewart(np.eye(3), height)
    links = ("ground", "carriage", *legs.links[1:])
    joints = (JointSpec("lift", "prismatic", "ground", "carriage", _tuple(height), Z),
              JointSpec("turn", "revolute", "carriage", "platform", _tuple(height), Z), *legs.joints)
    spec = MechanismSpec("fichter_6ups", links, joints)
    path.write_text(to_urdfplus(spec, chords=tuple(f"S{i}" for i in range(6))))
    return urdf_ext.load(path)


def tsai_symmetric(path: Path, height: float = 1.0) -> urdf_ext.ClosedLoopModel:
    """3-UPU (Tsai) with the reference geometry and the platform centred above the base."""
    spec = _generate.tsai(False, centre=(0.0, 0.0, height), name="tsai_symmetric")
    path.write_text(to_urdfplus(spec))
    return urdf_ext.load(path)


def block_on_table(normal: tuple[float, float, float]) -> MechanismSpec:
    """A block on the ground by a planar pair E (normal ``normal``, at (0.2, 0.1, 0) m) and a pin
    R parallel to E's normal, elsewhere (at (1, 0.5, 0.3) m)."""
    return MechanismSpec("block_e_r", ("ground", "block"), (
        JointSpec("E", "planar", "ground", "block", (0.2, 0.1, 0.0), normal),
        JointSpec("R", "revolute", "block", "ground", (1.0, 0.5, 0.3), normal),
    ))


_INERTIAL = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'


def four_bar_with_tip(path: Path) -> urdf_ext.ClosedLoopModel:
    """models/four_bar.urdf with a link ``tip`` hung from its rocker by a revolute ``T``: turning T
    alone keeps the loop closed (the tip is outside it)."""
    text = (Path(__file__).resolve().parents[1] / "models" / "four_bar.urdf").read_text()
    tip = (f'<link name="tip">{_INERTIAL}</link><joint name="T" type="revolute"><parent link="rocker"/>'
           '<child link="tip"/><origin xyz="0 1 0"/><axis xyz="1 0 0"/>'
           '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>')
    path.write_text(text.replace("</robot>", tip + "</robot>"))
    return urdf_ext.load(path)


def mimic_pair(path: Path, multiplier: float | None = 2.0) -> urdf_ext.ClosedLoopModel:
    """A 2R tree ``j1``, ``j2`` (pins along z, 1 m apart); ``j2`` mimics ``j1`` ``multiplier`` times
    over (a coupling, no loop), or is free with ``None``."""
    links = "".join(f'<link name="{n}">{_INERTIAL}</link>' for n in ("base", "a", "b"))
    mimic = "" if multiplier is None else f'<mimic joint="j1" multiplier="{multiplier}"/>'
    joints = "".join(
        f'<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/><origin xyz="{x} 0 0"/>'
        f'<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>{m}</joint>'
        for n, p, c, x, m in (("j1", "base", "a", 0, ""), ("j2", "a", "b", 1, mimic)))
    path.write_text(f'<robot name="mimic">{links}{joints}</robot>')
    return urdf_ext.load(path)


def braced_sps() -> MechanismSpec:
    """An S–P–S leg (cylinder, piston) from a ball on the ground to a ball on a top that slides
    along the leg's axis (z), braced by a third ball on the cylinder, centred on the axis, to a
    brace on another slide along z."""
    return MechanismSpec("braced_sps", ("ground", "cylinder", "piston", "top", "brace"), (
        JointSpec("S1", "spherical", "ground", "cylinder", (0.0, 0.0, 0.0)),
        JointSpec("P", "prismatic", "cylinder", "piston", (0.0, 0.0, 0.5), Z),
        JointSpec("S2", "spherical", "piston", "top", (0.0, 0.0, 1.0)),
        JointSpec("top_slide", "prismatic", "ground", "top", (0.0, 0.0, 1.2), Z),
        JointSpec("S3", "spherical", "cylinder", "brace", (0.0, 0.0, 0.3)),
        JointSpec("brace_slide", "prismatic", "ground", "brace", (0.0, 0.0, 0.3), Z),
    ))
