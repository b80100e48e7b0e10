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
"""

from __future__ import annotations

import numpy as np

GUARDED_TIP_SPEED = 0.03  #: m/s
GUARDED_JOINT_SPEED = 0.1  #: rad/s, when no tip moved along the arc
MIN_DISPLACEMENT = 0.005  #: m: a tip that moved less did not move
DAMPING = 0.01  #: damped least squares λ (m)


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

    def advance(self, dt: float) -> np.ndarray:
        """The next joint target, ``dt`` s later."""
        if self.arm is None:
            self.target = self.target + self.joint_velocity * dt
            return self.target
        jacobian = self.robot.frame_jacobian(self.arm.tip_id, self.target)[:, self.arm.v_indices]
        twist = np.concatenate([GUARDED_TIP_SPEED * self.direction, np.zeros(3)])
        rates = jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + DAMPING ** 2 * np.eye(6), twist)
        self.target = self.target.copy()
        self.target[self.arm.q_indices] += rates * dt
        return self.target
