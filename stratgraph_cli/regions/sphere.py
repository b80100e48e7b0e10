"""Sphere of Table I: the shell r0 ≤ ‖x‖ ≤ r1 about the frame origin, in Rⁿ (n ≥ 2)."""

from __future__ import annotations

import math
import numpy as np

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions.base import (
    Region,
    as_points,
    ball_volume,
    check_count,
    finite_nonnegative,
    uniform_directions,
)


class Sphere(Region):
    """Spherical shell with radii ``r0 ≤ r1`` (m) centred at the region frame's origin.

    The signed distance is exact: ``r0 − ‖x‖`` inside the hole, ``‖x‖ − r1`` outside,
    minus the distance to the nearer surface inside the shell (with ``r0 = 0`` there is
    no inner surface). At the centre, where the direction is undefined, the gradient
    and the projection use the last axis (+z in 3-D).
    """

    kind = RegionKind.SPHERE

    def __init__(self, r0: float, r1: float, dim: int = 3) -> None:
        if dim < 2:
            raise ValueError(f"a Sphere needs n ≥ 2 dimensions, got {dim}")
        self.r0 = finite_nonnegative("r0", r0)
        self.r1 = finite_nonnegative("r1", r1)
        if self.r1 < self.r0:
            raise ValueError(f"Sphere needs r1 ≥ r0, got r0={self.r0}, r1={self.r1}")
        self.dim = int(dim)
        self.convex = self.r0 == 0.0  # a ball; a shell is not convex

    def spec_params(self):
        return (("r0", self.r0), ("r1", self.r1))

    def volume(self) -> float:
        return ball_volume(self.dim) * (self.r1**self.dim - self.r0**self.dim)

    # ---- vectorised -------------------------------------------------------------------
    def _radial(self, x):
        pts = as_points(x, self.dim)
        rho = np.linalg.norm(pts, axis=-1)
        unit = np.zeros_like(pts)
        unit[..., -1] = 1.0
        nz = rho > 0.0
        unit[nz] = pts[nz] / rho[nz][:, None]
        return pts, rho, unit

    def distance_and_gradient(self, x):
        _, rho, unit = self._radial(x)
        outer = rho - self.r1  # > 0 outside
        inner = self.r0 - rho  # > 0 in the hole
        if self.r0 > 0.0:
            use_inner = inner > outer
            d = np.where(use_inner, inner, outer)
            sign = np.where(use_inner, -1.0, 1.0)
        else:
            d, sign = outer, np.ones_like(rho)
        return d, unit * sign[..., None]

    def distance(self, x):
        return self.distance_and_gradient(x)[0]

    def project(self, x):
        _, rho, unit = self._radial(x)
        return unit * np.clip(rho, self.r0, self.r1)[..., None]

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        count = check_count(n)
        k = self.dim
        rho = (self.r0**k + rng.random(count) * (self.r1**k - self.r0**k)) ** (1.0 / k)
        return uniform_directions(rng, count, k) * rho[:, None]

    # ---- scalar -----------------------------------------------------------------------
    def distance_and_gradient_one(self, x):
        x = self._one(x)
        rho = math.hypot(*x)
        if rho == 0.0:
            unit = [0.0] * (self.dim - 1) + [1.0]
            return (self.r0, tuple([-u for u in unit])) if self.r0 > 0.0 else (-self.r1, tuple(unit))
        outer = rho - self.r1
        inner = self.r0 - rho
        if self.r0 > 0.0 and inner > outer:
            k = -1.0 / rho
            return inner, tuple([v * k for v in x])
        k = 1.0 / rho
        return outer, tuple([v * k for v in x])

    def distance_one(self, x):
        x = self._one(x)
        rho = math.hypot(*x)
        outer = rho - self.r1
        inner = self.r0 - rho
        return inner if self.r0 > 0.0 and inner > outer else outer

    def project_one(self, x):
        x = self._one(x)
        rho = math.hypot(*x)
        if rho == 0.0:
            return (0.0,) * (self.dim - 1) + (self.r0,)
        r = min(max(rho, self.r0), self.r1)
        return tuple([v * (r / rho) for v in x])
