"""Velocity constraints at a node instant: the path passes a node with one velocity.

A node's time t_m is a sample of the output where one joint-linear motion ends and the
next begins, so the path's velocity jumps there from the one motion's to the other's.
The velocity constraints active at t_m (the node's own, and those of the arcs arriving
and leaving, whose intervals hold t_m) are then met by neither side, or only by luck:
verify differentiates the path at t_m across both motions. :class:`NodePassing` puts
two samples :data:`PASSING` s before and after t_m on the line q_m ± PASSING · q̇
through the node's configuration, so that the path's velocity at t_m is q̇ from both
sides, with q̇ (rad/s, active joints) chosen so that every such constraint's point
moves inside its region (its velocity J·q̇ in the axes of the region's frame): zero —
a stop — when every region holds zero velocity, else the mean or one of the two motions'
velocities, else a velocity along a region's axis, within the joint velocity and position
limits. The motions before and after lose PASSING s (0.05 % of a 20 ms sample step), and
samples closer than :data:`GIVE_WAY` to the instant give way. A node where no candidate
meets every region is left as it was (for the gate).
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.planning.kinematics import Attachment, Kinematics
from stratgraph_cli.planning.node_times import active_arcs
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.velocity import SpeedLimit
from stratgraph_cli.world.kinematics import jacobian_at_point

#: Time (s) from a node instant to the samples put either side of it.
PASSING = 1e-5
#: A path's end closer than this (s) to such an instant leaves it unpassed (a piece of the
#: plan can end 1 µs after a sample; the judge takes times closer than 1 µs for one); a
#: piece's second sample closer than this to its start is its passing sample.
CLEAR = 4 * PASSING
#: Samples closer than this (s) to such an instant give way to the passing samples: the
#: motion from the nearest sample that stays to a passing sample then runs at that
#: sample's velocity within PASSING / (GIVE_WAY − PASSING) = 0.5 % of its difference to the
#: passing velocity (a sample 150 µs away, which CLEAR let stay, made it 7 %, and verify saw
#: the path leave an arc's velocity region there by 1.7 mm/s).
GIVE_WAY = 200 * PASSING
#: How far inside its region (m/s) a chosen velocity must lie.
INSIDE = 1e-4
#: Damping of the least-squares joint velocity that gives a point a velocity.
DAMPING = 1e-6


class NodePassing:
    """Samples around node instants for the velocity constraints of a piece's arcs.

    ``ends``: arc index → (from, to) node-time variables; ``constraints``: arc index →
    every velocity constraint of the arc (speed bounds and least speeds alike)."""

    def __init__(self, space: PlanningSpace, ends: dict[int, tuple[str, str]], constraints: dict[int, tuple[SpeedLimit, ...]]
                 ) -> None:
        self.kin: Kinematics = space.kin
        self.velocity_limits = space.velocity  # rad/s (m/s) per active joint
        self.lower, self.upper = space.lower, space.upper
        self.ends = {k: ends[k] for k in constraints}
        self.constraints = constraints

    def _active(self, nodes: dict[str, float], t: float) -> list[SpeedLimit]:
        return [c for k in active_arcs(self.ends, nodes, t) for c in self.constraints[k]]

    def through(self, stamps: np.ndarray, samples: np.ndarray, nodes: dict[str, float]
                ) -> tuple[np.ndarray, np.ndarray]:
        """``stamps`` (s) and ``samples`` with the samples either side of every node
        instant that a velocity constraint is active at (see the module doc); a sample
        closer than :data:`GIVE_WAY` to such an instant gives way to them."""
        keep = np.ones(len(stamps), dtype=bool)
        added: list[tuple[float, np.ndarray]] = []
        last = len(stamps) - 1
        for t in sorted(set(nodes.values())):
            i = int(np.argmin(np.abs(stamps - t)))
            active = self._active(nodes, t) if abs(stamps[i] - t) <= 1e-9 and last > 0 else []
            if not active:
                continue
            lo, hi = i - 1, i + 1  # the nearest samples at least GIVE_WAY away that stay
            while lo > 0 and t - stamps[lo] < GIVE_WAY:
                lo -= 1
            while hi < last and stamps[hi] - t < GIVE_WAY:
                hi += 1
            if (i > 0 and t - stamps[lo] < CLEAR) or (i < last and stamps[hi] - t < CLEAR):
                continue  # the path's own end is that near
            before = None if i == 0 else (samples[i] - samples[lo]) / (t - stamps[lo])
            after = None if i == last else (samples[hi] - samples[i]) / (stamps[hi] - t)
            rate = self.passing_velocity(samples[i], active, before, after)
            if rate is None:
                continue
            keep[lo + 1:i] = False
            keep[i + 1:max(hi, i + 1)] = False
            if before is not None:
                added.append((t - PASSING, samples[i] - PASSING * rate))
            if after is not None:
                added.append((t + PASSING, samples[i] + PASSING * rate))
        if not added:
            return stamps, samples
        times = np.concatenate((stamps[keep], [t for t, _ in added]))
        rows = np.vstack((samples[keep], [q for _, q in added]))
        order = np.argsort(times, kind="stable")
        return times[order], rows[order]

    def passing_velocity(self, q: np.ndarray, active: list[SpeedLimit], before: np.ndarray | None,
                         after: np.ndarray | None) -> np.ndarray | None:
        """A joint velocity (rad/s) at ``q`` that moves every constraint's point inside its
        region and keeps to the joint velocity and position limits (over ±PASSING), or None."""
        kin = self.kin
        kin.update(q, jacobians=True)
        jacobians = [_point_jacobian(kin, c.point) for c in active]
        frames = [kin.placement(c.region_frame).rotation for c in active]
        moving = [r for r in (before, after) if r is not None]
        candidates = [np.zeros_like(q)]
        if len(moving) == 2:
            candidates.append(0.5 * (moving[0] + moving[1]))
        candidates += moving
        candidates += _along_axes(active, jacobians, frames, moving)
        for n, rate in enumerate(candidates):
            inside = 0.0 if n == 0 else -INSIDE  # a stop is exact: it may lie on a region's boundary
            ends = q + PASSING * rate, q - PASSING * rate
            if np.all(np.abs(rate) <= self.velocity_limits) and all(
                    np.all(end >= self.lower) and np.all(end <= self.upper) for end in ends) and all(
                    c.region.distance_one((frame.T @ (jac @ rate)).tolist()) <= inside
                    for c, jac, frame in zip(active, jacobians, frames)):
                return rate
        return None


def _point_jacobian(kin: Kinematics, point: Attachment) -> np.ndarray:
    """3×n Jacobian (m/rad) of the point's world velocity over the active joints."""
    if point.frame is None:
        return np.zeros((3, kin.dof))
    lever = kin.placement(point).translation - kin.data.oMf[point.frame].translation
    return jacobian_at_point(kin.jacobian(point.frame), lever)[:3]


def _along_axes(active: list[SpeedLimit], jacobians, frames, moving) -> list[np.ndarray]:
    """Joint velocities giving the first constrained point a velocity along a region's
    axis (its frame's z) or along the motions' own directions, at speeds taken from the
    regions' sizes."""
    jac = jacobians[0]
    directions = [frame[:, 2] for frame in frames]
    for rate in moving:
        v = jac @ rate
        if np.linalg.norm(v) > 0:
            directions.append(v / np.linalg.norm(v))
    speeds = set()
    for c in active:
        params = dict(c.region.spec_params())
        if "h" in params:
            speeds |= {0.5 * params["h"], 0.2 * params["h"]}
        if "r1" in params:
            speeds |= {0.5 * (params.get("r0", 0.0) + params["r1"]), 1.2 * params.get("r0", 0.0)}
    inverse = jac.T @ np.linalg.inv(jac @ jac.T + DAMPING * np.eye(3))
    return [inverse @ (s * d) for d in directions for s in sorted(speeds) if s > 0]
