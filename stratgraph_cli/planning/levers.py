"""Bounds on how far things move when the active joints change: the planner's own (planning
does not import the verifier), used by its path check at judge resolution.

A joint's *lever* for a point it carries is the length of the kinematic chain from the
joint's origin to the point (joint placements, prismatic joints at their farthest, the
frame's and the point's offsets), so a change Δq_j moves the point by at most
|Δq_j| · lever (1 per metre for a prismatic joint). Summed over the joints of a straight
joint-space segment this bounds the motion at every point of the segment, not only at
its ends.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from stratgraph_cli.planning.clearance import ClearanceEvaluator
from stratgraph_cli.planning.evaluation import (DirectionConeEvaluator, JointEvaluator, PositionEvaluator,
                                                RotationCubeEvaluator)
from stratgraph_cli.planning.kinematics import Attachment, Kinematics
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.world.collision import pair_indices
from stratgraph_cli.world.obstacles import shape_ball


def _length(v: np.ndarray) -> float:
    """The Euclidean length of a 3-vector, as ``np.linalg.norm`` computes it (√(v·v)), without its overhead."""
    return math.sqrt(float(v.dot(v)))


def joint_columns(space: PlanningSpace) -> dict[int, tuple[int, float]]:
    """pinocchio joint → (active column that moves it, |multiplier|): the active joints
    themselves, and the mimic joints that follow one of them."""
    model = space.robot.model
    column = {int(q): c for c, q in enumerate(space.active_q)}
    out = {j: (column[int(model.joints[j].idx_q)], 1.0) for j in range(1, model.njoints)
           if model.joints[j].nq == 1 and int(model.joints[j].idx_q) in column}
    for mimicking, mimicked in zip(model.mimicking_joints, model.mimicked_joints):
        if int(mimicked) in out:
            out[int(mimicking)] = (out[int(mimicked)][0], abs(float(model.joints[mimicking].extract().scaling)))
    return out


def _prismatic(model: pin.Model, j: int) -> bool:
    joint = model.joints[j] if model.joints[j].nq == 1 else model.joints[j].extract()
    return joint.shortname().startswith("JointModelP")


def extents(space: PlanningSpace) -> np.ndarray:
    """Per joint: how far (m) a prismatic joint can move its own frame during planning —
    the larger magnitude of its planning limits when it is active, of its fixed value
    otherwise; 0 for every other joint."""
    model = space.robot.model
    active = {int(q): c for c, q in enumerate(space.active_q)}
    out = np.zeros(model.njoints)
    for j in range(1, model.njoints):
        if model.joints[j].nq == 1 and _prismatic(model, j):
            q = int(model.joints[j].idx_q)
            c = active.get(q)
            out[j] = (abs(float(space.kin.q_full[q])) if c is None
                      else max(abs(float(space.lower[c])), abs(float(space.upper[c]))))
    return out


def chain_lengths(model: pin.Model, extent: np.ndarray) -> np.ndarray:
    """Per joint: the length (m) of the chain from the root to the joint's frame, with every
    prismatic joint above it at its farthest (``extent``, per joint)."""
    chain = np.zeros(model.njoints)
    for j in range(1, model.njoints):
        parent = model.parents[j]
        chain[j] = chain[parent] + _length(model.jointPlacements[j].translation) + extent[parent]
    return chain


def geometry_ball(obj: pin.GeometryObject) -> tuple[np.ndarray, float]:
    """(centre in its joint's frame, radius) (m) of a ball that holds a collision geometry."""
    centre, radius = shape_ball(obj.geometry)
    return obj.placement.act(centre), radius


def joint_levers(space: PlanningSpace) -> np.ndarray:
    """Per active joint (column): an upper bound (m/rad; 1 for a prismatic joint) on how
    far a unit change of the joint moves any collision geometry or frame it carries (a
    mimic joint's lever, times its multiplier, adds to the joint it follows)."""
    model = space.robot.model
    extent = extents(space)
    chain = chain_lengths(model, extent)
    reach = np.zeros(model.njoints)
    farthest: dict[int, float] = {}  # per joint, the farthest (m) a frame or geometry it carries reaches
    carried = [(int(f.parentJoint), _length(f.placement.translation)) for f in model.frames]
    for obj in space.world.geometry.geometryObjects:
        centre, radius = geometry_ball(obj)
        carried.append((int(obj.parentJoint), _length(centre) + radius))
    for joint, far in carried:
        farthest[joint] = max(far, farthest.get(joint, far))
    for joint, far in farthest.items():  # the chain length grows with far: its farthest decides
        for j in model.supports[joint]:
            if j > 0:
                reach[j] = max(reach[j], chain[joint] - chain[j] + extent[joint] + far)
    levers = np.zeros(len(space.active_q))
    for j, (c, scale) in joint_columns(space).items():
        levers[c] += scale * (1.0 if _prismatic(model, j) else reach[j])
    return levers


class BodyLevers:
    """Per active column, how far (m/rad; 1 for a prismatic joint) a unit change of it moves
    a point ``far`` (m) from the origin of a pinocchio joint: the chain from each supporting
    joint to that point (a mimic joint adds, times its multiplier, to the column it
    follows). The chain lengths are computed once for all the points asked about."""

    def __init__(self, space: PlanningSpace) -> None:
        self.model = space.robot.model
        self.extent = extents(space)
        self.chain = chain_lengths(self.model, self.extent)
        self.columns = {j: (c, scale, _prismatic(self.model, j)) for j, (c, scale) in joint_columns(space).items()}
        self.dof = len(space.active_q)
        self._supports = [list(s) for s in self.model.supports]  # read once: pinocchio copies it per access

    def __call__(self, joint: int, far: float) -> np.ndarray:
        out = np.zeros(self.dof)
        chain, columns = self.chain, self.columns
        for j in self._supports[joint]:
            if j in columns:
                c, scale, prismatic = columns[j]
                out[c] += scale * (1.0 if prismatic else chain[joint] - chain[j] + self.extent[joint] + far)
        return out


def pair_levers(space: PlanningSpace, geometry: pin.GeometryModel) -> np.ndarray:
    """Per collision pair of ``geometry`` and active joint: when the joint moves one body of
    the pair but not the other, its lever for that body (:class:`BodyLevers` of the far side
    of the body's bounding ball), else 0 — so ``pair_levers @ |Δq|`` bounds how much the
    pair's distance can change (in the frame of their common support, the joints both hang
    from move them together)."""
    body_levers = BodyLevers(space)
    own = []  # per geometry: each column's lever for it (0: the column does not move it)
    for obj in geometry.geometryObjects:
        centre, radius = geometry_ball(obj)
        own.append(body_levers(int(obj.parentJoint), _length(centre) + radius))
    pairs = geometry.collisionPairs
    if not len(pairs):
        return np.zeros((0, len(space.active_q)))
    own_rows = np.array(own).reshape(len(own), len(space.active_q))
    first, second = (own_rows[k] for k in pair_indices(geometry))
    return np.where(second > 0.0, 0.0, first) + np.where(first > 0.0, 0.0, second)


def clearance_levers(space: PlanningSpace, evaluator: ClearanceEvaluator) -> np.ndarray:
    """Per active joint: the largest lever (m/rad; 1 for a prismatic joint) of the joint for
    a ball round any shape of the clearance's body (0 for a joint that moves none)."""
    model = space.robot.model
    body_levers = BodyLevers(space)
    out = np.zeros(len(space.active_q))
    for att, _, centre, radius in evaluator.body:
        if att.frame is None:
            continue
        frame = model.frames[att.frame]
        far = float(np.linalg.norm(frame.placement.act(att.local.act(centre)))) + radius
        out = np.maximum(out, body_levers(int(frame.parentJoint), far))
    return out


class ChangeBound:
    """How much a constraint's distance can change (m or rad) over a straight joint-space
    segment, for the evaluators whose distance is 1-Lipschitz in what they look at.

    * a joint region: the joints' own change;
    * a point in a region (both may move): the point's motion in the region's frame. A
      joint that moves the point and not the frame moves it by at most its lever for the
      point; one that moves the frame and not the point turns the frame about an axis at
      most (lever for the frame's origin + |point − origin|) from the point; joints that
      move both move them together. |point − origin| is bounded along the segment by its
      values at the ends (:meth:`spread`) and how fast it can change;
    * an axis in a direction cone: the relative rotation, at most Σ|Δq| over the revolute
      joints that turn one of the two frames and not the other;
    * a rotation vector in a cube: that relative rotation θ times the largest norm of
      log3's derivative along the segment, (φ/2)/sin(φ/2) at the largest angle φ the
      relative rotation can reach (bounded from its angles at the ends, :meth:`spread`);
      none when φ could reach π, where the rotation vector jumps.

    * a clearance (:class:`~stratgraph_cli.planning.clearance.ClearanceEvaluator`): the
      obstacles stand still, so the least distance changes by at most the motion of the
      body's points — per joint, its largest lever for a ball round a body shape (read
      again when the body changes with the scene, a pick-up).

    Other evaluators have no bound (``None``): they are checked at every judge step.

    :meth:`bow` is a second, second-order bound for a region in a fixed frame: how far the
    distance can rise above the larger of its end values (see there).
    """

    def __init__(self, space: PlanningSpace, evaluator) -> None:
        self.evaluator = evaluator
        self._space = space
        self._clearance = isinstance(evaluator, ClearanceEvaluator)
        if self._clearance:
            self.bounded, self.uses_spread, self._joints, self._log = True, False, None, False
            self._body_scene, self._point_only = None, np.zeros(len(space.active_q))
            self._point_turns = None
            return
        self._joints = evaluator.columns if isinstance(evaluator, JointEvaluator) else None
        self.bounded = isinstance(evaluator, (JointEvaluator, PositionEvaluator, DirectionConeEvaluator,
                                              RotationCubeEvaluator))
        self._log = isinstance(evaluator, RotationCubeEvaluator)
        self.uses_spread = self._log or (isinstance(evaluator, PositionEvaluator) and evaluator.region_frame.moves)
        self._point_turns = None  # joints that turn the point's frame (rad/rad), where bow applies
        if not self.bounded or self._joints is not None:
            return
        model = space.robot.model
        extent = extents(space)
        chain = chain_lengths(model, extent)
        columns = joint_columns(space)
        n = len(space.active_q)

        def carried(att: Attachment) -> tuple[set[int], dict[int, float]]:
            """The joints that move the attachment's origin and their levers for it."""
            if att.frame is None:
                return set(), {}
            frame = model.frames[att.frame]
            joint = int(frame.parentJoint)
            offset = float(np.linalg.norm(frame.placement.translation)) + float(np.linalg.norm(att.local.translation))
            joints = {j for j in model.supports[joint] if j > 0}
            return joints, {j: chain[joint] - chain[j] + extent[joint] + offset for j in joints}

        obj = evaluator.obj
        point_joints, point_levers = carried(obj)
        frame_joints, frame_levers = carried(evaluator.region_frame)
        self._point_only = np.zeros(n)  # joints that move the point alone (m/rad)
        self._frame_only = np.zeros(n)  # joints that move the frame alone: its origin (m/rad)
        self._frame_turns = np.zeros(n)  # ... and how much they turn it (rad/rad)
        rotating = isinstance(evaluator, (DirectionConeEvaluator, RotationCubeEvaluator))
        region = evaluator.region
        fixed = not evaluator.region_frame.moves
        if fixed and isinstance(evaluator, PositionEvaluator) and region.convex:
            self._point_turns, self._bow_kind = np.zeros(n), "point"
        elif fixed and isinstance(evaluator, DirectionConeEvaluator) and region.a0 == 0.0:
            self._point_turns, self._bow_kind = np.zeros(n), "axis"
        for j, (c, scale) in columns.items():
            moves_point, moves_frame = j in point_joints, j in frame_joints
            prismatic = _prismatic(model, j)
            turn = 0.0 if prismatic else scale
            if self._point_turns is not None and moves_point:
                self._point_turns[c] += turn
            if moves_point == moves_frame:
                continue  # a joint moving both moves them together
            lever = scale * (1.0 if prismatic else (point_levers if moves_point else frame_levers)[j])
            if rotating:
                (self._point_only if moves_point else self._frame_only)[c] += turn
            elif moves_point:
                self._point_only[c] += lever
            else:
                self._frame_only[c] += lever
                self._frame_turns[c] += turn

    def spread(self, kin: Kinematics) -> float:
        """At the last update of ``kin``: |point − region frame origin| (m) of a point, the
        relative rotation's angle (rad) of a rotation vector; 0 when unused."""
        if not self.uses_spread:
            return 0.0
        e = self.evaluator
        a, b = kin.placement(e.obj), kin.placement(e.region_frame)
        if self._log:
            return float(np.linalg.norm(pin.log3(b.rotation.T @ a.rotation)))
        return float(np.linalg.norm(a.translation - b.translation))

    def bow(self, dq: np.ndarray, worst_end: float) -> float:
        """How far (m or rad) the distance can rise above ``worst_end``, the larger of its
        values at the two ends, along a straight joint-space segment of magnitudes ``dq``
        (inf where there is no such bound).

        A point p(s), s ∈ [0, 1], moved by joints turning its frame by at most θ = Σ|Δq_j|
        (revolute) and moving it by at most c = :meth:`__call__` (m), has |p''| ≤ 3θc
        (each joint's axis turns with the joints before it, and its lever's end moves by at
        most c), so it stays within 3θc/8 of the Cartesian chord between its ends, on which a
        convex region's signed distance (1-Lipschitz) is at most its larger end value. An
        axis a(s) (unit) turned by at most θ has |a''| ≤ 1.5θ², so it is within ε = 0.1875θ²
        of its chord, an angle of at most asin(ε) off the chord's direction; a cone about
        +z of opening ≤ 90° (a0 = 0) has convex sublevel cones, so along the chord the
        angle to +z is at most its larger end value.
        """
        if self._point_turns is None:
            return math.inf
        turn = float(dq @ self._point_turns)
        if self._bow_kind == "point":
            return 0.375 * turn * float(dq @ self._point_only)
        if worst_end + self.evaluator.region.a1 > 0.5 * math.pi:
            return math.inf
        off = 0.1875 * turn * turn
        return math.asin(off) if off < 1.0 else math.inf

    def __call__(self, dq: np.ndarray, spread_a: float = 0.0, spread_b: float = 0.0) -> float:
        """The bound for a joint change of magnitudes ``dq`` (inf without one), given
        :meth:`spread` at the two ends."""
        if not self.bounded:
            return math.inf
        if self._clearance:
            if self._body_scene is not self.evaluator._scene:
                self._body_scene, self._point_only = self.evaluator._scene, clearance_levers(self._space, self.evaluator)
            return float(dq @ self._point_only)
        if self._joints is not None:
            return float(dq[self._joints].sum())
        change = float(dq @ self._point_only) + float(dq @ self._frame_only)
        if self._log:
            widest = 0.5 * (spread_a + spread_b + change)  # the angle along the segment at most
            if widest >= math.pi - 1e-6:
                return math.inf
            return change if widest < 1e-9 else change * (0.5 * widest) / math.sin(0.5 * widest)
        if self.uses_spread:
            farthest = 0.5 * (spread_a + spread_b + change)  # |point − origin| changes by at most change
            change += float(dq @ self._frame_turns) * farthest
        return change
