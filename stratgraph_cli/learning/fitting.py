"""Eq. 2: the smallest region of a Table I type enclosing observed values, over frames H.

For a given frame the smallest enclosing region is :func:`stratgraph_cli.regions.fit`;
here the frame H ∈ R³ × SO(3) (relative to the reference frame the values are in) is
optimised to minimise the volume μ of the region *with its margin* (the region that
is written), by a zero-order method (:mod:`stratgraph_cli.learning.optimize`) started
from seeds of the values' mean and principal axes (PCA). Which parameters of H are free
depends on the kind and the space of the values:

========== ====================================================================
space      free parameters of H
========== ====================================================================
point      Sphere: centre; Cube: rotation (centre = mid-range in that rotation);
           Cylinder: axis direction and axis position (base at the lowest value);
           Cone: axis direction and apex
direction  Cone (on ``X.q``): axis direction (apex = origin, angles only)
vector     (velocity, force) rotation only: a free vector has no origin to move
joints     none: Cube or Sphere about the origin of Rᵏ (a frame offset is a 3-D pose)
========== ====================================================================

The optimisation uses at most ``max_points`` evenly spaced values; the final region
is fitted to all of them in the optimal frame, so it always encloses every value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from stratgraph_cli.learning.enclosing import minimal_ball
from stratgraph_cli.learning.optimize import minimise
from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.pose import IDENTITY, Pose
from stratgraph_cli.regions import InfeasibleFit, Region, fit, rotvec_to_orientation

SPACES = ("point", "direction", "vector", "joints")

#: Region kinds tried for each space (Table I; a direction only fits a Cone).
KINDS = {
    "point": (RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CYLINDER, RegionKind.CONE),
    "direction": (RegionKind.CONE,),
    "vector": (RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CYLINDER, RegionKind.CONE),
    "joints": (RegionKind.CUBE, RegionKind.SPHERE),
}


@dataclass(frozen=True)
class FitOptions:
    """Margins (added to every fitted region) and optimiser settings."""

    margin: float = 0.005                  # m for positions
    speed_margin: float = 0.03             # m/s for velocities (the tremor a hand's speed carries)
    angle_margin: float = math.radians(3)  # rad, cones
    force_margin: float = 0.5              # N
    joint_margin: float = math.radians(3)  # rad
    method: str = "rosenbrock"
    max_points: int = 150
    max_evals: int = 300


@dataclass(frozen=True)
class FittedRegion:
    """A region (in its local frame), its frame ``offset`` in the reference frame, μ."""

    region: Region
    offset: Pose
    volume: float
    evaluations: int


def fit_margins(space: str, options: FitOptions, vector_margin: float | None = None) -> dict:
    """Keyword arguments of :func:`stratgraph_cli.regions.fit` for values of ``space``."""
    if space == "direction":
        return {"margin": 0.0, "angle_margin": options.angle_margin, "directions": True}
    if space == "joints":
        return {"margin": options.joint_margin}
    if space == "vector":
        return {"margin": options.margin if vector_margin is None else vector_margin,
                "angle_margin": options.angle_margin}
    return {"margin": options.margin, "angle_margin": options.angle_margin}


def _rot(v) -> np.ndarray:
    return rotvec_to_orientation(np.asarray(v, dtype=float))


def _right_handed(columns: np.ndarray) -> np.ndarray:
    m = np.array(columns, dtype=float)
    if np.linalg.det(m) < 0:
        m[:, 0] = -m[:, 0]
    return m


def _axis_frames(pts: np.ndarray, centred: bool) -> list[np.ndarray]:
    """Rotations whose z axis is each principal axis of the values (and world z)."""
    c = pts if centred else pts - pts.mean(axis=0)
    _, vecs = np.linalg.eigh(c.T @ c)  # ascending variance
    frames = []
    for k in (2, 1, 0):
        z = vecs[:, k]
        x = vecs[:, (k + 1) % 3]
        frames.append(_right_handed(np.column_stack([x, np.cross(z, x), z])))
    frames.append(np.eye(3))
    return frames


def _toward(direction: np.ndarray) -> np.ndarray:
    """A rotation taking +z onto ``direction``."""
    z = direction / np.linalg.norm(direction)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


class _Problem:
    """Frame parameterisation of one kind in one space; ``frame(x, pts) -> (R, t)``."""

    def __init__(self, kind: RegionKind, space: str, pts: np.ndarray, base_margin: float = 0.0) -> None:
        self.kind, self.space = kind, space
        self.base_margin = base_margin  # a cylinder's base lies this far below the lowest value
        extent = float(np.max(np.ptp(pts, axis=0))) if len(pts) > 1 else 0.0
        self.length = max(extent, 1e-3)
        mean = pts.mean(axis=0)
        self.seeds: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (x0, steps, (R0, c0))
        ang = 0.3
        if space == "direction":
            normal = _axis_frames(pts, centred=True)[2][:, 2]  # least-variance axis: a band's normal
            for z in (mean if np.linalg.norm(mean) > 1e-9 else np.array([0.0, 0.0, 1.0]), normal):
                self._seed(np.zeros(2), np.full(2, ang), _toward(z), np.zeros(3))
        elif space == "joints":
            self._seed(np.zeros(0), np.zeros(0), np.eye(3), np.zeros(3))
        elif kind is RegionKind.SPHERE:
            if space == "vector":
                self._seed(np.zeros(0), np.zeros(0), np.eye(3), np.zeros(3))
            else:
                for c in (mean, (pts.min(axis=0) + pts.max(axis=0)) / 2, minimal_ball(pts)[0]):
                    self._seed(np.zeros(3), np.full(3, 0.3 * self.length), np.eye(3), c)
        elif kind is RegionKind.CUBE:
            for r0 in _axis_frames(pts, centred=space == "vector")[::3]:
                self._seed(np.zeros(3), np.full(3, ang), r0, np.zeros(3))
        elif kind is RegionKind.CYLINDER:
            for r0 in _axis_frames(pts, centred=space == "vector"):
                if space == "vector":
                    self._seed(np.zeros(2), np.full(2, ang), r0, np.zeros(3))
                else:
                    self._seed(np.zeros(4), np.array([ang, ang, 0.3 * self.length, 0.3 * self.length]), r0, mean)
        else:  # cone: axis towards the values; apex behind them (points) or at the origin (vectors)
            if space == "vector":
                direction = mean if np.linalg.norm(mean) > 1e-9 else np.array([0.0, 0.0, 1.0])
                self._seed(np.zeros(2), np.full(2, ang), _toward(direction), np.zeros(3))
            else:
                for r0 in _axis_frames(pts, centred=False)[:1]:
                    for sign in (1.0, -1.0):
                        r = r0 * np.array([sign, 1.0, sign])
                        self._seed(np.array([0.0, 0.0, 0.0, 0.0, -self.length]),
                                   np.array([ang, ang, 0.3 * self.length, 0.3 * self.length, 0.3 * self.length]),
                                   r, mean)

    def _seed(self, x0, steps, r0, c0) -> None:
        self.seeds.append((x0, steps, (r0, c0)))

    def frame(self, x: np.ndarray, base: tuple[np.ndarray, np.ndarray], pts: np.ndarray):
        r0, c0 = base
        kind, space = self.kind, self.space
        if space in ("joints",) or (space == "vector" and kind is RegionKind.SPHERE):
            return r0, np.zeros(3)
        if space == "direction" or (space == "vector" and kind in (RegionKind.CYLINDER, RegionKind.CONE)):
            return r0 @ _rot([x[0], x[1], 0.0]), np.zeros(3)
        if kind is RegionKind.SPHERE:
            return np.eye(3), c0 + x
        if kind is RegionKind.CUBE:
            r = r0 @ _rot(x)
            if space == "vector":
                return r, np.zeros(3)
            local = pts @ r
            return r, r @ ((local.min(axis=0) + local.max(axis=0)) / 2)
        r = r0 @ _rot([x[0], x[1], 0.0])
        if kind is RegionKind.CYLINDER:
            t = c0 + r @ np.array([x[2], x[3], 0.0])
            zmin = float(((pts - t) @ r[:, 2]).min())
            return r, t + (zmin - self.base_margin) * r[:, 2]  # the margin below the base, too
        return r, c0 + r @ np.array([x[2], x[3], x[4]])


def fit_minimal(kind: RegionKind, values: np.ndarray, space: str, options: FitOptions = FitOptions(),
                vector_margin: float | None = None) -> FittedRegion | None:
    """The smallest ``kind`` region (with margins) enclosing ``values`` (N, n), over frames.

    ``space`` is one of :data:`SPACES`; ``vector_margin`` overrides the margin of a
    vector space (forces: N). None if no region of the kind can enclose the values.
    """
    vals = np.asarray(values, dtype=float)
    if space not in SPACES:
        raise ValueError(f"unknown value space {space!r}")
    if space == "joints" and kind not in KINDS["joints"]:
        return None
    margins = fit_margins(space, options, vector_margin)
    step = max(1, int(math.ceil(len(vals) / options.max_points)))
    sub = vals[::step]
    problem = _Problem(kind, space, sub if space != "joints" else sub[:, :3],
                       margins["margin"] if space == "point" else 0.0)

    def to_local(frame, pts) -> np.ndarray:
        if space == "joints":
            return pts
        r, t = frame
        local = (pts - t) @ r
        z = local[:, 2]
        z[(z < 0.0) & (z > -1e-9)] = 0.0  # rounding of a base placed at the lowest value
        return local

    def volume(frame, pts) -> float:
        local = to_local(frame, pts)
        try:
            return fit(kind, local, **margins).volume()
        except (InfeasibleFit, ValueError):
            return math.inf

    best: tuple[float, np.ndarray, tuple] | None = None
    evaluations = 0
    for x0, steps, base in problem.seeds:
        if len(x0) == 0:
            found_x, value, n = x0, volume(problem.frame(x0, base, sub), sub), 1
        else:
            res = minimise(options.method, lambda x: volume(problem.frame(x, base, sub), sub), x0, steps,
                           max_evals=options.max_evals)
            found_x, value, n = res.x, res.value, res.evaluations
        evaluations += n
        if math.isfinite(value) and (best is None or value < best[0]):
            best = (value, found_x, base)
    if best is None:
        return None
    r, t = problem.frame(best[1], best[2], vals)
    local = to_local((r, t), vals)
    try:
        region = fit(kind, local, **margins)
    except (InfeasibleFit, ValueError):
        return None
    if space == "joints":
        offset = IDENTITY
    else:
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = r, t
        offset = Pose.from_matrix(m)
    return FittedRegion(region, offset, region.volume(), evaluations)


def fit_best(values: np.ndarray, space: str, options: FitOptions = FitOptions(),
             vector_margin: float | None = None, kinds=None) -> list[FittedRegion]:
    """Every kind's smallest region (eq. 2), smallest volume first."""
    fits = [fit_minimal(k, values, space, options, vector_margin) for k in (kinds or KINDS[space])]
    return sorted((f for f in fits if f is not None), key=lambda f: f.volume)
