"""MJCF ``<include file>`` expansion, confined and bounded, before MuJoCo sees the model.

MuJoCo would read included files itself, from anywhere. mechscrew expands them first:
every included file must resolve under the allowed folders, declare no DTD, and the
number of includes, the expanded element count and the bytes read are bounded. Each
included element is tagged with the file it came from (:data:`SOURCE`) so that messages
about it name that file and line.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from lxml import etree

from . import _guard, _xml
from .exceptions import DescriptionError

__all__ = ["MAX_EXPANDED_ELEMENTS", "MAX_INCLUDES", "SOURCE", "expand_includes"]

_MAX_INCLUDE_DEPTH = 8
#: Attribute (removed before compiling) naming the file an included element came from.
SOURCE = "mechscrew-source"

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


def expand_includes(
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
            raise DescriptionError(path, where, err.reason, err.fix, include.sourceline, hint=err.hint) from err
        budget.bytes += len(data)
        if budget.bytes > _xml.MAX_DOCUMENT_BYTES:
            raise DescriptionError(path, where, f"brings the included files over {_xml.MAX_DOCUMENT_BYTES} bytes",
                                   "include less", include.sourceline)
        sub = _xml.parse_bytes(data, str(target))
        budget.elements += sum(1 for _ in sub.iter())
        if budget.elements > MAX_EXPANDED_ELEMENTS:
            raise DescriptionError(path, where, f"expands the model to more than {MAX_EXPANDED_ELEMENTS:,} "
                                   "elements", "include less", include.sourceline)
        expand_includes(sub, target.parent, str(target), roots, budget, depth + 1)
        parent = include.getparent()
        assert parent is not None
        children = list(sub) if _xml.local_name(sub) == "mujoco" else [sub]
        for child in children:
            if isinstance(child.tag, str):
                for element in child.iter():
                    if isinstance(element.tag, str) and element.get(SOURCE) is None:
                        element.set(SOURCE, str(target))
            include.addprevious(child)
        parent.remove(include)
