"""Region catalogue shared by the regions tests: every type, hollow and solid, in several dimensions."""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, Sphere

#: Bounded regions of every type (positions), with ids for readable test names.
BOUNDED = {
    "sphere-shell-3d": Sphere(0.3, 0.8),
    "sphere-ball-3d": Sphere(0.0, 0.5),
    "sphere-shell-2d": Sphere(0.2, 1.0, dim=2),
    "sphere-shell-5d": Sphere(0.4, 0.9, dim=5),
    "cube-3d": Cube((0.1, 0.4, 0.25)),
    "cube-1d": Cube((0.7,)),
    "cube-4d": Cube((0.3, 0.2, 0.5, 0.1)),
    "cone-solid-3d": Cone(0.0, math.radians(30), 0.6),
    "cone-hollow-3d": Cone(math.radians(20), math.radians(50), 0.5),
    "cone-solid-2d": Cone(0.0, math.radians(40), 0.8, dim=2),
    "cone-hollow-4d": Cone(math.radians(10), math.radians(35), 0.7, dim=4),
    "cylinder-solid-3d": Cylinder(0.0, 0.3, 0.5),
    "cylinder-annulus-3d": Cylinder(0.15, 0.35, 0.2),
    "cylinder-annulus-4d": Cylinder(0.1, 0.4, 0.6, dim=4),
}

#: Direction cones (orientation axes), measured in angle on the unit sphere.
DIRECTIONS = {
    "dircone-cap-3d": DirectionCone(0.0, math.radians(30)),
    "dircone-band-3d": DirectionCone(math.radians(70), math.radians(120)),
    "dircone-lower-3d": DirectionCone(math.radians(100), math.pi),
    "dircone-band-2d": DirectionCone(math.radians(20), math.radians(80), dim=2),
    "dircone-band-4d": DirectionCone(math.radians(40), math.radians(100), dim=4),
}


def bounding_box(region) -> tuple[np.ndarray, np.ndarray]:
    """An axis-aligned box (lo, hi) that encloses a bounded position region, for Monte-Carlo."""
    n = region.dim
    if isinstance(region, Sphere):
        return -np.full(n, region.r1), np.full(n, region.r1)
    if isinstance(region, Cube):
        r = np.array(region.r)
        return -1.2 * r, 1.2 * r
    if isinstance(region, Cylinder):
        lo = np.r_[-np.full(n - 1, region.r1), 0.0]
        return lo, np.r_[np.full(n - 1, region.r1), region.h]
    reach = region.h * math.tan(region.a1)
    return np.r_[-np.full(n - 1, reach), 0.0], np.r_[np.full(n - 1, reach), region.h]
