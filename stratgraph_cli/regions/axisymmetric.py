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

    Subclasses set ``self.dim`` and call :meth:`_set_section` with the edges and the
    half-planes ``n · (s, z) ≤ c`` whose intersection (with s ≥ 0) is the section.
    """

    def _set_section(self, edges: list[Edge], halfplanes: list[tuple[float, float, float]]) -> None:
        self._edges = edges
        self._halfplanes = halfplanes
        self._ea = np.array([e.a for e in edges])
        self._ed = np.array([e.d for e in edges])
        self._elen = np.array([e.length for e in edges])
        self._en = np.array([e.n for e in edges])
        self._eboundary = np.array([e.boundary for e in edges])
        self._hn = np.array([h[:2] for h in halfplanes])
        self._hc = np.array([h[2] for h in halfplanes])
        self._edge_rows = [(*e.a, *e.d, e.length, *e.n, e.boundary) for e in edges]

    # ---- vectorised -------------------------------------------------------------------
    def _meridian(self, x):
        pts = as_points(x, self.dim)
        perp = pts[..., :-1]
        s = np.linalg.norm(perp, axis=-1)
        unit = np.zeros_like(perp)
        unit[..., 0] = 1.0
        nz = s > 0.0
        unit[nz] = perp[nz] / s[nz][:, None]
        return np.stack([s, pts[..., -1]], axis=-1), unit

    def _section_query(self, p):
        """Signed distance, unit gradient and closest point in the section for (…, 2) points."""
        rel = p[..., None, :] - self._ea  # (..., E, 2)
        t = np.clip(np.sum(rel * self._ed, axis=-1), 0.0, self._elen)
        closest = self._ea + t[..., None] * self._ed
        v = p[..., None, :] - closest
        dist = np.linalg.norm(v, axis=-1)
        inside = np.all(p @ self._hn.T <= self._hc, axis=-1)
        masked = np.where(self._eboundary, dist, np.inf)
        k = np.where(inside, np.argmin(masked, axis=-1), np.argmin(dist, axis=-1))
        dk = np.take_along_axis(dist, k[..., None], axis=-1)[..., 0]
        vk = np.take_along_axis(v, k[..., None, None], axis=-2)[..., 0, :]
        ck = np.take_along_axis(closest, k[..., None, None], axis=-2)[..., 0, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            grad = np.where((dk > _ZERO)[..., None], vk / dk[..., None], self._en[k])
        grad = np.where(inside[..., None] & (dk > _ZERO)[..., None], -grad, grad)
        signed = np.where(inside, -dk, dk)
        proj = np.where(inside[..., None], p, ck)
        return signed, grad, proj

    def distance_and_gradient(self, x):
        p, unit = self._meridian(x)
        d, g, _ = self._section_query(p)
        return d, np.concatenate([unit * g[..., :1], g[..., 1:]], axis=-1)

    def distance(self, x):
        return self.distance_and_gradient(x)[0]

    def project(self, x):
        p, unit = self._meridian(x)
        _, _, q = self._section_query(p)
        return np.concatenate([unit * q[..., :1], q[..., 1:]], axis=-1)

    # ---- scalar -----------------------------------------------------------------------
    def _section_one(self, s: float, z: float):
        inside = True
        for ns, nz, c in self._halfplanes:
            if ns * s + nz * z > c:
                inside = False
                break
        best = math.inf
        best_row = None
        best_c = (0.0, 0.0)
        for a_s, a_z, d_s, d_z, length, n_s, n_z, boundary in self._edge_rows:
            if inside and not boundary:
                continue
            t = (s - a_s) * d_s + (z - a_z) * d_z
            t = 0.0 if t < 0.0 else (length if t > length else t)
            cs, cz = a_s + t * d_s, a_z + t * d_z
            dist = math.hypot(s - cs, z - cz)
            if dist < best:
                best, best_row, best_c = dist, (n_s, n_z), (cs, cz)
        if best > _ZERO:
            gs, gz = (s - best_c[0]) / best, (z - best_c[1]) / best
            if inside:
                gs, gz = -gs, -gz
        else:
            gs, gz = best_row
        return (-best if inside else best), gs, gz, inside, best_c

    def _meridian_one(self, x):
        self._check_one(x)
        perp = x[:-1]
        s = math.hypot(*perp)
        unit = tuple(v / s for v in perp) if s > 0.0 else (1.0,) + (0.0,) * (len(perp) - 1)
        return s, float(x[-1]), unit

    def distance_and_gradient_one(self, x):
        s, z, unit = self._meridian_one(x)
        d, gs, gz, _, _ = self._section_one(s, z)
        return d, tuple(u * gs for u in unit) + (gz,)

    def project_one(self, x):
        s, z, unit = self._meridian_one(x)
        _, _, _, inside, (cs, cz) = self._section_one(s, z)
        if inside:
            return tuple(float(v) for v in x)
        return tuple(u * cs for u in unit) + (cz,)
