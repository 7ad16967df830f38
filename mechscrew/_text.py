"""Text output that names from a description file cannot forge.

A link or joint name may hold a newline, a carriage return or an ANSI escape sequence;
printed raw, it could start a fake ``mechscrew: error:`` line or repaint the terminal.
:func:`escape_controls` shows such characters escaped (``\\n``, ``\\x1b``, ``\\u202e``),
and the text and Markdown reports, and the command line's error lines, pass every line
through it.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable

__all__ = ["escape_controls", "join_lines"]

#: Unicode categories shown escaped: control, format (bidirectional overrides, zero
#: width), line and paragraph separators.
_ESCAPED = frozenset({"Cc", "Cf", "Zl", "Zp"})
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t", "\\": "\\\\"}


def _escape(char: str) -> str:
    if char in _NAMED and char != "\\":
        return _NAMED[char]
    code = ord(char)
    if code < 0x100:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def escape_controls(text: str) -> str:
    """``text`` with control, format and separator characters shown as escapes.

    Printable text (accents, Greek letters, arrows) is unchanged; a tab stays a tab.
    """
    if text.isprintable():
        return text
    return "".join(
        _escape(c) if c != "\t" and unicodedata.category(c) in _ESCAPED else c for c in text
    )


def join_lines(lines: Iterable[str]) -> str:
    """Join report lines with newlines, each line escaped: a name cannot add a line."""
    return "\n".join(escape_controls(line) for line in lines)
