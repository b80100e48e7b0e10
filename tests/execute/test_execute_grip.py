"""The grip: only a finger's flexion closes past the plan, and a finger stops where it meets the box."""

from __future__ import annotations

import numpy as np

from stratgraph_cli.execute.paths import _flexes, squeezes


def test_the_spread_joint_is_no_flexion(force_grasp):
    task, _ = force_grasp
    robot = task.robot
    hand = robot.manipulators["G1"]
    for values in ([0.0, 0.3, 0.3, 0.3], [0.4, 1.1, 1.1, 1.1], [1.5, 1.0, 1.0, 1.2]):
        q = robot.configuration("home").copy()
        q[hand.q_indices] = values
        flexes = dict(zip(hand.joints, _flexes(robot, hand, q)))
        assert flexes == {"G1_f1_spread": 0.0, "G1_f1_prox": 1.0, "G1_f2_prox": 1.0, "G1_f3_prox": 1.0}


def test_a_pick_up_closes_the_flexion_joints_only(force_grasp):
    task, trajectory = force_grasp
    robot = task.robot
    from stratgraph_cli.execute.paths import full_path

    configs = full_path(robot, task.scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    (squeeze,) = squeezes(robot, np.asarray(trajectory.times), configs, trajectory.pick_ups, 0.0)
    hand = robot.manipulators["G1"]
    closing = dict(zip(hand.joints, squeeze.closing[hand.q_indices]))
    assert closing["G1_f1_spread"] == 0.0
    assert all(closing[j] == 1.0 for j in ("G1_f1_prox", "G1_f2_prox", "G1_f3_prox"))
    assert squeeze.object == "box" and squeeze.since < squeeze.at


def test_the_fingers_stop_on_the_box_and_the_grip_forms(force_grasp):
    """Executed, the stored plan's grasp forms (every finger touching the box) and leaves the
    box within a few millimetres of where it lay when the fingers met it."""
    from stratgraph_cli.execute import execute

    task, trajectory = force_grasp
    execution = execute(task, trajectory)
    assert execution.success, execution.reason
    samples = execution.samples
    touched = next(e.t for e in execution.events if e.kind == "enter" and e.node == "touched")
    grasped = next(e.t for e in execution.events if e.kind == "enter" and e.node == "grasped")
    during = [k for k, t in enumerate(samples.times) if touched <= t <= grasped]
    xy = np.array([samples.objects["box"][k][:2, 3] for k in during])
    assert np.max(np.linalg.norm(xy - xy[0], axis=1)) < 0.004
