"""The xacro sandbox's bounds: the counts of one expansion and the limits of its process.

Imported by the sandbox script (``python -I -B _xacro_sandbox.py``) as a sibling module:
only the standard library and :mod:`urdf_ext._safe_eval` are imported here.
"""

from __future__ import annotations

try:
    from . import _safe_eval
except ImportError:  # imported by the sandbox script, which put this folder on sys.path
    import _safe_eval  # type: ignore[no-redef]

__all__ = ["LIMITS", "FileRefusal", "Refused", "set_limits"]

#: Bounds of one expansion.
LIMITS = {
    "elements": 100_000,  # elements evaluated (macro bodies counted each time they expand)
    "moved": 100_000,  # elements moved into place by macro, block and include expansion
    "work": 50_000_000,  # minidom's sibling searches while nodes are moved (n² for n siblings)
    "files": 1_000,  # included and YAML files read
    "bytes": 64 * 1024 * 1024,  # bytes read from all files together
    "depth": 50,  # include nesting
    "output": 64 * 1024 * 1024,  # characters of the expanded document
}

Refused = _safe_eval.Refused


class FileRefusal(Refused):
    """A file that safe mode refuses to read (outside the folders, not regular, a DTD).

    Attributes:
        source: The file that includes the refused one, once known.
    """

    source: str | None = None


def set_limits(cpu_seconds: int, memory_bytes: int) -> None:
    """Limit this process: CPU time (s), address space (bytes), no core file, no file written, no fork."""
    import signal

    try:
        import resource
    except ImportError:  # not a POSIX system: the parent's wall-time limit still holds
        return

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a file write fails instead of killing us
    limits = [
        (resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 1)),
        (resource.RLIMIT_AS, (memory_bytes, memory_bytes)),
        (resource.RLIMIT_CORE, (0, 0)),
        (resource.RLIMIT_FSIZE, (0, 0)),
        (resource.RLIMIT_NPROC, (0, 0)),
    ]
    for which, value in limits:
        try:
            resource.setrlimit(which, value)
        except (ValueError, OSError):  # a limit the platform does not support
            continue
