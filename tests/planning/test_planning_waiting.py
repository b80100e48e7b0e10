"""A plan may go slower than the robot can: when the target's window (or an arc's lower
bound) is later than the trees' times, the two trees join with the target as early as the
restrictions allow (timeline.join_horizon) and the first backward edge takes the extra
time; a forward node in the target region arrives at the window's start. Before, the
trees had to grow until their times added up to the window: a 0.3 s motion due at
8-10 s took about 2000 iterations, and a kuka-schunk carry with a late target 10 s."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.rrt import REACHED, TRAPPED, TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.timeline import Timeline, join_horizon
from stratgraph_cli.verify import verify_trajectory

DATA = Path(__file__).parent / "data" / "late_window"


def _task():
    return Task.create(Strategy.load(DATA / "problem.sg", "Late"), "panda", DATA / "scene.yaml")


def _search(task, seed: int):
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    return TDCSPRRT(task.pieces[0], space, np.random.default_rng(seed), Options()), space


def test_a_late_target_is_joined_in_a_few_iterations_and_the_motion_waits():
    task = _task()
    for seed in range(4):
        search, space = _search(task, seed)
        found = search.solve(space.start.copy(), 0.0, time.monotonic() + 600.0, max_iterations=50)
        assert found is not None, (seed, search.stats)
        times, configs, assignment = found
        assert 8.0 <= assignment["t"] <= 10.0 and 8.0 <= times[-1] <= 10.0
        assert len(search.trees[0]) + len(search.trees[1]) < 100  # no tree grown to cover 8 s


def test_the_late_plan_passes_the_verifier(tmp_path):
    from stratgraph_cli.planning import plan

    task = _task()
    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=30, pieces=task.pieces)
    assert 8.0 <= trajectory.times[-1] <= 10.0
    report = verify_trajectory(trajectory, task.tdcsp, task.robot, task.scene)
    assert report.verdict == "consistent", report


def test_the_join_horizon_is_the_earliest_target_time_both_trees_allow():
    task = _task()
    tdcsp = task.pieces[0]
    arcs = [a.index for a in tdcsp.arcs]
    forward, backward = Timeline(tdcsp, arcs), Timeline(tdcsp, arcs, inverted=True)
    ahead = forward.initial({tdcsp.start: 0.0})
    behind = backward.initial({tdcsp.target: 0.0})
    assert join_horizon(forward, ahead, backward, behind, 0.4) == 8.0  # waits 7.6 s
    assert join_horizon(forward, ahead, backward, behind, 9.0) == 9.0  # no wait needed
    assert join_horizon(forward, ahead, backward, behind, 10.5) is None  # too late already


def test_a_forward_node_in_the_target_before_its_window_arrives_at_the_window():
    task = _task()
    search, space = _search(task, 0)
    search.solve(space.start.copy(), 0.0, time.monotonic() + 600.0, max_iterations=0)
    forward = search.trees[0]
    tip = task.robot.manipulator("H1").tip_id
    goal = task.robot.frame_pose(tip, space.start_full).copy()
    goal[:3, 3] = (0.45, 0.1, 0.4)
    q_goal = task.robot.ik(tip, goal, space.start_full)[space.active_q]
    status, index = "advanced", 0
    while status != REACHED:
        status, index = search.extend(forward, index, q_goal)
        assert status != TRAPPED
    assert forward.nodes[index].time < 8.0
    times, _, assignment = search._forward_goal(forward, index)
    assert times[-1] == 8.0 and assignment["t"] == 8.0
    assert np.all(np.diff(times) > 0)
