"""The world along a trajectory: the scene of each phase and the robot's configurations.

From a pick-up's time on (the trajectory's ``pick_ups``), the object lies no longer in
the scene but moves with the manipulator at the recorded grasp. :func:`scene_phases`
gives the scene valid from each such time on; the exporters and the verifier evaluate
every sample in its phase's scene. :func:`full_configurations` gives the robot's whole
configuration vector at given times from a trajectory's named joints.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.world.scene import Scene, SceneObject


def held_scene(scene: Scene, name: str, by: str, grasp) -> Scene:
    """A copy of ``scene`` in which object ``name`` is held by manipulator ``by`` at
    ``grasp`` (the object's pose in the tip frame)."""
    if name not in scene.objects:
        raise InputError(f"{scene.path}: a pick-up names object {name!r}, which is not in the scene")
    if by not in scene.robot.manipulators or scene.robot.manipulators[by].tip_id < 0:
        raise InputError(f"{scene.path}: a pick-up of {name!r} by {by!r}: no manipulator with a tip frame of that name")
    obj = scene.objects[name]
    objects = dict(scene.objects)
    objects[name] = SceneObject(name, obj.type, None, by, grasp, obj.allow_contact)
    return Scene(scene.path, scene.robot, scene.kb, objects, scene.obstacles, scene.start, scene.start_name,
                 scene.bindings, obstacle_tree=scene.obstacle_tree())


def scene_phases(scene: Scene, pick_ups) -> list[tuple[float, Scene]]:
    """(from time s, scene) pairs in time order: the given scene from −∞, then one per pick-up."""
    phases = [(-np.inf, scene)]
    for p in sorted(pick_ups, key=lambda p: p.time):
        phases.append((float(p.time), held_scene(phases[-1][1], p.object, p.by, p.grasp)))
    return phases


def phase_slices(grid: np.ndarray, phases: list[tuple[float, Scene]]) -> list[tuple[slice, Scene]]:
    """The grid indices each phase's scene applies to (a phase starts at its time)."""
    out = []
    for k, (start, scene) in enumerate(phases):
        a = 0 if k == 0 else int(np.searchsorted(grid, start - 1e-9))
        b = len(grid) if k + 1 == len(phases) else int(np.searchsorted(grid, phases[k + 1][0] - 1e-9))
        if b > a:
            out.append((slice(a, b), scene))
    return out


def interpolate(times: np.ndarray, positions: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Rows of ``positions`` (one per time) linearly interpolated at the ``grid`` times."""
    if len(times) == 1:
        return np.repeat(positions[:1], len(grid), axis=0)
    return np.column_stack([np.interp(grid, times, positions[:, k]) for k in range(positions.shape[1])])


def robot_columns(robot, joint_names, where: str) -> np.ndarray:
    """Indices in the robot's configuration vector of ``joint_names``; InputError naming
    the first joint the robot does not have."""
    known = set(robot.joint_names)
    missing = [n for n in joint_names if n not in known]
    if missing:
        raise InputError(f"{where}: joint {missing[0]!r} is not a joint of robot {robot.name}")
    return np.array([robot.q_index(n) for n in joint_names], dtype=int)


def full_configurations(robot, base: np.ndarray, joint_names, times: np.ndarray, positions: np.ndarray,
                        grid: np.ndarray, where: str) -> np.ndarray:
    """Robot configurations (len(grid), nq) at the grid: the named joints interpolated,
    every other joint at its value in ``base`` (the scene's start)."""
    columns = robot_columns(robot, joint_names, where)
    out = np.tile(np.asarray(base, dtype=float), (len(grid), 1))
    out[:, columns] = interpolate(times, positions, grid)
    return out
