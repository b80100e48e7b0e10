"""One execution of a planned strategy in MuJoCo: track the plan, monitor its arcs, branch.

:func:`execute` builds the MuJoCo model of the task (objects moved as ``overrides`` say),
and runs the control loop at :data:`CONTROL_PERIOD`:

- the controller tracks the active path (the nominal plan, or a branch after a
  conditional arc fired): joint position targets interpolated from the path, clipped to
  the joint limits, never faster than the URDF's velocity limits;
- the path's schedule says when the next node is due; on arrival its node constraints
  are checked on what is sensed. When they hold the node is entered. When they do not
  and conditional arcs leave the current node, the motion goes on past the planned end
  (a guarded move, :mod:`~stratgraph_cli.execute.guarded`: the arm's tip slowly on along
  the arc's direction) until a condition fires; the strategy's target is waited for (the robot holds still)
  until its constraints hold; any other node is entered all the same, the violation
  recorded as an event (the plan goes on open loop; the judge sees it in the recording);
- at every step the :class:`~stratgraph_cli.execute.monitor.Monitor` evaluates every arc
  leaving the current node; when a conditional arc fires, its target node is entered at
  once and the branch planned ahead for it (``trajectory.branches``) becomes the active
  path, joined from the current configuration by a joint-space transition;
- while the current node's arcs hold an arm's tip in a cylinder about an object that no
  finger has met yet, the tip is kept on the cylinder's axis as sensed
  (:mod:`~stratgraph_cli.execute.centre`); a grasp's fingers close as
  :mod:`~stratgraph_cli.execute.grip` says, and the plan waits at the pick-up for the grip
  (never past the node's window less :data:`GRIP_RESERVE`);
- a node whose outgoing arcs' time windows (the TDCSP's intervals, s after its entry) run
  out before the next node is entered is a failure with that reason; entering the
  strategy's target node is success.

Times are simulated seconds from the start; the result holds what was sensed at every
:data:`RECORD_PERIOD` for the recording.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.execute.anchor import anchored, displacement
from stratgraph_cli.execute.centre import Centring
from stratgraph_cli.execute.grip import Grip
from stratgraph_cli.execute.guarded import GuardedMove
from stratgraph_cli.execute.mjcf import TIMESTEP, ObjectOverride, build_model
from stratgraph_cli.execute.monitor import Firing, Monitor
from stratgraph_cli.execute.paths import Path, ahead, branch_path, full_path, retimed, squeezes, with_dwells
from stratgraph_cli.execute.replan import replanned
from stratgraph_cli.execute.sensing import Senses
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX

CONTROL_PERIOD = 0.004  #: s (250 Hz): the controller's and the monitor's rate
RECORD_PERIOD = 0.02  #: s (50 Hz)
SETTLE = 0.2  #: s of holding the start before the plan starts (objects come to rest)
VELOCITY_MARGIN = 0.9  #: fraction of the URDF velocity limits the commanded targets move at, at most
GRIP_RESERVE = 0.45  #: s of a node's window left, at least, when the plan stops waiting for a grip
LIMIT_INSIDE = 5e-3  #: rad (or m): how far inside its limits a joint's target stays


@dataclass(frozen=True)
class Event:
    """Something the executor did at ``t`` (s): ``enter`` a node, ``fire`` a conditional arc,
    ``violated`` constraints on arrival, ``guarded`` move, ``failure``, ``success``."""

    t: float
    kind: str
    node: str
    detail: str = ""

    def to_dict(self) -> dict:
        return {"t": round(self.t, 6), "kind": self.kind, "node": self.node, "detail": self.detail}


@dataclass
class Samples:
    """What was sensed, every RECORD_PERIOD: times (s), joint positions, wrenches, object poses."""

    times: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    forces: dict[str, list[np.ndarray]] = field(default_factory=dict)
    torques: dict[str, list[np.ndarray]] = field(default_factory=dict)
    objects: dict[str, list[np.ndarray]] = field(default_factory=dict)
    reference: list[np.ndarray] = field(default_factory=list)  #: the controller's joint targets then
    supported: dict[str, list[bool]] = field(default_factory=dict)  #: object → touching anything but the robot

    def add(self, state, reference: np.ndarray | None = None) -> None:
        if reference is not None:
            self.reference.append(reference.copy())
        self.times.append(state.t)
        self.q.append(state.q)
        for name, f in state.forces.items():
            self.forces.setdefault(name, []).append(f)
            self.torques.setdefault(name, []).append(state.torques[name])
        for name, m in state.objects.items():
            self.objects.setdefault(name, []).append(m)
            self.supported.setdefault(name, []).append(state.supported.get(name, True))


@dataclass
class Execution:
    """The outcome of one execution: success or the failure's reason, what happened, timing."""

    success: bool
    reason: str
    events: list[Event]
    firings: list[Firing]
    sim_time: float  #: s simulated
    wall_time: float  #: s of the control loop (the model's build left out)
    cpu_time: float  #: s of the control loop
    samples: Samples
    overrides: dict[str, ObjectOverride] = field(default_factory=dict)

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall second."""
        return self.sim_time / self.wall_time if self.wall_time > 0 else float("inf")


def _windows(tdcsp) -> dict[str, float]:
    """Node → the longest time (s) it may be occupied: the largest upper bound of the
    intervals of the arcs leaving it (through its split exit)."""
    out: dict[str, float] = {}
    for arc in tdcsp.arcs:
        if arc.node is not None:
            continue
        node = arc.source[:-len(SPLIT_SUFFIX)] if arc.source.endswith(SPLIT_SUFFIX) else arc.source
        hi = max(h for _, h in arc.intervals)
        out[node] = max(out.get(node, 0.0), hi)
    return out


def execute(task, trajectory, overrides: dict[str, ObjectOverride] | None = None,
            wall_limit: float = 600.0, control_period: float = CONTROL_PERIOD, replan: bool = False) -> Execution:
    """Execute ``trajectory`` (planned for ``task``) in MuJoCo; see the module documentation.
    ``replan``: when a conditional arc fires, plan the rest from the sensed state
    (:mod:`~stratgraph_cli.execute.replan`) rather than take the plan ahead."""
    import mujoco

    robot, scene, tdcsp = task.robot, task.scene, task.tdcsp
    bindings = task.bindings
    sim = build_model(robot, scene, set(bindings.values()), overrides)
    model, data = sim.model, mujoco.MjData(sim.model)
    senses = Senses(sim)
    monitor = Monitor(tdcsp, robot, scene, bindings)
    windows = _windows(tdcsp)
    goal = tdcsp.target[:-len(SPLIT_SUFFIX)] if tdcsp.target.endswith(SPLIT_SUFFIX) else tdcsp.target
    watched = monitor.frames()
    order = tdcsp.variables
    planned = full_path(robot, scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    mujoco.mj_forward(model, data)
    perceived = displacement(scene, bindings, senses.read(data, ()).objects)  # the objects as perceived
    delta = None if perceived is None else perceived[1]
    if delta is not None:
        later = [t for t in trajectory.node_times.values() if t > trajectory.times[0] + 1e-9]
        picked = [p.time for p in trajectory.pick_ups if p.object == perceived[0]]
        planned = anchored(robot, trajectory.times, planned, delta, min(later) if later else None,
                           min(picked) if picked else None)
    plan_times, node_times, pick_ups = retimed(robot, trajectory.times, planned, trajectory.node_times,
                                                trajectory.pick_ups, windows, order)
    timed = with_dwells(plan_times + SETTLE, planned, {n: t + SETTLE for n, t in node_times.items()},
                        [p.time + SETTLE for p in pick_ups])
    nominal = Path(*timed, order, "nominal", squeezes(robot, plan_times, planned, pick_ups, SETTLE,
                                                                node_times))
    started, cpu_started = wallclock.perf_counter(), wallclock.process_time()  # the control loop's cost
    substeps = max(1, int(round(control_period / TIMESTEP)))
    limits = VELOCITY_MARGIN * np.where(np.isfinite(robot.velocity_limits) & (robot.velocity_limits > 0),
                                        robot.velocity_limits, 10.0)
    # targets a hair inside the joint limits: MuJoCo's limits are soft, a target on one is overrun
    inner_lower, inner_upper = robot.lower + LIMIT_INSIDE, robot.upper - LIMIT_INSIDE
    joints = model.actuator_trnid[sim.actuators, 0]
    lag = (-model.actuator_biasprm[sim.actuators, 2] + model.dof_damping[model.jnt_dofadr[joints]]) \
        / model.actuator_gainprm[sim.actuators, 0]  # (kv + joint damping) / kp, s
    events: list[Event] = []
    firings: list[Firing] = []
    samples = Samples()
    path = nominal
    node = tdcsp.start
    entered = SETTLE
    if perceived is not None:
        events.append(Event(0.0, "perceived", node, f"{perceived[0]} lies {1e3 * np.linalg.norm(delta[:3, 3]):.1f} mm "
                            "from its model: the plan is re-anchored to it"))
    events.append(Event(entered, "enter", node, "start"))
    guarded_from: float | None = None  # time the guarded move began
    guard: GuardedMove | None = None
    hold_at: float | None = None  # path time frozen while waiting for a node's constraints
    command = np.clip(nominal.configs[0], inner_lower, inner_upper)
    data.qpos[sim.qpos] = command  # the start, a joint on its limit a hair inside it
    data.ctrl[sim.actuators] = command
    mujoco.mj_forward(model, data)
    next_record = 0.0
    grips: list[Grip] = []
    centring = Centring(robot)
    gripping = None
    success, reason = False, ""
    horizon = SETTLE + float(nominal.times[-1]) + sum(windows.values()) + 1.0
    while True:
        t = float(data.time)
        recording = t >= next_record - 1e-9
        state = senses.read(data, None if recording else watched, fingers=recording)
        if recording:
            samples.add(state, command)
            next_record += RECORD_PERIOD
        if t >= SETTLE:
            verdict = monitor.step(node, state)
            if verdict.fired is None and verdict.violated and t > entered + 1e-9:
                # the motion has left a region of the arc it is on: the strategy failed
                what = "the guarded move left the arc's region before a condition held" if guarded_from is not None \
                    else "a constraint of the arc it is on does not hold"
                reason = f"node {node}: {what} ({verdict.violated[0]})"
                events.append(Event(t, "failure", node, reason))
                break
            if verdict.fired is not None:
                firing = verdict.fired
                firings.append(firing)
                if not recording:  # the sensed state that fired it, in the recording too
                    samples.add(senses.read(data), command)
                lower = ", ".join(f"{target} (priority {p})" for target, p in firing.also_held)
                events.append(Event(t, "fire", node, f"{firing.source} -> {firing.target} priority {firing.priority}"
                                    + (f"; also held: {lower}" if lower else "")))
                if replan:
                    fresh, what, _ = replanned(task, firing.target, state, t, windows, order)
                    events.append(Event(t, "replanned" if fresh is not None else "replan-failed", firing.target, what))
                    if fresh is not None:
                        path = fresh
                        node, entered, guarded_from, hold_at = firing.target, t, None, None
                        events.append(Event(t, "enter", node, f"by {firing.source} -> {firing.target} (condition)"))
                        continue
                branch = next((b for b in trajectory.branches if (b.source, b.target) == (firing.source, firing.target)),
                              None)
                if firing.target in ahead(nominal, node) and path is nominal:
                    # the plan goes on through the arc's target: resume it there (its planned
                    # configuration lies on the guarded move's way back)
                    path = nominal.resumed(firing.target, t, state.q, robot, order)
                    node, entered, guarded_from, hold_at = firing.target, t, None, None
                    events.append(Event(t, "enter", node, f"by {firing.source} -> {firing.target} (condition)"))
                    continue
                if branch is None:
                    reason = f"conditional arc {firing.source} -> {firing.target} fired but no branch was planned for it"
                    events.append(Event(t, "failure", node, reason))
                    break
                path = branch_path(robot, scene, trajectory, branch, firing, state.q, order, windows, delta)
                node, entered, guarded_from, hold_at = firing.target, t, None, None
                events.append(Event(t, "enter", node, f"by {firing.source} -> {firing.target} (condition)"))
            following = path.after(node)
            due = path.due(following) if following is not None else None
            if following is None and node == goal:
                success = True
                events.append(Event(t, "success", node, "the strategy's target node was entered"))
                break
            if due is not None and t >= due:
                sensed = following in monitor.condition_targets(node)  # entered by its condition only
                violated = monitor.node_violations(following, state)
                if not violated and not sensed:
                    node, entered, guarded_from, hold_at = following, t, None, None
                    events.append(Event(t, "enter", node, path.label))
                    continue
                if guarded_from is None and hold_at is None:
                    if monitor.conditions_from(node):
                        guarded_from = t
                        why = "entered by a sensed condition" if sensed else f"not reached ({violated[0]})"
                        events.append(Event(t, "guarded", node, f"{following} {why}: moving on until a condition "
                                            "of the node's conditional arcs holds"))
                    elif following == goal:
                        hold_at = t
                        events.append(Event(t, "violated", node, f"waiting for {following}: {violated[0]}"))
                    else:  # open loop: the plan goes on; the judge sees the violation in the recording
                        events.append(Event(t, "violated", following, "entered with " + "; ".join(violated)))
                        node, entered = following, t
                        events.append(Event(t, "enter", node, path.label))
                        continue
            window = windows.get(node)
            if window is not None and t - entered > window + 1e-6:
                pending = f"; {following} not reached" if following is not None else ""
                reason = (f"node {node}: time window exceeded: entered at {entered - SETTLE:.3f} s, not left within "
                          f"{window:g} s{pending}")
                events.append(Event(t, "failure", node, reason))
                break
        if t > horizon or wallclock.perf_counter() - started > wall_limit:
            reason = f"node {node}: the execution ran past {horizon - SETTLE:.1f} s simulated or the wall-time limit"
            events.append(Event(t, "failure", node, reason))
            break
        if gripping is not path:  # a new path (resumed, a branch): its grasps' grips
            grips, gripping = [Grip(sim, squeeze) for squeeze in path.squeezes], path
        if guarded_from is not None:
            if guard is None:
                guard = GuardedMove(robot, path, path.due(node) or entered, path.due(path.after(node)) or t,
                                    monitor.guide(node, state))
            target = guard.advance(control_period)
        else:
            guard = None
            deadline = None if windows.get(node) is None else entered + windows[node] - GRIP_RESERVE
            for grip in grips:
                if grip.waiting(t, deadline):  # the plan held at its pick-up until the grip has formed
                    path = gripping = path.delayed(t, control_period)
                    grip.delay += control_period
                elif not grip.formed and t >= grip.squeeze.at + grip.delay:
                    grip.gave_up = True
            target = path.smoothed(hold_at if hold_at is not None else t)
            for grip in grips:
                target = grip.apply(t, target, state.q, data, control_period)
                news = grip.news(t)
                if news:
                    events.append(Event(t, "grip", node, news))
        about = monitor.held_about(node, state) if t >= SETTLE else None
        if about is not None and not any(g.met for g in grips if g.squeeze.object == about[1]):
            centring.update(target, about[0], about[2], control_period)  # the tip on the region's axis
        for grip in grips:  # the held object carried on its planned path, as sensed at every step
            news = centring.follow(grip, t, state.q, state.objects, control_period)
            if news:
                events.append(Event(t, "carry", node, news))
        target = centring.apply(target)
        step = np.clip(target - command, -limits * control_period, limits * control_period)
        command = np.clip(command + step, inner_lower, inner_upper)
        # position targets with the damping's lag taken out: kp (q_ref - q) + kv (qd_ref - qd) - d qd_ref
        data.ctrl[sim.actuators] = command + lag * (step / control_period)
        mujoco.mj_step(model, data, substeps)
    samples.add(senses.read(data), command)
    return Execution(success, reason, events, firings, float(data.time), wallclock.perf_counter() - started,
                     wallclock.process_time() - cpu_started, samples, dict(overrides or {}))
