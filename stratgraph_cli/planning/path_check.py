"""The planner's own check of a sampled path, as fine as an independent judge looks.

A planned path is handed over as samples joined by straight joint-space segments. The
search checks its edges at a joint step of ``edge_resolution`` and post-processing
moves points (shortcuts, projections of interpolated samples); between those points a
link can graze an obstacle or a constrained frame can leave a 2 mm slab. So before a
path leaves the planner, :class:`PathCheck` cuts every segment into steps along which
no point of the robot (or of a held object) moves more than :data:`MOTION_STEP` (m) and
no frame turns more than :data:`ANGLE_STEP` (rad), and checks collisions and the active
constraints C(t) at every step.

The bound on point motion is the planner's own (planning does not import the verifier):
per active joint j, ``lever_j`` (:func:`~stratgraph_cli.planning.levers.joint_levers`)
is the length of the kinematic chain from j's origin to the farthest collision geometry
it carries, so a joint change Δq moves any point by at most Σ_j |Δq_j| · lever_j.
Constraints and collisions are certified with bounds instead of being evaluated at every
such step (:meth:`PathCheck.segment_fault`; the constraints' bounds are
:class:`~stratgraph_cli.planning.levers.ChangeBound`): far fewer evaluations away from
region boundaries and obstacles, the same judgement.
"""

from __future__ import annotations

import heapq
import math
import time as wallclock
import weakref
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from stratgraph_cli.planning.levers import ChangeBound, geometry_ball, joint_levers, pair_levers
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.world.collision import pair_indices

#: Largest motion (m) of any robot or held-object point between two checks.
MOTION_STEP = 0.002
#: Largest rotation (rad) of any frame between two checks.
ANGLE_STEP = 0.01
#: The fault :meth:`PathCheck.segment_fault` gives for a collision.
COLLISION = "a collision"
#: Per collision world, per active joints (and the others' values and the limits): what
#: the check derives from them, kept while the world lives (a scene builds its world once).
_DERIVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class CheckTimeout(Exception):
    """The deadline passed while a path was being checked."""


class BoundingBalls:
    """Per geometry of a collision world, a ball around it in its joint's frame: two balls'
    gap bounds the distance of the pair from below at no narrow-phase cost."""

    def __init__(self, world) -> None:
        objects = world.geometry.geometryObjects
        joints = sorted({int(o.parentJoint) for o in objects})
        slot = {j: k for k, j in enumerate(joints)}
        balls = [geometry_ball(o) for o in objects]
        self._joints = joints
        self._slot = np.array([slot[int(o.parentJoint)] for o in objects], dtype=int)
        self._centres = np.array([centre for centre, _ in balls], dtype=float).reshape(-1, 3)
        self._radii = np.array([radius for _, radius in balls])
        self._first, self._second = pair_indices(world.geometry)

    def lower_bounds(self, data: pin.Data, pairs: np.ndarray) -> np.ndarray:
        """Lower bounds (m) of the distances of ``pairs`` at the joint placements of ``data``."""
        if not len(pairs):
            return np.zeros(0)
        placed = np.array([data.oMi[j].homogeneous for j in self._joints])[self._slot]
        centres = np.einsum("gij,gj->gi", placed[:, :3, :3], self._centres) + placed[:, :3, 3]
        first, second = self._first[pairs], self._second[pairs]
        gap = np.linalg.norm(centres[first] - centres[second], axis=1)
        return gap - self._radii[first] - self._radii[second]


class PathCheck:
    """Collision and constraint check of sampled paths at judge resolution (see the module doc).

    Collisions along a segment are certified with distances rather than checked at every
    step: when no pair of bodies, ``d_a`` apart at one end and ``d_b`` at the other, can
    close in by ``d_a + d_b`` over the segment (:func:`pair_levers`: only the joints that
    move one body and not the other count), nothing collides in between; the other pairs
    are followed along the judge's steps by conservative advancement (a pair is measured
    again only at the first step its last distance no longer keeps free; a step where
    one touches is checked for collision). Along a path, a pair's distance at the next
    sample is bounded below by its distance here minus how much it can close in, so only
    the pairs whose bound has run down to their closing are measured again (a scene's
    obstacle tree counts as one pair: the least distance of every moving geometry to it)."""

    def __init__(self, space: PlanningSpace) -> None:
        self.space = space
        self.checks = 0
        self._world = None
        self._bounds: dict[object, ChangeBound] = {}

    def _use_world(self) -> None:
        """Levers and distance buffers of the space's current world (objects may be held)."""
        world = self.space.world
        if world is not self._world:
            self._world = world
            space = self.space
            inactive = np.delete(space.kin.q_full, space.active_q)
            key = tuple(np.concatenate((space.active_q, inactive, space.lower, space.upper)).tolist())
            known = _DERIVED.setdefault(world, {})
            if key not in known:
                known[key] = self._derive(world)
            self._levers, self._moving, self._pair_levers, self._tree, self._balls = known[key]
            self._results = list(self._moving.geometry_data.distanceResults)
            self._every_pair = np.arange(len(self._pair_levers))

    def _derive(self, world) -> tuple:
        """(levers, the world of the pairs the active joints move, their pair levers,
        whether an obstacle tree is the last row, its bounding balls) — built once per
        world and joints."""
        levers = joint_levers(self.space)
        # pairs rigid to each other while the active joints move (fingers of a hand
        # at rest) keep their distance: only the others bound the clearance
        moving = world.moving(self.space.active_q)
        rows = pair_levers(self.space, moving.geometry)
        tree = moving.obstacles is not None and bool(moving.movers)
        if tree:  # a static obstacle comes no closer than any moving point moves
            rows = np.vstack((rows, levers))
        return levers, moving, rows, tree, BoundingBalls(moving)

    @property
    def levers(self) -> np.ndarray:
        """Per active joint, the lever bound (m/rad) of :func:`joint_levers` in the current world."""
        self._use_world()
        return self._levers

    def steps(self, a: np.ndarray, b: np.ndarray) -> int:
        """Equal steps the segment a → b is cut into at judge resolution (≥ 1)."""
        dq = np.abs(b - a)
        need = max(float(dq @ self.levers) / MOTION_STEP, float(dq.sum()) / ANGLE_STEP)
        return max(1, math.ceil(need))

    def _pair_distances(self, q: np.ndarray, pairs: np.ndarray, need: np.ndarray | float = math.inf
                        ) -> tuple[np.ndarray, np.ndarray]:
        """(lower bounds (m) of the distances at active joints ``q`` of the checked pairs
        ``pairs`` — indices of the moving world's pairs, the one past them the obstacle
        tree —, which of them are measured): a pair whose bounding balls are farther apart
        than ``need`` (per pair) keeps that bound, the others are measured."""
        world = self._moving
        full = self.space.kin.full(q)
        count = len(self._results)
        own = pairs[pairs < count]
        pin.forwardKinematics(world.model, world.data, full)
        found = self._balls.lower_bounds(world.data, own)
        exact = np.zeros(len(pairs), dtype=bool)
        vague = np.flatnonzero(found <= (need if np.isscalar(need) else np.asarray(need)[:len(own)]))
        if 2 * len(vague) > count:  # most pairs: coal's loop over all of them
            pin.computeDistances(world.model, world.data, world.geometry, world.geometry_data, full)
            found[vague] = [self._results[p].min_distance for p in own[vague]]
        elif len(vague):
            pin.updateGeometryPlacements(world.model, world.data, world.geometry, world.geometry_data)
            found[vague] = [pin.computeDistance(world.geometry, world.geometry_data, int(p)).min_distance
                            for p in own[vague]]
        exact[vague] = True
        if len(own) < len(pairs):
            found = np.append(found, world.obstacle_clearance())
            exact[-1] = True
        return found, exact

    def _collisions_between(self, a: np.ndarray, b: np.ndarray,
                            known: tuple[np.ndarray, np.ndarray] | None) -> tuple[bool, tuple[np.ndarray, np.ndarray]]:
        """(no collision strictly between the free ends a and b, what is known at b) where
        ``known`` is, at a, (a lower bound (m) of every pair's distance, which of them are
        measured) — None: bounded here."""
        self._use_world()
        if known is None:
            known = self._pair_distances(a, self._every_pair, -math.inf)
        lower, measured = known
        closing = self._pair_levers @ np.abs(b - a)
        after = lower - closing  # a distance falls by at most its closing
        near = np.flatnonzero(lower <= closing)  # the others cannot close in by their bound at a
        measured_after = np.zeros_like(measured)
        if near.size == 0:
            return True, (after, measured_after)
        da = lower[near]
        db, exact = self._pair_distances(b, near, closing[near] - da)  # a ball bound where it is enough
        stale = exact & ~measured[near]  # measured at b, only bounded at a: measured there too
        if stale.any():
            da[stale] = self._pair_distances(a, near[stale])[0]
        after[near] = db
        measured_after[near] = exact
        return self._collision_free(a, b, near, da, db, closing[near]), (after, measured_after)

    def _collision_free(self, a: np.ndarray, b: np.ndarray, pairs: np.ndarray, da: np.ndarray, db: np.ndarray,
                        closing: np.ndarray) -> bool:
        """No collision between a and b, at the judge's steps, of the ``pairs`` with
        distances da and db (m) at the ends, which close in by at most ``closing`` (m) over
        the segment: the pairs that cannot close in by their distances are free; the others
        are followed by :meth:`_steps_free`."""
        short = closing >= da + db
        if not short.any() or float(closing.max()) <= MOTION_STEP:
            return True
        self.checks += 1
        return self._steps_free(a, b, pairs[short], da[short], db[short], closing[short])

    def _steps_free(self, a: np.ndarray, b: np.ndarray, pairs: np.ndarray, da: np.ndarray, db: np.ndarray,
                    closing: np.ndarray) -> bool:
        """No collision at any of the judge's steps strictly between a and b of the ``pairs``
        (distances da, db (m) at the ends, closing in by at most ``closing`` over the
        segment). Conservative advancement: a pair is free at the steps its distance,
        measured at a step before (or at an end), cannot close in by; the pairs whose bound
        runs out at the next such step are measured there (a heap of due steps), and a step
        where one touches (distance ≤ 0) is checked for collision."""
        n = self.steps(a, b)
        rate = [max(c, 1e-12) / n for c in closing.tolist()]  # m per step
        free_from = [min(n, math.floor(n - d / r) + 1) for d, r in zip(db.tolist(), rate)]  # free by b's distance
        ids = pairs.tolist()
        due = [(max(1, math.ceil(d / r)), k) for k, (d, r) in enumerate(zip(da.tolist(), rate))]
        due = [(s, k) for s, k in due if s < free_from[k]]
        heapq.heapify(due)
        while due:
            step = due[0][0]
            now = []
            while due and due[0][0] == step:
                now.append(heapq.heappop(due)[1])
            q = a + (b - a) * (step / n)
            found = self._exact_distances(q, [ids[k] for k in now])
            if min(found) <= 0.0 and self.space.in_collision(q):  # coal: no contact <=> a distance > 0
                return False
            for k, d in zip(now, found):
                later = step + max(1, math.ceil(d / rate[k]))
                if later < free_from[k]:
                    heapq.heappush(due, (later, k))
        return True

    def _exact_distances(self, q: np.ndarray, pairs: list[int]) -> list[float]:
        """Distances (m) at active joints ``q`` of ``pairs`` (indices as in :meth:`_pair_distances`)."""
        world = self._moving
        count = len(self._results)
        pin.forwardKinematics(world.model, world.data, self.space.kin.full(q))
        pin.updateGeometryPlacements(world.model, world.data, world.geometry, world.geometry_data)
        return [pin.computeDistance(world.geometry, world.geometry_data, p).min_distance if p < count
                else world.obstacle_clearance() for p in pairs]

    def _constraint_fault(self, q: np.ndarray, evaluators) -> str | None:
        kin = self.space.kin
        kin.update(q)
        for e in evaluators:
            if e.distance(kin) > e.tolerance:
                return f"`{e.constraint}` left"
        return None

    def _constraint_state(self, q: np.ndarray, evaluators) -> tuple[list[float], list[float]]:
        """(distances, :meth:`ChangeBound.spread` of each evaluator) at active joints ``q``."""
        kin = self.space.kin
        kin.update(q)
        return [e.distance(kin) for e in evaluators], [self._bound(e).spread(kin) for e in evaluators]

    def _bound(self, e) -> ChangeBound:
        bound = self._bounds.get(e)
        if bound is None:
            bound = self._bounds[e] = ChangeBound(self.space, e)
        return bound

    def _constraints_hold(self, a: np.ndarray, b: np.ndarray, evaluators, at_a: tuple[list, list],
                          at_b: tuple[list, list], depth: int = 0) -> str | None:
        """Why a constraint fails strictly between a and b (:meth:`_constraint_state` at the
        ends), or None: certified when no distance can rise above its tolerance in between
        (it is at most (d_a + d_b + change) / 2, and at most max(d_a, d_b) + bow,
        :class:`ChangeBound`), else halved, and checked at every step when that does not
        certify it in a few halvings."""
        dq = np.abs(b - a)
        if all(_certified(self._bound(e), e.tolerance, dq, x, y, sa, sb)
               for e, x, y, sa, sb in zip(evaluators, at_a[0], at_b[0], at_a[1], at_b[1])):
            return None
        n = self.steps(a, b)
        if depth >= 5 or n <= 4:
            for s in range(1, n):
                fault = self._constraint_fault(a + (b - a) * (s / n), evaluators)
                if fault is not None:
                    return fault
            return None
        middle = 0.5 * (a + b)
        at_m = self._constraint_state(middle, evaluators)
        for e, d in zip(evaluators, at_m[0]):
            if d > e.tolerance:
                return f"`{e.constraint}` left"
        return (self._constraints_hold(a, middle, evaluators, at_a, at_m, depth + 1)
                or self._constraints_hold(middle, b, evaluators, at_m, at_b, depth + 1))

    def segment_fault(self, a: np.ndarray, b: np.ndarray, evaluators) -> str | None:
        """Why the straight segment a → b is not valid strictly between its (collision-free)
        ends — a collision, a constraint left — or None."""
        return self._segment_fault(a, b, evaluators, None)[0]

    def _segment_fault(self, a: np.ndarray, b: np.ndarray, evaluators, known) -> tuple[str | None, tuple | None]:
        """(:meth:`segment_fault`, what is known of the pairs' distances at b) given what is
        known at a (see :meth:`_collisions_between`)."""
        if evaluators:
            self._use_world()
            fault = self._constraints_hold(a, b, evaluators, self._constraint_state(a, evaluators),
                                           self._constraint_state(b, evaluators))
            if fault is not None:
                return fault, None
        free, after = self._collisions_between(a, b, known)
        return (None if free else COLLISION), after

    def point_fault(self, q: np.ndarray, evaluators) -> str | None:
        """Why configuration ``q`` is not valid under ``evaluators``, or None."""
        self.checks += 1
        if self.space.in_collision(q):
            return COLLISION
        return self._constraint_fault(q, evaluators) if evaluators else None

    def path_fault(self, times: np.ndarray, configs: np.ndarray, evaluators_at: Callable[[float], tuple],
                   deadline: float | None = None) -> tuple[str, float] | None:
        """(why, when: s) of the first fault of the sampled path (times s, active-joint
        rows, linear in between), or None when it is valid. A segment between two samples
        is checked under the constraints active inside it (at its middle); consecutive
        segments on one straight joint-space line under the same constraints are checked
        as the one segment they make up (:func:`straight_runs`: the same points, fewer
        bounds). Raises :class:`CheckTimeout` once ``time.monotonic()`` passes ``deadline``."""
        known = None  # the pairs' distances at the run's start: lower bounds (m), which are measured
        ends, active = straight_runs(times, configs, evaluators_at)
        first = evaluators_at(float(times[0]))
        fault = self.point_fault(configs[0], first)
        if fault is not None:
            return f"{fault} at {times[0]:.3f} s", float(times[0])
        for (k, m), evaluators in zip(zip(ends, ends[1:]), active):
            if deadline is not None and wallclock.monotonic() > deadline:
                raise CheckTimeout(f"the check of a {times[-1] - times[0]:.2f} s path was at {times[k]:.3f} s")
            self.checks += 1
            if self.space.in_collision(configs[m]):
                return f"a collision at {times[m]:.3f} s", float(times[m])
            at_end = evaluators_at(float(times[m]))
            fault = self._constraint_fault(configs[m], at_end) if at_end else None
            if fault is not None:
                return f"{fault} at {times[m]:.3f} s", float(times[m])
            fault, known = self._segment_fault(configs[k], configs[m], evaluators, known)
            if fault is not None:
                return f"{fault} between {times[k]:.3f} s and {times[m]:.3f} s", 0.5 * float(times[k] + times[m])
        return None


def _certified(bound: ChangeBound, tolerance: float, dq: np.ndarray, da: float, db: float,
               spread_a: float, spread_b: float) -> bool:
    """Whether a distance da at one end of a segment and db at the other stays within
    ``tolerance`` in between, by either of ``bound``'s bounds."""
    worst = max(da, db)
    if worst > tolerance:
        return False
    return (da + db + bound(dq, spread_a, spread_b)) / 2.0 <= tolerance or worst + bound.bow(dq, worst) <= tolerance


def straight_runs(times: np.ndarray, configs: np.ndarray, evaluators_at: Callable[[float], tuple],
                  tolerance: float = 1e-9) -> tuple[list[int], list[tuple]]:
    """(sample indices where the sampled path bends or its active constraints change, the
    constraints active on each run between two of them): samples cut from one straight
    motion lie on one joint-space line, and the path between them is that line (rad). A
    sample stays inside a run only when the constraints active at it are the run's too."""
    ends, active = [0], []
    for k in range(len(times) - 1):
        evaluators = tuple(evaluators_at(0.5 * float(times[k] + times[k + 1])))
        if (active and evaluators == active[-1] and tuple(evaluators_at(float(times[k]))) == evaluators
                and _on_line(configs[ends[-2]], configs[k], configs[k + 1], tolerance)):
            ends[-1] = k + 1
            continue
        ends.append(k + 1)
        active.append(evaluators)
    return ends, active


def _on_line(a: np.ndarray, b: np.ndarray, c: np.ndarray, tolerance: float) -> bool:
    """Whether b lies on the straight segment a → c, strictly inside it (rad)."""
    ac, ab = c - a, b - a
    length = float(ac @ ac)
    if length <= 0.0:
        return False
    w = float(ab @ ac) / length
    return 0.0 < w < 1.0 and float(np.abs(ab - w * ac).max()) <= tolerance
