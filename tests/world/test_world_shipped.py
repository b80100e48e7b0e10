"""Every shipped robot passes `robot check` and every shipped scene passes `scene check`."""

from __future__ import annotations

import pytest

from stratgraph_cli import resources
from stratgraph_cli.world.check import check_scene
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.check import check_robot

ROBOTS = sorted(p.parent.name for p in resources.robots_dir().glob("*/robot.yaml"))
SCENES = sorted(p.name for p in resources.scenes_dir().glob("*.yaml"))


@pytest.mark.parametrize("name", ROBOTS)
def test_shipped_robot_checks(name):
    robot = load_robot(name)
    assert check_robot(robot) == []
    assert any(m.is_arm for m in robot.manipulators.values())
    assert default_scene(robot).is_file()
    assert [robot.q_index(j) for j in robot.joint_names] == list(range(robot.nq))
    for manipulator in robot.manipulators.values():
        assert [robot.joint_names[i] for i in manipulator.q_indices] == list(manipulator.joints)


@pytest.mark.parametrize("name", SCENES)
def test_shipped_scene_checks(name):
    scene = load_scene(resources.scenes_dir() / name)  # each scene names its robot
    assert check_scene(scene) == []
    for parameter, obj in scene.bindings.items():
        assert scene.bind_for([parameter]) == {parameter: obj}


def test_panda_and_baxter_ship_and_are_found_by_name():
    assert {"panda", "baxter"} <= set(ROBOTS)
    assert {"panda_pour.yaml", "baxter_pour.yaml"} <= set(SCENES)
