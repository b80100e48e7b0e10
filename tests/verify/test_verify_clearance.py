"""The judge's Clearance (``cup in Clearance(d = 50 mm)``, coal distances to the scene's
obstacles) and start frames (``at start(cup)``): a straight move that keeps the clearance at
both samples but not between them is rejected, with the span between the samples."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.formats.trajectory import PlannerInfo, Trajectory
from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.pipeline import Strategy
from stratgraph_cli.verify import verify_trajectory
from stratgraph_cli.verify.robot_checks import collision_sweep
from stratgraph_cli.verify.robot_values import RobotConstraints
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.scene import load_scene

from clearance_world import CLEARANCE, GAP, write_world


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    robot = load_robot("kuka-schunk")
    scene_file, strategy_file, q0, q1 = write_world(tmp_path_factory.mktemp("clearance"), robot)
    return robot, load_scene(scene_file, robot), Strategy.load(strategy_file).tdcsp, q0, q1


def _move(robot, scene, a: np.ndarray, b: np.ndarray, duration: float = 2.0, samples: int = 2) -> Trajectory:
    times = np.linspace(0.0, duration, samples)
    rows = a + np.outer(times / duration, b - a)
    return Trajectory(robot.name, "KeepClear", tuple(robot.joint_names), times, rows, {}, PlannerInfo("test"), [],
                      str(scene.path))


def _clearance_trace(robot, scene, tdcsp, configs: np.ndarray) -> np.ndarray:
    compiled = RobotConstraints(tdcsp, robot, scene)
    _, tracks = collision_sweep(scene.collision_world(), configs, compiled.frames)
    traces = compiled.traces(np.arange(len(configs), dtype=float), configs, tracks)
    (trace,) = [t for t in traces if t.constraint.region.kind is RegionKind.CLEARANCE]
    return trace.distance


def test_the_clearance_is_the_coal_distance_of_the_mug_to_the_nearest_obstacle(world):
    robot, scene, tdcsp, q0, q1 = world
    ends = _clearance_trace(robot, scene, tdcsp, np.array([q0, 0.5 * (q0 + q1), q1]))
    # in the middle the ball is GAP below the mug's bottom; both ends keep 50 mm with room to spare
    assert ends[1] == pytest.approx(CLEARANCE - GAP, abs=1e-6)
    assert ends[0] < -0.005 and ends[2] < -0.05
    kitchen = load_scene(resources.scenes_dir() / "kitchen_pour.yaml", robot)
    # without the ball, the nearest obstacle at the start is the table top, 90 mm below the mug
    assert _clearance_trace(robot, kitchen, tdcsp, q0[None, :])[0] == pytest.approx(CLEARANCE - 0.090, abs=0.001)


def test_a_move_that_grazes_the_ball_between_two_clear_samples_is_rejected(world):
    robot, scene, tdcsp, q0, q1 = world
    report = verify_trajectory(_move(robot, scene, q0, q1), tdcsp, robot, scene)
    assert not report.consistent
    clear = [i for i in report.issues if i.kind == "constraint" and i.what.startswith("cup in Clearance(d = 50 mm)")]
    assert clear, report.to_dict()["issues"]
    assert all(0.0 < i.start <= i.end < 2.0 for i in clear)  # strictly between the two samples
    assert CLEARANCE - GAP <= max(i.amount for i in clear) < CLEARANCE  # m short of 50 mm, never touching


def test_a_start_frame_stays_where_the_subject_was_at_the_start(world):
    robot, scene, tdcsp, q0, q1 = world
    report = verify_trajectory(_move(robot, scene, q0, q0, 2.0, 3), tdcsp, robot, scene)
    assert not report.consistent  # standing still never reaches the goal placed at start(cup)
    assert any(i.kind == "unplaced" and i.what == "t" for i in report.issues), report.to_dict()["issues"]


def test_a_lying_subject_keeps_clear_of_everything_but_what_it_rests_on():
    from stratgraph_cli.verify.clearance import body_of, obstacles_of

    robot = load_robot("panda")
    scene = load_scene(resources.scenes_dir() / "panda_pour.yaml", robot)  # the glass stands on the table
    body = [(shape, a.local) for a, shape in body_of(robot, scene, "cup", "glass", "test")]
    (wall,) = obstacles_of(scene, {"glass"}, body)  # not the table under it: only the wall counts
    assert wall[1][:3, 3].tolist() == pytest.approx([0.5, -0.65, 0.4])
    assert len(obstacles_of(scene, {"glass"})) == 1 + 5  # held or not, the table's five boxes otherwise


def test_the_pour_ins_first_motion_is_not_met_at_the_start(tdcsp, robot, scene):
    # cup_ready { cup in Clearance(d = 150 mm) }: the mug starts 90 mm above the table
    start = np.asarray(scene.start, dtype=float)[None, :]
    assert _clearance_trace(robot, scene, tdcsp, start)[0] == pytest.approx(0.150 - 0.090, abs=0.001)
