"""trimesh's log while a mesh is read: kept off stderr, and told as one remark.

trimesh logs what it recovers from (a PLY's texture it cannot open, a degenerate face)
with a full traceback through Python's last-resort handler, even when the mesh is then
read. :class:`TrimeshLog` holds those records while a mesh is read so that the caller can
report the first one in its own words.
"""

from __future__ import annotations

import logging
from types import TracebackType

__all__ = ["TrimeshLog"]


class _Keep(logging.Handler):
    """Keeps the records' messages (never their tracebacks)."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        try:
            text = record.getMessage()
        except Exception:  # noqa: BLE001 - a record that cannot be formatted is still a record
            text = str(record.msg)
        self.messages.append(" ".join(text.split()) or record.levelname.lower())


class TrimeshLog:
    """``with TrimeshLog() as log:`` trimesh's warnings and errors kept in ``log.messages``, not printed."""

    def __init__(self) -> None:
        self._logger = logging.getLogger("trimesh")
        self._handler = _Keep()
        self._propagate = True

    @property
    def messages(self) -> tuple[str, ...]:
        """The warnings and errors trimesh logged, in order."""
        return tuple(self._handler.messages)

    def __enter__(self) -> TrimeshLog:
        self._propagate = self._logger.propagate
        self._logger.addHandler(self._handler)
        self._logger.propagate = False
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self._logger.removeHandler(self._handler)
        self._logger.propagate = self._propagate
