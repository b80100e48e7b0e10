"""The monitor: at every control step, every outgoing arc of the current node, on what is sensed.

A :class:`Monitor` is built once per task from its TDCSP. :meth:`Monitor.step` takes the
current strategy node and a :class:`~stratgraph_cli.execute.sensing.SensedState` and
evaluates every arc that leaves the node: the conditions of its conditional arcs (regions
on sensed poses, force regions on sensed wrenches, joint regions on joint positions) and
the constraints of its unconditional arcs and of the node itself. A conditional arc fires
at the first step at which its whole condition holds; when several hold at that step,
the highest priority wins (ties: the arc declared first). Priorities decide only among
conditions that hold at the same step: a lower-priority condition that holds one step
before a higher one has already fired.

Constraint values: a position is the subject frame's origin in the region frame (m), an
orientation the subject's axis (a Cone) or rotation vector (a Cube) in the region frame, a
force the sensor's force (N) in the region frame's axes, joints the manipulator's joint
positions, a velocity the subject frame's velocity (m/s, region axes) between two steps.
``G1.fingertips.r`` holds when every fingertip of G1 is in the region.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.execute.sensing import SensedState
from stratgraph_cli.lang.emit import constraint_text
from stratgraph_cli.model.constraints import FINGERTIPS, DomainConstraint, Quantity, RegionKind, is_manipulator
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP, Condition
from stratgraph_cli.regions import CONTAINS_TOL, axis_direction, orientation_to_rotvec_one, region_from_spec


@dataclass(frozen=True)
class Firing:
    """A conditional arc that fired at time ``t`` (s): ``source -> target`` with its priority;
    ``also_held`` are the lower-priority arcs whose conditions held at the same step."""

    t: float
    source: str
    target: str
    priority: int
    also_held: tuple[tuple[str, int], ...] = ()


@dataclass
class Verdict:
    """What one step of the monitor found: the arc that fires (or None), and the
    constraints of the current node's unconditional arcs that do not hold now."""

    fired: Firing | None = None
    violated: list[str] = field(default_factory=list)


class _Check:
    """One domain constraint, resolved against the robot and the scene."""

    def __init__(self, constraint: DomainConstraint, robot, scene, bindings: dict[str, str]) -> None:
        self.constraint = constraint
        self.text = constraint_text(constraint)  # as the strategy writes it (mm, deg)
        self.robot, self.scene, self.bindings = robot, scene, bindings
        self.region = region_from_spec(constraint.region, constraint.obj.quantity,
                                       len(constraint.obj.indices) if constraint.obj.quantity is Quantity.JOINTS
                                       and constraint.obj.indices is not None else None)
        self.previous: tuple[float, np.ndarray] | None = None
        subject = constraint.obj.subject
        if constraint.obj.quantity is Quantity.FORCE and robot.sensors.get(subject, None) is None:
            have = ", ".join(robot.sensors) or "none"
            raise InputError(f"{self.text}: robot {robot.name} has no wrench sensor {subject} (has {have}): "
                             "the condition cannot be sensed")

    # -- frames --------------------------------------------------------------
    def _frames(self, subject: str, frame: str | None, state: SensedState) -> list[np.ndarray]:
        """World poses (4×4) of the subject's frame (one per fingertip for ``fingertips``)."""
        if is_manipulator(subject):
            if subject in self.robot.sensors and frame is None:
                return [state.frames[self.robot.sensors[subject].frame]]
            m = self.robot.manipulator(subject)
            if frame == FINGERTIPS:
                return [state.frames[tip] for tip in m.fingertips]
            return [state.frames[frame if frame is not None else m.tip]]
        name = self.bindings.get(subject, subject)
        if name not in state.objects:
            raise InputError(f"{self.text}: no object {name!r} in the scene")
        offset = self.scene.object(name).type.frame(frame).matrix()
        return [state.objects[name] @ offset]

    def _region_frame(self, state: SensedState) -> np.ndarray:
        ref = self.constraint.region.frame
        offset = ref.offset.matrix()
        return offset if ref.is_world else self._frames(ref.subject, ref.frame, state)[0] @ offset

    def _axis(self, subject: str) -> np.ndarray:
        if is_manipulator(subject):
            return np.array([0.0, 0.0, 1.0])
        return np.asarray(self.scene.object(self.bindings.get(subject, subject)).type.axis, dtype=float)

    # -- values --------------------------------------------------------------
    def values(self, state: SensedState) -> list[np.ndarray]:
        """The constrained values now (one per fingertip for ``fingertips``)."""
        obj = self.constraint.obj
        frame = self._region_frame(state)
        rotation = frame[:3, :3]
        if obj.quantity is Quantity.FORCE:
            if obj.subject not in state.forces:
                raise InputError(f"{self.text}: the robot has no wrench sensor {obj.subject}")
            return [rotation.T @ state.forces[obj.subject]]
        if obj.quantity is Quantity.JOINTS:
            m = self.robot.manipulator(obj.subject)
            q = state.q[m.q_indices]
            return [q if obj.indices is None else q[list(obj.indices)]]
        poses = self._frames(obj.subject, obj.frame, state)
        if obj.quantity is Quantity.POSITION:
            return [rotation.T @ (p[:3, 3] - frame[:3, 3]) for p in poses]
        if obj.quantity is Quantity.ORIENTATION:
            local = [rotation.T @ p[:3, :3] for p in poses]
            if self.constraint.region.kind is RegionKind.CUBE:
                return [np.asarray(orientation_to_rotvec_one(r)) for r in local]
            return [axis_direction(r, self._axis(obj.subject)) for r in local]
        positions = np.array([rotation.T @ p[:3, 3] for p in poses])  # velocity
        previous, self.previous = self.previous, (state.t, positions)
        if previous is None or state.t <= previous[0]:
            return [np.zeros(3) for _ in poses]
        return list((positions - previous[1]) / (state.t - previous[0]))

    def holds(self, state: SensedState) -> bool:
        return all(bool(self.region.contains_one(tuple(v), CONTAINS_TOL)) for v in self.values(state))


@dataclass
class _Conditional:
    condition: Condition
    checks: list[_Check]
    order: int


def _watched(c: DomainConstraint) -> bool:
    """Whether the monitor evaluates ``c``: not a Clearance (it has no obstacle distances)
    nor a region placed at a subject's start pose (it keeps no start pose); the judge
    checks both on the recording."""
    return c.region.kind is not RegionKind.CLEARANCE and not c.region.frame.start


class Monitor:
    """Watches the arcs leaving the current node of ``tdcsp`` (see the module documentation)."""

    def __init__(self, tdcsp: TDCSP, robot, scene, bindings: dict[str, str]) -> None:
        self.tdcsp = tdcsp
        self.robot = robot
        self._conditional: dict[str, list[_Conditional]] = {}
        for order, c in enumerate(tdcsp.conditions):
            checks = [_Check(d, robot, scene, bindings) for d in c.condition if _watched(d)]
            self._conditional.setdefault(c.source, []).append(_Conditional(c, checks, order))
        self._arcs: dict[str, list[_Check]] = {}
        self._nodes: dict[str, list[_Check]] = {}
        for arc in tdcsp.arcs:
            if arc.node is not None:  # a node's constraints: they hold at its instant, not along an arc
                self._nodes[arc.node] = [_Check(d, robot, scene, bindings) for d in arc.constraints if _watched(d)]
                continue
            node = arc.source[:-len(SPLIT_SUFFIX)] if arc.source.endswith(SPLIT_SUFFIX) else arc.source
            self._arcs.setdefault(node, []).extend(_Check(d, robot, scene, bindings) for d in arc.constraints
                                                   if _watched(d))

    def frames(self) -> tuple[str, ...]:
        """The robot frames the monitor reads: tips, fingertips, sensor frames, named frames."""
        names: set[str] = set()
        for m in self.robot.manipulators.values():
            names.update(([m.tip] if m.tip else []) + list(m.fingertips))
        names.update(s.frame for s in self.robot.sensors.values())
        for arc in self.tdcsp.arcs:
            for c in arc.constraints:
                for subject, frame in ((c.obj.subject, c.obj.frame), (c.region.frame.subject, c.region.frame.frame)):
                    if subject is not None and is_manipulator(subject) and frame not in (None, FINGERTIPS):
                        names.add(frame)
        return tuple(sorted(names))

    def conditions_from(self, node: str) -> list[Condition]:
        """The conditional arcs leaving ``node``, highest priority first."""
        return [w.condition for w in self._ranked(node)]

    def condition_targets(self, node: str) -> set[str]:
        """The nodes that conditional arcs leaving ``node`` enter: the executor enters them when
        a condition holds, never by reaching their constraints along the plan (the plan's
        unconditional arc to such a node is the planner's model of the sensed event)."""
        return {w.condition.target for w in self._conditional.get(node, [])}

    def guide(self, node: str, state: SensedState) -> np.ndarray | None:
        """The world direction of the axis of a cylinder in which an arc leaving ``node`` holds
        an arm's tip (the way a guarded move from ``node`` keeps inside it), or None."""
        for check in self._arcs.get(node, []):
            c = check.constraint
            subject = c.obj.subject
            if (c.obj.quantity is Quantity.POSITION and c.obj.frame is None and c.region.kind is RegionKind.CYLINDER
                    and is_manipulator(subject) and subject in self.robot.manipulators
                    and self.robot.manipulators[subject].is_arm):
                return check._region_frame(state)[:3, 2]
        return None

    def held_about(self, node: str, state: SensedState) -> tuple[str, str, np.ndarray] | None:
        """The first cylinder in which an arc leaving ``node`` holds an arm's tip about an
        object: (the arm, the object, the cylinder's frame in the world now), or None."""
        for check in self._arcs.get(node, []):
            c = check.constraint
            subject, where = c.obj.subject, c.region.frame.subject
            if (c.obj.quantity is Quantity.POSITION and c.obj.frame is None and c.region.kind is RegionKind.CYLINDER
                    and is_manipulator(subject) and subject in self.robot.manipulators
                    and self.robot.manipulators[subject].is_arm and where is not None and not is_manipulator(where)):
                return subject, check.bindings.get(where, where), check._region_frame(state)
        return None

    def _ranked(self, node: str) -> list[_Conditional]:
        return sorted(self._conditional.get(node, []), key=lambda w: (-w.condition.priority, w.order))

    def node_violations(self, node: str, state: SensedState) -> list[str]:
        """The node constraints of ``node`` that do not hold on ``state``."""
        return [c.text for c in self._nodes.get(node, []) if not c.holds(state)]

    def step(self, node: str, state: SensedState, check_arcs: bool = True) -> Verdict:
        """Evaluate every arc leaving ``node`` on ``state``; see :class:`Verdict`."""
        verdict = Verdict()
        holding = [w for w in self._ranked(node) if all(c.holds(state) for c in w.checks)]
        if holding:
            best = holding[0].condition
            verdict.fired = Firing(state.t, best.source, best.target, best.priority,
                                   tuple((w.condition.target, w.condition.priority) for w in holding[1:]))
        if check_arcs:
            verdict.violated = [c.text for c in self._arcs.get(node, []) if not c.holds(state)]
        return verdict
