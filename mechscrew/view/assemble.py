"""The assembly panel of the page: will it assemble, where the misfit goes, which tolerance matters.

:func:`assemble_panel` returns a self-contained HTML fragment (an SVG histogram of the sampled
translation misfit with the first-order curve, the self-stress states with their shares, the
one that takes most of the misfit highlighted, and the tolerances that matter most) for
:func:`mechscrew.view.html.page` to place in its report section.
"""

from __future__ import annotations

import html

import numpy as np

from mechscrew.analysis.assemble import Assembly
from mechscrew.analysis.assemble.first_order import norm_draws
from mechscrew.report import assemble as report

__all__ = ["BINS", "assemble_panel"]

#: Histogram bins [-].
BINS = 30
_WIDTH, _HEIGHT, _LEFT, _RIGHT, _TOP, _BOTTOM = 480.0, 200.0, 40.0, 12.0, 12.0, 36.0
#: Tolerances listed [-].
_SHOWN = 5


def _histogram(result: Assembly) -> str:
    """An SVG histogram of the translation misfit with the first-order density curve."""
    values = np.asarray(result.lengths)
    values = values[np.isfinite(values)]
    top = float(values.max(initial=0.0))
    if top <= 0.0:
        return ""
    size, label = report.unit(top, report.LENGTH_UNITS)
    edges = np.linspace(0.0, top * 1.02, BINS + 1)
    counts, _ = np.histogram(values, bins=edges, density=True)
    weights = np.asarray(result.first_order_weights[0])
    curve, _ = np.histogram(norm_draws(weights, 1 << 16) if weights.size else np.zeros(1), bins=edges, density=True)
    height = float(max(counts.max(initial=0.0), curve.max(initial=0.0))) or 1.0
    plot_w, plot_h = _WIDTH - _LEFT - _RIGHT, _HEIGHT - _TOP - _BOTTOM

    def x(v: float) -> float:
        return _LEFT + plot_w * v / float(edges[-1])

    def y(v: float) -> float:
        return _TOP + plot_h * (1.0 - v / height)

    bars = "".join(f'<rect x="{x(edges[k]):.1f}" y="{y(c):.1f}" width="{x(edges[k + 1]) - x(edges[k]):.1f}" '
                   f'height="{_TOP + plot_h - y(c):.1f}" fill="#9ecae1" stroke="#4292c6" stroke-width="0.5"/>'
                   for k, c in enumerate(counts))
    centres = 0.5 * (edges[1:] + edges[:-1])
    line = " ".join(f"{x(c):.1f},{y(d):.1f}" for c, d in zip(centres, curve, strict=True))
    ticks = "".join(f'<text x="{x(t):.1f}" y="{_HEIGHT - 20:.1f}" font-size="10" text-anchor="middle">'
                    f"{t / size:.3g}</text>" for t in np.linspace(0.0, float(edges[-1]), 5))
    return (f'<svg class="assembly" xmlns="http://www.w3.org/2000/svg" width="{_WIDTH:.0f}" height="{_HEIGHT:.0f}" '
            f'viewBox="0 0 {_WIDTH:.0f} {_HEIGHT:.0f}" role="img" aria-label="misfit histogram">{bars}'
            f'<polyline points="{line}" fill="none" stroke="#d94801" stroke-width="1.6"/>'
            f'<line x1="{_LEFT}" y1="{_TOP + plot_h}" x2="{_WIDTH - _RIGHT}" y2="{_TOP + plot_h}" stroke="#444"/>'
            f'{ticks}<text x="{_LEFT + plot_w / 2:.1f}" y="{_HEIGHT - 4:.1f}" font-size="11" text-anchor="middle">'
            f"translation misfit [{label}] (bars: {values.size:,} builds; orange: first order)</text></svg>")


def assemble_panel(result: Assembly) -> str:
    """The page's panel of an assembly assessment (an HTML fragment, names escaped)."""
    floor = report.zero_floor(result)
    verdict = report.to_text(result).splitlines()[0]
    parts = ['<section class="assembly"><h2>Will it assemble?</h2>', f'<p class="verdict">{html.escape(verdict)}</p>']
    if not report.is_zero(result):
        parts.append(_histogram(result))
        rows = []
        for k, r in enumerate(result.per_redundancy):
            highlighted = ' class="top"' if k == 0 else ""
            rows.append(f"<tr{highlighted}><td>{html.escape(r.kind)} at {html.escape(r.joint)}</td>"
                        f"<td>{html.escape(', '.join(r.joints))}</td><td class=\"n\">{100 * r.share:.1f} %</td>"
                        f"<td class=\"n\">{html.escape(report.length_text(r.p95_length_m, floor))}, "
                        f"{html.escape(report.angle_text(r.p95_angle_rad, floor / result.length))}</td></tr>")
        if rows:
            parts += ["<h3>Where it goes</h3>", "<table><tr><th>self-stress state</th><th>carried by</th>"
                      "<th>share</th><th>p95</th></tr>", *rows, "</table>",
                      '<p class="legend">Highlighted: the redundancy that takes most of the misfit.</p>']
        shown = [s for s in result.sensitivity if s.share > 0.0][:_SHOWN]
        if shown:
            parts += ["<h3>Which tolerances matter</h3>", "<ol>", *(
                f"<li>{html.escape(s.joint)} {html.escape(s.kind)} ({html.escape(s.feature)} feature, on "
                f"{html.escape(s.body)}): {100 * s.share:.1f} %</li>" for s in shown), "</ol>"]
    parts.append("</section>")
    return "".join(parts)
