"""ConstrainedSample (Fig. 5): configurations drawn from the regions of a set of constraints.

Joint regions are sampled directly; a position (and an orientation) of one manipulator's
frame is drawn from its regions (in the regions' frames, m and rad) and reached by IK;
the result is then projected onto every constraint of the set. TDCSP-RRT uses it for the
samples that steer its extensions and for the goal roots of its backward tree.
"""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.planning.evaluation import (
    DirectionConeEvaluator, JointEvaluator, PositionEvaluator, RotationCubeEvaluator,
)
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.space import PlanningSpace

#: The evaluators whose region poses a manipulator's frame (reached by IK).
_POSED = (PositionEvaluator, DirectionConeEvaluator, RotationCubeEvaluator)


class ConstrainedSampler:
    """ConstrainedSample on a planning space, drawing from ``rng`` (the search's stream)."""

    def __init__(self, space: PlanningSpace, projector: Projector, rng: np.random.Generator, options: Options) -> None:
        self.space = space
        self.projector = projector
        self.rng = rng
        self.options = options

    def sample(self, evaluators, base: np.ndarray | None = None, project: bool = True) -> np.ndarray:
        """A configuration (active joints) from the regions of ``evaluators``: joint regions
        sampled directly, a position (and orientation) of one manipulator by IK (with
        probability ``options.ik_sample``), then (``project``) projected onto all. The
        joints not set by a region start uniform at random, or at ``base``."""
        space, rng = self.space, self.rng
        q = space.random_configuration(rng) if base is None else base.copy()
        for e in evaluators:
            if isinstance(e, JointEvaluator):
                try:
                    q[e.columns] = e.region.sample(rng, 1)[0]
                except ValueError:
                    pass
        posed = [e for e in evaluators if isinstance(e, _POSED) and e.obj.moves]
        if posed and rng.random() < self.options.ik_sample:
            q = self._ik_sample(q, posed)
        if not project:
            return q
        projected = self.projector.project(q, evaluators, iterations=self.options.sample_projection_iterations)
        return projected if projected is not None else q

    def _ik_sample(self, q: np.ndarray, posed) -> np.ndarray:
        """``q`` with one manipulator moved by IK to a pose drawn from the regions of one
        posed frame (``q`` unchanged when no position can be drawn or IK fails)."""
        from stratgraph_cli.regions.frames import orientation_from_direction, rotvec_to_orientation

        space, rng = self.space, self.rng
        kin = space.kin
        kin.update(q)
        pick = posed[int(rng.integers(len(posed)))]
        same = [e for e in posed if e.obj.frame == pick.obj.frame and e.obj.local == pick.obj.local]
        position = orientation = None
        for e in same:
            frame = kin.placement(e.region_frame)
            try:
                value = e.region.sample(rng, 1)[0]
            except ValueError:
                continue
            if isinstance(e, PositionEvaluator) and position is None:
                position = frame.act(np.asarray(value, dtype=float))
            elif isinstance(e, DirectionConeEvaluator) and orientation is None:
                local = orientation_from_direction(value, e.axis, rng.uniform(-math.pi, math.pi))
                orientation = frame.rotation @ local
            elif isinstance(e, RotationCubeEvaluator) and orientation is None:
                orientation = frame.rotation @ rotvec_to_orientation(value)
        if position is None:
            return q
        target = position
        if orientation is not None:
            target = np.eye(4)
            target[:3, :3] = orientation
            target[:3, 3] = position
        solution = space.robot.ik(pick.obj.frame, target, q0=kin.full(q), rng=rng, joints=self._joints_of(pick.obj.frame),
                                  offset=pick.obj.local.homogeneous, restarts=0, max_iters=60)
        return q if solution is None else solution[space.active_q]

    def _joints_of(self, frame: int) -> np.ndarray | None:
        """The joint indices of the manipulator whose tip is ``frame`` (None: no manipulator's)."""
        for name in self.space.manipulators:
            m = self.space.robot.manipulators[name]
            if m.tip_id == frame:
                return m.q_indices
        return None
