"""The planner's Clearance (``cup in Clearance(d = 50 mm)``): value and gradient from coal
distances, a path check that refuses a straight move grazing an obstacle between two clear
samples, a change bound that holds, and a plan that keeps the clearance all the way."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning import plan
from stratgraph_cli.planning.clearance import ClearanceEvaluator
from stratgraph_cli.planning.levers import ChangeBound
from stratgraph_cli.planning.path_check import PathCheck
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.verify import verify_trajectory
from stratgraph_cli.world import load_robot

_spec = importlib.util.spec_from_file_location("clearance_world", Path(__file__).parents[1] / "verify" / "clearance_world.py")
clearance_world = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(clearance_world)


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    robot = load_robot("kuka-schunk")
    scene_file, strategy_file, q0, q1 = clearance_world.write_world(tmp_path_factory.mktemp("clearance"), robot)
    task = Task.create(Strategy.load(strategy_file), robot, scene_file)
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    (arc,) = [s for s in space.compile_arcs(task.tdcsp).values() if any(isinstance(e, ClearanceEvaluator)
                                                                        for e in s.evaluators)]
    (clear,) = [e for e in arc.evaluators if isinstance(e, ClearanceEvaluator)]
    return task, space, clear, arc.evaluators, q0[space.active_q], q1[space.active_q]


def test_the_value_is_the_coal_distance_and_the_row_its_gradient(world):
    _, space, clear, _, a, b = world
    kin = space.kin
    middle = 0.5 * (a + b)
    kin.update(middle, jacobians=True)
    d, row = clear.distance_and_row(kin)
    assert d == pytest.approx(clearance_world.CLEARANCE - clearance_world.GAP, abs=1e-6)
    rng = np.random.default_rng(3)
    for _ in range(5):
        step = rng.normal(size=len(middle)) * 1e-4
        kin.update(middle + step)
        assert clear.distance(kin) - d == pytest.approx(float(row @ step), abs=2e-7)


def test_the_path_check_refuses_a_move_that_grazes_the_ball_between_clear_samples(world):
    _, space, clear, evaluators, a, b = world
    check = PathCheck(space)
    assert check.point_fault(a, evaluators) is None  # the start: clear, the mug upright
    space.kin.update(a)
    assert clear.distance(space.kin) < 0
    space.kin.update(b)
    assert clear.distance(space.kin) < 0
    assert check.segment_fault(a, b, (clear,)) == "`cup in Clearance(d = 50 mm)` left"
    fault, when = check.path_fault(np.array([0.0, 2.0]), np.array([a, b]), lambda t: (clear,))
    assert "Clearance" in fault and 0.0 < when < 2.0


def test_the_change_bound_holds_along_random_segments(world):
    _, space, clear, _, a, b = world
    bound = ChangeBound(space, clear)
    rng = np.random.default_rng(7)
    kin = space.kin
    for _ in range(30):
        p = a + (b - a) * rng.uniform() + rng.normal(size=len(a)) * 0.05
        q = p + rng.normal(size=len(a)) * 0.05
        kin.update(p)
        dp = clear.distance(kin)
        limit = bound(np.abs(q - p))
        for s in np.linspace(0.0, 1.0, 9)[1:]:
            kin.update(p + s * (q - p))
            assert abs(clear.distance(kin) - dp) <= limit + 1e-9


def test_a_plan_keeps_the_clearance_that_the_straight_move_breaks(world):
    task, space, clear, _, a, b = world
    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=60, pieces=task.pieces)
    report = verify_trajectory(trajectory, task.tdcsp, task.robot, task.scene)
    assert report.consistent, report.first_issue()
    columns = [task.robot.joint_names.index(n) for n in trajectory.joint_names]
    active = [columns.index(int(i)) for i in space.active_q]
    for k in range(len(trajectory.times) - 1):  # every 1/8 of each segment, by the planner's own evaluator
        for s in np.linspace(0.0, 1.0, 9):
            row = trajectory.positions[k] + s * (trajectory.positions[k + 1] - trajectory.positions[k])
            space.kin.update(row[active])
            assert clear.distance(space.kin) <= clear.tolerance


def test_a_lying_subject_keeps_clear_of_everything_but_what_it_rests_on():
    from stratgraph_cli import resources

    task = Task.create(Strategy.load(resources.strategies_dir() / "pour_in.sg", "PourIn"), "panda",
                       resources.scenes_dir() / "panda_pour.yaml")  # the glass stands on the table
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    ((_, wall),) = space.obstacles("cup")  # the wall; not the table under the glass
    assert wall.translation.tolist() == pytest.approx([0.5, -0.65, 0.4])
    (clear,) = [e for s in space.compile_arcs(task.tdcsp).values() for e in s.evaluators
                if isinstance(e, ClearanceEvaluator)]
    space.kin.update(space.start)
    assert clear.distance(space.kin) < 0  # the glass stands more than 150 mm from the wall


@pytest.mark.parametrize("subject", ["cup", "G2", "H2"])
def test_the_planner_and_the_judge_measure_the_same_clearance(world, tmp_path, subject):
    # two evaluations written apart (planning/clearance.py, verify/clearance.py) agree
    from stratgraph_cli.verify.robot_checks import collision_sweep
    from stratgraph_cli.verify.robot_values import RobotConstraints

    task, space, _, _, a, b = world
    text = ('use Mug from "objects"\nstrategy S(cup: Mug) {\n    start s\n    target t\n'
            f'    s -> t [1 s, 2 s] {{\n        {subject} in Clearance(d = 50 mm)\n    }}\n}}\n')
    (tmp_path / "s.sg").write_text(text)
    tdcsp = Strategy.load(tmp_path / "s.sg").tdcsp
    other = PlanningSpace(tdcsp, task.robot, task.scene)
    (clear,) = [e for s in other.compile_arcs(tdcsp).values() for e in s.evaluators]
    full = np.tile(np.asarray(task.scene.start, dtype=float), (5, 1))  # 5 points far apart: all measured
    for k, s in enumerate(np.linspace(0.0, 1.0, 5)):
        full[k, space.active_q] = a + s * (b - a)
    compiled = RobotConstraints(tdcsp, task.robot, task.scene)
    _, tracks = collision_sweep(task.scene.collision_world(), full, compiled.frames)
    (trace,) = compiled.traces(np.arange(5.0), full, tracks)
    for k in range(5):
        other.kin.update(full[k, other.active_q])
        assert clear.distance(other.kin) == pytest.approx(float(trace.distance[k]), abs=1e-9)
