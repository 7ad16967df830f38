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
        fix: What to change to make it right, in the library's terms.
        hint: Which fix it is, for a front end that words it with its own options (the command
            line: ``mechscrew.cli.hints``); ``""`` when the fix names no option.
        value: The value the front end's wording names (a package, an argument, a model), or ``""``.
    """

    def __init__(
        self,
        path: str,
        element: str,
        problem: str,
        fix: str,
        line: int | None = None,
        *,
        hint: str = "",
        value: str = "",
    ) -> None:
        self.hint = hint
        self.value = value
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
    expansion exceeded its limits (trusting the file lifts these)."""
