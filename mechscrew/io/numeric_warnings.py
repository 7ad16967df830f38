"""Numerical warnings of the libraries mechscrew calls, told in one line of mechscrew's own.

numpy reports an overflow, an invalid value or a division by zero as a ``RuntimeWarning``
printed on stderr with its file and source line, around (or instead of) mechscrew's
result. :func:`numerical_warnings` turns each into one ``mechscrew: warning:`` line
(given to ``report``); other warnings are shown as Python shows them.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, TextIO

__all__ = ["numerical_warnings", "wording"]


def wording(message: Warning | str, filename: str, lineno: int) -> str:
    """The line for a numerical warning: what happened, where, and what it means."""
    text = " ".join(str(message).split())[:120]
    return (f"a numerical step gave {text!r} ({Path(filename).name}:{lineno}); the result was computed, "
            "but may be inexact: please report the input")


@contextlib.contextmanager
def numerical_warnings(report: Callable[[str], None]) -> Iterator[None]:
    """While inside, every ``RuntimeWarning`` shown goes to ``report`` as one line (without the
    ``mechscrew: warning:`` prefix); the warning filters in force still decide what is shown."""
    with warnings.catch_warnings():
        original = warnings.showwarning

        def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                 file: TextIO | None = None, line: str | None = None) -> Any:
            if issubclass(category, RuntimeWarning):
                report(wording(message, filename, lineno))
                return None
            return original(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        yield
