"""Guards shared by every reader and by the xacro sandbox: confined file reads, DTD refusal.

* :func:`read_confined` reads a file only when it resolves (symbolic links followed)
  inside one of the allowed folders and is a regular file: never a FIFO (which would
  block), a device or a directory.
* :func:`confined` is the one test of a path found by a search (an include's candidates,
  a mesh's package folders, a glob's matches): a path that resolves outside the allowed
  folders is *never looked at*, so a missing file and an existing one outside get the same
  answer, and no message names where a path outside resolves (nothing is learnt of the
  files outside the allowed folders).
* :func:`refuse_dtd` decides on a *parsed* document, whatever its encoding (UTF-16
  included), whether it declares a DTD or holds entity references: such documents are
  refused, because libxml2 expands internal entities in attribute values even when
  entity resolution is off.

Standard library and lxml only: the xacro sandbox process imports this module without
the rest of :mod:`urdf_ext`.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Sequence
from pathlib import Path

from lxml import etree

__all__ = ["DtdRefused", "FileRefused", "MissingFile", "confined", "inside", "read_confined", "refuse_dtd",
           "safe_parser"]


class FileRefused(Exception):  # noqa: N818 - a refusal
    """A file outside the allowed folders, not a regular file, or too large.

    Attributes:
        path: The file asked for.
        reason: Why it is refused.
        fix: What to do instead.
        hint: Which fix it is (:attr:`~urdf_ext.DescriptionError.hint`), or ``""``.
    """

    def __init__(self, path: str, reason: str, fix: str, hint: str = "") -> None:
        self.path = path
        self.reason = reason
        self.fix = fix
        self.hint = hint
        super().__init__(f"{path}: {reason}; {fix}")


class MissingFile(FileRefused):
    """The file does not exist (inside the allowed folders)."""


class DtdRefused(Exception):  # noqa: N818 - a refusal
    """A parsed document declares a DTD or holds entity references.

    Attributes:
        what: ``"<!DOCTYPE>"`` or ``"entity reference &name;"``.
        line: Line of the offending node, when known.
    """

    def __init__(self, what: str, line: int | None) -> None:
        self.what = what
        self.line = line
        super().__init__(what)


def safe_parser() -> etree.XMLParser:
    """An lxml parser that never loads a DTD, resolves entities or touches the network."""
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=False, remove_comments=False, recover=False,
    )


def refuse_dtd(root: etree._Element) -> None:
    """Refuse a parsed document that declares a DTD or holds entity references.

    Raises:
        DtdRefused: The document has a DOCTYPE (internal or external subset) or an
            entity node.
    """
    docinfo = root.getroottree().docinfo
    if docinfo.internalDTD is not None or docinfo.externalDTD is not None or docinfo.doctype \
            or docinfo.system_url or docinfo.public_id:
        raise DtdRefused("<!DOCTYPE>", None)
    for node in root.iter(etree.Entity):
        raise DtdRefused(f"entity reference {node.text}", node.sourceline)


def inside(path: Path, roots: Sequence[str | Path]) -> bool:
    """Whether ``path`` (already resolved) lies in one of ``roots`` (resolved here)."""
    for root in roots:
        base = Path(root).resolve()
        if path == base or base in path.parents:
            return True
    return False


def confined(path: str | Path, roots: Sequence[str | Path]) -> Path | None:
    """``path`` resolved (symbolic links followed) when it lies inside one of ``roots``, else ``None``.

    Decided on the path alone, whether or not the file exists: test a candidate with this
    before asking whether it exists, so that nothing outside the allowed folders is probed.
    """
    resolved = Path(os.path.abspath(str(path))).resolve()
    return resolved if inside(resolved, roots) else None


def read_confined(name: str | Path, roots: Sequence[str | Path], max_bytes: int, what: str = "file") -> bytes:
    """Read a regular file that resolves inside one of ``roots``.

    Args:
        name: The file (absolute, or relative to the working directory).
        roots: Folders the file may be in (symbolic links are followed before the check).
        max_bytes: Largest size read [bytes].
        what: What the file is, for messages (``"included file"``).

    Raises:
        MissingFile: The file does not exist (or cannot be opened).
        FileRefused: It resolves outside ``roots``, is not a regular file, or is larger
            than ``max_bytes``.
    """
    text = str(name)
    found = confined(text, roots)
    if found is None:  # decided on the path alone: the same answer whether the file exists or not
        shown = ", ".join(str(Path(r)) for r in roots) or "none"
        raise FileRefused(text, f"{what} resolves outside the allowed folders ({shown})",
                          "keep included files under the model's folder, or allow a folder as a package path",
                          "package_path.allow")
    resolved = found
    try:
        info = os.stat(resolved)
    except OSError as err:
        raise MissingFile(text, f"{what} cannot be read ({err.strerror})", "check the path") from err
    if not stat.S_ISREG(info.st_mode):
        raise FileRefused(text, f"{what} is not a regular file (a FIFO, device or directory)",
                          "include regular files only")
    try:
        fd = os.open(resolved, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as err:
        raise MissingFile(text, f"{what} cannot be read ({err.strerror})", "check the path") from err
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise FileRefused(text, f"{what} is not a regular file (a FIFO, device or directory)",
                              "include regular files only")
        if info.st_size > max_bytes:
            raise FileRefused(text, f"{what} has {info.st_size} bytes, more than the limit of {max_bytes}",
                              "split or shorten the file")
        chunks, size = [], 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > max_bytes:
                raise FileRefused(text, f"{what} is larger than the limit of {max_bytes} bytes",
                                  "split or shorten the file")
            chunks.append(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)
