"""How files are named to the user: never by the absolute path of the machine mechscrew runs on.

A model given as a path keeps the path as the user gave it (an absolute one too). A model given by name is
``model:NAME`` (bundled) or ``robot:NAME`` (example-robot-data); the other files of
those libraries are ``model:RELATIVE`` and ``example-robot-data:RELATIVE``. Any other
absolute path in a message is made relative to the working folder, to the folder the
user named (a model's folder, a ``--package-path``), or starts at ``~`` for the home
folder; the Python environment's own folders become ``site-packages:`` and ``python:``.

:func:`scrub` applies these names to any text (a warning, an error, a report); the
command line passes everything it prints through it. The paths and folders the user wrote
are those of an explicit :class:`Naming`, one for each run: nothing is kept between runs.
"""

from __future__ import annotations

import os
import re
import site
import sys
from collections.abc import Iterator
from contextlib import suppress
from functools import lru_cache
from pathlib import Path

__all__ = ["Naming", "scrub"]

#: At most this many paths and folders are remembered by one :class:`Naming`.
_MAX_ALIASES = 256
#: A character that may continue a path: a file name shown ends before any other.
_PATH_CHAR = r"[\w.+~@%=/-]"


class Naming:
    """The paths and folders the user wrote in one run (a command line, a check), shown as written.

    Nothing is remembered between runs: whoever names files to the user (the command line, for
    everything it prints) makes one and passes it where models are read
    (:func:`mechscrew.load`'s ``naming``), which adds the files the user gave.
    """

    def __init__(self) -> None:
        #: Absolute paths the user wrote themselves, shown as written.
        self.kept: dict[str, None] = {}
        #: Folders the user named (resolved → as given), most recent last; bounded.
        self.aliases: dict[str, str] = {}

    def keep(self, given: str) -> None:
        """Show the absolute path ``given``, which the user wrote, as written (not as ``model:NAME`` or relative)."""
        if Path(given).is_absolute() and len(given) > 1:
            if len(self.kept) >= _MAX_ALIASES:
                self.kept.pop(next(iter(self.kept)))
            self.kept[given] = None

    def alias(self, folder: str | Path, given: str) -> None:
        """Name the folder ``folder`` (any form) as ``given`` (the user's own spelling) in messages."""
        resolved = _real(folder)
        if resolved is None or given in ("", "."):
            return
        if len(self.aliases) >= _MAX_ALIASES:
            self.aliases.pop(next(iter(self.aliases)))
        self.aliases[resolved] = given.rstrip("/") or "/"

    def given_file(self, path: str | Path, given: str) -> None:
        """The user gave the file ``path`` as ``given``: show it, and files beside it, their way."""
        self.keep(given)
        self.alias(Path(path).parent, str(Path(given).parent))

    def scrub(self, text: str) -> str:
        """:func:`scrub` with this run's names."""
        return scrub(text, self)


def _real(path: str | Path) -> str | None:
    try:
        return str(Path(path).resolve())
    except (OSError, RuntimeError):
        return None


@lru_cache(maxsize=1)
def _libraries() -> tuple[tuple[str, str, bool], ...]:
    """(absolute, shown, is a folder) of the bundled models and example-robot-data's robots."""
    from mechscrew.io.registry import bundled_models, installed_robots, models_dir, robots_dir

    out: list[tuple[str, str, bool]] = []
    for name, path in bundled_models().items():
        out += [(str(path), f"model:{name}", False), (str(path.resolve()), f"model:{name}", False)]
    for name, (_, path) in installed_robots().items():
        out += [(str(path), f"robot:{name}", False), (str(path.resolve()), f"robot:{name}", False)]
    for folder, shown_as in ((models_dir(), "model:"), (robots_dir(), "example-robot-data:")):
        if folder is not None:
            out += [(str(folder), shown_as, True), (str(folder.resolve()), shown_as, True)]
    return tuple(out)


def _environment() -> Iterator[tuple[str, str, bool]]:
    with suppress(AttributeError):
        for folder in site.getsitepackages() + [site.getusersitepackages()]:
            yield folder, "site-packages:", True
    for folder in {sys.prefix, sys.base_prefix, sys.exec_prefix}:
        yield folder, "python:", True


def _table(naming: Naming | None) -> list[tuple[str, str, bool]]:
    rows = list(_libraries())
    if naming is not None:
        rows += [(given, given, False) for given in naming.kept]  # after the libraries: the user's spelling wins
        rows += [(folder, given, True) for folder, given in naming.aliases.items()]
    rows += list(_environment())
    with suppress(OSError):
        cwd = os.getcwd()
        rows.append((cwd, "", True))
        logical = os.environ.get("PWD")
        if logical and logical != cwd and _real(logical) == cwd:
            rows.append((logical, "", True))
    home = os.path.expanduser("~")
    if home not in ("", "/", "~"):
        rows.append((home, "~", True))
    return [(p.rstrip("/"), s, d) for p, s, d in rows if len(p.rstrip("/")) > 1]


def _join(prefix: str, rest: str) -> str:
    """``prefix`` + ``rest`` where ``rest`` starts with the separator (or is empty)."""
    if not rest:
        return prefix + "." if not prefix or prefix.endswith(":") else prefix
    if not prefix:
        return rest[1:]
    if prefix.endswith(":"):
        return prefix + rest[1:]
    return prefix + rest


def scrub(text: str, naming: Naming | None = None) -> str:
    """``text`` with every absolute path of this machine given its user-facing name (with the
    paths and folders the user wrote in ``naming``)."""
    if "/" not in text:
        return text
    pattern, exact, folders = _compiled(tuple(_table(naming)))

    def name(match: re.Match[str]) -> str:
        head, rest = match.group(1), match.group(2)
        if head in exact and not rest:
            return exact[head]
        if head in folders:
            return _join(folders[head], rest)
        return match.group(0)

    return pattern.sub(name, text)


@lru_cache(maxsize=8)
def _compiled(rows: tuple[tuple[str, str, bool], ...]) -> tuple[re.Pattern[str], dict[str, str], dict[str, str]]:
    exact = {p: s for p, s, d in rows if not d}
    folders: dict[str, str] = {}
    for p, s, d in rows:
        if d:
            folders.setdefault(p, s)
    keys = sorted(set(exact) | set(folders), key=len, reverse=True) or ["\0"]
    alternatives = "|".join(map(re.escape, keys))
    # A name ends before any character a path may hold, or before a full stop that ends a sentence.
    # Nor after "<": a closing tag (</code>) is no path, whatever the working folder is called.
    pattern = re.compile(rf"(?<!{_PATH_CHAR})(?<!<)({alternatives})((?:/{_PATH_CHAR}*)?)(?![\w+~@%=/-])(?!\.\w)")
    return pattern, exact, folders
