"""Values into a region's local frame, and the orientation maps the regions use.

``frame_matrix`` is always the pose of the region frame in the world frame
(world_T_region): a 4×4 matrix as :meth:`stratgraph_cli.pose.Pose.matrix` returns, or a
:class:`~stratgraph_cli.pose.Pose`. Orientations are 3×3 rotation matrices; arrays may
carry leading batch axes. The ``*_from_region_frame`` helpers go back to the world, e.g.
for samples drawn in a region.

* Positions: ``to_region_frame`` (rotation and translation).
* Free vectors (velocity, force, a direction): ``vector_to_region_frame`` (rotation only).
* Orientation for a Cube: ``orientation_to_rotvec(orientation_to_region_frame(R, F))``,
  the rotation vector (axis · angle, rad, angle in [0, π]) of region_T_object.
* Orientation for a Cone: ``axis_direction(orientation_to_region_frame(R, F), axis)``,
  the object's axis (+z by default) expressed in the region frame.
"""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.pose import Pose

#: Above this angle (rad) the log map reads the axis from the symmetric part.
_NEAR_PI = math.pi - 1e-2


def _matrix(frame) -> np.ndarray:
    return frame.matrix() if isinstance(frame, Pose) else np.asarray(frame, dtype=float)


def to_region_frame(x_world, frame_matrix) -> np.ndarray:
    """Positions (..., 3) in world coordinates → coordinates in the region frame (m)."""
    m = _matrix(frame_matrix)
    return (np.asarray(x_world, dtype=float) - m[:3, 3]) @ m[:3, :3]


def from_region_frame(x_region, frame_matrix) -> np.ndarray:
    """Positions (..., 3) in region coordinates → world coordinates (m)."""
    m = _matrix(frame_matrix)
    return np.asarray(x_region, dtype=float) @ m[:3, :3].T + m[:3, 3]


def vector_to_region_frame(v_world, frame_matrix) -> np.ndarray:
    """Free vectors (..., 3) (velocity, force, direction) → region-frame components."""
    return np.asarray(v_world, dtype=float) @ _matrix(frame_matrix)[:3, :3]


def vector_from_region_frame(v_region, frame_matrix) -> np.ndarray:
    """Free vectors (..., 3) in region-frame components → world components."""
    return np.asarray(v_region, dtype=float) @ _matrix(frame_matrix)[:3, :3].T


def orientation_to_region_frame(R_world_object, frame_matrix) -> np.ndarray:
    """Object orientations (..., 3, 3) in the world → region_T_object rotations."""
    return _matrix(frame_matrix)[:3, :3].T @ np.asarray(R_world_object, dtype=float)


def orientation_from_region_frame(R_region_object, frame_matrix) -> np.ndarray:
    """region_T_object rotations (..., 3, 3) → object orientations in the world."""
    return _matrix(frame_matrix)[:3, :3] @ np.asarray(R_region_object, dtype=float)


def axis_direction(R_region_object, axis=(0.0, 0.0, 1.0)) -> np.ndarray:
    """The object's ``axis`` (a unit vector in the object frame) in the region frame, (..., 3)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    return np.asarray(R_region_object, dtype=float) @ a


def orientation_to_rotvec(R_region_object) -> np.ndarray:
    """Log map of SO(3): rotations (..., 3, 3) → rotation vectors (..., 3), ‖v‖ ∈ [0, π] (rad).

    At exactly π both ±v name the same rotation; the one returned is unspecified.
    """
    R = np.asarray(R_region_object, dtype=float)
    skew = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    sin2 = np.linalg.norm(skew, axis=-1)  # 2 sin θ
    cos_t = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    theta = np.arctan2(sin2 / 2.0, cos_t)
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(theta < 1e-6, 0.5 + theta**2 / 12.0, theta / np.where(sin2 > 0, sin2, 1.0))
    v = skew * factor[..., None]
    near = theta > _NEAR_PI
    if np.any(near):
        Rn = R[near]
        c = cos_t[near]
        B = (Rn + np.swapaxes(Rn, -1, -2)) / 2.0 - c[:, None, None] * np.eye(3)  # (1 − cos θ) n nᵀ
        k = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(B, k[:, None, None], axis=-1)[..., 0]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        sign = np.where(np.sum(axis * skew[near], axis=-1) < 0.0, -1.0, 1.0)
        v[near] = axis * (sign * theta[near])[:, None]
    return v


def orientation_to_rotvec_one(R_region_object) -> tuple[float, float, float]:
    """:func:`orientation_to_rotvec` of one 3×3 rotation (nested sequences or an array),
    with ``math`` on floats for hot loops."""
    rows = R_region_object.tolist() if isinstance(R_region_object, np.ndarray) else R_region_object
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rows
    wx, wy, wz = r21 - r12, r02 - r20, r10 - r01
    sin2 = math.sqrt(wx * wx + wy * wy + wz * wz)
    cos_t = (r00 + r11 + r22 - 1.0) / 2.0
    theta = math.atan2(sin2 / 2.0, cos_t)
    if theta <= _NEAR_PI:
        k = 0.5 + theta * theta / 12.0 if theta < 1e-6 else theta / sin2
        return (wx * k, wy * k, wz * k)
    diag = (r00 - cos_t, r11 - cos_t, r22 - cos_t)  # (1 − cos θ) n nᵀ, as in the batch version
    i = diag.index(max(diag))
    col = ((r00 - cos_t, (r01 + r10) / 2, (r02 + r20) / 2), ((r01 + r10) / 2, r11 - cos_t, (r12 + r21) / 2),
           ((r02 + r20) / 2, (r12 + r21) / 2, r22 - cos_t))[i]
    norm = math.sqrt(col[0] ** 2 + col[1] ** 2 + col[2] ** 2)
    sign = -1.0 if col[0] * wx + col[1] * wy + col[2] * wz < 0.0 else 1.0
    k = sign * theta / norm
    return (col[0] * k, col[1] * k, col[2] * k)


def rotvec_to_orientation(v) -> np.ndarray:
    """Exp map of SO(3): rotation vectors (..., 3) (rad) → rotation matrices (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    if v.shape == (3,):  # one vector: the same formula in floats (the array form costs ~25 µs)
        return _rotvec_one(*v.tolist())
    theta = np.linalg.norm(v, axis=-1)
    small = theta < 1e-6
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(theta) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(theta)) / safe**2)
    K = np.zeros(v.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)


def _rotvec_one(x: float, y: float, z: float) -> np.ndarray:
    """:func:`rotvec_to_orientation` of one rotation vector: I + a K + b K², K = [v]×."""
    theta = math.sqrt(x * x + y * y + z * z)
    if theta < 1e-6:
        a, b = 1.0 - theta**2 / 6.0, 0.5 - theta**2 / 24.0
    else:
        a, b = math.sin(theta) / theta, (1.0 - math.cos(theta)) / theta**2
    xx, yy, zz, xy, xz, yz = x * x, y * y, z * z, x * y, x * z, y * z
    return np.array([[1.0 - b * (yy + zz), -a * z + b * xy, a * y + b * xz],
                     [a * z + b * xy, 1.0 - b * (xx + zz), -a * x + b * yz],
                     [-a * y + b * xz, a * x + b * yz, 1.0 - b * (xx + yy)]])


def orientation_from_direction(direction, axis=(0.0, 0.0, 1.0), spin: float = 0.0) -> np.ndarray:
    """A rotation (3×3) taking the object ``axis`` onto ``direction``, then turned by
    ``spin`` (rad) about ``direction``: for sampling orientations from a direction cone,
    whose members are free about the axis."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    cross = np.cross(a, d)
    s, c = float(np.linalg.norm(cross)), float(np.dot(a, d))
    if s > 1e-12:
        turn = cross / s * math.atan2(s, c)
    elif c > 0.0:
        turn = np.zeros(3)
    else:  # antiparallel: a half turn about any axis perpendicular to a
        helper = np.eye(3)[int(np.argmin(np.abs(a)))]
        perp = np.cross(a, helper)
        turn = perp / np.linalg.norm(perp) * math.pi
    return rotvec_to_orientation(d * spin) @ rotvec_to_orientation(turn)
