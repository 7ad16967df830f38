"""The command line's wording of library errors: the flags that fix them.

Library errors carry fields and say what to do in the library's terms (``q``, closure from
the file's pose, λ = 6); :func:`message` words one as the command line prints it, with its
flags (one line, without the ``mechscrew: error:`` prefix). Errors not in the table print as
the library words them.
"""

from __future__ import annotations

from mechscrew.ci.request import ClosureOutsideLimitsError
from mechscrew.exceptions import ClosureError, ConfigurationError, PlanarityError

__all__ = ["CLOSURE_FIXES", "FLAGS", "message"]

#: A library parameter → the command line's option that gives it.
FLAGS = {"q": "--q", "actuated": "--actuated"}

#: What to do when a loop does not close (:attr:`ClosureError.cause`), with the flags.
CLOSURE_FIXES = {
    ClosureError.AT_REFERENCE: "fix the file's reference pose, or pass --close to solve closure from it",
    ClosureError.SOLVE: "check the loop's frames and axes, or start from another configuration with --q",
}

#: What to do when a mechanism is not planar, with the flag.
PLANARITY_FIX = "analyse it with --lambda 6"


def message(err: BaseException) -> str:
    """``err`` as the command line words it: the library's text, with the flags that fix it."""
    if isinstance(err, ClosureOutsideLimitsError):
        return f"{message(err.error)} (note: --q {err.outside})"
    if isinstance(err, ClosureError) and err.cause in CLOSURE_FIXES:
        return (f"{err.source}: loop {err.loop!r} does not close (residual {err.residual:.3g}); "
                f"{CLOSURE_FIXES[err.cause]}")
    if isinstance(err, PlanarityError):
        return f"{err.source}: joint {err.joint!r} {err.problem}; {PLANARITY_FIX}"
    if isinstance(err, ConfigurationError) and err.option in FLAGS:
        subject = f"{FLAGS[err.option]} {err.joint}" if err.joint not in ("", err.option) else FLAGS[err.option]
        return f"{err.source}: {subject}: {err.problem}; {err.fix}"
    return str(err)
