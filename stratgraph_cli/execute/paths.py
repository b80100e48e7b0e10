"""The paths the controller tracks: the plan (or a branch) as executed.

A :class:`Path` is a path in full configurations with its node schedule, built from a
planned trajectory: its arcs retimed (:mod:`~stratgraph_cli.execute.retime`), held still
at each pick-up while the grip builds up (:func:`with_dwells`), a grasping hand squeezed
past its planned closure (:func:`squeezes`), the reference averaged over
:data:`SMOOTHING` s (:meth:`Path.smoothed`). :func:`branch_path` is the branch planned for
a conditional arc from its target on, :meth:`Path.resumed` the path itself resumed at a
node, both joined from the current configuration by a joint-space motion
(:func:`transition`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from stratgraph_cli.execute.anchor import anchored
from stratgraph_cli.execute.retime import retime
from stratgraph_cli.world.phases import full_configurations

TRANSITION_SPEED = 0.3  #: fraction of each joint's velocity limit used to join a branch
MIN_TRANSITION = 0.2  #: s
SQUEEZE = 0.4  #: rad (or m): how far past the planned closure a grasping hand's joints are commanded
SQUEEZE_RAMP = 0.2  #: s: the squeeze builds up over this before the pick-up
LIMIT_MARGIN = 0.05  #: rad (or m): a squeezed joint's target stays this far inside its limit
GRIP_DWELL = 0.3  #: s the hand holds still at a pick-up while its grip force builds up
SMOOTHING = 0.06  #: s: the controller tracks the path averaged over this window
_TAPS = np.linspace(-SMOOTHING / 2, SMOOTHING / 2, 7)


class Path:
    """A path to track: absolute times (s), full configurations, node schedule."""

    def __init__(self, times, configs, node_times: dict[str, float], order: tuple[str, ...], label: str,
                 squeezes: list = ()) -> None:
        self.times = np.asarray(times, dtype=float)
        self.configs = np.asarray(configs, dtype=float)
        rank = {v: k for k, v in enumerate(order)}
        self.schedule = sorted(node_times.items(), key=lambda item: (item[1], rank.get(item[0], 0)))
        self.label = label
        self.squeezes = list(squeezes)

    def reference(self, t: float) -> np.ndarray:
        """The planned configuration at ``t`` (a grasping hand's closing past it is the
        :class:`~stratgraph_cli.execute.grip.Grip`'s)."""
        return self._planned(t)

    def smoothed(self, t: float) -> np.ndarray:
        """The reference averaged over :data:`SMOOTHING` s about ``t``: a convex combination of
        nearby path configurations whose velocity changes gradually (the planned path's
        velocity jumps at every sample, and a position-controlled arm overshoots there)."""
        return np.mean([self.reference(t + dt) for dt in _TAPS], axis=0)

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

    def resumed(self, node: str, t_now: float, q_now: np.ndarray, robot, order) -> "Path":
        """This path from ``node``'s planned time on, joined from ``q_now`` at ``t_now`` by a
        joint-space motion (:func:`_transition`), its later times shifted accordingly."""
        t_node = self.due(node)
        keep = self.times >= t_node - 1e-9
        first = self._planned(t_node)
        shift = t_now + transition(robot, q_now, first) - t_node
        times = np.concatenate([[t_now], [t_node + shift], self.times[keep] + shift])
        configs = np.vstack([q_now, first, self.configs[keep]])
        nodes = {name: t + shift for name, t in self.schedule if t >= t_node - 1e-9}
        nodes[node] = t_now
        return Path(times, configs, nodes, order, f"{self.label} (resumed at {node})",
                     [squeeze.shifted(shift) for squeeze in self.squeezes if squeeze.at >= t_node - 1e-9])

    def delayed(self, since: float, by: float) -> "Path":
        """This path held still at ``since`` for ``by`` s: everything after it later by ``by``."""
        q = self._planned(since)
        later = self.times > since
        times = np.concatenate([self.times[~later], [since, since + by], self.times[later] + by])
        configs = np.vstack([self.configs[~later], q, q, self.configs[later]])
        nodes = {name: (t + by if t > since else t) for name, t in self.schedule}
        out = Path(times, configs, nodes, (), self.label, self.squeezes)
        out.schedule = [(name, nodes[name]) for name, _ in self.schedule]
        return out

    def due(self, node: str) -> float | None:
        for name, t in self.schedule:
            if name == node:
                return t
        return None

    def after(self, node: str) -> str | None:
        names = [n for n, _ in self.schedule]
        return names[names.index(node) + 1] if node in names and names.index(node) + 1 < len(names) else None


def ahead(path: Path, node: str) -> list[str]:
    """The nodes ``path`` enters after ``node``."""
    names = [n for n, _ in path.schedule]
    return names[names.index(node) + 1:] if node in names else []


@dataclass(frozen=True)
class Squeeze:
    """A hand's grasp of ``object`` picked up at ``at`` (s): from ``since`` its flexion joints
    (``closing``: +1 or -1, the closing direction, per joint of the full configuration; 0
    for the others) close past the plan, by ``room`` at most; ``hand``: its joints' q
    indices. :class:`~stratgraph_cli.execute.grip.Grip` executes it."""

    since: float
    at: float
    closing: np.ndarray
    room: np.ndarray
    hand: tuple[int, ...]
    object: str
    begins: float | None = None  #: s: the start of the arc along which the hand picks the object up
    by: str = ""  #: the hand
    grasp: tuple | None = None  #: the planned grasp: the object's position (m) in the hand's tip frame

    def shifted(self, by: float) -> "Squeeze":
        return replace(self, since=self.since + by, at=self.at + by,
                       begins=None if self.begins is None else self.begins + by)


def squeezes(robot, times: np.ndarray, configs: np.ndarray, pick_ups, shift: float,
             node_times: dict[str, float] | None = None) -> list[Squeeze]:
    """For every pick-up (at its time + ``shift``, s): the hand's flexion joints (every
    finger, :func:`_flexes`), to be closed further from :data:`SQUEEZE_RAMP` before the
    pick-up until their fingers press on the object (by :data:`SQUEEZE` at most, never past
    :data:`LIMIT_MARGIN` from a joint limit), instead of stopping where the plan's geometric
    grasp put them. A spread joint (turning the fingers about the palm) is not squeezed.
    ``node_times`` (same times as ``times``): the grasp's arc begins at the last node before
    the pick-up (``Squeeze.begins``)."""
    out = []
    for pick in pick_ups:
        hand = robot.manipulators.get(pick.by)
        if hand is None:
            continue
        at = np.array([np.interp(pick.time, times, configs[:, k]) for k in range(configs.shape[1])])
        closing, room = np.zeros(configs.shape[1]), np.zeros(configs.shape[1])
        sign = _flexes(robot, hand, at)
        space = np.where(sign > 0, robot.upper[hand.q_indices] - at[hand.q_indices],
                         at[hand.q_indices] - robot.lower[hand.q_indices]) - LIMIT_MARGIN
        room[hand.q_indices] = np.minimum(SQUEEZE, np.maximum(np.nan_to_num(space, posinf=SQUEEZE), 0.0))
        closing[hand.q_indices] = sign
        before = [v for v in (node_times or {}).values() if v < pick.time - 1e-6]  # not the node it is at
        out.append(Squeeze(pick.time + shift - SQUEEZE_RAMP, pick.time + shift, closing, room,
                           tuple(int(k) for k in hand.q_indices), pick.object,
                           max(before) + shift if before else None, pick.by, tuple(pick.grasp.xyz)))
    return out


def _flexes(robot, hand, q: np.ndarray) -> np.ndarray:
    """Per joint of ``hand``: its closing direction (+1 or -1) when it is a finger's flexion
    — it turns its fingertips about an axis across the hand's approach axis (within 45° of
    square to it), or slides them across it (a parallel gripper); +1 when increasing it
    brings them closer to that axis — else 0: a spread
    joint turns the fingers about the palm's normal, and squeezing it would sweep the
    grasped object sideways. Without fingertips or a tip frame: 0."""
    out = np.zeros(len(hand.q_indices))
    if hand.tip_id < 0 or not hand.fingertips:
        return out
    tip = robot.frame_pose(hand.tip_id, q)
    approach = tip[:3, 2]
    for k, (qi, vi) in enumerate(zip(hand.q_indices, hand.v_indices)):
        moved = [(robot.frame_jacobian(name, q)[:, vi], robot.frame_position(name, q)) for name in hand.fingertips]
        moved = [(j, p) for j, p in moved if np.linalg.norm(j[:3]) > 1e-6]
        if not moved:
            continue
        jacobian = max(moved, key=lambda item: np.linalg.norm(item[0][:3]))[0]
        turn = jacobian[3:]
        if np.linalg.norm(turn) < 1e-9:  # a sliding finger (a parallel gripper): along the approach axis is no flexion
            if abs(float(jacobian[:3] @ approach)) > np.cos(np.pi / 4) * np.linalg.norm(jacobian[:3]):
                continue
        elif abs(float(turn @ approach)) / np.linalg.norm(turn) > np.cos(np.pi / 4):
            continue
        radial = 0.0
        for jacobian, position in moved:
            offset = position - tip[:3, 3]
            across = offset - (offset @ approach) * approach
            radial += float(jacobian[:3] @ across) / max(float(np.linalg.norm(across)), 1e-9)
        out[k] = -1.0 if radial > 0 else 1.0
    return out


def with_dwells(times: np.ndarray, configs: np.ndarray, node_times: dict[str, float], at: list[float]):
    """The path held still for :data:`GRIP_DWELL` at each time of ``at`` (s): later samples and
    the node times at or after it move later by the dwells before them (a node due at a
    pick-up is entered once the grip has built up)."""
    times, configs, node_times = np.asarray(times, dtype=float), np.asarray(configs, dtype=float), dict(node_times)
    for t in sorted(at, reverse=True):
        k = int(np.searchsorted(times, t))
        if k >= len(times):
            continue
        q = np.array([np.interp(t, times, configs[:, j]) for j in range(configs.shape[1])])
        times = np.concatenate([times[:k], [t, t + GRIP_DWELL], times[k:] + GRIP_DWELL])
        configs = np.vstack([configs[:k], q, q, configs[k:]])
        node_times = {n: (v + GRIP_DWELL if v > t - 1e-6 else v) for n, v in node_times.items()}  # a node at the pick-up too
    return times, configs, node_times


def retimed(robot, times, configs, node_times, pick_ups, windows, order):
    """The path's times, node times and pick-ups as executed (:func:`~stratgraph_cli.execute.retime.retime`)."""
    limits = np.where(np.isfinite(robot.velocity_limits) & (robot.velocity_limits > 0), robot.velocity_limits, 10.0)
    timing = retime(times, configs, node_times, windows, order, limits)
    return (np.asarray(timing(np.asarray(times, dtype=float))), {n: timing(t) for n, t in node_times.items()},
            [replace(p, time=timing(p.time)) for p in pick_ups])


def full_path(robot, scene, joint_names, times, positions) -> np.ndarray:
    times = np.asarray(times, dtype=float)
    return full_configurations(robot, scene.start, joint_names, times, np.asarray(positions, dtype=float), times,
                               "trajectory")


def transition(robot, q_from: np.ndarray, q_to: np.ndarray) -> float:
    """Duration (s) of a joint-space motion from ``q_from`` to ``q_to``: every joint at
    :data:`TRANSITION_SPEED` of its velocity limit at most, :data:`MIN_TRANSITION` at least."""
    limits = np.where(np.isfinite(robot.velocity_limits) & (robot.velocity_limits > 0), robot.velocity_limits, 1.0)
    return max(MIN_TRANSITION, float(np.max(np.abs(q_to - q_from) / (TRANSITION_SPEED * limits))))


def branch_path(robot, scene, trajectory, branch, firing, q_now: np.ndarray, order, windows,
                 delta: np.ndarray | None = None) -> Path:
    """The branch from its target node on (re-anchored by ``delta``, retimed), joined from
    ``q_now`` at the firing time."""
    path = branch.path
    configs = full_path(robot, scene, trajectory.joint_names, path.times, path.positions)
    if delta is not None:
        configs = anchored(robot, path.times, configs, delta)
    path_times, node_times, pick_ups = retimed(robot, path.times, configs, path.node_times, branch.pick_ups,
                                                windows, order)
    t_target = node_times.get(branch.target, float(path_times[0]))
    keep = path_times >= t_target - 1e-9
    first = configs[keep][0]
    shift = firing.t + transition(robot, q_now, first) - t_target
    times = np.concatenate([[firing.t], path_times[keep] + shift])
    nodes = {name: t + shift for name, t in node_times.items() if t >= t_target - 1e-9}
    nodes[branch.target] = firing.t
    picks = [p for p in pick_ups if p.time >= t_target - 1e-9]
    timed = with_dwells(times, np.vstack([q_now, configs[keep]]), nodes, [p.time + shift for p in picks])
    return Path(*timed, order, f"branch {branch.source} -> {branch.target}",
                 squeezes(robot, path_times, configs, picks, shift, node_times))
