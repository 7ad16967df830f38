"""MJCF reader through Pinocchio 4's ``buildModelAndConstraintsFromMJCF``.

``<equality><connect>`` becomes a spherical loop, ``<weld>`` a fixed loop, ``<joint>``
a coupling (the linear term of its polynomial), ``<actuator>`` elements the actuated set.
As in MuJoCo, the anchor on body2 (and a weld's relative pose, unless ``relpose`` gives
one) is taken from the reference configuration ``qpos0``; the joints that Pinocchio's
constraint models attach are checked against the file's.

Pinocchio 4.1's MJCF parser keeps only the first body under ``<worldbody>`` and drops
the others without a word (then fails on equalities that name them). This reader wraps
every top-level body in one massless root body before parsing, points equalities to the
world at that root, and checks afterwards that every MJCF body and every joint freedom
reached the model.
"""

from __future__ import annotations

import copy
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from . import _checks, _guard, _native, _xml
from ._assemble import Collected, RawCoupling, RawLoop, assemble
from ._lazy import lazy_module
from ._model import ClosedLoopModel
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import pinocchio as pin
else:
    pin = lazy_module("pinocchio")

__all__ = ["ROOT_BODY", "parse_mjcf"]

#: Name of the massless body that holds every top-level MJCF body (fixed to the world).
ROOT_BODY = "mechscrew_root"
_DOFS = {"hinge": 1, "slide": 1, "ball": 3, "free": 6}
_ACTUATOR_TAGS = {"motor", "position", "velocity", "general", "intvelocity", "damper", "cylinder", "muscle"}
_MAX_INCLUDE_DEPTH = 8
#: Most joint freedoms read from MJCF: Pinocchio 4.1's MJCF reader makes a full ``Data``
#: (four nv × nv × nv tensors, copied once: 32·nv³ bytes) whatever the tree.
MAX_MJCF_FREEDOMS = 256


#: Most ``<include>`` elements expanded in one model.
MAX_INCLUDES = 1000
#: Most elements of the model once its includes are expanded.
MAX_EXPANDED_ELEMENTS = 200_000


class _Budget:
    """Counts of one expansion: includes, elements, bytes read."""

    def __init__(self) -> None:
        self.includes = 0
        self.elements = 0
        self.bytes = 0


def _expand_includes(
    root: etree._Element, directory: Path, path: str, roots: Sequence[str | Path], budget: _Budget | None = None,
    depth: int = 0,
) -> None:
    """Replace every ``<include file>`` by the included file's children, in place.

    Included files must resolve (symbolic links followed) under ``roots``, be regular
    files and declare no DTD; the number of includes, the expanded element count and
    the bytes read are bounded.
    """
    budget = budget or _Budget()
    if depth == 0:
        budget.elements = sum(1 for _ in root.iter())
    for include in list(root.iter("include")):
        name = include.get("file")
        if not name:
            raise DescriptionError(path, "<include>", "has no file", 'write <include file="..."/>', include.sourceline)
        where = f'<include file="{name}">'
        if depth >= _MAX_INCLUDE_DEPTH:
            raise DescriptionError(path, where, "includes nest too deeply", "flatten the includes",
                                   include.sourceline)
        budget.includes += 1
        if budget.includes > MAX_INCLUDES:
            raise DescriptionError(path, where, f"is include number {budget.includes}; at most {MAX_INCLUDES} "
                                   "are expanded", "include fewer files", include.sourceline)
        target = directory / name
        try:
            data = _guard.read_confined(target, roots, _xml.MAX_DOCUMENT_BYTES, "included file")
        except _guard.MissingFile as err:
            raise DescriptionError(path, where, f"{target} does not exist ({err.reason})",
                                   "give the included file's path relative to this file", include.sourceline) from err
        except _guard.FileRefused as err:
            raise DescriptionError(path, where, err.reason, err.fix, include.sourceline) from err
        budget.bytes += len(data)
        if budget.bytes > _xml.MAX_DOCUMENT_BYTES:
            raise DescriptionError(path, where, f"brings the included files over {_xml.MAX_DOCUMENT_BYTES} bytes",
                                   "include less", include.sourceline)
        sub = _xml.parse_bytes(data, str(target))
        budget.elements += sum(1 for _ in sub.iter())
        if budget.elements > MAX_EXPANDED_ELEMENTS:
            raise DescriptionError(path, where, f"expands the model to more than {MAX_EXPANDED_ELEMENTS:,} "
                                   "elements", "include less", include.sourceline)
        _expand_includes(sub, target.parent, str(target), roots, budget, depth + 1)
        parent = include.getparent()
        assert parent is not None
        children = list(sub) if _xml.local_name(sub) == "mujoco" else [sub]
        for child in children:
            include.addprevious(child)
        parent.remove(include)


def _absolute_dirs(root: etree._Element, directory: Path) -> None:
    compilers = root.findall("compiler")
    if not compilers:
        compilers = [etree.SubElement(root, "compiler")]
        root.insert(0, compilers[0])
    for compiler in compilers:
        for key in ("meshdir", "texturedir", "assetdir"):
            value = compiler.get(key)
            if value is not None and not Path(value).is_absolute():
                compiler.set(key, str((directory / value).resolve()))
            elif value is None and key == "meshdir":
                compiler.set(key, str(directory.resolve()))


def _dofs(worldbody: etree._Element) -> tuple[int, list[etree._Element]]:
    total, bodies = 0, []
    for body in worldbody.iter("body"):
        bodies.append(body)
        for joint in body:
            if joint.tag == "freejoint":
                total += 6
            elif joint.tag == "joint":
                total += _DOFS.get(joint.get("type", "hinge"), 0)
    return total, bodies


def parse_mjcf(
    root: etree._Element, file: Path, name_hint: str = "", floating: bool = False, extra: Collected | None = None,
    *, roots: Sequence[str | Path] | None = None,
) -> ClosedLoopModel:
    """Read an MJCF document into a :class:`ClosedLoopModel`.

    Args:
        root: The ``<mujoco>`` element.
        file: The file (its directory resolves includes and asset directories).
        name_hint: Name when the model has none.
        floating: Refused: MJCF floats a body with ``<freejoint/>``.
        extra: Loops, contacts and flags from a sidecar file.
        roots: Folders ``<include>`` may read from (default: the file's folder).

    Raises:
        DescriptionError: An equality names an unknown body or joint, Pinocchio cannot
            build the model, or a body or joint did not reach it.
    """
    path = str(file)
    if floating:
        raise DescriptionError(path, "<mujoco>", "a floating base was asked for",
                               "MJCF floats a body with <freejoint/>: add one (or floating_base = false)")
    document = copy.deepcopy(root)
    _expand_includes(document, file.parent, path, roots if roots is not None else [file.resolve().parent])
    worldbody = document.find("worldbody")
    if worldbody is None:
        raise DescriptionError(path, "<mujoco>", "has no <worldbody>", "describe the bodies in <worldbody>",
                               root.sourceline)
    _checks.check_mjcf(document, path)
    n_dofs, bodies = _dofs(worldbody)
    if n_dofs > MAX_MJCF_FREEDOMS:
        raise DescriptionError(
            path, "<worldbody>", f"has {n_dofs} joint freedoms; Pinocchio's MJCF reader allocates memory as their "
            f"cube (0.5 GB at 250), so at most {MAX_MJCF_FREEDOMS} are read",
            "describe the model as URDF, or split it", worldbody.sourceline,
        )
    body_names = [b.get("name") for b in bodies]
    named = {n for n in body_names if n}
    if ROOT_BODY in named:
        raise DescriptionError(path, f'<body name="{ROOT_BODY}">', "uses a name mechscrew reserves",
                               "rename the body")
    joints_xml = {j.get("name") for j in worldbody.iter("joint", "freejoint") if j.get("name")}
    wrapper = etree.Element("body", name=ROOT_BODY)
    for body in [b for b in worldbody if b.tag == "body"]:
        worldbody.remove(body)
        wrapper.append(body)
    worldbody.append(wrapper)

    collected = Collected()
    equality = document.find("equality")
    points: list[etree._Element] = []
    welds: list[etree._Element] = []
    for element in list(equality) if equality is not None else []:
        if not isinstance(element.tag, str):
            continue
        where = _xml.describe(element)
        if element.tag in ("connect", "weld"):
            if element.get("site1") or element.get("site2"):
                raise DescriptionError(path, where, "site-based equalities are not supported",
                                       "write body1/body2 with anchor (connect) or relpose (weld)", element.sourceline)
            for key in ("body1", "body2"):
                body = element.get(key)
                if key == "body2" and (body is None or body == "world"):
                    element.set(key, ROOT_BODY)
                elif body not in named:
                    raise DescriptionError(path, where, f"{key}={body!r} is not a body of this model",
                                           "name a <body> of the <worldbody>", element.sourceline)
            if element.get("body1") == "world":
                raise DescriptionError(path, where, "body1 is the world", "put the moving body in body1",
                                       element.sourceline)
            (points if element.tag == "connect" else welds).append(element)
        elif element.tag == "joint":
            j1, j2 = element.get("joint1"), element.get("joint2")
            for key, joint in (("joint1", j1), ("joint2", j2)):
                if joint is None and key == "joint2":
                    raise DescriptionError(path, where, "has no joint2 (a locked joint)",
                                           "couple two joints, or make the locked joint part of its body",
                                           element.sourceline)
                if joint not in joints_xml:
                    raise DescriptionError(path, where, f"{key}={joint!r} is not a joint of this model",
                                           "name a <joint> of the <worldbody>", element.sourceline)
            coef = _xml.floats(element.get("polycoef"), 5, path, element, "polycoef", (0.0, 1.0, 0.0, 0.0, 0.0))
            name = element.get("name") or f"{j1}={j2}"
            assert j1 is not None and j2 is not None
            collected.couplings.append(RawCoupling(name, j2, j1, float(coef[1]), True, where, element.sourceline))
            equality.remove(element)  # type: ignore[union-attr]
        else:
            collected.warnings.append(f"{path}:{element.sourceline}: ignored <equality><{element.tag}>")
    for actuator in document.iter("actuator"):
        for element in actuator:
            if not isinstance(element.tag, str):
                continue
            joint = element.get("joint")
            if element.tag in _ACTUATOR_TAGS and joint:
                if joint not in joints_xml:
                    raise DescriptionError(path, _xml.describe(element),
                                           f"joint={joint!r} is not a joint of this model",
                                           "name a <joint> of the <worldbody>", element.sourceline)
                collected.independent[joint] = True
            else:
                collected.warnings.append(
                    f"{path}:{element.sourceline}: actuator <{element.tag}> drives no joint directly; ignored")
    _absolute_dirs(document, file.parent)

    with tempfile.TemporaryDirectory(prefix="mechscrew-") as scratch:
        target = Path(scratch) / "model.xml"
        target.write_bytes(etree.tostring(document))
        try:
            with _native.quiet_stderr(path, collected.warnings):
                tree, point_models, frame_models = pin.buildModelAndConstraintsFromMJCF(str(target))
        except (RuntimeError, ValueError, IndexError) as err:
            raise DescriptionError(path, "<mujoco>", f"Pinocchio cannot build the model ({str(err).splitlines()[0]})",
                                   "fix the MJCF file", root.sourceline) from err
    body_frames = [f for f in tree.frames if f.type == pin.FrameType.BODY and f.name != ROOT_BODY]
    lost = sorted(named - {f.name for f in body_frames})
    if lost or len(body_frames) != len(bodies) or tree.nv != n_dofs:
        what = f'<body name="{lost[0]}">' if lost else "<worldbody>"
        raise DescriptionError(
            path, what, f"did not reach the Pinocchio model ({len(body_frames)} of {len(bodies)} bodies, "
            f"{tree.nv} of {n_dofs} joint freedoms)", "report this file; mechscrew will not analyse a partial model",
            root.sourceline,
        )
    if len(point_models) != len(points) or len(frame_models) != len(welds):
        raise DescriptionError(
            path, "<equality>", f"Pinocchio returned {len(point_models)} connect and {len(frame_models)} weld "
            f"constraints for {len(points)} and {len(welds)}", "report this file", root.sourceline,
        )
    _rename_composites(tree, worldbody)
    q_ref = _qpos0(tree)

    def joint_of(body: str) -> int:
        return int(tree.frames[tree.getFrameId(body, pin.FrameType.BODY)].parentJoint)

    ours = sorted((joint_of(str(e.get("body1"))), joint_of(str(e.get("body2")))) for e in points + welds)
    theirs = sorted((int(c.joint1_id), int(c.joint2_id)) for c in [*point_models, *frame_models])
    if ours != theirs:
        raise DescriptionError(path, "<equality>", "Pinocchio attached the equalities to other joints than the file",
                               "report this file", equality.sourceline if equality is not None else None)
    for kind, elements in (("spherical", points), ("fixed", welds)):
        for k, element in enumerate(elements):
            first = np.eye(4)
            second = None
            if kind == "spherical":
                first[:3, 3] = _xml.floats(element.get("anchor"), 3, path, element, "anchor", (0.0, 0.0, 0.0))
            else:
                relpose = _xml.floats(element.get("relpose"), 7, path, element, "relpose",
                                      (0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0))
                if np.linalg.norm(relpose[3:]) > 0:  # MuJoCo: a zero quaternion means "from qpos0"
                    w, x, y, z = relpose[3:] / np.linalg.norm(relpose[3:])
                    body2_in_body1 = np.eye(4)
                    body2_in_body1[:3, :3] = pin.Quaternion(w, x, y, z).toRotationMatrix()
                    body2_in_body1[:3, 3] = relpose[:3]
                    second = np.linalg.inv(body2_in_body1)
            name = element.get("name") or f"{element.tag}_{k}"
            collected.loops.append(RawLoop(
                name, kind, str(element.get("body1")), str(element.get("body2")), first, second,
                np.array([1.0, 0.0, 0.0]), element=_xml.describe(element), line=element.sourceline, source=path,
            ))
    collected.merge(extra)
    links = {str(f.name): None for f in tree.frames if f.type == pin.FrameType.BODY}
    return assemble(tree, path, document.get("model") or name_hint, links, collected, lambda _link: False, q_ref)


def _qpos0(tree: pin.Model) -> np.ndarray:
    """MuJoCo's reference configuration (free joints keep their bodies' poses there)."""
    for item in tree.referenceConfigurations:
        if item.key() == "qpos0":
            return np.array(item.data(), dtype=float)
    return np.asarray(pin.neutral(tree), dtype=float)


def _rename_composites(tree: pin.Model, worldbody: etree._Element) -> None:
    """Name Pinocchio's composite joints (several MJCF joints in one body) after their parts."""
    for j in range(1, tree.njoints):
        if tree.joints[j].shortname() != "JointModelComposite":
            continue
        frame_names = [f.name for f in tree.frames if f.type == pin.FrameType.BODY and int(f.parentJoint) == j]
        for body in worldbody.iter("body"):
            if body.get("name") in frame_names:
                parts = [sub.get("name") or f"{body.get('name')}:joint{k}"
                         for k, sub in enumerate(s for s in body if s.tag in ("joint", "freejoint"))]
                tree.names[j] = "+".join(parts)
                break
