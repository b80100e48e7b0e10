"""After the shortcut, node times move as early as the temporal constraints allow: each
phase keeps at least the time its motions need, the order of the node times and the
disjunct of every constraint stay, and every bound is kept by 1 µs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning import Options, plan
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.planning.node_times import INSIDE, distinct_times, earliest_node_times
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.verify import verify_trajectory

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _problem(constraints) -> TemporalProblem:
    return TemporalProblem.build(["s", "m", "t"], constraints, start="s", target="t")


def test_each_node_comes_as_early_as_its_bounds_and_the_least_phase_durations_allow():
    problem = _problem([[("s", "m", 0.5, 3.0)], [("m", "t", 0.0, 10.0)], [("t", 2.0, 5.0)]])
    earliest = earliest_node_times(problem, {"s": 0.0, "m": 1.7, "t": 4.0}, [0.2, 0.3], "s")
    assert earliest["s"] == 0.0
    assert earliest["m"] == pytest.approx(0.5 + INSIDE, abs=1e-12)  # the arc's lower bound, not the 0.2 s phase
    assert earliest["t"] == pytest.approx(2.0 + INSIDE, abs=1e-12)  # the window, not m + 0.3 s


def test_a_least_phase_duration_longer_than_the_bound_pushes_the_next_node_later():
    problem = _problem([[("s", "m", 0.5, 3.0)], [("m", "t", 0.0, 10.0)]])
    earliest = earliest_node_times(problem, {"s": 1.0, "m": 3.0, "t": 5.0}, [1.2, 0.4], "s")
    assert earliest["m"] == pytest.approx(2.2) and earliest["t"] == pytest.approx(2.6)


def test_the_disjunct_the_current_times_satisfy_is_kept():
    problem = _problem([[("s", "m", 0.0, 1.0), ("s", "m", 4.0, 6.0)], [("m", "t", 0.0, 10.0)]])
    earliest = earliest_node_times(problem, {"s": 0.0, "m": 5.0, "t": 5.5}, [0.1, 0.1], "s")
    assert earliest["m"] == pytest.approx(4.0 + INSIDE, abs=1e-12)


def test_tied_node_times_stay_tied_and_the_order_stays():
    problem = _problem([[("s", "m", 0.0, 10.0)], [("s", "t", 0.0, 10.0)]])
    earliest = earliest_node_times(problem, {"s": 0.0, "m": 3.0, "t": 3.0}, [0.5], "s")
    assert earliest["m"] == earliest["t"] == pytest.approx(0.5)
    reordered = earliest_node_times(problem, {"s": 0.0, "m": 2.0, "t": 3.0}, [0.5, 0.25], "s")
    assert reordered["s"] < reordered["m"] < reordered["t"]
    assert distinct_times({"a": 1.0, "b": 1.0 + 1e-12, "c": 0.5}) == [0.5, 1.0]


def test_no_times_when_the_phases_need_more_than_the_bounds_allow_or_the_times_break_a_constraint():
    problem = _problem([[("s", "m", 0.0, 1.0)], [("m", "t", 0.0, 1.0)]])
    assert earliest_node_times(problem, {"s": 0.0, "m": 0.5, "t": 1.0}, [2.0, 0.1], "s") is None
    assert earliest_node_times(problem, {"s": 0.0, "m": 1.5, "t": 2.0}, [0.1, 0.1], "s") is None


def test_a_compressed_plan_is_faster_verifies_and_keeps_within_the_velocity_limits():
    # one piece, so both plans come from the same search (with several, each later piece
    # starts at another time and searches differently); only the post-processing differs
    task = Task.create(Strategy.load(EXAMPLES / "experiments" / "panda_constrained.sg", "PandaPlane", check_time=True),
                       None, EXAMPLES / "scenes" / "panda_constrained.yaml")
    assert len(task.pieces) == 1
    fast = plan(task.tdcsp, task.robot, task.scene, seed=1, timeout=60, pieces=task.pieces, gate=refutation)
    slow = plan(task.tdcsp, task.robot, task.scene, seed=1, timeout=60, pieces=task.pieces,
                options=Options(speed_share=0.0), gate=refutation)
    assert fast.times[-1] < slow.times[-1]
    assert verify_trajectory(fast, task.tdcsp, task.robot, task.scene).consistent
    robot = task.robot
    limits = np.array([robot.velocity_limits[robot.model.joints[robot.model.getJointId(name)].idx_v]
                       for name in fast.joint_names])
    speeds = np.abs(np.diff(fast.positions, axis=0)) / np.diff(fast.times)[:, None]
    assert np.all(speeds <= limits * (1.0 + 1e-6))
