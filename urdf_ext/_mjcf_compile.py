"""Compile an MJCF document with MuJoCo itself, the format's reader of record.

MuJoCo resolves what a hand-written MJCF reader gets wrong: ``<default>`` classes and
``childclass``, ``<frame>``, ``compiler angle/eulerseq``, ``<replicate>``, sites and the
anchors of equalities at ``qpos0``. mechscrew compiles a *copy* of the document, made
safe and asset-free first:

- mesh, texture, height-field and skin assets are removed and the geoms that used them
  become small transparent spheres, so a description without its meshes still loads
  (kinematics needs no geometry);
- massless bodies are let through (``boundmass``/``boundinertia``): kinematics needs no
  inertia;
- nothing may make MuJoCo read a file (every ``file`` attribute is gone once the
  includes are expanded and the assets removed), load a plugin, or allocate what the
  file asks for: ``<size>`` (``memory``, ``nuser_*``, ``nconmax``…) is dropped, every
  ``user`` attribute is removed (MuJoCo sizes ``nuser_*`` by the longest one, for every
  element of the kind), and the sizes left that MuJoCo takes from the file (see
  :data:`SIZE_ATTRIBUTES`) are bounded; ``<replicate>`` and ``<composite>`` counts are
  bounded;
- flexible bodies (``flex``, ``flexcomp``) and models attached from other files are
  refused with one line.

MuJoCo's own compile errors (an unknown attribute, a bad reference) become one
:class:`DescriptionError` naming the file, element and line *of the source*, not of the
copy.
"""

from __future__ import annotations

import copy as _copy
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from lxml import etree

from . import _native, _xml
from ._lazy import lazy_module
from ._mjcf_include import MAX_EXPANDED_ELEMENTS, SOURCE
from .exceptions import DescriptionError

if TYPE_CHECKING:
    import mujoco
else:
    mujoco = lazy_module("mujoco")

__all__ = ["BOUND_MASS", "MAX_MJCF_BODIES", "SIZE_ATTRIBUTES", "Compiled", "Origin", "compile_mjcf", "massless_bodies",
           "origin"]

#: Assets that read files and play no part in kinematics.
_FILE_ASSETS = ("mesh", "texture", "hfield", "skin")
#: Elements refused: what mechscrew cannot analyse, or what would read other files.
_REFUSED = {
    "flex": ("flexible bodies are not supported", "describe the part with rigid bodies and joints"),
    "flexcomp": ("flexible bodies are not supported", "describe the part with rigid bodies and joints"),
    "attach": ("attaches a model from another file", "write the attached model in this file, or <include> it"),
    "model": ("reads a model from another file", "write the model in this file, or <include> it"),
    "plugin": ("loads a MuJoCo plugin", "remove the plugin: kinematics needs none"),
    "extension": ("loads MuJoCo plugins", "remove the <extension>: kinematics needs none"),
}
#: Sections that only size buffers, rendering or measurement, dropped from the copy (a sensor's
#: ``dim`` would size MjData: 2.4 GB for a 4-line file).
_DROPPED = ("size", "visual", "keyframe", "statistic", "sensor", "custom")
#: Attributes from which MuJoCo sizes its arrays, with the largest value accepted: an
#: actuator's activation dimension (``actdim="1e8"`` asks for gigabytes in MjData).
SIZE_ATTRIBUTES = {"actdim": 64}
#: Most bodies of an MJCF model once its replicates are expanded.
MAX_MJCF_BODIES = 2000
#: Least mass [kg] the compiler gives a body (``boundmass``): what a massless body weighs once compiled.
BOUND_MASS = 1e-6
#: Radius (m) of the sphere that stands in for a geometry asset.
_STAND_IN_RADIUS = "0.001"
_LINE = re.compile(r"line (\d+)")


@dataclass(frozen=True)
class Origin:
    """Where an element of the expanded document was written: file, element, line."""

    source: str
    element: str
    line: int | None


@dataclass(frozen=True)
class Compiled:
    """A compiled MJCF model and where its equalities and actuators were written (in order)."""

    model: mujoco.MjModel
    equalities: tuple[Origin, ...]
    actuators: tuple[Origin, ...]
    warnings: tuple[str, ...]


def origin(element: etree._Element, path: str) -> Origin:
    """Where an element of the include-expanded document came from."""
    return Origin(element.get(SOURCE) or path, _xml.describe(element), element.sourceline)


def _refuse_unsupported(document: etree._Element, path: str) -> None:
    for element in document.iter(*_REFUSED):
        if element.tag == "model" and (element.getparent() is None or element.getparent().tag != "asset"):
            continue
        problem, fix = _REFUSED[str(element.tag)]
        where = origin(element, path)
        raise DescriptionError(where.source, where.element, problem, fix, where.line)


def _count(node: etree._Element, path: str) -> int:
    """The copies a ``<replicate>`` or ``<composite>`` makes of its content (1 for other elements)."""
    if node.tag not in ("replicate", "composite"):
        return 1
    total = 1
    for value in _xml.numbers(node.get("count") or "1", path, node, "count", float(MAX_EXPANDED_ELEMENTS)):
        total *= max(int(value), 1)
    return total


def _bound_counts(document: etree._Element, path: str) -> None:
    """Refuse a model whose ``<replicate>``/``<composite>`` copies, all counted, exceed the bounds.

    Every element counts as many times as the copies its enclosing replicates make; the
    total must stay under :data:`MAX_EXPANDED_ELEMENTS` and the bodies (a composite's
    copies are bodies) under :data:`MAX_MJCF_BODIES` (MuJoCo's compile time grows as their
    square: about 1 s at 2,000, 10 s at 5,000).
    """
    elements = bodies = 0
    biggest: tuple[int, etree._Element | None] = (0, None)
    stack: list[tuple[etree._Element, int]] = [(document, 1)]
    while stack:
        node, factor = stack.pop()
        if not isinstance(node.tag, str):
            continue
        copies = _count(node, path)
        if copies > 1 and factor * copies > biggest[0]:
            biggest = (factor * copies, node)
        factor *= copies
        elements += factor
        if node.tag == "body" or node.tag == "composite":
            bodies += factor
        if elements > MAX_EXPANDED_ELEMENTS or bodies > MAX_MJCF_BODIES:
            culprit = biggest[1] if biggest[1] is not None else node
            where = origin(culprit, path)
            what = (f"more than {MAX_EXPANDED_ELEMENTS:,} elements" if elements > MAX_EXPANDED_ELEMENTS
                    else f"more than {MAX_MJCF_BODIES:,} bodies")
            raise DescriptionError(where.source, where.element, f"expands the model to {what} (its copies "
                                   "counted); MuJoCo's compile time grows as their square",
                                   "lower the count, or split the model", where.line)
        stack.extend((child, factor) for child in node)


def _strip_assets(document: etree._Element) -> None:
    """Remove geometry assets and what refers to them; geoms that used them become spheres."""
    for asset in document.iter("asset"):
        for element in list(asset):
            if element.tag in _FILE_ASSETS:
                asset.remove(element)
    for element in list(document.iter("skin")):
        parent = element.getparent()
        if parent is not None:
            parent.remove(element)
    for element in document.iter("material", "light"):
        element.attrib.pop("texture", None)
    for geom in document.iter("geom"):
        uses_asset = geom.get("mesh") is not None or geom.get("hfield") is not None
        if uses_asset or geom.get("type") in ("mesh", "hfield", "sdf"):
            for key in ("mesh", "hfield", "fitscale", "fromto"):
                geom.attrib.pop(key, None)
            geom.set("type", "sphere")
            geom.set("size", _STAND_IN_RADIUS)
            parent = geom.getparent()
            if parent is None or parent.tag != "default":
                geom.set("rgba", "0 0 0 0")  # a stand-in: drawings leave it out
    for name in _DROPPED:
        for element in list(document.iter(name)):
            parent = element.getparent()
            if parent is not None:
                parent.remove(element)


def _bound_sizes(document: etree._Element, path: str) -> None:
    """Remove ``user`` attributes and refuse a size attribute out of :data:`SIZE_ATTRIBUTES`'s range.

    Kinematics reads no user data, and MuJoCo allocates ``nuser_*`` numbers for every
    element of a kind (bodies, joints, geoms…) after the longest ``user`` attribute.
    """
    for element in document.iter():
        if not isinstance(element.tag, str):
            continue
        element.attrib.pop("user", None)
        for key, largest in SIZE_ATTRIBUTES.items():
            text = element.get(key)
            if text is None:
                continue
            where = origin(element, path)
            values = _xml.numbers(text, where.source, element, key, 1e300)
            if len(values) != 1 or values[0] != int(values[0]) or not -1 <= values[0] <= largest:
                raise DescriptionError(where.source, where.element, f"{key}={_xml.shorten(text)} is out of range "
                                       f"(MuJoCo allocates that many numbers per actuator)",
                                       f"give {key} as an integer from -1 to {largest}", where.line)


def _let_massless_through(document: etree._Element) -> None:
    compilers = document.findall("compiler")
    if not compilers:
        compilers = [etree.Element("compiler")]
        document.insert(0, compilers[0])
    for compiler in compilers:
        for key in ("meshdir", "texturedir", "assetdir"):
            compiler.attrib.pop(key, None)
        compiler.set("boundmass", repr(BOUND_MASS))
        compiler.set("boundinertia", "1e-9")


def massless_bodies(model: mujoco.MjModel) -> frozenset[int]:
    """MuJoCo ids of the bodies with neither geometry nor mass: joint internals, like URDF's dummy links.

    A body without a ``<geom>`` takes its mass from ``<inertial>`` alone, so it is massless
    when the compiler had to raise its mass to :data:`BOUND_MASS` (an ``<inertial>`` of at
    most that mass counts as none). Sites are markers, not geometry. The world (id 0) is
    never one.
    """
    return frozenset(b for b in range(1, model.nbody)
                     if int(model.body_geomnum[b]) == 0 and float(model.body_mass[b]) <= BOUND_MASS)


def _files_left(document: etree._Element, path: str) -> None:
    for element in document.iter():
        if isinstance(element.tag, str) and element.get("file") is not None:
            where = origin(element, path)
            raise DescriptionError(where.source, where.element, "reads a file MuJoCo would open itself",
                                   "remove the file reference: mechscrew reads no assets", where.line)


def compile_mjcf(document: etree._Element, path: str) -> Compiled:
    """Compile an (include-expanded) MJCF document with MuJoCo.

    Args:
        document: The ``<mujoco>`` element, includes expanded (it is not modified).
        path: The file, for messages.

    Raises:
        DescriptionError: An element is refused, or MuJoCo's compiler rejects the model
            (its message, with the source file, element and line).
    """
    _refuse_unsupported(document, path)
    _bound_counts(document, path)
    copy = _copy.deepcopy(document)
    for comment in list(copy.iter(etree.Comment, etree.ProcessingInstruction)):
        parent = comment.getparent()
        if parent is not None:
            parent.remove(comment)
    _strip_assets(copy)
    _bound_sizes(copy, path)
    _let_massless_through(copy)
    _files_left(copy, path)
    originals = [e for e in copy.iter() if isinstance(e.tag, str)]
    origins = [origin(e, path) for e in originals]
    equalities = tuple(origin(child, path) for section in copy.iter("equality") for child in section
                       if isinstance(child.tag, str))
    actuators = tuple(origin(child, path) for section in copy.iter("actuator") for child in section
                      if isinstance(child.tag, str))
    for element in originals:
        element.attrib.pop(SOURCE, None)
    text = etree.tostring(copy, encoding="unicode")
    compiled_lines = [e.sourceline for e in etree.fromstring(text).iter() if isinstance(e.tag, str)]
    by_line = dict(zip(compiled_lines, origins, strict=True))
    warnings: list[str] = []
    try:
        with _native.quiet_stderr(path, warnings):
            model = mujoco.MjModel.from_xml_string(text)
    except ValueError as err:
        message = " ".join(str(err).split("\n")[0].split())
        message = re.sub(r"^((XML )?Error:\s*)+", "", message)  # "XML Error: Error: repeated name ..."
        match = _LINE.search(str(err))
        where = by_line.get(int(match.group(1)) if match else -1, Origin(path, "<mujoco>", None))
        raise DescriptionError(where.source, where.element, f"MuJoCo cannot compile the model: {message}",
                               "fix the element as MuJoCo's message says", where.line) from err
    return Compiled(model, equalities, actuators, tuple(warnings))
