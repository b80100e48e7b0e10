"""Cone of Table I: the angle to the +z axis in [a0, a1] (rad), in Rⁿ (n ≥ 2).

Two readings, chosen by the constrained quantity:

* :class:`Cone` on a position (or any vector ``X.r``, ``X.v``, ``X.f``): the solid
  ``{x : a0 ≤ ∠(x, +z) ≤ a1, 0 ≤ z ≤ h}`` with its apex at the frame origin. Only
  points with z ≥ 0 can lie in it, so an effective ``a1`` is ``min(a1, π/2)``; with
  ``a1 ≥ π/2`` the solid reaches out sideways without bound (volume inf, no sampling).
  A position cone needs ``a0 < π/2``.
* :class:`DirectionCone` on a direction (``X.q``: the object's axis, +z unless the
  knowledge base names another, expressed in the region frame): only the angle counts,
  ``h`` is ignored. The angle from an axis lies in [0, π], so ``a1 ≥ π`` admits every
  angle above ``a0``. Its distance is the angle (rad) to the nearest boundary angle,
  i.e. the geodesic distance on the unit sphere; its "volume" the solid angle.

In Rⁿ the axis is the last coordinate (the second one for n = 2).
"""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions.axisymmetric import AxisymmetricRegion, Edge
from stratgraph_cli.regions.base import (
    Region,
    as_points,
    ball_volume,
    check_count,
    finite_nonnegative,
    sphere_area,
    uniform_directions,
)

_RIGHT = math.pi / 2
#: Angles this close to π/2 (position cones) or π (direction cones) count as reaching it.
_ANGLE_EPS = 1e-12


def _check_angles(a0: float, a1: float, dim: int) -> tuple[float, float]:
    if dim < 2:
        raise ValueError(f"a Cone needs n ≥ 2 dimensions, got {dim}")
    lo, hi = finite_nonnegative("a0", a0), finite_nonnegative("a1", a1)
    if hi < lo:
        raise ValueError(f"Cone needs a1 ≥ a0, got a0={lo}, a1={hi}")
    return lo, hi


class Cone(AxisymmetricRegion):
    """Solid cone about +z, apex at the origin: angle in [a0, a1] (rad), 0 ≤ z ≤ h (m).

    The signed distance is exact in every dimension (the section in the (s, z) plane is
    the triangle apex, (h·tan a0, h), (h·tan a1, h)); see
    :mod:`stratgraph_cli.regions.axisymmetric`.
    """

    kind = RegionKind.CONE

    def __init__(self, a0: float, a1: float, h: float, dim: int = 3) -> None:
        self.a0, self.a1 = _check_angles(a0, a1, dim)
        self.h = finite_nonnegative("h", h)
        if self.a0 >= _RIGHT - _ANGLE_EPS:
            raise ValueError(
                f"a position Cone needs a0 < 90° (points with z ≥ 0 only), got a0={math.degrees(self.a0):g}°"
            )
        self.dim = int(dim)
        self.unbounded = self.a1 >= _RIGHT - _ANGLE_EPS
        a0, h = self.a0, self.h
        c0, s0 = math.cos(a0), math.sin(a0)
        self._t0 = math.tan(a0)
        top_left = (h * self._t0, h)
        if self.unbounded:
            self._t1 = math.inf
            side = Edge((0.0, 0.0), (1.0, 0.0), math.inf, (0.0, -1.0), True)
            side_plane = (0.0, -1.0, 0.0)
        else:
            c1, s1 = math.cos(self.a1), math.sin(self.a1)
            self._t1 = math.tan(self.a1)
            side = Edge((0.0, 0.0), (s1, c1), h / c1, (c1, -s1), True)
            side_plane = (c1, -s1, 0.0)
        self._set_section(
            [
                Edge((0.0, 0.0), (s0, c0), h / c0, (-c0, s0), a0 > 0.0),
                side,
                Edge(top_left, (1.0, 0.0), math.inf if self.unbounded else h * (self._t1 - self._t0), (0.0, 1.0), True),
            ],
            [(-c0, s0, 0.0), side_plane, (0.0, 1.0, h)],
        )

    def spec_params(self):
        return (("a0", self.a0), ("a1", self.a1), ("h", self.h))

    def volume(self) -> float:
        if self.h == 0.0:
            return 0.0
        if self.unbounded:
            return math.inf
        m, n = self.dim - 1, self.dim
        return ball_volume(m) * (self._t1**m - self._t0**m) * self.h**n / n

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Uniform in volume. The slice at height z is an (n−1)-annulus of radii
        z·tan a0 … z·tan a1, of measure ∝ z^{n−1}: so z = h·U^{1/n}; within the slice the
        radius s has density ∝ s^{n−2}: (s/z)^{n−1} ~ U(tan^{n−1} a0, tan^{n−1} a1)."""
        count = check_count(n)
        if self.unbounded:
            raise ValueError(f"cannot sample {self!r}: a1 ≥ 90° makes a position cone unbounded")
        m, k = self.dim - 1, self.dim
        z = self.h * rng.random(count) ** (1.0 / k)
        ratio = (self._t0**m + rng.random(count) * (self._t1**m - self._t0**m)) ** (1.0 / m)
        s = z * ratio
        return np.concatenate([uniform_directions(rng, count, m) * s[:, None], z[:, None]], axis=1)


class DirectionCone(Region):
    """Directions at an angle in [a0, a1] (rad) from +z; the input's length is ignored.

    Distance, gradient and projection live on the unit sphere: the signed distance is
    the angle to the nearest boundary angle (rad), the gradient the unit tangent of
    increasing distance, the projection a unit vector. A zero vector counts as +z; at
    ±z, where the tangent is undefined, the gradient uses +x. If the cone admits every
    direction (a0 = 0, a1 ≥ π) the distance is −π and the gradient zero.
    """

    kind = RegionKind.CONE

    def __init__(self, a0: float, a1: float, dim: int = 3, h: float = 1.0) -> None:
        self.a0, self.a1 = _check_angles(a0, a1, dim)
        if self.a0 > math.pi:
            raise ValueError(f"a direction Cone needs a0 ≤ 180°, got a0={math.degrees(self.a0):g}°")
        self.h = float(h)
        self.dim = int(dim)
        self._lower = self.a0 > 0.0
        self._upper = self.a1 < math.pi - _ANGLE_EPS
        self._hi = min(self.a1, math.pi)
        self._beta = (self.dim - 1) / 2

    def spec_params(self):
        return (("a0", self.a0), ("a1", self.a1), ("h", self.h))

    def _angle_cdf(self, theta):
        """Fraction of the unit sphere within angle θ of +z."""
        if self.dim == 3:  # I_x(1, 1) = x: no scipy (its import takes seconds inside a planner's budget)
            return (1.0 - np.cos(theta)) / 2.0
        from scipy.special import betainc  # scipy is imported only when sampling or measuring

        return betainc(self._beta, self._beta, (1.0 - np.cos(theta)) / 2.0)

    def volume(self) -> float:
        """Solid angle (sr in 3-D: 2π(cos a0 − cos a1))."""
        frac = float(self._angle_cdf(self._hi) - self._angle_cdf(self.a0))
        return sphere_area(self.dim) * frac

    # ---- vectorised -------------------------------------------------------------------
    def _polar(self, x):
        pts = as_points(x, self.dim)
        perp = pts[..., :-1]
        s = np.linalg.norm(perp, axis=-1)
        z = pts[..., -1]
        theta = np.arctan2(s, z)
        theta = np.where((s == 0.0) & (z == 0.0), 0.0, theta)
        w = np.zeros_like(perp)
        w[..., 0] = 1.0
        nz = s > 0.0
        w[nz] = perp[nz] / s[nz][:, None]
        return theta, w

    def _signed(self, theta):
        """Signed angular distance and the sign of dθ in its gradient."""
        cand = []
        if self._lower:
            cand.append((self.a0 - theta, -1.0))
        if self._upper:
            cand.append((theta - self._hi, 1.0))
        if not cand:
            return np.full_like(theta, -math.pi), np.zeros_like(theta)
        if len(cand) == 1:
            return cand[0][0], np.full_like(theta, cand[0][1])
        (dl, _), (du, _) = cand
        return np.maximum(dl, du), np.where(dl > du, -1.0, 1.0)

    def distance(self, x):
        theta, _ = self._polar(x)
        return self._signed(theta)[0]

    def distance_and_gradient(self, x):
        theta, w = self._polar(x)
        d, sign = self._signed(theta)
        # unit tangent of increasing θ: (cos θ · u − e_z)/sin θ = cos θ · w − sin θ · e_z
        tangent = np.concatenate([w * np.cos(theta)[..., None], -np.sin(theta)[..., None]], axis=-1)
        return d, tangent * sign[..., None]

    def project(self, x):
        theta, w = self._polar(x)
        t = np.clip(theta, self.a0, self._hi)
        return np.concatenate([w * np.sin(t)[..., None], np.cos(t)[..., None]], axis=-1)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Unit directions uniform on the spherical zone: F(θ) = I_{(1−cos θ)/2}((n−1)/2,
        (n−1)/2) is the sphere's angle CDF (cos θ uniform in 3-D); θ = F⁻¹(U(F(a0), F(a1)))."""
        count = check_count(n)
        lo, hi = self._angle_cdf(self.a0), self._angle_cdf(self._hi)
        y = lo + rng.random(count) * (hi - lo)
        if self.dim != 3:  # in 3-D the CDF is the identity of y = (1 − cos θ)/2
            from scipy.special import betaincinv

            y = betaincinv(self._beta, self._beta, y)
        cos_t = np.clip(1.0 - 2.0 * y, -1.0, 1.0)
        sin_t = np.sqrt(1.0 - cos_t**2)
        w = uniform_directions(rng, count, self.dim - 1)
        return np.concatenate([w * sin_t[:, None], cos_t[:, None]], axis=1)

    # ---- scalar -----------------------------------------------------------------------
    def _polar_one(self, x):
        if not (type(x) is tuple and len(x) == self.dim and type(x[0]) is float):  # the planner passes such tuples
            x = self._one(x)
        if self.dim == 3:
            x0, x1, z = x
            s = math.hypot(x0, x1)
            w = (x0 / s, x1 / s) if s > 0.0 else (1.0, 0.0)
        else:
            perp, z = x[:-1], x[-1]
            s = math.hypot(*perp)
            w = tuple(v / s for v in perp) if s > 0.0 else (1.0,) + (0.0,) * (len(perp) - 1)
        theta = math.atan2(s, z) if (s > 0.0 or z != 0.0) else 0.0
        return theta, w

    def distance_and_gradient_one(self, x):
        theta, w = self._polar_one(x)
        if self._lower and self._upper:
            dl, du = self.a0 - theta, theta - self._hi
            d, sign = (dl, -1.0) if dl > du else (du, 1.0)
        elif self._upper:
            d, sign = theta - self._hi, 1.0
        elif self._lower:
            d, sign = self.a0 - theta, -1.0
        else:
            return -math.pi, (0.0,) * self.dim
        c, s = math.cos(theta) * sign, math.sin(theta) * sign
        return d, tuple(v * c for v in w) + (-s,)

    def project_one(self, x):
        theta, w = self._polar_one(x)
        t = min(max(theta, self.a0), self._hi)
        st = math.sin(t)
        return tuple(v * st for v in w) + (math.cos(t),)
