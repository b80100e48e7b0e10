"""The planning space: which joints move, their limits, and where every subject sits.

:class:`PlanningSpace` joins a TDCSP, a Robot and a Scene once before planning. The
*active* joints are those of the manipulators the strategy's constraints involve: an
arm named by a constraint (``H1.r``), the arm holding a constrained object or a region's
frame object (the bottle in H1, the cup in H2), a hand whose joints are constrained
(``G1.theta``), a hand whose fingertips are (``G1.fingertips.r``) with the arm carrying
it; with none of these, every arm. Other joints keep their start values.
It implements the :class:`~stratgraph_cli.planning.evaluation.SubjectFrames` protocol
for compiling constraints, and checks collisions of active-joint vectors.
"""

from __future__ import annotations

import math

import numpy as np
import coal
import pinocchio as pin

from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.world.scene import Scene
from stratgraph_cli.model.constraints import FINGERTIPS, DomainConstraint, Quantity, RegionKind, is_manipulator
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.planning.clearance import ClearanceEvaluator
from stratgraph_cli.planning.evaluation import ConstraintEvaluator, ConstraintSet, compile_constraint
from stratgraph_cli.planning.kinematics import Attachment, Kinematics
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.model import Robot
from stratgraph_cli.world.phases import held_scene
from stratgraph_cli.world.shapes import coal_shape, se3

#: Velocity limit (rad/s or m/s) assumed for joints whose URDF gives none.
DEFAULT_VELOCITY = 1.0
#: A picked-up object is held this far (m) above where it lay, clear of its support.
PICK_UP_CLEARANCE = 0.002
#: Largest distance (m) between the geometry a manipulator's own joints move and a lying
#: object it picks up (the verifier allows 10 mm; the planner keeps 1 mm inside that).
PICK_UP_REACH = 0.009


def constraints_of(tdcsp: TDCSP) -> list[DomainConstraint]:
    """Every domain constraint of a TDCSP's arcs, in arc order."""
    return [c for arc in tdcsp.arcs for c in arc.constraints]


class PlanningSpace:
    """Robot + scene seen by the planner for one strategy (see the module documentation)."""

    def __init__(self, tdcsp: TDCSP, robot: Robot, scene: Scene, extra: list[DomainConstraint] = ()) -> None:
        self.robot = robot
        self.scene = scene
        self.initial_scene = scene
        self.bindings = scene.bind_for(tdcsp.parameters) if tdcsp.parameters else {}
        constraints = constraints_of(tdcsp) + list(extra)
        names = self._manipulators_of(constraints)
        joints_q = np.concatenate([robot.manipulators[m].q_indices for m in names]) if names else np.zeros(0, int)
        joints_v = np.concatenate([robot.manipulators[m].v_indices for m in names]) if names else np.zeros(0, int)
        order = np.unique(joints_q, return_index=True)[1]
        self.manipulators = names
        self.active_q = joints_q[np.sort(order)]
        self.active_v = joints_v[np.sort(order)]
        self.joint_names = tuple(robot.joint_names[i] for i in self.active_q)
        self.lower = robot.lower[self.active_q].copy()
        self.upper = robot.upper[self.active_q].copy()
        velocity = robot.velocity_limits[self.active_v].copy()
        velocity[~np.isfinite(velocity) | (velocity <= 0)] = DEFAULT_VELOCITY
        self.velocity = velocity
        #: s/rad per joint: motion_time's and the search's weights
        self.inverse_velocity = 1.0 / velocity
        self.start_full = np.array(scene.start, dtype=float)
        self.start = self.start_full[self.active_q].copy()
        self.kin = Kinematics(robot.model, self.active_q, self.active_v, self.start_full)
        self.world = scene.collision_world()
        self._column = {int(q): c for c, q in enumerate(self.active_q)}

    # ---- which manipulators move ----------------------------------------------------
    def _holder(self, subject: str) -> str | None:
        if is_manipulator(subject):
            return subject
        obj = self.scene.object(self.bindings.get(subject, subject))
        return obj.held_by

    def _manipulators_of(self, constraints: list[DomainConstraint]) -> tuple[str, ...]:
        found: list[str] = []
        for c in constraints:
            subjects = [c.obj.subject]
            if c.region.frame.subject is not None:
                subjects.append(c.region.frame.subject)
            for subject in subjects:
                if is_manipulator(subject) and subject not in self.robot.manipulators:
                    have = ", ".join(self.robot.manipulators) or "none"
                    raise PlanningFailed(f"robot {self.robot.name} has no manipulator {subject} (has {have}), "
                                         f"needed by `{c}`", reason=f"missing manipulator {subject}")
                holder = self._holder(subject)
                if holder is not None and holder.startswith("F"):
                    continue
                if holder is not None and holder not in found:
                    fingertips = subject == c.obj.subject and c.obj.frame == FINGERTIPS
                    if c.obj.quantity is Quantity.BODY and holder.startswith("G"):  # a hand's body: its arm moves it
                        found += [arm for arm in self._arms_carrying(holder) if arm not in found]
                        continue
                    if holder.startswith("G") and c.obj.quantity is not Quantity.JOINTS and not fingertips:
                        continue
                    found.append(holder)
                    if fingertips:  # the fingertips move with the hand's joints and its arm's
                        found += [arm for arm in self._arms_carrying(holder) if arm not in found]
        if not found:
            found = [m for m in self.robot.manipulators if m.startswith("H")]
        return tuple(sorted(found))

    def _arms_carrying(self, hand: str) -> list[str]:
        """The arms whose joints move ``hand`` (support its first joint)."""
        model = self.robot.model
        supports = {model.names[j] for j in model.supports[model.getJointId(self.robot.manipulators[hand].joints[0])]}
        return [name for name, m in self.robot.manipulators.items() if m.is_arm and supports & set(m.joints)]

    # ---- SubjectFrames ----------------------------------------------------------------
    def attachment(self, subject: str, frame: str | None, where: str, scene: Scene | None = None) -> Attachment:
        """The rigid frame of a manipulator (its tip) or a scene object (or its named frame),
        the object as it is in ``scene`` (default: the scene planned in now)."""
        if is_manipulator(subject):
            m = self.robot.manipulators[subject]
            if frame is not None:
                return Attachment(self.robot.frame_id(frame), pin.SE3.Identity())
            if m.tip_id < 0:
                raise PlanningFailed(f"{where}: manipulator {subject} has no tip frame", reason=f"{subject} has no tip")
            return Attachment(m.tip_id, pin.SE3.Identity())
        obj = (scene or self.scene).object(self.bindings.get(subject, subject))
        try:
            offset = se3(obj.type.frame(frame))
        except KeyError as exc:
            raise PlanningFailed(f"{where}: {exc.args[0]}", reason=str(exc.args[0])) from None
        if obj.held_by is not None:
            tip = self.robot.manipulators[obj.held_by].tip_id
            return Attachment(tip, se3(obj.grasp) * offset)
        return Attachment(None, se3(obj.pose) * offset)

    def start_placement(self, subject: str, frame: str | None, where: str) -> pin.SE3:
        """Where ``subject``'s frame was at the scene's start configuration (the scene the
        space was made with: an object picked up later lay then)."""
        att = self.attachment(subject, frame, where, self.initial_scene)
        if att.frame is None:
            return att.local
        data = self.robot.model.createData()
        pin.framesForwardKinematics(self.robot.model, data, self.start_full)
        return data.oMf[att.frame] * att.local

    def axis(self, subject: str) -> tuple[float, float, float]:
        if is_manipulator(subject):
            return (0.0, 0.0, 1.0)
        return tuple(self.scene.object(self.bindings.get(subject, subject)).type.axis)

    def joint_columns(self, manipulator: str, indices: tuple[int, ...] | None, where: str) -> np.ndarray:
        m = self.robot.manipulators[manipulator]
        if indices is not None and any(not 0 <= i < len(m.q_indices) for i in indices):
            raise PlanningFailed(f"{where}: {manipulator} of robot {self.robot.name} has {len(m.q_indices)} joint(s), "
                                 f"the constraint needs joint {max(indices)}",
                                 reason=f"{manipulator} has {len(m.q_indices)} joint(s), not {max(indices) + 1}")
        q_idx = m.q_indices if indices is None else m.q_indices[list(indices)]
        missing = [int(i) for i in q_idx if int(i) not in self._column]
        if missing:
            raise PlanningFailed(f"{where}: joints of {manipulator} are not planned", reason=where)
        return np.array([self._column[int(i)] for i in q_idx], dtype=int)

    def fingertips(self, hand: str, where: str) -> tuple[Attachment, ...]:
        """The fingertip frames robot.yaml lists for ``hand``; PlanningFailed if it lists none."""
        m = self.robot.manipulators[hand]
        if not m.fingertips:
            raise PlanningFailed(f"{where}: {hand} of robot {self.robot.name} lists no fingertips (robot.yaml "
                                 f"manipulators.{hand}.fingertips)", reason=f"{hand} has no fingertips")
        return tuple(Attachment(self.robot.frame_id(tip), pin.SE3.Identity()) for tip in m.fingertips)

    # ---- clearance: bodies and obstacles (planning.clearance) --------------------------
    def body(self, subject: str, where: str) -> list[tuple[Attachment, object]]:
        """(attachment, coal shape) of every shape of ``subject``'s body in the current
        scene: an object's knowledge-base geometry (held: on its holder's tip), or the robot
        geometry carried by the joint a manipulator's tip frame hangs on and below it."""
        model = self.robot.model
        if is_manipulator(subject):
            tip = self.robot.manipulators[subject].tip_id
            if tip < 0:
                raise PlanningFailed(f"{where}: manipulator {subject} has no tip frame", reason=f"{subject} has no tip")
            carried = set(model.subtrees[model.frames[tip].parentJoint])
            out = []
            for obj in self.robot.geometry.geometryObjects:
                if int(obj.parentJoint) in carried:
                    frame = model.frames[obj.parentFrame]
                    out.append((Attachment(int(obj.parentFrame), frame.placement.inverse() * obj.placement), obj.geometry))
            return out
        obj = self.scene.object(self.bindings.get(subject, subject))
        if obj.held_by is not None:
            base = Attachment(self.robot.manipulators[obj.held_by].tip_id, se3(obj.grasp))
        else:
            base = Attachment(None, se3(obj.pose))
        return [(Attachment(base.frame, base.local * se3(p.pose)), coal_shape(p.shape, p.size)) for p in obj.type.geometry]

    def obstacles(self, subject: str) -> list[tuple[object, pin.SE3]]:
        """(coal shape, world placement) of every obstacle of a Clearance of ``subject`` in
        the current scene: the scene's obstacles and its objects that are not held (not
        ``subject`` itself); never the robot's links or held objects."""
        own = None if is_manipulator(subject) else self.bindings.get(subject, subject)
        groups = [[(coal_shape(o.primitive.shape, o.primitive.size), se3(o.primitive.pose))] for o in self.scene.obstacles]
        for name, obj in self.scene.objects.items():
            if obj.held_by is None and name != own:
                groups.append(_lying_shapes(obj))
        lying = own is not None and self.scene.object(own).held_by is None
        if lying:  # what a lying subject rests on is its support, not an obstacle to keep clear of
            body = [(shape, att.local) for att, shape in self.body(subject, subject)]
            groups = [g for g in groups if not _touches(body, g)]
        return [shape for group in groups for shape in group]

    # ---- picking objects up ------------------------------------------------------------
    def reach(self, subject: str, holder: str, q: np.ndarray) -> float:
        """Least distance (m) at active joints ``q`` between the lying object ``subject``
        and the geometry that manipulator ``holder``'s own joints move (a hand's fingers,
        and what mimic joints move with them; the links that carry the hand do not count)."""
        moved = self.scene.manipulator_joints(holder)
        parts = _lying_shapes(self.scene.object(self.bindings.get(subject, subject)))
        self.kin.update(q)
        return min((_distance(geometry.geometry, self.kin.data.oMi[geometry.parentJoint] * geometry.placement,
                              shape, pose)
                    for geometry in self.robot.geometry.geometryObjects if geometry.parentJoint in moved
                    for shape, pose in parts), default=math.inf)

    def use_scene(self, scene: Scene) -> None:
        """Plan from now on in ``scene`` (the same robot and objects, some now held)."""
        self.scene = scene
        self.world = scene.collision_world()

    def holder_for_pick_up(self, subject: str) -> str | None:
        """The manipulator that picks up a lying object: the first of its ``allow_contact``
        with a tip frame whose arm is planned, or None."""
        obj = self.scene.object(self.bindings.get(subject, subject))
        if obj.held_by is not None:
            return None
        model = self.robot.model
        active = set(int(i) for i in self.active_q)
        for name in obj.allow_contact:
            m = self.robot.manipulators[name]
            if m.tip_id < 0:
                continue
            carried_by = {int(model.joints[j].idx_q) for j in model.supports[model.frames[m.tip_id].parentJoint]
                          if model.joints[j].nq > 0}
            if carried_by & active:
                return name
        return None

    def pick_up(self, subject: str, holder: str, q: np.ndarray) -> tuple[Scene, Pose]:
        """A copy of the scene with ``subject`` held by ``holder`` at its current relative
        pose (active joints ``q``) raised by :data:`PICK_UP_CLEARANCE`, and that grasp pose
        (object in the holder's tip frame)."""
        name = self.bindings.get(subject, subject)
        obj = self.scene.object(name)
        full = self.kin.full(q)
        tip = self.robot.frame_pose(self.robot.manipulators[holder].tip_id, full)
        lifted = obj.pose.matrix()
        lifted[2, 3] += PICK_UP_CLEARANCE  # off the surface it rests on, which it touched
        grasp = Pose.from_matrix(np.linalg.solve(tip, lifted))
        return held_scene(self.scene, name, holder, grasp), grasp

    # ---- compiled constraints, collisions, metric -------------------------------------
    def compile(self, constraint: DomainConstraint) -> ConstraintEvaluator:
        try:
            if constraint.region.kind is RegionKind.CLEARANCE:
                return ClearanceEvaluator(constraint, self)
            return compile_constraint(constraint, self)
        except ValueError as exc:
            raise PlanningFailed(f"{constraint}: {exc}", reason=str(constraint)) from None

    def compile_arcs(self, tdcsp: TDCSP) -> dict[int, ConstraintSet]:
        """Compiled constraint sets of every arc with plannable domain constraints."""
        out: dict[int, ConstraintSet] = {}
        for arc in tdcsp.arcs:
            evaluators = tuple(e for e in (self.compile(c) for c in arc.constraints) if e.plannable)
            if evaluators:
                out[arc.index] = ConstraintSet(arc.index, evaluators)
        return out

    def in_collision(self, q: np.ndarray) -> bool:
        """True if the active joint vector ``q`` collides (robot, scene, held objects)."""
        return self.world.in_collision(self.kin.full(q))

    def motion_time(self, a: np.ndarray, b: np.ndarray) -> float:
        """Shortest time (s) to move from ``a`` to ``b`` within the joint velocity limits."""
        return max(map(abs, ((b - a) * self.inverse_velocity).tolist()), default=0.0)

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.lower, self.upper)


#: A lying subject of a Clearance rests on what is this close (m) to its body: its support.
SUPPORT_GAP = 0.002


def _lying_shapes(obj) -> list[tuple[object, pin.SE3]]:
    """(coal shape, world placement) of each part of a scene object lying at its pose."""
    return [(coal_shape(p.shape, p.size), se3(obj.pose) * se3(p.pose)) for p in obj.type.geometry]


def _distance(shape, pose: pin.SE3, other, other_pose: pin.SE3) -> float:
    """coal's distance (m) between two shapes at world placements (≤ 0: touching)."""
    return float(coal.distance(shape, coal.Transform3s(pose.rotation, pose.translation), other,
                               coal.Transform3s(other_pose.rotation, other_pose.translation),
                               coal.DistanceRequest(), coal.DistanceResult()))


def _touches(a: list, b: list) -> bool:
    """Whether two groups of (coal shape, world placement) come within :data:`SUPPORT_GAP`."""
    return any(_distance(shape, pose, other, other_pose) <= SUPPORT_GAP for shape, pose in a for other, other_pose in b)
