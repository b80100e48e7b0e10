"""The smallest region of a type enclosing given values (eq. 2, for one frame H).

Points are already in the candidate frame (use :mod:`stratgraph_cli.regions.frames`);
the frame itself is fixed here, and learning optimises it around :func:`fit_volume`.
Every region type's volume grows with each of its size parameters (r1, h, a1, r_i) and
shrinks with r0 and a0, so the tightest bounds of the points are optimal.

Cones and cylinders have their base at z = 0 of the frame: points below it cannot be
enclosed in this frame (:class:`InfeasibleFit`, or volume inf from :func:`fit_volume`).
With ``margin = 0`` a fit may be degenerate (r1 = r0, a1 = a0, volume 0), which Table I
does not admit for written regions: pass a margin to emit valid ones.
"""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions.base import Region
from stratgraph_cli.regions.cone import Cone, DirectionCone
from stratgraph_cli.regions.cube import Cube
from stratgraph_cli.regions.cylinder import Cylinder
from stratgraph_cli.regions.sphere import Sphere


class InfeasibleFit(ValueError):
    """No region of the requested type encloses the points in the given frame."""


def _points(points) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 1:
        pts = pts[None, :]
    if pts.ndim != 2 or pts.shape[0] == 0:
        raise ValueError(f"fit needs a non-empty (N, n) array of points, got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise ValueError("fit needs finite points")
    return pts


def _base_check(kind: RegionKind, z: np.ndarray) -> None:
    low = float(z.min())
    if low < 0.0:
        raise InfeasibleFit(
            f"{kind.value} fit: points lie below the region's base z = 0 (min z = {low:.6g} m); move the frame"
        )


def fit(
    kind: RegionKind, points, margin: float = 0.0, *, directions: bool = False, angle_margin: float = 0.0
) -> Region:
    """Smallest ``kind`` region in the points' frame that encloses all ``points`` (N, n).

    ``margin`` (m, or the points' unit) widens length bounds (r0 − margin clipped at 0,
    r1, r_i and h + margin); ``angle_margin`` (rad) widens a cone's angles. With
    ``directions=True`` a Cone is fitted to directions (``X.q`` axis vectors): a
    :class:`DirectionCone` on their angles only. Sphere: r0/r1 = min/max ‖x‖; Cube:
    r_i = max |x_i|; Cylinder: r0/r1 = min/max distance from the z axis, h = max z;
    Cone: a0/a1 = min/max angle to +z (points at the apex fit any angle), h = max z.
    """
    kind = RegionKind(kind)
    pts = _points(points)
    n = pts.shape[1]
    if margin < 0.0 or angle_margin < 0.0:
        raise ValueError("fit margins must be ≥ 0")
    if kind is RegionKind.CUBE:
        return Cube(tuple(float(v) + margin for v in np.max(np.abs(pts), axis=0)))
    if kind is RegionKind.SPHERE:
        rho = np.linalg.norm(pts, axis=1)
        return Sphere(max(float(rho.min()) - margin, 0.0), float(rho.max()) + margin, n)
    s = np.linalg.norm(pts[:, :-1], axis=1)
    z = pts[:, -1]
    if kind is RegionKind.CYLINDER:
        if n < 3:
            raise ValueError(f"a Cylinder needs n ≥ 3 dimensions, got {n}")
        _base_check(kind, z)
        return Cylinder(max(float(s.min()) - margin, 0.0), float(s.max()) + margin, float(z.max()) + margin, n)
    keep = (s > 0.0) | (z != 0.0)
    theta = np.arctan2(s[keep], z[keep])
    lo = max(float(theta.min()) - angle_margin, 0.0) if theta.size else 0.0
    hi = float(theta.max()) + angle_margin if theta.size else angle_margin
    if directions:
        if not theta.size:
            raise ValueError("a direction Cone fit needs at least one non-zero direction")
        return DirectionCone(lo, min(hi, math.pi), n)
    _base_check(kind, z)
    if lo >= math.pi / 2:
        raise InfeasibleFit("Cone fit: every point lies in the base plane z = 0 (angle 90°); move the frame")
    return Cone(lo, hi, float(z.max()) + margin, n)


def fit_volume(kind: RegionKind, points, margin: float = 0.0, **options) -> float:
    """Volume μ of :func:`fit` (the objective of eq. 2), inf where no region fits."""
    try:
        return fit(kind, points, margin, **options).volume()
    except InfeasibleFit:
        return math.inf
