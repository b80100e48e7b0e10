"""The guarded move: past the planned end of an arc, the arm's tip goes on the way the arc
took it, slowly, until a condition of a conditional arc holds.

The direction is the tip's displacement over the arc (world frame, from its position at
the arc's start to its planned end) of the arm whose tip moved most — or, when the arc
holds that tip in a cylinder (``guide``: the cylinder's axis, world frame), along that
axis the way the displacement went, so that the move stays inside it; the tip moves along
it at :data:`GUARDED_TIP_SPEED` with its orientation held (joint velocities by damped
least squares on the arm's Jacobian, re-linearised every control step). An arc along
which no tip moved goes on in joint space: the arc's last joint velocity, its fastest
joint at :data:`GUARDED_JOINT_SPEED`.

Levelling: when the arm's approach axis (its tip frame's z axis) is within
:data:`LEVEL_WITHIN` of the move's direction — a hand moved down onto a support, pointing
down — the move turns the hand about its tip, at :data:`GUARDED_TURN_SPEED` at most, until
the plane through its fingertips (three or more: the hand's fingertip frames; with fewer,
the plane across the approach axis) lies across the direction, rather than hold the plan's
orientation; never so that the approach axis leaves the direction by more than it did at
the move's start (a hand inside a cone about the direction stays inside it). A hand whose
fingertips come down tilted meets the support with its lowest fingers first: the Barrett
hand of the force grasp, planned 11 deg off vertical (inside the arc's 20 deg cone) with
its fingers open 0.4 rad, had fingers 1 and 2 pressing on the table while finger 3, across
the 250 mm span, was still 48 mm above it; the table's push on two fingertips, their
friction included, read 33 deg off vertical at the wrist, outside the force condition's
30 deg cone, and the descent pushed on past its 100 N bound until the hand left its region
(3 of 100 fresh trials). Levelled, the fingertips meet the table together and their
sideways pushes cancel.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.world.kinematics import damped_least_squares

GUARDED_TIP_SPEED = 0.03  #: m/s
GUARDED_JOINT_SPEED = 0.1  #: rad/s, when no tip moved along the arc
MIN_DISPLACEMENT = 0.005  #: m: a tip that moved less did not move
DAMPING = 0.01  #: damped least squares λ (m)
GUARDED_TURN_SPEED = 0.4  #: rad/s: how fast the approach axis is turned onto the move's direction
LEVEL_WITHIN = np.radians(30.0)  #: the approach axis is levelled when this near the move's direction


class GuardedMove:
    """Joint targets (full configuration) of a guarded move that starts from ``q_end``, the
    planned end of the arc that ``path`` follows from ``t_start`` to ``t_end`` (s)."""

    def __init__(self, robot, path, t_start: float, t_end: float, guide: np.ndarray | None = None) -> None:
        self.robot = robot
        self.target = np.array(path.reference(t_end), dtype=float)
        start = path.reference(t_start)
        best, self.arm, self.direction = MIN_DISPLACEMENT, None, None
        for m in robot.manipulators.values():
            if not m.is_arm or m.tip_id < 0:
                continue
            moved = robot.frame_position(m.tip_id, self.target) - robot.frame_position(m.tip_id, start)
            if np.linalg.norm(moved) > best:
                best, self.arm, self.direction = float(np.linalg.norm(moved)), m, moved / np.linalg.norm(moved)
        if self.direction is not None and guide is not None and abs(float(self.direction @ guide)) > 0.5:
            self.direction = np.sign(float(self.direction @ guide)) * np.asarray(guide, dtype=float)
        velocity = path.velocity_before(t_end)
        self.joint_velocity = velocity * min(1.0, GUARDED_JOINT_SPEED / max(float(np.max(np.abs(velocity))), 1e-9))
        self.fingertips = [robot.frame_id(name) for m in robot.manipulators.values() if not m.is_arm
                           for name in m.fingertips]
        self.tilt = None if self.arm is None else self._angle(self._axis(), self.direction)  #: rad, at the start

    def advance(self, dt: float) -> np.ndarray:
        """The next joint target, ``dt`` s later."""
        if self.arm is None:
            self.target = self.target + self.joint_velocity * dt
            return self.target
        jacobian = self.robot.frame_jacobian(self.arm.tip_id, self.target)[:, self.arm.v_indices]
        twist = np.concatenate([GUARDED_TIP_SPEED * self.direction, self.turn(dt)])
        rates = damped_least_squares(jacobian, twist, DAMPING)
        self.target = self.target.copy()
        self.target[self.arm.q_indices] += rates * dt
        return self.target

    def _axis(self) -> np.ndarray:
        return self.robot.frame_pose(self.arm.tip_id, self.target)[:3, 2]

    @staticmethod
    def _angle(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.arctan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))

    def _normal(self, axis: np.ndarray) -> np.ndarray:
        """The normal of the fingertips' plane (oriented along ``axis``), or ``axis``."""
        if len(self.fingertips) < 3:
            return axis
        points = np.array([self.robot.frame_position(f, self.target) for f in self.fingertips])
        normal = np.linalg.svd(points - points.mean(axis=0))[2][-1]
        return normal if normal @ axis >= 0 else -normal

    def turn(self, dt: float) -> np.ndarray:
        """The angular velocity (rad/s, world) that turns the fingertips' plane across the
        move's direction (see the module documentation; zero when the approach axis is
        further than :data:`LEVEL_WITHIN` from it)."""
        axis = self._axis()
        if self._angle(axis, self.direction) > LEVEL_WITHIN:
            return np.zeros(3)
        normal = self._normal(axis)
        about = np.cross(normal, self.direction)
        angle = self._angle(normal, self.direction)
        if angle < 1e-6:
            return np.zeros(3)
        omega = about / np.linalg.norm(about) * min(GUARDED_TURN_SPEED, angle / dt)
        turned = axis + np.cross(omega, axis) * dt
        if self._angle(turned, self.direction) > max(self.tilt, self._angle(axis, self.direction)):
            return np.zeros(3)  # the approach axis would leave the direction further than planned
        return omega
