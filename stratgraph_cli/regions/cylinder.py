"""Cylinder of Table I: radial distance r0 ≤ s ≤ r1 from the z axis, 0 ≤ z ≤ h, n ≥ 3.

In Rⁿ the axis is the last coordinate and ``s`` the norm of the other n − 1.
"""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions.axisymmetric import AxisymmetricRegion
from stratgraph_cli.regions.base import ball_volume, check_count, finite_nonnegative, uniform_directions


class Cylinder(AxisymmetricRegion):
    """Annular cylinder about +z with radii ``r0 ≤ r1`` and height ``h`` (m), base at z = 0.

    The signed distance is exact (see :mod:`stratgraph_cli.regions.axisymmetric`); on
    the axis the gradient and projection use the first axis (+x) as radial direction.
    """

    kind = RegionKind.CYLINDER

    def __init__(self, r0: float, r1: float, h: float, dim: int = 3) -> None:
        if dim < 3:
            raise ValueError(f"a Cylinder needs n ≥ 3 dimensions, got {dim}")
        self.r0 = finite_nonnegative("r0", r0)
        self.r1 = finite_nonnegative("r1", r1)
        self.h = finite_nonnegative("h", h)
        if self.r1 < self.r0:
            raise ValueError(f"Cylinder needs r1 ≥ r0, got r0={self.r0}, r1={self.r1}")
        self.dim = int(dim)
        self._hollow = self.r0 > 0.0
        self.convex = not self._hollow

    # The section is the rectangle [r0, r1] × [0, h]: the 2-D box distance, in closed form.
    def _section_query(self, s, z):
        du, dl, dt, db = s - self.r1, self.r0 - s, z - self.h, -z
        ss = np.where(du >= dl, 1.0, -1.0)
        sz = np.where(dt >= db, 1.0, -1.0)
        qs, qz = np.maximum(du, dl), np.maximum(dt, db)
        es, ez = np.maximum(qs, 0.0), np.maximum(qz, 0.0)
        out = np.hypot(es, ez)
        outside = out > 0.0
        safe = np.where(outside, out, 1.0)
        if not self._hollow:  # the axis is no boundary
            qs, ss = du, np.ones_like(du)
        radial = qs >= qz
        d = np.where(outside, out, np.maximum(qs, qz))
        gs = np.where(outside, ss * es / safe, np.where(radial, ss, 0.0))
        gz = np.where(outside, sz * ez / safe, np.where(radial, 0.0, sz))
        return d, gs, gz, s - ss * es, z - sz * ez

    def _section_one(self, s: float, z: float):
        du, dl, dt, db = s - self.r1, self.r0 - s, z - self.h, -z
        qs, ss = (du, 1.0) if du >= dl else (dl, -1.0)
        qz, sz = (dt, 1.0) if dt >= db else (db, -1.0)
        if qs > 0.0 or qz > 0.0:
            es = qs if qs > 0.0 else 0.0
            ez = qz if qz > 0.0 else 0.0
            out = math.hypot(es, ez)
            return out, ss * es / out, sz * ez / out, False, s - ss * es, z - sz * ez
        if not self._hollow:
            qs, ss = du, 1.0
        if qs >= qz:
            return qs, ss, 0.0, True, s, z
        return qz, 0.0, sz, True, s, z

    def spec_params(self):
        return (("r0", self.r0), ("r1", self.r1), ("h", self.h))

    def volume(self) -> float:
        m = self.dim - 1
        return ball_volume(m) * (self.r1**m - self.r0**m) * self.h

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Uniform in volume: z ~ U(0, h); s^{n-1} ~ U(r0^{n-1}, r1^{n-1}) (s = √U(r0², r1²)
        in 3-D), since the annulus area below radius s grows as s^{n-1}."""
        count = check_count(n)
        m = self.dim - 1
        s = (self.r0**m + rng.random(count) * (self.r1**m - self.r0**m)) ** (1.0 / m)
        z = rng.random(count) * self.h
        return np.concatenate([uniform_directions(rng, count, m) * s[:, None], z[:, None]], axis=1)
