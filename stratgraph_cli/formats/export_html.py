"""A trajectory as a self-contained 3-D HTML animation: robot, objects and active regions,
beside the strategy graph.

The page is the page of ``stratgraph view`` (:func:`stratgraph_cli.world.viewer.render_html`:
the robot's and the scene's collision primitives, orbit/zoom/pan, painter's algorithm)
with an animation added: per frame the placement of every geometry, the wireframes of
the position and orientation regions of the arcs active at the frame's time (eq. 3 with
the trajectory's node times), a play/pause button and a time slider. Given the
(expanded) strategy graph, a side panel shows its Graphviz drawing (inline SVG) with
the node last reached and the arcs being followed highlighted as the time moves, and
a selector switches between the nominal plan and the plan of each branch (a
conditional arc taken). Everything is embedded (JSON and SVG in the page); no network
access, no external scripts.
"""

from __future__ import annotations

import html
import json
import math
import os
import re

import graphviz
import numpy as np

from stratgraph_cli.files import write_atomic
from stratgraph_cli.lang.emit import constraint_text
from stratgraph_cli.formats.trajectory import Trajectory
from stratgraph_cli.model.constraints import Quantity, RegionKind
from stratgraph_cli.model.graph import StrategyGraph
from stratgraph_cli.model.lower import lower
from stratgraph_cli.model.render import render_graph
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.world.viewer import render_html, triangulate
from stratgraph_cli.world.phases import full_configurations, phase_slices, scene_phases

#: Most animation frames embedded (the trajectory is subsampled evenly beyond that).
MAX_FRAMES = 240
#: Length (m) of the drawn axis cone of an orientation region.
CONE_LENGTH = 0.12
_SEGMENTS = 24


def _circle(radius: float, z: float) -> list[list[float]]:
    return [[radius * math.cos(2 * math.pi * k / _SEGMENTS), radius * math.sin(2 * math.pi * k / _SEGMENTS), z]
            for k in range(_SEGMENTS + 1)]


def region_lines(kind: RegionKind, params: dict, quantity: Quantity) -> list[list[list[float]]]:
    """Polylines (region frame, m) outlining a region: rings and edges of Table I's shapes;
    a direction cone on an orientation is drawn :data:`CONE_LENGTH` long at the object."""
    if quantity is Quantity.ORIENTATION and kind is RegionKind.CONE:
        lines = []
        for angle in {params["a0"], min(params["a1"], math.pi)}:
            r, z = CONE_LENGTH * math.sin(angle), CONE_LENGTH * math.cos(angle)
            ring = _circle(r, z)
            lines.append(ring)
            lines += [[[0.0, 0.0, 0.0], ring[k]] for k in range(0, _SEGMENTS, _SEGMENTS // 4)]
        return lines
    if kind is RegionKind.SPHERE:
        r = params["r1"]
        ring = _circle(r, 0.0)
        return [ring, [[p[0], 0.0, p[1]] for p in ring], [[0.0, p[0], p[1]] for p in ring]]
    if kind is RegionKind.CUBE:
        hx, hy, hz = (list(params["r"]) + [0.0, 0.0])[:3]
        corners = [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        edges = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
        return [[corners[a], corners[b]] for a, b in edges]
    if kind is RegionKind.CYLINDER:
        h = params["h"] / 2
        lines = [_circle(r, z) for r in {params["r0"], params["r1"]} if r > 0 for z in (-h, h)]
        r = params["r1"]
        lines += [[[r * math.cos(a), r * math.sin(a), -h], [r * math.cos(a), r * math.sin(a), h]]
                  for a in (0, math.pi / 2, math.pi, 3 * math.pi / 2)]
        return lines
    h = params["h"]  # a solid cone on a position
    lines = []
    for angle in {params["a0"], min(params["a1"], math.pi / 2)}:
        lines.append(_circle(h * math.tan(angle) if angle < math.pi / 2 else h, h))
    return lines


def _frames(times: np.ndarray) -> np.ndarray:
    """Indices of the samples shown as frames (all, or evenly subsampled, the last kept)."""
    if len(times) <= MAX_FRAMES:
        return np.arange(len(times))
    return np.unique(np.round(np.linspace(0, len(times) - 1, MAX_FRAMES)).astype(int))


def _placement(m) -> list[float]:
    """Rotation (row-major) and translation of an SE3 or 4×4 matrix, rounded."""
    if isinstance(m, np.ndarray):
        rot, pos = m[:3, :3], m[:3, 3]
    else:
        rot, pos = m.rotation, m.translation
    return [round(float(v), 4) for v in (*rot.ravel(), *pos)]


def _node_time(node_times: dict[str, float], var: str) -> float | None:
    name = var[: -len(SPLIT_SUFFIX)] if var.endswith(SPLIT_SUFFIX) else var
    return node_times.get(name)


def animation_data(trajectory, robot, scene, tdcsp=None, graph: StrategyGraph | None = None) -> dict:
    """The animation's JSON: local geometry, per-frame placements, regions and their spans,
    node times and arc spans of the nominal plan, and the same for each branch (``branches``)."""
    world = robot.collision_world(scene)
    shapes = [triangulate(shape) for shape in world.shapes()]
    used = [i for i, (verts, _) in enumerate(shapes) if verts]
    arcs = [(a.source, a.target) for a in graph.arcs] if graph is not None else []
    data = _plan_data(trajectory, robot, scene, tdcsp, used, arcs)
    data["label"] = "nominal plan"
    data["local"] = [[round(float(v), 5) for v in np.asarray(shapes[i][0]).ravel()] for i in used]
    data["branches"] = []
    for branch in trajectory.branches:
        taken = _branch_trajectory(trajectory, branch)
        plan = _plan_data(taken, robot, scene, tdcsp, used, arcs + [(branch.source, branch.target)])
        plan["label"] = f"branch {branch.source} -> {branch.target} (priority {branch.priority})"
        data["branches"].append(plan)
    return data


def _branch_trajectory(trajectory, branch) -> Trajectory:
    """The motion when the conditional arc of ``branch`` is taken: the nominal plan up to
    the branch's first sample, then the branch (its node times after the nominal's before)."""
    path = branch.path
    keep = trajectory.times < path.times[0] if len(path.times) else np.ones(len(trajectory.times), bool)
    before = {k: v for k, v in trajectory.node_times.items() if v <= path.times[0]} if len(path.times) else {}
    return Trajectory(trajectory.robot, trajectory.strategy, trajectory.joint_names,
                      np.concatenate([trajectory.times[keep], path.times]),
                      np.concatenate([trajectory.positions[keep], path.positions]),
                      {**before, **path.node_times}, trajectory.planner, scene=trajectory.scene,
                      pick_ups=list(branch.pick_ups))


def _plan_data(trajectory, robot, scene, tdcsp, used: list[int], arcs: list[tuple[str, str]]) -> dict:
    times = np.asarray(trajectory.times, dtype=float)
    configs = full_configurations(robot, scene.start, trajectory.joint_names, times, trajectory.positions, times,
                                  "trajectory")
    frames = _frames(times)
    phases = scene_phases(scene, trajectory.pick_ups)
    slices = phase_slices(times, phases)
    placements = []
    buffers = {}
    for k in frames:
        phase = next(s for part, s in slices if part.start <= k < part.stop)
        if id(phase) not in buffers:
            buffers[id(phase)] = robot.collision_world(phase)
        placed = buffers[id(phase)].placements(configs[k])
        placements.append([_placement(placed[i]) for i in used])
    node_times = {k: float(v) for k, v in trajectory.node_times.items()}
    return {
        "times": [round(float(times[k]), 6) for k in frames],
        "placements": placements,
        "regions": _regions(trajectory, tdcsp, configs, frames, slices),
        "node_times": node_times,
        "arcs": [[a, b, node_times[a], node_times[b]] for a, b in arcs
                 if a in node_times and b in node_times and node_times[a] <= node_times[b]],
    }


def _regions(trajectory, tdcsp, configs, frames, slices) -> list[dict]:
    """The drawn regions of the TDCSP's arcs, each with its time span and per-frame pose."""
    regions = []
    for arc in (tdcsp.arcs if tdcsp is not None else ()):
        start, end = _node_time(trajectory.node_times, arc.source), _node_time(trajectory.node_times, arc.target)
        for c in arc.constraints:
            q = c.obj.quantity
            if q not in (Quantity.POSITION, Quantity.ORIENTATION) or start is None or end is None:
                continue
            if q is Quantity.ORIENTATION and c.region.kind is not RegionKind.CONE:
                continue
            offset = c.region.frame.offset.matrix()
            ref = c.region.frame
            origin = slices[0][1]  # `at start(X)`: X's frame at the start configuration of the first scene
            poses = []
            for k in frames:
                phase = next(s for part, s in slices if part.start <= k < part.stop)
                if ref.start:
                    phase, at_q = origin, np.asarray(origin.start, dtype=float)
                else:
                    at_q = configs[k]
                if q is Quantity.ORIENTATION:  # the cone of directions drawn at the object
                    frame = np.eye(4) if c.region.frame.is_world else phase.frame_pose(
                        c.region.frame.subject, c.region.frame.frame, at_q) @ offset
                    phase = next(s for part, s in slices if part.start <= k < part.stop)
                    at = phase.frame_pose(c.obj.subject, c.obj.frame, configs[k])
                    frame = frame.copy()
                    frame[:3, 3] = at[:3, 3]
                elif c.region.frame.is_world:
                    frame = offset
                else:
                    frame = phase.frame_pose(c.region.frame.subject, c.region.frame.frame, at_q) @ offset
                poses.append(_placement(frame))
            regions.append({"label": constraint_text(c), "arc": arc.label or f"{arc.source} -> {arc.target}",
                            "from": start, "to": end,
                            "lines": [[[round(v, 4) for v in p] for p in line]
                                      for line in region_lines(c.region.kind, c.region.param_dict, q)],
                            "poses": poses})
    return regions


def graph_svg(graph: StrategyGraph) -> str:
    """The Graphviz drawing of the expanded ``graph`` as an inline ``<svg>`` element that
    scales to its container; a paragraph naming the cause when Graphviz cannot draw it."""
    try:
        svg = graphviz.Source(render_graph(graph, expand=True, layout="tb")).pipe(format="svg", encoding="utf-8")
    except (graphviz.ExecutableNotFound, graphviz.CalledProcessError) as exc:
        return f"<p>strategy graph not drawn: {html.escape(str(exc).splitlines()[0])}</p>"
    svg = svg[svg.index("<svg"):]
    return re.sub(r'<svg width="[^"]*" height="[^"]*"', '<svg', svg, count=1)


def render_animation(trajectory, robot, scene, tdcsp=None, graph: StrategyGraph | None = None) -> str:
    """The complete HTML page animating ``trajectory`` (see the module documentation).

    ``graph`` is the expanded strategy graph (drawn, and lowered when ``tdcsp`` is None).
    """
    if tdcsp is None and graph is not None:
        tdcsp = lower(graph)
    times = np.asarray(trajectory.times, dtype=float)
    q0 = full_configurations(robot, scene.start, trajectory.joint_names, times[:1], trajectory.positions[:1],
                             times[:1], "trajectory")[0]
    title = f"{trajectory.strategy} on {robot.name} in {scene.path.name}"
    payload = json.dumps(animation_data(trajectory, robot, scene, tdcsp, graph), separators=(",", ":"))
    panel = _PANEL.replace("__GRAPH__", graph_svg(graph) if graph is not None else
                           "<p>give the strategy (export --strategy FILE.sg) to see its graph</p>")
    return render_html(robot, q0, scene, title=title, overlay=_CONTROLS, panel=panel,
                       script=_ANIMATION.replace("__ANIM__", payload.replace("</", "<\\/")))


def export_html(trajectory, robot, scene, path: str | os.PathLike, tdcsp=None,
                graph: StrategyGraph | None = None) -> None:
    """Write the animation page of ``trajectory`` to ``path`` atomically (``graph``: the
    expanded strategy graph, for the side panel)."""
    write_atomic(path, render_animation(trajectory, robot, scene, tdcsp, graph))


_CONTROLS = """<div id="anim" style="position:absolute;left:8px;bottom:28px;right:8px;display:flex;gap:8px;align-items:center">
<button id="play">play</button><input id="slider" type="range" min="0" value="0" style="flex:1">
<span id="clock" style="min-width:90px"></span></div>
"""

_PANEL = """<style>
#panel h2{font-size:14px;margin:2px 0 6px}
#where{margin:6px 0;line-height:1.5}#where b{color:#b8400b}
#active{color:#444;margin:6px 0 8px;font-size:12px}
#graph svg{width:100%;height:auto}
#graph g.node.current ellipse,#graph g.node.current polygon,#graph g.node.current path{fill:#ffd43b;stroke:#d9480f;stroke-width:3}
#graph g.edge.active path{stroke:#d9480f;stroke-width:3}
#graph g.edge.active polygon{fill:#d9480f;stroke:#d9480f}
#graph g.edge.active text{fill:#b8400b}
</style>
<h2>strategy graph</h2>
<label>plan <select id="plan"></select></label>
<div id="where">node <b id="current-node">-</b> · arc <b id="current-arc">-</b></div>
<div id="active"></div>
<div id="graph">__GRAPH__</div>
"""

# Runs after the viewer's script: reuses its globals (DATA, tris, draw, basis, project, cx).
_ANIMATION = """<script>
"use strict";
const ANIM = __ANIM__;
const PLANS = [ANIM].concat(ANIM.branches || []);
const slider = document.getElementById("slider"), clock = document.getElementById("clock");
const activeBox = document.getElementById("active"), playButton = document.getElementById("play");
const planBox = document.getElementById("plan");
const nodeLabel = document.getElementById("current-node"), arcLabel = document.getElementById("current-arc");
const svgNodes = new Map(), svgEdges = new Map();
document.querySelectorAll("#graph g.node").forEach(g => {
  const t = g.querySelector("title"); if (t) svgNodes.set(t.textContent, g);
});
document.querySelectorAll("#graph g.edge").forEach(g => {
  const t = g.querySelector("title"); if (!t) return;
  const key = t.textContent;
  if (!svgEdges.has(key)) svgEdges.set(key, []);
  svgEdges.get(key).push(g);
});
PLANS.forEach((p, i) => { const o = document.createElement("option"); o.value = i; o.textContent = p.label; planBox.appendChild(o); });
let plan = PLANS[0], frame = 0, playing = false, lastTick = null;
function locate(now) {
  // the node reached last and the arcs being followed at time now (s)
  const eps = 1e-6;
  let node = null, best = -Infinity;
  Object.entries(plan.node_times).forEach(([name, t]) => { if (t <= now + eps && t >= best) { best = t; node = name; } });
  let arcs = plan.arcs.filter(([a, b, ta, tb]) => ta <= now + eps && now < tb - eps);
  if (!arcs.length) arcs = plan.arcs.filter(([a, b, ta, tb]) => b === node && tb <= now + eps && ta < tb);
  return {node, arcs};
}
function highlight(now) {
  const {node, arcs} = locate(now);
  svgNodes.forEach((g, name) => g.classList.toggle("current", name === node));
  const keys = new Set(arcs.map(([a, b]) => a + "->" + b));
  svgEdges.forEach((list, key) => list.forEach(g => g.classList.toggle("active", keys.has(key))));
  nodeLabel.textContent = node || "-";
  arcLabel.textContent = keys.size ? [...keys].map(k => k.replace("->", " -> ")).join(", ") : "-";
}
function applyFrame(f) {
  frame = f;
  tris.length = 0;
  ANIM.local.forEach((v, mi) => {
    const P = plan.placements[f][mi], w = new Array(v.length);
    for (let i = 0; i < v.length; i += 3) {
      const x = v[i], y = v[i + 1], z = v[i + 2];
      w[i] = P[0] * x + P[1] * y + P[2] * z + P[9];
      w[i + 1] = P[3] * x + P[4] * y + P[5] * z + P[10];
      w[i + 2] = P[6] * x + P[7] * y + P[8] * z + P[11];
    }
    const t = DATA.meshes[mi].t;
    for (let i = 0; i < t.length; i += 3) {
      const a = t[i] * 3, b = t[i + 1] * 3, c = t[i + 2] * 3;
      tris.push({m: mi, p: [w[a], w[a + 1], w[a + 2], w[b], w[b + 1], w[b + 2], w[c], w[c + 1], w[c + 2]]});
    }
  });
  const now = plan.times[f];
  clock.textContent = now.toFixed(2) + " s";
  slider.value = f;
  const active = plan.regions.filter(r => r.from - 1e-4 <= now && now <= r.to + 1e-4);
  activeBox.textContent = active.length ? "active: " + active.map(r => r.label).join(" · ") : "";
  highlight(now);
  draw();
}
function selectPlan(i) {
  const now = plan.times.length ? plan.times[frame] : 0;
  plan = PLANS[i];
  slider.max = plan.times.length - 1;
  let f = 0;
  while (f + 1 < plan.times.length && plan.times[f + 1] <= now) f++;
  if (plan.times.length) applyFrame(f);
}
const drawScene = draw;
draw = function () {
  drawScene();
  if (!plan.times.length) return;
  const now = plan.times[frame], B = basis();
  cx.lineWidth = 1.5;
  plan.regions.forEach(r => {
    if (now < r.from - 1e-4 || now > r.to + 1e-4) return;
    const P = r.poses[frame];
    cx.strokeStyle = "rgba(120,40,160,0.85)";
    r.lines.forEach(line => {
      cx.beginPath();
      line.forEach(([x, y, z], k) => {
        const s = project(B, P[0] * x + P[1] * y + P[2] * z + P[9], P[3] * x + P[4] * y + P[5] * z + P[10],
                          P[6] * x + P[7] * y + P[8] * z + P[11]);
        if (k === 0) cx.moveTo(s[0], s[1]); else cx.lineTo(s[0], s[1]);
      });
      cx.stroke();
    });
  });
  cx.lineWidth = 1;
};
function tick(stamp) {
  if (!playing) return;
  if (lastTick !== null) {
    const target = plan.times[frame] + (stamp - lastTick) / 1000;
    let f = frame;
    while (f + 1 < plan.times.length && plan.times[f + 1] <= target) f++;
    if (f === plan.times.length - 1 && plan.times[f] <= target) { playing = false; playButton.textContent = "play"; }
    if (f !== frame) { applyFrame(f); lastTick = stamp; }
  } else lastTick = stamp;
  requestAnimationFrame(tick);
}
playButton.addEventListener("click", () => {
  playing = !playing; playButton.textContent = playing ? "pause" : "play"; lastTick = null;
  if (playing && frame === plan.times.length - 1) applyFrame(0);
  if (playing) requestAnimationFrame(tick);
});
slider.addEventListener("input", () => applyFrame(Number(slider.value)));
planBox.addEventListener("change", () => selectPlan(Number(planBox.value)));
slider.max = plan.times.length - 1;
if (plan.times.length) applyFrame(0);
</script>
"""
