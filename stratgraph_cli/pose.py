"""Rigid poses: a position (m) and roll-pitch-yaw angles (rad, URDF convention).

``rpy`` is applied as in URDF: R = Rz(yaw) · Ry(pitch) · Rx(roll). A pose maps
coordinates in its child frame to its parent frame: p_parent = R · p_child + xyz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported where a matrix is made: reading a pose needs none
    import numpy as np


@dataclass(frozen=True)
class Pose:
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def is_identity(self) -> bool:
        return all(v == 0.0 for v in self.xyz) and all(v == 0.0 for v in self.rpy)

    def rotation(self) -> np.ndarray:
        """3×3 rotation matrix of this pose."""
        return rpy_to_matrix(self.rpy)

    def matrix(self) -> np.ndarray:
        """4×4 homogeneous transform (child → parent)."""
        import numpy as np

        out = np.eye(4)
        out[:3, :3] = self.rotation()
        out[:3, 3] = self.xyz
        return out

    @staticmethod
    def from_matrix(m: np.ndarray) -> "Pose":
        """Pose of a 4×4 homogeneous transform."""
        return Pose(tuple(float(v) for v in m[:3, 3]), matrix_to_rpy(m[:3, :3]))

    def compose(self, other: "Pose") -> "Pose":
        """self ∘ other: ``other`` expressed in the frame of ``self``."""
        return Pose.from_matrix(self.matrix() @ other.matrix())

    def inverse(self) -> "Pose":
        import numpy as np

        return Pose.from_matrix(np.linalg.inv(self.matrix()))


IDENTITY = Pose()


def rpy_to_matrix(rpy: tuple[float, float, float] | np.ndarray) -> np.ndarray:
    import numpy as np

    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def matrix_to_rpy(m: np.ndarray) -> tuple[float, float, float]:
    sp = -float(m[2, 0])
    sp = max(-1.0, min(1.0, sp))
    pitch = math.asin(sp)
    if abs(sp) < 1.0 - 1e-12:
        roll = math.atan2(float(m[2, 1]), float(m[2, 2]))
        yaw = math.atan2(float(m[1, 0]), float(m[0, 0]))
    else:  # gimbal lock: put all of the rotation about z into yaw
        roll = 0.0
        yaw = math.atan2(-float(m[0, 1]), float(m[1, 1]))
    return (roll, pitch, yaw)
