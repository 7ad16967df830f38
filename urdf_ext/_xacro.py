"""xacro expansion: safe by default (a limited child process), full xacro when trusted.

A robot file from a pull request is untrusted input, and xacro evaluates its expressions
with Python. By default :func:`expand` runs xacro in a child process
(:mod:`urdf_ext._xacro_sandbox`) with an empty environment and limits on CPU time,
address space and wall time, where expressions go through a bounded interpreter and
files are read only under the model's folder and the package folders the user gave.
With :attr:`InputPolicy.trust_xacro` xacro runs as xacro does, in this process, with
the caller's environment: for the user's own files only.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from . import _xml
from ._xacro_dirname import with_dirname
from ._xacro_find import PackageNotFoundError, ament_prefixes, hint, trusted_find
from ._xacro_origins import shown_path
from .exceptions import DescriptionError, UnsafeXacroError

__all__ = ["Expansion", "InputPolicy", "expand", "expansion"]

_SANDBOX = Path(__file__).with_name("_xacro_sandbox.py")


@dataclass(frozen=True)
class InputPolicy:
    """What a description file may reach beyond its own folder.

    Attributes:
        trust_xacro: Run full xacro (Python evaluation, environment, any file) in this
            process. Only for files you trust.
        package_paths: Package name → folder: ``$(find NAME)`` resolves there, and files
            under it may be included (xacro and MJCF).
        ros_package_path: Also search the folders of ``ROS_PACKAGE_PATH`` for packages.
        cpu_seconds: CPU-time limit of the xacro child process [s].
        wall_seconds: Wall-time limit of the xacro child process [s].
        memory_bytes: Address-space limit of the xacro child process [bytes].
    """

    trust_xacro: bool = False
    package_paths: Mapping[str, str] = field(default_factory=dict)
    ros_package_path: bool = True
    cpu_seconds: int = 4
    wall_seconds: float = 6.0
    memory_bytes: int = 768 * 1024 * 1024

    def search_path(self) -> list[str]:
        """Folders of ``ROS_PACKAGE_PATH`` (when used), absolute."""
        if not self.ros_package_path:
            return []
        text = os.environ.get("ROS_PACKAGE_PATH", "")
        return [str(Path(p).resolve()) for p in text.split(os.pathsep) if p.strip()]

    def packages(self) -> dict[str, str]:
        """Package name → folder (``package_paths``), absolute."""
        return {name: str(Path(folder).resolve()) for name, folder in self.package_paths.items()}

    def roots(self, model: Path) -> list[str]:
        """Folders a model's included files may come from: its own, the packages', ROS_PACKAGE_PATH's."""
        folders = [str(model.resolve().parent)]
        folders += self.packages().values()
        folders += self.search_path()
        return list(dict.fromkeys(folders))


@dataclass(frozen=True)
class Expansion:
    """A xacro file expanded.

    Attributes:
        data: The URDF document.
        files: Files read (main and included), as ``origins`` index them; empty for a
            trusted expansion, which does not trace origins.
        origins: ``FILE_INDEX:LINE`` of each element of ``data`` in document order
            (``""`` when xacro made the element).
    """

    data: bytes
    files: tuple[str, ...] = ()
    origins: tuple[str, ...] = ()


def _unknown_package(err: BaseException) -> PackageNotFoundError | None:
    """The package not found behind an error xacro raised (it wraps some in its own), if any."""
    while err is not None:
        if isinstance(err, PackageNotFoundError):
            return err
        err = err.__cause__ or err.__context__  # type: ignore[assignment]
    return None


def _trusted(path: Path, arguments: Mapping[str, str], policy: InputPolicy) -> bytes:
    """Full xacro in this process; ``$(find PKG)`` resolved in the packages given, ``ROS_PACKAGE_PATH``
    and the ament index (:mod:`urdf_ext._xacro_find`), never through ``ament_index_python`` alone."""
    import xacro  # imported lazily: only xacro files need it
    import xacro.substitution_args

    original = xacro.eval_extension
    xacro.eval_extension = with_dirname(xacro, original)
    try:
        with trusted_find(xacro.substitution_args, policy.packages(), policy.search_path(), ament_prefixes(os.environ)):
            document = xacro.process_file(str(path), mappings=dict(arguments))
    except Exception as err:
        missing = _unknown_package(err)
        if missing is None:
            raise
        raise DescriptionError(str(path), f"$(find {missing.package})",
                               f"names a package found in none of {missing.searched}", hint(missing.package),
                               hint="package_path.trusted", value=missing.package) from err
    finally:
        xacro.eval_extension = original
    return _utf8(document.toxml(), path)


def _run_trusted(path: Path, arguments: Mapping[str, str], policy: InputPolicy) -> bytes:
    """:func:`_trusted`, xacro's own failures as one line naming the file."""
    import xacro

    try:
        return _trusted(path, arguments, policy)
    except DescriptionError:
        raise
    except xacro.XacroException as err:
        raise DescriptionError(
            str(path), "xacro", f"xacro failed ({' '.join(str(err).split())})",
            "fix the macro or pass its arguments as name:=value",
        ) from err
    except Exception as err:  # xacro raises plain exceptions for XML and evaluation errors
        fix = "fix the macro or pass its arguments as name:=value"
        if isinstance(err, ImportError):  # a module the macro or xacro imports, not the macro's fault
            fix = f"install the Python module {err.name or 'named'} in mechscrew's environment"
        raise DescriptionError(
            str(path), "xacro", f"xacro failed ({type(err).__name__}: {' '.join(str(err).split())})", fix,
        ) from err


def _utf8(xml: str, path: Path) -> bytes:
    """xacro's output as UTF-8; a lone surrogate (``'\\ud800'`` in an expression) refused by name.

    Raises:
        DescriptionError: The output holds a character no UTF-8 document can hold.
    """
    try:
        return xml.encode("utf-8")
    except UnicodeEncodeError as err:
        bad = _shown(xml[err.start:err.end], 40)
        raise DescriptionError(str(path), "xacro", f"an expression or argument produces {bad}, a lone surrogate "
                               "that no XML document can hold", "write the character itself, not half of a "
                               "surrogate pair (\\ud800-\\udfff)") from err


def _check_arguments(path: Path, arguments: Mapping[str, str]) -> None:
    """Refuse an argument whose name or value is not text (bytes that were not UTF-8, a lone surrogate).

    Raises:
        DescriptionError: Naming the argument.
    """
    for name, value in arguments.items():
        for text in (name, value):
            try:
                text.encode("utf-8")
            except UnicodeEncodeError as err:
                raise DescriptionError(str(path), f"xacro argument {_shown(name, 60)}",
                                       f"holds {_shown(text[err.start:err.end], 40)}, which is not text (bytes "
                                       "that are not UTF-8, or a lone surrogate)",
                                       "give the argument as UTF-8 text") from err


def _shown(text: str, limit: int = 80) -> str:
    """An expression for a one-line message: control characters escaped, length bounded."""
    escaped = text.encode("unicode_escape").decode("ascii")
    return escaped if len(escaped) <= limit else escaped[: limit - 3] + "..."


#: The only variables the sandbox inherits: where the dynamic linker finds Python's own
#: libraries (a Python built with a shared libpython may need them to start).
_LINKER_VARIABLES = ("LD_LIBRARY_PATH", "DYLD_LIBRARY_PATH")


def _sandbox_environment() -> dict[str, str]:
    """The sandbox's environment: empty but for the dynamic linker's library path."""
    return {k: os.environ[k] for k in _LINKER_VARIABLES if k in os.environ}


def expand(path: Path, arguments: Mapping[str, str], policy: InputPolicy | None = None) -> bytes:
    """Expand a xacro file into URDF bytes (:func:`expansion` without the origins)."""
    return expansion(path, arguments, policy).data


def expansion(path: Path, arguments: Mapping[str, str], policy: InputPolicy | None = None) -> Expansion:
    """Expand a xacro file into a URDF document, with the source of each element in safe mode.

    Args:
        path: The xacro file.
        arguments: xacro arguments (``name:=value``).
        policy: File access and trust (default: safe mode, the model's folder and
            ``ROS_PACKAGE_PATH``).

    Raises:
        UnsafeXacroError: Safe mode refused an expression, an environment lookup or a file,
            or the expansion exceeded a limit.
        DescriptionError: xacro failed on the file (naming the file and line of the element
            being expanded, when known).
    """
    policy = policy or InputPolicy()
    _xml.parse_file(path)  # the main file itself: regular, no DTD, well-formed
    _check_arguments(path, arguments)
    if policy.trust_xacro:
        return Expansion(_run_trusted(path, arguments, policy))
    request = {
        "path": str(path.resolve()), "mappings": dict(arguments), "roots": policy.roots(path),
        "packages": policy.packages(),
        "package_path": policy.search_path(), "cpu_seconds": policy.cpu_seconds,
        "memory_bytes": policy.memory_bytes,
    }
    try:
        result = subprocess.run(
            [sys.executable, "-I", "-B", str(_SANDBOX)], input=json.dumps(request).encode(), capture_output=True,
            env=_sandbox_environment(), timeout=policy.wall_seconds, check=False, cwd=str(path.resolve().parent),
        )
    except subprocess.TimeoutExpired as err:
        raise UnsafeXacroError(str(path), "xacro", f"expansion did not finish within {policy.wall_seconds:g} s",
                               "expand fewer macros (or trust the file, for a file you trust)",
                               hint="trust_xacro.expand") from err
    if result.returncode != 0 or not result.stdout:
        code = result.returncode
        if code < 0 or code in (128 + 24, 128 + 9):
            problem = (f"expansion was stopped by its limits ({policy.cpu_seconds} s of CPU time, "
                       f"{policy.memory_bytes // (1024 * 1024)} MiB of memory)")
        else:
            last = (result.stderr.decode("utf-8", "replace").strip().splitlines() or ["no message"])[-1]
            problem = f"the xacro sandbox failed (exit {code}: {_shown(last, 160)})"
        raise UnsafeXacroError(str(path), "xacro", problem, "expand fewer macros (or trust the file, for a file "
                               "you trust)", hint="trust_xacro.expand")
    answer = json.loads(result.stdout.decode("utf-8"))
    if "xml" in answer:
        return Expansion(_utf8(str(answer["xml"]), path), tuple(str(f) for f in answer.get("files", ())),
                         tuple(str(o) for o in answer.get("origins", ())))
    error = answer["error"]
    kind = error["kind"]
    line = error.get("line") if isinstance(error.get("line"), int) else None
    told = {"hint": str(error.get("hint", "")), "value": str(error.get("value", ""))}
    where = shown_path(str(error["path"]), str(path))
    if kind == "xacro":
        raise DescriptionError(where, "xacro", _shown(error["problem"], 300), error["fix"], line, **told)
    if kind == "file":
        raise UnsafeXacroError(_shown(where, 200), _shown(error["element"], 200), error["problem"],
                               error["fix"], line, **told)
    element = f"expression {_shown(error['element'])}" if kind == "refused" else error["element"]
    raise UnsafeXacroError(_shown(where, 200), element, _shown(error["problem"], 200), error["fix"], line, **told)
