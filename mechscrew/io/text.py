"""Text output that names from a description file cannot forge.

A link or joint name may hold a newline, a carriage return or an ANSI escape sequence;
printed raw, it could start a fake ``mechscrew: error:`` line or repaint the terminal.
:func:`escape_controls` shows such characters escaped (``\\n``, ``\\x1b``, ``\\u202e``),
and every text output (the reports of every command, their notes, warnings and error
lines) passes each line through it (:func:`join_lines`), so no line break of any kind in a
name (``\\r``, U+0085, U+2028, ...) reaches the output as one.

In Markdown a name is also markup: ``|`` splits a table cell, ``**``, ``[text](url)`` and
``<img>`` render. :func:`escape_markdown` shows a name (or any text of a report) as the
literal text it is; the Markdown reports add their own markup around escaped text only.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable

__all__ = ["MAX_MESSAGE", "escape_controls", "escape_markdown", "join_lines", "one_line", "plural"]

#: Unicode categories shown escaped: control, format (bidirectional overrides, zero
#: width), line and paragraph separators.
_ESCAPED = frozenset({"Cc", "Cf", "Zl", "Zp"})
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t", "\\": "\\\\"}
#: Characters that are Markdown (CommonMark, GitHub tables) markup anywhere in a line,
#: shown as backslash escapes (``<`` and ``&`` become entities: no HTML, no entity); an
#: underscore between two letters or digits (``four_bar``) is no emphasis and stays.
_MARKUP = re.compile(r"[\\`*{}\[\]|#~!]|(?<![^\W_])_|_(?![^\W_])")
#: Markup at the start of a text: a list item, an ordered one, a heading underline.
_LEADING = re.compile(r"^(\s*\d*)([-+=.)])")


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


#: Longest message printed; the middle of a longer one (a huge name) is cut [characters].
MAX_MESSAGE = 1000


def one_line(text: str) -> str:
    """``text`` with line breaks and control characters escaped (by :func:`escape_controls`, as
    every name printed) and its middle cut when longer than :data:`MAX_MESSAGE`, so it prints as
    one readable line."""
    text = escape_controls(text)
    if len(text) > MAX_MESSAGE:
        cut = len(text) - MAX_MESSAGE + 40
        text = f"{text[:600]} [... {cut} characters ...] {text[600 + cut:]}"
    return text


def join_lines(lines: Iterable[str]) -> str:
    """Join report lines with newlines, each line escaped: a name cannot add a line."""
    return "\n".join(escape_controls(line) for line in lines)


def escape_markdown(text: str) -> str:
    """``text`` as Markdown shows it literally, on one line.

    ``\\ ` * _ { } [ ] | # ~ !`` are backslash-escaped (``_`` unless inside a word),
    ``&``, ``<`` and ``>`` written as entities, and markup that acts only at the start of a line (``-``, ``+``, ``1.``)
    escaped there: no cell split, emphasis, link, image, HTML or heading comes from it, in a
    table cell or in a line. Controls are then escaped (:func:`escape_controls`): their
    backslash stands before a letter, which Markdown shows as it is (``\\n``).
    """
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    text = _MARKUP.sub(lambda m: "\\" + m.group(), text)
    return escape_controls(_LEADING.sub(lambda m: f"{m.group(1)}\\{m.group(2)}", text, count=1))


def plural(count: int, word: str, many: str | None = None) -> str:
    """``1 joint``, ``3 joints``, ``2 mobilities``: ``count`` and ``word`` in the number it takes.

    ``many`` is the plural when it is not ``word`` + ``s`` (or ``-y`` → ``-ies`` after a
    consonant); only the last word of ``word`` is inflected (``1 redundant constraint``).
    """
    if count == 1:
        return f"{count} {word}"
    if many is None:
        if word.endswith("y") and word[-2:-1] not in ("a", "e", "o", "u"):
            many = word[:-1] + "ies"
        elif word.endswith(("s", "x", "ch", "sh")):
            many = word + "es"
        else:
            many = word + "s"
    return f"{count} {many}"
