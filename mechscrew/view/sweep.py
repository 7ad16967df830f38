"""The sweep panel of the page: counts along the drive, transitions marked, samples selectable.

An SVG chart of F_N (blue), C_N (red) and idle (green) against the driven coordinate
(its unit, rad or m, from the joint's type), each located transition a dotted line with
its kind in full and its position. Each closed sample is a marker (``data-sample="K"``):
selecting it shows that pose in the 3D view (its links and joints are drawn under
``samples/K``), and the analysed pose comes back with the "analysed pose" button.
"""

from __future__ import annotations

import html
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
_WIDTH, _HEIGHT, _LEFT, _RIGHT, _TOP, _BOTTOM = 640.0, 240.0, 44.0, 12.0, 34.0, 40.0
_SERIES = (("net_freedom", "F_N", "#4e79a7"), ("redundant_constraints", "C_N", "#e15759"), ("idle", "idle", "#2ca02c"))


@dataclass(frozen=True)
class SweepPanel:
    """The sweep's chart, the poses it can show, and what it draws.

    Attributes:
        svg: The chart.
        commands: MeshCat commands drawing the selectable samples (hidden at first).
        samples: Samples selectable.
        transitions: Transitions marked.
    """

    svg: str
    commands: tuple[dict[str, Any], ...]
    samples: int
    transitions: int


def sweep_panel(model: ClosedLoopModel, result: Sweep, size: float) -> SweepPanel:
    """The panel of ``result`` (a sweep of ``model``), poses sized like a scene of span ``size`` [m]."""
    n = len(result)
    x = result.values[:, 0] if result.driven else np.arange(n, dtype=float)
    if result.driven:
        unit = kinematics.coordinate_unit(model, result.driven[0])
        label = f"{result.driven[0]} [{unit}]" + (" (and the other driven joints)" if len(result.driven) > 1 else "")
    else:
        label = "sample"
    low, high = float(np.min(x)), float(np.max(x))
    span = high - low or 1.0
    closed = np.asarray(result.closed, dtype=bool)
    top = max(1, *(int(np.max(np.where(closed, getattr(result, key), 0))) for key, _, _ in _SERIES))

    def px(value: float) -> float:
        return _LEFT + (value - low) / span * (_WIDTH - _LEFT - _RIGHT)

    def py(value: float) -> float:
        return _HEIGHT - _BOTTOM - value / (top * 1.15) * (_HEIGHT - _TOP - _BOTTOM)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_WIDTH:.0f} {_HEIGHT:.0f}" class="sweep" '
             'role="img" aria-label="counts along the sweep">',
             f'<line class="frame" x1="{_LEFT}" y1="{py(0):.1f}" x2="{_WIDTH - _RIGHT}" y2="{py(0):.1f}"/>',
             f'<text class="label" x="{(_WIDTH + _LEFT) / 2:.1f}" y="{_HEIGHT - 6:.1f}">{html.escape(label)}</text>',
             f'<text class="tick" x="{_LEFT:.1f}" y="{py(0) + 14:.1f}">{low:.4g}</text>',
             f'<text class="tick end" x="{_WIDTH - _RIGHT:.1f}" y="{py(0) + 14:.1f}">{high:.4g}</text>']
    for value in range(0, top + 1, max(1, top // 4)):
        parts.append(f'<text class="tick end" x="{_LEFT - 4:.1f}" y="{py(value) + 3:.1f}">{value}</text>')
    for k, (key, name, colour) in enumerate(_SERIES):
        values = np.asarray(getattr(result, key), dtype=float)
        path, pen = [], "M"
        for i in range(n):
            if not closed[i]:
                pen = "M"
                continue
            left = px(float(x[i - 1] + x[i]) / 2) if i > 0 else px(float(x[i]))
            right = px(float(x[i] + x[i + 1]) / 2) if i < n - 1 else px(float(x[i]))
            path.append(f"{pen}{left:.1f},{py(values[i]):.1f} H{right:.1f}")
            pen = "L"
        parts.append(f'<path class="series" stroke="{colour}" d="{" ".join(path)}"/>')
        parts.append(f'<text class="key" fill="{colour}" x="{_LEFT + 8 + 70 * k:.1f}" y="16">{name}</text>')
    for j, tr in enumerate(result.transitions):
        at = float(np.interp(tr.parameter, np.arange(n), x))
        finite = {True: ", finite motion", False: ", instantaneous", None: ""}[tr.finite]
        text = f"{tr.kind}{finite} at {at:.4g}"
        right_half = px(at) > (_WIDTH + _LEFT) / 2
        anchor = f'x="{px(at) - 3:.1f}" text-anchor="end"' if right_half else f'x="{px(at) + 3:.1f}"'
        dots = "".join(f'<circle class="singular" cx="{px(at):.1f}" cy="{py(float(tr.singular[key])):.1f}" r="4" '
                       f'stroke="{colour}"/>' for key, _, colour in _SERIES if key in tr.singular)
        parts.append(f'<g class="transition" data-transition="{j}"><title>{html.escape(text)}</title>'
                     f'<line x1="{px(at):.1f}" y1="{_TOP - 8}" x2="{px(at):.1f}" y2="{py(0):.1f}"/>{dots}'
                     f'<text {anchor} y="{_TOP + 4 + 12 * (j % 3):.1f}">{html.escape(text)}</text></g>')
    drawn = np.flatnonzero(closed)
    if len(drawn) > MAX_DRAWN_SAMPLES:
        drawn = drawn[np.linspace(0, len(drawn) - 1, MAX_DRAWN_SAMPLES).round().astype(int)]
    coordinate = html.escape(result.driven[0]) if result.driven else "sample"
    for sample in (int(i) for i in drawn):
        parts.append(f'<circle class="sample" data-sample="{sample}" cx="{px(float(x[sample])):.1f}" '
                     f'cy="{py(0) + 24:.1f}" r="4"><title>sample {sample}: {coordinate} = {float(x[sample]):.4g}, '
                     f"F_N {int(result.net_freedom[sample])}, C_N {int(result.redundant_constraints[sample])}"
                     "</title></circle>")
    parts.append("</svg>")
    commands = skeletons(model, np.asarray(result.q)[drawn], size) if len(drawn) else []
    renamed = _renumber(commands, drawn)
    return SweepPanel("".join(parts), tuple(renamed), len(drawn), len(result.transitions))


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
