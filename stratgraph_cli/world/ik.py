"""Inverse kinematics by damped least squares with joint limits and random restarts.

A target is a 4×4 world pose (position and orientation) or a world position (3,) in m.
Errors are measured in the world: position error in m, orientation error as the angle
(rad) of the rotation from the current to the target orientation.
"""

from __future__ import annotations

import math
from typing import Mapping, Protocol

import numpy as np
import pinocchio as pin

from stratgraph_cli.pose import Pose
from stratgraph_cli.world.collision import CollisionScene
from stratgraph_cli.world.kinematics import WORLD_ALIGNED, jacobian_at_point

STALL_ITERATIONS = 12  # iterations without a 2 % drop of the squared error before a restart


class IkRobot(Protocol):
    """What IK reads of a robot (a :class:`stratgraph_cli.world.model.Robot` is one)."""

    model: pin.Model
    data: pin.Data
    lower: np.ndarray
    upper: np.ndarray
    free_indices: np.ndarray
    manipulators: Mapping

    def manipulator(self, name: str): ...
    def frame_id(self, frame: str | int) -> int: ...
    def clip(self, q: np.ndarray) -> np.ndarray: ...
    def random_configuration(self, rng: np.random.Generator) -> np.ndarray: ...
    def in_collision(self, q: np.ndarray, scene: CollisionScene | None = None) -> bool: ...


def _columns(robot: IkRobot, frame: str | int, joints: np.ndarray | str | None) -> tuple[int, np.ndarray]:
    """Frame id and the q indices IK may move (a manipulator's joints by default)."""
    if isinstance(frame, str) and frame in robot.manipulators:
        manipulator = robot.manipulator(frame)
        frame = manipulator.tip_id
        if joints is None:
            joints = manipulator.name
    fid = robot.frame_id(frame)
    if isinstance(joints, str):
        return fid, robot.manipulator(joints).q_indices
    if joints is not None:
        return fid, np.asarray(joints, dtype=int)
    for manipulator in robot.manipulators.values():
        if manipulator.tip_id == fid:
            return fid, manipulator.q_indices
    return fid, robot.free_indices


def solve_ik(
    robot: IkRobot,
    frame: str | int,
    target: np.ndarray | Pose,
    q0: np.ndarray | None = None,
    rng: np.random.Generator | None = None,
    joints: np.ndarray | str | None = None,
    offset: np.ndarray | None = None,
    tolerance: float = 1e-4,
    rotation_tolerance: float = 1e-3,
    max_iters: int = 100,
    restarts: int = 20,
    damping: float = 0.05,
    max_step: float = 0.5,
    scene: CollisionScene | None = None,
) -> np.ndarray | None:
    """A configuration placing ``frame`` (a frame name/id, or ``H1`` for its tip) at ``target``.

    ``target``: 4×4 world pose or :class:`Pose` (position and orientation) or a world
    position (3,). ``offset`` (4×4) is the pose of the controlled point in ``frame``
    (e.g. a held object's frame in the tip). Only the q indices ``joints`` (a
    manipulator name, an index array, or by default the joints of the manipulator
    whose tip is ``frame``) move; the others keep their values from ``q0``. The first
    attempt starts at ``q0``, each restart at a random configuration (``rng``, default
    seeded 0). A solution is within limits and, if ``scene`` is given, collision-free.
    Returns a new q, or None after ``restarts`` failed attempts.
    """
    fid, cols = _columns(robot, frame, joints)
    rng = rng if rng is not None else np.random.default_rng(0)
    if isinstance(target, Pose):
        target = target.matrix()
    target = np.asarray(target, dtype=float)
    position_only = target.shape == (3,)
    p_target = target if position_only else target[:3, 3]
    r_target = None if position_only else target[:3, :3]
    offset_se3 = None if offset is None else pin.SE3(np.asarray(offset)[:3, :3].copy(), np.asarray(offset)[:3, 3].copy())
    model, data = robot.model, robot.data
    lower, upper = robot.lower[cols], robot.upper[cols]
    rows = 3 if position_only else 6
    regulariser = damping * damping * np.eye(rows)
    base = robot.clip(np.asarray(q0, dtype=float)) if q0 is not None else robot.random_configuration(rng)
    for attempt in range(restarts + 1):
        q = base.copy()
        if attempt > 0:
            q[cols] = rng.uniform(lower, upper)
        best, since_best = math.inf, 0
        for _ in range(max_iters):
            jacobian = pin.computeFrameJacobian(model, data, q, fid, WORLD_ALIGNED)
            placement = data.oMf[fid]
            if offset_se3 is not None:
                lever = placement.rotation @ offset_se3.translation
                placement = placement * offset_se3
                jacobian = jacobian_at_point(jacobian, lever)
            error_p = p_target - placement.translation
            if position_only:
                error = error_p
                converged = error_p @ error_p <= tolerance * tolerance
            else:
                error_r = pin.log3(r_target @ placement.rotation.T)
                error = np.concatenate((error_p, error_r))
                converged = (error_p @ error_p <= tolerance * tolerance
                             and error_r @ error_r <= rotation_tolerance * rotation_tolerance)
            if converged:
                if scene is None or not robot.in_collision(q, scene):
                    return q
                break
            size = float(error @ error)
            if size < 0.98 * best:
                best, since_best = size, 0
            else:
                since_best += 1
                if since_best > STALL_ITERATIONS:  # stuck (a joint limit or a singularity): restart
                    break
            sub = jacobian[:rows, cols]
            step = sub.T @ np.linalg.solve(sub @ sub.T + regulariser, error)
            largest = np.abs(step).max()
            if largest > max_step:
                step *= max_step / largest
            q[cols] = np.clip(q[cols] + step, lower, upper)
    return None
