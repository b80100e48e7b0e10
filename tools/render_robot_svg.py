"""Draw a URDF's primitive collision shapes as an orthographic SVG, for looking at a model.

    python tools/render_robot_svg.py URDF -o out.svg [--config robot.yaml:home] [--view front,side,top]
        [--focus FRAME --size 0.4] [--set JOINT=VALUE ...]

Spheres and cylinders (their exact orthographic silhouettes) are painted back to front;
frames given with ``--mark`` are drawn as small labelled crosses. Turn the SVG into a
PNG with ``chromium --headless --screenshot=out.png out.svg``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml
from scipy.spatial import ConvexHull

from urdf_kit import write_text

# view name → (image right axis, image up axis) in world coordinates; depth = right × up
VIEWS = {
    "front": ((0, 1, 0), (0, 0, 1)),    # looking along −x (from in front of the robot)
    "side": ((1, 0, 0), (0, 0, 1)),     # looking along +y (from the right)
    "top": ((0, -1, 0), (1, 0, 0)),     # looking down
}
PALETTE = ("#e07b39", "#5b8bd9", "#6ab04c", "#b05bd9", "#d9c25b", "#59c1c1", "#d95b7a", "#8c8c8c")


def shapes_in_world(model, geom, q):
    """(kind, world transform, size, link name) of every collision object at configuration q."""
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, geom, gdata)
    out = []
    for g, placement in zip(geom.geometryObjects, gdata.oMg):
        shape = g.geometry
        link = model.frames[g.parentFrame].name
        kind = shape.getNodeType().name
        if kind == "GEOM_SPHERE":
            out.append(("sphere", placement.homogeneous, (shape.radius,), link))
        elif kind in ("GEOM_CYLINDER", "GEOM_CAPSULE"):
            out.append(("cylinder", placement.homogeneous, (shape.radius, 2.0 * shape.halfLength), link))
    return out


def silhouette(kind, transform, size, right, up):
    """Image-plane outline (N×2) and depth of one primitive."""
    centre = transform[:3, 3]
    depth = float(centre @ np.cross(right, up))
    if kind == "sphere":
        angles = np.linspace(0, 2 * math.pi, 32, endpoint=False)
        c = np.array([centre @ right, centre @ up])
        return c + size[0] * np.column_stack([np.cos(angles), np.sin(angles)]), depth
    radius, length = size
    rot = transform[:3, :3]
    angles = np.linspace(0, 2 * math.pi, 24, endpoint=False)
    rim = np.column_stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)]) * radius
    pts = []
    for z in (-length / 2, length / 2):
        world = (rot @ (rim + [0, 0, z]).T).T + centre
        pts.append(np.column_stack([world @ right, world @ up]))
    pts = np.vstack(pts)
    hull = ConvexHull(pts)
    return pts[hull.vertices], depth


def render(model, geom, q, views, marks, focus=None, size=None, px=420, in_frame=None) -> str:
    """SVG of the views side by side; ``in_frame``: view axes taken in that frame, not the world."""
    panels = []
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    objects = shapes_in_world(model, geom, q)
    links = sorted({o[3] for o in objects})
    colour = {link: PALETTE[i % len(PALETTE)] for i, link in enumerate(links)}
    for index, view in enumerate(views):
        right, up = (np.array(v, float) for v in VIEWS[view])
        if in_frame is not None:
            rot = data.oMf[model.getFrameId(in_frame)].rotation
            right, up = rot @ right, rot @ up
        drawn = [(*silhouette(k, t, s, right, up), link) for k, t, s, link in objects]
        every = np.vstack([d[0] for d in drawn])
        if focus is not None:
            c = data.oMf[model.getFrameId(focus)].translation
            c2 = np.array([c @ right, c @ up])
            lo, hi = c2 - size, c2 + size
        else:
            lo, hi = every.min(axis=0) - 0.05, every.max(axis=0) + 0.05
        scale = px / float(max(hi - lo))
        ox = index * (px + 20)

        def to_px(p):
            return ox + (p[:, 0] - lo[0]) * scale, px - (p[:, 1] - lo[1]) * scale

        items = [f'<rect x="{ox}" y="0" width="{px}" height="{px}" fill="white" stroke="black"/>',
                 f'<text x="{ox + 6}" y="16" font-size="14">{view}</text>']
        for outline, _, link in sorted(drawn, key=lambda d: d[1]):
            x, y = to_px(outline)
            points = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(x, y))
            items.append(f'<polygon points="{points}" fill="{colour[link]}" fill-opacity="0.85" '
                         f'stroke="black" stroke-width="0.5"><title>{link}</title></polygon>')
        for name in marks:
            p = data.oMf[model.getFrameId(name)].translation
            x, y = to_px(np.array([[p @ right, p @ up]]))
            items.append(f'<path d="M{x[0] - 5:.1f},{y[0]:.1f}h10M{x[0]:.1f},{y[0] - 5:.1f}v10" stroke="red"/>'
                         f'<text x="{x[0] + 4:.1f}" y="{y[0] - 4:.1f}" font-size="9" fill="red">{name}</text>')
        panels.append(f'<g clip-path="url(#c{index})"><clipPath id="c{index}"><rect x="{ox}" y="0" '
                      f'width="{px}" height="{px}"/></clipPath>{"".join(items)}</g>')
    width = len(views) * (px + 20)
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{px}" '
            f'viewBox="0 0 {width} {px}">{"".join(panels)}</svg>\n')


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("urdf", type=Path)
    parser.add_argument("-o", "--output", type=Path, required=True)
    parser.add_argument("--package-dir", action="append", default=[])
    parser.add_argument("--config", help="ROBOT_YAML:NAME of a named configuration")
    parser.add_argument("--set", action="append", default=[], help="JOINT=VALUE (rad)")
    parser.add_argument("--view", default="front,side,top")
    parser.add_argument("--mark", action="append", default=[], help="frame to mark")
    parser.add_argument("--focus", help="frame at the centre of every view")
    parser.add_argument("--size", type=float, default=0.3, help="half width of a focused view (m)")
    parser.add_argument("--in-frame", help="take the view axes in this frame (e.g. a palm)")
    args = parser.parse_args()
    try:
        model = pin.buildModelFromUrdf(str(args.urdf), mimic=True)
        geom = pin.buildGeomFromUrdf(model, str(args.urdf), pin.COLLISION, package_dirs=args.package_dir)
    except ValueError as exc:
        parser.error(f"{args.urdf}: not a loadable URDF: {str(exc).splitlines()[0]}")
    values: dict[str, float] = {}
    if args.config:
        path, _, name = args.config.rpartition(":")
        configurations = (yaml.safe_load(Path(path).read_text()) or {}).get("configurations", {}) if path else {}
        if name not in configurations:
            parser.error(f"--config {args.config}: no configuration {name!r} (known: {', '.join(configurations) or 'none'})")
        values.update(configurations[name])
    for item in args.set:
        joint, _, value = item.partition("=")
        try:
            values[joint] = float(value)
        except ValueError:
            parser.error(f"--set {item}: expected JOINT=VALUE (rad or m)")
    for joint in values:
        if not model.existJointName(joint):
            parser.error(f"no joint {joint!r} in {args.urdf.name}")
    for frame in [*args.mark, args.focus, args.in_frame]:
        if frame is not None and not model.existFrame(frame):
            parser.error(f"no frame {frame!r} in {args.urdf.name}")
    q = pin.neutral(model)
    for joint, value in values.items():
        j = model.joints[model.getJointId(joint)]
        if j.nq == 1:
            q[j.idx_q] = value
    try:
        write_text(args.output, render(model, geom, q, args.view.split(","), args.mark, args.focus, args.size,
                                       in_frame=args.in_frame))
    except OSError as exc:  # write_atomic's CannotWrite is an OSError too
        parser.error(str(exc))

if __name__ == "__main__":
    main()
