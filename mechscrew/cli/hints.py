"""The command line's wording of library errors: the flags that fix them.

Library errors carry fields and name no command-line flag; :func:`message` words one the
way the command line prints it (one line, without the ``mechscrew: error:`` prefix).
"""

from __future__ import annotations

from mechscrew.ci.request import ClosureOutsideLimitsError

__all__ = ["message"]


def message(err: Exception) -> str:
    """``err`` as the command line words it: the library's text, with the flags that fix it."""
    if isinstance(err, ClosureOutsideLimitsError):
        return f"{err.error} (note: --q {err.outside})"
    return str(err)
