"""The planner's Clearance: a subject's body kept ``d`` from every obstacle, by coal distances.

``X in Clearance(d = D)`` (docs/regions.md, *Clearance*) is a domain constraint on
configurations: its signed distance is D − c(q), with c the least coal distance between
a shape of X's body and an obstacle (< 0 inside: the body is farther than D from all of
them). Its gradient over the active joints is nᵀ·J_p, where p is the body's witness
point of that least distance and n coal's normal from the body towards the obstacle (the
clearance shrinks as p moves along n), so a projection pushes the body away from the
nearest obstacle.

The body and the obstacles come from the space (:meth:`PlanningSpace.body`,
:meth:`PlanningSpace.obstacles`); the obstacles are read again whenever the space plans
in another scene (after a pick-up, the picked object is no obstacle any more). Bounding
balls skip the pairs that cannot be the nearest one; the distance is exact either way.
c is 1-Lipschitz in the motion of the body's points (the obstacles do not move), which is
how the path check bounds it between samples (:class:`~stratgraph_cli.planning.levers.ChangeBound`).
"""

from __future__ import annotations

import math

import coal
import numpy as np

from stratgraph_cli.model.constraints import DomainConstraint
from stratgraph_cli.planning.evaluation import POSITION_MARGIN, POSITION_TOLERANCE, ConstraintEvaluator, _point_row
from stratgraph_cli.planning.kinematics import Attachment, Kinematics
from stratgraph_cli.world.obstacles import shape_ball


class ClearanceEvaluator(ConstraintEvaluator):
    """``X in Clearance(d)`` at the planner's configurations (see the module documentation)."""

    def __init__(self, constraint: DomainConstraint, frames) -> None:
        super().__init__(constraint)
        where = str(constraint)
        self.d = float(constraint.region.param("d"))
        self.subject = constraint.obj.subject
        self._where = where
        self._frames = frames
        self._scene = None
        #: (attachment, shape, ball centre in the shape's frame, ball radius) per body shape
        self.body: tuple[tuple[Attachment, coal.CollisionGeometry, np.ndarray, float], ...] = ()
        self._obstacles: tuple = ()
        self.obstacles()
        self.margin = POSITION_MARGIN
        self.tolerance = POSITION_TOLERANCE
        self._request = coal.DistanceRequest()
        self._result = coal.DistanceResult()

    def obstacles(self) -> tuple:
        """(shape, its coal placement, ball centre (world), ball radius) of every obstacle
        of the space's current scene (the body is read again with them)."""
        scene = self._frames.scene
        if scene is not self._scene:
            self.body = tuple((att, shape, *shape_ball(shape)) for att, shape in self._frames.body(self.subject, self._where))
            found = []
            for shape, placement in self._frames.obstacles(self.subject):
                centre, radius = shape_ball(shape)
                found.append((shape, coal.Transform3s(placement.rotation, placement.translation),
                              placement.act(centre), radius))
            self._scene, self._obstacles = scene, tuple(found)
        return self._obstacles

    def nearest(self, kin: Kinematics) -> tuple[float, int, np.ndarray, np.ndarray]:
        """(least distance c (m), the body shape's index, its witness point (world), the
        normal towards the obstacle) at the last update; c = inf without obstacles."""
        obstacles = self.obstacles()
        best, which, point, normal = math.inf, -1, None, None
        placed = []
        for k, (att, shape, centre, radius) in enumerate(self.body):
            pose = kin.placement(att)
            world_centre = pose.act(centre)
            for shape2, transform2, centre2, radius2 in obstacles:
                placed.append((float(np.linalg.norm(world_centre - centre2)) - radius - radius2, k, pose, shape2,
                               transform2))
        placed.sort(key=lambda item: item[0])
        result, request = self._result, self._request
        for bound, k, pose, shape2, transform2 in placed:
            if bound >= best:
                break  # every later pair's balls are farther apart than the nearest found
            result.clear()
            c = coal.distance(self.body[k][1], coal.Transform3s(pose.rotation, pose.translation), shape2, transform2,
                              request, result)
            if c < best:
                best, which = float(c), k
                point, normal = np.array(result.getNearestPoint1()), np.array(result.normal)
        return best, which, point, normal

    def distance(self, kin: Kinematics) -> float:
        return self.d - self.nearest(kin)[0]

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        c, k, point, normal = self.nearest(kin)
        if k < 0 or not self.body[k][0].moves:
            return self.d - c, np.zeros(kin.dof)
        return self.d - c, _point_row(kin, self.body[k][0].frame, point.tolist(), normal.tolist())

