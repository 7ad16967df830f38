"""Files written for the user (``suggest --write DIR``): inside DIR, never over a file by surprise.

File names come from a sanitised stem (``[A-Za-z0-9_.-]``, at most 64 characters, no
leading dot), never from a robot name as it stands, so ``<robot name="../escaped">`` or an
absolute path stays in DIR. Every target is checked before anything is written: it must
resolve inside DIR, must not be a symbolic link (not even one pointing back inside) and
must not exist unless ``force`` is given. Each file is written to a temporary file in
DIR and linked into place, so a failure leaves no half-written file.
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Sequence
from pathlib import Path

from .exceptions import OutputError

__all__ = ["MAX_STEM", "plan", "safe_stem", "write_all"]

#: Longest file-name stem written [characters].
MAX_STEM = 64
_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]")


def safe_stem(name: str, fallback: str = "model") -> str:
    """A file-name stem from a robot name: ``[A-Za-z0-9_.-]`` only, no leading dot, bounded."""
    stem = _UNSAFE.sub("_", name).lstrip(".")[:MAX_STEM].rstrip(".")
    return stem or fallback


def plan(directory: str | Path, names: Sequence[str], force: bool = False) -> list[Path]:
    """Check the targets of a write before anything is written.

    Args:
        directory: Folder written into (created if missing; its parent must exist).
        names: File names (already sanitised: checked again here).
        force: Allow replacing existing regular files.

    Returns:
        The target paths, inside the resolved ``directory``.

    Raises:
        OutputError: A name is not a plain file name, a target is a symbolic link or not
            a regular file, exists without ``force``, or the folder cannot be made.
    """
    folder = Path(directory)
    try:
        folder.mkdir(exist_ok=True)  # the folder, never its parents: a mistyped path is not made silently
        base = folder.resolve(strict=True)
    except OSError as err:
        raise OutputError(str(directory), f"cannot make the folder ({err.strerror or err})",
                          "give a writable folder to --write") from err
    if not base.is_dir():
        raise OutputError(str(directory), "is not a folder", "give a folder to --write")
    targets = []
    for name in names:
        if name != safe_stem(name) or name in (".", ".."):
            raise OutputError(str(folder / name), "is not a plain file name", "report this: names are sanitised")
        target = base / name
        if target.parent != base:
            raise OutputError(str(target), f"is outside {base}", "report this: names are sanitised")
        try:
            info = os.lstat(target)
        except FileNotFoundError:
            targets.append(target)
            continue
        except OSError as err:
            raise OutputError(str(target), f"cannot be checked ({err.strerror or err})",
                              "give a writable folder to --write") from err
        if stat.S_ISLNK(info.st_mode):
            raise OutputError(str(target), "is a symbolic link, which mechscrew never writes through",
                              "remove the link or write into another folder")
        if not stat.S_ISREG(info.st_mode):
            raise OutputError(str(target), "exists and is not a regular file", "write into another folder")
        if not force:
            raise OutputError(str(target), "exists", "pass --force to overwrite, or write into another folder")
        targets.append(target)
    return targets


def write_all(files: Sequence[tuple[Path, str]], force: bool = False) -> None:
    """Write planned files: each to a temporary file in its folder, then linked into place.

    Raises:
        OutputError: A file cannot be written; files already in place stay complete.
    """
    for target, text in files:
        temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        try:
            fd = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o644)
            try:
                with os.fdopen(fd, "w", encoding="utf-8") as handle:
                    handle.write(text)
            except BaseException:
                os.unlink(temporary)
                raise
            try:
                if force:
                    os.replace(temporary, target)  # replaces a file (or a link itself), never follows one
                else:
                    os.link(temporary, target)  # fails if the target appeared meanwhile
            finally:
                if temporary.exists():
                    os.unlink(temporary)
        except FileExistsError as err:
            raise OutputError(str(target), "exists", "pass --force to overwrite, or write into another folder") \
                from err
        except OSError as err:
            raise OutputError(str(target), f"cannot be written ({err.strerror or err})",
                              "give a writable folder to --write") from err
