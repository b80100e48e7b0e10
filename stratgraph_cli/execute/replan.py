"""On-the-spot planning: when a conditional arc fires, the rest of the strategy planned from
the state the robot is in.

The plan made before the execution (and its branches, planned ahead) starts each node
from the configuration the planner assumed; a conditional arc fires where the robot
*is* — the force grasp's hand stops where the fingertips meet the table, 5-20 mm past
the planned ``touched`` — and the plan ahead then has to be joined by a transition back
to its planned state. :func:`replanned` plans instead the strategy's pieces from the fired
arc's target on (the linearised pieces whose first one starts there), from the sensed
configuration, in the scene with the objects where they are sensed now (a scene copy whose
start is that configuration), with the planning margin of the plan ahead
(:func:`~stratgraph_cli.execute.margin.inset`; the first piece's start node as written:
the state is what it is). The robot holds still while it plans: the planner's CPU time is
simulated time the node is occupied for. A planning failure returns the reason; the
executor then takes the plan ahead.
"""

from __future__ import annotations

import dataclasses
import time as wallclock

import numpy as np

from stratgraph_cli.execute.margin import ANGLE, MARGIN, OBJECT_SHARE, inset
from stratgraph_cli.execute.paths import Path, full_path, retimed, squeezes, with_dwells
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.pose import Pose

REPLAN_TIMEOUT = 5.0  #: s of wall time for the planner, at most


def _node(name: str) -> str:
    return name[:-len(SPLIT_SUFFIX)] if name.endswith(SPLIT_SUFFIX) else name


def scene_here(scene, q: np.ndarray, objects: dict[str, np.ndarray]):
    """A copy of ``scene`` starting at ``q`` with its lying objects at the sensed poses ``objects``."""
    from stratgraph_cli.world.scene import Scene

    moved = {name: (dataclasses.replace(obj, pose=Pose.from_matrix(objects[name]))
                    if obj.held_by is None and name in objects else obj) for name, obj in scene.objects.items()}
    return Scene(scene.path, scene.robot, scene.kb, moved, scene.obstacles, np.asarray(q, dtype=float).copy(),
                 None, scene.bindings, obstacle_tree=scene.obstacle_tree())


def rest_pieces(pieces, target: str, margin: float, angle: float, share: float):
    """The pieces from the one starting at ``target`` on, drawn in (the first one's start node
    as written), or None when no piece starts there."""
    index = next((k for k, p in enumerate(pieces) if _node(p.start) == target), None)
    if index is None:
        return None
    rest = []
    for k, piece in enumerate(pieces[index:]):
        drawn = inset(piece, margin, angle, share)
        if k == 0:  # the start node's own constraints as written: the robot is where it is
            arcs = tuple(original if original.node is not None and _node(original.node) == target else arc
                         for original, arc in zip(piece.arcs, drawn.arcs))
            drawn = dataclasses.replace(drawn, arcs=arcs)
        rest.append(dataclasses.replace(drawn, conditions=()))
    return rest


def replanned(task, target: str, state, t_now: float, windows, order, seed: int = 0,
              margin: float = MARGIN, angle: float = ANGLE, share: float = OBJECT_SHARE) -> tuple[Path | None, str, float]:
    """(the path from ``target`` on, planned from ``state`` at ``t_now``; or None), what
    happened, and the planner's CPU time (s), which the path starts after."""
    from stratgraph_cli.errors import PlanningFailed
    from stratgraph_cli.planning import plan

    rest = rest_pieces(task.pieces, target, margin, angle, share)
    if rest is None:
        return None, f"no piece of the strategy starts at {target}", 0.0
    robot = task.robot
    q = np.clip(state.q, robot.lower, robot.upper)
    scene = scene_here(task.scene, q, state.objects)
    cpu = wallclock.process_time()
    try:
        trajectory = plan(rest[0], robot, scene, seed=seed, timeout=REPLAN_TIMEOUT, pieces=rest)
    except PlanningFailed as exc:
        return None, f"planning from the sensed state failed: {exc}", wallclock.process_time() - cpu
    spent = wallclock.process_time() - cpu
    configs = full_path(robot, scene, trajectory.joint_names, trajectory.times, trajectory.positions)
    times, node_times, picks = retimed(robot, trajectory.times, configs, trajectory.node_times, trajectory.pick_ups,
                                       windows, order)
    start = t_now + spent  # the robot held still while the planner ran
    nodes = {_node(n): v + start for n, v in node_times.items() if _node(n) != target}
    nodes[target] = t_now
    timed = with_dwells(np.concatenate([[t_now], times + start]), np.vstack([q, configs]), nodes,
                        [p.time + start for p in picks])
    path = Path(*timed, order, f"planned at {target} from the sensed state",
                squeezes(robot, times, configs, picks, start, node_times))
    return path, (f"planned from the sensed state in {spent:.2f} s CPU "
                  f"({len(trajectory.times)} samples, {', '.join(sorted(nodes, key=nodes.get))})"), spent
