"""Pictures of results: where they may be written, matplotlib without a display, the file written safely.

Every plot (``sweep --plot``, ``map --plot``, ``assemble --plot``) is a PNG or an SVG, drawn with
matplotlib's Agg backend (imported on first use: a plain check never loads matplotlib) and
written through :func:`mechscrew.io.output.write_with` (atomically, never through a link).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mechscrew.io import output

__all__ = ["SUFFIXES", "picture_target", "pyplot", "save"]

#: The picture formats, by file suffix.
SUFFIXES = (".png", ".svg")


def picture_target(path: str | Path) -> Path:
    """``path`` as a picture file.

    Raises:
        ValueError: Its suffix is not .png or .svg.
    """
    target = Path(path)
    if target.suffix.lower() not in SUFFIXES:
        raise ValueError(f"{path}: pictures are written as .png or .svg")
    return target


def pyplot() -> Any:
    """matplotlib's ``pyplot`` on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Any, target: Path) -> None:
    """Write the figure ``fig`` to ``target`` in the format of its suffix, then close it."""
    plt = pyplot()
    try:
        output.write_with(target, lambda handle: fig.savefig(handle, format=target.suffix[1:].lower()))
    finally:
        plt.close(fig)
