"""The guarded descent levels the fingertips; the plan re-anchored to the box keeps to the
plan's own configurations where the arm cannot reach the offset (docs/execute.md)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.execute.anchor import MAX_TURN, anchored
from stratgraph_cli.execute.guarded import GuardedMove

#: UR5 arm joints of a plan (ur5-barrett, planner seed 1214) swinging the hand up to 1 m,
#: its elbow passing straight (elbow_joint through 0) at the top of the swing
SWING_FROM = [1.32, -1.47, 0.46, -1.54, -2.88, -0.72]
SWING_TO = [2.53, -1.42, -0.77, -1.40, -3.88, -1.37]


class _Line:
    """A path from ``a`` to ``b`` over 1 s (what GuardedMove reads of a path)."""

    def __init__(self, a, b):
        self.a, self.b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)

    def reference(self, t):
        return self.a + (self.b - self.a) * float(np.clip(t, 0.0, 1.0))

    def velocity_before(self, t):
        return self.b - self.a


def _tilted(robot, q, degrees, about=(1.0, 0.0, 0.0)):
    """``q`` with the arm's hand turned by ``degrees`` about its tip (world axis ``about``)."""
    arm = robot.manipulators["H1"]
    pose = robot.frame_pose(arm.tip_id, q)
    goal = pose.copy()
    goal[:3, :3] = Rotation.from_rotvec(np.radians(degrees) * np.asarray(about)).as_matrix() @ pose[:3, :3]
    out = q.copy()
    for _ in range(50):
        now = robot.frame_pose(arm.tip_id, out)
        error = np.concatenate([goal[:3, 3] - now[:3, 3],
                                Rotation.from_matrix(goal[:3, :3] @ now[:3, :3].T).as_rotvec()])
        jacobian = robot.frame_jacobian(arm.tip_id, out)[:, arm.v_indices]
        out[arm.q_indices] += np.linalg.lstsq(jacobian, error, rcond=None)[0]
    return out


def _fingertip_heights(robot, q):
    return np.array([robot.frame_position(robot.frame_id(f), q)[2] for f in robot.manipulators["G1"].fingertips])


def test_the_guarded_descent_levels_the_fingertips_never_tilting_the_hand_further(force_grasp):
    """A hand coming down 11 deg off vertical, its fingers open: its fingertips lie 30 mm and
    more apart in height; moved on by the guarded descent for 1 s they come to within 2 mm,
    the hand never further from vertical than it started."""
    task, trajectory = force_grasp
    robot = task.robot
    arm = robot.manipulators["H1"]
    q = np.asarray(trajectory.positions[int(np.searchsorted(trajectory.times, trajectory.node_times["above"]))],
                   dtype=float)
    q = robot.configuration("home").copy() if q.shape != (robot.nq,) else q.copy()
    hand = robot.manipulators["G1"]
    q[hand.q_indices] = np.clip([0.1, 0.4, 0.4, 0.4], robot.lower[hand.q_indices], robot.upper[hand.q_indices])
    q = _tilted(robot, q, 11.0)
    end = q.copy()
    lowered = robot.frame_pose(arm.tip_id, q)
    lowered[2, 3] -= 0.05
    for _ in range(50):  # the same hand 50 mm lower: the arc's planned end
        now = robot.frame_pose(arm.tip_id, end)
        error = np.concatenate([lowered[:3, 3] - now[:3, 3],
                                Rotation.from_matrix(lowered[:3, :3] @ now[:3, :3].T).as_rotvec()])
        end[arm.q_indices] += np.linalg.lstsq(robot.frame_jacobian(arm.tip_id, end)[:, arm.v_indices], error,
                                              rcond=None)[0]
    heights = _fingertip_heights(robot, end)
    assert np.ptp(heights) > 0.03
    guard = GuardedMove(robot, _Line(q, end), 0.0, 1.0, np.array([0.0, 0.0, -1.0]))
    start_tilt = np.degrees(np.arccos(-robot.frame_pose(arm.tip_id, end)[2, 2]))
    tilts = []
    for _ in range(250):
        target = guard.advance(0.004)
        tilts.append(np.degrees(np.arccos(-robot.frame_pose(arm.tip_id, target)[2, 2])))
    assert np.ptp(_fingertip_heights(robot, target)) < 0.002
    assert max(tilts) <= start_tilt + 1e-6
    tip = robot.frame_position(arm.tip_id, target) - robot.frame_position(arm.tip_id, end)
    assert np.linalg.norm(tip[:2]) < 1e-3 and tip[2] < -0.02  # the tip went on straight down


def test_the_re_anchored_plan_keeps_to_its_own_configurations_through_a_stretched_arm(force_grasp):
    """Moved by 15 mm through a swing whose elbow passes straight (out of reach there), the
    plan's joints stay within MAX_TURN of its own at every sample (solved from the previous
    sample's solution they had gone 5-6 rad off for the rest of the path)."""
    task, _ = force_grasp
    robot = task.robot
    arm = robot.manipulators["H1"]
    home = robot.configuration("home").copy()
    times = np.linspace(0.0, 0.5, 26)
    configs = np.array([home.copy() for _ in times])
    for k, s in enumerate(times / times[-1]):
        configs[k][arm.q_indices] = (1 - s) * np.asarray(SWING_FROM) + s * np.asarray(SWING_TO)
    delta = np.eye(4)
    delta[:2, 3] = [0.009, 0.012]
    moved = anchored(robot, times, configs, delta)
    assert np.max(np.abs(moved[:, arm.q_indices] - configs[:, arm.q_indices])) <= MAX_TURN
    tip = arm.tip_id
    shifted = [np.linalg.norm(robot.frame_position(tip, m) - robot.frame_position(tip, c) - delta[:3, 3])
               for m, c in zip(moved, configs)]
    assert min(shifted) < 1e-4  # where it reaches, the offset is applied


def test_the_held_object_is_carried_as_sensed_at_every_step(force_grasp, monkeypatch):
    """The box sensed 6 mm lower in the hand from 0.1 s after the carry began (a box settling
    in the fingers): the hand follows, ending 6 mm higher than in the same run sensed as it
    is (computed once at the carry's start, the hand ended where it did)."""
    from stratgraph_cli.execute import execute
    from stratgraph_cli.execute.sensing import Senses

    task, trajectory = force_grasp
    plain = execute(task, trajectory)
    assert plain.success, plain.reason
    began = next(e.t for e in plain.events if e.kind == "carry")
    read = Senses.read

    def settled(self, data, *args, **kwargs):
        state = read(self, data, *args, **kwargs)
        if data.time > began + 0.1 and "box" in state.objects:
            lower = state.objects["box"].copy()
            lower[2, 3] -= 0.006
            state.objects["box"] = lower
        return state

    monkeypatch.setattr(Senses, "read", settled)
    moved = execute(task, trajectory)
    tip = task.robot.manipulators["H1"].tip_id
    rise = task.robot.frame_position(tip, moved.samples.q[-1])[2] - \
        task.robot.frame_position(tip, plain.samples.q[-1])[2]
    assert abs(rise - 0.006) < 0.0015, rise
