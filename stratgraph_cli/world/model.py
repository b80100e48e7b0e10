"""The :class:`Robot`: a pinocchio model with manipulators, sensors, limits and collision.

Configurations ``q`` are pinocchio configuration vectors (rad for revolute joints, m
for prismatic ones), one entry per non-mimic joint in :attr:`Robot.joint_names` order;
mimic joints (coupled fingers) follow their mimicked joint. Poses are 4×4 homogeneous
matrices mapping frame coordinates to world coordinates. Jacobians are 6×nv, rows
(linear; angular), world-aligned at the frame origin (pinocchio's LOCAL_WORLD_ALIGNED).
"""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from stratgraph_cli.errors import RobotError
from stratgraph_cli.world.collision import CollisionScene, CollisionWorld, build_robot_geometry
from stratgraph_cli.world.description import RobotDescription, read_description, resolve_robot_path
from stratgraph_cli.world.ik import solve_ik
from stratgraph_cli.world.kinematics import WORLD_ALIGNED, jacobian_at_point
from stratgraph_cli.world.urdf_collision import unreadable_mesh

@dataclass(frozen=True)
class Manipulator:
    """An arm (``H1``: joints and a tip frame) or a hand (``G1``: joints, optional tip/fingertips).

    ``q_indices``/``v_indices`` index the configuration/velocity vectors; ``tip_id`` is
    the pinocchio frame id of ``tip`` (or -1).
    """

    name: str
    joints: tuple[str, ...]
    q_indices: np.ndarray
    v_indices: np.ndarray
    tip: str | None
    tip_id: int
    fingertips: tuple[str, ...]

    @property
    def is_arm(self) -> bool:
        return self.name.startswith("H")


@dataclass(frozen=True)
class Sensor:
    """A sensor of the robot (``F1``); ``type`` is ``wrench``, measured in ``frame``."""

    name: str
    type: str
    frame: str
    frame_id: int


@contextmanager
def quiet_stderr():
    """Silence C++ libraries (urdfdom prints parse errors itself) by closing fd 2 for a moment."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)
            yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _build_model(desc: RobotDescription) -> pin.Model:
    try:
        with quiet_stderr():
            model = pin.buildModelFromUrdf(str(desc.urdf), mimic=True)
    except (RuntimeError, ValueError) as exc:
        raise RobotError(f"{desc.urdf}: not a loadable URDF: {str(exc).splitlines()[0]}") from None
    if model.nq != model.nv:
        raise RobotError(f"{desc.urdf}: continuous or floating joints are not supported (nq {model.nq} != nv {model.nv})")
    for j in range(1, model.njoints):
        for i in range(model.joints[j].idx_q, model.joints[j].idx_q + model.joints[j].nq):
            low, high = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            if not low <= high:  # inverted (urdfdom refuses NaN): no configuration is within them
                raise RobotError(f"{desc.urdf}: joint {model.names[j]}: lower limit {low:.6g} is above "
                                 f"its upper limit {high:.6g}")
    return model


def _add_frames(model: pin.Model, desc: RobotDescription) -> None:
    """Add robot.yaml's extra ``frames`` to the model, each fixed to its parent frame."""
    for spec in desc.frames.values():
        if model.existFrame(spec.name):
            raise RobotError(f"{desc.path}: frames.{spec.name}: {desc.urdf.name} already has a frame of that name")
        if not model.existFrame(spec.parent):
            raise RobotError(f"{desc.path}: frames.{spec.name}.parent: no frame {spec.parent!r} in {desc.urdf.name}")
        parent_id = model.getFrameId(spec.parent)
        parent = model.frames[parent_id]
        local = pin.SE3(pin.rpy.rpyToMatrix(*spec.rpy), np.array(spec.xyz, dtype=float))
        model.addFrame(pin.Frame(spec.name, parent.parentJoint, parent_id, parent.placement * local,
                                 pin.FrameType.OP_FRAME))


class Robot:
    """A robot loaded from a robot.yaml (see :func:`load_robot`)."""

    def __init__(self, desc: RobotDescription) -> None:
        self.description = desc
        self.name = desc.name
        self.path = desc.path
        self.model = _build_model(desc)
        _add_frames(self.model, desc)
        self.data = self.model.createData()
        self.nq = self.model.nq
        self.nv = self.model.nv
        self._joint_ids = {self.model.names[j]: j for j in range(1, self.model.njoints)}
        self.mimic_joints: dict[str, str] = self._mimic_joints()
        self.joint_names: tuple[str, ...] = tuple(
            self.model.names[j] for j in range(1, self.model.njoints)
            if self.model.joints[j].nq > 0)
        self.lower = np.array(self.model.lowerPositionLimit, dtype=float)
        self.upper = np.array(self.model.upperPositionLimit, dtype=float)
        self.velocity_limits = np.array(self.model.velocityLimit, dtype=float)
        self._frame_ids: dict[str, int] = {}
        self.manipulators: dict[str, Manipulator] = {
            name: self._manipulator(spec) for name, spec in desc.manipulators.items()}
        self.sensors: dict[str, Sensor] = {
            name: Sensor(name, s.type, s.frame, self._frame(s.frame, f"sensors.{name}.frame"))
            for name, s in desc.sensors.items()}
        self.locked_joints: dict[str, float] = dict(desc.locked_joints)
        locked = [self.q_index(j, f"locked_joints.{j}") for j in desc.locked_joints]
        self._locked_indices = np.array(locked, dtype=int)
        self._locked_values = np.array(list(desc.locked_joints.values()), dtype=float)
        self.free_indices = np.array([i for i in range(self.nq) if i not in set(locked)], dtype=int)
        self.configurations: dict[str, np.ndarray] = {
            name: self._configuration(values, f"configurations.{name}")
            for name, values in desc.configurations.items()}
        try:
            self.geometry = build_robot_geometry(desc, self.model)
        except RobotError as exc:  # coal's cause names its own source file: name the mesh instead
            raise unreadable_mesh(desc.meshes) or exc from None
        self._self_world: CollisionWorld | None = None

    # ---- names, indices, configurations -------------------------------------------
    def _mimic_joints(self) -> dict[str, str]:
        """Mimic joint name → name of the joint it follows."""
        return {self.model.names[a]: self.model.names[b]
                for a, b in zip(self.model.mimicking_joints, self.model.mimicked_joints)}

    def q_index(self, joint: str, what: str = "joint") -> int:
        """Index in q of a (non-mimic) joint; RobotError naming ``what`` otherwise."""
        if joint in self.mimic_joints:
            raise RobotError(f"{self.path}: {what}: joint {joint!r} is a mimic of {self.mimic_joints[joint]!r}; name that one")
        if joint not in self._joint_ids:
            raise RobotError(f"{self.path}: {what}: no joint {joint!r} in {self.description.urdf.name}")
        return int(self.model.joints[self._joint_ids[joint]].idx_q)

    def _frame(self, frame: str, what: str) -> int:
        if not self.model.existFrame(frame):
            raise RobotError(f"{self.path}: {what}: no frame {frame!r} in {self.description.urdf.name}")
        return int(self.model.getFrameId(frame))

    def _manipulator(self, spec) -> Manipulator:
        q_idx = [self.q_index(j, f"manipulators.{spec.name}.joints") for j in spec.joints]
        v_idx = [int(self.model.joints[self._joint_ids[j]].idx_v) for j in spec.joints]
        tip_id = self._frame(spec.tip, f"manipulators.{spec.name}.tip") if spec.tip else -1
        for tip in spec.fingertips:
            self._frame(tip, f"manipulators.{spec.name}.fingertips")
        return Manipulator(spec.name, spec.joints, np.array(q_idx, dtype=int), np.array(v_idx, dtype=int),
                           spec.tip, tip_id, spec.fingertips)

    def _configuration(self, values: dict[str, float], what: str) -> np.ndarray:
        q = np.zeros(self.nq)
        for joint, value in values.items():
            q[self.q_index(joint, what)] = value
        if self._locked_indices.size:
            q[self._locked_indices] = self._locked_values
        return q

    def configuration(self, name: str) -> np.ndarray:
        """A copy of the named configuration; RobotError if the robot has none of that name."""
        if name not in self.configurations:
            known = ", ".join(self.configurations) or "none"
            raise RobotError(f"{self.path}: no configuration {name!r} (known: {known})")
        return self.configurations[name].copy()

    def configuration_from(self, values: dict[str, float], base: np.ndarray | None = None) -> np.ndarray:
        """q from a joint-name → value map over ``base`` (default: zeros, locked joints at their values)."""
        q = self._configuration({}, "configuration") if base is None else np.array(base, dtype=float)
        for joint, value in values.items():
            q[self.q_index(joint, "configuration")] = float(value)
        return q

    def manipulator(self, name: str) -> Manipulator:
        """The manipulator ``H1``/``G1``/...; RobotError if the robot has none of that name."""
        if name not in self.manipulators:
            known = ", ".join(self.manipulators) or "none"
            raise RobotError(f"{self.path}: robot {self.name} has no manipulator {name!r} (has {known})")
        return self.manipulators[name]

    def frame_id(self, frame: str | int) -> int:
        """Pinocchio frame id of a frame name (ids pass through)."""
        if isinstance(frame, (int, np.integer)):
            return int(frame)
        fid = self._frame_ids.get(frame)
        if fid is None:
            fid = self._frame_ids[frame] = self._frame(frame, "frame")
        return fid

    # ---- limits and sampling -------------------------------------------------------
    def within_limits(self, q: np.ndarray, tolerance: float = 1e-9) -> bool:
        """True if every joint of ``q`` is within its position limits (± tolerance)."""
        return bool(np.all(q >= self.lower - tolerance) and np.all(q <= self.upper + tolerance))

    def limit_violations(self, q: np.ndarray, tolerance: float = 1e-9) -> list[str]:
        """Human-readable list of the joints of ``q`` outside their limits."""
        return [f"{name} = {q[i]:.4g} outside [{self.lower[i]:.4g}, {self.upper[i]:.4g}]"
                for i, name in enumerate(self.joint_names)
                if not self.lower[i] - tolerance <= q[i] <= self.upper[i] + tolerance]

    def clip(self, q: np.ndarray) -> np.ndarray:
        """``q`` clipped into the position limits (a new array)."""
        return np.clip(q, self.lower, self.upper)

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform random q within the position limits, locked joints at their values."""
        q = rng.uniform(self.lower, self.upper)
        if self._locked_indices.size:
            q[self._locked_indices] = self._locked_values
        return q

    # ---- kinematics ---------------------------------------------------------------
    def forward(self, q: np.ndarray) -> None:
        """Forward kinematics of every joint and frame into :attr:`data` (``data.oMf``)."""
        pin.framesForwardKinematics(self.model, self.data, q)

    def frame_pose(self, frame: str | int, q: np.ndarray) -> np.ndarray:
        """4×4 pose of ``frame`` in the world at ``q`` (frame → world)."""
        fid = self.frame_id(frame)
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, fid).homogeneous

    def frame_position(self, frame: str | int, q: np.ndarray) -> np.ndarray:
        """World position (m) of the origin of ``frame`` at ``q``."""
        fid = self.frame_id(frame)
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, fid).translation.copy()

    def frame_jacobian(self, frame: str | int, q: np.ndarray) -> np.ndarray:
        """6×nv Jacobian of ``frame`` at ``q``: rows (linear m/s; angular rad/s), world-aligned."""
        return pin.computeFrameJacobian(self.model, self.data, q, self.frame_id(frame), WORLD_ALIGNED)

    def pose_and_jacobian(self, frame: str | int, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(4×4 world pose, 6×nv world-aligned Jacobian) of ``frame`` at ``q`` in one pass."""
        fid = self.frame_id(frame)
        jacobian = pin.computeFrameJacobian(self.model, self.data, q, fid, WORLD_ALIGNED)
        return self.data.oMf[fid].homogeneous, jacobian

    # ---- inverse kinematics ---------------------------------------------------------
    def ik(self, frame: str | int, target: np.ndarray, q0: np.ndarray | None = None,
           rng: np.random.Generator | None = None, joints: np.ndarray | str | None = None, **options) -> np.ndarray | None:
        """Joint configuration placing ``frame`` at ``target`` (see :func:`stratgraph_cli.world.ik.solve_ik`)."""
        return solve_ik(self, frame, target, q0=q0, rng=rng, joints=joints, **options)

    # ---- collision ------------------------------------------------------------------
    def collision_world(self, scene: CollisionScene | None = None) -> CollisionWorld:
        """The collision world of this robot alone (``scene=None``) or in ``scene``."""
        if scene is not None:
            return scene.collision_world()
        if self._self_world is None:
            self._self_world = CollisionWorld.build(self.model, self.geometry)
        return self._self_world

    def in_collision(self, q: np.ndarray, scene: CollisionScene | None = None) -> bool:
        """True if ``q`` collides with itself, or (given ``scene``) with the scene or held objects."""
        return self.collision_world(scene).in_collision(q)

    def collisions(self, q: np.ndarray, scene: CollisionScene | None = None) -> list[tuple[str, str]]:
        """Every colliding pair at ``q`` as (link or object name, link or object name)."""
        return self.collision_world(scene).collisions(q)

    @property
    def active_collision_pairs(self) -> int:
        """Number of robot self-collision pairs checked."""
        return len(self.geometry.collisionPairs)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, nq={self.nq}, manipulators={list(self.manipulators)})"


def load_robot(name_or_path: str | Path) -> Robot:
    """Load a shipped robot by name (``panda``) or any robot.yaml / robot folder by path."""
    return Robot(read_description(resolve_robot_path(name_or_path)))
