"""Validation of a loaded robot or scene beyond what loading enforces (``stratgraph robot
check``, ``stratgraph scene check``, the start checks of ``plan``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from stratgraph_cli.world.model import Robot

if TYPE_CHECKING:
    from stratgraph_cli.world.scene import Scene


def check_robot(robot: Robot) -> list[str]:
    """Problems of a robot, one line each (empty if fine).

    Every named configuration must be within the joint limits and free of
    self-collision; locked joints within their limits; the default scene must exist;
    the robot needs at least one arm; no joint belongs to two manipulators; an arm's
    joints move its tip.
    """
    problems: list[str] = []
    if not any(m.is_arm for m in robot.manipulators.values()):
        problems.append("no arm: robot.yaml names no manipulator H1 with a tip frame")
    owner: dict[str, str] = {}
    for manipulator in robot.manipulators.values():
        for joint in manipulator.joints:
            if joint in owner:
                problems.append(f"joint {joint} belongs to both {owner[joint]} and {manipulator.name}")
            owner[joint] = manipulator.name
        if manipulator.is_arm:
            support = set(robot.model.supports[robot.model.frames[manipulator.tip_id].parentJoint])
            idle = [j for j in manipulator.joints if robot.model.getJointId(j) not in support]
            if idle:
                problems.append(f"{manipulator.name}: joint {idle[0]} does not move the tip {manipulator.tip}")
    for joint, value in robot.locked_joints.items():
        i = robot.q_index(joint)
        if not robot.lower[i] <= value <= robot.upper[i]:
            problems.append(f"locked joint {joint} = {value:.4g} outside [{robot.lower[i]:.4g}, {robot.upper[i]:.4g}]")
    for name, q in robot.configurations.items():
        problems += [f"configuration {name}: {v}" for v in robot.limit_violations(q)]
        problems += [f"configuration {name}: self-collision {a} – {b}" for a, b in robot.collisions(q)]
    scene = robot.description.default_scene
    if scene is not None and not scene.is_file():
        problems.append(f"default_scene {scene.name} not found in {scene.parent}")
    return problems


def check_scene(scene: Scene) -> list[str]:
    """Problems of a loaded scene: start outside limits or in collision (empty if fine)."""
    problems = [f"start: {v}" for v in scene.robot.limit_violations(scene.start)]
    for a, b in scene.collisions(scene.start):
        problems.append(f"start configuration in collision: {a} – {b}")
    return problems
