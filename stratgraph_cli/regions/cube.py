"""Cube of Table I: the box |x_i| ≤ r_i about the frame origin, in Rⁿ (n ≥ 1).

On an orientation (``X.q``) the box bounds the rotation vector (axis · angle, rad) of
the object's frame relative to the region's frame: convert with
:func:`stratgraph_cli.regions.frames.orientation_to_rotvec` first.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions.base import Region, as_points, check_count, finite_nonnegative


class Cube(Region):
    """Axis-aligned box with half-extents ``r`` (one per dimension; m, rad, N, ...).

    The signed distance is the exact Euclidean box distance: outside, the distance to
    the nearest point of the box; inside, minus the distance to the nearest face.
    """

    kind = RegionKind.CUBE
    convex = True

    def __init__(self, r: Sequence[float]) -> None:
        half = tuple(finite_nonnegative(f"r[{i}]", v) for i, v in enumerate(r))
        if not half:
            raise ValueError("a Cube needs at least one half-extent (n ≥ 1)")
        self.r = half
        self.dim = len(half)
        self._r = np.array(half)

    def spec_params(self):
        return (("r", self.r),)

    def volume(self) -> float:
        return math.prod(2.0 * v for v in self.r)

    # ---- vectorised -------------------------------------------------------------------
    def distance_and_gradient(self, x):
        pts = as_points(x, self.dim)
        sign = np.where(pts < 0.0, -1.0, 1.0)
        q = np.abs(pts) - self._r
        excess = np.maximum(q, 0.0)
        out = np.linalg.norm(excess, axis=-1)
        worst = np.max(q, axis=-1)
        inside = worst <= 0.0
        d = np.where(inside, worst, out)
        grad = np.zeros_like(pts)
        outside = ~inside
        grad[outside] = excess[outside] / out[outside][:, None]
        if np.any(inside):
            face = np.argmax(q, axis=-1)
            onehot = np.arange(self.dim) == face[..., None]
            grad = np.where(inside[..., None] & onehot, 1.0, grad)
        return d, grad * sign

    def distance(self, x):
        pts = as_points(x, self.dim)
        q = np.abs(pts) - self._r
        worst = np.max(q, axis=-1)
        return np.where(worst <= 0.0, worst, np.linalg.norm(np.maximum(q, 0.0), axis=-1))

    def project(self, x):
        pts = as_points(x, self.dim)
        return np.clip(pts, -self._r, self._r)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(-self._r, self._r, size=(check_count(n), self.dim))

    # ---- scalar -----------------------------------------------------------------------
    def distance_and_gradient_one(self, x):
        r = self.r
        x = self._one(x)
        if len(r) == 3:  # a place in R³, the planner's inner loop: the same sums, unrolled
            return _distance_and_gradient_3(x, r)
        q = [abs(v) - h for v, h in zip(x, r)]
        worst = max(q)
        if worst <= 0.0:
            i = q.index(worst)
            g = [0.0] * len(r)
            g[i] = -1.0 if x[i] < 0.0 else 1.0
            return worst, tuple(g)
        excess = [v if v > 0.0 else 0.0 for v in q]
        out = math.hypot(*excess)
        return out, tuple([(-e if v < 0.0 else e) / out for e, v in zip(excess, x)])

    def distance_one(self, x):
        r = self.r
        x = self._one(x)
        if len(r) == 3:
            return _distance_3(x, r)
        q = [abs(v) - h for v, h in zip(x, r)]
        worst = max(q)
        if worst <= 0.0:
            return worst
        return math.hypot(*[v for v in q if v > 0.0])

    def project_one(self, x):
        x = self._one(x)
        return tuple([min(max(v, -h), h) for v, h in zip(x, self.r)])


def _distance_and_gradient_3(x: Sequence[float], r: tuple[float, float, float]) -> tuple[float, tuple]:
    """:meth:`Cube.distance_and_gradient_one` of a 3-dimensional box (the first face of
    the largest excess when inside, as ``max`` and ``index`` pick it)."""
    x0, x1, x2 = x
    q0, q1, q2 = abs(x0) - r[0], abs(x1) - r[1], abs(x2) - r[2]
    if q0 <= 0.0 and q1 <= 0.0 and q2 <= 0.0:
        if q0 >= q1 and q0 >= q2:
            return q0, (-1.0 if x0 < 0.0 else 1.0, 0.0, 0.0)
        if q1 >= q2:
            return q1, (0.0, -1.0 if x1 < 0.0 else 1.0, 0.0)
        return q2, (0.0, 0.0, -1.0 if x2 < 0.0 else 1.0)
    e0, e1, e2 = (q0 if q0 > 0.0 else 0.0), (q1 if q1 > 0.0 else 0.0), (q2 if q2 > 0.0 else 0.0)
    out = math.hypot(e0, e1, e2)
    return out, ((-e0 if x0 < 0.0 else e0) / out, (-e1 if x1 < 0.0 else e1) / out, (-e2 if x2 < 0.0 else e2) / out)


def _distance_3(x: Sequence[float], r: tuple[float, float, float]) -> float:
    """:meth:`Cube.distance_one` of a 3-dimensional box, unrolled."""
    x0, x1, x2 = x
    q0, q1, q2 = abs(x0) - r[0], abs(x1) - r[1], abs(x2) - r[2]
    if q0 <= 0.0 and q1 <= 0.0 and q2 <= 0.0:
        return max(q0, q1, q2)
    return math.hypot(*[v for v in (q0, q1, q2) if v > 0.0])
