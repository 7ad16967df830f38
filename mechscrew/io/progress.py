"""One progress bar for long commands: tqdm on stderr, with a rate and an ETA, on a terminal only.

:func:`progress_bar` is what ``sample``, ``sweep`` (one bar a phase) and ``map`` draw their
progress with. It draws nothing when it is not asked to (the library's default), when the
stream is not a terminal (a pipe, a file, a test's capture) or when there is nothing to count;
tqdm is imported only when a bar is drawn.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TextIO

__all__ = ["progress_bar"]

#: Shortest time between two redraws [s].
REDRAW = 0.2


def _nothing(done: int) -> None:
    """The advance of a bar that is not drawn."""


def _is_terminal(stream: TextIO) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty()) if isatty is not None else False
    except (OSError, ValueError):  # a closed stream
        return False


@contextmanager
def progress_bar(total: int, shown: bool, what: str, unit: str = "pose",
                 stream: TextIO | None = None) -> Iterator[Callable[[int], None]]:
    """A progress bar of ``total`` items, as a function taking the number done so far.

    Args:
        total: Items to do.
        shown: Draw the bar (when ``stream`` is a terminal).
        what: What is being done, before the bar (``closing``, ``analysing``, …).
        unit: What one item is called (rates are in ``unit``/s).
        stream: Where to draw (default: ``sys.stderr`` as it is when called).

    Yields:
        ``advance(done)``: move the bar to ``done`` items (a no-op when no bar is drawn).
    """
    out = sys.stderr if stream is None else stream
    if not shown or total <= 0 or not _is_terminal(out):
        yield _nothing
        return
    from tqdm import tqdm  # only when drawn: a plain run never imports it

    with tqdm(total=total, desc=what, unit=unit, file=out, leave=False, dynamic_ncols=True,
              mininterval=REDRAW) as bar:
        def advance(done: int) -> None:
            bar.update(max(0, min(done, total) - bar.n))

        yield advance
