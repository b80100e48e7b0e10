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

from stratgraph_cli.execute.guarded import GuardedMove
from stratgraph_cli.execute.mjcf import TIMESTEP, ObjectOverride, build_model
from stratgraph_cli.execute.monitor import Firing, Monitor
from stratgraph_cli.execute.sensing import Senses
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.world.phases import full_configurations

CONTROL_PERIOD = 0.004  #: s (250 Hz): the controller's and the monitor's rate
RECORD_PERIOD = 0.02  #: s (50 Hz)
TRANSITION_SPEED = 0.5  #: fraction of each joint's velocity limit used to join a branch
MIN_TRANSITION = 0.05  #: s
SETTLE = 0.2  #: s of holding the start before the plan starts (objects come to rest)
VELOCITY_MARGIN = 0.9  #: fraction of the URDF velocity limits the commanded targets move at, at most
SQUEEZE = 0.4  #: rad (or m): how far past the planned closure a grasping hand's joints are commanded
SQUEEZE_RAMP = 0.2  #: s: the squeeze builds up over this before the pick-up
GRIP_DWELL = 0.3  #: s the hand holds still at a pick-up while its grip force builds up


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

    def add(self, state) -> None:
        self.times.append(state.t)
        self.q.append(state.q)
        for name, f in state.forces.items():
            self.forces.setdefault(name, []).append(f)
            self.torques.setdefault(name, []).append(state.torques[name])
        for name, m in state.objects.items():
            self.objects.setdefault(name, []).append(m)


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


class _Path:
    """A path to track: absolute times (s), full configurations, node schedule."""

    def __init__(self, times, configs, node_times: dict[str, float], order: tuple[str, ...], label: str,
                 squeezes: list[tuple[float, np.ndarray]] = ()) -> None:
        self.times = np.asarray(times, dtype=float)
        self.configs = np.asarray(configs, dtype=float)
        rank = {v: k for k, v in enumerate(order)}
        self.schedule = sorted(node_times.items(), key=lambda item: (item[1], rank.get(item[0], 0)))
        self.label = label
        self.squeezes = list(squeezes)

    def reference(self, t: float) -> np.ndarray:
        """The planned configuration at ``t``, grasping hands squeezed past their closure."""
        out = self._planned(t)
        for since, offset in self.squeezes:
            if t > since:
                out = out + offset * min(1.0, (t - since) / SQUEEZE_RAMP)
        return out

    def _planned(self, t: float) -> np.ndarray:
        if t <= self.times[0]:
            return self.configs[0]
        if t >= self.times[-1]:
            return self.configs[-1]
        k = int(np.searchsorted(self.times, t)) - 1
        w = (t - self.times[k]) / max(self.times[k + 1] - self.times[k], 1e-12)
        return (1 - w) * self.configs[k] + w * self.configs[k + 1]

    def velocity_before(self, t: float, span: float = 0.1) -> np.ndarray:
        """Mean joint velocity (rad/s) of the path over ``span`` s before ``t``."""
        a = max(t - span, float(self.times[0]))
        return (self.reference(t) - self.reference(a)) / max(t - a, 1e-9)

    def due(self, node: str) -> float | None:
        for name, t in self.schedule:
            if name == node:
                return t
        return None

    def after(self, node: str) -> str | None:
        names = [n for n, _ in self.schedule]
        return names[names.index(node) + 1] if node in names and names.index(node) + 1 < len(names) else None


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


def squeezes(robot, times: np.ndarray, configs: np.ndarray, pick_ups, shift: float) -> list[tuple[float, np.ndarray]]:
    """For every pick-up (at its time + ``shift``, s): the hand's joints that closed in the
    :data:`SQUEEZE_RAMP`·5 s before it, commanded :data:`SQUEEZE` further in the closing
    direction, so that the fingers press on the object (a hand's grasp force) instead of
    stopping where the plan's geometric grasp put them."""
    out = []
    for pick in pick_ups:
        hand = robot.manipulators.get(pick.by)
        if hand is None:
            continue
        at = np.array([np.interp(pick.time, times, configs[:, k]) for k in range(configs.shape[1])])
        before = np.array([np.interp(pick.time - 5 * SQUEEZE_RAMP, times, configs[:, k]) for k in range(configs.shape[1])])
        offset = np.zeros(configs.shape[1])
        closing = at[hand.q_indices] - before[hand.q_indices]
        offset[hand.q_indices] = np.where(np.abs(closing) > 0.05, np.sign(closing) * SQUEEZE, 0.0)
        out.append((pick.time + shift - SQUEEZE_RAMP, offset))
    return out


def with_dwells(times: np.ndarray, configs: np.ndarray, node_times: dict[str, float], at: list[float]):
    """The path held still for :data:`GRIP_DWELL` at each time of ``at`` (s): later samples and
    node times move later by the dwells before them."""
    times, configs, node_times = np.asarray(times, dtype=float), np.asarray(configs, dtype=float), dict(node_times)
    for t in sorted(at, reverse=True):
        k = int(np.searchsorted(times, t))
        if k >= len(times):
            continue
        q = np.array([np.interp(t, times, configs[:, j]) for j in range(configs.shape[1])])
        times = np.concatenate([times[:k], [t, t + GRIP_DWELL], times[k:] + GRIP_DWELL])
        configs = np.vstack([configs[:k], q, q, configs[k:]])
        node_times = {n: (v + GRIP_DWELL if v > t + 1e-9 else v) for n, v in node_times.items()}
    return times, configs, node_times


def _full_path(robot, scene, joint_names, times, positions) -> np.ndarray:
    times = np.asarray(times, dtype=float)
    return full_configurations(robot, scene.start, joint_names, times, np.asarray(positions, dtype=float), times,
                               "trajectory")


def _branch_path(robot, scene, trajectory, branch, firing: Firing, q_now: np.ndarray, order) -> _Path:
    """The branch from its target node on, joined from ``q_now`` at the firing time."""
    path = branch.path
    configs = _full_path(robot, scene, trajectory.joint_names, path.times, path.positions)
    t_target = path.node_times.get(branch.target, float(path.times[0]))
    keep = np.asarray(path.times) >= t_target - 1e-9
    first = configs[keep][0]
    limits = np.where(np.isfinite(robot.velocity_limits) & (robot.velocity_limits > 0), robot.velocity_limits, 1.0)
    transition = max(MIN_TRANSITION, float(np.max(np.abs(first - q_now) / (TRANSITION_SPEED * limits))))
    shift = firing.t + transition - t_target
    times = np.concatenate([[firing.t], np.asarray(path.times)[keep] + shift])
    nodes = {name: t + shift for name, t in path.node_times.items() if t >= t_target - 1e-9}
    nodes[branch.target] = firing.t
    picks = [p for p in branch.pick_ups if p.time >= t_target - 1e-9]
    timed = with_dwells(times, np.vstack([q_now, configs[keep]]), nodes, [p.time + shift for p in picks])
    return _Path(*timed, order, f"branch {branch.source} -> {branch.target}",
                 squeezes(robot, np.asarray(path.times), configs, picks, shift))


def execute(task, trajectory, overrides: dict[str, ObjectOverride] | None = None,
            wall_limit: float = 600.0, control_period: float = CONTROL_PERIOD) -> Execution:
    """Execute ``trajectory`` (planned for ``task``) in MuJoCo; see the module documentation."""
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
    planned = _full_path(robot, scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    timed = with_dwells(np.asarray(trajectory.times) + SETTLE, planned,
                        {n: t + SETTLE for n, t in trajectory.node_times.items()},
                        [p.time + SETTLE for p in trajectory.pick_ups])
    nominal = _Path(*timed, order, "nominal",
                    squeezes(robot, np.asarray(trajectory.times), planned, trajectory.pick_ups, SETTLE))
    data.qpos[sim.qpos] = nominal.configs[0]
    data.ctrl[sim.actuators] = nominal.configs[0]
    mujoco.mj_forward(model, data)
    started, cpu_started = wallclock.perf_counter(), wallclock.process_time()  # the control loop's cost
    substeps = max(1, int(round(control_period / TIMESTEP)))
    limits = VELOCITY_MARGIN * np.where(np.isfinite(robot.velocity_limits) & (robot.velocity_limits > 0),
                                        robot.velocity_limits, 10.0)
    lag = -model.actuator_biasprm[sim.actuators, 2] / model.actuator_gainprm[sim.actuators, 0]  # kv / kp, s
    events: list[Event] = []
    firings: list[Firing] = []
    samples = Samples()
    path = nominal
    node = tdcsp.start
    entered = SETTLE
    events.append(Event(entered, "enter", node, "start"))
    guarded_from: float | None = None  # time the guarded move began
    guard: GuardedMove | None = None
    hold_at: float | None = None  # path time frozen while waiting for a node's constraints
    command = nominal.configs[0].copy()
    next_record = 0.0
    success, reason = False, ""
    horizon = SETTLE + float(nominal.times[-1]) + sum(windows.values()) + 1.0
    while True:
        t = float(data.time)
        recording = t >= next_record - 1e-9
        state = senses.read(data, None if recording else watched, fingers=recording)
        if recording:
            samples.add(state)
            next_record += RECORD_PERIOD
        if t >= SETTLE:
            verdict = monitor.step(node, state, check_arcs=False)
            if verdict.fired is not None:
                firing = verdict.fired
                firings.append(firing)
                lower = ", ".join(f"{target} (priority {p})" for target, p in firing.also_held)
                events.append(Event(t, "fire", node, f"{firing.source} -> {firing.target} priority {firing.priority}"
                                    + (f"; also held: {lower}" if lower else "")))
                branch = next((b for b in trajectory.branches if (b.source, b.target) == (firing.source, firing.target)),
                              None)
                if branch is None:
                    reason = f"conditional arc {firing.source} -> {firing.target} fired but no branch was planned for it"
                    events.append(Event(t, "failure", node, reason))
                    break
                path = _branch_path(robot, scene, trajectory, branch, firing, state.q, order)
                node, entered, guarded_from, hold_at = firing.target, t, None, None
                events.append(Event(t, "enter", node, f"by {firing.source} -> {firing.target} (condition)"))
            following = path.after(node)
            due = path.due(following) if following is not None else None
            if following is None and node == goal:
                success = True
                events.append(Event(t, "success", node, "the strategy's target node was entered"))
                break
            if due is not None and t >= due:
                violated = monitor.node_violations(following, state)
                if not violated:
                    node, entered, guarded_from, hold_at = following, t, None, None
                    events.append(Event(t, "enter", node, path.label))
                    continue
                if guarded_from is None and hold_at is None:
                    if monitor.conditions_from(node):
                        guarded_from = t
                        events.append(Event(t, "guarded", node, f"{following} not reached ({violated[0]}): moving "
                                            "on until a condition of the node's conditional arcs holds"))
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
        if guarded_from is not None:
            if guard is None:
                guard = GuardedMove(robot, path, path.due(node) or entered, path.due(path.after(node)) or t)
            target = guard.advance(control_period)
        else:
            guard = None
            target = path.reference(hold_at if hold_at is not None else t)
        step = np.clip(target - command, -limits * control_period, limits * control_period)
        command = np.clip(command + step, robot.lower, robot.upper)
        # position targets with the damping's lag taken out: kp (q_ref - q) + kv (qd_ref - qd)
        data.ctrl[sim.actuators] = command + lag * (step / control_period)
        mujoco.mj_step(model, data, substeps)
    samples.add(senses.read(data))
    return Execution(success, reason, events, firings, float(data.time), wallclock.perf_counter() - started,
                     wallclock.process_time() - cpu_started, samples, dict(overrides or {}))
