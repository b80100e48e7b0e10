"""Regions of revolution about the last axis (+z in 3-D): Cone and Cylinder.

Such a region is fixed by its section in the meridian half-plane (s, z), where
``s = ‖(x_0, …, x_{n-2})‖`` is the distance from the axis and ``z = x_{n-1}``. For a
convex section the closest point of the region to x lies in x's own meridian
half-plane, so the Euclidean distance in Rⁿ equals the 2-D distance from (s, z) to the
section: it is exact in every dimension. Section edges on the axis (s = 0) are not
boundary of the solid and are skipped for points inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stratgraph_cli.regions.base import _ZERO, Region, as_points


@dataclass(frozen=True)
class Edge:
    """A section edge: from ``a`` along the unit direction ``d`` for length ``length``
    (inf for a ray), with outward unit normal ``n``; ``boundary`` is False on the axis."""

    a: tuple[float, float]
    d: tuple[float, float]
    length: float
    n: tuple[float, float]
    boundary: bool


class AxisymmetricRegion(Region):
    """A region of revolution given by a convex section in the (s, z) half-plane.

    Subclasses set ``self.dim`` and either call :meth:`_set_section` with the edges and
    the half-planes ``n · (s, z) ≤ c`` whose intersection (with s ≥ 0) is the section,
    or override :meth:`_section_query` and :meth:`_section_one` with a closed form.
    """

    def _set_section(self, edges: list[Edge], halfplanes: list[tuple[float, float, float]]) -> None:
        self._halfplanes = halfplanes
        self._edge_rows = [(*e.a, *e.d, e.length, *e.n, e.boundary) for e in edges]

    # ---- vectorised -------------------------------------------------------------------
    def _meridian(self, x):
        """(s, z, unit radial direction) of points (…, n) flattened to rows; on the axis
        the unit is +x_0. Also returns the batch shape to restore."""
        pts = as_points(x, self.dim)
        shape = pts.shape[:-1]
        pts = pts.reshape(-1, self.dim)
        perp = pts[:, :-1]
        s = np.linalg.norm(perp, axis=-1)
        unit = np.zeros_like(perp)
        unit[:, 0] = 1.0
        nz = s > 0.0
        unit[nz] = perp[nz] / s[nz][:, None]
        return s, pts[:, -1], unit, shape

    def _section_query(self, s, z):
        """Signed distance, unit gradient (gs, gz) and closest point (cs, cz) in the section."""
        inside = np.ones(s.shape, dtype=bool)
        for ns, nz, c in self._halfplanes:
            inside &= ns * s + nz * z <= c
        best = np.full(s.shape, np.inf)
        cs, cz, ns_, nz_ = np.zeros(s.shape), np.zeros(s.shape), np.zeros(s.shape), np.zeros(s.shape)
        for a_s, a_z, d_s, d_z, length, n_s, n_z, boundary in self._edge_rows:
            t = np.clip((s - a_s) * d_s + (z - a_z) * d_z, 0.0, length)
            es, ez = a_s + t * d_s, a_z + t * d_z
            dist = np.hypot(s - es, z - ez)
            if not boundary:
                dist[inside] = np.inf
            better = dist < best
            best[better], cs[better], cz[better] = dist[better], es[better], ez[better]
            ns_[better], nz_[better] = n_s, n_z
        flat = best <= _ZERO
        safe = np.where(flat, 1.0, best)
        sign = np.where(inside, -1.0, 1.0)
        gs = np.where(flat, ns_, sign * (s - cs) / safe)
        gz = np.where(flat, nz_, sign * (z - cz) / safe)
        return sign * best, gs, gz, np.where(inside, s, cs), np.where(inside, z, cz)

    def distance_and_gradient(self, x):
        s, z, unit, shape = self._meridian(x)
        d, gs, gz, _, _ = self._section_query(s, z)
        grad = np.concatenate([unit * gs[:, None], gz[:, None]], axis=1)
        return d.reshape(shape), grad.reshape(shape + (self.dim,))

    def distance(self, x):
        s, z, _, shape = self._meridian(x)
        return self._section_query(s, z)[0].reshape(shape)

    def project(self, x):
        s, z, unit, shape = self._meridian(x)
        _, _, _, cs, cz = self._section_query(s, z)
        return np.concatenate([unit * cs[:, None], cz[:, None]], axis=1).reshape(shape + (self.dim,))

    # ---- scalar -----------------------------------------------------------------------
    def _section_one(self, s: float, z: float):
        """Signed distance, gradient (gs, gz), inside flag and closest point of one (s, z)."""
        inside = True
        for ns, nz, c in self._halfplanes:
            if ns * s + nz * z > c:
                inside = False
                break
        best = math.inf
        for a_s, a_z, d_s, d_z, length, n_s, n_z, boundary in self._edge_rows:
            if inside and not boundary:
                continue
            t = (s - a_s) * d_s + (z - a_z) * d_z
            t = 0.0 if t < 0.0 else (length if t > length else t)
            es, ez = a_s + t * d_s, a_z + t * d_z
            dist = math.hypot(s - es, z - ez)
            if dist < best:
                best, cs, cz, gs, gz = dist, es, ez, n_s, n_z
        if best > _ZERO:
            gs, gz = (s - cs) / best, (z - cz) / best
            if inside:
                return -best, -gs, -gz, True, cs, cz
        return (-best if inside else best), gs, gz, inside, cs, cz

    def distance_and_gradient_one(self, x):
        x = self._one(x)
        n = len(x)
        z = x[-1]
        if n == 3:
            x0, x1 = x[0], x[1]
            s = math.hypot(x0, x1)
            d, gs, gz, _, _, _ = self._section_one(s, z)
            if s > 0.0:
                return d, (x0 / s * gs, x1 / s * gs, gz)
            return d, (gs, 0.0, gz)
        perp = x[:-1]
        s = math.hypot(*perp)
        d, gs, gz, _, _, _ = self._section_one(s, z)
        unit = [v / s for v in perp] if s > 0.0 else [1.0] + [0.0] * (n - 2)
        return d, tuple([u * gs for u in unit]) + (gz,)

    def distance_one(self, x):
        x = self._one(x)
        return self._section_one(math.hypot(*x[:-1]), x[-1])[0]

    def project_one(self, x):
        x = self._one(x)
        n = len(x)
        perp = x[:-1]
        s = math.hypot(*perp)
        _, _, _, inside, cs, cz = self._section_one(s, x[-1])
        if inside:
            return tuple(x)
        unit = [v / s for v in perp] if s > 0.0 else [1.0] + [0.0] * (n - 2)
        return tuple([u * cs for u in unit]) + (cz,)
