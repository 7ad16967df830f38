"""Pictures and a summary of a workspace map: a heat map of the classes, slices for more axes."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from mechscrew.analysis.map.workspace import CLASSES, WorkspaceMap
from mechscrew.closure import as_given
from mechscrew.io.text import join_lines
from mechscrew.report.figure import picture_target, pyplot, save

__all__ = ["COLOURS", "open_note", "plot", "to_text"]

#: One colour per class of :data:`mechscrew.analysis.map.workspace.CLASSES`.
COLOURS = ("#d9ead3", "#f6b26b", "#cc0000", "#3d85c6", "#8e7cc3", "#999999", "#e6e6e6")

#: The classes every summary and legend lists, even at 0; those added to CLASSES later (``open as
#: given``) are listed only where they occur, so that a map without them reads as before.
_FIRST_CLASSES = 6

#: Most slices drawn for a map of more than 2 driven coordinates.
MAX_SLICES = 6


def to_text(result: WorkspaceMap) -> str:
    """A few lines for a person: the generic counts and the number of each class."""
    generic = ", ".join(f"{k}={v}" for k, v in result.generic.items())
    where = "scattered samples" if result.scattered else "grid " + " x ".join(str(s) for s in result.shape)
    lines = [f"{result.model}: {len(result):,} configurations over {', '.join(result.driven)} ({where})",
             f"generic counts: {generic}"]
    lines += [f"  {name:<20} {count:>10,}" for name, count in result.counts().items()
              if count or CLASSES.index(name) < _FIRST_CLASSES]
    fewer = int(np.count_nonzero(np.asarray(result.closed)
                                 & (np.asarray(result.net_freedom) < result.generic["net_freedom"])))
    if fewer:  # the most common state has more freedoms than some configurations: it is itself singular
        lines.append(f"note: {fewer:,} configuration{' has' if fewer == 1 else 's have'} fewer freedoms than the "
                     "generic counts: the map lies mostly in a singular set; widen the grid so that generic "
                     "configurations are the majority")
    note = open_note(result)
    if note:
        lines.append(f"note: {note}")
    return join_lines(lines)  # names escaped: a control character cannot add a line


def open_note(result: WorkspaceMap) -> str:
    """One line saying how many configurations taken as given have their loops open (with the
    largest residual and the fix), as ``sample`` says it; ``""`` when none has."""
    return as_given.open_note(result.open, result.residual, "configurations",
                              "drop --no-close to close each by continuation first")


def plot(result: WorkspaceMap, path: str | Path, units: Mapping[str, str] | None = None) -> None:
    """The classes over the driven coordinates: a strip for 1, a heat map for 2, slices along
    the third for more (later coordinates at their middle value).

    Args:
        result: The map.
        path: The picture's file (.png or .svg).
        units: Each driven joint's unit (``rad`` or ``m``, :func:`mechscrew.kinematics.coordinate_unit`),
            written on its axis; a joint without one is written ``[rad or m]``.

    Raises:
        ValueError: The file suffix is not .png or .svg, or the map is not a grid.
    """
    target = picture_target(path)
    if result.scattered:
        raise ValueError(f"{path}: only grid maps have a picture (scattered samples have no cells)")
    plt = pyplot()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    given = dict(units or {})

    def unit_of(name: str) -> str:
        return given.get(name, "rad or m")

    def label(name: str) -> str:
        return f"{name} [{unit_of(name)}]"

    shape = result.shape
    code = np.asarray(result.code).reshape(shape)
    axes = [np.asarray(result.values[:, i]).reshape(shape).transpose(
        [i, *[j for j in range(len(shape)) if j != i]]).reshape(shape[i], -1)[:, 0] for i in range(len(shape))]
    cmap = ListedColormap(COLOURS)
    norm = BoundaryNorm(np.arange(len(CLASSES) + 1) - 0.5, len(CLASSES))
    if code.ndim == 1:
        panels = [code[None, :]]
        titles = [""]
    elif code.ndim == 2:
        panels, titles = [code], [""]
    else:
        middle = int(np.ravel_multi_index(tuple(s // 2 for s in shape[3:]), shape[3:])) if len(shape) > 3 else 0
        picks = np.unique(np.linspace(0, shape[2] - 1, min(MAX_SLICES, shape[2])).round().astype(int))
        panels = [code[:, :, int(p)].reshape(shape[0], shape[1], -1)[:, :, middle] for p in picks]
        titles = [f"{result.driven[2]} = {axes[2][p]:.4g} {unit_of(result.driven[2])}" for p in picks]
    fig, grid = plt.subplots(1, len(panels), figsize=(4.2 * len(panels) + 2.2, 4.2), squeeze=False)
    x = axes[1] if code.ndim >= 2 else axes[0]
    y = axes[0] if code.ndim >= 2 else np.array([0.0])
    for ax, panel, title in zip(grid[0], panels, titles, strict=True):
        ax.pcolormesh(_edges(x), _edges(y), panel, cmap=cmap, norm=norm, shading="flat")
        ax.set_xlabel(label(result.driven[1] if code.ndim >= 2 else result.driven[0]))
        if code.ndim >= 2:
            ax.set_ylabel(label(result.driven[0]))
        else:
            ax.set_yticks([])
        ax.set_title(title, fontsize=9)
    counts = result.counts()
    handles = [Patch(color=c, label=f"{name} ({counts[name]:,})") for name, c in zip(CLASSES, COLOURS, strict=True)
               if counts[name] or CLASSES.index(name) < _FIRST_CLASSES]
    fig.legend(handles=handles, loc="center right", fontsize=8, framealpha=0.9)
    fig.suptitle(f"{result.model}: workspace map ({len(result):,} configurations)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1 - 2.0 / fig.get_figwidth(), 1))
    save(fig, target)


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around the given centres (a unit cell for a single value)."""
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
