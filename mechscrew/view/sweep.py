"""The sweep panel of the page: counts along the drive, transitions marked, samples selectable.

A chart (matplotlib's SVG, text kept as text) of F_N (blue), C_N (red) and idle (green) against
the driven coordinate (its unit, rad or m, from the joint's type), each located transition a
dotted line with its kind in full and its position, its counts there white-filled dots. The
count axis reaches past the largest count, so every marker lies inside the frame. Each closed
sample is a grey dot under the axis (``data-sample="K"``): selecting it shows that pose in the
3D view (its links and joints are drawn under ``samples/K``), and the analysed pose comes back
with the "analysed pose" button.
"""

from __future__ import annotations

import html
import io
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.sweep import Sweep
from mechscrew.view.scene import skeletons

if TYPE_CHECKING:
    from urdf_ext import ClosedLoopModel

__all__ = ["MAX_DRAWN_SAMPLES", "SweepPanel", "sweep_panel"]

#: Most samples whose poses are drawn (every k-th beyond it): the page stays small.
MAX_DRAWN_SAMPLES = 120
_SERIES = (("net_freedom", "F_N", "#4e79a7"), ("redundant_constraints", "C_N", "#e15759"), ("idle", "idle", "#2ca02c"))
#: Where the sample dots sit, under the zero count [count].
_SAMPLE_ROW = -0.6


@dataclass(frozen=True)
class SweepPanel:
    """The sweep's chart, the poses it can show, and what it draws.

    Attributes:
        svg: The chart.
        commands: MeshCat commands drawing the selectable samples (hidden at first).
        samples: Samples selectable.
        transitions: Transitions marked.
        counts: The count axis's range (low, high) [count].
        markers: The lowest and highest count a marker is drawn at [count].
    """

    svg: str
    commands: tuple[dict[str, Any], ...]
    samples: int
    transitions: int
    counts: tuple[float, float] = (0.0, 1.0)
    markers: tuple[float, float] = (0.0, 0.0)


def _chart(result: Sweep, x: np.ndarray, label: str, drawn: np.ndarray) -> tuple[str, tuple[float, float],
                                                                                  tuple[float, float]]:
    """The SVG chart, the count axis's range and the markers' range."""
    from mechscrew.report.figure import pyplot

    plt = pyplot()

    n = len(result)
    closed = np.asarray(result.closed, dtype=bool)
    values = {key: np.where(closed, np.asarray(getattr(result, key), dtype=float), np.nan) for key, _, _ in _SERIES}
    heights = [float(np.nanmax(v)) for v in values.values() if np.any(np.isfinite(v))]
    heights += [float(tr.singular[key]) for tr in result.transitions for key, _, _ in _SERIES if key in tr.singular]
    top = max([1.0, *heights])
    with plt.rc_context({"svg.fonttype": "none", "svg.hashsalt": "mechscrew", "font.size": 8,
                         "font.family": "DejaVu Sans"}):
        fig, ax = plt.subplots(figsize=(6.4, 2.7))
        for key, name, colour in _SERIES:
            ax.step(x, values[key], where="mid", color=colour, lw=1.8, label=name)
        for j, tr in enumerate(result.transitions):
            at = float(np.interp(tr.parameter, np.arange(n), x))
            finite = {True: ", finite motion", False: ", instantaneous", None: ""}[tr.finite]
            group = f"transition-{j}"
            ax.axvline(at, color="#555", ls=":", lw=1.0, gid=f"{group}-line")
            for key, _, colour in _SERIES:
                if key in tr.singular:
                    ax.plot([at], [float(tr.singular[key])], "o", ms=6, mfc="white", mec=colour, mew=1.6,
                            zorder=5, gid=f"{group}-dot-{key}")
            right = at > (float(x.min()) + float(x.max())) / 2
            ax.annotate(f"{tr.kind}{finite} at {at:.4g}", (at, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(-3 if right else 3, -10 - 10 * (j % 3)), textcoords="offset points",
                        ha="right" if right else "left", fontsize=7, color="#333", gid=f"{group}-text")
        for sample in (int(i) for i in drawn):
            ax.plot([float(x[sample])], [_SAMPLE_ROW], "o", ms=4.5, color="#aaa", gid=f"sample-{sample}")
        low, high = _SAMPLE_ROW - 0.5, top + 0.12 * top + 0.6
        ax.set_ylim(low, high)
        ax.set_yticks(range(int(top) + 1) if top <= 8 else np.linspace(0, int(top), 5).round().astype(int))
        ax.set_xlim(float(x.min()) - 0.02 * (np.ptp(x) or 1.0), float(x.max()) + 0.02 * (np.ptp(x) or 1.0))
        ax.set_xlabel(label)
        ax.set_ylabel("count [freedoms or constraints]")
        ax.axhline(0.0, color="#bbb", lw=0.6)
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, 1.16), ncol=3, frameon=False, fontsize=8)
        ax.spines[["top", "right"]].set_visible(False)
        fig.tight_layout(pad=0.4)
        out = io.StringIO()
        fig.savefig(out, format="svg", metadata={"Date": None, "Creator": None})
        plt.close(fig)
    markers = [_SAMPLE_ROW if len(drawn) else 0.0, *heights]
    return out.getvalue(), (low, high), (min(markers), max(markers))


def _tagged(svg: str, result: Sweep, x: np.ndarray, coordinate: str) -> str:
    """matplotlib's SVG as the page's element: classes, data attributes and tooltips on the
    samples and transitions."""
    svg = svg[svg.index("<svg"):]
    svg = re.sub(r'<svg ([^>]*?)width="[^"]*" height="[^"]*"', r'<svg \1class="sweep" role="img" '
                 r'aria-label="counts along the sweep"', svg, count=1)
    n = len(result)

    def sample(match: re.Match[str]) -> str:
        k = int(match.group(1))
        title = (f"sample {k}: {coordinate} = {float(x[k]):.4g}, F_N {int(result.net_freedom[k])}, "
                 f"C_N {int(result.redundant_constraints[k])}")
        return f'<g id="sample-{k}" class="sample" data-sample="{k}"><title>{html.escape(title)}</title>'

    def transition(match: re.Match[str]) -> str:
        j, part = int(match.group(1)), match.group(2)
        tr = result.transitions[j]
        at = float(np.interp(tr.parameter, np.arange(n), x))
        return (f'<g id="transition-{j}-{part}" class="transition" data-transition="{j}">'
                f"<title>{html.escape(tr.kind)} at {at:.4g}</title>")

    svg = re.sub(r'<g id="sample-(\d+)">', sample, svg)
    return re.sub(r'<g id="transition-(\d+)-(line|text|dot-\w+)">', transition, svg)


def sweep_panel(model: ClosedLoopModel, result: Sweep, size: float) -> SweepPanel:
    """The panel of ``result`` (a sweep of ``model``), poses sized like a scene of span ``size`` [m]."""
    n = len(result)
    x = result.values[:, 0] if result.driven else np.arange(n, dtype=float)
    if result.driven:
        unit = kinematics.coordinate_unit(model, result.driven[0])
        label = f"{result.driven[0]} [{unit}]" + (" (and the other driven joints)" if len(result.driven) > 1 else "")
    else:
        label = "sample [-]"
    closed = np.asarray(result.closed, dtype=bool)
    drawn = np.flatnonzero(closed)
    if len(drawn) > MAX_DRAWN_SAMPLES:
        drawn = drawn[np.linspace(0, len(drawn) - 1, MAX_DRAWN_SAMPLES).round().astype(int)]
    svg, counts, markers = _chart(result, np.asarray(x, dtype=float), label, drawn)
    coordinate = result.driven[0] if result.driven else "sample"
    commands = skeletons(model, np.asarray(result.q)[drawn], size) if len(drawn) else []
    renamed = _renumber(commands, drawn)
    return SweepPanel(_tagged(svg, result, np.asarray(x, dtype=float), coordinate), tuple(renamed), len(drawn),
                      len(result.transitions), counts, markers)


def _renumber(commands: list[dict[str, Any]], drawn: np.ndarray) -> list[dict[str, Any]]:
    """``samples/i/`` (i-th drawn) → ``samples/K/`` (K its sample number), hidden at first."""
    out: list[dict[str, Any]] = []
    for command in commands:
        parts = command["path"].split("/")
        parts[3] = str(int(drawn[int(parts[3])]))
        out.append({**command, "path": "/".join(parts)})
    for k in drawn:
        out.append({"type": "set_property", "path": f"/meshcat/samples/{int(k)}", "property": "visible",
                    "value": False})
    return out
