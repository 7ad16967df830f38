"""``$(dirname)``: the folder of the xacro file being read, in safe and trusted mode alike.

xacro (2.1) substitutes ``$(dirname)`` from ``substitution_args_context['filename']``,
which it never sets, so ``$(dirname)`` failed everywhere with "no file/directory
information available". :func:`with_dirname` wraps ``xacro.eval_extension`` to set it to
the file on top of xacro's file stack (the included file while an include is read).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["with_dirname"]


def with_dirname(xacro: Any, original: Callable[[str], Any]) -> Callable[[str], Any]:
    """``original`` (xacro's ``eval_extension``) with the current file known to ``$(dirname)``.

    Args:
        xacro: The ``xacro`` module.
        original: Its ``eval_extension`` (or a wrapper of it).
    """

    def wrapper(text: str) -> Any:
        stack = getattr(xacro, "filestack", None)
        if stack:
            xacro.substitution_args_context["filename"] = stack[-1]
        return original(text)

    return wrapper
