"""Velocity constraints (``X.v in R``) honoured by the time parameterisation.

A velocity constraint bounds the velocity (m/s) of a point of the robot or of a held
object — the subject's origin or named frame — in the axes of the region's frame
(``at world``: world axes). The search plans configurations only; once its path is
fixed, only the time spent on each motion between two waypoints can change. The output
moves linearly in joint space between waypoints, so on a short sub-motion from x_a to
x_b that takes the fraction f of a motion lasting T the point moves at
(x_b − x_a)/(f·T) = u/T with u = (x_b − x_a)/f.

When the region contains zero velocity and is convex — every speed bound
(``Sphere(r0 = 0 m/s, r1 = …)``, a ``Cube`` or ``Cylinder`` around zero) — the velocities
along a direction u form a segment λ·u, λ ∈ [0, λmax(u)], so the motion must last at
least T = 1/λmax(u), the most over its sub-motions. :func:`speed_limits` compiles the
constraints that have that form, and of a region that excludes zero (a least speed:
``Sphere`` or ``Cylinder`` with r0 > 0) its upper bound, the region filled down to zero;
the least speed cannot be met by slowing down and is left to the search and the verify
gate. At a node instant, where one motion meets the next, :mod:`~stratgraph_cli.planning.passing`
gives the path one velocity inside every region active there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.model.constraints import DomainConstraint, Quantity
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.planning.evaluation import region_attachment
from stratgraph_cli.planning.kinematics import Attachment, Kinematics
from stratgraph_cli.regions import Cylinder, Sphere, region_from_spec

#: Joint step (rad or m, max norm) between the points at which a motion's speed is measured.
RESOLUTION = 0.02
#: Motions are timed this much slower than the bound allows, so that the verifier's
#: finite differences (5 ms) on the sampled output stay inside the region.
SLACK = 1.05
#: Largest scale λ (1/s) searched for λ·u; beyond it a motion counts as instantaneous.
LARGEST_SCALE = 1e6


@dataclass(frozen=True)
class SpeedLimit:
    """One compiled ``X.v in R``: the point, the region's frame and its geometry."""

    constraint: DomainConstraint
    point: Attachment
    region_frame: Attachment
    region: object  #: a regions.Region in the region frame (m/s)

    def largest_scale(self, u) -> float:
        """λmax(u): the largest λ ≥ 0 with λ·u inside the region (m/s; u in the region's axes)."""
        region = self.region
        if region.distance_one([LARGEST_SCALE * v for v in u]) <= 0.0:
            return LARGEST_SCALE
        lo, hi = 0.0, 1.0
        while region.distance_one([hi * v for v in u]) <= 0.0:
            lo, hi = hi, hi * 8.0
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if region.distance_one([mid * v for v in u]) <= 0.0:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 1e-6 * hi:
                break
        return lo

    def shortest_time(self, kin: Kinematics, a: np.ndarray, b: np.ndarray, slack: float = SLACK) -> float:
        """Shortest duration (s) of the joint-linear motion from active joints ``a`` to ``b``
        that keeps the point's velocity in the region (times ``slack``); changes ``kin``."""
        steps = max(1, math.ceil(float(np.abs(b - a).max()) / RESOLUTION)) if len(a) else 1
        kin.update(a)
        x = kin.placement(self.point).translation.copy()
        longest = 0.0
        for s in range(1, steps + 1):
            kin.update(a + (b - a) * (s / steps))
            y = kin.placement(self.point).translation.copy()
            u = (kin.placement(self.region_frame).rotation.T @ (y - x)) * steps  # per unit of the motion
            scale = self.largest_scale(u.tolist())
            longest = max(longest, math.inf if scale <= 0.0 else 1.0 / scale)
            x = y
        return longest * slack


def speed_limits(tdcsp: TDCSP, space) -> dict[int, tuple[SpeedLimit, ...]]:
    """Per arc index of ``tdcsp``: the speed bounds of its velocity constraints, compiled
    in the planning ``space``: a region that contains zero velocity as it is, one with a
    least speed (``Sphere`` or ``Cylinder`` with r0 > 0) filled down to zero — its upper
    bound, which slowing down meets; its least speed is left to the search and the gate."""
    out = {k: tuple(limit for c in limits for limit in [_speed_bound(c)] if limit is not None)
           for k, limits in velocity_constraints(tdcsp, space).items()}
    return {k: limits for k, limits in out.items() if limits}


def _speed_bound(c: SpeedLimit) -> SpeedLimit | None:
    """``c`` with its region filled down to zero velocity (None when that is no region of
    the same kind: then slowing down cannot meet it)."""
    region = c.region
    if region.distance_one([0.0, 0.0, 0.0]) <= 0.0:
        return c
    if isinstance(region, Sphere):
        return replace(c, region=Sphere(0.0, region.r1, region.dim))
    if isinstance(region, Cylinder):
        return replace(c, region=Cylinder(0.0, region.r1, region.h, region.dim))
    return None


def velocity_constraints(tdcsp: TDCSP, space) -> dict[int, tuple[SpeedLimit, ...]]:
    """Per arc index of ``tdcsp`` (a node's arc among them): every velocity constraint,
    compiled in the planning ``space``."""
    out: dict[int, tuple[SpeedLimit, ...]] = {}
    for arc in tdcsp.arcs:
        limits = tuple(_compile(c, space) for c in arc.constraints if c.obj.quantity is Quantity.VELOCITY)
        if limits:
            out[arc.index] = limits
    return out


def _compile(c: DomainConstraint, space) -> SpeedLimit:
    try:
        region = region_from_spec(c.region, Quantity.VELOCITY)
    except ValueError as exc:
        raise PlanningFailed(f"{c}: {exc}", reason=str(c)) from None
    point = space.attachment(c.obj.subject, c.obj.frame, str(c))
    return SpeedLimit(c, point, region_attachment(space, c.region.frame, str(c)), region)
