"""Task: a strategy, the robot and the scene, resolved from names, paths and defaults."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.errors import InputError, SceneError
from stratgraph_cli.formats.trajectory import PlannerInfo, Trajectory
from stratgraph_cli.pipeline import Strategy, Task, load_world
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.scene import default_scene, load_scene

STRATEGIES = resources.strategies_dir()
SCENES = Path(__file__).resolve().parents[2] / "examples" / "scenes"


def test_a_robot_alone_acts_in_its_default_scene_with_the_parameters_bound():
    task = Task.create(STRATEGIES / "pour_in.sg", "panda")
    assert task.robot.name == "panda"
    assert task.scene.path == default_scene(task.robot).resolve()
    assert task.tdcsp == task.strategy.lower()
    assert set(task.bindings) == set(task.tdcsp.parameters) == {"bottle", "cup"}
    assert all(target in task.scene.objects for target in task.bindings.values())
    assert task.collision_world is task.scene.collision_world()
    assert not task.collision_world.in_collision(task.scene.start)


def test_a_scene_alone_brings_the_robot_its_robot_key_names():
    robot, scene = load_world(scene=SCENES / "force_grasp.yaml")
    assert robot.name == "ur5-barrett" and scene.robot is robot


def test_a_given_robot_wins_over_the_scene_key_and_a_loaded_one_is_reused():
    panda = load_robot("panda")
    robot, scene = load_world(panda, SCENES / "panda_pour.yaml")
    assert robot is panda and scene.robot is panda
    loaded = load_scene(SCENES / "panda_pour.yaml", panda)
    assert load_world(None, loaded) == (panda, loaded)


def test_no_robot_and_no_scene_or_a_missing_scene_is_bad_input(tmp_path):
    with pytest.raises(InputError, match="no robot given"):
        load_world()
    with pytest.raises(InputError, match="not found"):
        load_world("panda", tmp_path / "none.yaml", source="run.json")
    scene = tmp_path / "anonymous.yaml"
    scene.write_text("objects: {}\n")
    with pytest.raises(SceneError, match="names none"):
        load_world(scene=scene)
    scene.write_text("robot: [panda]\n")  # named, but not as a name
    with pytest.raises(SceneError, match=r"robot: expected a robot's name or robot.yaml path, got list \['panda'\]"):
        load_world(scene=scene)


def test_an_unbound_parameter_is_reported_when_the_bindings_are_asked_for(tmp_path):
    scene = tmp_path / "empty.yaml"
    scene.write_text("robot: panda\nobjects: {}\n")
    task = Task.create(STRATEGIES / "pour_in.sg", scene=scene)
    with pytest.raises(SceneError, match="is not bound"):
        task.bindings


def test_a_trajectory_names_the_robot_scene_and_strategy_of_its_task():
    robot = load_robot("panda")
    scene = SCENES / "panda_pour.yaml"
    q = robot.configuration("home") if "home" in robot.configurations else robot.configuration_from({})
    trajectory = Trajectory("panda", "PourIn", robot.joint_names, np.array([0.0]), q[None, :], {},
                            PlannerInfo("test", 0, 0.0, 0, (0, 0)), [], str(scene), [])
    task = Task.for_trajectory(trajectory, STRATEGIES / "pour_in.sg")
    assert (task.robot.name, task.scene.path, task.strategy.name) == ("panda", scene.resolve(), "PourIn")
    other = Task.for_trajectory(trajectory, STRATEGIES / "pour_in.sg", scene=default_scene(robot))
    assert other.scene.path == default_scene(robot).resolve()


def test_a_loaded_strategy_is_taken_as_it_is():
    strategy = Strategy.load(STRATEGIES / "pour_in.sg")
    assert Task.create(strategy, "panda").strategy is strategy
