"""Goal configurations pushed out of collision while they keep to their constraints.

A goal root is a projection onto the target's constraints; where the free part of that
set is small (a held bottle tilted over a held mug, its body close to the mug), most
projections land in collision, and drawing again near them rarely does better. A
:class:`Separator` projects such a configuration once more onto the same constraints
plus one inequality per colliding pair: the pair's signed distance (coal, m; < 0 when
they overlap) at least :data:`CLEARANCE`, aiming at :data:`SEPARATION`. The gradient of
a pair's distance over the active joints is nᵀ·(J_p2 − J_p1), with p1 and p2 the two
shapes' witness points and n coal's normal from the first shape towards the second, so a
Newton step moves the two shapes apart along n. Pairs that collide after that projection
are added, at most :data:`ROUNDS` times; one constraint per pair of names (a finger's
several shapes, the deepest of them).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from stratgraph_cli.planning.evaluation import POSITION_TOLERANCE, _point_row
from stratgraph_cli.planning.kinematics import Kinematics
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.space import PlanningSpace

#: Least signed distance (m) of a separated pair.
CLEARANCE = 0.001
#: Signed distance (m) a separating projection aims at.
SEPARATION = 0.005
#: Projections of one configuration, each with the pairs that collided after the last.
ROUNDS = 3
#: More colliding shape pairs than this and a configuration is not separated: the bodies
#: overlap deeply (a hand through the other hand's mug), and of 106 such goal projections
#: of Table II's row B-learned 10 could be separated, at 70 ms each, against 15 of 22 with
#: fewer pairs at 27 ms.
MOST_PAIRS = 20
#: A signed distance (m) below minus this is no measurement: coal's penetration search
#: (EPA) gave up on two deeply overlapping shapes (it returns −1.8e308).
DEEPEST = 1.0


class Unmeasurable(Exception):
    """coal found no penetration depth of a pair: the configuration is not separated."""


class PairSeparation:
    """``distance(shape i, shape j) ≥ CLEARANCE`` as a projection constraint: its signed
    distance is CLEARANCE − d (≤ 0 when the pair is far enough apart)."""

    def __init__(self, separator: "Separator", first: int, second: int) -> None:
        self._separator = separator
        self.pair = (first, second)
        self._frames = (separator.frame_of(first), separator.frame_of(second))
        self.margin = SEPARATION - CLEARANCE
        self.tolerance = POSITION_TOLERANCE

    def distance(self, kin: Kinematics) -> float:
        return CLEARANCE - self._separator.nearest(kin, *self.pair)[0]

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        d, p1, p2, normal = self._separator.nearest(kin, *self.pair)
        first, second = self._frames
        row = np.zeros(kin.dof)
        if first is not None:
            row += _point_row(kin, first, p1.tolist(), normal.tolist())
        if second is not None:
            row -= _point_row(kin, second, p2.tolist(), normal.tolist())
        return CLEARANCE - d, row


class Separator:
    """Projects configurations of a planning space out of collision (see the module doc)."""

    def __init__(self, space: PlanningSpace, projector: Projector) -> None:
        self.space = space
        self.projector = projector
        #: pinocchio frame of each joint (its JOINT frame: the joint's own placement), found
        #: when a first pair is kept apart (most searches never separate; 0.06-0.21 ms a search)
        self._joint_frames: dict[int, int] | None = None
        self._request = coal.DistanceRequest()
        self._result = coal.DistanceResult()

    def _shape(self, index: int) -> tuple[coal.CollisionGeometry, int, pin.SE3]:
        """(shape, parent joint (0 = fixed in the world), placement in that joint's frame)."""
        world = self.space.world
        count = world.geometry.ngeoms
        if index < count:
            obj = world.geometry.geometryObjects[index]
            return obj.geometry, int(obj.parentJoint), obj.placement
        return world.obstacles.geometries[index - count], 0, world.obstacles.placements[index - count]

    def frame_of(self, index: int) -> int | None:
        """The pinocchio frame shape ``index`` moves with, None when it is fixed in the world."""
        joint = self._shape(index)[1]
        if self._joint_frames is None:
            self._joint_frames = {int(frame.parentJoint): f for f, frame in enumerate(self.space.robot.model.frames)
                                  if frame.type == pin.FrameType.JOINT}
        return self._joint_frames.get(joint) if joint else None

    def nearest(self, kin: Kinematics, first: int, second: int) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """(signed distance (m), witness point on ``first``, on ``second`` (world), normal
        from ``first`` towards ``second``) at the kinematics' last update."""
        placed = []
        for index in (first, second):
            shape, joint, local = self._shape(index)
            pose = kin.data.oMi[joint] * local if joint else local
            placed += [shape, coal.Transform3s(pose.rotation, pose.translation)]
        result = self._result
        result.clear()
        d = float(coal.distance(*placed, self._request, result))
        if not d >= -DEEPEST:
            raise Unmeasurable(f"shapes {first} and {second}: signed distance {d}")
        return d, np.array(result.getNearestPoint1()), np.array(result.getNearestPoint2()), np.array(result.normal)

    def separate(self, q: np.ndarray, evaluators: tuple) -> np.ndarray | None:
        """A configuration near ``q`` that meets ``evaluators`` and is collision free, or
        None when more than :data:`MOST_PAIRS` pairs collide, the separating projections
        fail or a pair they kept apart collides again."""
        try:
            return self._separated(q, tuple(evaluators))
        except Unmeasurable:
            return None

    def _separated(self, q: np.ndarray, evaluators: tuple) -> np.ndarray | None:
        world, kin = self.space.world, self.space.kin
        kept: dict[tuple[str, str], tuple[int, int]] = {}
        for _ in range(ROUNDS):
            hits = world.colliding_pairs(kin.full(q))
            if not hits:
                return q
            if len(hits) > MOST_PAIRS:
                return None
            new = {key: pair for key, pair in self._deepest(q, hits).items() if key not in kept}
            if not new:
                return None
            kept.update(new)
            q = self.projector.project(q, evaluators + tuple(PairSeparation(self, *p) for p in kept.values()))
            if q is None:
                return None
        return None if self.space.in_collision(q) else q

    def _deepest(self, q: np.ndarray, hits: list[tuple[int, int]]) -> dict[tuple[str, str], tuple[int, int]]:
        """Of the colliding shape pairs ``hits`` at ``q``, the deepest per pair of names
        (links, objects, obstacles): one constraint for a finger's several shapes."""
        kin, names = self.space.kin, self.space.world.shape_names
        kin.update(q)
        deepest: dict[tuple[str, str], tuple[float, tuple[int, int]]] = {}
        for pair in hits:
            key = (names[pair[0]], names[pair[1]])
            d = self.nearest(kin, *pair)[0]
            if key not in deepest or d < deepest[key][0]:
                deepest[key] = (d, pair)
        return {key: pair for key, (_, pair) in deepest.items()}
