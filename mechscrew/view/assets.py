"""The page's style sheet and the script that ties its parts together (see :mod:`mechscrew.view.html`).

The script draws the MeshCat commands; frames the camera on the mechanism whatever the pane's
shape; links each self-stress in the list to the graph's joints and the 3D layers; names the
joint or link under the pointer in 3D and selects a joint's self-stress on a click (or on
``#joint=NAME`` in the URL); shows a sweep sample's pose on a click (or ``#sample=K``); and, on
``#geometry``, writes the graph's drawn geometry (``data-box`` on each label, ``data-points`` on
each edge) for tests.
"""

from mechscrew.view.labels import EDGE_FONT, FONT, NODE_FONT

__all__ = ["GLUE", "STYLE"]

STYLE = """
body{font:14px/1.4 system-ui,sans-serif;margin:0;color:#222;background:#fafafa}
main{display:grid;grid-template-columns:minmax(320px,1fr) 2fr;gap:12px;padding:12px}
header{grid-column:1/3}h1{font-size:20px;margin:0}h2{font-size:15px;margin:12px 0 4px}
.assembly .verdict{font-size:14px;font-weight:600}.assembly tr.top td{font-weight:600;background:#fde0dd}
.verdict{font-size:16px;font-weight:600;margin:4px 0}.note{color:#8a5300}.source{color:#666;font-size:12px}
table{border-collapse:collapse}td{padding:1px 10px 1px 0}td.n{text-align:right;font-variant-numeric:tabular-nums}
ol{padding-left:22px;margin:0}li{cursor:pointer;padding:2px 4px;border-radius:3px}
li:hover,li.selected{background:#fde2e2}li.idle:hover{background:#e0f3e0}li[data-near]:hover{background:#fdf3d0}
th{text-align:right;font-weight:600;padding-right:10px}
#scene{position:relative;width:100%;height:460px;border:1px solid #ccc;background:#fff;overflow:hidden}
#scene-tip{position:absolute;z-index:2;pointer-events:none;background:#222;color:#fff;font-size:12px;
padding:2px 6px;border-radius:3px;white-space:nowrap}#scene-tip[hidden]{display:none}
#scene canvas{width:100%!important;height:100%!important;display:block}
.graph-box{grid-column:1/3}.graph-scroll{overflow:auto}
.graph{display:block;height:auto;border:1px solid #ccc;background:#fff}
.graph .edge path{fill:none;stroke:#777;stroke-width:2}.graph .edge.loop path{stroke:#f28e2b;stroke-dasharray:6 4}
.graph text{font-family:FONT;text-anchor:middle;dominant-baseline:central;paint-order:stroke;stroke:#fff;
stroke-width:3px;stroke-linejoin:round}.graph .edge-label{font-size:EDGE_SIZEpx;fill:#444}.graph .kind{fill:#888}
.graph .node-label{font-size:NODE_SIZEpx;fill:#111}
.graph .edge.carry path{stroke:#e15759;stroke-width:4}.graph .edge.relief path{stroke:#b00020;stroke-width:6}
.graph .node circle{fill:#4e79a7}.graph .node.ground rect{fill:#333}
.graph .block{fill:#eef2f7;stroke:#d5dde8}.graph .idle{fill:none;stroke:#2ca02c;stroke-width:2;stroke-dasharray:4 3}
.legend{font-size:12px;color:#555}
.sweep{display:block;width:100%;height:auto;border:1px solid #ccc;background:#fff}
.sweep .sample{cursor:pointer}.sweep .sample.selected use,.sweep .sample.selected path{fill:#e15759!important;
stroke:#e15759!important}button{font:inherit;margin:4px 0}
""".replace("FONT", FONT).replace("EDGE_SIZE", f"{EDGE_FONT:g}").replace("NODE_SIZE", f"{NODE_FONT:g}")

GLUE = r"""
(function () {
  var root = document.getElementById("mechscrew");
  var errors = [];
  function record(message) { errors.push(String(message)); root.dataset.errors = errors.join("; "); }
  window.addEventListener("error", function (e) { record(e.message); });
  var consoleError = console.error;
  console.error = function () {  // what a script logs as an error counts as one
    record(Array.prototype.join.call(arguments, " "));
    consoleError.apply(console, arguments);
  };
  var viewer = null;
  try {
    viewer = new MeshCat.Viewer(document.getElementById("scene"));
    var commands = JSON.parse(document.getElementById("scene-data").textContent);
    for (var i = 0; i < commands.length; i++) { viewer.handle_command(commands[i]); }
    viewer.handle_command({type: "set_property", path: "/Grid", property: "visible", value: false});
    var pane = document.getElementById("scene");
    var radius = Number(root.dataset.sceneRadius) || 1.5;
    var frame = function () {  // the whole mechanism in view, whatever the pane's shape
      var w = Math.max(pane.clientWidth, 1), h = Math.max(pane.clientHeight, 1);
      var camera = viewer.camera;
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      viewer.renderer.setSize(w, h);
      var half = camera.fov * Math.PI / 360, across = Math.atan(Math.tan(half) * w / h);
      var distance = 1.15 * radius / Math.sin(Math.min(half, across));
      var norm = Math.sqrt(2.0 * 2.0 + 1.4 * 1.4 + 1.7 * 1.7);
      viewer.handle_command({type: "set_property", path: "/Cameras/default/rotated/<object>", property: "position",
                             value: [2.0 * distance / norm, 1.4 * distance / norm, 1.7 * distance / norm]});
      viewer.set_dirty();
    };
    viewer.set_3d_pane_size = frame;  // MeshCat's own sizes the view by the window's height
    // MeshCat calls it on its first animation frame and on every resize: no layout is forced here
  } catch (e) { record(e); }
  var stresses = document.querySelectorAll("li[data-stress]");
  document.querySelectorAll("li[data-near]").forEach(function (item) {
    var joints = JSON.parse(item.dataset.joints);
    item.addEventListener("mouseenter", function () {
      edges.forEach(function (edge) {
        edge.classList.toggle("carry", joints.indexOf(edge.dataset.joint) >= 0);
        edge.classList.toggle("relief", edge.dataset.joint === item.dataset.relief);
      });
    });
    item.addEventListener("mouseleave", function () { show(selected); });
  });
  var edges = document.querySelectorAll(".graph .edge");
  function show(k) {
    var item = k ? document.querySelector('li[data-stress="' + k + '"]') : null;
    var carry = item ? JSON.parse(item.dataset.joints) : [];
    var relief = item ? item.dataset.relief : null;
    edges.forEach(function (edge) {
      edge.classList.toggle("carry", carry.indexOf(edge.dataset.joint) >= 0);
      edge.classList.toggle("relief", edge.dataset.joint === relief);
    });
    stresses.forEach(function (other) {
      other.classList.toggle("selected", other === item);
      if (viewer) {
        viewer.handle_command({type: "set_property", path: "/meshcat/redundancies/" + other.dataset.stress,
                               property: "visible", value: !item || other === item});
      }
    });
  }
  var selected = null;
  function choose(k) { selected = selected === k ? null : k; show(selected); root.dataset.selected = selected || ""; }
  stresses.forEach(function (item) {
    item.addEventListener("mouseenter", function () { show(item.dataset.stress); });
    item.addEventListener("mouseleave", function () { show(selected); });
    item.addEventListener("click", function () { choose(item.dataset.stress); });
  });
  function stressOf(joint) {  // the self-stress this joint relieves, else the first it carries
    var found = null;
    stresses.forEach(function (item) { if (!found && item.dataset.relief === joint) { found = item; } });
    stresses.forEach(function (item) {
      if (!found && JSON.parse(item.dataset.joints).indexOf(joint) >= 0) { found = item; }
    });
    return found ? found.dataset.stress : null;
  }
  var marks = JSON.parse(document.getElementById("scene-marks").textContent);
  var tip = document.getElementById("scene-tip");
  function under(event) {  // the joint or link drawn nearest the pointer, within 16 px
    if (!viewer) { return null; }
    var rect = pane.getBoundingClientRect(), camera = viewer.camera;
    camera.updateMatrixWorld();
    var world = viewer.scene_tree.find(["meshcat"]).object.matrixWorld.elements;
    var view = camera.matrixWorldInverse.elements, lens = camera.projectionMatrix.elements;
    function times(m, p) {
      return [0, 1, 2, 3].map(function (r) {
        return m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] * p[3];
      });
    }
    var best = null, nearest = 16;
    marks.forEach(function (mark) {
      var clip = times(lens, times(view, times(world, mark.at.concat([1]))));
      if (clip[3] <= 0) { return; }
      var x = (clip[0] / clip[3] + 1) / 2 * rect.width, y = (1 - clip[1] / clip[3]) / 2 * rect.height;
      var d = Math.hypot(x - (event.clientX - rect.left), y - (event.clientY - rect.top));
      if (d < nearest || (best && best.kind === "link" && mark.kind === "joint" && d < 16)) {
        best = mark; nearest = d;  // a joint before the link it is on
      }
    });
    return best;
  }
  if (viewer) {
    pane.addEventListener("mousemove", function (event) {
      var mark = under(event);
      if (!mark) { tip.hidden = true; return; }
      tip.textContent = mark.kind === "joint" ? "joint " + mark.name + " (" + mark.type
        + (mark.loop ? ", loop joint" : "") + ")" + (stressOf(mark.name) ? ": click for its self-stress" : "")
        : "link " + mark.name;
      var rect = pane.getBoundingClientRect();
      tip.style.left = (event.clientX - rect.left + 12) + "px"; tip.style.top = (event.clientY - rect.top + 12) + "px";
      tip.hidden = false;
    });
    pane.addEventListener("mouseleave", function () { tip.hidden = true; });
    var pressed = null;  // a drag (turning the view) is no click
    pane.addEventListener("mousedown", function (event) { pressed = [event.clientX, event.clientY]; });
    pane.addEventListener("click", function (event) {
      if (pressed && Math.hypot(event.clientX - pressed[0], event.clientY - pressed[1]) > 4) { return; }
      var mark = under(event);
      if (mark && mark.kind === "joint" && stressOf(mark.name)) { choose(stressOf(mark.name)); }
    });
  }
  var joint = /^#joint=(.+)$/.exec(window.location.hash);  // as a click on that joint in 3D
  if (joint && stressOf(decodeURIComponent(joint[1]))) { choose(stressOf(decodeURIComponent(joint[1]))); }
  var layers = ["links", "joints", "axes", "redundancies", "idle"];
  var samples = document.querySelectorAll(".sweep .sample");
  var shown = null;
  function pose(k) {
    if (!viewer) { return; }
    layers.forEach(function (layer) {
      viewer.handle_command({type: "set_property", path: "/meshcat/" + layer, property: "visible", value: k === null});
    });
    if (shown !== null) {
      viewer.handle_command({type: "set_property", path: "/meshcat/samples/" + shown, property: "visible",
                             value: false});
    }
    if (k !== null) {
      viewer.handle_command({type: "set_property", path: "/meshcat/samples/" + k, property: "visible", value: true});
    }
    shown = k;
    samples.forEach(function (c) { c.classList.toggle("selected", c.dataset.sample === k); });
    root.dataset.shown = k === null ? "analysed" : k;
  }
  samples.forEach(function (c) { c.addEventListener("click", function () { pose(c.dataset.sample); }); });
  var back = document.getElementById("analysed-pose");
  if (back) { back.addEventListener("click", function () { pose(null); }); }
  var wanted = /^#sample=(\d+)$/.exec(window.location.hash);  // a link to one sample's pose
  if (wanted && document.querySelector('.sweep .sample[data-sample="' + wanted[1] + '"]')) { pose(wanted[1]); }
  if (window.location.hash === "#geometry") {  // the graph's drawn geometry, for tests (it costs a layout)
    document.querySelectorAll(".graph text").forEach(function (text) {
      var b = text.getBBox();
      text.dataset.box = [b.x, b.y, b.width, b.height].map(function (v) { return v.toFixed(1); }).join(" ");
    });
    edges.forEach(function (edge) {
      var path = edge.querySelector("path"), length = path.getTotalLength(), points = [];
      for (var i = 0; i <= 8; i++) {
        var p = path.getPointAtLength(length * i / 8);
        points.push(p.x.toFixed(1), p.y.toFixed(1));
      }
      edge.dataset.points = points.join(" ");
    });
  }
  root.dataset.errors = errors.join("; ");
  root.dataset.readyMs = String(Math.round(performance.now()));  // from navigation start to here
  root.dataset.ready = "1";
})();
"""
