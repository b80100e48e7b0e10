"""Every domain constraint of a TDCSP along a robot motion, on the robot model and the scene.

Where a subject is (the judge's reading of the world, nothing of the planner):

* a manipulator ``H1``: its tip frame (robot.yaml), or the robot frame ``H1.<frame>``;
* a scene object (a strategy parameter bound by the scene's ``bind``, or an object of
  the same name): lying at its scene pose, or held at its grasp in the holder's tip
  frame; a named frame ``bottle.opening`` composes the knowledge-base frame;
* a region frame: the world, or a subject's frame, then the region's offset;
* ``G1.fingertips``: the fingertip frames robot.yaml lists for the hand;
* ``H1.theta[i, ..]``: the manipulator's joints (robot.yaml order), in the full
  configuration;
* ``X in Clearance(d)``: :mod:`stratgraph_cli.verify.clearance`; a region ``at start(X)``:
  X's frame at the start configuration of the scene the run began in (fixed).

Placement tracks are keyed by pinocchio frame id, computed by forward kinematics at
every grid configuration (:func:`stratgraph_cli.verify.robot_checks.collision_sweep`
reads them from the collision check's own pass).
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.constraints import FINGERTIPS, DomainConstraint, FrameRef, Quantity, RegionKind, is_hand
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.verify.clearance import body_of, clearance_values, obstacles_of
from stratgraph_cli.verify.values import (Attachment, ConstraintTrace, axis_values, keyed_constraints, point_values,
                                           rotation_values, signed_distance, velocity_values)

#: Why a force constraint has no value on a planned trajectory.
NO_FORCE_MODEL = "the verifier has no force model: forces are not part of a trajectory (verify a recorded run with wrenches)"


def is_manipulator(robot, subject: str) -> bool:
    return subject in robot.manipulators or (subject[:1] in "HGF" and subject[1:].isdigit())


class SubjectFrames:
    """Attachments of subjects of ``scene`` (objects held as the scene says) on ``robot``."""

    def __init__(self, tdcsp: TDCSP, robot, scene, origin=None) -> None:
        self.robot = robot
        self.scene = scene
        #: the scene the run started in (before any pick-up): where ``start(X)`` frames are
        self.origin = origin if origin is not None else scene
        self.bindings = scene.bind_for(tdcsp.parameters) if tdcsp.parameters else {}

    def object_name(self, subject: str) -> str:
        return self.bindings.get(subject, subject)

    def _manipulator(self, subject: str, where: str):
        if subject not in self.robot.manipulators:
            have = ", ".join(self.robot.manipulators) or "none"
            raise InputError(f"{where}: robot {self.robot.name} has no manipulator {subject} (has {have})")
        return self.robot.manipulators[subject]

    def attachment(self, subject: str, frame: str | None, where: str, scene=None) -> Attachment:
        """The rigid frame of a manipulator (its tip, or a robot frame) or of a scene object
        (as ``scene`` holds it, default the one checked)."""
        if is_manipulator(self.robot, subject):
            m = self._manipulator(subject, where)
            if frame is not None:
                return Attachment(self.robot.frame_id(frame), np.eye(4))
            if m.tip_id < 0:
                raise InputError(f"{where}: manipulator {subject} has no tip frame")
            return Attachment(int(m.tip_id), np.eye(4))
        obj = (scene or self.scene).object(self.object_name(subject))
        try:
            offset = obj.type.frame(frame).matrix()
        except KeyError as exc:
            raise InputError(f"{where}: {exc.args[0]}") from None
        if obj.held_by is not None:
            tip = self.robot.manipulators[obj.held_by].tip_id
            return Attachment(int(tip), obj.grasp.matrix() @ offset)
        return Attachment(None, obj.pose.matrix() @ offset)

    def region_frame(self, ref: FrameRef, where: str) -> Attachment:
        offset = ref.offset.matrix()
        if ref.is_world:
            return Attachment(None, offset)
        if ref.start:  # where the frame was at the start of the run: the origin scene's start
            return Attachment(None, self.start_placement(ref.subject, ref.frame, where) @ offset)
        return self.attachment(ref.subject, ref.frame, where).then(offset)

    def start_placement(self, subject: str, frame: str | None, where: str) -> np.ndarray:
        """World pose (4×4) of ``subject``'s frame at the origin scene's start configuration."""
        att = self.attachment(subject, frame, where, self.origin)
        if att.key is None:
            return att.local
        return self.robot.frame_pose(att.key, np.asarray(self.origin.start, dtype=float)) @ att.local

    def axis(self, subject: str) -> np.ndarray:
        if is_manipulator(self.robot, subject):
            return np.array([0.0, 0.0, 1.0])
        return np.asarray(self.scene.object(self.object_name(subject)).type.axis, dtype=float)

    def joint_columns(self, subject: str, indices, where: str) -> np.ndarray:
        m = self._manipulator(subject, where)
        if indices is not None and any(not 0 <= i < len(m.q_indices) for i in indices):
            raise InputError(f"{where}: {subject} of robot {self.robot.name} has {len(m.q_indices)} joint(s)")
        return np.asarray(m.q_indices if indices is None else m.q_indices[list(indices)], dtype=int)

    def fingertips(self, hand: str, where: str) -> tuple[Attachment, ...]:
        m = self._manipulator(hand, where)
        if not m.fingertips:
            raise InputError(f"{where}: {hand} of robot {self.robot.name} lists no fingertips "
                             f"(robot.yaml manipulators.{hand}.fingertips)")
        return tuple(Attachment(self.robot.frame_id(tip), np.eye(4)) for tip in m.fingertips)


class _Compiled:
    """One constraint resolved in a scene: what it reads and how."""

    def __init__(self, key: int, c: DomainConstraint, frames: SubjectFrames) -> None:
        self.key, self.constraint = key, c
        where = f"{c.span or c}"
        obj, q = c.obj, c.obj.quantity
        self.points: tuple[Attachment, ...] = ()
        self.frame: Attachment | None = None
        self.columns = None
        self.axis = None
        self.body: list = []
        if c.region.kind is RegionKind.CLEARANCE:
            name = None if is_manipulator(frames.robot, obj.subject) else frames.object_name(obj.subject)
            if name is None:
                frames._manipulator(obj.subject, where)
            self.body = body_of(frames.robot, frames.scene, obj.subject, name, where)
            lying = [(shape, a.local) for a, shape in self.body if a.key is None] if name is not None else []
            self.obstacles = obstacles_of(frames.scene, {name}, lying)
            self.points = tuple(a for a, _ in self.body)
            return
        if q is Quantity.FORCE:
            return
        if q is Quantity.JOINTS:
            self.columns = frames.joint_columns(obj.subject, obj.indices, where)
            return
        self.frame = frames.region_frame(c.region.frame, where)
        if obj.frame == FINGERTIPS and is_hand(obj.subject) and q is Quantity.POSITION:
            self.points = frames.fingertips(obj.subject, where)
        else:
            self.points = (frames.attachment(obj.subject, obj.frame, where),)
        if q is Quantity.ORIENTATION:
            if c.region.kind not in (RegionKind.CONE, RegionKind.CUBE):
                raise InputError(f"{where}: an orientation can only be constrained by a Cone (axis angle) or a "
                                 f"Cube (rotation vector), not a {c.region.kind.value}")
            self.axis = frames.axis(obj.subject)

    @property
    def attachments(self) -> tuple[Attachment, ...]:
        return self.points + ((self.frame,) if self.frame is not None else ())

    def trace(self, grid: np.ndarray, configs: np.ndarray, tracks: dict,
              forces: dict[str, np.ndarray]) -> ConstraintTrace:
        c, n = self.constraint, len(grid)
        q = c.obj.quantity
        if c.region.kind is RegionKind.CLEARANCE:
            return ConstraintTrace(self.key, c, clearance_values(float(c.region.param("d")), self.body, self.obstacles,
                                                                 tracks, n))
        if q is Quantity.FORCE:
            if c.obj.subject not in forces:
                return ConstraintTrace(self.key, c, None, NO_FORCE_MODEL)
            values = forces[c.obj.subject]
            if not c.region.frame.is_world:
                return ConstraintTrace(self.key, c, None, "a force in a moving region frame is not evaluated")
            return ConstraintTrace(self.key, c, signed_distance(c, values))
        if q is Quantity.JOINTS:
            return ConstraintTrace(self.key, c, signed_distance(c, configs[:, self.columns]))
        if q is Quantity.VELOCITY:
            return ConstraintTrace(self.key, c, signed_distance(c, velocity_values(self.points[0], self.frame,
                                                                                   tracks, grid)))
        if q is Quantity.ORIENTATION:
            values = (axis_values(self.points[0], self.axis, self.frame, tracks, n)
                      if c.region.kind is RegionKind.CONE else rotation_values(self.points[0], self.frame, tracks, n))
            return ConstraintTrace(self.key, c, signed_distance(c, values))
        distance = np.max([signed_distance(c, point_values(p, self.frame, tracks, n)) for p in self.points], axis=0)
        return ConstraintTrace(self.key, c, distance)


class RobotConstraints:
    """Every domain constraint of ``tdcsp`` (arcs and conditions) resolved in ``scene``,
    evaluated along full robot configurations by :meth:`traces`; InputError for a
    constraint the robot and scene cannot place (a missing manipulator, frame, object)."""

    def __init__(self, tdcsp: TDCSP, robot, scene, origin=None) -> None:
        frames = SubjectFrames(tdcsp, robot, scene, origin)
        self.entries = [_Compiled(key, c, frames) for key, c in keyed_constraints(tdcsp)]
        #: the pinocchio frames whose placements the constraints read
        self.frames: set[int] = {a.key for e in self.entries for a in e.attachments if a.key is not None}

    @property
    def attachments(self) -> list[Attachment]:
        return [a for e in self.entries for a in e.attachments]

    def traces(self, grid: np.ndarray, configs: np.ndarray, tracks: dict[int, np.ndarray],
               forces: dict[str, np.ndarray] | None = None) -> list[ConstraintTrace]:
        """The traces along ``grid`` (s) at full configurations ``configs`` (one row per
        time), ``tracks`` the world placements of :attr:`frames` there, ``forces`` the
        recorded forces (len(grid), 3) N of a sensor (``F1``)."""
        return [e.trace(grid, configs, tracks, forces or {}) for e in self.entries]

