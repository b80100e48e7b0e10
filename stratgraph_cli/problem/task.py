"""A task: a strategy to carry out with a robot in a scene, ready to plan or to verify.

:meth:`Task.create` resolves the robot (a shipped name, a robot.yaml path or a loaded
:class:`~stratgraph_cli.world.Robot`) and the scene (a path, a loaded
:class:`~stratgraph_cli.world.scene.Scene`, or the robot's default scene; with no
robot given, the scene's own ``robot:`` key), and binds the strategy's parameters
to scene objects. :meth:`Task.for_trajectory` does the same with a trajectory's
recorded robot, scene and strategy name as the defaults.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError
from stratgraph_cli.problem.strategy import Strategy

if TYPE_CHECKING:
    from stratgraph_cli.formats.trajectory import Trajectory
    from stratgraph_cli.model.tdcsp import TDCSP
    from stratgraph_cli.world import CollisionWorld, Robot
    from stratgraph_cli.world.scene import Scene

#: Most time points (TDCSP variables, every call inlined) of a strategy the planner takes:
#: its temporal bookkeeping grows with their square (which arcs are ordered), and a
#: manipulation strategy has tens.
MAX_PLANNED_VARIABLES = 2000


def check_planned_size(tdcsp: "TDCSP") -> None:
    """InputError when ``tdcsp`` has more time points than :data:`MAX_PLANNED_VARIABLES`."""
    if len(tdcsp.variables) > MAX_PLANNED_VARIABLES:
        raise InputError(f"{tdcsp.strategy} has {len(tdcsp.variables)} time points with every sub-strategy "
                         f"inlined; plan takes at most {MAX_PLANNED_VARIABLES} (the limit on planned size)")


def load_world(robot: "str | os.PathLike | Robot | None" = None, scene: "str | os.PathLike | Scene | None" = None,
               source: str | os.PathLike | None = None) -> tuple["Robot", "Scene"]:
    """The robot and the scene of a task.

    ``scene`` None: the robot's default scene (robot.yaml ``default_scene``). ``robot``
    None: the scene's ``robot:`` key. Neither: InputError. ``source`` names the input
    a missing scene file is reported against.
    """
    from stratgraph_cli.world import Robot, load_robot
    from stratgraph_cli.world.scene import Scene, default_scene, load_scene

    if isinstance(scene, Scene):
        if robot is not None and not isinstance(robot, Robot):
            robot = load_robot(robot)
        if robot is not None and robot is not scene.robot:
            return robot, load_scene(scene.path, robot, scene.kb)
        return scene.robot, scene
    if robot is None and scene is None:
        raise InputError("no robot given: pass --robot NAME, or --scene FILE of a scene that names its robot")
    if scene is not None and not Path(scene).is_file():
        where = f"{source}: " if source is not None else ""
        raise InputError(f"{where}scene {scene} not found (pass --scene FILE)")
    if robot is None:
        loaded_scene = load_scene(scene)
        return loaded_scene.robot, loaded_scene
    loaded_robot = robot if isinstance(robot, Robot) else load_robot(robot)
    return loaded_robot, load_scene(scene if scene is not None else default_scene(loaded_robot), loaded_robot)


@dataclass(frozen=True, eq=False)
class Task:
    """A strategy, the robot that carries it out and the scene it acts in.

    Everything planning and verification take: :attr:`tdcsp` (the strategy's TDCSP),
    :attr:`pieces` (its planning pieces), :attr:`bindings` (strategy parameter → scene
    object), :attr:`robot` (pinocchio model, manipulators), :attr:`scene` (objects,
    obstacles, start) and :attr:`collision_world` (coal: robot and scene).
    """

    strategy: Strategy
    robot: "Robot"
    scene: "Scene"

    @classmethod
    def create(cls, strategy: "Strategy | str | os.PathLike", robot: "str | os.PathLike | Robot | None" = None,
               scene: "str | os.PathLike | Scene | None" = None, *, name: str | None = None,
               check_time: bool = False) -> "Task":
        """The task of ``strategy`` (a loaded one, or a ``.sg`` path with strategy ``name``)
        for ``robot`` in ``scene`` (defaults: :func:`load_world`)."""
        if not isinstance(strategy, Strategy):
            strategy = Strategy.load(strategy, name, check_time=check_time)
        loaded_robot, loaded_scene = load_world(robot, scene)
        return cls(strategy, loaded_robot, loaded_scene)

    @classmethod
    def for_trajectory(cls, trajectory: "Trajectory", strategy: str | os.PathLike, *, name: str | None = None,
                       robot: "str | os.PathLike | Robot | None" = None,
                       scene: "str | os.PathLike | Scene | None" = None,
                       source: str | os.PathLike | None = None) -> "Task":
        """The task a planned ``trajectory`` carries out: the strategy ``name`` of the
        file ``strategy`` (default: the trajectory's strategy if the file defines it, else
        the file's last), on ``robot`` (default: the trajectory's) in ``scene`` (default:
        the trajectory's, else the robot's default scene)."""
        loaded = Strategy.load(strategy, Strategy.defined_in(strategy, name, trajectory.strategy))
        loaded_robot, loaded_scene = load_world(robot or trajectory.robot,
                                                scene if scene is not None else trajectory.scene, source)
        return cls(loaded, loaded_robot, loaded_scene)

    @property
    def tdcsp(self) -> "TDCSP":
        """The strategy's TDCSP (§VII)."""
        return self.strategy.tdcsp

    @cached_property
    def pieces(self) -> list["TDCSP"]:
        """The TDCSPs planned one after the other (:meth:`Strategy.pieces`); InputError,
        before they are cut (which grows with the size too), for a strategy over
        :data:`MAX_PLANNED_VARIABLES` time points."""
        check_planned_size(self.tdcsp)
        return self.strategy.pieces()

    @cached_property
    def bindings(self) -> dict[str, str]:
        """Strategy parameter → scene object (SceneError when one is unbound)."""
        return self.scene.bind_for(self.tdcsp.parameters) if self.tdcsp.parameters else {}

    def check_start(self) -> None:
        """InputError naming the first problem of the scene's start configuration (outside
        the joint limits or in collision), so a plan is refused before any search."""
        from stratgraph_cli.world.check import check_scene

        problems = check_scene(self.scene)
        if problems:
            more = f" (and {len(problems) - 1} more; see stratgraph scene check)" if len(problems) > 1 else ""
            raise InputError(f"{self.scene.path}: {problems[0]}{more}")

    @property
    def collision_world(self) -> "CollisionWorld":
        """The coal collision world of the robot in the scene (built once by the scene)."""
        return self.scene.collision_world()
