"""The command line's wording of library errors: the flags that fix them.

Library errors carry fields and say what to do in the library's terms (``q``, closure from
the file's pose, λ = 6); :func:`message` words one as the command line prints it, with its
flags (one line, without the ``mechscrew: error:`` prefix). Errors not in the table print as
the library words them.
"""

from __future__ import annotations

from mechscrew.ci.request import ClosureOutsideLimitsError
from mechscrew.exceptions import ClosureError, ConfigurationError, PlanarityError

__all__ = ["CLOSURE_FIXES", "FIXES", "FLAGS", "PROBLEMS", "message", "worded"]

#: A library parameter → the command line's option that gives it.
FLAGS = {"q": "--q", "actuated": "--actuated", "drive": "--drive", "grid": "--grid", "scheduler": "--scheduler",
         "workers": "--workers", "tls.ca_file": "--tls-ca-file", "tls.cert_file": "--tls-cert",
         "tls.key_file": "--tls-key"}

#: The fix an error proposes (its ``hint``) → how the command line words it, with its flags
#: (formatted with the error's attributes).
FIXES = {
    "write.writable": "give a writable folder to --write",
    "write.folder": "give a folder to --write",
    "write.force": "pass --force to overwrite, or write into another folder",
    "drive.count": "give every --drive the same count, at least 2",
    "grid.example": "give e.g. --grid O=0:3.14:50,D=-1:1:20",
    "grid.joint": "give a revolute or prismatic <joint> of the file to --grid",
    "scheduler.tls": "give the scheduler as tls://HOST:PORT, or drop the --tls-* options",
    "tls.cert": "give --tls-cert too",
    "scheduler.answered": "check the address and the port (and tls:// with --tls-ca-file for a TLS scheduler)",
    "check.verbose": "--verbose (or JSON)",
    "sample.close": "give --close to close each from itself first",
    "expect.example": "write for example --expect redundant_constraints=0,mobility=1",
    # urdf_ext's (DescriptionError.hint; ``value`` the package, argument or model named)
    "model.not_sdf": "choose a model only in an SDFormat world",
    "model.one_of": "give --model one of them",
    "model.choose": "choose one with --model NAME",
    "floating.fixed": "a model fixed to the world cannot float; drop --floating",
    "arg.env": "pass the value as a xacro argument (--arg {value}:=VALUE)",
    "package_path.find": "pass --package-path {value}=DIR (or set ROS_PACKAGE_PATH)",
    "package_path.trusted": "pass --package-path {value}=DIR (the folder of package {value}), or set ROS_PACKAGE_PATH",
    "package_path.allow": "keep included files under the model's folder, or allow a folder with --package-path "
                          "NAME=DIR",
    "trust_xacro.expand": "expand fewer macros (or run with --trust-xacro for a file you trust)",
    "trust_xacro.eval": "write plain arithmetic on properties and arguments, or run with --trust-xacro for a file you "
                        "trust",
}

#: The problem an error names (its ``hint``) → how the command line words it, where the
#: problem itself names an option (formatted with the error's attributes).
PROBLEMS = {
    "model.not_sdf": "--model {value} chooses a model, but the file is not SDFormat",
    "package_path.trusted": "{problem}",  # where the packages were looked for, in the command line's words
}

#: The library's words for where it looked for a package → the command line's.
_GIVEN_PACKAGES = ("the package paths given", "the packages given with --package-path")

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
        return f"{str(err).removesuffix(err.fix)}{CLOSURE_FIXES[err.cause]}"
    if isinstance(err, PlanarityError):
        return f"{str(err).removesuffix(err.fix)}{PLANARITY_FIX}"
    if isinstance(err, ConfigurationError) and err.option in FLAGS:
        subject = f"{FLAGS[err.option]} {err.joint}" if err.joint not in ("", err.option) else FLAGS[err.option]
        return f"{err.source}: {subject}: {err.problem}; {worded(err)}"
    text = str(err)
    problem, fix = getattr(err, "problem", None), getattr(err, "fix", None)
    hint = getattr(err, "hint", "")
    if isinstance(problem, str) and isinstance(fix, str) and hint in {**FIXES, **PROBLEMS} \
            and text.endswith(f"{problem}; {fix}"):
        fields = {**vars(err), "problem": problem.replace(*_GIVEN_PACKAGES, 1)}
        worded_problem = PROBLEMS[hint].format_map(fields) if hint in PROBLEMS else problem
        return f"{text[:len(text) - len(problem) - len(fix) - 2]}{worded_problem}; {worded(err)}"
    return text


def worded(err: BaseException) -> str:
    """The fix ``err`` proposes, as the command line words it (the library's ``fix`` when the
    command line has no words of its own for it)."""
    hint = getattr(err, "hint", "")
    return FIXES[hint].format_map(vars(err)) if hint in FIXES else str(getattr(err, "fix", ""))
