"""Where each element of a xacro expansion came from: its source file and line.

The xacro sandbox (:mod:`urdf_ext._xacro_sandbox`) reports, in document order, the file
and line of every element of the expanded document: the element as written in the main
file or in an included file (an element of a macro body comes from the macro's file).
:class:`SourceLines` gives each element of the parsed expansion a line number of its own
(its position in document order), so that whatever the readers raise or remark about an
element, through ``element.sourceline``, can be mapped back to the file and line where
the element was written. An element without a known origin (one xacro created, or the
expansion of a trusted, unsandboxed xacro) is named without a line.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from lxml import etree

from ._model import LoopJoint
from .exceptions import DescriptionError

__all__ = ["SourceLines", "shown_path"]

#: lxml keeps line numbers in 16 bits: elements past this position are named without a line.
_MAX_LINE = 65535


def shown_path(file: str, main: str) -> str:
    """A file as messages show it: the main file as given, an included one beside it when it is."""
    resolved, given = Path(file), Path(main)
    if resolved == given.resolve():
        return main
    try:
        return str(given.parent / resolved.relative_to(given.resolve().parent))
    except ValueError:
        return file


@dataclass(frozen=True)
class SourceLines:
    """Lines of a parsed xacro expansion → the file and line each element was written at.

    Attributes:
        main: The xacro file as given (the path of every message about the expansion).
        lines: Line given to an element of the expansion → (file, line) of its source.
    """

    main: str
    lines: dict[int, tuple[str, int]] = field(default_factory=dict)

    @classmethod
    def attach(cls, root: etree._Element, main: str, files: Sequence[str], origins: Sequence[str]) -> SourceLines:
        """Number the elements of ``root`` in document order and map the numbers to their origins.

        Args:
            root: The parsed expansion (its elements' ``sourceline`` is rewritten).
            main: The xacro file as given.
            files: Files the expansion read, as the origins index them.
            origins: ``FILE_INDEX:LINE`` (or ``""``) per element, in document order; when
                they do not match the document's elements, no element gets a line.
        """
        elements = list(root.iter(etree.Element))
        if len(origins) != len(elements):
            origins = [""] * len(elements)
        lines: dict[int, tuple[str, int]] = {}
        shown = [shown_path(file, main) for file in files]
        for number, (element, origin) in enumerate(zip(elements, origins, strict=True), start=1):
            element.sourceline = number if number <= _MAX_LINE else 0
            index, _, line = origin.partition(":")
            if number <= _MAX_LINE and index.isdigit() and line.isdigit() and int(index) < len(shown):
                lines[number] = (shown[int(index)], int(line))
        return cls(main, lines)

    def where(self, line: int | None) -> tuple[str, int | None]:
        """The file and line of the element given ``line`` (the main file and no line when unknown)."""
        if line is not None and line in self.lines:
            return self.lines[line]
        return self.main, None

    def error(self, err: DescriptionError) -> DescriptionError:
        """``err`` about an element of the expansion, pointing at the element's source."""
        if err.path != self.main:
            return err
        path, line = self.where(err.line)
        return type(err)(path, err.element, err.problem, err.fix, line, hint=err.hint, value=err.value)

    def remark(self, text: str) -> str:
        """A warning ``MAIN:LINE: ...`` pointing at the element's source instead."""
        match = re.match(re.escape(self.main) + r":(\d+):", text)
        if match is None:
            return text
        path, line = self.where(int(match.group(1)))
        where = f"{path}:{line}:" if line is not None else f"{path}:"
        return where + text[match.end():]

    def remarks(self, texts: Sequence[str]) -> tuple[str, ...]:
        """:meth:`remark` of every warning."""
        return tuple(self.remark(text) for text in texts)

    def loop(self, loop: LoopJoint) -> LoopJoint:
        """A loop read from the expansion, with its source line (in the file :meth:`where` names)."""
        return replace(loop, line=self.where(loop.line)[1])
