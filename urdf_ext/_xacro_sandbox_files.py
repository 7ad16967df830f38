"""The xacro sandbox's file access: included and YAML files under the allowed folders only.

:class:`ConfinedFiles` holds the replacements of xacro's file access that
:class:`urdf_ext._xacro_sandbox.Sandbox` installs: every file is read through
:func:`urdf_ext._guard.read_confined` (regular files under the allowed folders, bounded
in number and bytes), ``xacro:include`` patterns are confined by their own text, included
documents declaring a DTD are refused, YAML alias bombs are refused by their expanded
size, and every parsed element is tagged with its origin (:data:`ORIGIN`). Imported by
the sandbox script as a sibling module: only the standard library, lxml and PyYAML are
imported here, and xacro is given by the caller.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

try:
    from . import _guard, _safe_eval
    from ._xacro_sandbox_limits import LIMITS, FileRefusal, Refused
except ImportError:  # imported by the sandbox script, which put this folder on sys.path
    import _guard  # type: ignore[no-redef]
    import _safe_eval  # type: ignore[no-redef]
    from _xacro_sandbox_limits import LIMITS, FileRefusal, Refused  # type: ignore[no-redef]

__all__ = ["ORIGIN", "ConfinedFiles"]

#: Attribute carrying an element's origin (``FILE_INDEX:LINE``) through the expansion.
ORIGIN = "mechscrew-origin"


class ConfinedFiles:
    """xacro's file access, confined to folders and bounded (counts kept per expansion).

    Args:
        xacro: The xacro module.
        main: The xacro file expanded (absolute).
        roots: Folders files may be read from.

    Attributes:
        files: Files read so far.
        bytes: Bytes read so far, all files together.
        sources: Files parsed, indexed by the origins (``FILE_INDEX:LINE``).
    """

    def __init__(self, xacro: Any, main: str, roots: list[str]) -> None:
        self.xacro = xacro
        self.main = main
        self.roots = roots
        self.files = 0
        self.bytes = 0
        self.sources: list[str] = []

    def current_file(self) -> str:
        """The file being expanded (the main file, an included file or a YAML file)."""
        stack = getattr(self.xacro, "filestack", None) or [self.main]
        return str(stack[-1] or self.main)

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
