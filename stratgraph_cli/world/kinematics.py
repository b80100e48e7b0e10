"""Frame conventions shared by the robot model and inverse kinematics.

Jacobians are world-aligned (:data:`WORLD_ALIGNED`: expressed at the frame's origin,
in world axes); rows are linear velocity (m/s) then angular velocity (rad/s).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def damped_least_squares(jacobian: np.ndarray, error: np.ndarray, damping: float) -> np.ndarray:
    """The joint step Jᵀ(JJᵀ + λ²I)⁻¹ e that moves a frame by ``error`` (a 6-vector: m then
    rad, world-aligned as :data:`WORLD_ALIGNED`), with damping ``λ`` (m)."""
    rows = jacobian.shape[0]
    return jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + damping ** 2 * np.eye(rows), error)


def jacobian_at_point(jacobian: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """The 6×nv world-aligned Jacobian of a point rigidly attached to a frame.

    ``jacobian`` is the frame's world-aligned Jacobian (rows: linear m/s; angular rad/s),
    ``lever`` (m, world axes) the point minus the frame origin: v_point = v − lever × ω.
    """
    x, y, z = lever
    skew = np.array(((0.0, -z, y), (z, 0.0, -x), (-y, x, 0.0)))
    shifted = jacobian.copy()
    shifted[:3] -= skew @ jacobian[3:]
    return shifted
