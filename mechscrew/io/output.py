"""Files written for the user: never through a symbolic link, never half-written.

Every file mechscrew writes (``view -o``, ``check --html``, ``sweep --plot``, ``map -o`` and
``--plot``, ``suggest --write``) goes through this module:

- :func:`writable` refuses a target before any work: a symbolic link (even a dangling one,
  even one pointing back into the folder: a link is never written through), a folder or
  another file that is not a regular file, a folder that does not exist or is not writable;
- :func:`write_text` and :func:`write_with` write to a temporary file in the target's
  folder and move it into place with :func:`replace` (``os.replace``, which replaces a
  name and never follows a link), so an interrupted run (SIGTERM, a full disk) leaves the
  old file as it was and no partial file.

``suggest --write DIR`` names its files from a sanitised stem (``[A-Za-z0-9_.-]``, at most
64 characters, no leading dot), never from a robot name as it stands, so
``<robot name="../escaped">`` or an absolute path stays in DIR (:func:`plan`); a target
must resolve inside DIR and must not exist unless ``force`` is given (:func:`write_all`).
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import stat
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import BinaryIO

from mechscrew.exceptions import OutputError

__all__ = ["MAX_STEM", "plan", "replace", "safe_stem", "writable", "write_all", "write_text", "write_with"]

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
                          "give a writable folder", hint="write.writable") from err
    if not base.is_dir():
        raise OutputError(str(directory), "is not a folder", "give a folder", hint="write.folder")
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
                              "give a writable folder", hint="write.writable") from err
        if stat.S_ISLNK(info.st_mode):
            raise _link(str(target))
        if not stat.S_ISREG(info.st_mode):
            raise OutputError(str(target), "exists and is not a regular file", "write into another folder")
        if not force:
            raise OutputError(str(target), "exists", "pass force=True to overwrite, or write into another folder",
                              hint="write.force")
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
                    replace(temporary, target)  # replaces a file, never follows (nor replaces) a link
                else:
                    os.link(temporary, target)  # fails if the target appeared meanwhile
            finally:
                if temporary.exists():
                    os.unlink(temporary)
        except FileExistsError as err:
            raise OutputError(str(target), "exists", "pass force=True to overwrite, or write into another folder",
                              hint="write.force") \
                from err
        except OSError as err:
            raise OutputError(str(target), f"cannot be written ({err.strerror or err})",
                              "give a writable folder", hint="write.writable") from err


def _link(shown: str) -> OutputError:
    return OutputError(shown, "is a symbolic link, which mechscrew never writes through",
                       "remove the link or write to another file")


def writable(path: str | Path, option: str = "") -> Path:
    """Refuse, before any work, an output file that would be written through a link or not at all.

    Args:
        path: The file to write, as the user gave it.
        option: The option that named it (``--plot``), shown first in the message.

    Returns:
        ``path`` as a :class:`~pathlib.Path`.

    Raises:
        OutputError: ``path`` is a symbolic link (even a dangling one), a folder or not a
            regular file, or its folder does not exist or is not writable.
    """
    target = Path(path)
    shown = f"{option} {path}" if option else str(path)
    try:
        info: os.stat_result | None = os.lstat(target)
    except FileNotFoundError:
        info = None
    except OSError as err:
        raise OutputError(shown, f"cannot be checked ({err.strerror or err})", "give a file in an existing folder") \
            from err
    if info is not None and stat.S_ISLNK(info.st_mode):
        raise _link(shown)
    if info is not None and not stat.S_ISREG(info.st_mode):
        raise OutputError(shown, "cannot be written there (a directory, or not a regular file)",
                          "give a file in an existing folder")
    folder = target.parent
    if not folder.is_dir():
        raise OutputError(shown, "cannot be written there (its folder does not exist)",
                          "give a file in an existing folder")
    if not os.access(folder, os.W_OK | os.X_OK) or (info is not None and not os.access(target, os.W_OK)):
        raise OutputError(shown, "cannot be written (no permission)", "give a file in a writable folder")
    return target


def replace(partial: str | Path, target: str | Path) -> None:
    """Move a complete file into place: ``os.replace``, after checking ``target`` is no link.

    Raises:
        OutputError: ``target`` is a symbolic link, or the move fails.
    """
    with contextlib.suppress(FileNotFoundError):
        if stat.S_ISLNK(os.lstat(target).st_mode):
            raise _link(str(target))
    try:
        os.replace(partial, target)  # replaces the name: never follows a link made meanwhile
    except OSError as err:
        raise OutputError(str(target), f"cannot be written ({err.strerror or err})",
                          "give a file in an existing, writable folder") from err


def write_with(path: str | Path, writer: Callable[[BinaryIO], None], option: str = "") -> None:
    """Write a file through ``writer`` (given the open temporary file), then move it into place.

    The temporary file is made in the target's folder (``O_EXCL``, never through a link)
    and removed if ``writer`` fails or the run is interrupted: the old file, if any, stays
    whole until the new one replaces it.

    Raises:
        OutputError: The target is refused (:func:`writable`) or cannot be written.
    """
    target = writable(path, option)
    shown = f"{option} {path}" if option else str(path)
    try:
        fd, name = _temporary(target)
    except OSError as err:
        raise OutputError(shown, f"cannot be written ({err.strerror or err})",
                          "give a file in an existing, writable folder") from err
    try:
        with os.fdopen(fd, "wb") as handle:
            writer(handle)
            handle.flush()
            os.fsync(handle.fileno())
        replace(name, target)
    except OSError as err:
        raise OutputError(shown, f"cannot be written ({err.strerror or err})",
                          "give a file in an existing, writable folder") from err
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(name)


def write_text(path: str | Path, text: str, option: str = "") -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (:func:`write_with`).

    Raises:
        OutputError: The target is refused or cannot be written.
    """
    data = text.encode("utf-8")

    def dump(handle: BinaryIO) -> None:
        handle.write(data)

    write_with(path, dump, option)


def _temporary(target: Path) -> tuple[int, str]:
    """A new file beside ``target``, open for writing: ``O_EXCL`` and ``O_NOFOLLOW`` (never a
    link, never a file that exists), mode 0666 less the umask, as an ordinary file is made."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        name = str(target.with_name(f".{target.name[:64]}.{secrets.token_hex(6)}.tmp"))
        try:
            return os.open(name, flags, 0o666), name
        except FileExistsError:
            continue
    raise FileExistsError(17, "no free temporary name", str(target.parent))
