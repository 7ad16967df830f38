"""Drake's URDF conventions, made explicit for Pinocchio's URDF builder.

- **The implicit world.** ``<parent link="world">`` names Drake's world body, which the
  file need not declare as a ``<link>``. When it is not declared, a ``<link name="world">``
  is added: it becomes the root of the tree, Pinocchio's universe (the ground).
- **Free bodies.** A link without a parent joint is free in Drake (it gets a floating
  joint to the world). When a file in Drake's dialect (one that declares or uses the
  ``drake`` namespace) has several such links, or attaches some links to the implicit
  world, each parentless link gets a ``floating`` joint to the world. A plain URDF is one
  tree (urdfdom refuses several root links): there, the parentless links beside the tree
  float only when the caller asks for a floating base, and are refused otherwise. A file
  with one root and no mention of the world is left as it is (fixed unless the caller
  floats it).
- **Force elements** (``<drake:linear_bushing_rpy>``) apply forces, not constraints: they
  are ignored, with one warning naming them.
- **``<frame>``** (Drake's named frames, used by bushings) is ignored in the same warning.
- **``<drake:joint>``** is a joint of the tree that this reader does not build: refused.
"""

from __future__ import annotations

from collections import Counter

from lxml import etree

from . import _xml
from ._dialects import DRAKE_NS
from .exceptions import DescriptionError

__all__ = ["DRAKE_FORCE_ELEMENTS", "DRAKE_WORLD", "free_bodies", "ignored_drake_elements", "is_drake"]

#: Name of Drake's world body in URDF and SDFormat.
DRAKE_WORLD = "world"

#: Drake's force elements: forces between two frames, no kinematic constraint.
DRAKE_FORCE_ELEMENTS = frozenset({"linear_bushing_rpy"})

#: Drake elements of ``<robot>`` that carry neither kinematics nor a constraint.
_DRAKE_OTHER = frozenset({"collision_filter_group"})


def _plain(element: etree._Element, tag: str) -> bool:
    return isinstance(element.tag, str) and _xml.namespace(element) is None and _xml.local_name(element) == tag


def _end(joint: etree._Element, tag: str) -> str | None:
    for sub in joint:
        if _plain(sub, tag):
            return sub.get("link")
    return None


def _names_world(element: etree._Element) -> bool:
    """Whether a ``<drake:ball_constraint>`` names the world as one of its bodies."""
    for sub in element:
        if _xml.local_name(sub) in ("ball_constraint_body_A", "ball_constraint_body_B"):
            name = sub.get("name") if sub.get("name") is not None else (sub.text or "").strip()
            if name == DRAKE_WORLD:
                return True
    return False


def _unique(base: str, taken: set[str]) -> str:
    name, count = base, 1
    while name in taken:
        count += 1
        name = f"{base}_{count}"
    taken.add(name)
    return name


def is_drake(root: etree._Element) -> bool:
    """Whether a ``<robot>`` is written in Drake's dialect: it declares Drake's namespace, or an
    element or attribute uses it."""
    if DRAKE_NS in root.nsmap.values():
        return True
    for element in root.iter():
        if not isinstance(element.tag, str):
            continue
        if _xml.namespace(element) == DRAKE_NS or any(str(key).startswith(f"{{{DRAKE_NS}}}") for key in element.attrib):
            return True
    return False


def _first_four(items: list[str]) -> str:
    return ", ".join(items[:4]) + (f" and {len(items) - 4} more" if len(items) > 4 else "")


def free_bodies(root: etree._Element, path: str, warnings: list[str], *, floating: bool,
                drake: bool) -> bool:
    """Add Drake's implicit world and a floating joint for every free body, in place.

    Args:
        root: The ``<robot>`` element (modified: a ``<link name="world">`` and
            ``floating`` joints may be added).
        path: File name for messages.
        warnings: The model's remarks (one names the bodies made free).
        floating: The caller asks for a floating base: in a plain URDF (not Drake's
            dialect), the only way the links without a parent joint beside the tree float.
        drake: The file is in Drake's dialect (:func:`is_drake`, asked before Drake's
            elements are removed).

    Returns:
        Whether the tree now hangs from a world link added or completed here: the caller
        must then not give the root a free-flyer of its own.

    Raises:
        DescriptionError: A plain URDF with several root links (links without a parent
            joint, the world among them) and no floating base asked for.
    """
    links = [str(e.get("name")) for e in root if _plain(e, "link") and e.get("name")]
    known = set(links)
    joints = [e for e in root if _plain(e, "joint")]
    children = {_end(e, "child") for e in joints}
    parents = {_end(e, "parent") for e in joints}
    mentions_world = DRAKE_WORLD in parents or any(
        _xml.namespace(e) == DRAKE_NS and _xml.local_name(e) == "ball_constraint" and _names_world(e) for e in root
        if isinstance(e.tag, str))
    implicit = DRAKE_WORLD not in known and mentions_world
    roots = [name for name in links if name not in children]
    if not implicit and len(roots) <= 1:
        return False  # one tree: as it is (a cycle or no link is refused later)
    if implicit or DRAKE_WORLD not in known:
        ground = DRAKE_WORLD
        world = etree.Element("link", name=DRAKE_WORLD)
        root.insert(0, world)
        known.add(ground)
    elif DRAKE_WORLD in roots:
        ground = DRAKE_WORLD
    else:  # a link named world that has a parent joint: the ground gets a name of its own
        ground = _unique("mechscrew_ground", known)
        root.insert(0, etree.Element("link", name=ground))
    free = [name for name in roots if name != ground]
    if free and not drake and not floating:
        named = ([f"{DRAKE_WORLD!r} (named by a <parent>, not declared)"] if implicit else []) + \
            [repr(n) for n in roots]
        raise DescriptionError(
            path, "<robot>", f"has {len(named)} root links (links without a parent joint: {_first_four(named)}): "
            "a URDF is one tree, and urdfdom refuses this file",
            "connect each to the tree with a <joint>, or pass --floating to float every root link (as Drake does "
            "in a file that declares xmlns:drake)", root.sourceline,
        )
    taken = {str(e.get("name")) for e in joints if e.get("name")}
    for name in free:
        joint = etree.SubElement(root, "joint", name=_unique(f"{name}_floating", taken), type="floating")
        etree.SubElement(joint, "parent", link=ground)
        etree.SubElement(joint, "child", link=name)
    if free:
        several, shown = len(free) > 1, _first_four([repr(n) for n in free])
        warnings.append(f"{path}: {len(free)} link{'s' if several else ''} without a parent joint ({shown}): "
                        f"{'each' if several else 'it'} is free, with a floating joint to the world, "
                        + ("as Drake reads it" if drake else "as the floating base asked for"))
    if floating and (drake or not free):
        warnings.append(f"{path}: a floating base has no effect here: the tree hangs from Drake's world, "
                        "links jointed to it stay there and links without a parent joint float already")
    return True


def ignored_drake_elements(root: etree._Element, path: str, warnings: list[str]) -> None:
    """Remove Drake's force elements and other constraint-free extensions, with one warning.

    Raises:
        DescriptionError: A ``<drake:joint>`` (a tree joint this reader does not build).
    """
    ignored: Counter[str] = Counter()
    for element in list(root):
        if _plain(element, "frame"):
            ignored["frame"] += 1
            root.remove(element)
            continue
        if not isinstance(element.tag, str) or _xml.namespace(element) != DRAKE_NS:
            continue
        tag = _xml.local_name(element)
        if tag == "joint":
            raise DescriptionError(
                path, f"<drake:joint name=\"{_xml.clip(str(element.get('name')))}\">",
                "Drake's joint extension is not read (its joint would be missing from the tree)",
                "write it as a URDF <joint>, or as a <loop> of that type with the child floating",
                element.sourceline,
            )
        if tag in DRAKE_FORCE_ELEMENTS or tag in _DRAKE_OTHER:
            ignored[f"drake:{tag}"] += 1
            root.remove(element)
    if ignored:
        shown = ", ".join(f"<{tag}> ×{count}" for tag, count in sorted(ignored.items()))
        warnings.append(f"{path}: ignored Drake elements that apply forces or filter collisions, or name frames, not "
                        f"constraints "
                        f"({shown})")
