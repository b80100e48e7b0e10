"""Row C's grasp, the behaviours that keep the hand in its region about the box: the tip
centred on the region's axis until a finger meets the box, a finger that lost the box held
until the others meet it, the grip watched from the start of the grasp's arc, the wait for
the grip bounded by the node's window."""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.execute.centre import CENTRING_SPEED, Centring
from stratgraph_cli.execute.grip import CLOSING_SPEED, PRESS, Grip
from stratgraph_cli.execute.paths import full_path, squeezes


def _frame(origin) -> np.ndarray:
    out = np.eye(4)
    out[:3, 3] = origin
    return out


def test_centring_puts_the_tip_on_the_axis_across_it_only_and_at_a_bounded_speed(force_grasp):
    task, _ = force_grasp
    robot = task.robot
    arm = robot.manipulators["H1"]
    q = robot.configuration("home").copy()
    tip = robot.frame_pose(arm.tip_id, q)
    axis_at = tip[:3, 3] + np.array([0.006, -0.008, 0.05])  # a vertical axis 10 mm away across it
    centring = Centring(robot)
    dt = 0.004
    centring.update(q, "H1", _frame(axis_at), dt)
    assert np.linalg.norm(centring.correction) <= CENTRING_SPEED * dt + 1e-12  # one step: bounded
    for _ in range(200):
        centring.update(q, "H1", _frame(axis_at), dt)
    moved = robot.frame_pose(arm.tip_id, centring.apply(q))
    assert np.linalg.norm(moved[:2, 3] - axis_at[:2]) < 2e-4  # on the axis
    assert abs(moved[2, 3] - tip[2, 3]) < 2e-4  # at the plan's height along it
    turn = np.arccos(np.clip((np.trace(moved[:3, :3].T @ tip[:3, :3]) - 1) / 2, -1, 1))
    assert turn < math.radians(0.1)  # the hand's orientation is the plan's


def test_a_perturbed_grasp_meets_the_box_with_the_hand_on_its_axis(force_grasp):
    """The box 14 mm away from its model: when the first finger meets it, the hand's tip is
    within 1.5 mm of the box's axis (the plan alone leaves it where the planner put it in
    its 10 mm cylinder, re-anchored to the box as perceived at the start)."""
    from stratgraph_cli.execute import ObjectOverride, execute
    from stratgraph_cli.pose import Pose

    task, trajectory = force_grasp
    box = task.scene.objects["box"].pose
    moved = Pose((box.xyz[0] + 0.012, box.xyz[1] - 0.007, box.xyz[2]), box.rpy)
    execution = execute(task, trajectory, {"box": ObjectOverride(pose=moved)})
    met = next(e.t for e in execution.events if e.kind == "grip" and "met" in e.detail)
    samples = execution.samples
    k = max(i for i, t in enumerate(samples.times) if t <= met)
    robot = task.robot
    top = samples.objects["box"][k] @ task.scene.object("box").type.frame("top").matrix()
    tip = robot.frame_position(robot.manipulators["H1"].tip_id, np.asarray(samples.q[k]))
    across = np.linalg.inv(top)[:3, :3] @ (tip - top[:3, 3])
    assert math.hypot(across[0], across[1]) < 0.0015
    assert any(e.kind == "grip" and "formed" in e.detail for e in execution.events)


def _grip(task, trajectory):
    from stratgraph_cli.execute.mjcf import build_model

    robot = task.robot
    sim = build_model(robot, task.scene, {"box"})
    configs = full_path(robot, task.scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    (squeeze,) = squeezes(robot, np.asarray(trajectory.times), configs, trajectory.pick_ups, 0.0,
                          trajectory.node_times)
    return Grip(sim, squeeze), configs


def test_the_grip_is_watched_from_the_start_of_the_grasp_arc(force_grasp):
    """The pick-up lies at the node ``grasped`` (a nanosecond after it, in the stored plan):
    the grip begins at the node before it, ``touched``."""
    task, trajectory = force_grasp
    grip, _ = _grip(task, trajectory)
    assert abs(grip.squeeze.begins - trajectory.node_times["touched"]) < 1e-9
    assert grip.active(trajectory.node_times["touched"] + 0.01)
    assert not grip.active(trajectory.node_times["touched"] - 0.01)


def test_a_finger_that_lost_the_box_holds_until_the_others_meet_it(force_grasp, monkeypatch):
    task, trajectory = force_grasp
    grip, configs = _grip(task, trajectory)
    first, *others = grip.flexion
    scripted = {k: 0.0 for k in grip.flexion}
    monkeypatch.setattr(Grip, "forces", lambda self, data: dict(scripted))
    t, dt = grip.squeeze.begins + 0.1, 0.004
    q = configs[0].copy()
    q[first] = 0.8
    target = q.copy()
    scripted[first] = 2.0  # the first finger meets the box
    out = grip.apply(t, target, q, None, dt)
    assert out[first] == 0.8 + grip.squeeze.closing[first] * PRESS
    scripted[first] = 0.0  # and the box moves away from it
    out = grip.apply(t + dt, target, q, None, dt)
    held = 0.8 + grip.squeeze.closing[first] * PRESS
    assert out[first] == held and first in grip.lost
    closing = target.copy()
    closing[first] = 1.2  # the plan closes the finger on: it is not followed
    for step in range(2, 20):
        out = grip.apply(t + step * dt, closing, q, None, dt)
        assert out[first] == held
    for k in others:  # the other fingers meet the box: the lost finger feels for it again, slowly
        scripted[k] = 2.0
    out = grip.apply(t + 20 * dt, closing, q, None, dt)
    out = grip.apply(t + 21 * dt, closing, q, None, dt)
    assert held < out[first] <= held + 2 * CLOSING_SPEED * dt + 1e-12


def test_the_wait_for_the_grip_stops_at_the_deadline(force_grasp):
    task, trajectory = force_grasp
    grip, _ = _grip(task, trajectory)
    at = grip.squeeze.at
    assert grip.waiting(at + 0.01)
    assert grip.waiting(at + 0.01, deadline=at + 0.5)
    assert not grip.waiting(at + 0.01, deadline=at)


def test_an_approach_that_sweeps_the_hand_through_the_box_is_found(force_grasp):
    """The stored plan keeps the hand off the box until ``above``; the same plan with its
    first samples replaced by the closed grasp (the fingers on the box) does not."""
    import dataclasses

    from stratgraph_cli.execute.approach import approach_contacts, approached

    task, trajectory = force_grasp
    assert approached(task.tdcsp, task.bindings) == {"box": "above"}
    assert approach_contacts(task, trajectory) == []
    times = np.asarray(trajectory.times)
    grasped = trajectory.node_times["grasped"]
    closed = np.array([np.interp(grasped, times, trajectory.positions[:, j])
                       for j in range(trajectory.positions.shape[1])])
    positions = trajectory.positions.copy()
    early = times < trajectory.node_times["above"] / 2
    positions[early] = closed
    sweeping = dataclasses.replace(trajectory, positions=positions)
    found = approach_contacts(task, sweeping)
    assert found and all(name == "box" and link.startswith("G1_") for _, link, name in found)
    assert all(t < trajectory.node_times["above"] for t, _, _ in found)
    # a sweeping plan is refused and the seed planned again, for the bench and `simulate`
    from stratgraph_cli.execute.approach import APPROACH_ATTEMPTS, APPROACH_SEED_STEP, clear_approach

    plans = {7: sweeping, 7 + APPROACH_SEED_STEP: trajectory}
    kept, seed, refused = clear_approach(task, 7, plans.__getitem__)
    assert kept is trajectory and seed == 7 + APPROACH_SEED_STEP
    assert [s for s, _ in refused] == [7] and refused[0][1][2] == "box"
    kept, seed, refused = clear_approach(task, 7, lambda s: sweeping)  # none clear: the last, refused too
    assert kept is sweeping and len(refused) == APPROACH_ATTEMPTS and refused[-1][0] == seed


def test_a_node_a_nanosecond_before_its_pick_up_waits_for_the_grip_dwell():
    from stratgraph_cli.execute.paths import GRIP_DWELL, with_dwells

    times = np.array([0.0, 1.0, 2.0])
    configs = np.zeros((3, 2))
    pick = 1.0 + 1.1e-9  # as the planner stores them: the pick-up a hair after its node
    _, _, nodes = with_dwells(times, configs, {"touched": 0.0, "grasped": 1.0, "t": 2.0}, [pick])
    assert nodes == {"touched": 0.0, "grasped": 1.0 + GRIP_DWELL, "t": 2.0 + GRIP_DWELL}


def test_the_lift_carries_the_object_on_its_planned_path(force_grasp):
    """The stored plan with its grasp 8 mm nearer the hand (the plan "expects" the box 8 mm
    higher in the hand than the grip holds it): the hand, once the plan goes on from the
    pick-up, moves so that the box rises as the plan has it rise, within 3 mm (without
    carrying, 8 mm short)."""
    import dataclasses

    from stratgraph_cli.execute import execute
    from stratgraph_cli.pose import Pose

    task, trajectory = force_grasp
    (pick,) = trajectory.pick_ups
    grasp = Pose((pick.grasp.xyz[0], pick.grasp.xyz[1], pick.grasp.xyz[2] - 0.008), pick.grasp.rpy)
    nearer = dataclasses.replace(trajectory, pick_ups=[dataclasses.replace(pick, grasp=grasp)])
    execution = execute(task, nearer)
    assert execution.success, execution.reason
    assert any(e.kind == "carry" for e in execution.events)
    robot = task.robot
    configs = full_path(robot, task.scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    planned = (robot.frame_pose(robot.manipulators[pick.by].tip_id, configs[-1]) @ grasp.matrix())[2, 3]
    box = execution.samples.objects["box"]
    rise, planned_rise = box[-1][2, 3] - box[0][2, 3], planned - task.scene.objects["box"].pose.xyz[2]
    assert abs(rise - planned_rise) < 0.003, (rise, planned_rise)


def test_a_slack_finger_of_a_formed_grip_presses_again_once_the_lift_begins(force_grasp, monkeypatch):
    from stratgraph_cli.execute.grip import HOLD, TOUCH_FORCE
    from stratgraph_cli.execute.paths import GRIP_DWELL

    task, trajectory = force_grasp
    grip, configs = _grip(task, trajectory)
    scripted = {k: 2.0 for k in grip.flexion}
    monkeypatch.setattr(Grip, "forces", lambda self, data: dict(scripted))
    q = configs[0].copy()
    q[grip.flexion] = 1.0
    dt, at = 0.004, grip.squeeze.at
    grip.apply(at - 0.1, q, q, None, dt)  # every finger touches: formed
    assert grip.formed
    first = grip.flexion[0]
    sign = grip.squeeze.closing[first]
    pressed = grip.apply(at - 0.1 + dt, q, q, None, dt)[first]
    assert pressed == 1.0 + sign * HOLD
    deeper = q.copy()
    deeper[first] = 1.0 + sign * HOLD  # the finger has closed its last HOLD: the box settled
    scripted[first] = 0.5 * TOUCH_FORCE
    assert grip.apply(at + 0.1, q, deeper, None, dt)[first] == pressed  # still at the pick-up: no
    again = grip.apply(at + GRIP_DWELL + 0.01, q, deeper, None, dt)[first]
    assert again == 1.0 + 2 * sign * HOLD  # lifting: pressing again, HOLD past where it is


def test_the_plan_moved_with_the_box_comes_back_to_its_own_lift_end(force_grasp):
    """Re-anchored to a box 15 mm away, the plan's tip is moved by the offset from the first
    node to the pick-up, and back to where the plan ends it in the world at its end."""
    from stratgraph_cli.execute.anchor import anchored

    task, trajectory = force_grasp
    robot = task.robot
    times = np.asarray(trajectory.times)
    configs = full_path(robot, task.scene, trajectory.joint_names, times, trajectory.positions)
    delta = np.eye(4)
    delta[:2, 3] = [0.012, -0.009]
    (pick,) = trajectory.pick_ups
    moved = anchored(robot, times, configs, delta, trajectory.node_times["above"], pick.time)
    tip = robot.manipulators["H1"].tip_id
    k = int(np.searchsorted(times, trajectory.node_times["touched"]))
    np.testing.assert_allclose(robot.frame_position(tip, moved[k]) - robot.frame_position(tip, configs[k]),
                               delta[:3, 3], atol=1e-4)
    np.testing.assert_allclose(robot.frame_position(tip, moved[-1]), robot.frame_position(tip, configs[-1]),
                               atol=1e-6)
