"""What native parsers print: urdfdom (inside Pinocchio's URDF builder) writes its errors
and warnings on the C-level stderr, where Python cannot catch them.

:func:`captured_stderr` redirects file descriptor 2 to a temporary file around a native
call (``os.dup2``), so nothing leaks to the terminal; :func:`urdfdom_error` turns the
first error urdfdom reported into one :class:`DescriptionError` naming the link or joint
it was about, and :func:`urdfdom_warnings` keeps its warnings as remarks.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping

from lxml import etree

from ._xml import local_name
from .exceptions import DescriptionError

__all__ = ["captured_stderr", "quiet_stderr", "urdfdom_error", "urdfdom_messages", "urdfdom_warnings"]

_LEVEL = re.compile(r"^\s*(Error|Warning|Warn|Info|Debug):\s*(.*)$")
_NAMED = re.compile(r"\b(Link|link|Joint|joint)\s*\[([^\]]*)\]|\b(link|joint)\s+'([^']*)'")


@contextlib.contextmanager
def captured_stderr() -> Iterator[Callable[[], str]]:
    """Send what native code writes on fd 2 to a temporary file while the block runs.

    Yields:
        A function returning the captured text (complete once the block has exited).
    """
    sys.stderr.flush()
    saved = os.dup(2)
    text: list[str] = []
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lambda: "".join(text)
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text.append(sink.read(1 << 20).decode("utf-8", "replace"))


def _messages(text: str, levels: tuple[str, ...]) -> list[str]:
    out = []
    for line in text.splitlines():
        match = _LEVEL.match(line)
        if match and match.group(1) in levels and match.group(2).strip():
            out.append(" ".join(match.group(2).split()))
    return out


def urdfdom_error(
    text: str, path: str, lines: Mapping[str, int | None], fallback: str, fallback_line: int | None,
    failure: str | None = None,
) -> DescriptionError | None:
    """The error urdfdom printed (or ``failure``, the exception text), as one description error.

    Args:
        text: What the native call wrote on stderr.
        path: File name for the message.
        lines: ``"link NAME"`` / ``"joint NAME"`` → source line, to name the element.
        fallback: Element named when the message names none (``<robot>``).
        fallback_line: Its line.
        failure: First line of the exception the builder raised, if it raised.

    Returns:
        ``None`` when urdfdom reported no error and the builder did not fail.
    """
    errors = _messages(text, ("Error",))
    if not errors and failure is None:
        return None
    problem = errors[0] if errors else str(failure)
    element, line = fallback, fallback_line
    for message in errors:
        match = _NAMED.search(message)
        if match:
            kind = (match.group(1) or match.group(3)).lower()
            name = match.group(2) if match.group(2) is not None else match.group(4)
            element, line = f'<{kind} name="{name[:60]}">', lines.get(f"{kind} {name}")
            break
    if len(problem) > 200:
        problem = problem[:200] + "..."
    return DescriptionError(path, element, f"urdfdom refuses it: {problem}",
                            "fix the element as the URDF specification requires", line)


def urdfdom_warnings(text: str, path: str) -> list[str]:
    """urdfdom's warnings, as remarks for the model's warnings."""
    return [f"{path}: urdfdom: {message[:200]}" for message in _messages(text, ("Warning", "Warn"))]


@contextlib.contextmanager
def urdfdom_messages(path: str, root: etree._Element, warnings: list[str]) -> Iterator[None]:
    """Run Pinocchio's URDF builder with its C-level stderr captured.

    On exit, an error urdfdom printed (even when the builder went on) is raised as one
    :class:`DescriptionError` naming the link or joint, in place of the builder's own
    failure; urdfdom's warnings are appended to ``warnings``.

    Args:
        path: File name for messages.
        root: The ``<robot>`` element given to the builder (to find element lines).
        warnings: The model's remarks.
    """
    failure: DescriptionError | None = None
    with captured_stderr() as said:
        try:
            yield
        except DescriptionError as err:
            failure = err
    text = said()
    lines = {f"{local_name(e)} {e.get('name')}": e.sourceline for e in root if isinstance(e.tag, str)}
    refused = urdfdom_error(text, path, lines, "<robot>", root.sourceline)
    if refused is not None:
        raise refused from failure
    if failure is not None:
        raise failure
    warnings.extend(urdfdom_warnings(text, path))


@contextlib.contextmanager
def quiet_stderr(path: str, warnings: list[str]) -> Iterator[None]:
    """Capture a native call's C-level stderr; what it printed becomes remarks in ``warnings``."""
    with captured_stderr() as said:
        yield
    for line in said().splitlines():
        if line.strip():
            warnings.append(f"{path}: native parser: {' '.join(line.split())[:200]}")
