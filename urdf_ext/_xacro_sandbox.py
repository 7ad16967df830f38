"""The xacro sandbox: expands one xacro file in a child process, in safe mode.

Run as a script (``python -I -B _xacro_sandbox.py``) with an empty environment by
:mod:`urdf_ext._xacro`. It reads a JSON request on stdin and writes one JSON answer on
stdout: ``{"xml": ...}`` or ``{"error": {...}}``. Before importing xacro it limits its own
CPU time, address space and file writes, then replaces xacro's evaluation with
:mod:`urdf_ext._safe_eval` and its file access with :func:`urdf_ext._guard.read_confined`:

* ``${...}`` and ``$(eval ...)``: evaluated by the safe interpreter (arithmetic, math
  functions, properties, arguments); anything else is refused, one refusal one line.
* ``$(env ...)``, ``$(optenv ...)``, ``$(cwd)``: refused (and the environment is empty).
* ``$(find PKG)``: the package folders given (package paths) or found in
  ``ROS_PACKAGE_PATH``; nothing else.
* ``xacro:include``, ``xacro.load_yaml``: regular files under the allowed folders only,
  each included document parsed by lxml and refused if it declares a DTD; YAML alias
  bombs refused by the expanded size.
* Bounds: elements evaluated, files read, bytes read, length of every evaluated value,
  size of the output.
* Origins: every element is tagged, as it is parsed, with its file and line (an
  attribute :data:`ORIGIN` that xacro copies with the element into macro expansions and
  that is removed from the output). The answer lists the files and, in document order,
  each output element's origin; an error names the file and line of the element being
  expanded when it failed (see :mod:`urdf_ext._xacro_origins`).

The evaluation lives in :mod:`urdf_ext._xacro_sandbox_eval`, the file access in
:mod:`urdf_ext._xacro_sandbox_files` and the bounds in :mod:`urdf_ext._xacro_sandbox_limits`;
this module tracks the origins, bounds the expansion's elements, installs the
replacements and answers the request. Run as a script, it imports those siblings (and
:mod:`urdf_ext._guard`, :mod:`urdf_ext._safe_eval`, :mod:`urdf_ext._xacro_find`,
:mod:`urdf_ext._xacro_dirname`) from its own folder, appended last to ``sys.path``.
Only the standard library, lxml, PyYAML and xacro are imported here.
"""

from __future__ import annotations

import json
import os
import sys
import types
from collections.abc import Callable, Mapping
from typing import Any

try:
    from ._xacro_dirname import with_dirname
    from ._xacro_sandbox_eval import SafeEvaluation
    from ._xacro_sandbox_files import ORIGIN, ConfinedFiles
    from ._xacro_sandbox_limits import LIMITS, FileRefusal, Refused, set_limits
except ImportError:  # run as a script inside the sandbox: the package is not imported
    sys.path.append(os.path.dirname(os.path.abspath(__file__)))  # last: never shadows a library
    from _xacro_dirname import with_dirname  # type: ignore[no-redef]
    from _xacro_sandbox_eval import SafeEvaluation  # type: ignore[no-redef]
    from _xacro_sandbox_files import ORIGIN, ConfinedFiles  # type: ignore[no-redef]
    from _xacro_sandbox_limits import LIMITS, FileRefusal, Refused, set_limits  # type: ignore[no-redef]

__all__ = ["LIMITS", "ORIGIN", "FileRefusal", "Sandbox", "main", "run", "set_limits"]


class Sandbox:
    """xacro with safe evaluation and confined file access (patches the xacro module).

    Args:
        main: The xacro file expanded (absolute).
        roots: Folders files may be read from.
        packages: Package name → folder, for ``$(find PKG)``.
        package_path: Folders searched for packages (``ROS_PACKAGE_PATH``).
    """

    def __init__(self, main: str, roots: list[str], packages: Mapping[str, str], package_path: list[str]) -> None:
        self.main = main
        self.elements = 0
        self.moved = 0
        self.work = 0
        self.frames: list[list[str | None]] = []  # per element being evaluated: its origin, its xacro child's
        self.failed_at: str | None = None  # origin of the element whose expansion failed
        import xacro
        import xacro.substitution_args as substitution

        self.xacro = xacro
        self.substitution = substitution
        self.reader = ConfinedFiles(xacro, main, roots)
        self.evaluation = SafeEvaluation(xacro, substitution, packages, package_path, self.reader.load_yaml)

    @property
    def sources(self) -> list[str]:
        """Files parsed, indexed by the origins."""
        return self.reader.sources

    def current_file(self) -> str:
        """The file being expanded (the main file, an included file or a YAML file)."""
        return self.reader.current_file()

    def where(self, origin: str | None) -> tuple[str, int] | None:
        """File and line of an origin (``FILE_INDEX:LINE``), or ``None``."""
        if not origin:
            return None
        index, _, line = origin.partition(":")
        try:
            return self.sources[int(index)], int(line)
        except (ValueError, IndexError):
            return None

    def failure(self) -> tuple[str, int] | None:
        """File and line of the element whose expansion failed, when known."""
        return self.where(self.failed_at)

    def _take_origin(self, node: Any) -> str | None:
        """Remove a xacro element's origin (xacro checks its attributes) and return it."""
        if getattr(node, "nodeType", None) != node.ELEMENT_NODE or not node.hasAttribute(ORIGIN):
            return None
        origin = str(node.getAttribute(ORIGIN))
        node.removeAttribute(ORIGIN)
        return origin

    def _note(self, origin: str | None) -> None:
        if origin and self.frames:
            self.frames[-1][1] = origin

    def _fail(self) -> None:
        """Remember the innermost known origin when an expansion first fails."""
        if self.failed_at is not None:
            return
        for node_origin, child_origin in reversed(self.frames):
            if child_origin or node_origin:
                self.failed_at = child_origin or node_origin
                return

    def eval_all(self, original: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap ``xacro.eval_all``: bound the number of elements evaluated."""

        def wrapper(node: Any, macros: Any, symbols: Any) -> Any:
            self.elements += 1
            origin = str(node.getAttribute(ORIGIN)) if node.nodeType == node.ELEMENT_NODE else ""
            self.frames.append([origin or None, None])
            try:
                if self.elements > LIMITS["elements"]:
                    name = getattr(node, "tagName", "element")
                    raise Refused(f"<{name}>", f"expansion evaluates more than {LIMITS['elements']:,} elements "
                                  "(a macro bomb?)", "expand fewer macros")
                return original(node, macros, symbols)
            except BaseException:
                self._fail()
                raise
            finally:
                self.frames.pop()

        return wrapper

    def check_attrs(self, original: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap ``xacro.check_attrs`` (xacro's built-in elements): their origin is noted, then removed."""

        def wrapper(tag: Any, required: Any, optional: Any) -> Any:
            self._note(self._take_origin(tag))
            return original(tag, required, optional)

        return wrapper

    def handle_macro_call(self, original: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap ``xacro.handle_macro_call``: a call's origin is noted, then removed (it is no parameter)."""

        def wrapper(node: Any, macros: Any, symbols: Any) -> Any:
            if str(getattr(node, "tagName", "")).startswith("xacro:"):
                self._note(self._take_origin(node))
            return original(node, macros, symbols)

        return wrapper

    def replace_node(self, original: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap ``xacro.replace_node``: bound the elements macro expansion moves into place.

        minidom inserts a node by searching its parent's children, so expanding a body of
        n elements costs n²: the bound keeps macro bombs (2^30 expansions) short.
        """

        def wrapper(node: Any, by: Any, content_only: bool = False) -> Any:
            if by is not None:
                siblings = len(node.parentNode.childNodes) if node.parentNode is not None else 0
                for doc in by if isinstance(by, list) else [by]:
                    children = doc.childNodes if content_only else [doc]
                    moved = sum(1 for c in children if c.nodeType == c.ELEMENT_NODE)
                    self.moved += moved
                    self.work += len(children) * (siblings + len(children))
                if self.moved > LIMITS["moved"] or self.work > LIMITS["work"]:
                    name = getattr(node, "tagName", "element")
                    raise Refused(f"<{name}>", f"expansion produces more than {LIMITS['moved']:,} elements "
                                  "(a macro bomb?)", "expand fewer macros")
            return original(node, by, content_only)

        return wrapper

    def install(self) -> None:
        """Patch the xacro module (this process only)."""
        x, s, e, f = self.xacro, self.substitution, self.evaluation, self.reader
        x.safe_eval = e.safe_eval
        x.eval_text = e.eval_text(x.eval_text)
        x.eval_all = self.eval_all(x.eval_all)
        x.check_attrs = self.check_attrs(x.check_attrs)
        x.handle_macro_call = self.handle_macro_call(x.handle_macro_call)
        x.eval_extension = e.eval_extension(with_dirname(x, x.eval_extension))
        x.replace_node = self.replace_node(x.replace_node)
        x.glob = types.SimpleNamespace(glob=f.glob)  # xacro calls glob.glob(pattern) for its includes
        x.parse = f.parse(x.parse)
        x.load_yaml = f.load_yaml
        s._eval = e.eval_argument_expression
        s._eval_env = e.refuse_env
        s._eval_optenv = e.refuse_env
        s._eval_find = e.find

    def expand(self, mappings: Mapping[str, str]) -> tuple[str, list[str]]:
        """Expand the main file.

        Returns:
            The document as XML text, and each of its elements' origin (``FILE_INDEX:LINE``,
            or ``""`` for an element xacro made), in document order.
        """
        document = self.xacro.process_file(self.main, mappings=dict(mappings))
        origins = []
        stack = [document.documentElement]
        while stack:  # document order, without recursion
            node = stack.pop()
            origins.append(self._take_origin(node) or "")
            stack.extend(reversed([c for c in node.childNodes if c.nodeType == c.ELEMENT_NODE]))
        text = document.toxml()
        if len(text) > LIMITS["output"]:
            raise Refused(self.main, f"expands to more than {LIMITS['output']} characters", "expand less")
        return str(text), origins


def _error(kind: str, path: str, element: str, problem: str, fix: str,
           at: tuple[str, int] | None = None, refusal: Refused | None = None) -> dict[str, Any]:
    """One error answer; ``at`` (file, line) of the element being expanded replaces ``path``; the
    ``refusal``'s hint and value go with it."""
    error: dict[str, Any] = {"kind": kind, "path": path, "element": element, "problem": problem, "fix": fix,
                             "line": None, "hint": refusal.hint if refusal else "",
                            "value": refusal.value if refusal else ""}
    if at is not None:
        error["path"], error["line"] = at
    return {"error": error}


def run(request: Mapping[str, Any]) -> dict[str, Any]:
    """Expand the file of a request (in this process; :func:`main` adds the limits)."""
    main_file = str(request["path"])
    sandbox = None
    try:
        sandbox = Sandbox(main_file, list(request["roots"]), request.get("packages", {}),
                          list(request.get("package_path", [])))
        sandbox.install()
        text, origins = sandbox.expand(request.get("mappings", {}))
        return {"xml": text, "files": sandbox.sources, "origins": origins}
    except Refused as refusal:
        where = sandbox.current_file() if sandbox is not None else main_file
        at = sandbox.failure() if sandbox is not None else None
        if isinstance(refusal, FileRefusal):
            if refusal.source is not None:
                return _error("file", refusal.source, f"<xacro:include> of {refusal.expression}", refusal.reason,
                              refusal.fix, at, refusal)
            return _error("file", refusal.expression, "file", refusal.reason, refusal.fix, refusal=refusal)
        return _error("refused", where, refusal.expression, refusal.reason, refusal.fix, at, refusal)
    except MemoryError:
        return _error("limit", main_file, "xacro", "expansion exceeded the memory limit", "expand less")
    except RecursionError:
        return _error("xacro", main_file, "xacro", "expansion recursed too deeply (a macro or include calling "
                      "itself?)", "fix the macro")
    except Exception as err:  # noqa: BLE001 - every xacro failure becomes one line
        where = sandbox.current_file() if sandbox is not None else main_file
        if _out_of_memory(err):  # xacro wraps it in its own exception, whose message gives no reason
            return _error("limit", where, "xacro", "expansion exceeded the memory limit "
                          f"({int(request.get('memory_bytes', 0)) >> 20} MiB) {' '.join(str(err).split())[:160]}",
                          "build smaller values (a list repeated into millions of elements?)",
                          sandbox.failure() if sandbox is not None else None)
        message = " ".join(str(err).split()) or type(err).__name__
        cause = getattr(err, "exc", None)
        if cause is not None and str(cause) not in message:
            message = f"{message} ({type(cause).__name__}: {' '.join(str(cause).split())})"
        return _error("xacro", where, "xacro", f"xacro failed ({message})",
                      "fix the macro or pass its arguments as name:=value",
                      sandbox.failure() if sandbox is not None else None)


def _out_of_memory(err: BaseException) -> bool:
    """Whether ``err`` is, or was caused by, a MemoryError (xacro keeps the cause in ``exc``)."""
    seen: set[int] = set()
    stack: list[BaseException | None] = [err]
    while stack:
        item = stack.pop()
        if item is None or id(item) in seen:
            continue
        seen.add(id(item))
        if isinstance(item, MemoryError):
            return True
        cause = getattr(item, "exc", None)
        stack += [cause if isinstance(cause, BaseException) else None, item.__cause__, item.__context__]
    return False


def main() -> None:
    """Sandbox entry point: limits, one JSON request on stdin, one JSON answer on stdout."""
    request = json.loads(sys.stdin.buffer.read().decode("utf-8"))
    set_limits(int(request.get("cpu_seconds", 5)), int(request.get("memory_bytes", 768 * 1024 * 1024)))
    out = sys.stdout
    sys.stdout = sys.stderr  # anything xacro prints goes to stderr, never into the answer
    answer = run(request)
    out.write(json.dumps(answer))
    out.flush()


if __name__ == "__main__":
    main()
