"""A self-contained HTML page drawing a robot's and a scene's collision geometry in 3-D.

The page embeds the triangulated primitives (world coordinates, m) as JSON and draws
them on a 2-D canvas with a small painter's-algorithm renderer: drag to orbit, wheel
to zoom, shift-drag to pan. No network access, no external scripts.
"""

from __future__ import annotations

import html
import json
import math

import coal
import numpy as np
from scipy.spatial import ConvexHull

from stratgraph_cli.world.collision import CollisionWorld
from stratgraph_cli.world.model import Robot

COLOURS = {
    "robot": "#9aa4b1",
    "arm": "#e08a3c",
    "hand": "#d4b43c",
    "held": "#4caf50",
    "object": "#4f8fd6",
    "obstacle": "#c0504d",
}


def _box(hx: float, hy: float, hz: float) -> tuple[list, list]:
    v = [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for a, b, c, d in faces for t in ((a, b, c), (a, c, d))]
    return v, tris


def _lathe(profile: list[tuple[float, float]], segments: int = 14) -> tuple[list, list]:
    """Surface of revolution about z of a (radius, z) profile running bottom to top."""
    verts, tris = [], []
    for r, z in profile:
        for k in range(segments):
            a = 2 * math.pi * k / segments
            verts.append([r * math.cos(a), r * math.sin(a), z])
    for i in range(len(profile) - 1):
        for k in range(segments):
            a, b = i * segments + k, i * segments + (k + 1) % segments
            c, d = a + segments, b + segments
            tris += [(a, b, d), (a, d, c)]
    bottom, top = len(verts), len(verts) + 1
    verts += [[0.0, 0.0, profile[0][1]], [0.0, 0.0, profile[-1][1]]]
    last = (len(profile) - 1) * segments
    for k in range(segments):
        tris.append((bottom, (k + 1) % segments, k))
        tris.append((top, last + k, last + (k + 1) % segments))
    return verts, tris


def _cap(radius: float, centre: float, sign: float, rings: int = 4) -> list[tuple[float, float]]:
    return [(radius * math.cos(t), centre + sign * radius * math.sin(t))
            for t in (math.pi / 2 * (1 - i / rings) for i in range(rings + 1))]


def triangulate(geometry: coal.CollisionGeometry) -> tuple[list, list]:
    """Vertices (local frame, m) and triangles of a coal shape (meshes: their convex hull)."""
    if isinstance(geometry, coal.Box):
        return _box(*geometry.halfSide)
    if isinstance(geometry, coal.Sphere):
        r = geometry.radius
        return _lathe(_cap(r, 0.0, -1.0)[:-1] + list(reversed(_cap(r, 0.0, 1.0))))
    if isinstance(geometry, coal.Capsule):
        r, h = geometry.radius, geometry.halfLength
        return _lathe(_cap(r, -h, -1.0) + list(reversed(_cap(r, h, 1.0))))
    if isinstance(geometry, coal.Cylinder):
        r, h = geometry.radius, geometry.halfLength
        return _lathe([(r, -h), (r, h)])
    if hasattr(geometry, "vertices"):
        points = np.asarray(geometry.vertices(), dtype=float)
        hull = ConvexHull(points)
        used = sorted(set(hull.simplices.ravel()))
        index = {v: i for i, v in enumerate(used)}
        return points[used].tolist(), [tuple(index[v] for v in s) for s in hull.simplices]
    return [], []


def _robot_kind(robot: Robot, world: CollisionWorld, index: int) -> tuple[str, str]:
    """Colour class of a robot geometry: on an arm's joints, on a hand's joints (mimics included), or fixed."""
    model = robot.model
    joint = world.geometry.geometryObjects[index].parentJoint
    for mimicking, mimicked in zip(model.mimicking_joints, model.mimicked_joints):
        if joint == mimicking:
            joint = mimicked
    for manipulator in robot.manipulators.values():
        if joint in {model.getJointId(j) for j in manipulator.joints}:
            return ("arm" if manipulator.is_arm else "hand"), manipulator.name
    return "robot", ""


def scene_meshes(robot: Robot, q: np.ndarray, scene=None) -> list[dict]:
    """One entry per collision geometry at ``q``: name, kind, colour, world vertices, triangles."""
    world = robot.collision_world(scene)
    n_robot = robot.geometry.ngeoms
    held = {o.name for o in scene.objects.values() if o.is_held} if scene is not None else set()
    obstacles = {o.name for o in scene.obstacles} if scene is not None else set()
    out = []
    for i, (name, shape, placement) in enumerate(zip(world.shape_names, world.shapes(), world.placements(q))):
        verts, tris = triangulate(shape)
        if not verts:
            continue
        world_verts = (np.asarray(verts) @ placement.rotation.T + placement.translation).round(5)
        if i < n_robot:
            kind, owner = _robot_kind(robot, world, i)
        else:
            kind = "held" if name in held else "obstacle" if name in obstacles else "object"
            owner = ""
        label = name + (f" ({owner})" if owner else "")
        out.append({"name": label, "kind": kind, "colour": COLOURS[kind],
                    "v": world_verts.ravel().tolist(), "t": [int(k) for tri in tris for k in tri]})
    return out


def render_html(robot: Robot, q: np.ndarray, scene=None, title: str | None = None, *, overlay: str = "",
                panel: str = "", script: str = "") -> str:
    """The complete HTML page of the robot (and scene) at configuration ``q``.

    ``overlay`` is HTML laid over the 3-D view (controls), ``panel`` HTML of a side panel
    to its right (none if empty), ``script`` a ``<script>`` run after the viewer's own,
    which may use its globals (``DATA``, ``tris``, ``draw``, ``basis``, ``project``, ``cx``).
    """
    meshes = scene_meshes(robot, q, scene)
    heading = title or f"{robot.name}" + (f" in {scene.path.name}" if scene is not None else "")
    legend = "".join(f'<span><i style="background:{c}"></i>{k}</span>' for k, c in COLOURS.items())
    payload = json.dumps({"meshes": meshes}, separators=(",", ":"))
    aside = f'<aside id="panel">{panel}</aside>' if panel else ""
    return (_PAGE.replace("__TITLE__", html.escape(heading))
            .replace("__LEGEND__", legend)
            .replace("__OVERLAY__", overlay)
            .replace("__PANEL__", aside)
            .replace("__SCRIPT__", script)
            .replace("__DATA__", payload.replace("</", "<\\/")))


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>
body{margin:0;font:13px sans-serif;background:#f4f5f7;color:#222;overflow:hidden;display:flex;height:100vh}
#view{position:relative;flex:1;min-width:0}
#panel{width:42%;max-width:760px;overflow:auto;background:#fff;border-left:1px solid #d5d8dd;padding:8px;box-sizing:border-box}
#bar{position:absolute;left:8px;top:6px;right:8px;pointer-events:none}
#bar h1{font-size:15px;margin:0 0 4px}
#legend span{margin-right:12px}#legend i{display:inline-block;width:11px;height:11px;margin-right:4px;vertical-align:-1px}
#hover{position:absolute;right:8px;bottom:6px;color:#555}
canvas{display:block}
</style></head><body>
<div id="view"><div id="bar"><h1>__TITLE__</h1><div id="legend">__LEGEND__</div>
<div style="color:#666">drag: orbit · shift-drag: pan · wheel: zoom · z up, floor grid 0.1 m, world axes 0.2 m</div></div>
<div id="hover"></div>
<canvas id="c"></canvas>__OVERLAY__</div>__PANEL__
<script>
"use strict";
const DATA = __DATA__;
const cv = document.getElementById("c"), cx = cv.getContext("2d");
let W = 0, H = 0;
const tris = [];
let lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
DATA.meshes.forEach((m, mi) => {
  const v = m.v;
  for (let i = 0; i < v.length; i += 3) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], v[i + k]); hi[k] = Math.max(hi[k], v[i + k]); }
  for (let i = 0; i < m.t.length; i += 3) {
    const a = m.t[i] * 3, b = m.t[i + 1] * 3, c = m.t[i + 2] * 3;
    tris.push({m: mi, p: [v[a], v[a + 1], v[a + 2], v[b], v[b + 1], v[b + 2], v[c], v[c + 1], v[c + 2]]});
  }
});
const rgb = h => [parseInt(h.slice(1, 3), 16), parseInt(h.slice(3, 5), 16), parseInt(h.slice(5, 7), 16)];
const colours = DATA.meshes.map(m => rgb(m.colour));
const centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5);
let az = 1.25, el = 0.35, zoom = 1.0, pan = [0, 0];
const light = [0.4, -0.5, 0.77];
function basis() {
  const ca = Math.cos(az), sa = Math.sin(az), ce = Math.cos(el), se = Math.sin(el);
  const f = [ce * ca, ce * sa, se];            // from the centre towards the eye
  const r = [-sa, ca, 0];
  const u = [-se * ca, -se * sa, ce];
  return {f, r, u};
}
function project(B, x, y, z) {
  const d = [x - centre[0], y - centre[1], z - centre[2]];
  const s = Math.min(W, H) / extent * 0.8 * zoom;
  const dist = extent * 2.5, depth = dist - (d[0] * B.f[0] + d[1] * B.f[1] + d[2] * B.f[2]);
  const k = s * dist / Math.max(depth, 1e-3);
  return [W / 2 + pan[0] + k * (d[0] * B.r[0] + d[1] * B.r[1] + d[2] * B.r[2]),
          H / 2 + pan[1] - k * (d[0] * B.u[0] + d[1] * B.u[1] + d[2] * B.u[2]), depth];
}
function draw() {
  cx.fillStyle = "#f4f5f7"; cx.fillRect(0, 0, W, H);
  const B = basis();
  cx.strokeStyle = "#d5d8dd"; cx.lineWidth = 1;     // ground grid at the lowest point (the floor)
  const gz = Math.min(lo[2], 0);
  const g0 = Math.floor((centre[0] - extent) * 10) / 10, g1 = Math.floor((centre[1] - extent) * 10) / 10;
  for (let i = 0; i <= 20 * extent; i++) {
    const a = project(B, g0 + i * 0.1, g1, gz), b = project(B, g0 + i * 0.1, g1 + 2 * extent, gz);
    const c = project(B, g0, g1 + i * 0.1, gz), d = project(B, g0 + 2 * extent, g1 + i * 0.1, gz);
    cx.beginPath(); cx.moveTo(a[0], a[1]); cx.lineTo(b[0], b[1]); cx.moveTo(c[0], c[1]); cx.lineTo(d[0], d[1]); cx.stroke();
  }
  const list = [];
  for (const t of tris) {
    const p = t.p;
    const a = project(B, p[0], p[1], p[2]), b = project(B, p[3], p[4], p[5]), c = project(B, p[6], p[7], p[8]);
    const ux = p[3] - p[0], uy = p[4] - p[1], uz = p[5] - p[2], vx = p[6] - p[0], vy = p[7] - p[1], vz = p[8] - p[2];
    let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const n = Math.hypot(nx, ny, nz) || 1; nx /= n; ny /= n; nz /= n;
    const shade = 0.45 + 0.55 * Math.abs(nx * light[0] + ny * light[1] + nz * light[2]);
    list.push([(a[2] + b[2] + c[2]) / 3, a, b, c, t.m, shade]);
  }
  list.sort((x, y) => y[0] - x[0]);
  for (const [, a, b, c, m, shade] of list) {
    const col = colours[m];
    cx.fillStyle = `rgb(${col[0] * shade | 0},${col[1] * shade | 0},${col[2] * shade | 0})`;
    cx.beginPath(); cx.moveTo(a[0], a[1]); cx.lineTo(b[0], b[1]); cx.lineTo(c[0], c[1]); cx.closePath();
    cx.fill(); cx.strokeStyle = cx.fillStyle; cx.stroke();
  }
  const o = project(B, 0, 0, 0);                    // world axes, 0.2 m
  [[0.2, 0, 0, "#d33"], [0, 0.2, 0, "#3a3"], [0, 0, 0.2, "#33d"]].forEach(([x, y, z, s]) => {
    const e = project(B, x, y, z); cx.strokeStyle = s; cx.lineWidth = 2.5;
    cx.beginPath(); cx.moveTo(o[0], o[1]); cx.lineTo(e[0], e[1]); cx.stroke(); cx.lineWidth = 1;
  });
}
const viewBox = document.getElementById("view");
function resize() { W = cv.width = viewBox.clientWidth; H = cv.height = viewBox.clientHeight; draw(); }
let drag = null;
cv.addEventListener("mousedown", e => { drag = {x: e.clientX, y: e.clientY, shift: e.shiftKey}; });
window.addEventListener("mouseup", () => { drag = null; });
window.addEventListener("mousemove", e => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y; drag.x = e.clientX; drag.y = e.clientY;
  if (drag.shift) { pan[0] += dx; pan[1] += dy; } else { az -= dx * 0.008; el = Math.max(-1.5, Math.min(1.5, el + dy * 0.008)); }
  draw();
});
cv.addEventListener("wheel", e => { e.preventDefault(); zoom *= Math.exp(-e.deltaY * 0.001); draw(); }, {passive: false});
document.getElementById("hover").textContent = DATA.meshes.length + " collision geometries, " + tris.length + " triangles";
window.addEventListener("resize", resize);
resize();
</script>__SCRIPT__</body></html>
"""
