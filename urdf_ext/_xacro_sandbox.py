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
    from . import _guard, _safe_eval
    from ._xacro_dirname import with_dirname
    from ._xacro_find import PackageNotFoundError, find_package
except ImportError:  # run as a script inside the sandbox: the package is not imported
    sys.path.append(os.path.dirname(os.path.abspath(__file__)))  # last: never shadows a library
    import _guard  # type: ignore[no-redef]
    import _safe_eval  # type: ignore[no-redef]
    from _xacro_dirname import with_dirname  # type: ignore[no-redef]
    from _xacro_find import PackageNotFoundError, find_package  # type: ignore[no-redef]

__all__ = ["LIMITS", "ORIGIN", "FileRefusal", "Sandbox", "main", "run", "set_limits"]

#: Attribute carrying an element's origin (``FILE_INDEX:LINE``) through the expansion.
ORIGIN = "mechscrew-origin"

#: Bounds of one expansion.
LIMITS = {
    "elements": 100_000,  # elements evaluated (macro bodies counted each time they expand)
    "moved": 100_000,  # elements moved into place by macro, block and include expansion
    "work": 50_000_000,  # minidom's sibling searches while nodes are moved (n² for n siblings)
    "files": 1_000,  # included and YAML files read
    "bytes": 64 * 1024 * 1024,  # bytes read from all files together
    "depth": 50,  # include nesting
    "output": 64 * 1024 * 1024,  # characters of the expanded document
}

Refused = _safe_eval.Refused


class FileRefusal(Refused):
    """A file that safe mode refuses to read (outside the folders, not regular, a DTD).

    Attributes:
        source: The file that includes the refused one, once known.
    """

    source: str | None = None


def set_limits(cpu_seconds: int, memory_bytes: int) -> None:
    """Limit this process: CPU time, address space, no core file, no file written, no fork."""
    import signal

    try:
        import resource
    except ImportError:  # not a POSIX system: the parent's wall-time limit still holds
        return

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a file write fails instead of killing us
    limits = [
        (resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 1)),
        (resource.RLIMIT_AS, (memory_bytes, memory_bytes)),
        (resource.RLIMIT_CORE, (0, 0)),
        (resource.RLIMIT_FSIZE, (0, 0)),
        (resource.RLIMIT_NPROC, (0, 0)),
    ]
    for which, value in limits:
        try:
            resource.setrlimit(which, value)
        except (ValueError, OSError):  # a limit the platform does not support
            continue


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
        self.roots = roots
        self.packages = dict(packages)
        self.package_path = package_path
        self.elements = 0
        self.moved = 0
        self.work = 0
        self.files = 0
        self.bytes = 0
        self.sources: list[str] = []  # files parsed, indexed by the origins
        self.frames: list[list[str | None]] = []  # per element being evaluated: its origin, its xacro child's
        self.failed_at: str | None = None  # origin of the element whose expansion failed
        import xacro
        import xacro.substitution_args as substitution

        self.xacro = xacro
        self.substitution = substitution
        self.functions = _safe_eval.safe_functions()
        load_yaml = _safe_eval.SafeFunction("load_yaml", self.load_yaml)
        # as in xacro: xacro.arg() gives the argument's text, $(eval arg()) its converted value
        raw_arg = _safe_eval.SafeFunction("arg", lambda name: xacro.substitution_args_context["arg"][name])
        arg = _safe_eval.SafeFunction("arg", lambda name: substitution.convert_value(
            xacro.substitution_args_context["arg"][name], "auto"))
        self.functions["load_yaml"] = load_yaml
        self.functions["xacro"] = _safe_eval.SafeNamespace("xacro", {"load_yaml": load_yaml, "arg": raw_arg})
        self.eval_functions = {k: v for k, v in _safe_eval.safe_functions().items() if k != "None"}
        self.eval_functions.update({"true": True, "false": False, "arg": arg})

    def current_file(self) -> str:
        """The file being expanded (the main file, an included file or a YAML file)."""
        stack = getattr(self.xacro, "filestack", None) or [self.main]
        return str(stack[-1] or self.main)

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

    # --- evaluation -------------------------------------------------------------------

    def _is_property(self, table: Any, name: str) -> bool:
        while isinstance(table, self.xacro.Table):
            if dict.__contains__(table, name):
                return True
            table = table.parent
        return False

    def safe_eval(self, expression: str, symbols: Any, local: Any = None) -> Any:
        """Replacement of ``xacro.safe_eval`` for ``${...}``."""

        def lookup(name: str) -> Any:
            if self._is_property(symbols, name):
                return symbols[name]
            if name in self.functions:
                return self.functions[name]
            if name == "python":
                raise Refused(expression, "uses python.*, which safe mode refuses")
            raise Refused(expression, f"uses the name {name!r}, which safe mode refuses (neither a property nor an "
                          "allowed function)")

        return self._evaluate(expression, f"${{{expression.strip()}}}", lookup)

    def eval_argument_expression(self, expression: str, context: dict[str, Any]) -> str:
        """Replacement of xacro's ``$(eval ...)`` evaluation."""
        arguments = context.get("arg", {})

        def lookup(name: str) -> Any:
            if name in self.eval_functions:
                return self.eval_functions[name]
            if name in arguments:
                return self.substitution.convert_value(arguments[name], "auto")
            raise Refused(expression, f"uses the name {name!r}, which safe mode refuses (neither an argument nor an "
                          "allowed function)")

        return str(self._evaluate(expression, f"$(eval {expression.strip()})", lookup))

    def _evaluate(self, expression: str, label: str, lookup: Callable[[str], Any]) -> Any:
        try:
            return _safe_eval.evaluate(expression, lookup, self.attribute, self.subscript)
        except Refused as refusal:
            raise Refused(label, refusal.reason, refusal.fix, refusal.hint, refusal.value) from None

    def attribute(self, value: Any, name: str) -> Any:
        """``value.name`` for property namespaces (their properties only) and YAML dictionaries."""
        if isinstance(value, self.xacro.Table | self.xacro.YamlDictWrapper):
            return self.subscript(value, name)
        raise Refused(name, f"accesses attribute {name!r} of a {type(value).__name__}, which safe mode refuses")

    def subscript(self, value: Any, key: Any) -> Any:
        """``value[key]``: a property namespace gives its properties only, never xacro's globals."""
        if isinstance(value, self.xacro.Table):
            if not (isinstance(key, str) and self._is_property(value, key)):
                raise Refused(str(key), f"{key!r} is not a property of this namespace")
            return value[key]
        if isinstance(value, self.xacro.YamlDictWrapper):
            return self.xacro.YamlListWrapper.wrap(dict.__getitem__(value, key))
        return value[key]

    def eval_text(self, original: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
        """Wrap ``xacro.eval_text``: bound the length of every evaluated value."""

        def wrapper(text: Any, symbols: Any) -> Any:
            result = original(text, symbols)
            if isinstance(result, str) and len(result) > _safe_eval.MAX_WEIGHT:
                shown = str(text)[:60]
                raise Refused(shown, f"expands to more than {_safe_eval.MAX_WEIGHT:,} characters",
                              "do not double properties into huge strings")
            return result

        return wrapper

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

    def eval_extension(self, original: Callable[[str], Any]) -> Callable[[str], Any]:
        """Wrap ``xacro.eval_extension``: refuse ``$(cwd)``."""

        def wrapper(text: str) -> Any:
            if text.strip() == "$(cwd)":
                raise Refused("$(cwd)", "reads the working directory, which safe mode refuses",
                              "use $(dirname) or a path relative to the file")
            return original(text)

        return wrapper

    @staticmethod
    def refuse_env(name: str, default: str = "") -> str:
        """Replacement of ``$(env NAME)`` and ``$(optenv NAME ...)``."""
        raise Refused(f"$(env {name})", "reads an environment variable, which safe mode refuses",
                      f"pass the value as a xacro argument ({name}:=VALUE)", "arg.env", name)

    def find(self, package: str) -> str:
        """Replacement of ``$(find PKG)``: only the folders the user gave."""
        try:
            return find_package(package, self.packages, self.package_path)
        except PackageNotFoundError as err:
            raise Refused(f"$(find {package})", "names a package mechscrew was not given",
                          f"give the folder of package {package} as a package path (or set ROS_PACKAGE_PATH)",
                          "package_path.find", package) from err

    # --- files --------------------------------------------------------------------------

    def read(self, name: str, what: str) -> bytes:
        """Read an included or YAML file under the allowed folders, within the bounds."""
        self.files += 1
        if self.files > LIMITS["files"]:
            raise FileRefusal(name, f"is file number {self.files}; at most {LIMITS['files']} files are read",
                          "include fewer files")
        try:
            data = _guard.read_confined(name, self.roots, LIMITS["bytes"], what)
        except _guard.MissingFile:
            raise
        except _guard.FileRefused as err:
            raise FileRefusal(name, err.reason, err.fix, err.hint) from None
        self.bytes += len(data)
        if self.bytes > LIMITS["bytes"]:
            raise FileRefusal(name, f"brings the files read to more than {LIMITS['bytes']} bytes", "include less")
        return data

    def glob(self, pattern: str) -> list[str]:
        """``glob.glob`` for ``xacro:include`` patterns: only under the allowed folders, bounded.

        The folders before the first wildcard must lie inside the allowed folders and no
        ``..`` may follow a wildcard (``s*/../../etc/*``), both decided on the pattern alone;
        then every match is tested on its resolved path (a link out): a pattern reaching
        outside is refused by its own text, never naming a match, whatever exists there.
        """
        import glob as _glob

        refusal = FileRefusal(pattern, "include pattern looks outside the allowed folders",
                              "keep included files under the model's folder, or allow a folder as a package path",
                              "package_path.allow")
        refusal.source = self.current_file()
        parts = pattern.split(os.sep)
        wild = next((i for i, part in enumerate(parts) if _glob.has_magic(part)), len(parts))
        folder = os.sep.join(parts[:wild]) if wild else "."
        if wild == len(parts):  # no wildcard: the file's own folder
            folder = os.path.dirname(pattern) or "."
        if ".." in parts[wild:] or _guard.confined(folder or os.sep, self.roots) is None:
            raise refusal
        matches = []
        for match in _glob.iglob(pattern):
            if _guard.confined(match, self.roots) is None:
                raise refusal
            matches.append(match)
            if len(matches) > LIMITS["files"]:
                raise FileRefusal(pattern, f"include pattern matches more than {LIMITS['files']} files",
                                  "include fewer files")
        return sorted(matches)

    def parse(self, original: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap ``xacro.parse``: confined, regular files only, DTDs refused by lxml."""

        def wrapper(inp: Any, filename: Any = None) -> Any:
            if inp is not None:
                return original(inp, filename)
            stack = self.xacro.filestack
            try:
                return confined(filename)
            except FileRefusal as refusal:
                if refusal.source is None and len(stack) >= 2:
                    refusal.source = str(stack[-2])  # xacro pushed the included file before parsing it
                raise

        def confined(filename: str) -> Any:
            from lxml import etree

            full = os.path.join(self.xacro.root_dir, filename)
            if len(self.xacro.filestack) > LIMITS["depth"]:
                raise FileRefusal(full, f"includes nest deeper than {LIMITS['depth']} files", "flatten the includes")
            try:
                data = self.read(full, "included file" if full != self.main else "file")
            except _guard.MissingFile as err:
                self.xacro.filestack.pop()
                error = FileNotFoundError(2, err.reason, full)
                raise self.xacro.XacroException(f"{err.reason}: {full}", exc=error) from None
            try:
                root = etree.fromstring(data, _guard.safe_parser())
            except etree.XMLSyntaxError as err:
                message = str(err.msg)
                if any(w in message.lower() for w in ("entity", "entities", "dtd", "doctype")):
                    raise FileRefusal(full, f"document declares a DTD or entities ({message})",
                                  "remove the DOCTYPE/ENTITY declarations") from None
                raise self.xacro.XacroException(f"malformed XML in {full} ({message})") from None
            try:
                _guard.refuse_dtd(root)
            except _guard.DtdRefused as err:
                raise FileRefusal(full, f"document declares a DTD or entities ({err.what}), which are never expanded",
                              "remove the DOCTYPE/ENTITY declarations and write the values out") from None
            return self.tagged_document(data, full)

        return wrapper

    def tagged_document(self, data: bytes, name: str) -> Any:
        """Parse a (checked) document with minidom, every element tagged with its origin."""
        from xml.dom import expatbuilder

        index = len(self.sources)
        self.sources.append(name)

        class Builder(expatbuilder.ExpatBuilderNS):
            """minidom's builder, tagging each element with the line expat is at (its start tag's)."""

            def start_element_handler(self, tag: str, attributes: Any) -> None:
                super().start_element_handler(tag, attributes)
                node: Any = self.curNode
                parser: Any = getattr(self, "_parser")  # noqa: B009 - the builder's expat parser
                node.setAttribute(ORIGIN, f"{index}:{parser.CurrentLineNumber}")

        return Builder().parseString(data)

    def load_yaml(self, filename: Any) -> Any:
        """``xacro.load_yaml`` under the allowed folders, alias bombs refused."""
        import yaml

        if not isinstance(filename, str):
            raise Refused(f"xacro.load_yaml({filename!r})", "needs a file name")
        full = self.xacro.abs_filename_spec(filename)
        for unit in self.xacro.ConstructUnits:
            yaml.SafeLoader.add_constructor(unit.value.tag, unit.constructor)
        label = f"xacro.load_yaml({filename!r})"
        try:
            data = self.read(full, "YAML file")
        except _guard.MissingFile as err:
            raise Refused(label, err.reason, "give a YAML file next to the model") from None
        self.xacro.filestack.append(full)
        try:
            document = yaml.safe_load(data)
        finally:
            self.xacro.filestack.pop()
        if _safe_eval.weight(document) > _safe_eval.MAX_WEIGHT:
            raise Refused(label, f"expands to more than {_safe_eval.MAX_WEIGHT:,} items (a YAML alias bomb?)",
                          "write the YAML out without nested aliases")
        return self.xacro.YamlListWrapper.wrap(document)

    def install(self) -> None:
        """Patch the xacro module (this process only)."""
        x, s = self.xacro, self.substitution
        x.safe_eval = self.safe_eval
        x.eval_text = self.eval_text(x.eval_text)
        x.eval_all = self.eval_all(x.eval_all)
        x.check_attrs = self.check_attrs(x.check_attrs)
        x.handle_macro_call = self.handle_macro_call(x.handle_macro_call)
        x.eval_extension = self.eval_extension(with_dirname(x, x.eval_extension))
        x.replace_node = self.replace_node(x.replace_node)
        x.glob = types.SimpleNamespace(glob=self.glob)  # xacro calls glob.glob(pattern) for its includes
        x.parse = self.parse(x.parse)
        x.load_yaml = self.load_yaml
        s._eval = self.eval_argument_expression
        s._eval_env = self.refuse_env
        s._eval_optenv = self.refuse_env
        s._eval_find = self.find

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
