"""Real MuJoCo runs of the force grasp: the model at rest, the monitor and the control loop,
a node's time window running out."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.execute import ObjectOverride, execute
from stratgraph_cli.execute.mjcf import build_model
from stratgraph_cli.execute.run import CONTROL_PERIOD, SETTLE, _windows
from stratgraph_cli.execute.sensing import Senses


def test_the_model_holds_the_robot_the_sensor_and_the_box(force_grasp):
    import mujoco

    task, _ = force_grasp
    sim = build_model(task.robot, task.scene, set(task.bindings.values()))
    assert sim.joint_names == task.robot.joint_names
    assert sim.free_objects == ("box",)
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
    np.testing.assert_allclose(state.frames["H1_tcp"], task.robot.frame_pose("H1_tcp", task.scene.start), atol=1e-3)


def test_an_execution_enters_the_nodes_in_the_plan_s_order(force_grasp):
    task, trajectory = force_grasp
    run = execute(task, trajectory)
    entered = [e.node for e in run.events if e.kind == "enter"]
    assert entered[:3] == ["s", "above", "descending"]
    assert run.events[-1].kind == ("success" if run.success else "failure")
    assert run.sim_time > SETTLE + trajectory.node_times["touched"]
    assert len(run.samples.times) == len(run.samples.q) > 10


def test_a_node_s_time_window_running_out_is_a_failure_with_its_reason(force_grasp):
    task, trajectory = force_grasp
    # a box too heavy to lift (and glued by friction): the lift never reaches the target
    box = task.scene.objects["box"]
    run = execute(task, trajectory, {"box": ObjectOverride(pose=box.pose, mass=200.0, friction=2.0)})
    assert not run.success
    failure = run.events[-1]
    assert failure.kind == "failure" and "time window exceeded" in failure.detail
    assert failure.detail == run.reason and run.reason.startswith(f"node {failure.node}: ")
    entry = max(e.t for e in run.events if e.kind == "enter" and e.node == failure.node)
    window = _windows(task.tdcsp)[failure.node]
    # the failure comes one control step after the window ran out, not before
    assert window < failure.t - entry <= window + 2 * CONTROL_PERIOD
    assert run.samples.objects["box"][-1][2, 3] < 0.05  # never lifted


@pytest.mark.parametrize("dx", [0.02, -0.02])
def test_the_box_perturbed_is_where_the_simulation_puts_it(force_grasp, dx):
    task, trajectory = force_grasp
    box = task.scene.objects["box"]
    moved = (box.pose.xyz[0] + dx, box.pose.xyz[1], box.pose.xyz[2])
    from stratgraph_cli.pose import Pose

    run = execute(task, trajectory, {"box": ObjectOverride(pose=Pose(moved, box.pose.rpy))}, wall_limit=60.0)
    assert np.allclose(run.samples.objects["box"][0][:3, 3], moved, atol=2e-3)
