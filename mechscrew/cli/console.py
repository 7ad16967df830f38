"""What the command line prints: results after the run's warnings, each warning once, files named the user's way.

Everything printed names files as the user gave them (``robot:NAME``, ``model:NAME``), never by
this machine's absolute paths (:class:`Scrubbed`, over :mod:`mechscrew.io.names`).
"""

from __future__ import annotations

import argparse
import io
import os
import sys
from typing import TYPE_CHECKING, TextIO

from mechscrew.exceptions import MechscrewError
from mechscrew.io import names
from mechscrew.io.text import escape_controls

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["BadInputError", "Scrubbed", "closed_stdout", "emit", "emit_warnings", "naming", "note", "start_run",
           "warn", "warning"]


class BadInputError(MechscrewError):
    """A bad option value: one line, exit code 2."""


#: Warnings of this run, each distinct one once, in order; printed with the result (:func:`emit`),
#: never beside the one line of an error.
_WARNED: dict[str, bool] = {}
#: How this run names files: the paths and folders the user wrote on its command line.
_NAMING = [names.Naming()]


def start_run() -> None:
    """A new run: no warning printed or pending, no file named yet."""
    _WARNED.clear()
    _NAMING[0] = names.Naming()


def naming() -> names.Naming:
    """How this run names files (what it prints, and the models it reads, are named so)."""
    return _NAMING[0]


def warning(text: str) -> None:
    """Print ``text`` as a warning with the next result (once)."""
    _WARNED.setdefault(f"mechscrew: warning: {escape_controls(text)}", False)


def warn(model: ClosedLoopModel) -> None:
    """The model's warnings, each once, with the next result."""
    for item in model.warnings:
        warning(str(item))


def emit_warnings() -> None:
    """Print the warnings not yet printed (stderr)."""
    for line, shown in _WARNED.items():
        if not shown:
            print(line, file=sys.stderr)
            _WARNED[line] = True


def shows_progress(args: argparse.Namespace) -> bool:
    """Whether a command draws progress bars: with text output (the bar itself is drawn only on a
    terminal, :func:`mechscrew.io.progress.progress_bar`)."""
    return getattr(args, "format", "text") == "text"


def emit(text: str, end: str = "\n", file: TextIO | None = None) -> None:
    """Print a result (stdout, or ``file``), after the warnings not yet printed (stderr)."""
    emit_warnings()
    print(text, end=end, file=file or sys.stdout, flush=file is not None)


def note(text: str) -> None:
    """One ``mechscrew: note:`` line on stderr."""
    print(f"mechscrew: note: {escape_controls(text)}", file=sys.stderr)


class Scrubbed(io.TextIOBase):
    """A text stream that names files the user's way (see :mod:`mechscrew.io.names`) before writing."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:  # type: ignore[override]
        self._stream.write(naming().scrub(text))
        return len(text)

    def flush(self) -> None:
        self._stream.flush()  # a closed pipe raises here, at the latest

    def isatty(self) -> bool:
        return bool(getattr(self._stream, "isatty", lambda: False)())

    def fileno(self) -> int:
        return int(self._stream.fileno())

    @property
    def encoding(self) -> str:  # type: ignore[override]
        return str(getattr(self._stream, "encoding", "utf-8"))


def closed_stdout() -> int:
    """Standard output was closed early (``| head``): stop quietly, with nothing left to flush."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.__stdout__.fileno() if sys.__stdout__ is not None else 1)
    except (OSError, ValueError):
        pass
    return 141
