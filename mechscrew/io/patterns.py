"""Glob patterns for model files, bounded: the one place mechscrew expands them.

Python's :func:`glob.glob` follows symbolic links to folders under ``**``, so a
repository holding ``robots/x -> .`` makes ``robots/**/*.urdf`` match without end
(256,000 matches in 20 s, memory growing). :func:`matches` gives the same answers as
``glob.glob(pattern, root_dir=root, recursive=True)`` on a tree without links, and:

- never enters a folder that is a symbolic link reached through a wildcard (``*``, ``?``,
  ``[…]``, ``**``); a link written out in the pattern is followed, as written;
- enters each real folder once for each part of the pattern;
- stops with one :class:`~mechscrew.exceptions.PatternError` past :data:`MAX_MATCHES`
  matches or :data:`MAX_FOLDERS` folders visited.

Hidden names (a leading ``.``) match only a pattern part that starts with ``.``, as in
:mod:`glob`.
"""

from __future__ import annotations

import fnmatch
import glob
import os
from pathlib import Path

from mechscrew.exceptions import PatternError

__all__ = ["MAX_FOLDERS", "MAX_MATCHES", "is_pattern", "matches"]

#: Most files a pattern may match.
MAX_MATCHES = 10_000
#: Most folders a pattern may make mechscrew list.
MAX_FOLDERS = 100_000


def is_pattern(text: str) -> bool:
    """Whether ``text`` holds glob wildcards (``*``, ``?``, ``[``)."""
    return glob.has_magic(text)


class _Walk:
    """The state of one expansion: folders seen, matches found."""

    def __init__(self, pattern: str, parts: list[str]) -> None:
        self.pattern = pattern
        self.parts = parts
        self.found: set[str] = set()
        self.seen: set[tuple[int, int, int]] = set()
        self.folders = 0

    def match(self, shown: str) -> None:
        self.found.add(shown)
        if len(self.found) > MAX_MATCHES:
            raise PatternError(self.pattern, f"matches more than {MAX_MATCHES:,} files",
                               "narrow the pattern, or split it into several")

    def entries(self, folder: str, index: int) -> list[os.DirEntry[str]]:
        """The entries of a real folder, once per pattern part (``[]`` when seen or unreadable)."""
        try:
            info = os.stat(folder)
        except OSError:
            return []
        key = (info.st_dev, info.st_ino, index)
        if key in self.seen:
            return []
        self.seen.add(key)
        self.folders += 1
        if self.folders > MAX_FOLDERS:
            raise PatternError(self.pattern, f"makes mechscrew list more than {MAX_FOLDERS:,} folders",
                               "start the pattern in the folder that holds the models")
        try:
            with os.scandir(folder) as listing:
                return list(listing)
        except OSError:
            return []


def _hidden(name: str, part: str) -> bool:
    return name.startswith(".") and not part.startswith(".")


def _is_folder(entry: os.DirEntry[str]) -> bool:
    """A real folder: never a symbolic link to one."""
    try:
        return entry.is_dir(follow_symlinks=False)
    except OSError:
        return False


def _join(shown: str, name: str) -> str:
    return os.path.join(shown, name) if shown else name


def matches(pattern: str, root: Path | None = None) -> list[str]:
    """The paths matching a glob pattern, sorted (``**`` recursive, links to folders not entered).

    Args:
        pattern: The pattern, relative to ``root`` or absolute.
        root: Folder relative patterns are taken from (default: the current one);
            matches are given relative to it, as the pattern wrote them.

    Raises:
        PatternError: More than :data:`MAX_MATCHES` matches or :data:`MAX_FOLDERS` folders.
    """
    base = str(root) if root is not None else os.curdir
    absolute = os.path.isabs(pattern)
    parts = [p for p in pattern.split("/") if p]
    walk = _Walk(pattern, parts)
    # (folder listed, the path as shown, the pattern part it is matched against, whether a ``**`` starts there)
    stack: list[tuple[str, str, int, bool]] = [(os.sep if absolute else base, os.sep if absolute else "", 0, True)]
    while stack:
        folder, shown, index, fresh = stack.pop()
        if index == len(parts):
            if shown:
                walk.match(shown)
            continue
        part, last = parts[index], index == len(parts) - 1
        if part == "**":
            if not last:
                stack.append((folder, shown, index + 1, True))  # no folder at all
            elif fresh and shown:
                walk.match(os.path.join(shown, ""))  # as glob gives it: "robots/" for "robots/**"
            for entry in walk.entries(folder, index):
                if _hidden(entry.name, part):
                    continue
                if last:
                    walk.match(_join(shown, entry.name))
                if _is_folder(entry):
                    stack.append((entry.path, _join(shown, entry.name), index, False))
        elif is_pattern(part):
            for entry in walk.entries(folder, index):
                if _hidden(entry.name, part) or not fnmatch.fnmatch(entry.name, part):
                    continue
                if last:
                    walk.match(_join(shown, entry.name))
                elif _is_folder(entry):
                    stack.append((entry.path, _join(shown, entry.name), index + 1, True))
        else:
            path = os.path.join(folder, part)
            if last:
                if os.path.lexists(path):
                    walk.match(_join(shown, part))
            elif os.path.isdir(path):
                stack.append((path, _join(shown, part), index + 1, True))
    return sorted(walk.found)
