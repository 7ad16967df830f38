"""One self-contained HTML page of an analysis: verdict, counts, coupling graph, 3D view.

The page works offline: its only script besides a few lines of glue is MeshCat's viewer
bundle (three.js inside), read from the installed ``meshcat`` package (the viewer
Pinocchio's ``MeshcatVisualizer`` uses) and inlined; no CDN, no network, no file beside
the page. Selecting (or hovering) a self-stress colours the joints that carry it in the
graph, marks the joint that relieves it, and leaves only its wrench drawn in 3D (a click on a
joint in 3D selects its self-stress; pointing at a joint or link names it); each 3D
layer (links, joints, axes, each self-stress, each idle axis) is toggled in MeshCat's
"Open Controls" panel.

The root element ``<main id="mechscrew">`` exposes what is drawn, for tests and scripts:
``data-redundancies`` (self-stresses drawn), ``data-idle-axes``, ``data-nodes``,
``data-edges``, the counts, ``data-samples`` / ``data-transitions`` of a sweep,
``data-shown`` (``analysed`` or the sample shown; ``page.html#sample=K`` opens on sample K),
``data-selected`` (the self-stress selected; ``page.html#joint=NAME`` selects that joint's, as a
click on it in 3D does), ``data-scene-radius`` (what the camera frames, in scene units),
and ``data-ready`` / ``data-errors`` (uncaught errors and ``console.error`` messages) /
``data-ready-ms`` (milliseconds from navigation start) once the scripts ran.
"""

from __future__ import annotations

import html
import importlib.util
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.exceptions import MechscrewError
from mechscrew.report import check as report
from mechscrew.report.opening import sentence
from mechscrew.view.assemble import assemble_panel
from mechscrew.view.assets import GLUE, STYLE
from mechscrew.view.graph import draw_graph
from mechscrew.view.scene import scene
from mechscrew.view.sweep import sweep_panel

if TYPE_CHECKING:
    from mechscrew.analysis.assemble import Assembly
    from mechscrew.analysis.check import Analysis
    from mechscrew.analysis.near import Decision
    from mechscrew.analysis.sweep import Sweep
    from urdf_ext import ClosedLoopModel
    from urdf_ext.visuals import Visual

__all__ = ["Page", "meshcat_bundle", "page"]

#: The rows of the report's table of counts the page shows (λ is in the source line; no ranks).
_COUNTS = tuple((label, key) for label, key in report.TABLE if key not in ("lambda", "motion_rank", "action_rank"))

@dataclass(frozen=True)
class Page:
    """An HTML page and what it draws.

    Attributes:
        html: The page, self-contained.
        redundancies: Self-stresses drawn (in 3D and listed).
        idle_axes: Idle spin axes drawn.
        nodes: Links in the graph.
        edges: Joints in the graph.
    """

    html: str
    redundancies: int
    idle_axes: int
    nodes: int
    edges: int


#: Widest graph drawn beside the report, under the 3D view [px] (shrunk a little to fit, or
#: scrolled); a wider one spans the page.
_BESIDE = 1100.0


def meshcat_bundle() -> Path:
    """The MeshCat viewer bundle (``meshcat/viewer/dist/main.min.js``) of the installed package.

    Raises:
        MechscrewError: ``meshcat`` is not installed (it is the ``view`` extra).
    """
    spec = importlib.util.find_spec("meshcat")
    locations = list(spec.submodule_search_locations or []) if spec is not None else []
    for folder in locations:
        bundle = Path(folder) / "viewer" / "dist" / "main.min.js"
        if bundle.is_file():
            return bundle
    raise MechscrewError("the page needs the MeshCat viewer bundle (package meshcat), which is not installed; "
                         "pip install 'mechscrew[view]'")


def _script_json(value: Any) -> str:
    """JSON safe inside a ``<script>`` element (no ``</`` can close it)."""
    return json.dumps(value, separators=(",", ":")).replace("</", "<\\/")


def _stress_items(analysis: Analysis) -> list[str]:
    items = []
    for k, stress in enumerate(analysis.local.redundancies, start=1):
        carried = stress.description or ", ".join(stress.joints)
        text = (f"<b>{html.escape(stress.kind)}</b> {html.escape(report.describe_axis(stress.axis))}, "
                f"relieved at <b>{html.escape(stress.joint)}</b>; carried by {html.escape(carried)}")
        items.append(f'<li data-stress="{k}" data-relief="{html.escape(stress.joint, quote=True)}" '
                     f"data-joints='{html.escape(json.dumps(list(stress.joints)), quote=True)}'>{text}</li>")
    return items


def _idle_items(analysis: Analysis) -> list[str]:
    items = []
    for k, idle in enumerate(analysis.local.idle_freedoms, start=1):
        items.append(f'<li class="idle" data-idle="{k}">{html.escape(report.describe_idle(idle))}</li>')
    return items


def _near_items(near: Sequence[Decision]) -> list[str]:
    items = []
    for k, decision in enumerate(near, start=1):
        fix = decision.fix_text()
        relief = decision.fix[0].joint if decision.fix else ""
        text = (f"<b>{html.escape(decision.label)}</b>, {decision.distance:.2g} rad: "
                f"{html.escape(', '.join(decision.joints))}" + (f"; exact if: {html.escape(fix)}" if fix else ""))
        items.append(f'<li data-near="{k}" data-relief="{html.escape(relief, quote=True)}" '
                     f"data-joints='{html.escape(json.dumps(list(decision.joints)), quote=True)}'>{text}</li>")
    return items


def page(analysis: Analysis, model: ClosedLoopModel, sweep: Sweep | None = None,
         visuals: Sequence[Visual] = (), assembly: Assembly | None = None) -> Page:
    """The page of ``analysis`` (of ``model``), at its analysed configuration.

    Args:
        analysis: The check's result.
        model: The mechanism.
        sweep: A sweep of the same model: its chart, and each sample selectable in 3D.
        assembly: An assembly assessment of the same model (:func:`mechscrew.assemble`): its
            misfit histogram and the redundancies that take the misfit, the largest highlighted.
        visuals: The description's link geometry (:func:`urdf_ext.visuals.read_visuals`).
    """
    bundle = meshcat_bundle().read_text(encoding="utf-8")
    q = kinematics.set_joint_values(model, np.asarray(model.q_ref, dtype=float), dict(analysis.configuration))
    near = analysis.near.near if analysis.near is not None else ()
    drawn = scene(model, q, analysis.local, visuals, near)
    graph = draw_graph(model, analysis.local)
    panel = sweep_panel(model, sweep, drawn.size) if sweep is not None else None
    commands = list(drawn.commands) + (list(panel.commands) if panel is not None else [])
    fields = report.to_dict(analysis)
    counts = analysis.local.counts
    notes = []
    if analysis.singular:
        notes.append(report.singular_line(counts, analysis.generic.counts))
    if analysis.ambiguous:
        notes.append("Ambiguous: a rank margin is too small to trust the counts.")
    if analysis.base != "fixed":
        notes.append(f"Base: {analysis.base}")
    given = analysis.near is not None and analysis.near.tolerance != DesignTolerance()
    within = analysis.near.within() if analysis.near is not None and given else {}
    head = ("<tr><th></th><th>here</th><th>within the tolerance</th></tr>" if within else "")
    rows = head + "".join(
        f'<tr><td>{html.escape(label)}</td><td class="n">{fields[key]}</td>'
        + (f'<td class="n">{within[key]}</td>' if key in within else ("<td></td>" if within else "")) + "</tr>"
        for label, key in _COUNTS)
    if analysis.near is not None and (given or near):
        tolerance = analysis.near.tolerance.describe(analysis.near.length)
        w = within
        notes.append(f"Within {tolerance}: F_N {w['net_freedom']}, C_N {w['redundant_constraints']}"
                     + (f" ({len(near)} decision(s) near)" if near else " (no decision changes)"))
    stresses = _stress_items(analysis)
    idle = _idle_items(analysis)
    attributes = {
        "data-model": analysis.model, "data-redundancies": drawn.redundancies, "data-idle-axes": drawn.idle_axes,
        "data-near": drawn.near,
        "data-nodes": graph.nodes, "data-edges": graph.edges, "data-net-freedom": counts.net_freedom,
        "data-redundant-constraints": counts.redundant_constraints, "data-idle": counts.idle,
        "data-mobility": counts.mobility, "data-samples": panel.samples if panel else 0,
        "data-transitions": panel.transitions if panel else 0, "data-shown": "analysed", "data-errors": "",
        "data-ready": "0", "data-selected": "", "data-scene-radius": f"{drawn.radius:.4g}",
    }
    root = " ".join(f'{key}="{html.escape(str(value), quote=True)}"' for key, value in attributes.items())
    title = html.escape(analysis.model)
    body = [
        "<!doctype html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>mechscrew: {title}</title><style>{STYLE}</style></head><body>",
        f'<main id="mechscrew" {root}>',
        f'<header><h1>{title}</h1><p class="verdict">{html.escape(sentence(analysis))}</p>',
        f'<p class="note">In Davies\' terms: {html.escape(report.verdict(counts))}</p>',
        *(f'<p class="note">{html.escape(n)}</p>' for n in notes),
        f'<p class="source">{html.escape(analysis.source)} · λ = {fields["lambda"]}</p></header>',
        '<section class="report"><h2>Counts</h2><table>', rows, "</table>",
        "<h2>Redundant constraints (self-stresses)</h2>",
        *([f"<ol>{''.join(stresses)}</ol>",
           "<p class=\"legend\">Select one (or click its joint in 3D): the joints that carry it turn red in the "
           "graph, the joint that relieves it (where a freedom would remove it) dark red, and only its wrench stays "
           "drawn in 3D; a red ball marks the point its force line passes through.</p>"] if stresses
          else ["<p>none</p>"]),
        "<h2>Idle freedoms</h2>", f"<ol>{''.join(idle)}</ol>" if idle else "<p>none</p>",
        *([] if assembly is None else [assemble_panel(assembly)]),
        *([] if not near else ["<h2>Near the tolerance</h2>", f"<ol>{''.join(_near_items(near))}</ol>",
                               '<p class="legend">Gold arrows in 3D: the change that makes each exact.</p>']),
        "</section>",
        '<section class="pictures"><div id="scene"><div id="scene-tip" hidden></div></div>',
        '<p class="legend">Drag to rotate, scroll to zoom; point at a joint or link for its name. Grey: links; '
        "spheres: joints (orange: loop joints); "
        "light grey: the description's visuals; "
        "blue/green: rotation/translation axes; red: force lines; purple: couples; green arrows: idle spin axes. "
        "Layers: Open Controls → Scene → meshcat.</p>",
        *([] if panel is None else [
            "<h2>Along the sweep</h2>", panel.svg,
            '<p class="legend">Select a sample (the dots under the axis) to see its pose in 3D; '
            '<button id="analysed-pose" type="button">back to the analysed pose</button></p>']),
        *([] if graph.width <= _BESIDE else ['</section><section class="graph-box">']),
        '<h2>Coupling graph</h2><div class="graph-scroll">', graph.svg, "</div>",
        '<p class="legend">Links are nodes (square: the ground), joints are edges, named with their type in '
        "brackets. Solid: tree joints; dashed orange: loop joints; shaded: blocks of loops; dashed green: idle "
        "groups.</p></section></main>",
        f"<script>{bundle}</script>",
        f'<script id="scene-data" type="application/json">{_script_json(commands)}</script>',
        f'<script id="scene-marks" type="application/json">{_script_json(list(drawn.marks))}</script>',
        f"<script>{GLUE}</script></body></html>",
    ]
    return Page("\n".join(body), drawn.redundancies, drawn.idle_axes, graph.nodes, graph.edges)
