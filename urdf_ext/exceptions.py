"""Exceptions raised while reading robot descriptions.

Every error names the file, the element (with its line where the XML parser gives one)
and what to change, so that a command-line front end can print it as one line.
"""

from __future__ import annotations

__all__ = [
    "DescriptionError",
    "UnsafeXMLError",
    "UnsafeXacroError",
    "UrdfExtError",
]


class UrdfExtError(Exception):
    """Base class of every error raised by :mod:`urdf_ext`."""


class DescriptionError(UrdfExtError):
    """A description file is malformed, inconsistent or cannot be read.

    Attributes:
        path: File the error is in.
        element: XML element (``<loop name="B">``) or other item at fault.
        line: Line number in the file, or ``None`` when unknown.
        problem: What is wrong.
        fix: What to change to make it right.
    """

    def __init__(
        self,
        path: str,
        element: str,
        problem: str,
        fix: str,
        line: int | None = None,
    ) -> None:
        self.path = str(path)
        self.element = element
        self.problem = problem
        self.fix = fix
        self.line = line
        where = f"{self.path}:{line}" if line else self.path
        super().__init__(f"{where}: {element}: {problem}; {fix}")


class UnsafeXMLError(DescriptionError):
    """A document declares a DTD with entities (external entities, entity expansion)."""


class UnsafeXacroError(DescriptionError):
    """Safe mode refused a xacro expression, an environment lookup or a file access, or the
    expansion exceeded its limits (``--trust-xacro`` lifts these for trusted files)."""
