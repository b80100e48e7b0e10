"""A plan's approach: the hand kept off an object before the strategy brings the hand to it.

A scene's ``allow_contact: [G1]`` on the box lets the hand touch the box — it must, to grasp
it — and the planner, which cannot tell an approach from a grasp, then lets the open
fingers sweep through the box on the way to the pose above it. Executed, such a sweep
knocks the light box away before the descent (Row C: 3 to 5 runs in 100 failed so).
:func:`approach_contacts` finds them in a plan: the contacts between the robot and an
object that an arc holds a manipulator's tip about (the box under ``object.top``), along
the plan *before* the first node from which such an arc leaves — up to the node ``above``
of the force grasp, whose arc down to the box is the first to hold the hand about it —
in the scene with that object's ``allow_contact`` taken away. :func:`clear_approach`
refuses such a plan and plans again, for ``stratgraph simulate`` and the Row C bench
(``benchmarks/simulate.py``) alike; the judge is not changed (it keeps the scene's
``allow_contact``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from stratgraph_cli.execute.margin import about_object
from stratgraph_cli.execute.paths import full_path
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX

STEP = 0.01  #: s between the checked configurations along the plan


def approached(tdcsp, bindings: dict[str, str]) -> dict[str, str]:
    """Object → the first node (in the TDCSP's order) from which an arc holds a
    manipulator's tip about it."""
    rank = {v: k for k, v in enumerate(tdcsp.variables)}
    out: dict[str, str] = {}
    for arc in tdcsp.arcs:
        if arc.node is not None:
            continue
        node = arc.source[:-len(SPLIT_SUFFIX)] if arc.source.endswith(SPLIT_SUFFIX) else arc.source
        for c in arc.constraints:
            if about_object(c):
                name = bindings.get(c.region.frame.subject, c.region.frame.subject)
                if name not in out or rank.get(node, 0) < rank.get(out[name], 0):
                    out[name] = node
    return out


def approach_contacts(task, trajectory) -> list[tuple[float, str, str]]:
    """(time, robot link, object) of every contact, along ``trajectory`` before the node
    :func:`approached` names, between the robot and that object (the first time of each
    pair)."""
    from stratgraph_cli.world.scene import Scene

    scene = task.scene
    ends = {name: trajectory.node_times.get(node) for name, node in approached(task.tdcsp, task.bindings).items()}
    ends = {name: t for name, t in ends.items() if t is not None and name in scene.objects
            and scene.objects[name].allow_contact and scene.objects[name].held_by is None}
    if not ends:
        return []
    objects = {name: (dataclasses.replace(o, allow_contact=()) if name in ends else o)
               for name, o in scene.objects.items()}
    strict = Scene(scene.path, scene.robot, scene.kb, objects, scene.obstacles, scene.start, scene.start_name,
                   scene.bindings)
    world = strict.collision_world()
    times = np.asarray(trajectory.times, dtype=float)
    configs = full_path(task.robot, scene, trajectory.joint_names, times, trajectory.positions)
    last = max(ends.values())
    checked = np.union1d(times[times <= last], np.arange(times[0], last, STEP))
    found: dict[tuple[str, str], float] = {}
    for t in checked:
        q = np.array([np.interp(t, times, configs[:, j]) for j in range(configs.shape[1])])
        for a, b in world.collisions(q):
            for link, name in ((a, b), (b, a)):
                if name in ends and t < ends[name] - 1e-9 and (link, name) not in found and link not in ends:
                    found[(link, name)] = float(t)
    return sorted((t, link, name) for (link, name), t in found.items())


#: Plans per seed, at most, when the approach passes the hand through an object.
APPROACH_ATTEMPTS = 3
#: The k-th plan again of seed s uses seed s + k × this.
APPROACH_SEED_STEP = 1000


def clear_approach(task, seed: int, plan: Callable[[int], object]) -> tuple[object, int, list[tuple[int, tuple]]]:
    """(the plan, its seed, the refused (seed, first contact) pairs): ``plan(seed)`` (a
    trajectory) refused while :func:`approach_contacts` finds a contact, and planned again
    with the seed + :data:`APPROACH_SEED_STEP`, :data:`APPROACH_ATTEMPTS` times at most.
    When none is clear, the last plan is returned, its seed the last refused one."""
    refused: list[tuple[int, tuple]] = []
    for attempt in range(APPROACH_ATTEMPTS):
        tried = seed + attempt * APPROACH_SEED_STEP
        trajectory = plan(tried)
        touching = approach_contacts(task, trajectory)
        if not touching:
            break
        refused.append((tried, touching[0]))
    return trajectory, tried, refused
