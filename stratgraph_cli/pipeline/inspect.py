"""Looking at robots and scenes as ``robot info|check``, ``scene check`` and ``view`` do:
a robot's description, the problems of a robot or a scene, and the 3-D page of a robot
(and its scene) at a configuration (rad or m per joint)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError

if TYPE_CHECKING:
    from stratgraph_cli.world import Robot
    from stratgraph_cli.world.scene import Scene


def load_robot(robot: "str | os.PathLike") -> "Robot":
    """A shipped robot by name (``panda``) or any robot.yaml / robot folder by path."""
    from stratgraph_cli.world import load_robot as load

    return load(robot)


def robot_description(robot: "Robot") -> dict:
    """Joints, limits, manipulators, sensors, configurations and collision pairs (JSON-ready)."""
    from stratgraph_cli.world.info import robot_info

    return robot_info(robot)


def robot_problems(robot: "Robot") -> list[str]:
    """Named configurations outside the limits or in collision (empty if fine)."""
    from stratgraph_cli.world.check import check_robot

    return check_robot(robot)


def load_scene_for(path: "str | os.PathLike", robot: "str | os.PathLike | None" = None) -> "Scene":
    """The scene at ``path`` for ``robot`` (default: the scene's ``robot:`` key)."""
    from stratgraph_cli.world.scene import load_scene

    return load_scene(path, robot)


def scene_problems(scene: "Scene") -> list[str]:
    """The scene's start configuration outside the joint limits or in collision (empty if fine)."""
    from stratgraph_cli.world.check import check_scene

    return check_scene(scene)


def view_page(robot: "str | os.PathLike | None", scene: "str | os.PathLike | None",
              config: str | None = None) -> str:
    """The self-contained HTML page of ``robot`` in ``scene`` at configuration ``config``.

    Defaults: the robot's default scene (none drawn if it has none), a robot the scene
    names; the configuration the scene's start, else ``home``, else all zeros.
    """
    from stratgraph_cli.problem.task import load_world
    from stratgraph_cli.world.viewer import render_html

    if robot is None and scene is None:
        raise InputError("view: give --robot NAME, or --scene FILE of a scene that names its robot")
    loaded = load_robot(robot) if robot is not None else None
    if scene is None and loaded.description.default_scene is None:
        drawn = None  # a robot without a default scene is drawn alone
    else:
        loaded, drawn = load_world(loaded, scene)
    if config is not None:
        q = loaded.configuration(config)
    elif drawn is not None:
        q = drawn.start
    else:
        q = loaded.configuration("home") if "home" in loaded.configurations else loaded.configuration_from({})
    return render_html(loaded, q, drawn)
