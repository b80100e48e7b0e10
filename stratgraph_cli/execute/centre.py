"""Centring: an arm's tip kept on the axis of the cylinder about an object it must stay in.

A strategy may hold an arm's tip in a cylinder placed on an object (the force grasp's hand
within 20 mm of the box's axis while the fingers close). The plan puts the tip somewhere
in it (the planner's paths run along the edges of the regions), and the object, where the
plan was made for it, is where it was perceived at the start; while the fingers close, the
plan's tip wanders by millimetres across the cylinder, and the first finger that meets the
object shoves it by as much again. A :class:`Centring` does what a visually servoed arm
does: while the current node's arcs hold the tip in such a cylinder and the hand has not
yet picked the object up, the tip's target is moved, across the cylinder's axis only (its
height along the axis and the hand's orientation are the plan's), to the axis as sensed
now — the object's pose read every control step, noise-free in this simulation — at
:data:`CENTRING_SPEED` at most. Once the object is held (its grip has formed) the
correction is kept as it is: a held object moves with the hand, and following it would
chase it. The joints are solved by one damped-least-squares step on the arm's Jacobian,
from the plan's configuration, the orientation held.

Carrying (:meth:`Centring.follow`): once the hand holds the object and the plan goes on
from the pick-up, the object is where the grip put it in the hand, not where the plan's
grasp had it (the fingers pushed it, the hand could not go as low as planned with its
fingertips on the table); the correction then becomes the hand's offset that puts the
object back on its planned path (``T_tip · g_planned − T_tip · g_sensed``, positions
only, the object sensed at every control step: the offset is relative to the hand, so
moving the hand does not change it, and following it chases nothing), so that the lift
brings the object, not the hand, where the plan brings it (a box held 10 mm higher in the
hand than planned ended 94 mm above the table instead of 100; computed once, at the start
of the lift, a box that then settled 8 mm in the fingers ended 3-8 mm outside the target's
cube, where the plan ends the lift 3 mm inside its edge, and the strategy's window ran out:
4 of 500 tuning trials).
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.execute.paths import GRIP_DWELL
from stratgraph_cli.world.kinematics import damped_least_squares

CENTRING_SPEED = 0.05  #: m/s: how fast the tip's correction may change
DAMPING = 1e-3  #: damped least squares λ (m)


class Centring:
    """The tip correction of one execution; :meth:`apply` to every joint target."""

    def __init__(self, robot) -> None:
        self.robot = robot
        self.correction = np.zeros(3)  #: m, world: the tip's offset from the plan
        self.arm = None  #: the manipulator whose tip is corrected

    def update(self, target: np.ndarray, arm: str, frame: np.ndarray, dt: float) -> None:
        """Move the correction towards the one that puts ``arm``'s tip, at ``target``'s
        configuration, on the axis of the cylinder ``frame`` (world 4×4; z its axis)."""
        self.arm = self.robot.manipulators[arm]
        tip = self.robot.frame_position(self.arm.tip_id, target)
        axis = frame[:3, 2]
        offset = tip - frame[:3, 3]
        self._towards(-(offset - (offset @ axis) * axis), dt)

    def follow(self, grip, t: float, q: np.ndarray, objects: dict[str, np.ndarray], dt: float) -> str | None:
        """Carry ``grip``'s object on its planned path (see the module documentation): once
        the grip has formed and dwelt, the correction moves towards the hand's offset that
        puts the object, as sensed in ``objects`` (world 4×4 poses) at configuration ``q``,
        where the plan's grasp has it. The news, the first time: how far off it was held."""
        squeeze = grip.squeeze
        news = None
        if (grip.formed and squeeze.grasp is not None and self.arm is not None
                and t >= squeeze.at + grip.delay + GRIP_DWELL and squeeze.object in objects):
            tip = self.robot.frame_pose(self.robot.manipulators[squeeze.by].tip_id, q)
            held = objects[squeeze.object][:3, 3]  # the object where the grip holds it
            first = grip.carried is None
            grip.carried = tip[:3, :3] @ np.asarray(squeeze.grasp) + tip[:3, 3] - held  # the hand's whole offset
            if first:
                news = (f"{squeeze.object} held {1e3 * np.linalg.norm(grip.carried - self.correction):.1f} mm from "
                        "the plan's grasp: the hand moved to bring it on its planned path")
        if grip.carried is not None:
            self._towards(grip.carried, dt)
        return news

    def _towards(self, wanted: np.ndarray, dt: float) -> None:
        """Move the correction towards ``wanted`` (m, world) at :data:`CENTRING_SPEED` at most."""
        step = np.asarray(wanted, dtype=float) - self.correction
        limit = CENTRING_SPEED * dt
        norm = float(np.linalg.norm(step))
        self.correction = self.correction + (step if norm <= limit else step * (limit / norm))

    def apply(self, target: np.ndarray) -> np.ndarray:
        """``target`` (full configuration) with the arm's tip moved by the correction."""
        if self.arm is None or not np.any(self.correction):
            return target
        arm = self.arm
        jacobian = self.robot.frame_jacobian(arm.tip_id, target)[:, arm.v_indices]
        twist = np.concatenate([self.correction, np.zeros(3)])
        rates = damped_least_squares(jacobian, twist, DAMPING)
        out = np.array(target, dtype=float)
        out[arm.q_indices] += rates
        return out
