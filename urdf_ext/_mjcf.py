"""MJCF reader: MuJoCo compiles the file, Pinocchio's tree is built from what it compiled.

MuJoCo is the reader of record (:mod:`urdf_ext._mjcf_compile`): defaults, ``childclass``,
``<frame>``, ``compiler angle/eulerseq``, includes and sites are resolved exactly as in
every MJCF user's simulator. The tree (:mod:`urdf_ext._mjcf_tree`) takes MuJoCo's body
poses and joint anchors and axes at ``qpos0`` and is checked against MuJoCo's kinematics.

From the compiled model:

- ``<equality><connect>`` becomes a spherical loop and ``<weld>`` a fixed loop, given by
  bodies (MuJoCo's anchors on both bodies at ``qpos0``, a weld's relative pose) or by
  sites (the site frames). The world may be either side.
- ``<equality><joint>`` becomes a coupling: the linear term of its polynomial, which is
  the ratio of joint rates at ``qpos0``.
- An actuator on a joint marks it independent; other transmissions are ignored with a
  warning. Inactive equalities (``active="false"``) are ignored with a warning.
- Bodies with neither geometry nor mass are joint internals (:func:`urdf_ext._mjcf_compile.massless_bodies`):
  hinges and slides chained through them fold into one joint, as URDF's dummy links do
  (three hinges through two such bodies, axes meeting at a point, are a ball).
- ``tendon`` and ``flex`` equalities, a locked joint (no ``joint2``) and flexible bodies
  are refused with one line.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from . import _checks
from ._assemble import Collected, RawCoupling, RawLoop, assemble
from ._lazy import lazy_module
from ._mjcf_compile import Compiled, Origin, compile_mjcf, massless_bodies
from ._mjcf_include import expand_includes
from ._mjcf_tree import MujocoTree, build_tree, quaternion_matrix
from ._model import ClosedLoopModel
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import mujoco
else:
    mujoco = lazy_module("mujoco")

__all__ = ["parse_mjcf"]

_TRANSMITTED_BY_JOINT = ("mjTRN_JOINT", "mjTRN_JOINTINPARENT")


def parse_mjcf(
    root: etree._Element, file: Path, name_hint: str = "", floating: bool = False, extra: Collected | None = None,
    *, roots: Sequence[str | Path] | None = None,
) -> ClosedLoopModel:
    """Read an MJCF document into a :class:`ClosedLoopModel`, through MuJoCo's compiler.

    Args:
        root: The ``<mujoco>`` element.
        file: The file (its directory resolves includes).
        name_hint: Name when the model has none.
        floating: Refused: MJCF floats a body with ``<freejoint/>``.
        extra: Loops, contacts and flags from a sidecar file.
        roots: Folders ``<include>`` may read from (default: the file's folder).

    Raises:
        DescriptionError: MuJoCo cannot compile the model, an element is refused, or the
            built tree disagrees with MuJoCo's kinematics.
    """
    path = str(file)
    if floating:
        raise DescriptionError(path, "<mujoco>", "a floating base was asked for",
                               "MJCF floats a body with <freejoint/>: add one (or floating_base = false)")
    document = copy.deepcopy(root)
    expand_includes(document, file.parent, path, roots if roots is not None else [file.resolve().parent])
    if document.find("worldbody") is None:
        raise DescriptionError(path, "<mujoco>", "has no <worldbody>", "describe the bodies in <worldbody>",
                               root.sourceline)
    _checks.check_mjcf(document, path)
    compiled = compile_mjcf(document, path)
    built = build_tree(compiled.model, path, document.get("model") or name_hint)
    collected = Collected()
    collected.warnings.extend(compiled.warnings)
    m = compiled.model
    free_type = int(mujoco.mjtJoint.mjJNT_FREE)
    free = [built.bodies[int(m.jnt_bodyid[j])] for j in range(m.njnt) if int(m.jnt_type[j]) == free_type]
    if free:
        collected.base_reason = f"MJCF: a free joint on {', '.join(free[:3])}{' …' if len(free) > 3 else ''}"
    _equalities(compiled, built, path, collected)
    _actuators(compiled, built, path, collected)
    collected.merge(extra)
    links = {name: None for name in built.bodies[1:]}
    massless = {built.bodies[b] for b in massless_bodies(m)}
    return assemble(built.tree, path, built.tree.name, links, collected, massless.__contains__, built.q_ref)


def _frame(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rotation, translation
    return out


def _origin_of(compiled: Compiled, k: int, path: str, name: str) -> Origin:
    if len(compiled.equalities) == compiled.model.neq:
        return compiled.equalities[k]
    return Origin(path, f'<equality name="{name}">' if name else f"equality {k}", None)


def _equalities(compiled: Compiled, built: MujocoTree, path: str, collected: Collected) -> None:
    """Loops and couplings from MuJoCo's compiled equalities (anchors at ``qpos0``)."""
    m = compiled.model
    kinds = mujoco.mjtEq
    counters = {"connect": 0, "weld": 0}
    for k in range(m.neq):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_EQUALITY, k) or ""
        where = _origin_of(compiled, k, path, name)
        kind = int(m.eq_type[k])
        one, two, data = int(m.eq_obj1id[k]), int(m.eq_obj2id[k]), np.asarray(m.eq_data[k], dtype=float)
        tags = {int(kinds.mjEQ_CONNECT): "connect", int(kinds.mjEQ_WELD): "weld", int(kinds.mjEQ_JOINT): "joint"}
        tag = tags.get(kind)
        if tag is None:
            what = str(kinds(kind).name).removeprefix("mjEQ_").lower()
            raise DescriptionError(where.source, where.element, f"is a {what} equality, which mechscrew does not "
                                   "analyse yet", "remove it, or describe the constraint with connect, weld or "
                                   "joint equalities", where.line)
        if not m.eq_active0[k]:
            collected.warnings.append(f"{where.source}:{where.line}: ignored inactive {where.element} (active=false)")
            continue
        if tag == "joint":
            if two < 0:
                raise DescriptionError(where.source, where.element, "has no joint2 (a locked joint)",
                                       "couple two joints, or make the locked joint part of its body", where.line)
            first, second = built.joints[one], built.joints[two]
            collected.couplings.append(RawCoupling(name or f"{first}={second}", second, first, float(data[1]), True,
                                                   where.element, where.line))
            continue
        counters[tag] += 1
        by_site = int(m.eq_objtype[k]) == int(mujoco.mjtObj.mjOBJ_SITE)
        if by_site:
            bodies = [int(m.site_bodyid[one]), int(m.site_bodyid[two])]
            frames = [_frame(quaternion_matrix(m.site_quat[s]), m.site_pos[s]) for s in (one, two)]
        elif tag == "connect":
            bodies = [one, two]
            frames = [_frame(np.eye(3), data[0:3]), _frame(np.eye(3), data[3:6])]
        else:  # weld: anchor on body2, and the anchor's pose in body1 (relpose)
            bodies = [one, two]
            frames = [_frame(quaternion_matrix(data[6:10]), data[3:6]), _frame(np.eye(3), data[0:3])]
        if bodies[0] == bodies[1]:
            raise DescriptionError(where.source, where.element, f"joins body {built.bodies[bodies[0]]!r} to itself",
                                   "join two different bodies", where.line)
        collected.loops.append(RawLoop(
            name or f"{tag}_{counters[tag] - 1}", "spherical" if tag == "connect" else "fixed",
            built.bodies[bodies[0]], built.bodies[bodies[1]], frames[0], frames[1], np.array([1.0, 0.0, 0.0]),
            element=where.element, line=where.line, source=where.source,
        ))


def _actuators(compiled: Compiled, built: MujocoTree, path: str, collected: Collected) -> None:
    """Joints driven by an actuator are independent; other transmissions are remarks."""
    m = compiled.model
    by_joint = {int(getattr(mujoco.mjtTrn, t)) for t in _TRANSMITTED_BY_JOINT}
    for a in range(m.nu):
        where = compiled.actuators[a] if len(compiled.actuators) == m.nu else Origin(path, f"actuator {a}", None)
        if int(m.actuator_trntype[a]) in by_joint:
            collected.independent[built.joints[int(m.actuator_trnid[a, 0])]] = True
        else:
            collected.warnings.append(f"{where.source}:{where.line}: actuator {where.element} drives no joint "
                                      "directly; ignored")
