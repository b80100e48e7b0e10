"""Real MuJoCo runs of the force grasp: the model at rest, the plan retimed and re-anchored,
the contact arc deciding when `touched` is entered, a node's time window running out, a
guarded move leaving its arc's region."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from stratgraph_cli.execute import ObjectOverride, execute
from stratgraph_cli.execute.anchor import anchored, displacement
from stratgraph_cli.execute.mjcf import build_model
from stratgraph_cli.execute.paths import full_path
from stratgraph_cli.execute.retime import SPEED_FRACTION, WINDOW_USE, retime
from stratgraph_cli.execute.run import CONTROL_PERIOD, SETTLE, _windows
from stratgraph_cli.execute.sensing import Senses
from stratgraph_cli.pose import Pose


def _moved(task, dx, dy):
    box = task.scene.objects["box"].pose
    return {"box": ObjectOverride(pose=Pose((box.xyz[0] + dx, box.xyz[1] + dy, box.xyz[2]), box.rpy))}


def test_the_model_holds_the_robot_the_sensor_and_the_box(force_grasp):
    import mujoco

    task, _ = force_grasp
    sim = build_model(task.robot, task.scene, set(task.bindings.values()))
    assert sim.joint_names == task.robot.joint_names
    assert sim.free_objects == ("box",)  # the table the hand may touch stays where it is
    data = mujoco.MjData(sim.model)
    data.qpos[sim.qpos] = task.scene.start
    data.ctrl[sim.actuators] = task.scene.start
    mujoco.mj_step(sim.model, data, 250)  # 0.5 s
    state = Senses(sim).read(data)
    # the arm holds its start; the box lies where the scene puts it; the compensated
    # sensor feels nothing while the hand touches nothing
    assert np.max(np.abs(state.q - task.scene.start)) < 0.01
    assert np.allclose(state.objects["box"][:3, 3], task.scene.objects["box"].pose.xyz, atol=2e-3)
    assert np.linalg.norm(state.forces["F1"]) < 0.5
    assert state.supported["box"]
    np.testing.assert_allclose(state.frames["H1_tcp"], task.robot.frame_pose("H1_tcp", task.scene.start), atol=1e-3)


def test_the_retimed_plan_keeps_its_path_and_each_arc_within_its_window(force_grasp):
    task, trajectory = force_grasp
    robot, windows = task.robot, _windows(task.tdcsp)
    configs = full_path(robot, task.scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    timing = retime(trajectory.times, configs, trajectory.node_times, windows, task.tdcsp.variables,
                    robot.velocity_limits)
    times = timing(np.asarray(trajectory.times))
    assert np.all(np.diff(times) >= np.diff(trajectory.times) - 1e-12)  # never faster than planned
    speeds = np.abs(np.diff(configs, axis=0)) / np.maximum(np.diff(times), 1e-12)[:, None] / robot.velocity_limits
    order = sorted(trajectory.node_times.items(), key=lambda item: item[1])
    for (node, a), (_, b) in zip(order, order[1:]):
        inside = (trajectory.times[:-1] >= a - 1e-9) & (trajectory.times[1:] <= b + 1e-9)
        span = timing(b) - timing(a)
        if node in windows:
            assert span <= max(WINDOW_USE * windows[node], b - a) + 1e-9
        if np.any(inside) and span < WINDOW_USE * windows.get(node, np.inf) - 1e-6:
            assert np.max(speeds[inside]) <= SPEED_FRACTION + 1e-6  # slowed to what the arm tracks


def test_the_plan_re_anchored_to_the_perceived_box_moves_the_tip_with_it(force_grasp):
    task, trajectory = force_grasp
    robot = task.robot
    real = task.scene.objects["box"].pose.matrix()
    real[:2, 3] += [0.015, -0.012]
    name, delta = displacement(task.scene, task.bindings, {"box": real})
    assert name == "box" and np.allclose(delta[:3, 3], [0.015, -0.012, 0.0])
    assert displacement(task.scene, task.bindings, {"box": task.scene.objects["box"].pose.matrix()}) is None
    configs = full_path(robot, task.scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    moved = anchored(robot, trajectory.times, configs, delta, trajectory.node_times["above"])
    tip = robot.manipulators["H1"].tip_id
    k = int(np.searchsorted(trajectory.times, trajectory.node_times["touched"]))
    shift = robot.frame_position(tip, moved[k]) - robot.frame_position(tip, configs[k])
    assert np.allclose(shift, [0.015, -0.012, 0.0], atol=1e-4)  # full offset from `above` on
    np.testing.assert_allclose(moved[0], configs[0])  # the start is the start
    hand = robot.manipulators["G1"].q_indices
    np.testing.assert_allclose(moved[:, hand], configs[:, hand])  # the hand's joints as planned


@pytest.mark.parametrize("dx, dy", [(0.0, 0.0), (-0.018, 0.01)])
def test_touched_is_entered_by_the_contact_the_sensor_feels(force_grasp, dx, dy):
    task, trajectory = force_grasp
    run = execute(task, trajectory, _moved(task, dx, dy))
    assert run.success, run.reason
    # even where the plan reaches `touched` geometrically (the box where modelled), the
    # executor goes on down until the force condition holds: the arc fires in every success
    assert [(f.source, f.target) for f in run.firings] == [("descending", "touched")]
    entered = next(e for e in run.events if e.kind == "enter" and e.node == "touched")
    assert "(condition)" in entered.detail
    assert any(e.kind == "guarded" for e in run.events)
    k = int(np.argmin(np.abs(np.asarray(run.samples.times) - run.firings[0].t)))
    assert run.samples.forces["F1"][k][2] >= 5.0  # the recording holds the force that fired it
    assert np.allclose(run.samples.objects["box"][0][:3, 3], _moved(task, dx, dy)["box"].pose.xyz, atol=2e-3)
    assert any(e.kind == "perceived" for e in run.events) == (dx != 0.0)


def test_a_node_s_time_window_running_out_is_a_failure_with_its_reason(force_grasp):
    task, trajectory = force_grasp
    # the same path with its lift taking 12 s: longer than grasped -> t's 10 s
    t_grasped = trajectory.node_times["grasped"]
    later = trajectory.times > t_grasped
    times = trajectory.times.copy()
    times[later] = t_grasped + (times[later] - t_grasped) * 12.0 / (trajectory.times[-1] - t_grasped)
    slow = dataclasses.replace(trajectory, times=times,
                               node_times={**trajectory.node_times, "t": float(times[-1])})
    run = execute(task, slow)
    assert not run.success
    failure = run.events[-1]
    assert failure.kind == "failure" and failure.node == "grasped" and "time window exceeded" in failure.detail
    assert failure.detail == run.reason and run.reason.startswith("node grasped: ")
    entry = max(e.t for e in run.events if e.kind == "enter" and e.node == failure.node)
    window = _windows(task.tdcsp)[failure.node]
    # the failure comes one control step after the window ran out, not before
    assert window < failure.t - entry <= window + 2 * CONTROL_PERIOD
    assert run.samples.objects["box"][-1][2, 3] > 0.01  # lifted, on its slow way up


def test_a_guarded_move_leaving_its_arc_s_region_is_a_failure(planned_force_grasp):
    # force_grasp.sg's `touched` (the tip 0-20 mm above the top) lies above where the Barrett
    # hand's open fingertips reach the table: the descent leaves its cylinder (which ends at
    # the box's top) before the wrist feels anything
    task, trajectory = planned_force_grasp
    run = execute(task, trajectory)
    assert not run.success and not run.firings
    assert run.reason.startswith("node descending: the guarded move left the arc's region before a condition held")
    assert SETTLE + trajectory.node_times["touched"] < run.events[-1].t
